//! Images for the tests: the stored crops (frames of the Sports2D demo video, BSD-3) read from
//! PNG, pasted into canvases and turned by quarter turns.

// Each test binary uses a part of the helpers.
#![allow(dead_code)]

#[path = "png_file.rs"]
mod png_file;

/// An owned RGB8 image.
#[derive(Clone)]
pub struct Canvas {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Canvas {
    /// A uniform grey canvas.
    pub fn grey(width: usize, height: usize, level: u8) -> Canvas {
        Canvas {
            width,
            height,
            rgb: vec![level; width * height * 3],
        }
    }

    pub fn image(&self) -> handstand_pose::Image<'_> {
        handstand_pose::Image {
            width: self.width,
            height: self.height,
            rgb: &self.rgb,
        }
    }

    /// `other` magnified `zoom` times (nearest pixel), its top left at `(x, y)`.
    pub fn paste(&mut self, other: &Canvas, x: usize, y: usize, zoom: usize) {
        for row in 0..other.height * zoom {
            for col in 0..other.width * zoom {
                let from = ((row / zoom) * other.width + col / zoom) * 3;
                let to = ((y + row) * self.width + x + col) * 3;
                self.rgb[to..to + 3].copy_from_slice(&other.rgb[from..from + 3]);
            }
        }
    }

    /// The canvas turned a quarter turn clockwise on the screen: the pixel at `(x, y)` goes
    /// to `(height - 1 - y, x)`, so the point `(x, y)` (pixel units, corner origin) goes to
    /// `(height - y, x)`.
    pub fn quarter_turn(&self) -> Canvas {
        let mut out = Canvas::grey(self.height, self.width, 0);
        for y in 0..self.height {
            for x in 0..self.width {
                let from = (y * self.width + x) * 3;
                let to = (x * out.width + (self.height - 1 - y)) * 3;
                out.rgb[to..to + 3].copy_from_slice(&self.rgb[from..from + 3]);
            }
        }
        out
    }
}

use png_file::read_rgb8;

/// A stored crop, e.g. `crops/landmark_f120.png`.
pub fn read_png(relative: &str) -> Canvas {
    let (width, height, rgb) = read_rgb8(relative);
    Canvas { width, height, rgb }
}
