"""Writes tests/data/messy/: the messy files of issue 7 (point 9), all made from the SYNTHETIC
example press examples/subject1.csv (and examples/subject1.toml, examples/plan.toml).

Every file is SYNTHETIC: it is subject1's model press, re-expressed the way real files go wrong
(other units, rounded or jittered clocks, keypoint folders with a coach in the picture, lost
decimal points, European spreadsheets, partial motions, bad subject and plan files). Each file
starts with comment lines saying so and what was done to it, where its format has comments;
tests/data/messy/README.md (also written here) tables every file, how it was made and what
handstand must do with it.

Python 3 standard library only; deterministic: seeded random.Random, fixed float formatting,
cell-wise changes done in decimal arithmetic on the example's own digits, so the corpus
regenerates byte-identically.

Usage (from the repository root):
  python3 tools/make_messy_corpus.py          # (re)write tests/data/messy/
  python3 tools/make_messy_corpus.py --check  # regenerate into a temp dir; exit 1 and list
                                              # the files that differ from the committed ones
"""
import argparse
import bisect
import filecmp
import math
import os
import random
import shutil
import sys
import tempfile
from decimal import Decimal, ROUND_HALF_UP
from fractions import Fraction

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join("tests", "data", "messy")
SOURCE = "examples/subject1.csv"
COLUMNS = ["wrist_x", "wrist_y", "shoulder_x", "shoulder_y", "hip_x", "hip_y", "ankle_x", "ankle_y"]
JOINTS = ["wrist", "shoulder", "hip", "ankle"]
# Phases of examples/subject1.csv as `handstand analyze` reports them (README, "Analyse a press").
GHJF_S = 2.688
FP_S = 6.469
MADE_BY = "made by tools/make_messy_corpus.py"
SYNTHETIC = f"SYNTHETIC: derived from {SOURCE} (the project's model press, not a measurement), {MADE_BY}."

# OpenPose image geometry: metres -> pixels for the gymnast (y down), wrist at ORIGIN_PX.
IMAGE_PX = (1920, 1080)
PX_PER_M = 320.0
ORIGIN_PX = (960.0, 900.0)
L_OFFSET_PX = (4.0, -3.0)  # the left side is drawn this far from the right side
# The coach stands further from the camera than the gymnast, so is drawn smaller.
COACH_PX_PER_M = PX_PER_M * 2.0 / 3.0
COACH_FEET_PX = (200.0, 900.0)
COACH_MISSING_FRAMES = (100, 101, 102)  # the gymnast is not detected here
DELETED_FRAMES = (60, 61)  # files removed from openpose_missing_files/


def num(x, decimals):
    """x with a fixed number of decimals, never '-0.000'."""
    s = f"{x:.{decimals}f}"
    return s[1:] if s.startswith("-") and float(s) == 0.0 else s


def dec(s):
    """A decimal cell written back without exponent and without '-0'."""
    d = Decimal(s)
    if d == 0:
        d = abs(d)
    return format(d, "f")


def without_head_comments(path):
    """The text of a repository file without its leading comment lines (replaced by ours)."""
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        lines = f.readlines()
    while lines and lines[0].startswith("#"):
        lines.pop(0)
    return "".join(lines)


def comment_block(lines):
    return "".join(f"# {l}\n" for l in lines)


class Press:
    """examples/subject1.csv as strings (exact digits) and floats."""

    def __init__(self, path):
        with open(os.path.join(ROOT, path), encoding="utf-8") as f:
            lines = [l.rstrip("\n") for l in f if l.strip() and not l.startswith("#")]
        self.header = lines[0]
        names = self.header.split(",")
        assert names == ["time"] + COLUMNS, names
        self.cells = [l.split(",") for l in lines[1:]]
        self.time = [float(r[0]) for r in self.cells]
        self.coords = [[float(r[1 + c]) for r in self.cells] for c in range(8)]

    def point(self, joint, k):
        j = JOINTS.index(joint)
        return (self.coords[2 * j][k], self.coords[2 * j + 1][k])

    def frame_at(self, t):
        return min(range(len(self.time)), key=lambda k: abs(self.time[k] - t))


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def dist(a, b):
    return math.hypot(a[0] - b[0], a[1] - b[1])


def segment_lengths(press):
    """Median digitized arms, trunk and legs lengths (m) over all frames."""
    pairs = [("wrist", "shoulder"), ("shoulder", "hip"), ("hip", "ankle")]
    n = len(press.time)
    return [median([dist(press.point(a, k), press.point(b, k)) for k in range(n)]) for a, b in pairs]


