#!/usr/bin/env python3
"""Checks the converted BlazePose ONNX models against the original TFLite models.

On the stored crops in crates/handstand-pose/tests/fixtures/crops/ (frames of the sports2d
demo video, BSD-3), it runs the original .tflite files with PyPI ai-edge-litert (the TFLite
runtime, XNNPACK on CPU) and the committed .onnx files with onnxruntime, and asserts that
every output agrees within TOLERANCE. It also checks the models' sha256 against the pins of
tools/blazepose_to_onnx.py and that the TFLite outputs still match the stored reference
crates/handstand-pose/tests/fixtures/blazepose_reference.json (what the Rust crate's tests
compare tract's outputs with).

Why these tolerances: the converted graph uses the very fp16 weights of the original,
expanded exactly to fp32 (every fp16 value is an fp32 value), and both runtimes compute in
fp32; what differs is only the order of the sums in the convolutions (XNNPACK vs MLAS),
about 1e-7 relative per operation, grown through ~100 layers to ~1e-5 of an output's range
(measured below: at most ~3e-3 px of the 256 px crop). The tolerances sit ~10x above the
measured differences and far below what matters (a landmark 0.02 px off in a 256 px crop is
a 0.1 px error in a 1080p frame). A wrong conversion (a transposed kernel, an off-by-one pad,
a misread sparse index) moves outputs by pixels or whole logits.

Run: python3 tools/check_blazepose_onnx.py            (check; exits 1 on a failure)
     python3 tools/check_blazepose_onnx.py --write-fixtures   (re-make crops and reference)
It creates a venv under target/blazepose-check-venv with PINNED when they are missing; the
TFLite files come from the npm package as in tools/blazepose_to_onnx.py (npm pack or
--package). --write-fixtures also needs ffmpeg and pip (it runs
`pip download --no-deps sports2d==0.8.34` for Sports2D/Demo/demo.mp4).
"""

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
import zipfile

TOOLS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(TOOLS)
sys.path.insert(0, TOOLS)
sys.dont_write_bytecode = True  # no __pycache__ in tools/
import blazepose_to_onnx as conv  # noqa: E402  (standard library only at import)

VENV = os.path.join(REPO, "target", "blazepose-check-venv")
PINNED = ["ai-edge-litert==2.4.1", "onnxruntime==1.32.0", "numpy==2.4.6", "pillow==13.0.0"]
MODELS_DIR = os.path.join(REPO, "crates", "handstand-pose", "models")
FIXTURES = os.path.join(REPO, "crates", "handstand-pose", "tests", "fixtures")
REFERENCE = os.path.join(FIXTURES, "blazepose_reference.json")

SPORTS2D = "sports2d==0.8.34"
WHEEL = "sports2d-0.8.34-py3-none-any.whl"
WHEEL_SHA256 = "733b6db70742636ae9c35d870c22bd416582f579abd5881bee93a14bb0e2655d"
DEMO_SHA256 = "d9a66417185647b112304b57093f0c180f37a768e6a14daca75ca541f3b78039"
DEMO_SIZE = (1768, 994)

# Frames of demo.mp4 (0-based) for the detector crops; "rot180" = the frame turned upside down.
DETECTOR_FRAMES = [(0, False), (80, False), (160, False), (160, True)]
# Landmark crops: (frame, turned upside down first), each around the top detection.
LANDMARK_CROPS = [(0, False), (80, False), (120, False), (160, False), (160, True), (200, False)]
TOP_ANCHORS = 10
TRACKING_STEPS = 3

# Max abs difference allowed between onnxruntime and TFLite (units of each output).
TOLERANCE = {
    "boxes": 0.02,  # px of the 224 px input
    "scores": 0.01,  # logit
    "landmarks_xyz": 0.03,  # px of the 256 px crop
    "landmarks_logits": 0.01,  # visibility and presence logits
    "pose_flag": 1e-4,  # probability
    "heatmap": 0.005,  # logit
    "world_landmarks": 1e-4,  # m
}
# TFLite today against the stored reference: the same runtime and inputs, so only the
# rounding of the stored numbers (7 significant digits) and kernel choice by CPU.
REFERENCE_TOLERANCE = 1e-3


