//! The pinhole camera, the one model the loader validates, the renderer
//! projects with and the tests use: its frame, the pixel → ray mapping of
//! design §2 ([`Camera::pixel_ray`]) and the matching OpenGL-style clip
//! transform ([`Camera::clip_from_world`]), each written once, here.

use scanlux_geom::{Bounds3, DMat4, DVec3, DVec4};

use crate::error::SceneError;

/// Default vertical field of view, degrees.
pub const DEFAULT_FOV_Y_DEG: f64 = 50.0;
/// Default image width, pixels.
pub const DEFAULT_WIDTH: u32 = 640;
/// Default image height, pixels.
pub const DEFAULT_HEIGHT: u32 = 480;
/// Largest accepted image side, pixels (a typo guard: 65536² RGB f32 is 48 GiB).
pub const MAX_IMAGE_SIDE: u32 = 65_536;

/// Near clip distance as a fraction of the drawn geometry's diagonal. Depth
/// is f64 in scanlux, so a wide range costs nothing; 1e-4 of a 10 m room is
/// 1 mm, nearer than any camera is placed to a surface it renders.
pub const NEAR_FRACTION: f64 = 1e-4;

/// Smallest accepted sine of the angle between the view direction and `up`:
/// below it (≈0.006°) the camera's roll is undefined in practice.
pub const MIN_UP_SINE: f64 = 1e-4;

/// A validated pinhole camera (metres, degrees, pixels). Right-handed,
/// looking down its −z view axis; the frame (forward, right, up) is derived
/// once, when the camera is made, so every pixel ray uses the same vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye: DVec3,
    look_at: DVec3,
    up_given: DVec3,
    fov_y_deg: f64,
    width: u32,
    height: u32,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half_fov: f64,
}

impl Camera {
    /// A camera, checked: finite values, eye ≠ look_at, `up` not parallel to
    /// the view direction, fov in (0°, 180°), image sides in 1..=65536.
    pub fn new(
        eye: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_y_deg: f64,
        (width, height): (u32, u32),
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
        check_size(width, height)?;
        let forward = view.normalize();
        let right = forward.cross(up).normalize();
        Ok(Self {
            eye,
            look_at,
            up_given: up,
            fov_y_deg,
            width,
            height,
            forward,
            right,
            up: right.cross(forward),
            tan_half_fov: (fov_y_deg.to_radians() * 0.5).tan(),
        })
    }

    /// The same camera with another image size (sides in 1..=65536); the
    /// frame and the vertical field of view stay, the aspect follows.
    pub fn with_size(&self, width: u32, height: u32) -> Result<Self, SceneError> {
        check_size(width, height)?;
        Ok(Self {
            width,
            height,
            ..*self
        })
    }

    /// The sample grid of `factor`² samples per pixel: the same camera at
    /// `factor` times the resolution. Its sides may pass [`MAX_IMAGE_SIDE`]:
    /// it is a grid of samples, not an image (the renderer bounds its memory).
    pub fn supersampled(&self, factor: u32) -> Self {
        Self {
            width: self.width * factor,
            height: self.height * factor,
            ..*self
        }
    }

    /// Eye and look-at point that frame `bounds`: look at the centre from +z
    /// (and a little above), far enough that the bounding sphere fits both
    /// fields of view. An empty box frames the unit cube at the origin.
    pub(crate) fn framing(bounds: Bounds3, fov_y_deg: f64, aspect: f64) -> (DVec3, DVec3) {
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

    /// The clip range, metres, for drawing what lies in `drawn`: near =
    /// [`NEAR_FRACTION`] × the diagonal d, far = the eye's distance to the
    /// centre + 2d, so everything drawn lies nearer than far from any eye.
    /// Nothing drawn gives (1e-4, 2).
    pub fn clip_range(&self, drawn: Bounds3) -> (f64, f64) {
        let (diag, center) = if drawn.is_empty() {
            (1.0, self.eye)
        } else {
            (drawn.extent().length().max(1e-9), drawn.center())
        };
        (
            NEAR_FRACTION * diag,
            (self.eye - center).length() + 2.0 * diag,
        )
    }

    /// Eye position, metres.
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// Point looked at, metres.
    pub fn look_at(&self) -> DVec3 {
        self.look_at
    }

    /// The up direction as given (not orthogonalised; see [`Camera::up`]).
    pub fn up_given(&self) -> DVec3 {
        self.up_given
    }

    /// Vertical field of view, degrees, in (0, 180).
    pub fn fov_y_deg(&self) -> f64 {
        self.fov_y_deg
    }

    /// Image width, pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height, pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Unit viewing direction.
    pub fn forward(&self) -> DVec3 {
        self.forward
    }

    /// Unit right vector, forward × up.
    pub fn right(&self) -> DVec3 {
        self.right
    }

    /// Unit up vector of the frame, right × forward (orthogonal to both).
    pub fn up(&self) -> DVec3 {
        self.up
    }

    /// tan(fov_y / 2).
    pub fn tan_half_fov(&self) -> f64 {
        self.tan_half_fov
    }

    /// Width / height.
    pub(crate) fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// Direction (not normalised) of the ray from the eye through the
    /// centre of pixel (i, j), row 0 at the top: forward + x·right + y·up
    /// with x = (2(i+½)/W − 1)·tan(fov/2)·W/H, y = (1 − 2(j+½)/H)·tan(fov/2).
    /// This is the only place the pixel mapping is written.
    pub fn pixel_ray(&self, i: u32, j: u32) -> DVec3 {
        let x = (2.0 * (f64::from(i) + 0.5) / f64::from(self.width) - 1.0)
            * self.tan_half_fov
            * self.aspect();
        let y = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(self.height)) * self.tan_half_fov;
        self.forward + x * self.right + y * self.up
    }