class NaturalSpline:
    """Natural cubic spline through (t_i, y_i): second derivative 0 at both ends."""

    def __init__(self, t, y):
        n = len(t)
        h = [t[i + 1] - t[i] for i in range(n - 1)]
        # Tridiagonal system for the inner second derivatives (Thomas algorithm).
        a = [h[i - 1] for i in range(1, n - 1)]
        b = [2.0 * (h[i - 1] + h[i]) for i in range(1, n - 1)]
        c = [h[i] for i in range(1, n - 1)]
        d = [6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]) for i in range(1, n - 1)]
        for i in range(1, len(b)):
            w = a[i] / b[i - 1]
            b[i] -= w * c[i - 1]
            d[i] -= w * d[i - 1]
        m = [0.0] * len(b)
        for i in reversed(range(len(b))):
            m[i] = (d[i] - (c[i] * m[i + 1] if i + 1 < len(b) else 0.0)) / b[i]
        self.t, self.y, self.h, self.m = t, y, h, [0.0] + m + [0.0]

    def __call__(self, x):
        t, y, h, m = self.t, self.y, self.h, self.m
        i = min(max(bisect.bisect_right(t, x) - 1, 0), len(t) - 2)
        u, v = t[i + 1] - x, x - t[i]
        return (m[i] * u**3 + m[i + 1] * v**3) / (6.0 * h[i]) + (y[i] / h[i] - m[i] * h[i] / 6.0) * u + (
            y[i + 1] / h[i] - m[i + 1] * h[i] / 6.0
        ) * v


def csv_text(comments, header, rows, sep=","):
    return comment_block(comments) + sep.join(header) + "\n" + "".join(sep.join(r) + "\n" for r in rows)


def resampled_rows(press, times, time_cells):
    splines = [NaturalSpline(press.time, c) for c in press.coords]
    return [[tc] + [num(s(t), 5) for s in splines] for t, tc in zip(times, time_cells)]


def round_half_up(x, quantum):
    """x (a Fraction) rounded to a multiple of quantum (a Fraction), halves up, as spreadsheets do."""
    return math.floor(x / quantum + Fraction(1, 2)) * quantum


def subject_toml(press_name):
    """examples/subject1.toml with a SYNTHETIC header, for the trial press_name."""
    body = without_head_comments("examples/subject1.toml")
    head = [f"SYNTHETIC subject for {press_name}: examples/subject1.toml, {MADE_BY}."]
    return comment_block(head) + body


class Corpus:
    def __init__(self):
        self.files = {}  # relative path -> text
        self.table = []  # (file, what and how, expected, before)

    def add(self, name, text, what, expected, before="", subject=True):
        self.files[name] = text
        self.table.append((name, what, expected, before))
        if subject:
            toml = os.path.splitext(name.rstrip("/"))[0] + ".toml"
            self.files[toml] = subject_toml(name)


def units_cases(corpus, press):
    for name, shift, unit, before in [
        ("mm.csv", 3, "millimetres", "exit 0, shoulder peak 8963764 % of planche"),
        ("cm.csv", 2, "centimetres", "exit 0, shoulder peak 86777 % of planche"),
    ]:
        rows = [[r[0]] + [dec(Decimal(c).scaleb(shift)) for c in r[1:]] for r in press.cells]
        what = f"subject1 with every coordinate in {unit} (x 10^{shift}, exact decimal shift); header unchanged, no unit hint"
        comments = [SYNTHETIC, f"Coordinates in {unit} (subject1's metres x 10^{shift}); the header says nothing of it."]
        flag = "mm" if shift == 3 else "cm"
        expected = (
            f"1: without `--units`: error: the digitized segment lengths are not human, and a factor of "
            f"{10**shift} would make them so: give `--units {flag}`. With `--units {flag}`: subject1's answer "
            f"(shoulder peak 49 % of planche, IP 0.438 s, GHJF 2.688 s, FP 6.469 s)."
        )
        corpus.add(name, csv_text(comments, press.header.split(","), rows), what, expected, before)


def subject_cases(corpus, press):
    base = without_head_comments("examples/subject1.toml")
    medians = segment_lengths(press)
    med_text = ", ".join(f"{k} {m:.4f} m" for k, m in zip(["arms", "trunk", "legs"], medians))

    def with_lengths(factors):
        text = base
        for key, m, f in zip(["arms", "trunk", "legs"], medians, factors):
            start = text.index(f"[{key}]")
            end = text.index("\n", text.index("length_m", start))
            text = text[:start] + f"[{key}]\nlength_m = {m * f:.4f}  # {f} x the digitized median" + text[end:]
        return text

    def head(what):
        return comment_block(
            [
                f"SYNTHETIC subject: examples/subject1.toml, {what}; {MADE_BY}.",
                f"Digitized median segment lengths of {SOURCE}: {med_text}.",
            ]
        )

    for name, factors, expected, before in [
        (
            "lengths_off.toml",
            (1.35, 0.65, 1.45),
            "1: with examples/subject1.csv: error naming trunk.length_m: the trunk is 0.65 x the digitized "
            "median, a factor 1/0.65 = 1.54 beyond 1.5 (both numbers in the message); arms (x1.35) and legs "
            "(x1.45) are beyond 15 % but within 1.5.",
            "exit 0, no warning: shoulder peak 60 % of planche (planche -247.3 N m)",
        ),
        (
            "lengths_warn.toml",
            (1.2, 0.8, 1.2),
            "1: with examples/subject1.csv: exit 0 with three warnings (arms, trunk, legs 20-25 % off, each "
            "naming the subject's and the digitized length) on stdout and in summary.json `warnings`.",
            "exit 0, no warning: 59 % of planche (planche -252.8 N m)",
        ),
        (
            "lengths_within.toml",
            (1.1, 0.9, 1.1),
            "1: with examples/subject1.csv: exit 0, no length warning (10-11 % off, within 15 %).",
            "exit 0, no warning: 57 % of planche (planche -262.3 N m)",
        ),
    ]:
        what = f"subject1 with [arms] [trunk] [legs] length_m = {factors[0]} / {factors[1]} / {factors[2]} x the digitized medians of subject1.csv ({med_text})"
        corpus.add(name, head(f"segment lengths x {factors[0]} / {factors[1]} / {factors[2]} the digitized medians") + with_lengths(factors), what, expected, before, subject=False)

    legs = base.index("[legs]")
    corpus.add(
        "com_outside.toml",
        head("with [legs] com_from_hip_m = 2.0, beyond the 0.92 m leg") + base[: legs + len("[legs]\n")] + "com_from_hip_m = 2.0\n" + base[legs + len("[legs]\n") :],
        "subject1 with `[legs] com_from_hip_m = 2.0` on a 0.92 m leg",
        "1: error naming legs.com_from_hip_m: the CM is outside its link (0 to 0.92 m).",
        "accepted: exit 0, 84 % of planche (planche -612.9 N m), CM within 51.1 cm of the wrist vertical",
        subject=False,
    )
    assert "mass_kg = 68.0" in base
    corpus.add(
        "mass_string.toml",
        head('with mass_kg = "68", a string') + base.replace("mass_kg = 68.0", 'mass_kg = "68"'),
        'subject1 with `mass_kg = "68"` (a string, not a number)',
        "7: error naming the key `mass_kg` (a number is expected).",
        'exit 1: `mass_string.toml:4: invalid type: string "68", expected f64` (a line, not the key)',
        subject=False,
    )


