//! glTF materials beyond ρ: the base-colour texture (image from a
//! bufferView, a data URI or a file, decoded with size caps), its sampler
//! and KHR_texture_transform; metallic, roughness and emission.

use std::path::Path;

use crate::gltf_accessor::view_bytes;
use crate::texture::{
    Filter, MAX_TEXTURE_TEXELS, Sampler, Texture, UvTransform, Wrap, decode_image as decode,
};

/// Largest encoded image file or data accepted, bytes (64 MiB): a 4096²
/// PNG of real content is well below it; anything larger is refused before
/// it is read.
pub const MAX_IMAGE_BYTES: u64 = 64 << 20;

/// The sampler of a glTF texture (defaults: repeat, linear).
pub(crate) fn sampler(s: &gltf::texture::Sampler<'_>) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
    };
    Sampler {
        wrap_s: wrap(s.wrap_s()),
        wrap_t: wrap(s.wrap_t()),
        mag_filter: match s.mag_filter() {
            Some(MagFilter::Nearest) => Filter::Nearest,
            _ => Filter::Linear,
        },
        min_filter: match s.min_filter() {
            Some(
                MinFilter::Nearest
                | MinFilter::NearestMipmapNearest
                | MinFilter::NearestMipmapLinear,
            ) => Filter::Nearest,
            _ => Filter::Linear,
        },
    }
}

/// The base-colour texture of `material` (None if it has none), its texels
/// decoded from sRGB and multiplied by `factor` (the RGB ρ factor).
pub(crate) fn base_color_texture(
    material: &gltf::Material<'_>,
    factor: [f64; 3],
    buffers: &[gltf::buffer::Data],
    base: Option<&Path>,
) -> Result<Option<Texture>, String> {
    let Some(info) = material.pbr_metallic_roughness().base_color_texture() else {
        return Ok(None);
    };
    let texture = info.texture();
    let image = texture.source();
    let (transform, tex_coord) = match info.texture_transform() {
        Some(t) => {
            let o = t.offset().map(f64::from);
            let s = t.scale().map(f64::from);
            (
                UvTransform {
                    offset: o,
                    rotation: t.rotation().into(),
                    scale: s,
                },
                t.tex_coord().unwrap_or(info.tex_coord()),
            )
        }
        None => (UvTransform::default(), info.tex_coord()),
    };
    let name = image
        .name()
        .map(str::to_owned)
        .or_else(|| match image.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                Some(uri.to_owned())
            }
            _ => None,
        })
        .unwrap_or_else(|| format!("image {}", image.index()));
    let what = format!(
        "texture {} (image {} \"{name}\")",
        texture.index(),
        image.index()
    );
    let bytes = image_bytes(&image, buffers, base).map_err(|m| format!("{what}: {m}"))?;
    let decoded = decode(&bytes).map_err(|m| format!("{what}: {m}"))?;
    let (w, h) = decoded.dimensions();
    Texture::from_srgb8(
        name,
        (w, h),
        decoded.as_raw(),
        factor,
        sampler(&texture.sampler()),
        transform,
        tex_coord,
    )
    .map(Some)
    .ok_or_else(|| {
        format!(
            "{what}: {w} × {h} texels is more than the {MAX_TEXTURE_TEXELS} scanlux accepts; \
             scale the image down"
        )
    })
}

/// The encoded bytes of an image, size-checked before reading.
fn image_bytes(
    image: &gltf::Image<'_>,
    buffers: &[gltf::buffer::Data],
    base: Option<&Path>,
) -> Result<Vec<u8>, String> {
    let too_big = |n: u64| {
        format!(
            "{n} bytes of image data is more than the {MAX_IMAGE_BYTES} scanlux reads; scale the image down"
        )
    };
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let b = view_bytes(&view, buffers)?;
            if b.len() as u64 > MAX_IMAGE_BYTES {
                return Err(too_big(b.len() as u64));
            }
            Ok(b.to_vec())
        }
        gltf::image::Source::Uri { uri, .. } => {
            if uri.len() as u64 > MAX_IMAGE_BYTES * 4 / 3 + 1024 {
                return Err(too_big(uri.len() as u64));
            }
            if !uri.starts_with("data:") {
                let Some(base) = base else {
                    return Err(format!(
                        "external image \"{uri}\" cannot be read from memory; embed it"
                    ));
                };
                if let Ok(m) = std::fs::metadata(base.join(uri))
                    && m.len() > MAX_IMAGE_BYTES
                {
                    return Err(too_big(m.len()));
                }
            }
            gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), base)
                .map(|d| d.0)
                .map_err(|e| format!("cannot read \"{}\": {e}", short(uri)))
        }
    }
}

/// A URI for messages (data URIs cut after their header).
fn short(uri: &str) -> &str {
    match uri.find(',') {
        Some(i) if uri.starts_with("data:") => &uri[..i],
        _ => uri,
    }
}
