//! OBJ `map_Kd`: the image × Kd as the material's texture, `vt` as UVs
//! (v flipped, `-s`/`-o` applied), vertices split at UV seams, and the
//! failures named with the MTL line.

use std::path::Path;

use scanlux_scene::texture::srgb_to_linear;
use scanlux_scene::{Loaded, Scene, SceneError, WarningKind};

use crate::geometry::load_geometry;

/// The sRGB bytes of the 2 × 2 test image, row-major from the top row.
const TEXELS: [[u8; 3]; 4] = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [188, 188, 188]];
const KD: [f64; 3] = [0.5, 0.8, 1.0];

/// Rounding of f32 texels and of the mean's sum.
const RHO_TOLERANCE: f64 = 1e-6;

fn write_png(path: &Path) {
    let mut img = image::RgbImage::new(2, 2);
    for (k, t) in TEXELS.iter().enumerate() {
        img.put_pixel((k % 2) as u32, (k / 2) as u32, image::Rgb(*t));
    }
    img.save(path).unwrap();
}

/// Writes quad.obj (`faces` over 4 positions and 5 texture vertices) and
/// quad.mtl with
/// `mtl_body` after `newmtl tiles`.
fn write_obj(dir: &Path, mtl_body: &str, faces: &str) {
    std::fs::write(
        dir.join("quad.obj"),
        format!(
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nusemtl tiles\n{faces}"
        ),
    )
    .unwrap();
    std::fs::write(dir.join("quad.mtl"), format!("newmtl tiles\n{mtl_body}")).unwrap();
}

const SEAM_FACES: &str = "f 1/1 2/2 3/3\nf 1/5 3/-3 4/4\n";

fn load(dir: &Path) -> Loaded<Scene> {
    load_geometry(dir, "quad.obj")
}

fn try_load(dir: &Path) -> Result<Loaded<Scene>, SceneError> {
    let toml = "[scene]\ngeometry = \"quad.obj\"\n[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nilluminance = 1.0\n";
    Scene::from_toml_str(toml, &dir.join("probe.toml"))
}

#[test]
fn map_kd_times_kd_is_the_texture_with_flipped_scaled_uvs_split_at_seams() {
    let d = tempfile::tempdir().unwrap();
    write_png(&d.path().join("tex.png"));
    write_obj(
        d.path(),
        "Kd 0.5 0.8 1.0\nmap_Kd -s 2 2 -o 0.25 0 tex.png\n",
        SEAM_FACES,
    );
    let l = load(d.path());
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let s = &l.value;
    assert_eq!(s.textures.len(), 1);
    let t = &s.textures[0];
    assert_eq!((t.width, t.height), (2, 2));
    // ρ of the material: the mean texel × Kd (texels decoded from sRGB).
    let want: [f64; 3] = [0, 1, 2].map(|c| {
        TEXELS
            .iter()
            .map(|t| srgb_to_linear(f64::from(t[c]) / 255.0))
            .sum::<f64>()
            / 4.0
            * KD[c]
    });
    for c in 0..3 {
        assert!((s.materials[0].rho[c] - want[c]).abs() < RHO_TOLERANCE);
        assert!((t.mean()[c] - want[c]).abs() < RHO_TOLERANCE);
    }
    // Position 1 carries two UVs (vt 1 and vt 5; `3/-3` is vt 3 again): 4
    // positions become 5 vertices.
    assert_eq!(s.meshes[0].positions.len(), 5);
    let faces: Vec<_> = s.faces().collect();
    assert_eq!(faces.len(), 2);
    // Stored UV = (u·2 + 0.25, 1 − (v·2 + 0)).
    let stored = |u: f64, v: f64| [u * 2.0 + 0.25, 1.0 - v * 2.0];
    let uv0 = s.face_uvs(&faces[0]).unwrap();
    assert_eq!(uv0, vec![stored(0., 0.), stored(1., 0.), stored(1., 1.)]);
    let uv1 = s.face_uvs(&faces[1]).unwrap();
    assert_eq!(uv1, vec![stored(0.5, 0.5), stored(1., 1.), stored(0., 1.)]);
    assert!(s.face_texture(&faces[0]).is_some());
    // The same positions as the OBJ, in world metres.
    let v: Vec<_> = faces[1].vertices().collect();
    assert_eq!(v[0], scanlux_geom::DVec3::ZERO);
    assert_eq!(v[2], scanlux_geom::DVec3::new(0.0, 0.0, 1.0));
}