def clock_cases(corpus, press):
    header = press.header.split(",")
    # 32 fps rounded to 10 ms.
    rows = [[format(Decimal(r[0]).quantize(Decimal("0.01"), ROUND_HALF_UP), "f")] + r[1:] for r in press.cells]
    corpus.add(
        "rounded_32fps_10ms.csv",
        csv_text([SYNTHETIC, "Times rounded (halves up) to 0.01 s, 2 decimals, as spreadsheets round them; coordinates unchanged."], header, rows),
        "subject1 with its 32 frames/s times rounded to 0.01 s (steps of 30 and 40 ms)",
        "2: input_notes say a uniform 32 Hz clock was rebuilt from times rounded to 10 ms; the answer of "
        "examples/subject1.csv (shoulder peak 49 %) within 1 % of planche.",
        "exit 0 at 33.3 Hz, shoulder peak 95 % of planche, GHJF 2.750 s; a warning that steps vary by 33 %",
    )

    # 240 fps: natural cubic spline through subject1, exact and rounded times.
    n240 = round(press.time[-1] * 240)
    ticks = [Fraction(k, 240) for k in range(n240 + 1)]
    coords = resampled_rows(press, [float(t) for t in ticks], [""] * len(ticks))
    spline_note = "Coordinates: a natural cubic spline per coordinate through subject1's 32 frames/s samples, at k/240 s, 5 decimals."
    exact = [[num(float(t), 9)] + c[1:] for t, c in zip(ticks, coords)]
    corpus.add(
        "exact_240fps.csv",
        csv_text([SYNTHETIC, "Resampled to 240 frames/s with exact times (9 decimals).", spline_note], header, exact),
        f"subject1 resampled to 240 frames/s ({len(ticks)} frames) by a natural cubic spline per coordinate; exact times k/240 s, 9 decimals. The clean reference for rounded_240fps_1ms.csv",
        "clean: analyses like examples/subject1.csv (the same press, more finely sampled).",
        "exit 0 at 240.0 Hz: shoulder peak 56 % of planche (-151.1 N m, subject1 -150.1), IP 0.479, GHJF 2.733, FP 6.517 s",
    )
    rounded = [[num(float(round_half_up(t, Fraction(1, 1000))), 3)] + c[1:] for t, c in zip(ticks, coords)]
    corpus.add(
        "rounded_240fps_1ms.csv",
        csv_text([SYNTHETIC, "Resampled to 240 frames/s, times rounded (halves up) to 1 ms, 3 decimals (steps of 4 and 5 ms).", spline_note], header, rounded),
        "exact_240fps.csv with its times rounded to 1 ms (3 decimals; steps of 4 and 5 ms)",
        "2: input_notes say a uniform 240 Hz clock was rebuilt from times rounded to 1 ms; the shoulder "
        "peak of exact_240fps.csv within 1 % of planche.",
        "exit 0 at 250.0 Hz, shoulder peak 304 % of planche (-826.0 N m), 2.58 body weights; a warning that steps vary by 25 %",
    )

    # A really non-uniform clock.
    rng = random.Random(7)
    times, t = [0.0], 0.0
    while True:
        t = float(num(t + rng.uniform(0.025, 0.037), 5))
        if t > press.time[-1]:
            break
        times.append(t)
    rows = resampled_rows(press, times, [num(t, 5) for t in times])
    corpus.add(
        "jittered_clock.csv",
        csv_text(
            [SYNTHETIC, "Re-timed with random steps of 25-37 ms (random.Random(7)); coordinates at those times from a natural cubic spline through subject1's samples, 5 decimals."],
            header,
            rows,
        ),
        f"subject1 re-timed with random steps uniform in 25-37 ms ({len(times)} frames), coordinates from the spline at those times: the same press, really non-uniform sampling. Clean reference: examples/subject1.csv",
        "2: not a rounded uniform clock: either derivatives correct for unequal spacing or a documented "
        "resampling (input_notes say which); never differentiated as if uniform; the answer of "
        "examples/subject1.csv within 1 % of planche (spline-resampled back to 32 frames/s it gives "
        "-150.3 N m where subject1 gives -150.1).",
        "exit 0 at 32.8 Hz, shoulder peak 91 % of planche (-248.2 N m); a warning that steps vary by 21 %",
    )


