"""Quickstart: read a trial, analyse it, and plot the shoulder torque against the shoulder
angle (with matplotlib, if installed).

    python python/examples/quickstart.py [TRIAL] [SUBJECT] [FIGURE.png]

Defaults to the repository's examples/subject1.csv, a SYNTHETIC press made by this project's
model, not a measurement. Run it cell by cell in a notebook, or as a script.
"""

import pathlib
import sys

import handstand

REPO = pathlib.Path(__file__).resolve().parents[2]
trial_path = sys.argv[1] if len(sys.argv) > 1 else REPO / "examples" / "subject1.csv"
subject_path = sys.argv[2] if len(sys.argv) > 2 else REPO / "examples" / "subject1.toml"
figure_path = sys.argv[3] if len(sys.argv) > 3 else "shoulder_torque.png"

# %% Read the trial: any format `handstand analyze` reads, with its options as keywords.
trial = handstand.read_trial(trial_path)
print(f"{len(trial)} frames, {trial.time_s[0]:.2f}-{trial.time_s[-1]:.2f} s")

# %% Analyse it: joint forces and torques, balance and phases.
analysis = handstand.analyze(trial, subject=subject_path)
summary = analysis.summary
series = analysis.columns  # numpy arrays; analysis.timeseries is a DataFrame with pandas
peak = abs(series["T_shoulder_Nm"]).max()
print(f"peak shoulder torque {peak:.1f} N·m, {summary['frames']} frames analysed")

# %% Plot the shoulder torque against the shoulder angle.
try:
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure (pip install matplotlib)")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(series["shoulder_angle_deg"], series["T_shoulder_Nm"])
    ax.set_xlabel("shoulder angle (deg)")
    ax.set_ylabel("shoulder torque (N·m)")
    ax.set_title(f"{pathlib.Path(trial.source).name} (SYNTHETIC)" if trial.synthetic else pathlib.Path(trial.source).name)
    fig.tight_layout()
    fig.savefig(figure_path, dpi=100)
    print(f"wrote {figure_path}")
