//! Base-colour textures of glTF materials (loading side): linear-RGB texels
//! with the sampler's wrap modes and filter and the KHR_texture_transform of
//! the material's texture reference.
//!
//! Texels are stored as reflectance ρ: the image's sRGB values decoded to
//! linear (IEC 61966-2-1) and multiplied by the material's
//! `baseColorFactor` RGB, so [`Texture::sample`] is the ρ the renderer
//! uses. Texture space: `uv` as stored in the mesh (u right, v down, (0, 0)
//! the image's top-left corner, glTF §3.8.4), mapped by the texture
//! transform `uv' = T · R · S · uv` (KHR_texture_transform), then texel
//! (i, j) covers `[i, i+1)/W × [j, j+1)/H`.
//!
//! Sampling uses the magnification filter (nearest or bilinear); the
//! minification filter is recorded but mipmaps are not built: averages over
//! a face come from [`Texture::mean_over_triangle`], which is exact for both
//! filters (the texel function is piecewise constant or piecewise bilinear,
//! integrated over the triangle clipped to each cell).

use std::io::Cursor;

use scanlux_geom::DVec3;
use serde::Serialize;

/// Largest image accepted, texels (width × height): 4096 × 4096. Texels are
/// held as three f32 (12 bytes), so this caps one texture at 192 MiB.
pub const MAX_TEXTURE_TEXELS: u64 = 4096 * 4096;

/// Largest number of texel cells [`Texture::mean_over_triangle`] visits for
/// one triangle: beyond it (a triangle covering many repeats of the image)
/// the average over the whole image is returned, which the exact value
/// approaches as the covered area grows.
pub const MAX_MEAN_CELLS: u64 = 1 << 22;

/// Index of a texture in [`crate::Scene::textures`].
pub type TextureId = u32;

/// The glTF metallic-roughness parameters of a material, as read, and its
/// base-colour texture. The Lambertian part scanlux uses is the glTF BRDF's
/// diffuse lobe: ρ_diffuse = baseColor · (1 − metallic) (glTF 2.0 Appendix
/// B, `c_diff = lerp(baseColor, black, metallic)`); the specular lobe is
/// not rendered.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaterialPbr {
    /// `baseColorFactor` RGB as in the file (linear, each in [0, 1]).
    pub base_color: [f64; 3],
    /// `metallicFactor` in [0, 1] (glTF default 1 when absent).
    pub metallic: f64,
    /// `roughnessFactor` in [0, 1] (recorded; the diffuse part ignores it).
    pub roughness: f64,
    /// `emissiveFactor` × KHR_materials_emissive_strength (relative linear
    /// RGB; glTF gives emission no photometric unit, so scanlux does not
    /// emit it).
    pub emissive: [f64; 3],
    /// The base-colour texture, if any; its texels already hold ρ_diffuse.
    pub texture: Option<TextureId>,
}

/// Largest texel-space coordinate magnitude used as is (2⁵²: beyond it f64
/// has no fractional bits, so position within a texel is meaningless);
/// larger ones are clamped, which keeps the integer texel arithmetic far
/// from overflow.
const MAX_TEXEL_COORDINATE: f64 = 4_503_599_627_370_496.0;

/// How texture coordinates outside [0, 1] wrap (glTF sampler `wrapS`/`wrapT`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Wrap {
    /// 10497 (the default): the image repeats.
    Repeat,
    /// 33071: the edge texels extend.
    ClampToEdge,
    /// 33648: the image repeats mirrored every other period.
    MirroredRepeat,
}

/// Texel filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Filter {
    /// The texel containing the point.
    Nearest,
    /// Bilinear between the four nearest texel centres.
    Linear,
}

/// The glTF sampler as recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Sampler {
    /// Wrap along u.
    pub wrap_s: Wrap,
    /// Wrap along v.
    pub wrap_t: Wrap,
    /// Magnification filter (used by [`Texture::sample`]); glTF leaves the
    /// default to the implementation, scanlux uses `Linear`.
    pub mag_filter: Filter,
    /// Minification filter's base filter (mipmap part not used).
    pub min_filter: Filter,
}

impl Default for Sampler {
    fn default() -> Self {
        Self {
            wrap_s: Wrap::Repeat,
            wrap_t: Wrap::Repeat,
            mag_filter: Filter::Linear,
            min_filter: Filter::Linear,
        }
    }
}

