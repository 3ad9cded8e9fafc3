//! The crate's one error type, its warnings, and the `Loaded<T>` wrapper that
//! carries warnings as data.

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

/// Everything that can make a scene (or one of its files) unusable.
///
/// Every variant names the file and, where there is one, the line, column or
/// element, and says what to write instead.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A file could not be read.
    #[error("cannot read {}: {source}; check that the path is right (paths in a scene file are relative to it)", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The scene file is not valid TOML or does not match the scene schema
    /// (wrong type, unknown key, missing key).
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A value in the scene file has the right type but is not usable.
    #[error("{}:{line}:{column}: {message}; {hint}", path.display())]
    Invalid {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
        /// What to write instead.
        hint: String,
    },
    /// The geometry file's extension is none of `.obj`, `.gltf`, `.glb`.
    #[error("{}: unknown geometry format; give a .obj, .gltf or .glb file", path.display())]
    UnknownGeometryFormat {
        /// The geometry file.
        path: PathBuf,
    },
    /// A line of an OBJ or MTL file is malformed or beyond a limit (found by
    /// the validating pass before tobj, so it names the line).
    #[error("{}:{line}: {message} (line: \"{text}\")", path.display())]
    ObjLine {
        /// The OBJ or MTL file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// The offending line, trimmed (cut after 80 characters).
        text: String,
        /// What is wrong and what to write instead.
        message: String,
    },
    /// A file is larger than the cap for its kind (see the crate README's
    /// limits table); nothing past the cap was read.
    #[error("{}: the {what} is larger than {} (the scanlux limit for it, {cap} bytes); check the path names the right file, or simplify or split the file", path.display(), crate::limits::mib(*cap))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What kind of input it is (`scene file`, `IES file`…).
        what: &'static str,
        /// The cap, bytes.
        cap: u64,
    },
    /// tobj could not parse the (already validated) OBJ file.
    #[error("{}: cannot parse OBJ ({message}); check the file is Wavefront OBJ text", path.display())]
    Obj {
        /// The OBJ file.
        path: PathBuf,
        /// tobj's message.
        message: String,
    },
    /// The glTF file could not be parsed or its buffers loaded.
    #[error("{}: cannot load glTF ({message}); check the file and its .bin buffers", path.display())]
    Gltf {
        /// The glTF file.
        path: PathBuf,
        /// The gltf crate's message.
        message: String,
    },
    /// A geometry element is unusable (non-finite coordinate, index out of range).
    #[error("{}: {element}: {message}", path.display())]
    Geometry {
        /// The geometry file.
        path: PathBuf,
        /// The mesh, face or vertex concerned.
        element: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// An IES LM-63 file could not be parsed.
    #[error("{}: IES line {line}: {message}", path.display())]
    Ies {
        /// The photometric file.
        path: PathBuf,
        /// 1-based line where the problem was found.
        line: usize,
        /// What is wrong and what to do.
        message: String,
    },
    /// A EULUMDAT file could not be parsed.
    #[error("{}: LDT line {line}: {message}", path.display())]
    Ldt {
        /// The photometric file.
        path: PathBuf,
        /// 1-based line (EULUMDAT fields are one per line).
        line: usize,
        /// What is wrong and what to do.
        message: String,
    },
    /// A camera built in code is unusable (the scene file reports camera
    /// problems as [`SceneError::Invalid`] with their position).
    #[error("camera: {field}: {message}")]
    Camera {
        /// The offending field (`eye`, `look_at`, `up`, `fov_y_deg`,
        /// `width`, `height`, `near`).
        field: &'static str,
        /// What is wrong and what to do.
        message: String,
    },
    /// A light built from a glTF node (or in code) is unusable.
    #[error("{}: light \"{name}\": {message}", path.display())]
    Light {
        /// The file the light came from.
        path: PathBuf,
        /// The light's name.
        name: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// The scene has no light at all (none in the scene file, none in the glTF).
    #[error("{}: the scene has no light; add a [[light]] table (e.g. kind = \"point\")", path.display())]
    NoLights {
        /// The scene file.
        path: PathBuf,
    },
}

/// What a warning is about, so tests and tools can match on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum WarningKind {
    /// The OBJ names an MTL file that could not be loaded; ρ = 0.8 grey used.
    MissingMaterialLibrary,
    /// A face uses a material that does not exist (or none); ρ = 0.8 grey used.
    MissingMaterial,
    /// Faces with (near) zero area were dropped.
    DegenerateFacesDropped,
    /// Non-planar faces were split into triangles.
    NonPlanarFacesSplit,
    /// Non-convex planar faces were split into triangles.
    NonConvexFacesSplit,
    /// Repeated consecutive vertices were removed from faces.
    RepeatedVerticesRemoved,
    /// A glTF primitive was not TRIANGLES and was skipped.
    UnsupportedPrimitive,
    /// A glTF light's `range` was ignored (scanlux is pure inverse square).
    LightRangeIgnored,
    /// A photometric file's table flux and header lumens disagree.
    FluxMismatch,
    /// A photometric file field was read but not used.
    PhotometricFieldIgnored,
    /// The scene has no geometry at all.
    EmptyGeometry,
    /// A reflectance outside [0, 1] was clamped.
    ReflectanceClamped,
    /// A malformed line of a statement scanlux does not use was ignored.
    MalformedLineIgnored,
    /// Faces with the same vertices as an earlier face (any rotation, either
    /// winding) were removed.
    DuplicateFacesRemoved,
    /// Faces inside a coplanar face of the same material were removed, or
    /// coplanar faces overlap (counted).
    CoplanarFaces,
    /// A tabulated intensity curve has more values than
    /// [`crate::LONG_CURVE_VALUES`]; accepted, but slow to render.
    LongCurve,
    /// The glTF's cameras were not used (orthographic only).
    GltfCameraIgnored,
    /// A material reflects 95 % or more in some channel (few real surfaces do).
    HighReflectance,
    /// A glTF material is partly metallic: its diffuse ρ is reduced by (1 − metallic).
    MetallicMaterial,
    /// A glTF material is emissive, and the scene file gives no
    /// `emissive_luminance`: its faces do not emit light.
    EmissiveMaterial,
    /// The scene file gives `emissive_luminance` but no face is emissive.
    UnusedEmissiveLuminance,
    /// A textured glTF primitive lacks the texture coordinates its material
    /// names, or OBJ faces under a `map_Kd` material name no `vt`.
    MissingTexCoords,
    /// An OBJ `map_Kd` image cannot be read or decoded; ρ = Kd is used.
    TextureUnread,
}

/// A problem that did not stop the load. Warnings are data: the loader
/// returns them and the CLI prints them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadWarning {
    /// What the warning is about.
    pub kind: WarningKind,
    /// The file and element concerned (e.g. `room.obj: mesh "walls"`).
    pub location: String,
    /// A sentence for the user.
    pub message: String,
}

impl LoadWarning {
    /// A warning of `kind` at `location`.
    pub fn new(kind: WarningKind, location: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            kind,
            location: location.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

/// A loaded value together with the warnings its load produced.
#[derive(Debug, Clone)]
pub struct Loaded<T> {
    /// The value.
    pub value: T,
    /// Everything the loader noticed but could work around.
    pub warnings: Vec<LoadWarning>,
}
