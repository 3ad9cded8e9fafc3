//! The library's error type.

use std::path::PathBuf;

/// Everything that can go wrong in the render library. Each variant names the
/// file or element concerned and says what to do.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// An output or input file has an extension scanlux does not know.
    #[error("{path}: unknown image extension; use .png, .exr or .pfm")]
    UnknownImageFormat {
        /// The file.
        path: PathBuf,
    },
    /// An image file could not be decoded or encoded.
    #[error("{path}: {message}")]
    Image {
        /// The file.
        path: PathBuf,
        /// What the codec said.
        message: String,
    },
    /// Two images given to `diff` differ in size.
    #[error(
        "image sizes differ: {a_path} is {a_width}x{a_height}, {b_path} is {b_width}x{b_height}"
    )]
    SizeMismatch {
        /// First image.
        a_path: PathBuf,
        /// Its width in pixels.
        a_width: u32,
        /// Its height in pixels.
        a_height: u32,
        /// Second image.
        b_path: PathBuf,
        /// Its width in pixels.
        b_width: u32,
        /// Its height in pixels.
        b_height: u32,
    },
    /// `diff` was given an 8-bit and a floating-point image.
    #[error(
        "{a_path} and {b_path} are of different kinds (8-bit sRGB vs linear float); compare PNG with PNG, EXR/PFM with EXR/PFM"
    )]
    KindMismatch {
        /// First image.
        a_path: PathBuf,
        /// Second image.
        b_path: PathBuf,
    },
    /// A probe CSV row or grid specification is malformed.
    #[error("{path}: row {row}: {message}")]
    Probe {
        /// The CSV file.
        path: PathBuf,
        /// 1-based data row number (the header is row 0).
        row: usize,
        /// What is wrong and what to write instead.
        message: String,
    },
    /// The scene could not be loaded (the error names file and element).
    #[error(transparent)]
    Scene(#[from] scanlux_scene::SceneError),
    /// A render option is out of range.
    #[error("{option}: {message}")]
    Option {
        /// The option, as the user spells it.
        option: &'static str,
        /// What is wrong and what to write instead.
        message: String,
    },
    /// A tile file is unreadable, truncated or garbled.
    #[error("{path}: {message}")]
    Tile {
        /// The tile file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// The interreflection solve refused its input.
    #[error("interreflection: {0}")]
    Radiosity(#[from] scanlux_radiosity::RadiosityError),
    /// A request would need more memory than the budget allows.
    #[error(
        "{what} needs about {needed} of memory, more than the budget of {budget}; ask for less, or raise the budget with --memory-budget GIB"
    )]
    Budget {
        /// What was asked for.
        what: String,
        /// The estimate, formatted.
        needed: String,
        /// The budget, formatted.
        budget: String,
    },
    /// The tiles given to `assemble` do not make one image (missing,
    /// doubled, from another scene or other settings).
    #[error("{0}")]
    Tiles(String),
}

impl RenderError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        RenderError::Io {
            path: path.into(),
            source,
        }
    }
    pub(crate) fn image(path: impl Into<PathBuf>, message: impl ToString) -> Self {
        RenderError::Image {
            path: path.into(),
            message: message.to_string(),
        }
    }
}
