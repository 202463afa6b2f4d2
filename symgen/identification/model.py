"""The identification model of a robot table (course eq. [140]; Khalil & Dombre ch. 12):

    Gamma = Phi(q, qd, qdd) chi + FO,     chi = K phi

with chi the base parameters of the robot whose every inertial parameter, rotor inertia and
friction coefficient is unknown (whatever numbers the table holds are only a prior), phi the
standard parameters frame by frame (XX XY XZ YY YZ ZZ MX MY MZ M, then IA FS FV for a
joint), and FO a torque offset per joint (sensor or amplifier offset). Phi is the regressor
symgen generates, compiled here in memory and called on all samples at once (its NumPy
batch form); K comes from the grouping relations of the base parameters."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..models.base_parameters import BaseParameters
from ..multibody.robot import INERTIAL_KEYS, Robot, symbol, unknown_inertia

BODY_KEYS = INERTIAL_KEYS[:10]
JOINT_KEYS = INERTIAL_KEYS[10:]


class ModelError(Exception):
    """The table cannot be identified as it stands (the message says why)."""


def standard_names(robot: Robot) -> list[str]:
    return [f"{k}{f.j}" for f in robot.frames
            for k in (INERTIAL_KEYS if f.is_joint else BODY_KEYS)]


@dataclass
class IdentificationModel:
    robot: Robot  # the table as given
    unknown: Robot  # the same with every inertial parameter symbolic
    base: BaseParameters
    std_names: list[str]  # phi, in order
    K: np.ndarray  # (b, p): chi = K phi
    prior: np.ndarray  # (p,) the table's numbers (0 where the table is symbolic)
    batch_regressor: object  # (N, n) x3 -> (N, n, b)
    build_seconds: float

    @property
    def n(self) -> int:
        return self.robot.dof

    @property
    def base_names(self) -> list[str]:
        return list(self.base.names)

    @property
    def names(self) -> list[str]:
        """Columns of W: the base parameters, then the offsets FO1..FOn."""
        return self.base_names + [f"FO{f.j}" for f in self.robot.joints]

    def observation(self, q, qd, qdd) -> np.ndarray:
        """W (N, n, b + n) with Gamma[k] = W[k] @ [chi; FO]."""
        q, qd, qdd = (np.atleast_2d(np.asarray(a, float)) for a in (q, qd, qdd))
        Phi = np.asarray(self.batch_regressor(q, qd, qdd)).reshape(q.shape[0], self.n, -1)
        offsets = np.broadcast_to(np.eye(self.n), (q.shape[0], self.n, self.n))
        return np.concatenate([Phi, offsets], axis=2)

    def relation(self, k: int) -> str:
        return str(self.base.values[k])


def with_values(robot: Robot, values: dict[str, float]) -> Robot:
    """The table's symbolic lengths and gravity given numbers (``--values``): the lengths
    become constants, the gravity components numbers."""
    given = {s.name: float(values[s.name]) for s in robot.parameters if s.name in values}
    gravity = tuple(sp.sympify(g).subs({symbol(k): v for k, v in values.items()})
                    for g in robot.gravity)
    return dataclasses.replace(
        robot, constants={**robot.constants, **{k: v for k, v in given.items() if v != 0}},
        parameters=tuple(s for s in robot.parameters if s.name not in given),
        gravity=gravity)


def _check_numeric(robot: Robot) -> None:
    if robot.coupled:
        raise ModelError(
            f"{robot.path}: the table has mimic joints; identification does not take "
            "couplings into account yet (its regressor is the tree's): make the coupled "
            "joints independent in a copy of the table, or identify without them")
    if robot.parameters:
        raise ModelError(
            f"{robot.path}: the lengths {', '.join(s.name for s in robot.parameters)} have "
            "no value; identification needs the geometry in numbers (give them under "
            "constants: or with --values)")
    grav = [g for g in robot.gravity if not sp.sympify(g).is_number]
    if grav:
        raise ModelError(f"{robot.path}: gravity is symbolic; identification needs it in "
                         "numbers (gravity: [0, 0, -9.81])")


def build(robot: Robot) -> IdentificationModel:
    """Generate the regressor of ``robot`` with unknown inertia and compile it in memory."""
    import time

    from ..codegen import build as codegen
    from ..models.dynamics import base_of

    _check_numeric(robot)
    t0 = time.perf_counter()
    unknown = unknown_inertia(robot)
    base = base_of(unknown)
    built = codegen.build_models(unknown, ("regressor",), jobs=1)
    files = codegen.render(unknown, built, ("python",), "double", ("regressor",))
    namespace: dict = {}
    source = files[f"{robot.name}.py"]
    exec(compile(source, f"<symgen regressor of {robot.name}>", "exec"), namespace)
    if tuple(namespace["BASE_NAMES"]) != tuple(base.names):
        raise RuntimeError("regressor columns differ from the base parameters")
    names = standard_names(unknown)
    syms = [symbol(s) for s in names]
    consts = unknown.constant_symbols
    values = [sp.expand(sp.sympify(v).subs(consts)) for v in base.values]
    K, rest = sp.linear_eq_to_matrix(values, syms)
    if any(x != 0 for x in rest):
        raise RuntimeError("a grouping relation is not linear in the standard parameters")
    K = np.array(K.tolist(), dtype=float)
    prior = []
    for f in robot.frames:
        for k in (INERTIAL_KEYS if f.is_joint else BODY_KEYS):
            e = sp.sympify(f.inertia[k]).subs(consts)
            prior.append(float(e) if e.is_number else 0.0)
    return IdentificationModel(robot, unknown, base, names, K, np.array(prior),
                               namespace["_batch_regressor"], time.perf_counter() - t0)
