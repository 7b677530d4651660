#!/usr/bin/env bash
# Times a whole `handstand analyze` against the Python peer baseline (../shared/bench) in one
# run, on the same long trial. Needs python3 with numpy, scipy and pandas.
# Usage: tools/bench_vs_peer.sh [FRAMES]   (default 300000)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-300000}
bench=../shared/bench
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release -p handstand-cli --quiet
python3 "$bench/make_long_trial.py" "$work/long.csv" "$frames"
printf 'mass_kg = 70\n' > "$work/s.toml"
# Current numpy runs slower with the OPENBLAS_* settings some machines here carry.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/time -f "python peer: %e s, %M KB" python3 "$bench/python_pipeline.py" "$work/long.csv" "$work/py.csv" 70
/usr/bin/time -f "handstand:   %e s, %M KB" target/release/handstand analyze "$work/long.csv" --subject "$work/s.toml" --out "$work/hs" --quiet
ls -l "$work/py.csv" "$work/hs/timeseries.csv" | awk '{print $5, $9}'