def ensure_packages():
    try:
        from importlib.metadata import version

        import ai_edge_litert  # noqa: F401
        import numpy  # noqa: F401
        import onnxruntime  # noqa: F401
        import PIL  # noqa: F401

        if all(version(p.split("==")[0]) == p.split("==")[1] for p in PINNED):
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


def sha256(data):
    return hashlib.sha256(data).hexdigest()


# ---------------------------------------------------------------- runtimes
class Tflite:
    def __init__(self, data):
        from ai_edge_litert.interpreter import Interpreter

        self.it = Interpreter(model_content=data, num_threads=1)
        self.it.allocate_tensors()

    def run(self, x):
        it = self.it
        it.set_tensor(it.get_input_details()[0]["index"], x)
        it.invoke()
        return {d["name"]: it.get_tensor(d["index"]).copy() for d in it.get_output_details()}


TFLITE_NAMES = {
    "pose_detection": {"boxes": "Identity", "scores": "Identity_1"},
    "landmark": {
        "landmarks": "Identity",
        "pose_flag": "Identity_1",
        "heatmap": "Identity_3",
        "world_landmarks": "Identity_4",
    },
}


class Onnx:
    def __init__(self, path):
        import onnxruntime as ort

        so = ort.SessionOptions()
        so.intra_op_num_threads = 1
        so.inter_op_num_threads = 1
        self.s = ort.InferenceSession(path, so, providers=["CPUExecutionProvider"])

    def run(self, x):
        names = [o.name for o in self.s.get_outputs()]
        return dict(zip(names, self.s.run(None, {"image": x})))

    def time_ms(self, x, n=20):
        import numpy as np

        self.run(x)
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            self.run(x)
            times.append(time.perf_counter() - t0)
        return float(np.median(times)) * 1e3


# ---------------------------------------------------------------- preprocessing
def detector_input(img):
    """RGB uint8 HxWx3 (the stored 224x224 crop) -> [1,224,224,3] in [-1, 1]."""
    import numpy as np

    return (np.asarray(img, dtype=np.float32) / 127.5 - 1.0)[None]


def landmark_input(img):
    """RGB uint8 256x256x3 -> [1,256,256,3] in [0, 1]."""
    import numpy as np

    return (np.asarray(img, dtype=np.float32) / 255.0)[None]


# ---------------------------------------------------------------- fixture making
def ssd_anchors():
    """MediaPipe's pose detector anchors (x, y centres in [0,1]): strides 8, 16, 32 (x3)."""
    anchors = []
    for stride, per_cell in ((8, 2), (16, 2), (32, 6)):
        n = 224 // stride
        for y in range(n):
            for x in range(n):
                anchors += [((x + 0.5) / n, (y + 0.5) / n)] * per_cell
    return anchors