/// KHR_texture_transform: `uv' = T(offset) · R(rotation) · S(scale) · uv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UvTransform {
    /// Translation, texture units.
    pub offset: [f64; 2],
    /// Rotation, radians, counter-clockwise in UV space as the extension
    /// defines it (`u' = cos·u + sin·v`, `v' = −sin·u + cos·v`).
    pub rotation: f64,
    /// Scale.
    pub scale: [f64; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        Self {
            offset: [0.0, 0.0],
            rotation: 0.0,
            scale: [1.0, 1.0],
        }
    }
}

impl UvTransform {
    /// The transformed coordinates.
    pub(crate) fn apply(&self, uv: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.rotation.sin_cos();
        let (x, y) = (uv[0] * self.scale[0], uv[1] * self.scale[1]);
        [
            c * x + s * y + self.offset[0],
            -s * x + c * y + self.offset[1],
        ]
    }
}

/// A base-colour texture: linear ρ per texel (factor applied), sampler,
/// transform and the UV set it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    /// The image's name or URI, for reports.
    pub name: String,
    /// Width, texels.
    pub width: u32,
    /// Height, texels.
    pub height: u32,
    /// Row-major from the top row: linear RGB × baseColorFactor.
    texels: Vec<[f32; 3]>,
    /// Wrap and filters.
    pub sampler: Sampler,
    /// The texture reference's KHR_texture_transform (identity if none).
    pub transform: UvTransform,
    /// The `TEXCOORD_n` set the material names (after the transform's
    /// `texCoord` override).
    pub tex_coord: u32,
}

