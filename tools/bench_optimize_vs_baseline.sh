#!/usr/bin/env bash
# Times the whole `handstand optimize` command (release: reading the subject, solving with 4
# starts at the default spans and once more on twice the spans, analysing, writing the
# outputs) against the CasADi + Ipopt baseline's bare solve at matched quality, 48 knot spans
# (../shared/bench/ocp/optimal_press.py --spans 48: median of 3 solves of its first start,
# graph building excluded) in one run, on the baseline's docstring case; then both with
# --objective peak.
# Needs the baseline's Python: PYTHON=/tmp/ocpvenv/bin/python (casadi, scipy, numpy).
# Usage: tools/bench_optimize_vs_baseline.sh [RUNS]   (default 5 runs of handstand)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
py=${PYTHON:-/tmp/ocpvenv/bin/python}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release -p handstand-cli --quiet
printf 'mass_kg = 65.0\n[arms]\nlength_m = 0.60\n[trunk]\nlength_m = 0.55\n[legs]\nlength_m = 0.90\n' > "$work/body.toml"
problem=(--time 5.5 --ip-shoulder 10 --ip-hip 90 --hip-min 35 --ghjf-share 0.35)
for objective in effort peak; do
  "$py" ../shared/bench/ocp/optimal_press.py --mass 65 --lengths 0.60,0.55,0.90 "${problem[@]}" \
    --spans 48 --objective "$objective" > "$work/baseline.json"
  "$py" -c 'import json,sys; r=json.load(open(sys.argv[1])); print("%s: baseline (Ipopt, 48 spans): solve %.3f s, objective %.5f, J %.5f, peak %.1f %% of planche" % (sys.argv[2], r["solve_s"], r["objective_value"], r["cost"], r["peak_shoulder_pct_planche"]))' "$work/baseline.json" "$objective"
  for i in $(seq "$runs"); do
    /usr/bin/time -f "$objective: handstand optimize (whole command): %e s wall, %U s user" \
      target/release/handstand optimize --subject "$work/body.toml" "${problem[@]}" \
      --objective "$objective" --out "$work/out" --quiet
  done
  "$py" -c 'import json,sys; s=json.load(open(sys.argv[1])); v=s["solver"]; print("%s: handstand (%d spans): objective %.5f (on %d spans %.5f), J %.5f, peak %.1f %% of planche, solve %.3f s" % (sys.argv[2], v["spans"], v["value"], v["refinement"][0]["spans"], v["refinement"][0]["value"], s["objective"]["effort_J_s"], abs(s["peak_shoulder_pct_planche"]), v["solve_s"]))' "$work/out/summary.json" "$objective"
done