def decode_detections(boxes, scores):
    """Boxes [2254,12] and logits [2254] -> detections (score, box xyxy, 4 keypoints) in [0,1]
    of the 224 input, after MediaPipe's threshold 0.5 and NMS (IoU 0.3; plain, not weighted:
    only used to place the stored crops)."""
    import numpy as np

    anchors = ssd_anchors()
    prob = 1 / (1 + np.exp(-np.clip(scores.astype(np.float64), -100, 100)))
    dets = []
    for i in np.argsort(-prob):
        if prob[i] < 0.5:
            break
        ax, ay = anchors[i]
        b = boxes[i] / 224.0
        cx, cy, w, h = ax + b[0], ay + b[1], b[2], b[3]
        box = (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        kps = [(ax + b[4 + 2 * k], ay + b[5 + 2 * k]) for k in range(4)]
        if all(iou(box, d[1]) < 0.3 for d in dets):
            dets.append((float(prob[i]), box, kps))
    return dets


def iou(a, b):
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def letterbox(frame):
    """Frame (PIL RGB) -> (224x224 PIL image, scale, pad_x, pad_y) as MediaPipe letterboxes."""
    from PIL import Image

    w, h = frame.size
    scale = min(224 / w, 224 / h)
    nw, nh = round(w * scale), round(h * scale)
    out = Image.new("RGB", (224, 224))
    px, py = (224 - nw) // 2, (224 - nh) // 2
    out.paste(frame.resize((nw, nh), Image.BILINEAR), (px, py))
    return out, scale, px, py


def roi_crop(frame, p0, p1):
    """The 256x256 crop of MediaPipe's ROI from two frame points (pixels): centred on p0
    (hip centre), turned so that p0 -> p1 points up, side 2*|p1-p0|*1.25. Returns the crop
    and the map from crop pixels to frame pixels."""
    import math

    from PIL import Image

    (x0, y0), (x1, y1) = p0, p1
    side = 2 * math.hypot(x1 - x0, y1 - y0) * 1.25
    rot = math.pi / 2 - math.atan2(-(y1 - y0), x1 - x0)
    c, s = math.cos(rot), math.sin(rot)
    k = side / 256

    def to_frame(u, v):
        du, dv = (u - 128) * k, (v - 128) * k
        return x0 + c * du - s * dv, y0 + s * du + c * dv

    cx, cy = to_frame(0, 0)
    crop = frame.transform((256, 256), Image.AFFINE, (c * k, -s * k, cx, s * k, c * k, cy), Image.BILINEAR)
    return crop, to_frame


def demo_frames(wanted):
    """{frame index: PIL RGB image} of demo.mp4 from the sports2d wheel (decoded by ffmpeg)."""
    import numpy as np
    from PIL import Image

    cache = os.path.join(REPO, "target", "sports2d")
    wheel = os.path.join(cache, WHEEL)
    if not os.path.exists(wheel):
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "-q", "--no-deps", SPORTS2D, "-d", cache],
            check=True,
        )
    with open(wheel, "rb") as f:
        if sha256(f.read()) != WHEEL_SHA256:
            sys.exit(f"{wheel}: sha256 differs from {WHEEL_SHA256}")
    video = os.path.join(cache, "demo.mp4")
    with zipfile.ZipFile(wheel) as z:
        data = z.read("Sports2D/Demo/demo.mp4")
    if sha256(data) != DEMO_SHA256:
        sys.exit(f"{wheel}:Sports2D/Demo/demo.mp4: sha256 differs from {DEMO_SHA256}")
    with open(video, "wb") as f:
        f.write(data)
    w, h = DEMO_SIZE
    raw = subprocess.run(
        ["ffmpeg", "-v", "error", "-i", video, "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
        check=True,
        capture_output=True,
    ).stdout
    n = len(raw) // (w * h * 3)
    frames = np.frombuffer(raw, dtype=np.uint8)[: n * w * h * 3].reshape(n, h, w, 3)
    return {i: Image.fromarray(frames[i]) for i in wanted}


def write_fixtures(tfl):
    from PIL import Image

    crops_dir = os.path.join(FIXTURES, "crops")
    os.makedirs(crops_dir, exist_ok=True)
    frames = demo_frames(sorted({f for f, _ in DETECTOR_FRAMES} | {f for f, _ in LANDMARK_CROPS}))
    for f, rot in DETECTOR_FRAMES:
        frame = frames[f].transpose(Image.ROTATE_180) if rot else frames[f]
        img, *_ = letterbox(frame)
        img.save(os.path.join(crops_dir, f"detector_f{f:03d}{'_rot180' if rot else ''}.png"))
    for f, rot in LANDMARK_CROPS:
        frame = frames[f].transpose(Image.ROTATE_180) if rot else frames[f]
        img, scale, px, py = letterbox(frame)
        out = tfl["pose_detection"].run(detector_input(img))
        dets = decode_detections(out["Identity"][0], out["Identity_1"][0, :, 0])
        if not dets:
            sys.exit(f"demo.mp4 frame {f}: no detection")
        p0, p1 = [((x * 224 - px) / scale, (y * 224 - py) / scale) for x, y in dets[0][2][:2]]
        crop, to_frame = roi_crop(frame, p0, p1)
        # The detector's angle is coarse (37 degrees off on the small upright walker of frame
        # 80): three tracking steps on the same frame, as MediaPipe's next frames would do,
        # each taking the ROI from the landmark model's auxiliary points 33 (hip centre) and
        # 34 (scale point).
        for _ in range(TRACKING_STEPS):
            lm = tfl["pose_landmark_full"].run(landmark_input(crop))["Identity"].reshape(39, 5)
            crop, to_frame = roi_crop(frame, to_frame(*lm[33, :2]), to_frame(*lm[34, :2]))
        crop.save(os.path.join(crops_dir, f"landmark_f{f:03d}{'_rot180' if rot else ''}.png"))


def reference_entry(model, crop, out):
    """The stored reference numbers of one crop (7 significant digits)."""
    import numpy as np

    def r(a):
        return [float(f"{v:.7g}") for v in np.asarray(a, dtype=np.float64).ravel()]

    if model == "pose_detection":
        scores = out["scores"][0, :, 0]
        top = np.argsort(-scores, kind="stable")[:TOP_ANCHORS]
        return {
            "crop": crop,
            "top_anchors": [int(i) for i in top],
            "scores": r(scores[top]),
            "boxes": [r(out["boxes"][0, i]) for i in top],
        }
    hm = out["heatmap"][0].reshape(64 * 64, 39)
    return {
        "crop": crop,
        "pose_flag": r(out["pose_flag"])[0],
        "landmarks": [r(row) for row in out["landmarks"].reshape(39, 5)],
        "world_landmarks": [r(row) for row in out["world_landmarks"].reshape(39, 3)],
        "heatmap_max": r(hm.max(axis=0)),
        "heatmap_argmax": [int(i) for i in hm.argmax(axis=0)],
        "heatmap_sum": r(hm.astype(np.float64).sum(axis=0)),
    }


# ---------------------------------------------------------------- checks
def compare(name, ref, got):
    """Max abs differences per tolerance key between two output dicts of one model."""
    import numpy as np

    d = {}
    if name == "pose_detection":
        d["boxes"] = np.abs(ref["boxes"] - got["boxes"]).max()
        d["scores"] = np.abs(ref["scores"] - got["scores"]).max()
    else:
        a, b = ref["landmarks"].reshape(39, 5), got["landmarks"].reshape(39, 5)
        d["landmarks_xyz"] = np.abs(a[:, :3] - b[:, :3]).max()
        d["landmarks_logits"] = np.abs(a[:, 3:] - b[:, 3:]).max()
        for k in ("pose_flag", "heatmap", "world_landmarks"):
            d[k] = np.abs(ref[k] - got[k]).max()
    return {k: float(v) for k, v in d.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--package", help=f"path of {conv.TGZ_NAME} (default: npm pack)")
    ap.add_argument("--write-fixtures", action="store_true")
    args = ap.parse_args()
    ensure_packages()
    import numpy as np
    from PIL import Image

    files, _ = conv.fetch_package(args.package)
    sources = {
        "pose_detection": files["pose_detection.tflite"],
        "pose_landmark_full": files["package/pose_landmark_full.tflite"],
        "pose_landmark_lite": files["package/pose_landmark_lite.tflite"],
    }
    failures = []
    for name in sources:
        with open(os.path.join(MODELS_DIR, name + ".onnx"), "rb") as f:
            got = sha256(f.read())
        if got != conv.OUTPUT_SHA256[name + ".onnx"]:
            failures.append(f"{name}.onnx: sha256 {got}, pinned {conv.OUTPUT_SHA256[name + '.onnx']}")
    tfl = {k: Tflite(v) for k, v in sources.items()}
    if args.write_fixtures:
        write_fixtures(tfl)
    crops = sorted(os.listdir(os.path.join(FIXTURES, "crops")))
    stored = None
    if not args.write_fixtures:
        with open(REFERENCE) as f:
            stored = json.load(f)
    reference = {
        "about": (
            "Outputs of MediaPipe's original BlazePose .tflite models (npm @mediapipe/pose "
            f"{conv.NPM_VERSION}, run by ai-edge-litert) on the crops in crops/; written by "
            "tools/check_blazepose_onnx.py --write-fixtures. Format: README.md beside this file."
        ),
        "tolerance": TOLERANCE,
    }
    for name, model in sources.items():
        kind = "pose_detection" if name == "pose_detection" else "landmark"
        prefix = "detector_" if kind == "pose_detection" else "landmark_"
        ort_model = Onnx(os.path.join(MODELS_DIR, name + ".onnx"))
        worst = {}
        entries = []
        for crop in [c for c in crops if c.startswith(prefix)]:
            img = Image.open(os.path.join(FIXTURES, "crops", crop)).convert("RGB")
            x = detector_input(img) if kind == "pose_detection" else landmark_input(img)
            t_out = {k: tfl[name].run(x)[v] for k, v in TFLITE_NAMES[kind].items()}
            o_out = ort_model.run(x)
            for k, v in compare(kind, t_out, o_out).items():
                worst[k] = max(worst.get(k, 0.0), v)
            entries.append(reference_entry(kind, "crops/" + crop, t_out))
        ms = ort_model.time_ms(x)
        print(f"{name}: {len(entries)} crops, onnxruntime {ms:.1f} ms/inference (1 thread)")
        for k, v in worst.items():
            ok = v <= TOLERANCE[k]
            print(f"  {k:18s} max |onnx - tflite| = {v:.3g}  (tolerance {TOLERANCE[k]:g}) {'ok' if ok else 'FAIL'}")
            if not ok:
                failures.append(f"{name}: {k} differs by {v:.3g} > {TOLERANCE[k]:g}")
        reference[name] = entries
        if stored is not None:
            diff = max_json_diff(stored.get(name), entries)
            print(f"  tflite vs stored reference: max diff {diff:.3g}")
            if diff > REFERENCE_TOLERANCE:
                failures.append(f"{name}: tflite differs from {REFERENCE} by {diff:.3g}")
    if args.write_fixtures:
        with open(REFERENCE, "w") as f:
            f.write(compact_json(reference) + "\n")
        print(f"wrote {REFERENCE}")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        print(f"0 passed, {len(failures)} failed")
        sys.exit(1)
    print("3 passed, 0 failed")


def compact_json(obj, indent=""):
    """JSON with every list of numbers on one line (the file stays small and diffable)."""
    inner = indent + " "
    if isinstance(obj, dict):
        items = [f"{inner}{json.dumps(k)}: {compact_json(v, inner)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(obj, list) and any(isinstance(v, (dict, list)) for v in obj):
        return "[\n" + ",\n".join(inner + compact_json(v, inner) for v in obj) + "\n" + indent + "]"
    return json.dumps(obj)


def max_json_diff(a, b):
    """Largest numeric difference between two JSON trees of the same structure (inf if not)."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b)
    if isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        return max((max_json_diff(a[k], b[k]) for k in a), default=0.0)
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return max((max_json_diff(x, y) for x, y in zip(a, b)), default=0.0)
    if isinstance(a, str) and a == b:
        return 0.0
    return float("inf")


if __name__ == "__main__":
    main()
