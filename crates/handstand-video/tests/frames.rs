//! The frame reader on recordings the tests make: numbered PNG folders, and (where ffmpeg is
//! installed) videos encoded from them with a variable frame rate and a stored rotation.

use handstand_video::frames::{is_video_input, Frames};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 64 x 48 frame whose red level is `level`: the frames tell themselves apart.
fn write_frame(path: &Path, level: u8) {
    let mut rgb = vec![0u8; 64 * 48 * 3];
    for p in rgb.chunks_mut(3) {
        p[0] = level;
        p[1] = 128;
    }
    image::save_buffer(path, &rgb, 64, 48, image::ExtendedColorType::Rgb8).unwrap();
}

fn all(mut frames: Frames) -> Vec<handstand_video::frames::Frame> {
    let mut out = Vec::new();
    while let Some(f) = frames.next_frame().unwrap() {
        out.push(f);
    }
    out
}

fn has_ffmpeg() -> bool {
    let found = Command::new("ffmpeg").arg("-version").output().is_ok();
    if !found {
        eprintln!("skipped: ffmpeg is not installed (apt-get install ffmpeg)");
    }
    found
}

#[test]
fn a_folder_is_read_in_the_order_of_its_numbers_and_timed_by_them() {
    let dir = scratch("folder_order");
    // Frame 3 is missing: the times keep their places.
    for (n, level) in [(10, 100), (2, 20), (1, 10), (4, 40)] {
        write_frame(&dir.join(format!("frame_{n}.png")), level);
    }
    std::fs::write(dir.join("notes.txt"), "not a frame").unwrap();
    assert!(is_video_input(&dir));
    let frames = all(Frames::open(&dir, Some(10.0)).unwrap());
    let levels: Vec<u8> = frames.iter().map(|f| f.rgb[0]).collect();
    assert_eq!(levels, [10, 20, 40, 100]);
    let times: Vec<f64> = frames.iter().map(|f| f.time_s).collect();
    assert_eq!(times, [0.0, 0.1, 0.3, 0.9]);
    assert_eq!((frames[0].width, frames[0].height), (64, 48));
    let e = Frames::open(&dir, None).err().unwrap();
    assert!(e.to_string().contains("--fps"), "{e}");
    write_frame(&dir.join("frame_002.png"), 1);
    let e = Frames::open(&dir, Some(10.0)).err().unwrap();
    assert!(
        e.to_string().contains("frame number 2 appears twice"),
        "{e}"
    );
}

#[test]
fn an_openpose_folder_is_no_video() {
    let dir = scratch("openpose_pictures");
    write_frame(&dir.join("clip_000000000000_rendered.png"), 1);
    std::fs::write(dir.join("clip_000000000000_keypoints.json"), "{}").unwrap();
    assert!(!is_video_input(&dir));
    assert!(!is_video_input(Path::new("press.csv")));
    assert!(is_video_input(Path::new("press.MOV")));
}

#[test]
fn a_variable_frame_rate_video_keeps_its_presentation_times() {
    if !has_ffmpeg() {
        return;
    }
    let dir = scratch("vfr");
    // Frames held for 1/30 s, then 1/60 s, as a phone records when the light changes
    // (setpts on a 1/600 s time base, kept by the encoder).
    let durations = [
        1.0 / 30.0,
        1.0 / 30.0,
        1.0 / 30.0,
        1.0 / 60.0,
        1.0 / 60.0,
        1.0 / 60.0,
    ];
    for k in 0..durations.len() {
        write_frame(&dir.join(format!("f{k}.png")), 30 * k as u8);
    }
    let video = dir.join("vfr.nut");
    let made = Command::new("ffmpeg")
        .args([
            "-hide_banner",
            "-loglevel",
            "error",
            "-y",
            "-framerate",
            "30",
            "-i",
        ])
        .arg(dir.join("f%d.png"))
        .args([
            "-vf",
            "settb=1/600,setpts=if(lt(N\\,3)\\,N/30\\,0.1+(N-3)/60)/TB",
        ])
        .args([
            "-fps_mode",
            "passthrough",
            "-enc_time_base",
            "1/600",
            "-c:v",
            "ffv1",
        ])
        .arg(&video)
        .status()
        .unwrap();
    assert!(made.success());
    let frames = all(Frames::open(&video, None).unwrap());
    let times: Vec<f64> = frames.iter().map(|f| f.time_s).collect();
    let expected = [0.0, 0.0333, 0.0667, 0.1, 0.1167, 0.1333];
    assert!(times.len() >= 6, "{times:?}");
    for (t, e) in times.iter().zip(expected) {
        assert!((t - e).abs() < 0.002, "{times:?}");
    }
    // Lossless: the pixels are the frames'.
    let levels: Vec<u8> = frames.iter().take(6).map(|f| f.rgb[0]).collect();
    assert_eq!(levels, [0, 30, 60, 90, 120, 150]);
    let e = Frames::open(&video, Some(30.0)).err().unwrap();
    assert!(e.to_string().contains("leave out --fps"), "{e}");
}

#[test]
fn a_stored_rotation_turns_the_frames() {
    if !has_ffmpeg() {
        return;
    }
    let dir = scratch("rotated");
    for k in 0..3 {
        write_frame(&dir.join(format!("f{k}.png")), 50);
    }
    let plain = dir.join("plain.mp4");
    let made = Command::new("ffmpeg")
        .args([
            "-hide_banner",
            "-loglevel",
            "error",
            "-y",
            "-framerate",
            "30",
            "-i",
        ])
        .arg(dir.join("f%d.png"))
        .args(["-pix_fmt", "yuv420p"])
        .arg(&plain)
        .status()
        .unwrap();
    assert!(made.success());
    let rotated = dir.join("rotated.mp4");
    let made = Command::new("ffmpeg")
        .args(["-hide_banner", "-loglevel", "error", "-y", "-i"])
        .arg(&plain)
        .args(["-c", "copy", "-metadata:s:v:0", "rotate=90"])
        .arg(&rotated)
        .status()
        .unwrap();
    assert!(made.success());
    let frames = all(Frames::open(&rotated, None).unwrap());
    assert_eq!(frames.len(), 3);
    assert_eq!((frames[0].width, frames[0].height), (48, 64));
    assert_eq!(frames[0].rgb.len(), 48 * 64 * 3);
    assert!((frames[2].time_s - 2.0 / 30.0).abs() < 1e-6);
}

#[test]
fn a_file_that_is_no_video_fails_with_ffmpegs_reason() {
    if !has_ffmpeg() {
        return;
    }
    let dir = scratch("no_video");
    let file = dir.join("press.mp4");
    std::fs::write(&file, "time,wrist_x\n0,1\n").unwrap();
    let mut frames = Frames::open(&file, None).unwrap();
    let e = frames.prime().unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}: not a video ffmpeg can read", file.display())),
        "{e}"
    );
}
