//! The crop the landmark network sees: MediaPipe's `AlignmentPointsRectsCalculator` followed by
//! `RectTransformationCalculator` (graphs `PoseDetectionToRoi` and `PoseLandmarksToRoi`).
//!
//! From two points in pixels, the centre `c` (the hip centre) and the end `e` (a point above
//! the head, so that `|e - c|` is the radius of the circle round the whole body):
//!
//! - `AlignmentPointsRectsCalculator`: centre `c`, side `2 |e - c|`, and
//!   `rotation = normalize(90° - atan2(-(e_y - c_y), e_x - c_x))` (the image's y points down,
//!   hence the minus: the angle is measured counter-clockwise from the x axis as seen);
//! - `RectTransformationCalculator` with `scale_x = scale_y = 1.25`, `square_long: true`, no
//!   shift: side `1.25 * 2 |e - c|`, square.
//!
//! The crop's normalized point `(u, v)` (`[0, 1]`, y down) lies in the image at
//! `p = c + R(θ) ((u - ½) w, (v - ½) h)` with `R(θ) = [[cos θ, -sin θ], [sin θ, cos θ]]`,
//! which is MediaPipe's `LandmarkProjectionCalculator` done in pixels (so it stays exact on
//! images that are not square).

use crate::Roi;
use std::f32::consts::PI;

/// `rotation_vector_target_angle_degrees: 90`: the body's vector is turned to point up.
const TARGET_ANGLE_RAD: f32 = PI / 2.0;
/// `RectTransformationCalculator`'s `scale_x` and `scale_y` in the pose graphs.
pub(crate) const ROI_SCALE: f32 = 1.25;

/// `angle` brought into (-π, π].
pub(crate) fn normalize_radians(angle: f32) -> f32 {
    angle - 2.0 * PI * ((angle - PI) / (2.0 * PI)).ceil()
}

impl Roi {
    /// The square crop of the body whose hip centre is `center_px` and whose point above the
    /// head is `end_px` (see the module's equations).
    pub fn from_alignment_points(center_px: [f32; 2], end_px: [f32; 2]) -> Roi {
        let dx = end_px[0] - center_px[0];
        let dy = end_px[1] - center_px[1];
        let side_px = 2.0 * dx.hypot(dy) * ROI_SCALE;
        Roi {
            center_x_px: center_px[0],
            center_y_px: center_px[1],
            width_px: side_px,
            height_px: side_px,
            rotation_rad: normalize_radians(TARGET_ANGLE_RAD - (-dy).atan2(dx)),
        }
    }

    /// The point of the image, in pixels, at the crop's normalized point `(u, v)`.
    pub fn to_image_px(&self, u: f32, v: f32) -> [f32; 2] {
        let (sin, cos) = self.rotation_rad.sin_cos();
        let dx = (u - 0.5) * self.width_px;
        let dy = (v - 0.5) * self.height_px;
        [
            self.center_x_px + cos * dx - sin * dy,
            self.center_y_px + sin * dx + cos * dy,
        ]
    }

    /// The crop's normalized point `(u, v)` at the image's point `p` in pixels (the inverse of
    /// [`Roi::to_image_px`]).
    pub fn from_image_px(&self, p: [f32; 2]) -> [f32; 2] {
        let (sin, cos) = self.rotation_rad.sin_cos();
        let dx = p[0] - self.center_x_px;
        let dy = p[1] - self.center_y_px;
        [
            (cos * dx + sin * dy) / self.width_px + 0.5,
            (-sin * dx + cos * dy) / self.height_px + 0.5,
        ]
    }

    /// The crop's corners in the image, in pixels: top left, top right, bottom right, bottom
    /// left as the crop sees them (for drawing it).
    pub fn corners_px(&self) -> [[f32; 2]; 4] {
        [
            self.to_image_px(0.0, 0.0),
            self.to_image_px(1.0, 0.0),
            self.to_image_px(1.0, 1.0),
            self.to_image_px(0.0, 1.0),
        ]
    }

