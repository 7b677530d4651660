//! Decoding the detector's output: MediaPipe's `TensorsToDetectionsCalculator` with the options
//! of `PoseDetectionCpu` (`num_coords: 12`, `num_keypoints: 4`, `reverse_output_order: true`,
//! `x_scale = y_scale = w_scale = h_scale = 224`, `sigmoid_score: true`,
//! `score_clipping_thresh: 100`).
//!
//! Row `i` of the regressors, against anchor `(a_x, a_y)` of size 1:
//! `x_c = r_0 / 224 + a_x`, `y_c = r_1 / 224 + a_y`, `w = r_2 / 224`, `h = r_3 / 224`, and
//! keypoint `k`: `(r_{4+2k} / 224 + a_x, r_{5+2k} / 224 + a_y)`, all normalized to the input;
//! its score is `σ(clamp(s_i, -100, 100))`.

use crate::anchors::Anchor;

/// Values per anchor in the regressors: a box (4) and four keypoints (2 each).
pub(crate) const NUM_COORDS: usize = 12;
/// The detector's keypoints: 0 the hip centre, 1 a point above the head (the circle of the
/// whole body: "Vitruvian man"), 2 the shoulder centre, 3 a point above the head on the
/// shoulders' circle.
pub(crate) const NUM_KEYPOINTS: usize = 4;
const SCALE_PX: f32 = 224.0;
const SCORE_CLIPPING: f32 = 100.0;

/// One detected person, normalized to the detector's input (`[0, 1]`, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Detection {
    pub score: f32,
    pub xmin: f32,
    pub ymin: f32,
    pub xmax: f32,
    pub ymax: f32,
    pub keypoints: [[f32; 2]; NUM_KEYPOINTS],
}

impl Detection {
    pub(crate) fn area(&self) -> f32 {
        (self.xmax - self.xmin).max(0.0) * (self.ymax - self.ymin).max(0.0)
    }
}

/// The logistic function.
pub(crate) fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// The detections scoring at least `min_score` (NaN scores are dropped).
pub(crate) fn decode_detections(
    regressors: &[f32],
    scores: &[f32],
    anchors: &[Anchor],
    min_score: f32,
) -> Vec<Detection> {
    let mut detections = Vec::new();
    for ((raw, &logit), anchor) in regressors.chunks_exact(NUM_COORDS).zip(scores).zip(anchors) {
        let score = sigmoid(logit.clamp(-SCORE_CLIPPING, SCORE_CLIPPING));
        if !(score >= min_score) {
            continue;
        }
        let x_center = raw[0] / SCALE_PX + anchor.x_center;
        let y_center = raw[1] / SCALE_PX + anchor.y_center;
        let half_w = raw[2] / SCALE_PX / 2.0;
        let half_h = raw[3] / SCALE_PX / 2.0;
        let mut keypoints = [[0.0; 2]; NUM_KEYPOINTS];
        for (k, keypoint) in keypoints.iter_mut().enumerate() {
            *keypoint = [
                raw[4 + 2 * k] / SCALE_PX + anchor.x_center,
                raw[5 + 2 * k] / SCALE_PX + anchor.y_center,
            ];
        }
        detections.push(Detection {
            score,
            xmin: x_center - half_w,
            ymin: y_center - half_h,
            xmax: x_center + half_w,
            ymax: y_center + half_h,
            keypoints,
        });
    }
    detections
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_decodes_against_its_anchor() {
        let anchors = [
            Anchor {
                x_center: 0.25,
                y_center: 0.75,
            },
            Anchor {
                x_center: 0.5,
                y_center: 0.5,
            },
        ];
        let mut regressors = vec![0.0; 2 * NUM_COORDS];
        regressors[..NUM_COORDS].copy_from_slice(&[
            22.4, -44.8, 112.0, 56.0, 0.0, 22.4, 11.2, -11.2, 0.0, 0.0, 2.24, 4.48,
        ]);
        // The second row scores sigmoid(-1) < 0.5 and is dropped; a NaN would be too.
        let detections = decode_detections(&regressors, &[2.0, -1.0], &anchors, 0.5);
        assert_eq!(detections.len(), 1);
        let d = detections[0];
        assert!((d.score - 0.880_797).abs() < 1e-6);
        let close = |a: f32, b: f32| (a - b).abs() < 1e-6;
        // Centre (0.35, 0.55), size 0.5 x 0.25.
        assert!(close(d.xmin, 0.1) && close(d.xmax, 0.6), "{d:?}");
        assert!(close(d.ymin, 0.425) && close(d.ymax, 0.675), "{d:?}");
        assert!(close(d.keypoints[0][0], 0.25) && close(d.keypoints[0][1], 0.85));
        assert!(close(d.keypoints[1][0], 0.30) && close(d.keypoints[1][1], 0.70));
        assert!(close(d.keypoints[3][0], 0.26) && close(d.keypoints[3][1], 0.77));
        assert!(decode_detections(&regressors, &[f32::NAN, 5.0], &anchors, 0.5).len() == 1);
    }

    #[test]
    fn scores_are_clipped_before_the_sigmoid() {
        let anchors = [Anchor {
            x_center: 0.5,
            y_center: 0.5,
        }];
        let d = decode_detections(&[0.0; NUM_COORDS], &[1e9], &anchors, 0.0);
        assert_eq!(d[0].score, sigmoid(100.0));
        assert!(decode_detections(&[0.0; NUM_COORDS], &[-1e9], &anchors, 1e-30).is_empty());
    }
}