/// The sRGB electro-optical transfer function (IEC 61966-2-1), [0, 1] → [0, 1].
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl Texture {
    /// A texture from 8-bit sRGB RGB texels (row-major from the top),
    /// decoded to linear and multiplied by `factor`. `None` if the sizes
    /// disagree or exceed [`MAX_TEXTURE_TEXELS`].
    pub fn from_srgb8(
        name: String,
        (width, height): (u32, u32),
        rgb: &[u8],
        factor: [f64; 3],
        sampler: Sampler,
        transform: UvTransform,
        tex_coord: u32,
    ) -> Option<Self> {
        let n = u64::from(width) * u64::from(height);
        if n == 0 || n > MAX_TEXTURE_TEXELS || rgb.len() as u64 != 3 * n {
            return None;
        }
        let lut: Vec<f64> = (0..=255u8)
            .map(|v| srgb_to_linear(f64::from(v) / 255.0))
            .collect();
        let texels = rgb
            .chunks_exact(3)
            .map(|t| [0, 1, 2].map(|c| (lut[usize::from(t[c])] * factor[c]) as f32))
            .collect();
        Some(Self {
            name,
            width,
            height,
            texels,
            sampler,
            transform,
            tex_coord,
        })
    }

    /// Texel (i, j) after wrapping (any integers).
    fn texel(&self, i: i64, j: i64) -> [f64; 3] {
        let x = wrap(i, self.width, self.sampler.wrap_s);
        let y = wrap(j, self.height, self.sampler.wrap_t);
        self.texels[y * self.width as usize + x].map(f64::from)
    }

    /// ρ (linear RGB) at texture coordinate `uv` (before the transform), with
    /// the sampler's wrap and magnification filter.
    pub fn sample(&self, uv: [f64; 2]) -> [f64; 3] {
        let [u, v] = self.transform.apply(uv);
        let limit = |c: f64| {
            if c.is_nan() {
                0.0
            } else {
                c.clamp(-MAX_TEXEL_COORDINATE, MAX_TEXEL_COORDINATE)
            }
        };
        let (x, y) = (
            limit(u * f64::from(self.width)),
            limit(v * f64::from(self.height)),
        );
        match self.sampler.mag_filter {
            Filter::Nearest => self.texel(x.floor() as i64, y.floor() as i64),
            Filter::Linear => {
                let (x, y) = (x - 0.5, y - 0.5);
                let (i, j) = (x.floor(), y.floor());
                let (fx, fy) = (x - i, y - j);
                let (i, j) = (i as i64, j as i64);
                let (a, b) = (self.texel(i, j), self.texel(i + 1, j));
                let (c, d) = (self.texel(i, j + 1), self.texel(i + 1, j + 1));
                [0, 1, 2].map(|k| {
                    (1.0 - fy) * ((1.0 - fx) * a[k] + fx * b[k])
                        + fy * ((1.0 - fx) * c[k] + fx * d[k])
                })
            }
        }
    }

    /// The mean of all texels (ρ averaged over one period of the image).
    pub fn mean(&self) -> [f64; 3] {
        let mut s = [0.0; 3];
        for t in &self.texels {
            for k in 0..3 {
                s[k] += f64::from(t[k]);
            }
        }
        s.map(|c| c / self.texels.len() as f64)
    }

    /// The area-weighted average of ρ over a convex polygon of world
    /// vertices `world` (metres) with texture coordinates `uv` (before the
    /// transform, affine over the polygon's plane): the fan of triangles
    /// from the first vertex, each averaged exactly
    /// ([`Texture::mean_over_triangle`]; an affine map keeps area ratios,
    /// so a triangle's UV average is its area average) and weighted by its
    /// world area. `None` when the lists differ in length or the polygon
    /// has no area.
    pub fn mean_over_polygon(&self, world: &[DVec3], uv: &[[f64; 2]]) -> Option<[f64; 3]> {
        if world.len() != uv.len() || world.len() < 3 {
            return None;
        }
        let (mut sum, mut total) = ([0.0; 3], 0.0);
        for k in 1..world.len() - 1 {
            let a = (world[k] - world[0])
                .cross(world[k + 1] - world[0])
                .length()
                / 2.0;
            if a.is_nan() || a <= 0.0 {
                continue;
            }
            let m = self.mean_over_triangle(uv[0], uv[k], uv[k + 1]);
            for c in 0..3 {
                sum[c] += a * m[c];
            }
            total += a;
        }
        (total > 0.0).then(|| sum.map(|s| s / total))
    }

    /// The area-weighted average of ρ over the UV triangle (uv0, uv1, uv2)
    /// (coordinates before the transform), as [`Texture::sample`] defines ρ:
    /// exact (to rounding) for both filters — the triangle is clipped to
    /// every texel cell (nearest) or texel-centre cell (bilinear) it
    /// overlaps and the constant or bilinear texel function integrated over
    /// each piece by its polygon moments. A triangle of zero UV area gives
    /// the sample at its centroid; one overlapping more than
    /// [`MAX_MEAN_CELLS`] cells gives [`Texture::mean`].
    pub fn mean_over_triangle(&self, uv0: [f64; 2], uv1: [f64; 2], uv2: [f64; 2]) -> [f64; 3] {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let linear = self.sampler.mag_filter == Filter::Linear;
        // Texel space; for bilinear, shifted so cell (i, j) spans the texel
        // centres (i, j)..(i+1, j+1).
        let shift = if linear { 0.5 } else { 0.0 };
        let tri: Vec<[f64; 2]> = [uv0, uv1, uv2]
            .iter()
            .map(|&p| {
                let [u, v] = self.transform.apply(p);
                [u * w - shift, v * h - shift]
            })
            .collect();
        let total = polygon_moments(&tri)[0];
        if !(total.abs() > 0.0) || !total.is_finite() {
            let c = [
                (uv0[0] + uv1[0] + uv2[0]) / 3.0,
                (uv0[1] + uv1[1] + uv2[1]) / 3.0,
            ];
            return self.sample(c);
        }
        let lo = |k: usize| {
            tri.iter()
                .map(|p| p[k])
                .fold(f64::INFINITY, f64::min)
                .floor()
        };
        let hi = |k: usize| {
            tri.iter()
                .map(|p| p[k])
                .fold(f64::NEG_INFINITY, f64::max)
                .ceil()
        };
        let (i0, i1, j0, j1) = (lo(0), hi(0), lo(1), hi(1));
        let cells = (i1 - i0).max(1.0) * (j1 - j0).max(1.0);
        let far = [i0, i1, j0, j1]
            .iter()
            .any(|c| !(c.abs() <= MAX_TEXEL_COORDINATE));
        if far || !(cells <= MAX_MEAN_CELLS as f64) {
            return self.mean();
        }
        let (i0, i1, j0, j1) = (i0 as i64, i1 as i64, j0 as i64, j1 as i64);
        let mut sum = [0.0; 3];
        for j in j0..j1.max(j0 + 1) {
            for i in i0..i1.max(i0 + 1) {
                let piece = clip_to_cell(&tri, i as f64, j as f64);
                if piece.len() < 3 {
                    continue;
                }
                // Moments in cell-local coordinates (x, y) ∈ [0, 1]².
                let local: Vec<[f64; 2]> = piece
                    .iter()
                    .map(|p| [p[0] - i as f64, p[1] - j as f64])
                    .collect();
                let [a, mx, my, mxy] = polygon_moments(&local);
                if linear {
                    let (t00, t10) = (self.texel(i, j), self.texel(i + 1, j));
                    let (t01, t11) = (self.texel(i, j + 1), self.texel(i + 1, j + 1));
                    for k in 0..3 {
                        // f = t00 (1−x)(1−y) + t10 x(1−y) + t01 (1−x) y + t11 x y
                        sum[k] += t00[k] * (a - mx - my + mxy)
                            + t10[k] * (mx - mxy)
                            + t01[k] * (my - mxy)
                            + t11[k] * mxy;
                    }
                } else {
                    let t = self.texel(i, j);
                    for k in 0..3 {
                        sum[k] += t[k] * a;
                    }
                }
            }
        }
        sum.map(|s| s / total)
    }
}

