#!/usr/bin/env python3
"""Stores the CasADi + Ipopt baseline's optimal presses as fixtures for the Rust tests.

Runs ../shared/bench/ocp/optimal_press.py (the peer baseline of `handstand optimize`) on the
case of its docstring and five others, at 48 knot spans (`--spans 48`), and writes into crates/handstand/tests/fixtures/:

  optimal_press_baseline.csv          one row per case: the problem, the baseline's best
                                      objective, J, peak |T_shoulder| in % of planche, the
                                      planche torque and its converged starts;
  optimal_press_baseline_motion.csv   the docstring case's optimal motion every 50 ms: S, H
                                      with rates and accelerations (central differences of
                                      the baseline's 1 kHz trajectory, error about 1e-6 of
                                      the values) and the baseline's three joint torques.

The baseline needs casadi, scipy and numpy:
  python3 -m venv /tmp/ocpvenv && /tmp/ocpvenv/bin/pip install casadi scipy numpy
  /tmp/ocpvenv/bin/python tools/make_optimal_press_fixture.py [PATH/TO/optimal_press.py]
Ipopt's results are deterministic for a given build, so a rerun gives the same numbers to
the digits written.
"""
import csv, json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASELINE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "bench", "ocp", "optimal_press.py")
OUT = os.path.join(ROOT, "crates", "handstand", "tests", "fixtures")

# 48 knot spans: the baseline's transcription near the continuous optimum (its docstring:
# J 0.5379 at 11 spans, 0.3828 at 20, 0.37145 at 48).
BODY = dict(mass=65.0, lengths="0.60,0.55,0.90", time=5.5, ip_shoulder=10.0, ip_hip=90.0, spans=48)
CASES = [
    ("docstring", dict(hip_min=35.0, ghjf_share=0.35, objective="effort")),
    ("hip_min_25", dict(hip_min=25.0, ghjf_share=0.35, objective="effort")),
    ("hip_min_15", dict(hip_min=15.0, ghjf_share=0.35, objective="effort")),
    ("share_050", dict(hip_min=35.0, ghjf_share=0.50, objective="effort")),
    ("docstring_peak", dict(hip_min=35.0, ghjf_share=0.35, objective="peak")),
    ("docstring_peak_flexion", dict(hip_min=35.0, ghjf_share=0.35, objective="peak-flexion")),
]


def run(case, motion_csv=None):
    args = {**BODY, **case}
    cmd = [sys.executable, BASELINE] + [f"--{k.replace('_', '-')}={v}" for k, v in args.items()]
    if motion_csv:
        cmd.append(f"--csv={motion_csv}")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return args, json.loads(out.strip().splitlines()[-1])


def motion_rows(path, every=50):
    rows = [list(map(float, r)) for r in list(csv.reader(open(path)))[1:]]
    dt = rows[1][0] - rows[0][0]
    out = []
    for k in range(0, len(rows), every):
        a, b = max(k - 1, 0), min(k + 1, len(rows) - 1)
        if a == k or b == k:   # the ends are rest: zero rates and accelerations by construction
            d1 = d2 = lambda c: 0.0
        else:
            d1 = lambda c: (rows[b][c] - rows[a][c]) / (2 * dt)
            d2 = lambda c: (rows[b][c] - 2 * rows[k][c] + rows[a][c]) / (dt * dt)
        r = rows[k]
        out.append([r[0], r[1], d1(1), d2(1), r[2], d1(2), d2(2), r[4], r[5], r[6]])
    return out


def main():
    os.makedirs(OUT, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        motion = os.path.join(tmp, "motion.csv")
        for name, case in CASES:
            args, res = run(case, motion if name == "docstring" else None)
            if not res.get("ok"):
                sys.exit(f"{name}: the baseline found no solution")
            results.append((name, args, res))
            print(name, res["cost"], res["peak_shoulder_pct_planche"], res["solve_s"], file=sys.stderr)
            if name == "docstring":
                moved = motion_rows(motion)
    with open(os.path.join(OUT, "optimal_press_baseline.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "mass_kg", "arms_m", "trunk_m", "legs_m", "time_s", "ip_shoulder_deg", "ip_hip_deg",
                    "hip_min_deg", "ghjf_share", "objective", "objective_value", "J_s", "peak_shoulder_pct_planche",
                    "planche_torque_Nm", "converged_starts", "starts", "spans"])
        for name, a, r in results:
            w.writerow([name, a["mass"], *a["lengths"].split(","), a["time"], a["ip_shoulder"], a["ip_hip"], a["hip_min"],
                        a["ghjf_share"], a["objective"], f"{r['objective_value']:.10g}", f"{r['cost']:.10g}",
                        f"{r['peak_shoulder_pct_planche']:.8g}", f"{r['planche_torque_Nm']:.10g}", r["converged_starts"], r["starts"], a["spans"]])
    with open(os.path.join(OUT, "optimal_press_baseline_motion.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["time_s", "S_rad", "S_rad_s", "S_rad_s2", "H_rad", "H_rad_s", "H_rad_s2", "T_wrist_Nm", "T_shoulder_Nm", "T_hip_Nm"])
        deg = 3.141592653589793 / 180
        for r in moved:
            vals = [r[0]] + [v * deg for v in r[1:7]] + r[7:]
            w.writerow([f"{v:.10g}" for v in vals])


if __name__ == "__main__":
    main()
