use scanlux_geom::DVec3;
use std::f64::consts::TAU;
use crate::area::{convex_polygon, rotation};
use crate::reference::polygon_illuminance;
use scanlux_photometry::AreaSource;
fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
}
#[test]
fn scratch() {
    let angles = [1.7605871209598376, 4.192039329461332, 4.039812821020918];
    let (ax, ay) = (1.3576113132548324, 0.46478776154165446);
    let ((rt, rp), ra) = ((2.4365281008160995, 3.9060992690045793), 2.6736621054697673);
    let off = [0.4301887445344009, -0.04401941605836787, 0.0];
    let height = 0.5480920224513159;
    let (nt, np) = (0.5395939555919899, 5.492357448950512);
    let rot = rotation(unit(rt, rp), ra);
    let poly = convex_polygon(&angles, ax, ay, rot, DVec3::new(0.3, -0.2, 0.5));
    let normal = rot * DVec3::Z;
    let p = DVec3::new(0.3, -0.2, 0.5) + rot * DVec3::from_array(off).with_z(0.0) + normal * height;
    let n = unit(nt, np);
    let src = AreaSource::new(poly.clone(), 1000.0).unwrap();
    println!("poly = {:?}", poly.iter().map(|v| v.to_array()).collect::<Vec<_>>());
    println!("p = {:?}\nn = {:?}", p.to_array(), n.to_array());
    println!("E = {:.17e}", src.illuminance(p, n));
    for tol in [1e-10, 1e-12, 1e-13] {
        let q = polygon_illuminance(&poly, 1000.0, p, n, tol);
        println!("ref {tol:e}: {:.17e} err {:e} conv {} evals {}", q.value, q.error, q.converged, q.evaluations);
    }
    let _ = TAU;
}
