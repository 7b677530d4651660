//! Frames in: a video file decoded by ffmpeg, or a folder of numbered images.
//!
//! A video's times are the container's presentation timestamps of the frames ffmpeg hands
//! over (its `showinfo` filter reports each one's `pts_time`), never a nominal rate: phones
//! record a variable frame rate. `-fps_mode passthrough` keeps ffmpeg from dropping or
//! duplicating frames to fit a constant rate. ffmpeg turns frames by the rotation the file
//! stores (phones film upright and store a rotation); the size of each frame is read from
//! `showinfo`, after that rotation, so it always matches the pixels that arrive.

use crate::error::VideoError;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};

/// One decoded frame: RGB8, row-major, `width * height * 3` bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Position in the recording, from 0.
    pub index: usize,
    pub time_s: f64,
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

/// Extensions read as video without asking ffprobe.
pub const VIDEO_EXTENSIONS: [&str; 7] = ["mp4", "mov", "m4v", "webm", "avi", "mkv", "3gp"];

/// Extensions of image frames in a folder.
pub const IMAGE_EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];

/// Extensions of the trial formats (never video).
const TRIAL_EXTENSIONS: [&str; 7] = ["csv", "trc", "c3d", "json", "txt", "tsv", "toml"];

fn has_extension(path: &Path, list: &[&str]) -> bool {
    path.extension()
        .is_some_and(|e| list.iter().any(|x| e.eq_ignore_ascii_case(x)))
}

/// The image files of a folder (PNG or JPEG).
fn image_files(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && has_extension(p, &IMAGE_EXTENSIONS))
                .collect()
        })
        .unwrap_or_default()
}

/// Whether `path` is video input: a file with a video extension, a file of another
/// extension (not a trial format's) in which ffprobe finds a video stream, or a folder that
/// holds PNG or JPEG images and no JSON files (those are OpenPose's).
pub fn is_video_input(path: &Path) -> bool {
    if path.is_dir() {
        // An OpenPose folder may hold its rendered pictures beside its JSON files.
        let has_json = std::fs::read_dir(path).is_ok_and(|entries| {
            entries
                .filter_map(Result::ok)
                .any(|e| has_extension(&e.path(), &["json"]))
        });
        return !has_json && !image_files(path).is_empty();
    }
    if has_extension(path, &VIDEO_EXTENSIONS) {
        return true;
    }
    path.is_file() && !has_extension(path, &TRIAL_EXTENSIONS) && ffprobe_finds_video(path)
}

fn ffprobe_finds_video(path: &Path) -> bool {
    Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=codec_type", "-of", "csv=p=0"])
        .arg(path)
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .is_ok_and(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("video"))
}

/// How to install ffmpeg, for the error when it is missing.
pub const INSTALL_FFMPEG: &str = "install ffmpeg (Debian/Ubuntu: apt-get install ffmpeg; Fedora: dnf install ffmpeg; macOS: brew install ffmpeg; Windows: winget install ffmpeg) so that ffmpeg is on the PATH, or give a folder of numbered PNG/JPEG frames with --fps";

/// Where frames come from: a video or a folder, and the first frame once `prime` read it.
pub struct Frames {
    source: Source,
    primed: Option<Frame>,
}

enum Source {
    Video(VideoFrames),
    Folder(FolderFrames),
}

impl Frames {
    /// Reads the first frame now (it is still the first `next_frame` returns): a file that
    /// is no video fails here, before anything slow starts.
    pub fn prime(&mut self) -> Result<(), VideoError> {
        if self.primed.is_none() {
            self.primed = self.read()?;
        }
        Ok(())
    }

    fn read(&mut self) -> Result<Option<Frame>, VideoError> {
        match &mut self.source {
            Source::Video(v) => v.next_frame(),
            Source::Folder(f) => f.next_frame(),
        }
    }

    /// Opens a video file or a folder of numbered images (`fps` is needed for a folder,
    /// refused for a video, whose container has the times).
    pub fn open(path: &Path, fps: Option<f64>) -> Result<Frames, VideoError> {
        if path.is_dir() {
            let fps = fps.ok_or_else(|| {
                VideoError::new(
                    path,
                    "a folder of image frames has no times: give the frame rate with --fps (e.g. --fps 60)",
                )
            })?;
            if !(fps.is_finite() && fps > 0.0) {
                return Err(VideoError::new(
                    path,
                    format!("the frame rate must be a positive number (got {fps})"),
                ));
            }
            return FolderFrames::open(path, fps).map(|f| Frames {
                source: Source::Folder(f),
                primed: None,
            });
        }
        if fps.is_some() {
            return Err(VideoError::new(
                path,
                "a frame rate does not apply to a video file: its frames carry their own times (leave out --fps)",
            ));
        }
        VideoFrames::open(path).map(|v| Frames {
            source: Source::Video(v),
            primed: None,
        })
    }

