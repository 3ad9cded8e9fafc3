//! The crate's error type.

/// What can go wrong when setting up a rasterizer.
///
/// Rasterizing itself never fails: bad polygons are dropped and counted in
/// [`RasterStats`](crate::RasterStats).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RasterError {
    /// The image is larger than the fixed-point grid can address.
    #[error(
        "image {width}×{height} px is larger than the rasterizer's limit of {max} px per side; \
         render it in tiles of at most {max} px"
    )]
    ImageTooLarge {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// The largest supported side, [`MAX_DIMENSION`](crate::MAX_DIMENSION).
        max: u32,
    },
}
