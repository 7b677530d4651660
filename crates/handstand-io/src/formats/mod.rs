//! Readers for the files people really have: motion capture, video keypoints, digitizing exports.

pub mod c3d;
pub mod joint_centres;
pub mod keypoints;
pub mod kinovea;
pub mod marker_sets;
pub mod markers;
pub mod tracking;
pub mod trc;
