//! Tests of texture sampling: sRGB decoding, wrap modes, filters, the
//! texture transform and exact means over triangles.

use super::*;

/// A 2 × 2 checker: texel values chosen as exact linear values (the
/// sRGB bytes 0 and 255 decode to exactly 0 and 1).
fn checker(filter: Filter, wrap: Wrap) -> Texture {
    let rgb = [255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255];
    let s = Sampler {
        wrap_s: wrap,
        wrap_t: wrap,
        mag_filter: filter,
        min_filter: filter,
    };
    Texture::from_srgb8(
        "c".into(),
        (2, 2),
        &rgb,
        [1.0; 3],
        s,
        UvTransform::default(),
        0,
    )
    .unwrap()
}

#[test]
fn srgb_decoding_matches_the_standard() {
    assert_eq!(srgb_to_linear(0.0), 0.0);
    assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-15);
    // sRGB 0.5 → 0.214041 (IEC 61966-2-1).
    assert!((srgb_to_linear(0.5) - 0.214_041_140_5).abs() < 1e-9);
}

#[test]
fn nearest_sampling_wraps_as_the_sampler_says() {
    let t = checker(Filter::Nearest, Wrap::Repeat);
    assert_eq!(t.sample([0.25, 0.25]), [1.0, 0.0, 0.0]);
    assert_eq!(t.sample([0.75, 0.25]), [0.0, 1.0, 0.0]);
    assert_eq!(t.sample([0.25, 0.75]), [0.0, 0.0, 1.0]);
    assert_eq!(t.sample([1.25, -0.25]), [0.0, 0.0, 1.0], "repeat");
    let c = checker(Filter::Nearest, Wrap::ClampToEdge);
    assert_eq!(c.sample([7.0, 0.1]), [0.0, 1.0, 0.0], "clamp");
    let m = checker(Filter::Nearest, Wrap::MirroredRepeat);
    assert_eq!(m.sample([1.25, 0.25]), [0.0, 1.0, 0.0], "mirrored");
}

#[test]
fn bilinear_sampling_interpolates_between_texel_centres() {
    let t = checker(Filter::Linear, Wrap::Repeat);
    // Texel centres are exact.
    assert_eq!(t.sample([0.25, 0.25]), [1.0, 0.0, 0.0]);
    // Midway between the four centres: their mean.
    let m = t.sample([0.5, 0.5]);
    for (k, v) in [0.5, 0.5, 0.5].iter().enumerate() {
        assert!((m[k] - v).abs() < 1e-12, "{m:?}");
    }
}

#[test]
fn texture_transform_offsets_rotates_and_scales() {
    let mut t = checker(Filter::Nearest, Wrap::Repeat);
    t.transform.offset = [0.5, 0.0];
    assert_eq!(t.sample([0.25, 0.25]), [0.0, 1.0, 0.0]);
    t.transform = UvTransform {
        offset: [0.0, 0.0],
        rotation: std::f64::consts::FRAC_PI_2,
        scale: [1.0, 1.0],
    };
    // (u, v) = (0.25, 0.6) → (v, −u) = (0.6, −0.25) → texel (1, 1) by repeat.
    assert_eq!(t.sample([0.25, 0.6]), [1.0, 1.0, 1.0]);
}

#[test]
fn mean_over_triangle_is_exact_for_nearest_texels() {
    let t = checker(Filter::Nearest, Wrap::Repeat);
    // The whole image as two triangles: each averages its covered parts.
    // Lower-left triangle (0,0),(1,0),(0,1): red fully under it? The
    // diagonal cuts texels (1,0) and (0,1) in half and misses (1,1):
    // areas (of the 0.5 total) red 0.25, green 0.125, blue 0.125.
    let m = t.mean_over_triangle([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]);
    let want = [0.5, 0.25, 0.25];
    for k in 0..3 {
        assert!((m[k] - want[k]).abs() < 1e-12, "{m:?}");
    }
    // A triangle over many periods tends to the image mean.
    let m = t.mean_over_triangle([0.0, 0.0], [40.0, 0.0], [0.0, 40.0]);
    for (k, v) in t.mean().iter().enumerate() {
        assert!((m[k] - v).abs() < 0.02, "{m:?}");
    }
    // Absurd coordinates neither panic nor read out of the image.
    for p in [[1e300, -1e300], [f64::NAN, 0.5], [f64::INFINITY, 0.0]] {
        for f in [Filter::Nearest, Filter::Linear] {
            let t = checker(f, Wrap::Repeat);
            let _ = t.sample(p);
            let _ = t.mean_over_triangle(p, [0.0, 0.0], [1e20, 3.0]);
        }
    }
    // Degenerate: the centroid's sample.
    assert_eq!(
        t.mean_over_triangle([0.1, 0.1], [0.2, 0.2], [0.3, 0.3]),
        [1.0, 0.0, 0.0]
    );
}

#[test]
fn mean_over_triangle_matches_dense_sampling_for_bilinear() {
    let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| (i * 37 % 256) as u8).collect();
    let s = Sampler {
        wrap_s: Wrap::Repeat,
        wrap_t: Wrap::MirroredRepeat,
        mag_filter: Filter::Linear,
        min_filter: Filter::Linear,
    };
    let tr = UvTransform {
        offset: [0.1, 0.2],
        rotation: 0.3,
        scale: [1.5, 0.8],
    };
    let t = Texture::from_srgb8("g".into(), (4, 3), &rgb, [0.9, 0.8, 0.7], s, tr, 0).unwrap();
    let (a, b, c) = ([0.05, 0.1], [1.3, 0.4], [0.2, 1.1]);
    let exact = t.mean_over_triangle(a, b, c);
    // Centroid rule on N² equal sub-triangles of a barycentric grid
    // (second order, so N = 400 is far inside the tolerance).
    let n = 400;
    let mut sum = [0.0; 3];
    let mut count = 0.0;
    let mut add = |u: f64, v: f64| {
        let p = [
            a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]),
            a[1] + u * (b[1] - a[1]) + v * (c[1] - a[1]),
        ];
        let s = t.sample(p);
        for k in 0..3 {
            sum[k] += s[k];
        }
        count += 1.0;
    };
    let nf = n as f64;
    for i in 0..n {
        for j in 0..n - i {
            add((i as f64 + 1.0 / 3.0) / nf, (j as f64 + 1.0 / 3.0) / nf);
            if i + j + 1 < n {
                add((i as f64 + 2.0 / 3.0) / nf, (j as f64 + 2.0 / 3.0) / nf);
            }
        }
    }
    for k in 0..3 {
        let approx = sum[k] / count;
        assert!(
            (exact[k] - approx).abs() < 1e-4,
            "{k}: {exact:?} vs {approx}"
        );
    }
}
