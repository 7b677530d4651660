"""Writes crates/handstand/tests/fixtures/pinocchio_rnea.csv: Pinocchio's recursive Newton-Euler
inverse dynamics (rnea) of the planar three-link chain, for random bodies, postures and
motions, for crates/handstand/tests/pinocchio_rnea.rs to compare against.

The chain: three revolute joints about z, the first at the origin (the wrist on the bar),
each next one at the end of the previous link along its x axis; link i has mass m_i, its CM
r_i along its axis, moment of inertia I_i about the CM about z; gravity (0, -9.81, 0).
Pinocchio's joint coordinates are the relative angles q = (theta1, theta2 - theta1,
theta3 - theta2); its joint torques are handstand's T_wrist, T_shoulder, T_hip, and
data.f[i] (rotated to the world) the force on link i from the body before it.

Usage: python3 tools/make_pinocchio_fixture.py   (needs `pip install pin numpy`; run from the repo root)
"""
import numpy as np
import pinocchio as pin

rng = np.random.default_rng(1988)
rows = []
for case in range(60):
    m = rng.uniform([4, 25, 15], [10, 50, 30])
    length = rng.uniform([0.45, 0.40, 0.70], [0.75, 0.70, 1.05])
    r = length * rng.uniform(0.3, 0.7, 3)
    inertia = m * (length * rng.uniform(0.25, 0.55, 3)) ** 2
    model = pin.Model()
    model.gravity.linear = np.array([0.0, -9.81, 0.0])
    parent = 0
    for i in range(3):
        placement = pin.SE3(np.eye(3), np.array([length[i - 1] if i > 0 else 0.0, 0.0, 0.0]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
        # A thin rod about its axis: tiny inertia about x, I_i about y and z.
        body = pin.Inertia(m[i], np.array([r[i], 0.0, 0.0]), np.diag([1e-6, inertia[i], inertia[i]]))
        model.appendBodyToJoint(parent, body, pin.SE3.Identity())
    data = model.createData()
    q = rng.uniform(-np.pi, np.pi, 3)
    v = rng.uniform(-3, 3, 3)
    a = rng.uniform(-6, 6, 3)
    if case < 5:  # static postures, for the statics check in isolation
        v[:] = 0.0
        a[:] = 0.0
    tau = pin.rnea(model, data, q, v, a).copy()
    f_local = [data.f[i].linear.copy() for i in range(1, 4)]
    pin.forwardKinematics(model, data, q)  # joint placements in the world, to rotate the forces
    forces = []
    for i in range(1, 4):
        f_world = data.oMi[i].rotation @ f_local[i - 1]
        forces += [f_world[0], f_world[1]]
    rows.append(np.concatenate([m, length, r, inertia, q, v, a, tau, forces]))

header = ["m1", "m2", "m3", "l1", "l2", "l3", "r1", "r2", "r3", "I1", "I2", "I3", "q1", "q2", "q3", "v1", "v2", "v3",
          "a1", "a2", "a3", "tau1", "tau2", "tau3", "F1x", "F1y", "F2x", "F2y", "F3x", "F3y"]
with open("crates/handstand/tests/fixtures/pinocchio_rnea.csv", "w") as f:
    f.write(f"# Made by tools/make_pinocchio_fixture.py with Pinocchio {pin.__version__}.\n")
    f.write(",".join(header) + "\n")
    for row in rows:
        f.write(",".join(repr(float(x)) for x in row) + "\n")