    /// OpenGL-style clip-from-world transform (w > 0 in front of the eye,
    /// NDC y up, z in [−1, 1] between `near` and `far`, metres), consistent
    /// with [`Camera::pixel_ray`]: the view matrix has rows (right, up,
    /// −forward) and the eye at the origin, then the `gluPerspective` matrix.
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

/// Image sides in 1..=[`MAX_IMAGE_SIDE`].
fn check_size(width: u32, height: u32) -> Result<(), SceneError> {
    if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(SceneError::Camera {
            field: if width == 0 || width > MAX_IMAGE_SIDE {
                "width"
            } else {
                "height"
            },
            message: format!(
                "image size {width}×{height} must have sides between 1 and {MAX_IMAGE_SIDE}"
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off allowed when comparing projected and mapped pixel
    /// positions: products of a few 4×4 f64 matrices, 1e-9 pixel.
    const PIXEL_TOLERANCE: f64 = 1e-9;

    fn cam() -> Camera {
        Camera::new(
            DVec3::new(1.0, 2.0, 5.0),
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::Y,
            50.0,
            (64, 48),
        )
        .unwrap()
    }

    /// The clip transform maps every point of a pixel ray to that pixel's
    /// centre (design §2: x_ndc = 2(i+½)/W − 1, y_ndc = 1 − 2(j+½)/H).
    #[test]
    fn pixel_rays_project_to_their_pixel_centres() {
        let c = cam();
        let m = c.clip_from_world(0.1, 100.0);
        for (i, j) in [(0, 0), (63, 0), (0, 47), (63, 47), (10, 30), (32, 24)] {
            let p = c.eye() + 3.7 * c.pixel_ray(i, j);
            let q = m * p.extend(1.0);
            assert!(q.w > 0.0);
            let px = (q.x / q.w + 1.0) * 0.5 * 64.0;
            let py = (1.0 - q.y / q.w) * 0.5 * 48.0;
            assert!((px - (f64::from(i) + 0.5)).abs() < PIXEL_TOLERANCE, "{px}");
            assert!((py - (f64::from(j) + 0.5)).abs() < PIXEL_TOLERANCE, "{py}");
        }
    }

    /// The top-left pixel looks up and left, and the top row's vertical
    /// slope is (1 − 1/H)·tan(fov/2) from the definition of the mapping.
    #[test]
    fn top_left_pixel_looks_up_and_left() {
        let c = cam();
        let d = c.pixel_ray(0, 0);
        assert!(d.dot(c.right()) < 0.0 && d.dot(c.up()) > 0.0);
        let slope = d.dot(c.up()) / d.dot(c.forward());
        let want = (1.0 - 1.0 / 48.0) * (25f64).to_radians().tan();
        assert!((slope - want).abs() < 1e-12, "{slope} vs {want}");
        for v in [c.forward(), c.right(), c.up()] {
            assert!((v.length() - 1.0).abs() < 1e-12);
        }
        assert!(c.forward().dot(c.up()).abs() < 1e-12);
    }

    #[test]
    fn degenerate_cameras_are_rejected() {
        let ok = |eye: DVec3, at: DVec3, up: DVec3, fov: f64, wh: (u32, u32)| {
            Camera::new(eye, at, up, fov, wh).is_ok()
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
        let c = cam();
        assert!(c.with_size(0, 4).is_err());
        assert!(c.with_size(MAX_IMAGE_SIDE + 1, 4).is_err());
        assert_eq!(c.with_size(8, 4).unwrap().aspect(), 2.0);
    }

    #[test]
    fn framing_and_clip_range_see_every_bounds_corner() {
        let b = Bounds3::from_points([DVec3::ZERO, DVec3::new(5.0, 3.0, 6.0)]);
        let (eye, at) = Camera::framing(b, 50.0, 4.0 / 3.0);
        let c = Camera::new(eye, at, DVec3::Y, 50.0, (640, 480)).unwrap();
        let (near, far) = c.clip_range(b);
        let m = c.clip_from_world(near, far);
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
