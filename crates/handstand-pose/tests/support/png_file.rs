//! Reading the stored crops (PNG) as RGB8; shared by the integration tests, the benches and
//! the crate's reference tests.

// Each user takes a part of it.
#![allow(dead_code)]

use std::path::PathBuf;

/// The fixtures folder of the crate.
pub fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
}

/// Width, height and RGB8 pixels of the PNG at `relative` under the fixtures folder.
pub fn read_rgb8(relative: &str) -> (usize, usize, Vec<u8>) {
    let path = fixtures().join(relative);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buffer = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buffer)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let channels = info.color_type.samples();
    let (width, height) = (info.width as usize, info.height as usize);
    let mut rgb = Vec::with_capacity(width * height * 3);
    for px in buffer[..width * height * channels].chunks(channels) {
        match channels {
            1 | 2 => rgb.extend_from_slice(&[px[0]; 3]),
            _ => rgb.extend_from_slice(&px[..3]),
        }
    }
    (width, height, rgb)
}
