//! Weighted non-maximum suppression: MediaPipe's `NonMaxSuppressionCalculator` with
//! `algorithm: WEIGHTED`, `overlap_type: INTERSECTION_OVER_UNION` and
//! `min_suppression_threshold: 0.3` (`PoseDetectionCpu`).
//!
//! The detections are taken by decreasing score. The best remaining one, `d`, gathers every
//! remaining detection `c` with `IoU(d, c) > 0.3` (itself included); the output keeps `d`'s
//! score and takes the score-weighted mean of the gathered boxes and keypoints,
//! `x = Σ s_c x_c / Σ s_c`. The gathered ones are removed and the loop goes on with the rest.

use crate::detection::Detection;

/// MediaPipe's `min_suppression_threshold` for the pose detector.
pub(crate) const MIN_SUPPRESSION_IOU: f32 = 0.3;

/// Intersection over union of two boxes; 0 when either is empty.
pub(crate) fn intersection_over_union(a: &Detection, b: &Detection) -> f32 {
    let w = (a.xmax.min(b.xmax) - a.xmin.max(b.xmin)).max(0.0);
    let h = (a.ymax.min(b.ymax) - a.ymin.max(b.ymin)).max(0.0);
    let intersection = w * h;
    let union = a.area() + b.area() - intersection;
    if a.area() <= 0.0 || b.area() <= 0.0 || !(union > 0.0) {
        return 0.0;
    }
    intersection / union
}

/// The detections merged by weighted non-maximum suppression, best score first.
pub(crate) fn weighted_non_max_suppression(
    mut detections: Vec<Detection>,
    min_iou: f32,
) -> Vec<Detection> {
    detections.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut merged = Vec::new();
    while let Some(best) = detections.first().copied() {
        let (gathered, rest): (Vec<Detection>, Vec<Detection>) = detections
            .into_iter()
            .partition(|d| *d == best || intersection_over_union(&best, d) > min_iou);
        let total: f32 = gathered.iter().map(|d| d.score).sum();
        let mean = |value: fn(&Detection) -> f32| {
            gathered.iter().map(|d| d.score * value(d)).sum::<f32>() / total
        };
        let mut out = best;
        if total > 0.0 {
            out.xmin = mean(|d| d.xmin);
            out.ymin = mean(|d| d.ymin);
            out.xmax = mean(|d| d.xmax);
            out.ymax = mean(|d| d.ymax);
            for k in 0..out.keypoints.len() {
                for axis in 0..2 {
                    out.keypoints[k][axis] = gathered
                        .iter()
                        .map(|d| d.score * d.keypoints[k][axis])
                        .sum::<f32>()
                        / total;
                }
            }
        }
        merged.push(out);
        detections = rest;
    }
    merged
}

#[cfg(test)]
mod tests {
    use super::*;

    fn detection(score: f32, xmin: f32, ymin: f32, size: f32, keypoint_x: f32) -> Detection {
        Detection {
            score,
            xmin,
            ymin,
            xmax: xmin + size,
            ymax: ymin + size,
            keypoints: [[keypoint_x, 0.5]; 4],
        }
    }

    #[test]
    fn overlap_of_two_shifted_squares() {
        let a = detection(1.0, 0.0, 0.0, 0.2, 0.0);
        let b = detection(1.0, 0.1, 0.0, 0.2, 0.0);
        // Intersection 0.1 x 0.2, union 2 x 0.04 - 0.02.
        assert!((intersection_over_union(&a, &b) - 0.02 / 0.06).abs() < 1e-6);
        assert_eq!(
            intersection_over_union(&a, &detection(1.0, 0.5, 0.5, 0.2, 0.0)),
            0.0
        );
        assert_eq!(
            intersection_over_union(&a, &detection(1.0, 0.0, 0.0, 0.0, 0.0)),
            0.0
        );
    }

    #[test]
    fn overlapping_detections_merge_by_score_weights_and_keep_the_best_score() {
        let detections = vec![
            detection(0.6, 0.1, 0.0, 0.2, 0.4),
            detection(0.9, 0.0, 0.0, 0.2, 0.1),
            // Far away: a second person.
            detection(0.7, 0.6, 0.6, 0.3, 0.8),
            // Overlaps the best by IoU 0.01 / 0.07, below 0.3: kept apart.
            detection(0.8, 0.15, 0.0, 0.2, 0.9),
        ];
        let merged = weighted_non_max_suppression(detections, MIN_SUPPRESSION_IOU);
        assert_eq!(merged.len(), 3, "{merged:?}");
        let first = merged[0];
        assert_eq!(first.score, 0.9);
        // (0.9 * 0.0 + 0.6 * 0.1) / 1.5 and (0.9 * 0.1 + 0.6 * 0.4) / 1.5.
        assert!((first.xmin - 0.04).abs() < 1e-6, "{first:?}");
        assert!((first.xmax - 0.24).abs() < 1e-6);
        assert!((first.keypoints[2][0] - 0.22).abs() < 1e-6);
        assert!((first.keypoints[2][1] - 0.5).abs() < 1e-6);
        // Alone in its group: itself, to rounding.
        let alone = detection(0.8, 0.15, 0.0, 0.2, 0.9);
        assert_eq!(merged[1].score, alone.score);
        for (got, want) in [
            (merged[1].xmin, alone.xmin),
            (merged[1].ymax, alone.ymax),
            (merged[1].keypoints[3][0], 0.9),
        ] {
            assert!((got - want).abs() < 1e-6, "{:?}", merged[1]);
        }
        assert_eq!(merged[2].score, 0.7);
        assert!((merged[2].xmin - 0.6).abs() < 1e-6);
    }
}
