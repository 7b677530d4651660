//! The landmarks of each frame, and the table `handstand keypoints` writes.

use handstand_io::formats::keypoints::{pixel_keypoint_columns, MEDIAPIPE_33};

/// The landmarks found in one frame: per MediaPipe landmark, x and y in pixels of the
/// original frame (origin top left, y down) and the visibility, 0-1.
#[derive(Clone, Debug, PartialEq)]
pub struct FramePose {
    pub landmarks: [[f64; 3]; 33],
    /// The landmark model's crop: centre x, y (px), width, height (px), rotation (rad).
    pub roi: [f64; 5],
    /// Whether the detector ran for this frame (the track was new or lost).
    pub detected: bool,
}

/// One frame of a recording: its time and, if a person was found, the pose.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameKeypoints {
    pub time_s: f64,
    pub pose: Option<FramePose>,
}

/// The keypoints table (docs/VIDEO.md): comment lines starting with `#` (`header`, one
/// per item), then `frame`, `time_s` and, per landmark, `NAME_x_px`, `NAME_y_px`,
/// `NAME_confidence`; empty cells where nobody was found. Numbers are written shortest
/// round-trip (pixels to 0.01 px, times as ffmpeg gave them).
pub fn keypoints_csv(frames: &[FrameKeypoints], header: &[String]) -> String {
    let mut out = String::new();
    for h in header {
        out.push_str("# ");
        out.push_str(h);
        out.push('\n');
    }
    out.push_str("frame,time_s");
    for c in pixel_keypoint_columns() {
        out.push(',');
        out.push_str(&c);
    }
    out.push('\n');
    for (k, f) in frames.iter().enumerate() {
        out.push_str(&format!("{k},{}", f.time_s));
        match &f.pose {
            Some(p) => {
                for l in &p.landmarks {
                    let px = |v: f64| (v * 100.0).round() / 100.0;
                    let c = (l[2] * 1000.0).round() / 1000.0;
                    out.push_str(&format!(",{},{},{c}", px(l[0]), px(l[1])));
                }
            }
            None => out.push_str(&",".repeat(3 * MEDIAPIPE_33.len())),
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use handstand_io::formats::keypoints::parse_pixel_keypoints_csv;
    use std::path::Path;

    /// The pose crate names the landmarks it finds and the io crate the columns it reads;
    /// neither may depend on the other (tract in io, I/O in the model), so the two lists are
    /// held equal here, where both are seen.
    #[test]
    fn the_model_and_the_reader_name_the_landmarks_alike() {
        assert_eq!(
            handstand_pose::LANDMARK_NAMES,
            handstand_io::formats::keypoints::MEDIAPIPE_33
        );
    }

    #[test]
    fn the_table_reads_back_through_handstands_reader() {
        let mut landmarks = [[0.0; 3]; 33];
        for (k, l) in landmarks.iter_mut().enumerate() {
            *l = [10.0 + k as f64 + 0.123, 400.0 - 3.0 * k as f64, 0.9];
        }
        let frames = vec![
            FrameKeypoints {
                time_s: 0.0,
                pose: Some(FramePose {
                    landmarks,
                    roi: [0.0; 5],
                    detected: true,
                }),
            },
            FrameKeypoints {
                time_s: 0.0334,
                pose: None,
            },
        ];
        let text = keypoints_csv(&frames, &["made by a test".into()]);
        assert!(text.starts_with("# made by a test\nframe,time_s,nose_x_px,nose_y_px,nose_confidence,left_eye_inner_x_px"));
        assert!(text.lines().nth(3).unwrap().starts_with("1,0.0334,,,"));
        assert_eq!(text.lines().nth(3).unwrap().split(',').count(), 2 + 99);
        let set = parse_pixel_keypoints_csv(Path::new("k.csv"), &text, None, 0.3).unwrap();
        assert_eq!(set.time_s, vec![0.0, 0.0334]);
        assert_eq!(
            set.points[16][0],
            [26.12, 352.0, 0.0],
            "right wrist, to 0.01 px"
        );
        assert!(set.points[16][1][0].is_nan());
    }
}