def gymnast_keypoints(press, k):
    """The 25 BODY_25 keypoints (metres, y up) of the gymnast at frame k; None for unused."""
    w, s, h, a = (press.point(j, k) for j in JOINTS)
    lt = dist(s, h)
    u = ((s[0] - h[0]) / lt, (s[1] - h[1]) / lt)  # along the trunk, towards the head
    n = (u[1], -u[0])  # the front of the body (the gymnast faces +x in the L-support)
    ll = dist(h, a)
    v = ((a[0] - h[0]) / ll, (a[1] - h[1]) / ll)  # along the legs, towards the feet
    nv = (v[1], -v[0])

    def at(p, du, dn, d=u, e=n):
        return (p[0] + du * d[0] + dn * e[0], p[1] + du * d[1] + dn * e[1])

    mid = lambda p, q: ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)
    right = {
        "Shoulder": s,
        "Elbow": mid(w, s),
        "Wrist": w,
        "Hip": h,
        "Knee": mid(h, a),
        "Ankle": a,
        "Eye": at(s, 0.25, 0.05),
        "Ear": at(s, 0.23, -0.03),
        "BigToe": at(a, 0.15, 0.02, v, nv),
        "SmallToe": at(a, 0.13, -0.01, v, nv),
        "Heel": at(a, 0.02, -0.05, v, nv),
    }
    return {"Nose": at(s, 0.22, 0.08), "Neck": at(s, 0.04, 0.0), "MidHip": h}, right


def coach_keypoints():
    """A standing person, 1.8 m tall, in profile facing +x: (metres from the feet, y up)."""
    right = {
        "Shoulder": (0.0, 1.45),
        "Elbow": (0.02, 1.16),
        "Wrist": (0.05, 0.88),
        "Hip": (0.0, 0.95),
        "Knee": (0.02, 0.52),
        "Ankle": (0.0, 0.08),
        "Eye": (0.07, 1.70),
        "Ear": (-0.02, 1.68),
        "BigToe": (0.18, 0.01),
        "SmallToe": (0.15, 0.01),
        "Heel": (-0.05, 0.02),
    }
    return {"Nose": (0.09, 1.66), "Neck": (0.0, 1.50), "MidHip": (0.0, 0.95)}, right


BODY_25 = [
    "Nose", "Neck", "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist", "MidHip", "RHip",
    "RKnee", "RAnkle", "LHip", "LKnee", "LAnkle", "REye", "LEye", "REar", "LEar", "LBigToe", "LSmallToe",
    "LHeel", "RBigToe", "RSmallToe", "RHeel",
]  # fmt: skip


def body25_pixels(centre, right, to_px, rng):
    """BODY_25 (x, y, confidence) triples: right side from the data, left side offset."""
    out = []
    for name in BODY_25:
        if name in centre:
            x, y = to_px(centre[name])
            if name == "MidHip":
                x, y = x + L_OFFSET_PX[0] / 2, y + L_OFFSET_PX[1] / 2
        else:
            x, y = to_px(right[name[1:]])
            if name[0] == "L":
                x, y = x + L_OFFSET_PX[0], y + L_OFFSET_PX[1]
        out.append((x, y, rng.uniform(0.8, 0.95)))
    return out


def person_json(triples):
    kp = ",".join(f"{num(x, 3)},{num(y, 3)},{num(c, 4)}" for x, y, c in triples)
    empty = ",".join(f'"{k}":[]' for k in ["face_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d", "pose_keypoints_3d", "face_keypoints_3d", "hand_left_keypoints_3d", "hand_right_keypoints_3d"])
    return '{"person_id":[-1],"pose_keypoints_2d":[' + kp + "]," + empty + "}"


def frame_json(comment, people):
    return '{"comment":"' + comment + '","version":1.3,"people":[' + ",".join(people) + "]}\n"


def spread(triples):
    """The reader's size of a person: largest distance of a keypoint from their centroid (px)."""
    cx = sum(p[0] for p in triples) / len(triples)
    cy = sum(p[1] for p in triples) / len(triples)
    return max(math.hypot(p[0] - cx, p[1] - cy) for p in triples)


def gymnast_px(p):
    return (ORIGIN_PX[0] + PX_PER_M * p[0], ORIGIN_PX[1] - PX_PER_M * p[1])


