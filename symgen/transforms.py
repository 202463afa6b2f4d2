"""Homogeneous transforms in the Khalil-Kleinfinger notation.

``kk_matrix`` is the plain textbook product (eq. [3] with gamma, b): a reference for tests and
for the constant placements Z and E. Models use :func:`compound`, which multiplies the
elementary screws of a run of frames with *parallel* z axes while keeping the rotation about z
pending, so that ``Rot(z, q2) Rot(z, q3)`` becomes ``Rot(z, q2 + q3)`` and the result is
written with S23/C23 directly (the course's contraction) instead of C2 C3 - S2 S3.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .program import Program
from .robot import Frame, Robot, index_label
from .trig import sincos

ELEMENT_NAMES = (("sx", "nx", "ax", "Px"), ("sy", "ny", "ay", "Py"), ("sz", "nz", "az", "Pz"))


def rot_x(a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_z(a: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans(x=0, y=0, z=0) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def kk_matrix(gamma=0, b=0, alpha=0, d=0, theta=0, r=0) -> sp.Matrix:
    """``Rot(z,gamma) Trans(z,b) Rot(x,alpha) Trans(x,d) Rot(z,theta) Trans(z,r)``."""
    return rot_z(gamma) * trans(z=b) * rot_x(alpha) * trans(x=d) * rot_z(theta) * trans(z=r)


def frame_matrix(f: Frame) -> sp.Matrix:
    return kk_matrix(f.gamma, f.b, f.alpha, f.d, f.theta, f.r)


@dataclass
class Placement:
    """A rigid transform as rotation R (3x3) and position p (3x1) expressions."""

    R: sp.Matrix
    p: sp.Matrix

    @staticmethod
    def identity() -> Placement:
        return Placement(sp.eye(3), sp.zeros(3, 1))

    @staticmethod
    def from_matrix(m: sp.Matrix) -> Placement:
        return Placement(m[:3, :3], m[:3, 3])

    def matrix(self) -> sp.Matrix:
        top = self.R.row_join(self.p)
        return top.col_join(sp.Matrix([[0, 0, 0, 1]]))

    def __mul__(self, other: Placement) -> Placement:
        return Placement(self.R * other.R, self.R * other.p + self.p)

    def inverse(self) -> Placement:
        rt = self.R.T
        return Placement(rt, -rt * self.p)

    def named(self, prog: Program, label: str) -> Placement:
        names = [[f"{e}{label}" for e in row] for row in ELEMENT_NAMES]
        m = prog.assign_matrix(names, self.R.row_join(self.p))
        return Placement(m[:, :3], m[:, 3])


def _is_zero(e: sp.Expr) -> bool:
    return e == 0


def compound(prog: Program, frames: list[Frame]) -> Placement:
    """Transform from ant(frames[0]) to frames[-1] for a run of frames along one branch.

    Frames after the first must have alpha = 0 (z parallel to their antecedent's z) for the
    contraction to take place; any frame is accepted and handled exactly.
    """
    R = sp.eye(3)
    p = sp.zeros(3, 1)
    phi = sp.Integer(0)  # pending rotation about the current z axis

    def apply_pending(R, phi):
        if phi == 0:
            return R
        s, c = sincos(prog, phi)
        col0 = R[:, 0] * c + R[:, 1] * s
        col1 = R[:, 1] * c - R[:, 0] * s
        return col0.row_join(col1).row_join(R[:, 2])

    for f in frames:
        phi = phi + f.gamma
        if not _is_zero(f.b):
            p = p + R[:, 2] * f.b  # Rot(z) leaves the z column unchanged
        if not _is_zero(f.alpha):
            R = apply_pending(R, phi)
            phi = sp.Integer(0)
            sa, ca = sincos(prog, f.alpha)
            col1 = R[:, 1] * ca + R[:, 2] * sa
            col2 = R[:, 2] * ca - R[:, 1] * sa
            R = R[:, 0].row_join(col1).row_join(col2)
        if not _is_zero(f.d):
            if phi == 0:
                p = p + R[:, 0] * f.d
            else:
                s, c = sincos(prog, phi)
                p = p + (R[:, 0] * c + R[:, 1] * s) * f.d
        phi = phi + f.theta
        if not _is_zero(f.r):
            p = p + R[:, 2] * f.r
    return Placement(apply_pending(R, phi), p)


def parallel_runs(robot: Robot, chain: list[int]) -> list[list[Frame]]:
    """Split a chain of frames into runs whose frames after the first have alpha = 0."""
    runs: list[list[Frame]] = []
    for j in chain:
        f = robot.frame(j)
        if runs and _is_zero(f.alpha) and runs[-1][-1].j == f.ant:
            runs[-1].append(f)
        else:
            runs.append([f])
    return runs


def forward_transforms(prog: Program, robot: Robot) -> dict[int, Placement]:
    """Named 0Tj for every frame j (0T0 = identity), contracted on parallel axes."""
    T: dict[int, Placement] = {0: Placement.identity()}
    for f in robot.frames:
        # walk up while z_j is parallel to z_ant(j): 0Tj = 0T(anchor) * compound(run)
        run = [f]
        while _is_zero(run[0].alpha) and run[0].ant != 0:
            run.insert(0, robot.frame(run[0].ant))
        anchor = run[0].ant
        T[f.j] = (T[anchor] * compound(prog, run)).named(prog, index_label(0, f.j))
    return T


def backward_transform(prog: Program, robot: Robot, j: int) -> Placement:
    """Named 0Tj computed from the right (``U_k = kTj``, course eq. [17]), contracted."""
    runs = parallel_runs(robot, robot.chain(j))
    U = compound(prog, runs[-1])
    for run in reversed(runs[:-1]):
        U = (compound(prog, run) * U).named(prog, index_label(run[0].ant, j))
    if len(runs) == 1:
        U = U.named(prog, index_label(0, j))
    return U
