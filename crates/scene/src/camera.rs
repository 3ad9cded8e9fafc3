//! The pinhole camera: view and projection matrices and the pixel → ray
//! mapping of design §2, implemented once in [`Camera::ndc_from_pixel`].

use scanlux_geom::{Bounds3, DMat4, DVec2, DVec3, DVec4};

use crate::error::SceneError;

/// Default vertical field of view, degrees.
pub const DEFAULT_FOV_Y_DEG: f64 = 50.0;
/// Default image width, pixels.
pub const DEFAULT_WIDTH: u32 = 640;
/// Default image height, pixels.
pub const DEFAULT_HEIGHT: u32 = 480;
/// Largest accepted image side, pixels (a typo guard: 65536² RGB f32 is 48 GiB).
pub const MAX_IMAGE_SIDE: u32 = 65_536;

/// Ratio near/far of the clip planes. Depth is f64 in scanlux, so a wide
/// range costs nothing; 1e-6 puts the near plane at 1 µm for a 1 m far plane.
pub const NEAR_FAR_RATIO: f64 = 1e-6;

/// Smallest accepted sine of the angle between the view direction and `up`:
/// below it (≈0.006°) the camera's roll is undefined in practice.
pub const MIN_UP_SINE: f64 = 1e-4;

/// A ray in world metres; `direction` is unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
}

/// A validated pinhole camera. Right-handed, looking down its −z view axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, metres.
    pub eye: DVec3,
    /// Point looked at, metres.
    pub look_at: DVec3,
    /// Approximate up direction (made orthogonal to the view direction).
    pub up: DVec3,
    /// Vertical field of view, degrees, in (0, 180).
    pub fov_y_deg: f64,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Near clip distance, metres (> 0).
    pub near: f64,
    /// Far clip distance, metres (> near).
    pub far: f64,
}