def keypoint_cases(corpus, press):
    n = len(press.time)
    scale_text = (
        f"image {IMAGE_PX[0]}x{IMAGE_PX[1]} px, y down; gymnast at {PX_PER_M:g} px/m "
        f"(--scale {1 / PX_PER_M:g}), wrist origin at pixel ({ORIGIN_PX[0]:g}, {ORIGIN_PX[1]:g})"
    )
    rng = random.Random(25)
    coach_c, coach_r = coach_keypoints()
    coach_files = {}
    gymnast_people = []
    for k in range(n):
        centre, right = gymnast_keypoints(press, k)
        gymnast_people.append(body25_pixels(centre, right, gymnast_px, rng))
        t = press.time[k]
        sway = 0.012 * math.sin(2 * math.pi * 0.2 * t) + 0.006 * math.sin(2 * math.pi * 0.53 * t + 1.0)  # rad about the feet

        def coach_px(p, sway=sway):
            x = p[0] * math.cos(sway) - p[1] * math.sin(sway)
            y = p[0] * math.sin(sway) + p[1] * math.cos(sway)
            return (COACH_FEET_PX[0] + COACH_PX_PER_M * x + rng.gauss(0, 1.0), COACH_FEET_PX[1] - COACH_PX_PER_M * y + rng.gauss(0, 1.0))

        coach = body25_pixels(coach_c, coach_r, coach_px, rng)
        assert all(0 <= x < IMAGE_PX[0] and 0 <= y < IMAGE_PX[1] for x, y, _ in gymnast_people[k] + coach), k
        if k == 0:
            # The reader starts with the largest person: it must be the gymnast.
            assert spread(gymnast_people[0]) > 1.1 * spread(coach), (spread(gymnast_people[0]), spread(coach))
        people = [person_json(gymnast_people[k]), person_json(coach)]
        if k in COACH_MISSING_FRAMES:
            people = people[1:]
        elif rng.random() < 0.5:
            people.reverse()
        coach_files[k] = people
    missing = f"{COACH_MISSING_FRAMES[0]}-{COACH_MISSING_FRAMES[-1]}"
    comment = f"SYNTHETIC: derived from {SOURCE}, {MADE_BY}: OpenPose BODY_25 at 32 frames/s, {scale_text}"
    for k in range(n):
        corpus.files[f"openpose_coach/press_{k:012d}_keypoints.json"] = frame_json(
            comment + f"; a coach stands to the side; the gymnast is not detected in frames {missing}.", coach_files[k]
        )
    for k in range(n):
        if k not in DELETED_FRAMES:
            corpus.files[f"openpose_missing_files/press_{k:012d}_keypoints.json"] = frame_json(
                comment + f"; the files of frames {DELETED_FRAMES[0]} and {DELETED_FRAMES[1]} are missing.", [person_json(gymnast_people[k])]
            )
    how = (
        f"OpenPose BODY_25 JSON, one file per frame (`press_000000000000_keypoints.json` ...), {n} frames of subject1 at 32 frames/s: "
        f"{scale_text}. R wrist, shoulder, hip, ankle from the data; elbow mid-arm, knee mid-leg, neck 4 cm past the shoulder, "
        f"nose, eyes, ears 22-25 cm past the shoulder along the trunk, toes and heel at the ankle; L side = R side + "
        f"({L_OFFSET_PX[0]:g}, {L_OFFSET_PX[1]:g}) px; confidence uniform 0.8-0.95 (random.Random(25)). "
        f"Top-level `comment` field (the reader ignores unknown fields)."
    )
    for name, extra, expected, before in [
        (
            "openpose_coach/",
            f"The OpenPose press (above), plus a coach: standing, 1.8 m tall, in profile, drawn at {COACH_PX_PER_M:.1f} px/m (further from the camera), "
            f"feet at pixel ({COACH_FEET_PX[0]:g}, {COACH_FEET_PX[1]:g}), {(ORIGIN_PX[0] - COACH_FEET_PX[0]) / PX_PER_M:.1f} m to the -x side of the wrist at the gymnast's scale, "
            f"swaying by about 1 degree at 0.2-0.5 Hz with 1 px noise; listed first or second at random; in frames {missing} the "
            f"gymnast is not detected (only the coach is in `people`). The gymnast is the largest person of frame 0.",
            f"4: with `--fps 32 --scale {1 / PX_PER_M:g}`: the gymnast is followed throughout; frames 100-102 are a 3-frame gap, "
            "filled (default --max-gap 5) and listed in filled_gaps; the answer of examples/subject1.csv (shoulder "
            "peak about 49 %) within the test's tolerance; never the coach.",
            "exit 1, `phases out of order: IP at 3 s, GHJF at 3 s, FP at 3.3125 s`: the reader follows the coach from frame 100 on. With `--ip-time 0.5 --ghjf-time 2.719 --fp-time 6.5`: exit 0, 889 % of planche, 9.31 body weights, the wrist moving 2.4 m, no note but `222 frame(s) show more than one person`",
        ),
        (
            "openpose_missing_files/",
            f"The OpenPose press (above), the gymnast alone; the files of frames {DELETED_FRAMES[0]} and {DELETED_FRAMES[1]} are deleted (the numbers in the names keep the gap).",
            f"4: with `--fps 32 --scale {1 / PX_PER_M:g}`: frames 60-61 are a 2-frame gap (filled, listed), frame 224 is at "
            "7.000 s as in subject1 (no shift of later times); the answer of examples/subject1.csv within the test's tolerance.",
            "exit 0, 223 frames: every time after frame 59 shifted by 62 ms (GHJF 2.656 s, FP 6.438 s), shoulder peak 66 % of planche (-180.5 N m)",
        ),
    ]:
        corpus.table.append((name, extra, expected, before))
        corpus.files[name.rstrip("/") + ".toml"] = subject_toml(name)
    return how


