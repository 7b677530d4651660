"""OpenSim's own readers load handstand's .sto and .trc files, with the values handstand wrote.

Runs `handstand analyze --sto --trc` on a shipped example, then reads angles.sto and loads.sto
with opensim.TimeSeriesTable and markers.trc with opensim.TimeSeriesTableVec3 (the `opensim`
package from PyPI, 4.6), and compares every value with timeseries.csv.

Usage: python3 tests/opensim/check_opensim.py path/to/handstand
Prints '3 passed, 0 failed' (or what failed) and exits non-zero on any failure.
"""
import csv
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import opensim as osim

repo = Path(__file__).resolve().parents[2]
binary = sys.argv[1]
out = Path(tempfile.mkdtemp(prefix="handstand-opensim-"))
subprocess.run([binary, "analyze", str(repo / "examples/subject1.csv"), "--subject", str(repo / "examples/subject1.toml"),
                "--out", str(out), "--sto", "--trc", "--quiet"], check=True)
with open(out / "timeseries.csv") as f:
    rows = list(csv.DictReader(f))
# timeseries.csv carries 6 decimals; the OpenSim files full precision.
TOL = 1e-6 * 0.5 + 1e-9
passed, failed = 0, []


def check(name, table, columns):
    global passed
    times = list(table.getIndependentColumn())
    errors = []
    if len(times) != len(rows):
        errors.append(f"{len(times)} rows, timeseries.csv has {len(rows)}")
    for label, csv_column, scale in columns:
        column = table.getDependentColumn(label)
        worst = max(abs(column[i] - float(rows[i][csv_column]) * scale) for i in range(len(rows)))
        # Angles in degrees and torques in N m carry 6 decimals in the CSV.
        if worst > TOL * max(1.0, scale):
            errors.append(f"{label}: differs from {csv_column} by {worst}")
    worst_t = max(abs(times[i] - float(rows[i]["time_s"])) for i in range(len(rows)))
    if worst_t > TOL:
        errors.append(f"time differs by {worst_t}")
    if errors:
        failed.append(f"{name}: " + "; ".join(errors))
    else:
        passed += 1


angles = osim.TimeSeriesTable(str(out / "angles.sto"))
if angles.getTableMetaDataAsString("inDegrees") != "yes":
    failed.append("angles.sto: inDegrees is not yes")
check("angles.sto", angles, [("wrist_angle", "theta1_deg", 1.0), ("shoulder_angle", "shoulder_angle_deg", 1.0),
                             ("hip_angle", "hip_angle_deg", 1.0), ("trunk_angle", "theta2_deg", 1.0),
                             ("legs_angle", "theta3_deg", 1.0), ("cm_angle", "cm_angle_deg", 1.0)])
loads = osim.TimeSeriesTable(str(out / "loads.sto"))
check("loads.sto", loads, [("wrist_flexion_moment", "T_wrist_Nm", 1.0), ("shoulder_flexion_moment", "T_shoulder_Nm", 1.0),
                           ("hip_flexion_moment", "T_hip_Nm", 1.0), ("wrist_tx_force", "F_wrist_x_N", 1.0),
                           ("wrist_ty_force", "F_wrist_y_N", 1.0), ("shoulder_tx_force", "F_shoulder_x_N", 1.0),
                           ("shoulder_ty_force", "F_shoulder_y_N", 1.0), ("hip_tx_force", "F_hip_x_N", 1.0),
                           ("hip_ty_force", "F_hip_y_N", 1.0)])

markers = osim.TimeSeriesTableVec3(str(out / "markers.trc"))
errors = []
if markers.getTableMetaDataAsString("Units") != "m":
    errors.append("Units is not m")
for joint in ("wrist", "shoulder", "hip", "ankle"):
    column = markers.getDependentColumn(joint)
    worst = max(max(abs(column[i].get(0) - float(rows[i][f"{joint}_x_m"])), abs(column[i].get(1) - float(rows[i][f"{joint}_y_m"])),
                    abs(column[i].get(2))) for i in range(len(rows)))
    if worst > TOL:
        errors.append(f"{joint}: differs by {worst}")
if markers.getNumRows() != len(rows):
    errors.append(f"{markers.getNumRows()} rows, timeseries.csv has {len(rows)}")
if errors:
    failed.append("markers.trc: " + "; ".join(errors))
else:
    passed += 1

for f in failed:
    print("FAILED", f)
print(f"{passed} passed, {len(failed)} failed")
sys.exit(1 if failed else 0)
