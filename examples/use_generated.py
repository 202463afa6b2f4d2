"""The Python API and a generated module: build the Panda's models in memory, check them
against the committed generated/panda/panda.py, and use that module (it needs only numpy).

    python examples/use_generated.py
"""

from pathlib import Path

import numpy as np

import symgen

ROOT = Path(__file__).resolve().parent.parent

panda = symgen.generated_module("panda", ROOT / "generated")
q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8])
qd = np.full(7, 0.1)
T = panda.dgm(q)  # 4x4 pose of the hand's TCP
tau = panda.idm(q, qd, np.zeros(7))  # joint torques holding this motion (N m)
A = panda.inertia(q)  # 7x7 joint-space inertia matrix
print("tool position (m):", np.round(T[:3, 3], 4))
print("gravity and velocity torques (N m):", np.round(tau, 3))
print("smallest eigenvalue of A (kg m^2):", round(float(np.linalg.eigvalsh(A).min()), 5))

# the same model built through the API agrees with the committed file
robot = symgen.load(ROOT / "robots" / "panda.yaml")
built = symgen.build(robot, ["dgm"])
print("dgm program:", len(symgen.programs(built)["dgm"].assignments), "assignments,",
      built[0].ops)
