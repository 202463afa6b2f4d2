"""Independent numeric reference for Khalil-Kleinfinger tables (numpy only, and Pinocchio).

Nothing here uses symgen's algebra: only the parsed table (numbers and the joint types)."""

from __future__ import annotations

import numpy as np
import sympy as sp

from symgen.robot import Robot


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x=0.0, y=0.0, z=0.0):
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def kk(gamma, b, alpha, d, theta, r):
    """Course eq. [3] with gamma, b: Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r)."""
    return rot_z(gamma) @ trans(z=b) @ rot_x(alpha) @ trans(x=d) @ rot_z(theta) @ trans(z=r)


def numeric_values(robot: Robot, rng: np.random.Generator | None = None) -> dict:
    """Values for every symbol of the table: constants, and random symbolic parameters."""
    vals = {sp.Symbol(k, real=True): v for k, v in robot.constants.items()}
    rng = rng or np.random.default_rng(0)
    for s in robot.parameters:
        vals[s] = float(rng.uniform(0.2, 0.8))
    return vals


def geom_vector(robot: Robot, values: dict) -> np.ndarray:
    return np.array([values[s] for s in robot.parameters], dtype=float)


def frame_numbers(robot: Robot, values: dict, q: np.ndarray):
    """Numeric (gamma, b, alpha, d, theta, r) of every frame at joint values q."""
    qv = dict(zip(robot.q, q))
    out = []
    for f in robot.frames:
        subs = {**values, **qv}
        out.append([float(sp.sympify(getattr(f, k)).subs(subs))
                    for k in ("gamma", "b", "alpha", "d", "theta", "r")])
    return out


def placement(robot: Robot, values: dict, which, q):
    """Numeric 4x4 Z or E (identity when absent)."""
    m = getattr(robot, which)
    if m is None:
        return np.eye(4)
    return np.array(m.subs(values), dtype=float)


def forward(robot: Robot, values: dict, q: np.ndarray) -> dict[int, np.ndarray]:
    """0Tj for every frame by the plain product of elementary transforms."""
    nums = frame_numbers(robot, values, q)
    T = {0: np.eye(4)}
    for f, p in zip(robot.frames, nums):
        T[f.j] = T[f.ant] @ kk(*p)
    return T


def pinocchio_model(robot: Robot, values: dict):
    """A Pinocchio model with joint j = frame j (revolute about z / prismatic along z).

    Joint placement: Rz(gamma) Tz(b) Rx(alpha) Tx(d) times the constant part of
    Rz(theta) Tz(r), i.e. the offsets of theta (revolute) or r (prismatic)."""
    import pinocchio as pin

    model = pin.Model()
    ids = {0: 0}
    for f in robot.frames:
        if not f.is_joint:
            raise NotImplementedError("fixed frames are not mapped to Pinocchio joints")
        g = {k: float(sp.sympify(getattr(f, k)).subs(values).subs({f.q: 0}))
             for k in ("gamma", "b", "alpha", "d", "theta", "r")}
        M = kk(g["gamma"], g["b"], g["alpha"], g["d"], g["theta"], g["r"])
        se3 = pin.SE3(M[:3, :3], M[:3, 3])
        joint = pin.JointModelRZ() if f.sigma == 0 else pin.JointModelPZ()
        ids[f.j] = model.addJoint(ids[f.ant], joint, se3, f"joint{f.j}")
    return model, ids


def add_tool_frame(model, robot: Robot, values: dict, parent_joint: int):
    """A Pinocchio operational frame at E (tool frame) on the last joint."""
    import pinocchio as pin

    E = placement(robot, values, "E", None)
    return model.addFrame(pin.Frame("tool", parent_joint, 0, pin.SE3(E[:3, :3], E[:3, 3]),
                                    pin.FrameType.OP_FRAME))


def random_state(robot: Robot, rng):
    q = rng.uniform(-np.pi, np.pi, robot.dof)
    for k, f in enumerate(robot.joints):
        if f.sigma == 1:
            q[k] = rng.uniform(-0.5, 0.5)
    return q, rng.uniform(-2, 2, robot.dof), rng.uniform(-3, 3, robot.dof)