def cell_cases(corpus, press):
    header = press.header.split(",")
    line_of = lambda k: 2 + 2 + k  # two comment lines, the header, then frame 0

    def located(text, k, col, cell):
        assert text.split("\n")[line_of(k) - 1].split(",")[col] == cell, (k, col, cell)
        return text

    k = press.frame_at(3.0)
    col = 1 + COLUMNS.index("hip_y")
    rows = [list(r) for r in press.cells]
    old = rows[k][col]
    rows[k][col] = dec(Decimal(old).scaleb(1))
    corpus.add(
        "lost_decimal.csv",
        located(csv_text([SYNTHETIC, f"One cell x 10 (a lost decimal point): hip_y at t = {press.cells[k][0]} s, {old} -> {rows[k][col]}, line {line_of(k)}."], header, rows), k, col, rows[k][col]),
        f"subject1 with hip_y at frame {k} (t = {press.cells[k][0]} s, line {line_of(k)}, column {col + 1}) x 10: {old} -> {rows[k][col]}",
        "5: `--hampel 5,3` applies to handstand CSV: that cell is removed, filled and listed in filled_gaps; "
        "the answer of examples/subject1.csv.",
        "exit 0 with or without `--hampel 5,3` (ignored for CSV): GHJF 3.000 s, shoulder peak -425 % of planche (+1154.1 N m), 8.64 body weights; warnings that trunk and legs lengths depart at frame 96",
    )

    k = press.frame_at(4.0)
    col = 1 + COLUMNS.index("shoulder_x")
    rows = [list(r) for r in press.cells]
    rows[k][col] = "1e300"
    corpus.add(
        "absurd_cell.csv",
        located(csv_text([SYNTHETIC, f"One cell set to 1e300: shoulder_x at t = {press.cells[k][0]} s, line {line_of(k)}."], header, rows), k, col, "1e300"),
        f"subject1 with shoulder_x at frame {k} (t = {press.cells[k][0]} s) set to `1e300`: line {line_of(k)}, column {col + 1}",
        f"6: error naming line {line_of(k)}, column {col + 1} (shoulder_x): the value is absurd for the unit (|x| beyond 1,000 m).",
        'exit 1, `phases out of order: IP at 6.90625 s, GHJF at 6.96875 s, FP at 6.96875 s` (the cell is not named)',
    )

    rows = [[c.replace(".", ",") for c in r] for r in press.cells]
    corpus.add(
        "european.csv",
        csv_text([SYNTHETIC, "Written as a European spreadsheet does: ';' separators and decimal commas."], header, rows, sep=";"),
        "subject1 with `;` separators and decimal commas (`0,03125`)",
        "6: read like examples/subject1.csv, the same answer to the last digit.",
        "exit 1, `european.csv:4:1: column 'time': '0,00000' is not a number`, no hint",
    )


def posture(lengths, angles_deg):
    """Joint centres from the wrist (origin) by segment lengths and absolute angles."""
    pts, p = [(0.0, 0.0)], (0.0, 0.0)
    for l, a in zip(lengths, angles_deg):
        p = (p[0] + l * math.cos(math.radians(a)), p[1] + l * math.sin(math.radians(a)))
        pts.append(p)
    return pts


def angles_of(pts):
    return [math.degrees(math.atan2(q[1] - p[1], q[0] - p[0])) for p, q in zip(pts, pts[1:])]


def mean_posture(press, frames):
    return [(sum(press.point(j, k)[0] for k in frames) / len(frames), sum(press.point(j, k)[1] for k in frames) / len(frames)) for j in JOINTS]