impl Camera {
    /// A camera, checked: finite values, eye ≠ look_at, `up` not parallel to
    /// the view direction, fov in (0°, 180°), image sides in 1..=65536,
    /// 0 < near < far.
    pub fn new(
        eye: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_y_deg: f64,
        (width, height): (u32, u32),
        (near, far): (f64, f64),
    ) -> Result<Self, SceneError> {
        let bad = |field: &'static str, message: String| Err(SceneError::Camera { field, message });
        if !(eye.is_finite() && look_at.is_finite() && up.is_finite()) {
            return bad(
                if eye.is_finite() {
                    if look_at.is_finite() { "up" } else { "look_at" }
                } else {
                    "eye"
                },
                "eye, look_at and up must be finite numbers".into(),
            );
        }
        let view = look_at - eye;
        if !(view.length() > 0.0) {
            return bad(
                "look_at",
                format!("eye and look_at are the same point {eye}; move one of them"),
            );
        }
        if !(up.length() > 0.0) || view.normalize().cross(up.normalize()).length() < MIN_UP_SINE {
            return bad(
                "up",
                format!(
                    "up {up} is zero or parallel to the view direction {}; give an up vector across it",
                    view.normalize()
                ),
            );
        }
        if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return bad(
                "fov_y_deg",
                format!("fov_y_deg = {fov_y_deg} must lie strictly between 0 and 180"),
            );
        }
        if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return bad(
                if width == 0 || width > MAX_IMAGE_SIDE {
                    "width"
                } else {
                    "height"
                },
                format!(
                    "image size {width}×{height} must have sides between 1 and {MAX_IMAGE_SIDE}"
                ),
            );
        }
        if !(near > 0.0 && far > near && far.is_finite()) {
            return bad(
                "near",
                format!("clip range near = {near}, far = {far} needs 0 < near < far"),
            );
        }
        Ok(Self {
            eye,
            look_at,
            up,
            fov_y_deg,
            width,
            height,
            near,
            far,
        })
    }

    /// Eye and look-at point that frame `bounds`: look at the centre from +z
    /// (and a little above), far enough that the bounding sphere fits both
    /// fields of view. An empty box frames the unit cube at the origin.
    pub fn framing(bounds: Bounds3, fov_y_deg: f64, aspect: f64) -> (DVec3, DVec3) {
        let (center, radius) = if bounds.is_empty() {
            (DVec3::ZERO, 3f64.sqrt() / 2.0)
        } else {
            (bounds.center(), (0.5 * bounds.extent().length()).max(1e-3))
        };
        let half_y = (0.5 * fov_y_deg.to_radians()).clamp(1e-3, 1.5);
        let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
        let half = half_y.min(half_x);
        let distance = radius / half.sin();
        let dir = DVec3::new(0.0, 0.25, 1.0).normalize();
        (center + dir * distance, center)
    }

    /// Clip distances that enclose `bounds` seen from `eye`.
    pub fn clip_range(eye: DVec3, bounds: Bounds3) -> (f64, f64) {
        let far = if bounds.is_empty() {
            1.0
        } else {
            let c = bounds.center();
            ((c - eye).length() + 0.5 * bounds.extent().length()) * 1.01
        }
        .max(1e-3);
        (far * NEAR_FAR_RATIO, far)
    }

    /// Width / height.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// Orthonormal camera basis (right, up, forward) in world space.
    pub fn basis(&self) -> (DVec3, DVec3, DVec3) {
        let forward = (self.look_at - self.eye).normalize();
        let right = forward.cross(self.up).normalize();
        (right, right.cross(forward), forward)
    }

    /// World → view (right-handed, camera looks down −z, y up): rows are
    /// the basis vectors (right, up, −forward), then the eye moved to the
    /// origin.
    pub fn view_from_world(&self) -> DMat4 {
        let (r, u, f) = self.basis();
        DMat4::from_cols(
            DVec4::new(r.x, u.x, -f.x, 0.0),
            DVec4::new(r.y, u.y, -f.y, 0.0),
            DVec4::new(r.z, u.z, -f.z, 0.0),
            DVec4::new(-r.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// View → OpenGL clip space (w = −z_view > 0 in front, NDC x, y, z ∈
    /// [−1, 1], y up, z = −1 on the near plane): the standard `gluPerspective`
    /// matrix with t = tan(fov_y/2).
    pub fn clip_from_view(&self) -> DMat4 {
        let t = (0.5 * self.fov_y_deg.to_radians()).tan();
        let (n, f) = (self.near, self.far);
        DMat4::from_cols(
            DVec4::new(1.0 / (t * self.aspect()), 0.0, 0.0, 0.0),
            DVec4::new(0.0, 1.0 / t, 0.0, 0.0),
            DVec4::new(0.0, 0.0, (f + n) / (n - f), -1.0),
            DVec4::new(0.0, 0.0, 2.0 * f * n / (n - f), 0.0),
        )
    }

    /// World → clip space: the view-projection handed to the rasterizer.
    pub fn clip_from_world(&self) -> DMat4 {
        self.clip_from_view() * self.view_from_world()
    }

    /// NDC of an image point given in pixel units (x right, y down, (0, 0)
    /// the image's top-left corner): x_ndc = 2x/W − 1, y_ndc = 1 − 2y/H.
    /// Pixel (i, j) has its centre at (i + ½, j + ½). This is the only place
    /// the mapping is written.
    pub fn ndc_from_pixel(&self, x: f64, y: f64) -> DVec2 {
        DVec2::new(
            2.0 * x / f64::from(self.width) - 1.0,
            1.0 - 2.0 * y / f64::from(self.height),
        )
    }

    /// The unit world direction through image point (x, y) in pixel units:
    /// view-space (x_ndc·tan(fov/2)·W/H, y_ndc·tan(fov/2), −1), normalised.
    pub fn direction_through(&self, x: f64, y: f64) -> DVec3 {
        let ndc = self.ndc_from_pixel(x, y);
        let t = (0.5 * self.fov_y_deg.to_radians()).tan();
        let (right, up, forward) = self.basis();
        (right * (ndc.x * t * self.aspect()) + up * (ndc.y * t) + forward).normalize()
    }

    /// The primary ray through the centre of pixel (i, j), j = 0 the top row.
    pub fn pixel_ray(&self, i: u32, j: u32) -> Ray {
        Ray {
            origin: self.eye,
            direction: self.direction_through(f64::from(i) + 0.5, f64::from(j) + 0.5),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowed when comparing projected and mapped NDC: products of
    /// a few 4×4 f64 matrices, relative 1e-12.
    const NDC_TOLERANCE: f64 = 1e-12;

    fn cam() -> Camera {
        Camera::new(
            DVec3::new(2.5, 1.5, 6.0),
            DVec3::new(2.5, 1.3, 0.0),
            DVec3::Y,
            50.0,
            (64, 48),
            (0.01, 100.0),
        )
        .unwrap()
    }

    #[test]
    fn pixel_ray_projects_to_pixel_centre_ndc() {
        let c = cam();
        let m = c.clip_from_world();
        for (i, j) in [(0, 0), (63, 0), (0, 47), (31, 24), (63, 47)] {
            let r = c.pixel_ray(i, j);
            let p = m * (r.origin + r.direction * 3.0).extend(1.0);
            assert!(p.w > 0.0);
            let ndc = DVec2::new(p.x / p.w, p.y / p.w);
            let want = DVec2::new(
                (2.0 * (f64::from(i) + 0.5)) / 64.0 - 1.0,
                1.0 - (2.0 * (f64::from(j) + 0.5)) / 48.0,
            );
            assert!(
                (ndc - want).length() < NDC_TOLERANCE,
                "pixel ({i},{j}): {ndc} vs {want}"
            );
        }
    }

    #[test]
    fn top_left_pixel_looks_up_and_left() {
        let c = cam();
        let d = c.pixel_ray(0, 0).direction;
        let (right, up, _) = c.basis();
        assert!(d.dot(right) < 0.0 && d.dot(up) > 0.0);
        // Vertical half-angle of the top row centre is just under fov/2.
        let centre_top = c.direction_through(32.0, 0.0);
        let angle = centre_top
            .angle_between((c.look_at - c.eye).normalize())
            .to_degrees();
        assert!((angle - 25.0).abs() < 1e-9, "{angle}");
    }

    #[test]
    fn degenerate_cameras_are_rejected() {
        let ok = |eye: DVec3, at: DVec3, up: DVec3, fov: f64, wh: (u32, u32)| {
            Camera::new(eye, at, up, fov, wh, (0.1, 10.0)).is_ok()
        };
        assert!(!ok(DVec3::ONE, DVec3::ONE, DVec3::Y, 50.0, (4, 4)));
        assert!(!ok(DVec3::ZERO, DVec3::Y, DVec3::Y, 50.0, (4, 4)));
        assert!(!ok(DVec3::ZERO, DVec3::Z, DVec3::Y, 0.0, (4, 4)));
        assert!(!ok(DVec3::ZERO, DVec3::Z, DVec3::Y, 180.0, (4, 4)));
        assert!(!ok(DVec3::ZERO, DVec3::Z, DVec3::Y, 50.0, (0, 4)));
        assert!(!ok(
            DVec3::new(f64::NAN, 0., 0.),
            DVec3::Z,
            DVec3::Y,
            50.0,
            (4, 4)
        ));
        assert!(ok(DVec3::ZERO, DVec3::Z, DVec3::Y, 50.0, (4, 4)));
    }

    #[test]
    fn framing_sees_every_bounds_corner() {
        let b = Bounds3::from_points([DVec3::ZERO, DVec3::new(5.0, 3.0, 6.0)]);
        let (eye, at) = Camera::framing(b, 50.0, 4.0 / 3.0);
        let (near, far) = Camera::clip_range(eye, b);
        let c = Camera::new(eye, at, DVec3::Y, 50.0, (640, 480), (near, far)).unwrap();
        let m = c.clip_from_world();
        for k in 0..8 {
            let p = DVec3::new(
                if k & 1 == 0 { 0.0 } else { 5.0 },
                if k & 2 == 0 { 0.0 } else { 3.0 },
                if k & 4 == 0 { 0.0 } else { 6.0 },
            );
            let q = m * p.extend(1.0);
            assert!(q.w > 0.0);
            for v in [q.x / q.w, q.y / q.w, q.z / q.w] {
                assert!(v.abs() <= 1.0, "corner {p} at ndc component {v}");
            }
        }
    }
}
