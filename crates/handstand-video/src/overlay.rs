//! Pictures a coach checks: a frame with the landmarks found on it, the skeleton, the
//! sagittal chain wrist-shoulder-hip-ankle that the analysis uses, and the landmark model's
//! rotated crop.

use crate::error::VideoError;
use crate::frames::Frame;
use crate::keypoints::FramePose;
use handstand_io::formats::keypoints::choose_side;
use handstand_io::formats::markers::Side;
use std::path::Path;

/// MediaPipe Pose's skeleton: the landmark pairs joined by a bone.
pub const SKELETON: [(usize, usize); 35] = [
    (0, 1),
    (1, 2),
    (2, 3),
    (3, 7),
    (0, 4),
    (4, 5),
    (5, 6),
    (6, 8),
    (9, 10),
    (11, 12),
    (11, 13),
    (13, 15),
    (15, 17),
    (15, 19),
    (15, 21),
    (17, 19),
    (12, 14),
    (14, 16),
    (16, 18),
    (16, 20),
    (16, 22),
    (18, 20),
    (11, 23),
    (12, 24),
    (23, 24),
    (23, 25),
    (24, 26),
    (25, 27),
    (26, 28),
    (27, 29),
    (28, 30),
    (29, 31),
    (30, 32),
    (27, 31),
    (28, 32),
];

/// The chain's landmarks (wrist, shoulder, hip, ankle), right then left.
const CHAIN: [[usize; 4]; 2] = [[16, 12, 24, 28], [15, 11, 23, 27]];

const BONE: [u8; 3] = [255, 255, 255];
const JOINT: [u8; 3] = [0, 200, 255];
const CHAIN_COLOUR: [u8; 3] = [255, 40, 40];
const ROI_COLOUR: [u8; 3] = [60, 255, 60];

/// An RGB8 picture being drawn on.
struct Canvas<'a> {
    width: usize,
    height: usize,
    rgb: &'a mut [u8],
}

impl Canvas<'_> {
    fn dot(&mut self, x: f64, y: f64, radius: f64, colour: [u8; 3]) {
        let r = radius.ceil() as i64;
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        for dy in -r..=r {
            for dx in -r..=r {
                let (px, py) = (cx + dx, cy + dy);
                if ((dx * dx + dy * dy) as f64) <= radius * radius
                    && px >= 0
                    && py >= 0
                    && (px as usize) < self.width
                    && (py as usize) < self.height
                {
                    let i = 3 * (py as usize * self.width + px as usize);
                    self.rgb[i..i + 3].copy_from_slice(&colour);
                }
            }
        }
    }

    /// A line of dots a pixel apart (long lines far outside the picture are cut short).
    fn line(&mut self, a: [f64; 2], b: [f64; 2], radius: f64, colour: [u8; 3]) {
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        if !length.is_finite() {
            return;
        }
        let steps = length.ceil().min(4.0 * (self.width + self.height) as f64) as usize;
        for s in 0..=steps {
            let t = if steps == 0 {
                0.0
            } else {
                s as f64 / steps as f64
            };
            self.dot(
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]),
                radius,
                colour,
            );
        }
    }
}

/// Draws `pose` on `frame`: bones between landmarks seen at `min_confidence` or more, the
/// chain of the side this frame shows best (or the mean of both, as `choose_side` decides),
/// and the crop rectangle, rotated.
pub fn draw(frame: &mut Frame, pose: &FramePose, min_confidence: f64) {
    let scale = (frame.width.max(frame.height) as f64 / 400.0).max(1.0);
    let mut c = Canvas {
        width: frame.width,
        height: frame.height,
        rgb: &mut frame.rgb,
    };
    let [cx, cy, w, h, rotation] = pose.roi;
    let (sin, cos) = rotation.sin_cos();
    let corner = |u: f64, v: f64| {
        let (dx, dy) = (u * w / 2.0, v * h / 2.0);
        [cx + dx * cos - dy * sin, cy + dx * sin + dy * cos]
    };
    let corners = [
        corner(-1.0, -1.0),
        corner(1.0, -1.0),
        corner(1.0, 1.0),
        corner(-1.0, 1.0),
    ];
    for k in 0..4 {
        c.line(corners[k], corners[(k + 1) % 4], scale, ROI_COLOUR);
    }
    let l = &pose.landmarks;
    let seen = |k: usize| l[k][2] >= min_confidence && l[k][0].is_finite() && l[k][1].is_finite();
    for &(a, b) in &SKELETON {
        if seen(a) && seen(b) {
            c.line([l[a][0], l[a][1]], [l[b][0], l[b][1]], scale, BONE);
        }
    }
    for k in (0..33).filter(|&k| seen(k)) {
        c.dot(l[k][0], l[k][1], 2.0 * scale, JOINT);
    }
    if let Some(choice) = choose_side(std::slice::from_ref(l), min_confidence) {
        let point = |j: usize| -> [f64; 2] {
            let [r, le] = [l[CHAIN[0][j]], l[CHAIN[1][j]]];
            match choice.side {
                Side::Right => [r[0], r[1]],
                Side::Left => [le[0], le[1]],
                Side::Mean => [(r[0] + le[0]) / 2.0, (r[1] + le[1]) / 2.0],
            }
        };
        for j in 0..3 {
            c.line(point(j), point(j + 1), 2.0 * scale, CHAIN_COLOUR);
        }
        for j in 0..4 {
            c.dot(point(j)[0], point(j)[1], 4.0 * scale, CHAIN_COLOUR);
        }
    }
}

/// Writes `frame` as a PNG file.
pub fn write_png(frame: &Frame, path: &Path) -> Result<(), VideoError> {
    image::save_buffer(
        path,
        &frame.rgb,
        frame.width as u32,
        frame.height as u32,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| VideoError::new(path, format!("cannot write the overlay picture: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_and_the_crop_are_drawn_where_they_are() {
        let mut frame = Frame {
            index: 0,
            time_s: 0.0,
            width: 100,
            height: 100,
            rgb: vec![0; 100 * 100 * 3],
        };
        // Only the left chain is seen: a vertical line x = 30 from y = 10 to y = 70.
        let mut landmarks = [[f64::NAN, f64::NAN, 0.0]; 33];
        for (j, &k) in CHAIN[1].iter().enumerate() {
            landmarks[k] = [30.0, 10.0 + 20.0 * j as f64, 0.9];
        }
        let pose = FramePose {
            landmarks,
            // A 40 x 20 crop about (50, 50), turned a quarter: 20 wide, 40 high.
            roi: [50.0, 50.0, 40.0, 20.0, std::f64::consts::FRAC_PI_2],
            detected: true,
        };
        draw(&mut frame, &pose, 0.3);
        let at = |x: usize, y: usize| &frame.rgb[3 * (y * 100 + x)..3 * (y * 100 + x) + 3];
        assert_eq!(at(30, 40), CHAIN_COLOUR);
        assert_eq!(
            at(40, 50),
            ROI_COLOUR,
            "the turned crop's left side is at x = 40"
        );
        assert_eq!(at(50, 30), ROI_COLOUR, "its top at y = 30");
        assert_eq!(at(60, 45), ROI_COLOUR, "its right side at x = 60");
        assert_eq!(
            at(70, 45),
            [0, 0, 0],
            "unturned, the right side would be at x = 70"
        );
        assert_eq!(at(80, 80), [0, 0, 0]);
    }
}
