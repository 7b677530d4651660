//! Readers for the files people really have: motion capture, video keypoints, digitizing exports.

pub mod c3d;
pub mod markers;