#[test]
fn windows_paths_clamp_and_no_kd_load() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("maps")).unwrap();
    write_png(&d.path().join("maps/tex.png"));
    write_obj(d.path(), "map_Kd -clamp on maps\\tex.png\n", SEAM_FACES);
    let l = load(d.path());
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let t = &l.value.textures[0];
    assert_eq!(t.sampler.wrap_s, scanlux_scene::texture::Wrap::ClampToEdge);
    // Clamped, far outside [0, 1] the bottom-right texel extends (repeat
    // would mix texels there); without Kd it is ρ itself (Kd white).
    let r = srgb_to_linear(188.0 / 255.0);
    for c in t.sample([5.0, 5.0]) {
        assert!((c - r).abs() < RHO_TOLERANCE, "{c} vs {r}");
    }
}

#[test]
fn an_unreadable_image_is_a_warning_and_kd_is_used() {
    let d = tempfile::tempdir().unwrap();
    write_obj(d.path(), "Kd 0.5 0.8 1.0\nmap_Kd missing.png\n", SEAM_FACES);
    let l = load(d.path());
    let w: Vec<_> = l
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::TextureUnread)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", l.warnings);
    assert!(w[0].location.ends_with("quad.mtl:3"), "{}", w[0].location);
    assert!(w[0].message.contains("missing.png"), "{}", w[0].message);
    assert_eq!(l.value.materials[0].rho, KD);
    assert!(l.value.textures.is_empty());
    // Not an image at all.
    std::fs::write(d.path().join("missing.png"), b"not a png").unwrap();
    let l = load(d.path());
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == WarningKind::TextureUnread)
    );
}

#[test]
fn faces_without_vt_under_a_texture_use_its_mean_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    write_png(&d.path().join("tex.png"));
    write_obj(d.path(), "map_Kd tex.png\n", "f 1/1 2/2 3/3\nf 1 3 4\n");
    let l = load(d.path());
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == WarningKind::MissingTexCoords),
        "{:?}",
        l.warnings
    );
    let s = &l.value;
    assert!(s.meshes[0].uvs.is_none());
    let f = s.faces().next().unwrap();
    assert!(s.face_texture(&f).is_none());
    assert_eq!(s.face_mean_rho(&f), s.materials[0].rho);
}

#[test]
fn bad_map_kd_and_vt_lines_are_errors_naming_the_line() {
    let d = tempfile::tempdir().unwrap();
    write_png(&d.path().join("tex.png"));
    for (mtl, faces, want) in [
        ("map_Kd -mm 0 1 tex.png\n", SEAM_FACES, "quad.mtl:2"),
        ("map_Kd -s tex.png\n", SEAM_FACES, "quad.mtl:2"),
        ("map_Kd -clamp maybe tex.png\n", SEAM_FACES, "quad.mtl:2"),
        ("map_Kd\n", SEAM_FACES, "quad.mtl:2"),
        ("Kd 1 1 1\n", "f 1/9 2/2 3/3\n", "quad.obj:12"),
        ("Kd 1 1 1\n", "vt nan 0\nf 1/1 2/2 3/3\n", "quad.obj:12"),
    ] {
        write_obj(d.path(), mtl, faces);
        let e = try_load(d.path()).expect_err(mtl).to_string();
        assert!(e.contains(want), "{mtl} {faces}: {e}");
    }
    write_obj(d.path(), "", SEAM_FACES);
    std::fs::write(d.path().join("quad.mtl"), "map_Kd tex.png\nnewmtl tiles\n").unwrap();
    let e = try_load(d.path()).unwrap_err().to_string();
    assert!(e.contains("quad.mtl:1") && e.contains("newmtl"), "{e}");
}
