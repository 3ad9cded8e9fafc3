//! The pinhole camera: pixel rays (design §2) and the matching OpenGL-style
//! clip transform for the rasteriser.

use scanlux_geom::{DMat4, DVec3, DVec4};

/// A pinhole camera (metres, degrees, pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Eye position.
    pub eye: DVec3,
    /// Unit viewing direction.
    pub forward: DVec3,
    /// Unit right vector.
    pub right: DVec3,
    /// Unit up vector (orthogonal to forward and right).
    pub up: DVec3,
    /// tan(fov_y / 2).
    pub tan_half_fov: f64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl View {
    /// A camera at `eye` looking at `look_at`; `up` need not be orthogonal to
    /// the view direction but must not be parallel to it (the scene loader
    /// has checked that).
    pub fn new(
        eye: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_y_deg: f64,
        width: u32,
        height: u32,
    ) -> Self {
        let forward = (look_at - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        View {
            eye,
            forward,
            right,
            up,
            tan_half_fov: (fov_y_deg.to_radians() * 0.5).tan(),
            width,
            height,
        }
    }

    /// The same camera at `factor` times the resolution (supersampling).
    pub fn scaled(&self, factor: u32) -> Self {
        View {
            width: self.width * factor,
            height: self.height * factor,
            ..*self
        }
    }

    /// Width over height.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// Direction (not normalised) of the ray through the centre of pixel
    /// (i, j), row 0 at the top: forward + x·right + y·up with
    /// x = (2(i+½)/W − 1)·tan(fov/2)·W/H, y = (1 − 2(j+½)/H)·tan(fov/2).
    pub fn pixel_ray(&self, i: u32, j: u32) -> DVec3 {
        let x = (2.0 * (f64::from(i) + 0.5) / f64::from(self.width) - 1.0)
            * self.tan_half_fov
            * self.aspect();
        let y = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(self.height)) * self.tan_half_fov;
        self.forward + x * self.right + y * self.up
    }

    /// OpenGL-style clip-from-world transform (w > 0 in front of the eye,
    /// NDC y up, z in [−1, 1] between `near` and `far`), consistent with
    /// [`View::pixel_ray`].
    pub fn clip_from_world(&self, near: f64, far: f64) -> DMat4 {
        let (r, u, f, e) = (self.right, self.up, self.forward, self.eye);
        let view = DMat4::from_cols(
            DVec4::new(r.x, u.x, -f.x, 0.0),
            DVec4::new(r.y, u.y, -f.y, 0.0),
            DVec4::new(r.z, u.z, -f.z, 0.0),
            DVec4::new(-r.dot(e), -u.dot(e), f.dot(e), 1.0),
        );
        let sy = 1.0 / self.tan_half_fov;
        let sx = sy / self.aspect();
        let proj = DMat4::from_cols(
            DVec4::new(sx, 0.0, 0.0, 0.0),
            DVec4::new(0.0, sy, 0.0, 0.0),
            DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
            DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
        );
        proj * view
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixel_rays_project_to_their_pixel_centres() {
        let v = View::new(
            DVec3::new(1.0, 2.0, 5.0),
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::Y,
            50.0,
            64,
            48,
        );
        let m = v.clip_from_world(0.1, 100.0);
        for (i, j) in [(0, 0), (63, 47), (10, 30), (32, 24)] {
            let p = v.eye + 3.7 * v.pixel_ray(i, j);
            let c = m * p.extend(1.0);
            assert!(c.w > 0.0);
            let (x, y) = (c.x / c.w, c.y / c.w);
            let px = (x + 1.0) * 0.5 * 64.0;
            let py = (1.0 - y) * 0.5 * 48.0;
            assert!((px - (f64::from(i) + 0.5)).abs() < 1e-9, "{px}");
            assert!((py - (f64::from(j) + 0.5)).abs() < 1e-9, "{py}");
        }
    }
}