/// Texel index of integer coordinate `i` on an axis of `n` texels.
fn wrap(i: i64, n: u32, mode: Wrap) -> usize {
    let n = i64::from(n);
    let r = match mode {
        Wrap::ClampToEdge => i.clamp(0, n - 1),
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::MirroredRepeat => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    r as usize
}

/// Signed area and first moments of a polygon: [∫1, ∫x, ∫y, ∫xy] over it
/// (counter-clockwise positive), by Green's theorem.
fn polygon_moments(p: &[[f64; 2]]) -> [f64; 4] {
    let mut m = [0.0; 4];
    for k in 0..p.len() {
        let [x0, y0] = p[k];
        let [x1, y1] = p[(k + 1) % p.len()];
        let c = x0 * y1 - x1 * y0;
        m[0] += c;
        m[1] += (x0 + x1) * c;
        m[2] += (y0 + y1) * c;
        m[3] += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c;
    }
    [m[0] / 2.0, m[1] / 6.0, m[2] / 6.0, m[3] / 24.0]
}

/// The part of polygon `p` inside the unit cell [i, i+1] × [j, j+1]
/// (Sutherland–Hodgman against the four sides).
fn clip_to_cell(p: &[[f64; 2]], i: f64, j: f64) -> Vec<[f64; 2]> {
    let mut poly = p.to_vec();
    for (axis, bound, keep_above) in [
        (0, i, true),
        (0, i + 1.0, false),
        (1, j, true),
        (1, j + 1.0, false),
    ] {
        if poly.is_empty() {
            break;
        }
        let inside = |q: &[f64; 2]| {
            if keep_above {
                q[axis] >= bound
            } else {
                q[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 2);
        for k in 0..poly.len() {
            let a = poly[k];
            let b = poly[(k + 1) % poly.len()];
            let (ia, ib) = (inside(&a), inside(&b));
            if ia {
                out.push(a);
            }
            if ia != ib {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                let mut q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                q[axis] = bound;
                out.push(q);
            }
        }
        poly = out;
    }
    poly
}

/// Largest image side the decoder accepts, texels (the texel count is also
/// capped by [`MAX_TEXTURE_TEXELS`]).
const MAX_TEXTURE_SIDE: u32 = 16_384;

/// Decoder allocation cap, bytes: a 16-bit RGBA image at
/// [`MAX_TEXTURE_TEXELS`] (8 bytes per texel) and its conversion.
const MAX_DECODE_ALLOC: u64 = 2 * 8 * MAX_TEXTURE_TEXELS;

/// Decodes PNG or JPEG bytes to 8-bit RGB (alpha dropped: surfaces are
/// opaque), within the caps.
pub(crate) fn decode_image(bytes: &[u8]) -> Result<image::RgbImage, String> {
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    limits.max_alloc = Some(MAX_DECODE_ALLOC);
    reader.limits(limits);
    let format = reader.format();
    if !matches!(
        format,
        Some(image::ImageFormat::Png | image::ImageFormat::Jpeg)
    ) {
        return Err(format!(
            "the image is {}, not PNG or JPEG; convert it to PNG",
            format.map_or("of an unknown format".to_owned(), |f| format!("{f:?}"))
        ));
    }
    let img = reader
        .decode()
        .map_err(|e| format!("cannot decode the image ({e}); re-export it as PNG"))?;
    Ok(img.into_rgb8())
}

#[cfg(test)]
mod tests;