    /// The next frame, None at the end.
    pub fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        match self.primed.take() {
            Some(f) => Ok(Some(f)),
            None => self.read(),
        }
    }

    /// How many frames there are, when known before decoding (a folder).
    pub fn len_hint(&self) -> Option<usize> {
        match &self.source {
            Source::Video(v) => v.stated_frames,
            Source::Folder(f) => Some(f.files.len()),
        }
    }
}

/// What ffmpeg's `showinfo` says of a frame: its presentation time and size.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FrameInfo {
    time_s: f64,
    width: usize,
    height: usize,
}

/// A `showinfo` frame line (`[Parsed_showinfo_0 @ ..] n:   0 pts:  0 pts_time:0.0333 ...
/// s:1920x1080 ...`), or None for any other line.
fn parse_showinfo(line: &str) -> Option<Result<FrameInfo, String>> {
    if !line.contains("showinfo") || !line.contains(" n:") {
        return None;
    }
    let field = |key: &str| {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(key))
            .map(str::to_string)
    };
    let time = field("pts_time:");
    let size = field("s:");
    Some(match (time.as_deref().map(str::parse::<f64>), size) {
        (Some(Ok(t)), Some(s)) if t.is_finite() => match s.split_once('x') {
            Some((w, h)) => match (w.parse(), h.parse()) {
                (Ok(width), Ok(height)) => Ok(FrameInfo {
                    time_s: t,
                    width,
                    height,
                }),
                _ => Err(format!("ffmpeg reported a frame size '{s}'")),
            },
            None => Err(format!("ffmpeg reported a frame size '{s}'")),
        },
        (Some(_), _) => Err(format!(
            "the frame has no presentation time (ffmpeg: pts_time:{})",
            time.unwrap_or_default()
        )),
        _ => Err("ffmpeg did not report the frame's time and size".to_string()),
    })
}

/// A video decoded by an ffmpeg subprocess into raw RGB frames.
pub struct VideoFrames {
    path: PathBuf,
    child: Child,
    stdout: ChildStdout,
    infos: Receiver<Result<FrameInfo, String>>,
    /// ffmpeg's other messages, kept to explain a failure.
    log: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
    next_index: usize,
    done: bool,
    /// The frame count the container states (for a progress bar; never for times).
    stated_frames: Option<usize>,
}

/// The number of frames the container states, if ffprobe can tell.
fn stated_frames(path: &Path) -> Option<usize> {
    let out = Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_frames", "-of", "csv=p=0"])
        .arg(path)
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .ok()?;
    String::from_utf8_lossy(&out.stdout).trim().parse().ok()
}

impl VideoFrames {
    fn open(path: &Path) -> Result<VideoFrames, VideoError> {
        if !path.is_file() {
            return Err(VideoError::new(path, "no such file"));
        }
        let mut child = Command::new("ffmpeg")
            .args([
                "-hide_banner",
                "-nostdin",
                "-nostats",
                "-loglevel",
                "info",
                "-i",
            ])
            .arg(path)
            .args([
                "-map",
                "0:v:0",
                "-vf",
                "showinfo",
                "-fps_mode",
                "passthrough",
            ])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                if e.kind() == std::io::ErrorKind::NotFound {
                    VideoError::new(
                        path,
                        format!("ffmpeg is needed to read video: {INSTALL_FFMPEG}"),
                    )
                } else {
                    VideoError::new(path, format!("cannot start ffmpeg: {e}"))
                }
            })?;
        let stdout = child.stdout.take().expect("stdout is piped");
        let stderr = child.stderr.take().expect("stderr is piped");
        let (send, infos) = channel();
        let log = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let keep = log.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                match parse_showinfo(&line) {
                    Some(info) => {
                        if send.send(info).is_err() {
                            return;
                        }
                    }
                    None => {
                        if let Ok(mut l) = keep.lock() {
                            l.push(line);
                        }
                    }
                }
            }
        });
        Ok(VideoFrames {
            path: path.to_path_buf(),
            child,
            stdout,
            infos,
            log,
            next_index: 0,
            done: false,
            stated_frames: stated_frames(path),
        })
    }

    /// ffmpeg's last error lines, or its exit status.
    fn ffmpeg_says(&mut self) -> String {
        let status = self.child.wait();
        let log = self.log.lock().map(|l| l.clone()).unwrap_or_default();
        let said: Vec<&str> = log
            .iter()
            .map(|l| l.trim())
            .filter(|l| {
                !l.is_empty()
                    && !l.starts_with("Input #")
                    && !l.starts_with("Output #")
                    && !l.starts_with("Stream")
                    && !l.starts_with("Metadata")
                    && !l.starts_with("Duration")
                    && !l.starts_with('[')
                    && !l.contains("Press [q]")
            })
            .collect();
        match said.last() {
            Some(l) => (*l).to_string(),
            None => format!(
                "ffmpeg ended with {}",
                status.map_or("an error".into(), |s| s.to_string())
            ),
        }
    }

    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        if self.done {
            return Ok(None);
        }
        let info = match self.infos.recv() {
            Ok(Ok(info)) => info,
            Ok(Err(m)) => {
                self.done = true;
                let _ = self.child.kill();
                return Err(VideoError::new(
                    &self.path,
                    format!("frame {}: {m}", self.next_index),
                ));
            }
            Err(_) => {
                // No more frames: ffmpeg ended. Without any frame, the file was no video.
                self.done = true;
                let status = self.child.wait();
                if self.next_index == 0 {
                    let said = self.ffmpeg_says();
                    return Err(VideoError::new(
                        &self.path,
                        format!(
                            "not a video ffmpeg can read, or one without frames (ffmpeg: {said})"
                        ),
                    ));
                }
                if status.is_ok_and(|s| !s.success()) {
                    let said = self.ffmpeg_says();
                    return Err(VideoError::new(
                        &self.path,
                        format!("ffmpeg stopped after {} frames: {said}", self.next_index),
                    ));
                }
                return Ok(None);
            }
        };
        let mut rgb = vec![0; info.width * info.height * 3];
        if let Err(e) = self.stdout.read_exact(&mut rgb) {
            self.done = true;
            let _ = self.child.kill();
            return Err(VideoError::new(
                &self.path,
                format!("the frame's pixels did not arrive from ffmpeg: {e}"),
            )
            .at_frame(self.next_index, info.time_s));
        }
        let frame = Frame {
            index: self.next_index,
            time_s: info.time_s,
            width: info.width,
            height: info.height,
            rgb,
        };
        self.next_index += 1;
        Ok(Some(frame))
    }
}

