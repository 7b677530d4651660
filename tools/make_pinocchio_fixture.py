"""Writes Pinocchio's recursive Newton-Euler inverse dynamics (rnea) of planar chains pinned at
the hand, for random bodies, postures and motions, for crates/handstand/tests/pinocchio_rnea.rs
to compare against:

- crates/handstand/tests/fixtures/pinocchio_rnea.csv: the three-link press model (60 cases);
- crates/handstand/tests/fixtures/pinocchio_rnea_n{3,4,5}.csv: the chain of any number of
  links (docs/CHAIN.md) with 3, 4 and 5 links (40 cases each): arms, trunk, legs; forearms,
  upper arms, trunk, legs; and the legs split at the knee too.

The chain: revolute joints about z, the first at the origin (the wrist on the bar), each next
one at the end of the previous link along its x axis; link i has mass m_i, its CM r_i along its
axis, moment of inertia I_i about the CM about z; gravity (0, -9.81, 0). Pinocchio's joint
coordinates are the relative angles q = (theta1, theta2 - theta1, ...); its joint torques are
handstand's joint torques, and data.f[i] (rotated to the world) the force on link i from the
body before it.

Usage: python3 tools/make_pinocchio_fixture.py   (needs `pip install pin numpy`; run from the repo root)
"""
import numpy as np
import pinocchio as pin


def rnea_rows(rng, mass_bounds, length_bounds, cases):
    """One row per case: m, l, r, I, q, v, a (n each), tau (n), then F_ix, F_iy per link."""
    n = len(mass_bounds[0])
    rows = []
    for case in range(cases):
        m = rng.uniform(*mass_bounds)
        length = rng.uniform(*length_bounds)
        r = length * rng.uniform(0.3, 0.7, n)
        inertia = m * (length * rng.uniform(0.25, 0.55, n)) ** 2
        model = pin.Model()
        model.gravity.linear = np.array([0.0, -9.81, 0.0])
        parent = 0
        for i in range(n):
            placement = pin.SE3(np.eye(3), np.array([length[i - 1] if i > 0 else 0.0, 0.0, 0.0]))
            parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
            # A thin rod about its axis: tiny inertia about x, I_i about y and z.
            body = pin.Inertia(m[i], np.array([r[i], 0.0, 0.0]), np.diag([1e-6, inertia[i], inertia[i]]))
            model.appendBodyToJoint(parent, body, pin.SE3.Identity())
        data = model.createData()
        q = rng.uniform(-np.pi, np.pi, n)
        v = rng.uniform(-3, 3, n)
        a = rng.uniform(-6, 6, n)
        if case < 5:  # static postures, for the statics check in isolation
            v[:] = 0.0
            a[:] = 0.0
        tau = pin.rnea(model, data, q, v, a).copy()
        f_local = [data.f[i].linear.copy() for i in range(1, n + 1)]
        pin.forwardKinematics(model, data, q)  # joint placements in the world, to rotate the forces
        forces = []
        for i in range(1, n + 1):
            f_world = data.oMi[i].rotation @ f_local[i - 1]
            forces += [f_world[0], f_world[1]]
        rows.append(np.concatenate([m, length, r, inertia, q, v, a, tau, forces]))
    return rows


def write(path, n, rows):
    header = [f"{k}{i + 1}" for k in ["m", "l", "r", "I", "q", "v", "a", "tau"] for i in range(n)]
    header += [f"F{i + 1}{axis}" for i in range(n) for axis in "xy"]
    with open(path, "w") as f:
        f.write(f"# Made by tools/make_pinocchio_fixture.py with Pinocchio {pin.__version__}.\n")
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(repr(float(x)) for x in row) + "\n")


write("crates/handstand/tests/fixtures/pinocchio_rnea.csv", 3,
      rnea_rows(np.random.default_rng(1988), ([4, 25, 15], [10, 50, 30]), ([0.45, 0.40, 0.70], [0.75, 0.70, 1.05]), 60))
chains = {
    3: (([4, 25, 15], [10, 50, 30]), ([0.45, 0.40, 0.70], [0.75, 0.70, 1.05])),
    4: (([2, 3, 25, 15], [5, 6, 50, 30]), ([0.22, 0.25, 0.40, 0.70], [0.35, 0.38, 0.70, 1.05])),
    5: (([2, 3, 25, 10, 4], [5, 6, 50, 22, 9]), ([0.22, 0.25, 0.40, 0.35, 0.35], [0.35, 0.38, 0.70, 0.55, 0.55])),
}
for n, (mass_bounds, length_bounds) in chains.items():
    write(f"crates/handstand/tests/fixtures/pinocchio_rnea_n{n}.csv", n,
          rnea_rows(np.random.default_rng(2026 + n), mass_bounds, length_bounds, 40))