def motion_cases(corpus, press):
    header = press.header.split(",")
    ghjf = press.frame_at(GHJF_S)
    corpus.add(
        "half_press.csv",
        csv_text([SYNTHETIC, f"Cut at GHJF: the frames from 0 to {press.cells[ghjf][0]} s (subject1's GHJF is at {GHJF_S} s)."], header, press.cells[: ghjf + 1]),
        f"subject1's frames 0-{ghjf} (t = 0 to {press.cells[ghjf][0]} s): cut at GHJF ({GHJF_S} s), no FP",
        "3: exit 0 with kinematics and loads for every frame; IP found; the phases not found are `null` with a "
        "warning saying which and why, as are the Table 1 and 2 entries that need them.",
        'exit 1, `phases out of order: IP at 0.5 s, GHJF at 2.71875 s, FP at 2.71875 s`, no loads; the same with `--fp-time 2.7` alone',
    )
    corpus.add(
        "second_half.csv",
        csv_text([SYNTHETIC, f"From GHJF to the end: the frames from {press.cells[ghjf][0]} to {press.cells[-1][0]} s, times as in subject1 (not restarted at 0)."], header, press.cells[ghjf:]),
        f"subject1's frames {ghjf}-{len(press.cells) - 1} (t = {press.cells[ghjf][0]} to {press.cells[-1][0]} s, original times): no IP",
        "3: exit 0 with loads for every frame; FP found; IP (and GHJF, at the first frame) `null` or found, "
        "each missing one with a warning; Table entries needing them `null`.",
        "exit 1, `phases out of order: IP at 2.71875 s, GHJF at 6.5 s, FP at 6.5 s`",
    )

    rng = random.Random(5)
    fp = mean_posture(press, [k for k, t in enumerate(press.time) if t >= FP_S])
    radius = dist(fp[0], fp[3])
    hold = []
    for k in range(161):
        t = k / 32
        # Sway about the wrist: the ankles move about 2 cm at 0.2 Hz and 1 cm at 0.45 Hz.
        d = (0.02 * math.sin(2 * math.pi * 0.2 * t) + 0.01 * math.sin(2 * math.pi * 0.45 * t + 1.0)) / radius
        row = [num(t, 5)]
        for x, y in fp:
            row += [num(x * math.cos(d) - y * math.sin(d) + rng.gauss(0, 0.003), 5), num(x * math.sin(d) + y * math.cos(d) + rng.gauss(0, 0.003), 5)]
        hold.append(row)
    fp_angles = angles_of(fp)
    hip_fp = (fp_angles[1] + 180 - fp_angles[2]) % 360
    corpus.add(
        "hold.csv",
        csv_text(
            [SYNTHETIC, f"A handstand hold: subject1's FP posture (mean of its frames from {FP_S} s) held 5 s at 32 frames/s, swaying about the wrist (ankles +-2 cm at 0.2 Hz, +-1 cm at 0.45 Hz), 3 mm Gaussian noise (random.Random(5))."],
            header,
            hold,
        ),
        f"subject1's FP posture (hip angle {hip_fp:.1f} deg) held 5 s at 32 frames/s, 161 frames, rigidly swaying about the wrist (ankles +-2 cm at 0.2 Hz and +-1 cm at 0.45 Hz) with 3 mm noise",
        "3: exit 0 with loads for every frame; not a press: IP, GHJF and FP `null` with warnings; too little hip "
        "flexion to decide the facing: the data taken as given with a note, not mirrored.",
        "exit 1, `phases out of order: IP at 0 s, GHJF at 0 s, FP at 5 s` (also with `--fp-time 1.0` alone); with all three phase times given (0.5, 2, 4.5 s): reported as mirrored, shoulder peak -6 % of planche at a shoulder angle of 182 deg",
    )

    ip = mean_posture(press, [k for k, t in enumerate(press.time) if t < 0.5])
    lengths = segment_lengths(press)
    a0 = angles_of(ip)
    wobble = []
    extremes = []
    for k in range(161):
        t = k / 32
        s1 = math.sin(2 * math.pi * 1.0 * t)
        # Arms and trunk rock together (so the shoulder angle stays anatomical), the legs kick.
        ang = [a0[0] + 25 * s1, a0[1] + 15 * s1, a0[2] + 20 * math.sin(2 * math.pi * 1.7 * t + 0.5)]
        shoulder = (ang[0] + 360 - ang[1]) % 360 - 180
        hip = (ang[1] + 180 - ang[2]) % 360
        extremes.append((shoulder, hip))
        wobble.append([num(t, 5)] + [num(c, 5) for p in posture(lengths, ang) for c in p])
    s_rng = (min(e[0] for e in extremes), max(e[0] for e in extremes))
    h_rng = (min(e[1] for e in extremes), max(e[1] for e in extremes))
    law = (
        f"theta1 = {a0[0]:.1f} + 25 sin(2 pi 1.0 t), theta2 = {a0[1]:.1f} + 15 sin(2 pi 1.0 t), "
        f"theta3 = {a0[2]:.1f} + 20 sin(2 pi 1.7 t + 0.5) deg"
    )
    corpus.add(
        "wobble.csv",
        csv_text(
            [SYNTHETIC, f"A wobbling chain, not a press: subject1's IP L-support (mean of its frames before 0.5 s) with {law}; segment lengths the digitized medians; no noise; 5 s at 32 frames/s."],
            header,
            wobble,
        ),
        f"a chain wobbling around subject1's L-support, 5 s at 32 frames/s, no noise: {law} (t in s); shoulder angle {s_rng[0]:.0f}-{s_rng[1]:.0f} deg, hip {h_rng[0]:.0f}-{h_rng[1]:.0f} deg. The default 2 Hz cutoff attenuates the 1.7 Hz kick: pin kinematics with `--cutoff none`",
        "3: exit 0 with loads for every frame; phases `null` with warnings; facing +x from the evidence (the "
        "legs are on the +x side at the most flexed hip).",
        "exit 0 with an invented press: IP 0.000 s, GHJF 4.781 s, FP 5.000 s, shoulder peak -171 % of planche; a warning that the shoulder angle at FP is only 12 deg",
    )

    rows = [[r[0]] + [dec(-Decimal(c)) if COLUMNS[i].endswith("_x") else c for i, c in enumerate(r[1:])] for r in press.cells]
    corpus.add(
        "mirrored.csv",
        csv_text([SYNTHETIC, "Mirrored: x -> -x in every x column (the gymnast faces -x)."], header, rows),
        "subject1 with x -> -x: the gymnast faces -x",
        "3: `--facing auto` and `--facing -x`: mirrored (the summary says so), subject1's answer; "
        "`--facing +x`: taken as given, loads for every frame.",
        "auto and `--facing=-x`: mirrored, subject1's answer (49 %); `--facing -x` (with a space) is refused by the "
        "argument parser (`unexpected argument '-x'`); `--facing=+x`: exit 1, `phases out of order`",
    )


