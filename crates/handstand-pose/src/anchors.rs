//! The detector's SSD anchors: MediaPipe's `SsdAnchorsCalculator` with the options of
//! `pose_detection_cpu.pbtxt` (the graph `PoseDetectionCpu`).
//!
//! A feature map of stride `s` over the `224 x 224` input has `ceil(224 / s)` cells a side;
//! the anchor centres of cell `(i, j)` are
//! `x = (i + anchor_offset_x) / cells_x`, `y = (j + anchor_offset_y) / cells_y`
//! (normalized to the input). Each layer puts two anchors in every cell: one for the aspect
//! ratio 1 and one for the interpolated scale (`interpolated_scale_aspect_ratio = 1`); layers
//! of equal stride share one feature map, so their anchors are interleaved per cell. With
//! `fixed_anchor_size: true` every anchor is `1 x 1`, so the scales (`min_scale`, `max_scale`)
//! do not enter the decoding and only the centres are kept here.

/// The options of `SsdAnchorsCalculator` in `PoseDetectionCpu`.
pub(crate) struct SsdAnchorOptions {
    pub input_size_px: usize,
    pub strides: &'static [usize],
    pub anchor_offset: f32,
    /// Anchors a layer puts in each cell: aspect ratio 1 and the interpolated scale.
    pub anchors_per_layer_cell: usize,
}

/// `num_layers: 5`, `strides: [8, 16, 32, 32, 32]`, `input_size: 224`, `anchor_offset: 0.5`,
/// `aspect_ratios: [1.0]`, `interpolated_scale_aspect_ratio: 1.0`, `fixed_anchor_size: true`.
pub(crate) const POSE_DETECTION_ANCHORS: SsdAnchorOptions = SsdAnchorOptions {
    input_size_px: 224,
    strides: &[8, 16, 32, 32, 32],
    anchor_offset: 0.5,
    anchors_per_layer_cell: 2,
};

/// An anchor's centre, normalized to the detector's input; its size is 1 (fixed anchor size).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    pub x_center: f32,
    pub y_center: f32,
}

/// The anchors in the order of the detector's output rows.
pub(crate) fn ssd_anchors(options: &SsdAnchorOptions) -> Vec<Anchor> {
    let mut anchors = Vec::new();
    let mut layer = 0;
    while layer < options.strides.len() {
        let stride = options.strides[layer];
        let layers_of_stride = options.strides[layer..]
            .iter()
            .take_while(|&&s| s == stride)
            .count();
        let cells = options.input_size_px.div_ceil(stride);
        let per_cell = layers_of_stride * options.anchors_per_layer_cell;
        for row in 0..cells {
            for column in 0..cells {
                let anchor = Anchor {
                    x_center: (column as f32 + options.anchor_offset) / cells as f32,
                    y_center: (row as f32 + options.anchor_offset) / cells as f32,
                };
                anchors.extend(std::iter::repeat(anchor).take(per_cell));
            }
        }
        layer += layers_of_stride;
    }
    anchors
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_detection_has_2254_anchors_in_three_feature_maps() {
        let anchors = ssd_anchors(&POSE_DETECTION_ANCHORS);
        // 28 x 28 x 2 (stride 8) + 14 x 14 x 2 (stride 16) + 7 x 7 x 6 (three layers of stride 32).
        assert_eq!(anchors.len(), 1568 + 392 + 294);
        assert_eq!(anchors.len(), 2254);
        let first = Anchor {
            x_center: 0.5 / 28.0,
            y_center: 0.5 / 28.0,
        };
        assert_eq!(anchors[0], first);
        assert_eq!(anchors[1], first);
        assert_eq!(
            anchors[2],
            Anchor {
                x_center: 1.5 / 28.0,
                y_center: 0.5 / 28.0
            }
        );
        // The first anchor of the stride-16 map, then the last of the stride-8 map.
        assert_eq!(
            anchors[1568],
            Anchor {
                x_center: 0.5 / 14.0,
                y_center: 0.5 / 14.0
            }
        );
        assert_eq!(
            anchors[1567],
            Anchor {
                x_center: 27.5 / 28.0,
                y_center: 27.5 / 28.0
            }
        );
        // The six anchors of a stride-32 cell share its centre.
        let last = Anchor {
            x_center: 6.5 / 7.0,
            y_center: 6.5 / 7.0,
        };
        assert!(anchors[2254 - 6..].iter().all(|a| *a == last));
        assert_ne!(anchors[2254 - 7], last);
    }
}