impl Drop for VideoFrames {
    fn drop(&mut self) {
        // A reader that stops early (an error downstream) leaves no ffmpeg behind.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The frame number in an image's name: its last run of digits (`frame_0012.png` is 12,
/// `cam2_frame12.png` is 12).
pub fn frame_number(path: &Path) -> Option<u64> {
    let stem = path.file_stem()?.to_string_lossy().to_string();
    let end = stem.rfind(|c: char| c.is_ascii_digit())? + 1;
    let start = stem[..end]
        .rfind(|c: char| !c.is_ascii_digit())
        .map_or(0, |i| i + 1);
    stem[start..end].parse().ok()
}

/// A folder of numbered PNG/JPEG frames, in the order of their numbers, frame number n at
/// (n - first) / fps s: a missing number is a missing frame, not a shift of later times.
pub struct FolderFrames {
    /// (frame number, file), sorted by number.
    files: Vec<(u64, PathBuf)>,
    fps: f64,
    next: usize,
}

impl FolderFrames {
    fn open(dir: &Path, fps: f64) -> Result<FolderFrames, VideoError> {
        let mut files = Vec::new();
        for file in image_files(dir) {
            let n = frame_number(&file).ok_or_else(|| {
                VideoError::new(
                    &file,
                    "an image frame's name needs its frame number (e.g. frame_0012.png)",
                )
            })?;
            files.push((n, file));
        }
        if files.is_empty() {
            return Err(VideoError::new(dir, "no PNG or JPEG frames in the folder"));
        }
        files.sort();
        if let Some(w) = files.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(VideoError::new(
                &w[1].1,
                format!(
                    "frame number {} appears twice ({} too)",
                    w[1].0,
                    w[0].1.display()
                ),
            ));
        }
        Ok(FolderFrames {
            files,
            fps,
            next: 0,
        })
    }

    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        let Some((n, file)) = self.files.get(self.next) else {
            return Ok(None);
        };
        let time_s = (n - self.files[0].0) as f64 / self.fps;
        let index = self.next;
        let image = image::open(file)
            .map_err(|e| {
                VideoError::new(file, format!("not an image that can be read: {e}"))
                    .at_frame(index, time_s)
            })?
            .into_rgb8();
        self.next += 1;
        Ok(Some(Frame {
            index,
            time_s,
            width: image.width() as usize,
            height: image.height() as usize,
            rgb: image.into_raw(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn showinfo_lines_give_time_and_size() {
        let line = "[Parsed_showinfo_0 @ 0x5633] n:  12 pts:  12288 pts_time:1.2       pos:  48 fmt:yuv420p sar:1/1 s:48x64 i:P iskey:1";
        assert_eq!(
            parse_showinfo(line),
            Some(Ok(FrameInfo {
                time_s: 1.2,
                width: 48,
                height: 64
            }))
        );
        assert_eq!(
            parse_showinfo("[Parsed_showinfo_0 @ 0x5633] config in time_base: 1/10240"),
            None
        );
        assert_eq!(parse_showinfo("Stream #0:0: Video: h264"), None);
        let no_time = "[Parsed_showinfo_0 @ 0x1] n:   0 pts:NOPTS pts_time:NOPTS pos: 1 s:4x4";
        assert!(parse_showinfo(no_time)
            .unwrap()
            .unwrap_err()
            .contains("NOPTS"));
    }

    #[test]
    fn frame_numbers_are_the_last_digits() {
        assert_eq!(frame_number(Path::new("a/frame_0012.png")), Some(12));
        assert_eq!(frame_number(Path::new("cam2_frame7.jpg")), Some(7));
        assert_eq!(frame_number(Path::new("img10x.png")), Some(10));
        assert_eq!(frame_number(Path::new("still.png")), None);
    }
}