def plan_cases(corpus):
    base = without_head_comments("examples/plan.toml")

    def ghjf_hip(value):
        start = base.index("[ghjf]")
        line = base.index("hip_deg = 35", start)
        return base[:line] + f"hip_deg = {value}" + base[line + len("hip_deg = 35") :]

    for name, value, what, expected, before in [
        (
            "plan_hip400.toml",
            400,
            "examples/plan.toml with `[ghjf] hip_deg = 400`",
            "7: error naming ghjf.hip_deg: outside the anatomical range the reader states.",
            "simulated and reported: exit 0, peak shoulder torque 226 % of planche",
        ),
        (
            "plan_ghjf_above_ip.toml",
            120,
            "examples/plan.toml with `[ghjf] hip_deg = 120`, more than IP's 90 (and than the via at 1.2 s)",
            "7: error naming ghjf.hip_deg: the GHJF hip angle must be smaller than IP's (90) and FP's (180).",
            "simulated: exit 0, peak shoulder torque 88 % of planche",
        ),
    ]:
        head = comment_block([f"SYNTHETIC plan: examples/plan.toml with [ghjf] hip_deg = {value}; {MADE_BY}."])
        corpus.add(name, head + ghjf_hip(value), what, expected, before, subject=False)


README_HEAD = """# Messy files (issue 7, point 9)

**Every file here is SYNTHETIC**, derived from the project's model press `examples/subject1.csv`
(and `examples/subject1.toml`, `examples/plan.toml`), and made by
`python3 tools/make_messy_corpus.py`, which also writes this README. Do not edit these files:
edit the script and rerun it; `python3 tools/make_messy_corpus.py --check` (run by
`crates/handstand-cli/tests/messy_corpus_regenerates.rs`) fails when they differ from what it
makes.

Each CSV and TOML starts with `#` comment lines saying it is SYNTHETIC and what was done to it.
The OpenPose JSON files carry the same in a top-level `comment` field (the reader,
`crates/handstand-io/src/formats/keypoints.rs`, reads only `people` and ignores other fields).
Beside every trial `NAME.csv` (or folder `NAME/`) is `NAME.toml`, examples/subject1.toml's subject.

Subject1 analysed by today's release build: shoulder peak 49 % of planche (-132.7 N m), IP 0.438 s,
GHJF 2.688 s, FP 6.469 s; digitized median segment lengths {medians}.

The OpenPose press (`openpose_coach/`, `openpose_missing_files/`): {openpose} So `--scale {mpp}`
(metres per pixel) gives the gymnast in metres, `--fps 32` the clock. Checked while making the
corpus: all 223 frames of this gymnast, alone, analyse exactly like examples/subject1.csv.

"Expected" is what issue 7 asks for (its point number first); "before" is what the release build
gave at commit c88a613, before issue 7's work.

| file | what it is, how it was made | expected (issue 7) | before |
|---|---|---|---|
"""


def build():
    press = Press(SOURCE)
    corpus = Corpus()
    units_cases(corpus, press)
    subject_cases(corpus, press)
    clock_cases(corpus, press)
    openpose = keypoint_cases(corpus, press)
    cell_cases(corpus, press)
    motion_cases(corpus, press)
    plan_cases(corpus)
    medians = ", ".join(f"{k} {m:.4f} m" for k, m in zip(["arms", "trunk", "legs"], segment_lengths(press)))
    readme = README_HEAD.format(medians=medians, openpose=openpose, mpp=f"{1 / PX_PER_M:g}")
    readme += "".join(f"| `{f}` | {w} | {e} | {b} |\n" for f, w, e, b in corpus.table)
    corpus.files["README.md"] = readme
    for name, text in corpus.files.items():
        if name.endswith(".csv") or name.endswith(".toml"):
            first = text.split("\n", 1)[0]
            assert first.startswith("#") and "SYNTHETIC" in first, name
    return corpus.files


def write(files, root):
    for name, text in files.items():
        path = os.path.join(root, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)


def listing(root):
    out = set()
    for d, _, names in os.walk(root):
        out |= {os.path.relpath(os.path.join(d, n), root) for n in names}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="regenerate into a temp dir and compare with tests/data/messy/")
    args = ap.parse_args()
    files = build()
    target = os.path.join(ROOT, OUT)
    if not args.check:
        if os.path.isdir(target):
            shutil.rmtree(target)
        write(files, target)
        print(f"wrote {len(files)} files to {OUT}/")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        write(files, tmp)
        made, committed = listing(tmp), listing(target) if os.path.isdir(target) else set()
        bad = [f"missing in {OUT}: {n}" for n in sorted(made - committed)]
        bad += [f"not made by the script: {OUT}/{n}" for n in sorted(committed - made)]
        bad += [f"differs: {OUT}/{n}" for n in sorted(made & committed) if not filecmp.cmp(os.path.join(tmp, n), os.path.join(target, n), shallow=False)]
    if bad:
        print("\n".join(bad))
        print(f"{len(bad)} problem(s): rerun python3 tools/make_messy_corpus.py and commit the result")
        return 1
    print(f"{OUT}/: all {len(files)} files regenerate byte-identically")
    return 0


if __name__ == "__main__":
    sys.exit(main())
