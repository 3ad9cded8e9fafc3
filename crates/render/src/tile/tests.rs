//! Tests of tile files: bands, option checks, the bit-for-bit round trip,
//! errors for truncated or garbled files, and the settings hash.

use super::*;

fn settings() -> TileSettings {
    TileSettings {
        scanlux: "test".into(),
        shading: crate::settings::Shading::Exact,
        tolerance: 0.01,
        ambient: 20.0,
        samples: 1,
        exposure: None,
        width: 5,
        height: 7,
        no_shadows: false,
        light_skip: true,
        indirect_interpolation: 0.0,
        interreflection: None,
        camera: TileCamera {
            eye: [0.1, 0.2, 0.3],
            forward: [0.0, 0.0, -1.0],
            right: [1.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            tan_half_fov: 0.5,
        },
    }
}

fn tile() -> Tile {
    let b = PixelBounds {
        x0: 1,
        x1: 4,
        y0: 2,
        y1: 4,
    };
    let mut f = Frame::new(3, 2);
    for k in 0..6 {
        // Values whose last bits matter: thirds, a subnormal, -0.0.
        f.luminance[k] = [
            k as f64 / 3.0,
            1e3 + k as f64 / 7.0,
            f64::MIN_POSITIVE / 4.0,
        ];
        f.illuminance[k] = if k == 0 { -0.0 } else { 0.1 * k as f64 };
        f.face[k] = (k % 2 == 0).then_some(k as u32);
    }
    Tile::new(b, None, 3, "abc".into(), settings(), f)
}

#[test]
fn bands_cover_every_row_once_with_sizes_differing_by_at_most_one() {
    for h in [1u32, 2, 7, 48, 480, 481] {
        for n in 1..=h.min(20) {
            let mut next = 0;
            let mut sizes = Vec::new();
            for i in 0..n {
                let b = PixelBounds::band(TileIndex { index: i, count: n }, 10, h);
                assert_eq!((b.x0, b.x1), (0, 10));
                assert_eq!(b.y0, next, "h {h} n {n} i {i}");
                assert!(b.y1 > b.y0);
                next = b.y1;
                sizes.push(b.height());
            }
            assert_eq!(next, h);
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "h {h} n {n}: {sizes:?}");
        }
    }
    // 48 rows in 7 bands: ⌊48k/7⌋ = 0, 6, 13, 20, 27, 34, 41, 48.
    let b = PixelBounds::band(TileIndex { index: 2, count: 7 }, 64, 48);
    assert_eq!((b.y0, b.y1), (13, 20));
}

#[test]
fn tile_and_bounds_options_are_checked() {
    assert_eq!(
        TileIndex::parse("2/7", 48).unwrap(),
        TileIndex { index: 2, count: 7 }
    );
    for bad in ["7/7", "1/0", "x/2", "2", "1/49"] {
        assert!(TileIndex::parse(bad, 48).is_err(), "{bad}");
    }
    assert_eq!(
        PixelBounds::parse("0,64,10,20", 64, 48).unwrap(),
        PixelBounds {
            x0: 0,
            x1: 64,
            y0: 10,
            y1: 20
        }
    );
    for bad in ["0,65,0,1", "3,3,0,1", "0,1,2", "0,1,5,4", "a,1,0,1"] {
        assert!(PixelBounds::parse(bad, 64, 48).is_err(), "{bad}");
    }
}

#[test]
fn a_tile_round_trips_bit_for_bit() {
    let t = tile();
    let bytes = t.to_bytes();
    assert_eq!(&bytes[..8], b"SCANTILE");
    let back = Tile::from_bytes(&bytes, Path::new("t.tile")).unwrap();
    assert_eq!(back.header, t.header);
    let bits = |f: &Frame| {
        f.luminance
            .iter()
            .flatten()
            .chain(&f.illuminance)
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&back.frame), bits(&t.frame));
    assert_eq!(back.frame.face, t.frame.face);
    // And through a file.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.tile");
    t.write(&p).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), bytes);
    assert_eq!(Tile::read(&p, 1 << 20).unwrap(), t);
}

fn error_of(bytes: &[u8]) -> String {
    Tile::from_bytes(bytes, Path::new("dir/x.tile"))
        .unwrap_err()
        .to_string()
}

#[test]
fn truncated_or_garbled_files_are_errors_naming_the_file() {
    let bytes = tile().to_bytes();
    let header_end = bytes.len() - 6 * PIXEL_BYTES;
    // Truncated anywhere: in the preamble, the header, the pixels.
    for cut in [0, 5, 15, header_end - 3, header_end, bytes.len() - 1] {
        let e = error_of(&bytes[..cut]);
        assert!(e.starts_with("dir/x.tile: "), "cut {cut}: {e}");
    }
    assert!(error_of(&bytes[..bytes.len() - 1]).contains("truncated"));
    // One pixel bit flipped: the checksum catches it.
    let mut g = bytes.clone();
    g[header_end + 40] ^= 1;
    let e = error_of(&g);
    assert!(
        e.starts_with("dir/x.tile: ") && e.contains("checksum"),
        "{e}"
    );
    // Garbled header, magic, version.
    let mut g = bytes.clone();
    g[PREAMBLE_BYTES + 1] = b'#';
    assert!(error_of(&g).contains("garbled header"));
    let mut g = bytes.clone();
    g[0] = b'X';
    assert!(error_of(&g).contains("not a scanlux tile"));
    let mut g = bytes.clone();
    g[8] = 9;
    assert!(error_of(&g).contains("version 9"));
    // A huge header length does not allocate or panic.
    let mut g = bytes;
    g[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(error_of(&g).contains("truncated or garbled"));
}

#[test]
fn settings_hash_and_differences_see_every_field() {
    let a = settings();
    let mut b = settings();
    assert_eq!(a.sha256(), b.sha256());
    assert_eq!(a.first_difference(&b), None);
    b.tolerance = 0.05;
    assert_ne!(a.sha256(), b.sha256());
    assert_eq!(
        a.first_difference(&b).as_deref(),
        Some("tolerance 0.01 vs 0.05")
    );
    let mut c = settings();
    c.camera.eye[2] = 0.30000000000000004;
    assert_ne!(a.sha256(), c.sha256());
    assert!(a.first_difference(&c).unwrap().starts_with("camera"));
}