    /// The whole image letterboxed into a square (`ImageToTensorCalculator` with
    /// `keep_aspect_ratio: true` on the full frame, as the detector sees it): the long side,
    /// centred, unrotated.
    pub(crate) fn letterbox(width: usize, height: usize) -> Roi {
        let side_px = width.max(height) as f32;
        Roi {
            center_x_px: width as f32 / 2.0,
            center_y_px: height as f32 / 2.0,
            width_px: side_px,
            height_px: side_px,
            rotation_rad: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32, tolerance: f32) -> bool {
        (a - b).abs() <= tolerance
    }

    #[test]
    fn an_upright_body_is_not_rotated_and_its_crop_is_two_and_a_half_radii() {
        // Head 100 px above the hips (y down).
        let roi = Roi::from_alignment_points([300.0, 400.0], [300.0, 300.0]);
        assert_eq!(roi.rotation_rad, 0.0);
        assert_eq!((roi.width_px, roi.height_px), (250.0, 250.0));
        assert_eq!((roi.center_x_px, roi.center_y_px), (300.0, 400.0));
        // The crop's top centre is 125 px above the hips.
        let top = roi.to_image_px(0.5, 0.0);
        assert!(
            close(top[0], 300.0, 1e-4) && close(top[1], 275.0, 1e-4),
            "{top:?}"
        );
    }

    #[test]
    fn a_body_pointing_down_gives_pi_and_sideways_gives_half_pi() {
        let down = Roi::from_alignment_points([300.0, 400.0], [300.0, 500.0]);
        assert!(close(down.rotation_rad, PI, 1e-6), "{down:?}");
        // Head to the right: the crop's up is turned clockwise on the screen.
        let right = Roi::from_alignment_points([300.0, 400.0], [380.0, 400.0]);
        assert!(close(right.rotation_rad, PI / 2.0, 1e-6), "{right:?}");
        assert_eq!(right.width_px, 200.0);
        let left = Roi::from_alignment_points([300.0, 400.0], [220.0, 400.0]);
        assert!(close(left.rotation_rad, -PI / 2.0, 1e-6), "{left:?}");
        // In each case the crop's top centre lies towards the head, 1.25 radii out.
        for (roi, head) in [
            (down, [300.0, 525.0]),
            (right, [400.0, 400.0]),
            (left, [200.0, 400.0]),
        ] {
            let top = roi.to_image_px(0.5, 0.0);
            assert!(
                close(top[0], head[0], 1e-3) && close(top[1], head[1], 1e-3),
                "{roi:?} {top:?}"
            );
        }
        // A body leaning 45° to the right of up.
        let lean = Roi::from_alignment_points([0.0, 0.0], [1.0, -1.0]);
        assert!(close(lean.rotation_rad, PI / 4.0, 1e-6), "{lean:?}");
    }

    #[test]
    fn the_crop_maps_back_exactly() {
        let roi = Roi {
            center_x_px: 812.5,
            center_y_px: 233.0,
            width_px: 410.0,
            height_px: 410.0,
            rotation_rad: 2.3,
        };
        for (u, v) in [(0.0, 0.0), (1.0, 0.25), (0.3, 0.9), (0.5, 0.5)] {
            let p = roi.to_image_px(u, v);
            let back = roi.from_image_px(p);
            assert!(
                close(back[0], u, 1e-5) && close(back[1], v, 1e-5),
                "{u} {v} {back:?}"
            );
        }
        // The corners are one side apart, and the centre is the centre.
        let c = roi.corners_px();
        assert!(close(
            (c[1][0] - c[0][0]).hypot(c[1][1] - c[0][1]),
            410.0,
            1e-3
        ));
        assert!(close(
            (c[2][0] - c[1][0]).hypot(c[2][1] - c[1][1]),
            410.0,
            1e-3
        ));
        let centre = roi.to_image_px(0.5, 0.5);
        assert!(close(centre[0], 812.5, 1e-4) && close(centre[1], 233.0, 1e-4));
    }

    #[test]
    fn normalizing_keeps_pi_and_wraps_the_rest() {
        assert!(close(normalize_radians(PI), PI, 1e-6));
        assert!(close(normalize_radians(-PI), PI, 1e-6));
        assert!(close(normalize_radians(1.5 * PI), -0.5 * PI, 1e-6));
        assert!(close(normalize_radians(-2.5 * PI), -0.5 * PI, 1e-6));
        assert_eq!(normalize_radians(0.25), 0.25);
    }

    #[test]
    fn the_letterbox_is_the_long_side_centred() {
        let roi = Roi::letterbox(1920, 1080);
        assert_eq!((roi.width_px, roi.height_px), (1920.0, 1920.0));
        let top_left = roi.to_image_px(0.0, 0.0);
        assert_eq!(top_left, [0.0, -420.0]);
    }
}
