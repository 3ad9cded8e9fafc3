//! `scanlux illuminance` with shadows against a brute-force visibility
//! oracle: a square occluder floating over a floor, lit by a point source, a
//! tube and a panel. The oracle samples each source densely and tests every
//! sample's ray against the occluder by hand (no visibility crate), then sums
//! the kernels' integrands.

use std::process::Command;

const OBJ: &str = "\
v -5 0 5\nv 5 0 5\nv 5 0 -5\nv -5 0 -5\n\
v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\n\
f 1 2 3 4\nf 5 6 7 8\n";

const TOML: &str = r#"
[scene]
geometry = "room.obj"

[[light]]
kind = "point"
position = [0.2, 3.0, 0.1]
intensity = 100.0
distribution = "isotropic"

[[light]]
kind = "linear"
from = [-2.0, 2.5, 0.0]
to = [2.0, 2.5, 0.0]
intensity = 50.0

[[light]]
kind = "area"  # counter-clockwise seen from below: lights the floor
vertices = [[-1.0, 2.8, -0.3], [1.0, 2.8, -0.3], [1.0, 2.8, 0.7], [-1.0, 2.8, 0.7]]
luminance = 1000.0
"#;

/// Does the segment p→q cross the occluder square (y = 1, |x|, |z| ≤ 0.5)?
fn blocked(p: [f64; 3], q: [f64; 3]) -> bool {
    if (p[1] - 1.0) * (q[1] - 1.0) >= 0.0 {
        return false;
    }
    let t = (1.0 - p[1]) / (q[1] - p[1]);
    let x = p[0] + t * (q[0] - p[0]);
    let z = p[2] + t * (q[2] - p[2]);
    x.abs() <= 0.5 && z.abs() <= 0.5
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn len(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Per-light lux at floor point `p` (normal +y), by brute force.
fn oracle(p: [f64; 3]) -> [f64; 3] {
    // Point source: visible or not.
    let s = [0.2, 3.0, 0.1];
    let d = sub(s, p);
    let r = len(d);
    let point = if blocked(p, s) {
        0.0
    } else {
        100.0 * d[1] / (r * r * r)
    };
    // Tube: midpoint rule, I sin θ cos β / r² dl.
    let n = 200_000;
    let dl = 4.0 / f64::from(n);
    let mut tube = 0.0;
    for k in 0..n {
        let q = [-2.0 + (f64::from(k) + 0.5) * dl, 2.5, 0.0];
        if blocked(p, q) {
            continue;
        }
        let d = sub(q, p);
        let r = len(d);
        let sin_theta = (d[1] * d[1] + d[2] * d[2]).sqrt() / r; // axis along x
        tube += 50.0 * sin_theta * (d[1] / r) / (r * r) * dl;
    }
    // Panel: midpoint rule, Ls cos θs cos θr / r² dA (source normal −y).
    let m = 1000;
    let (dx, dz) = (2.0 / f64::from(m), 1.0 / f64::from(m));
    let mut panel = 0.0;
    for i in 0..m {
        for j in 0..m {
            let q = [
                -1.0 + (f64::from(i) + 0.5) * dx,
                2.8,
                -0.3 + (f64::from(j) + 0.5) * dz,
            ];
            if blocked(p, q) {
                continue;
            }
            let d = sub(q, p);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let c = d[1] / r2.sqrt();
            panel += 1000.0 * c * c / r2 * dx * dz;
        }
    }
    [point, tube, panel]
}

/// The point source's shadow is exact on both sides.
const POINT_REL_TOL: f64 = 1e-9;
/// Midpoint rule with 200 000 samples on a smooth integrand except where the
/// occluder's shadow edge cuts it: one sample's weight, 5e-6 of the tube.
const TUBE_REL_TOL: f64 = 1e-4;
/// 10⁶ samples; cells cut by the shadow edge (about 1 in 1000 of the rows)
/// can each be off by half their weight.
const PANEL_REL_TOL: f64 = 3e-3;

#[test]
fn shadowed_probes_match_brute_force_visibility() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("room.obj"), OBJ).unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, TOML).unwrap();
    // Under the occluder's centre (umbra of the point and most of the
    // panel), in penumbrae, and in the open.
    let probes = [
        [0.0, 0.0, 0.0],
        [0.3, 0.0, -0.2],
        [0.9, 0.0, 0.3],
        [-1.2, 0.0, 0.1],
        [2.5, 0.0, -1.0],
    ];
    let mut text = String::from("x,y,z,nx,ny,nz\n");
    for p in &probes {
        text += &format!("{},{},{},0,1,0\n", p[0], p[1], p[2]);
    }
    let csv = dir.path().join("p.csv");
    std::fs::write(&csv, text).unwrap();
    let run = |extra: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_scanlux"));
        c.args([
            "illuminance",
            scene.to_str().unwrap(),
            "--points",
            csv.to_str().unwrap(),
            "--per-light",
        ]);
        c.args(extra);
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let rows = |out: &str| -> Vec<Vec<f64>> {
        out.lines()
            .skip(1)
            .map(|l| l.split(',').map(|t| t.parse().unwrap()).collect())
            .collect()
    };
    let shadowed = rows(&run(&[]));
    let open = rows(&run(&["--no-shadows"]));
    let mut in_shadow = 0;
    for (k, p) in probes.iter().enumerate() {
        let want = oracle(*p);
        let got = &shadowed[k];
        for (l, tol) in [POINT_REL_TOL, TUBE_REL_TOL, PANEL_REL_TOL]
            .into_iter()
            .enumerate()
        {
            let (g, w) = (got[7 + l], want[l]);
            let scale = w.abs().max(1e-6 * open[k][7 + l]);
            assert!(
                (g - w).abs() <= tol * scale,
                "probe {p:?} light{l}: {g} vs oracle {w}"
            );
        }
        if got[6] < open[k][6] * (1.0 - 1e-6) {
            in_shadow += 1;
        }
    }
    assert!(
        in_shadow >= 3,
        "the probes should test shadows: {in_shadow} shadowed"
    );
}
