//! The network's input tensor from a rotated crop of the image: MediaPipe's
//! `ImageToTensorCalculator` (`border_mode: BORDER_ZERO`, bilinear sampling), written as an
//! affine warp.
//!
//! The output pixel `(i, j)` of a `n x n` tensor samples the image at
//! `p = roi.to_image_px((i + ½) / n, (j + ½) / n)` with bilinear weights between the four
//! nearest pixel centres (pixel `(x, y)` has its centre at `(x + ½, y + ½)`); pixels outside the
//! image are black. The byte value `b` becomes `lo + b (hi - lo) / 255`, so the black border is
//! `lo`, as MediaPipe converts after the warp. The tensor is NHWC, RGB.

use crate::{Image, Roi};

/// Fills `out` (`n * n * 3` values) with the crop `roi` of `image`, values in `[lo, hi]`.
pub(crate) fn warp_to_tensor(
    image: &Image<'_>,
    roi: &Roi,
    n: usize,
    range: [f32; 2],
    out: &mut [f32],
) {
    debug_assert_eq!(out.len(), n * n * 3);
    let [lo, hi] = range;
    let scale = (hi - lo) / 255.0;
    let width = image.width as isize;
    let height = image.height as isize;
    let rgb = image.rgb;
    // The sampling point moves by a fixed step along each output row and column.
    let origin = roi.to_image_px(0.5 / n as f32, 0.5 / n as f32);
    let along_row = roi.to_image_px(1.5 / n as f32, 0.5 / n as f32);
    let along_column = roi.to_image_px(0.5 / n as f32, 1.5 / n as f32);
    let step_i = [along_row[0] - origin[0], along_row[1] - origin[1]];
    let step_j = [along_column[0] - origin[0], along_column[1] - origin[1]];
    for j in 0..n {
        let row = &mut out[j * n * 3..(j + 1) * n * 3];
        for i in 0..n {
            // Pixel-index coordinates: centres at integers.
            let x = origin[0] + i as f32 * step_i[0] + j as f32 * step_j[0] - 0.5;
            let y = origin[1] + i as f32 * step_i[1] + j as f32 * step_j[1] - 0.5;
            let x0 = x.floor();
            let y0 = y.floor();
            let fx = x - x0;
            let fy = y - y0;
            let (x0, y0) = (x0 as isize, y0 as isize);
            let mut sum = [0.0f32; 3];
            for (dy, wy) in [(0, 1.0 - fy), (1, fy)] {
                let yy = y0 + dy;
                if yy < 0 || yy >= height || wy == 0.0 {
                    continue;
                }
                for (dx, wx) in [(0, 1.0 - fx), (1, fx)] {
                    let xx = x0 + dx;
                    if xx < 0 || xx >= width || wx == 0.0 {
                        continue;
                    }
                    let at = ((yy * width + xx) * 3) as usize;
                    let w = wx * wy;
                    sum[0] += w * rgb[at] as f32;
                    sum[1] += w * rgb[at + 1] as f32;
                    sum[2] += w * rgb[at + 2] as f32;
                }
            }
            let px = &mut row[i * 3..i * 3 + 3];
            px[0] = lo + sum[0] * scale;
            px[1] = lo + sum[1] * scale;
            px[2] = lo + sum[2] * scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4 x 2 image whose red is 10 x + 100 y, green 255, blue 0.
    fn ramp() -> Vec<u8> {
        let mut rgb = Vec::new();
        for y in 0..2u8 {
            for x in 0..4u8 {
                rgb.extend_from_slice(&[10 * x + 100 * y, 255, 0]);
            }
        }
        rgb
    }

    #[test]
    fn an_unrotated_crop_of_pixel_size_copies_pixels() {
        let rgb = ramp();
        let image = Image {
            width: 4,
            height: 2,
            rgb: &rgb,
        };
        // A 2 x 2 crop over pixels (1..3, 0..2).
        let roi = Roi {
            center_x_px: 2.0,
            center_y_px: 1.0,
            width_px: 2.0,
            height_px: 2.0,
            rotation_rad: 0.0,
        };
        let mut out = vec![0.0; 12];
        warp_to_tensor(&image, &roi, 2, [0.0, 255.0], &mut out);
        let red: Vec<f32> = out.chunks(3).map(|p| p[0]).collect();
        assert_eq!(red, vec![10.0, 20.0, 110.0, 120.0]);
        assert!(out.chunks(3).all(|p| p[1] == 255.0 && p[2] == 0.0));
    }

    #[test]
    fn half_a_turn_reverses_the_crop_and_the_outside_is_black() {
        let rgb = ramp();
        let image = Image {
            width: 4,
            height: 2,
            rgb: &rgb,
        };
        let roi = Roi {
            center_x_px: 2.0,
            center_y_px: 1.0,
            width_px: 2.0,
            height_px: 2.0,
            rotation_rad: std::f32::consts::PI,
        };
        let mut out = vec![0.0; 12];
        warp_to_tensor(&image, &roi, 2, [-1.0, 1.0], &mut out);
        let red: Vec<f32> = out
            .chunks(3)
            .map(|p| ((p[0] + 1.0) * 127.5).round())
            .collect();
        assert_eq!(red, vec![120.0, 110.0, 20.0, 10.0]);
        // A crop wholly outside the image is the low end of the range.
        let away = Roi {
            center_x_px: 50.0,
            ..roi
        };
        warp_to_tensor(&image, &away, 2, [-1.0, 1.0], &mut out);
        assert!(out.iter().all(|&v| v == -1.0));
    }

    #[test]
    fn between_pixel_centres_the_sample_is_bilinear() {
        let rgb = ramp();
        let image = Image {
            width: 4,
            height: 2,
            rgb: &rgb,
        };
        // One output pixel whose centre is at (1.75, 1.0): between columns 1 and 2 (weights
        // 0.75, 0.25) and halfway between the rows.
        let roi = Roi {
            center_x_px: 1.75,
            center_y_px: 1.0,
            width_px: 1.0,
            height_px: 1.0,
            rotation_rad: 0.0,
        };
        let mut out = vec![0.0; 3];
        warp_to_tensor(&image, &roi, 1, [0.0, 255.0], &mut out);
        assert!(
            (out[0] - (0.75 * 10.0 + 0.25 * 20.0 + 50.0)).abs() < 1e-4,
            "{out:?}"
        );
    }
}
