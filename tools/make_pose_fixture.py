#!/usr/bin/env python3
"""Writes the reference keypoints of the sports2d demo video by MediaPipe's own pipeline.

The video: Sports2D/Demo/demo.mp4 of the PyPI wheel sports2d 0.8.34 (BSD-3-Clause), fetched
with `pip download --no-deps` and checked by sha256 (see tools/check_blazepose_onnx.py).
The reference: mediapipe 0.10.21's `solutions.pose` (BlazePose detector + full landmark
model, model_complexity=1, video mode with its tracking, min detection and tracking
confidence 0.5, smooth_landmarks=False so that each row is the model's own output, not
MediaPipe's low-pass filter's), run in a venv under target/mediapipe-venv.

Writes crates/handstand-pose/tests/fixtures/:
- demo_reference.csv          the video upright
- demo_reference_rot90.csv    the video turned 90° clockwise (ffmpeg transpose=1)
- demo_reference_rot180.csv   the video upside down (ffmpeg vflip,hflip)
One row per frame: `frame` (0-based), `time_s` (presentation time), then for each of the 33
BlazePose landmarks NAME_x_px, NAME_y_px (pixels of the frame that MediaPipe saw, i.e. of the
turned video for the rot files; origin top left, y down) and NAME_visibility; the landmark
cells are empty where MediaPipe found no person. Mapping a turned file back to the upright
1768x994 frame (W x H): rot90 (x', y') -> (y', H - x'); rot180 (x', y') -> (W - x', H - y').

Run: python3 tools/make_pose_fixture.py   (needs ffmpeg, ffprobe and pip; about a minute)
"""

import csv
import hashlib
import os
import subprocess
import sys
import zipfile

TOOLS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(TOOLS)
sys.path.insert(0, TOOLS)
sys.dont_write_bytecode = True  # no __pycache__ in tools/
import check_blazepose_onnx as check  # noqa: E402  (standard library only at import)

VENV = os.path.join(REPO, "target", "mediapipe-venv")
PINNED = ["mediapipe==0.10.21"]
OUT = os.path.join(REPO, "crates", "handstand-pose", "tests", "fixtures")
VARIANTS = [("demo_reference.csv", None), ("demo_reference_rot90.csv", "transpose=1"), ("demo_reference_rot180.csv", "vflip,hflip")]
NAMES = [
    "nose", "left_eye_inner", "left_eye", "left_eye_outer", "right_eye_inner", "right_eye",
    "right_eye_outer", "left_ear", "right_ear", "mouth_left", "mouth_right", "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_pinky",
    "right_pinky", "left_index", "right_index", "left_thumb", "right_thumb", "left_hip",
    "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle", "left_heel",
    "right_heel", "left_foot_index", "right_foot_index",
]


def ensure_packages():
    try:
        from importlib.metadata import version

        import mediapipe  # noqa: F401

        if version("mediapipe") == PINNED[0].split("==")[1]:
            return
    except ImportError:
        pass
    py = os.path.join(VENV, "bin", "python")
    if os.path.abspath(sys.executable) == os.path.abspath(py):
        sys.exit(f"the venv {VENV} does not hold {PINNED}: remove it and run again")
    if not os.path.exists(py):
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
    subprocess.run([py, "-m", "pip", "install", "-q", *PINNED], check=True)
    os.execv(py, [py, os.path.abspath(__file__), *sys.argv[1:]])


def demo_video():
    cache = os.path.join(REPO, "target", "sports2d")
    wheel = os.path.join(cache, check.WHEEL)
    if not os.path.exists(wheel):
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "-q", "--no-deps", check.SPORTS2D, "-d", cache],
            check=True,
        )
    with open(wheel, "rb") as f:
        if hashlib.sha256(f.read()).hexdigest() != check.WHEEL_SHA256:
            sys.exit(f"{wheel}: sha256 differs from {check.WHEEL_SHA256}")
    with zipfile.ZipFile(wheel) as z:
        data = z.read("Sports2D/Demo/demo.mp4")
    if hashlib.sha256(data).hexdigest() != check.DEMO_SHA256:
        sys.exit(f"{wheel}:Sports2D/Demo/demo.mp4: sha256 differs from {check.DEMO_SHA256}")
    video = os.path.join(cache, "demo.mp4")
    with open(video, "wb") as f:
        f.write(data)
    return video


def frame_times(video):
    out = subprocess.run(
        ["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
         "frame=best_effort_timestamp_time", "-of", "csv=p=0", video],
        check=True, capture_output=True, text=True,
    ).stdout
    return [float(line.strip().rstrip(",")) for line in out.split()]


def frames(video, vf):
    """Yields RGB frames (numpy HxWx3) of the video through the ffmpeg filter vf."""
    import numpy as np

    w, h = check.DEMO_SIZE
    if vf == "transpose=1":
        w, h = h, w
    cmd = ["ffmpeg", "-v", "error", "-i", video]
    if vf:
        cmd += ["-vf", vf]
    cmd += ["-f", "rawvideo", "-pix_fmt", "rgb24", "-"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE)
    size = w * h * 3
    while True:
        buf = proc.stdout.read(size)
        if len(buf) < size:
            break
        yield np.frombuffer(buf, dtype=np.uint8).reshape(h, w, 3)
    if proc.wait() != 0:
        sys.exit(f"ffmpeg failed on {video} ({vf})")


def main():
    ensure_packages()
    import mediapipe as mp

    video = demo_video()
    times = frame_times(video)
    for name, vf in VARIANTS:
        pose = mp.solutions.pose.Pose(
            static_image_mode=False,
            model_complexity=1,
            smooth_landmarks=False,
            min_detection_confidence=0.5,
            min_tracking_confidence=0.5,
        )
        found = 0
        path = os.path.join(OUT, name)
        with open(path, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["frame", "time_s"] + [f"{n}_{k}" for n in NAMES for k in ("x_px", "y_px", "visibility")])
            for i, img in enumerate(frames(video, vf)):
                h, wd = img.shape[:2]
                r = pose.process(img)
                row = [i, f"{times[i]:.6f}"]
                if r.pose_landmarks is None:
                    row += [""] * (3 * len(NAMES))
                else:
                    found += 1
                    for lm in r.pose_landmarks.landmark:
                        row += [f"{lm.x * wd:.2f}", f"{lm.y * h:.2f}", f"{lm.visibility:.4f}"]
                w.writerow(row)
        pose.close()
        print(f"{path}: {i + 1} frames, a person in {found}")


if __name__ == "__main__":
    main()
