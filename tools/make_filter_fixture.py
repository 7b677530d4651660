"""Writes crates/handstand/tests/fixtures/scipy_filtfilt.csv: scipy's zero-lag Butterworth on
deterministic test signals, for crates/handstand/tests/scipy_filter.rs to compare against.

The single-pass cutoff is Winter's dual-pass correction in the warped (bilinear) domain,
fc1 = fs/pi * atan(tan(pi fc / fs) / (sqrt(2) - 1)**0.25), and the reflection is scipy's
padtype="odd" with the pad length handstand uses (max(9, ceil(3 fs / fc)), at most n - 1).

Usage: python3 tools/make_filter_fixture.py   (needs numpy and scipy; run from the repo root)
"""
import math
import numpy as np
import scipy
from scipy.signal import butter, filtfilt

CONFIGS = [  # (fs Hz, requested cutoff Hz, samples)
    (32.0, 2.0, 200),
    (69.95, 6.0, 106),
    (1000.0, 2.0, 3000),
    (50.0, 8.0, 40),
]
rng = np.random.default_rng(42)
rows = []
coefs = []
for cid, (fs, fc, n) in enumerate(CONFIGS):
    t = np.arange(n) / fs
    x = 0.4 * np.sin(2 * np.pi * 0.3 * t) + 0.1 * np.sin(2 * np.pi * 3.1 * t + 0.5) + 0.02 * t + rng.normal(0, 0.004, n)
    fc1 = fs / math.pi * math.atan(math.tan(math.pi * fc / fs) / (math.sqrt(2) - 1) ** 0.25)
    b, a = butter(2, fc1, fs=fs)
    pad = min(n - 1, max(9, math.ceil(3 * fs / fc)))
    y = filtfilt(b, a, x, padtype="odd", padlen=pad)
    coefs.append(f"# config {cid}: fs={fs!r} fc={fc!r} padlen={pad} b={b.tolist()!r} a={a.tolist()!r}")
    rows += [f"{cid},{fs!r},{fc!r},{pad},{i},{float(x[i])!r},{float(y[i])!r}" for i in range(n)]

with open("crates/handstand/tests/fixtures/scipy_filtfilt.csv", "w") as f:
    f.write(f"# Made by tools/make_filter_fixture.py with scipy {scipy.__version__}, numpy {np.__version__}.\n")
    f.write("\n".join(coefs) + "\n")
    f.write("config,fs_hz,cutoff_hz,padlen,index,x,y_scipy\n")
    f.write("\n".join(rows) + "\n")
