"""The validated robot description that every model is built from.

Khalil-Kleinfinger (modified Denavit-Hartenberg) notation: frame j is attached to link j and
``ant(j)Tj = Rot(z, gamma) Trans(z, b) Rot(x, alpha) Trans(x, d) Rot(z, theta) Trans(z, r)``.
Joint j is revolute (sigma = 0, q_j in theta), prismatic (sigma = 1, q_j in r) or the frame is
fixed (sigma = 2, no joint variable).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import sympy as sp

from ..symbolic.names import index_label, symbol  # noqa: F401 (used with the robot)

INERTIAL_KEYS = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FS", "FV")
GEOMETRIC_KEYS = ("gamma", "b", "alpha", "d", "theta", "r")


@dataclass(frozen=True)
class Mimic:
    """A coupled (mimic) joint's constraint q_j = multiplier q_joint + offset: its variable
    is no input of the models but follows joint ``joint`` (an independent joint of the same
    type), as a gear or a linkage drives it. The Jacobian of the coupling, G = dq/dq_a =
    [I; W], is constant (``symgen.models.coupled``)."""

    joint: int
    multiplier: sp.Expr
    offset: sp.Expr


@dataclass(frozen=True)
class Frame:
    j: int
    ant: int
    sigma: int  # 0 revolute, 1 prismatic, 2 fixed
    mu: int  # 1 actuated
    gamma: sp.Expr
    b: sp.Expr
    alpha: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    r: sp.Expr
    q: sp.Symbol | None
    inertia: dict[str, sp.Expr] = field(default_factory=dict)
    limits: tuple[float, float] | None = None
    kv: float | None = None
    ka: float | None = None
    label: str | None = None
    mimic: Mimic | None = None  # a coupled joint: q_j = k q_master + c

    @property
    def is_joint(self) -> bool:
        return self.sigma != 2

    def geometry(self) -> dict[str, sp.Expr]:
        return {k: getattr(self, k) for k in GEOMETRIC_KEYS}


@dataclass(frozen=True)
class Cut:
    """A cut joint of a closed loop (Khalil & Dombre, closed structures): ``frame`` (n+k
    in the table) is carried by link ``frame.ant`` through the cut joint's own variable,
    and when the loop is closed its origin and joint axis coincide with those of frame
    ``closes``, on the link at the other side of the cut joint. It carries no mass."""

    frame: Frame
    closes: int


@dataclass(frozen=True)
class Robot:
    name: str
    frames: tuple[Frame, ...]
    constants: dict[str, float]  # symbol name -> value (non-zero); the symbols stay in the algebra
    parameters: tuple[sp.Symbol, ...]  # symbolic geometric parameters: inputs of generated code
    gravity: tuple[sp.Expr, sp.Expr, sp.Expr]
    Z: sp.Matrix | None = None
    E: sp.Matrix | None = None
    title: str = ""
    source: str = ""
    path: str = ""
    # extra kinematic functions: {"projections": (i, ...), "frames": (k, ...)}
    kinematics: dict = field(default_factory=dict)
    # inverse geometric model: {"fixed": (frame j, ...), "task": ("Px", ...)}
    igm: dict = field(default_factory=dict)
    # what the table leaves to an assumption (description.errors.Problem, printed as warnings)
    notes: tuple = ()
    # a free 6-DOF base (frame 0 moves) and the base link's XX..M (about O_0, in frame 0)
    floating: bool = False
    base_inertia: dict = field(default_factory=dict)
    # the cut joints of a closed structure (frames n+1..n+B of the table); frames 1..n are
    # its equivalent tree, on which every tree model is built
    cuts: tuple[Cut, ...] = ()
    # a parallel robot (table key ``parallel``): {"platform": P, "coordinates": (frame j of
    # each virtual joint, in the order of the platform coordinates x)}; empty otherwise
    parallel: dict = field(default_factory=dict)

    @property
    def closed(self) -> bool:
        return bool(self.cuts)

    @property
    def actuated(self) -> tuple[Frame, ...]:
        """The actuated joints (mu = 1); all joints of an open structure."""
        return tuple(f for f in self.joints if f.mu == 1)

    @property
    def passive(self) -> tuple[Frame, ...]:
        """The tree's passive joints (mu = 0), solved from the loop constraints."""
        return tuple(f for f in self.joints if f.mu == 0)

    @property
    def coupled(self) -> bool:
        """Some joints follow others (``mimic``): the models take the independent ones."""
        return any(f.mimic is not None for f in self.frames)

    @property
    def independent(self) -> tuple[Frame, ...]:
        """The joints whose variables the generated functions take: all of them but the
        mimic joints (whose variables follow their masters')."""
        return tuple(f for f in self.joints if f.mimic is None)

    @property
    def nq(self) -> int:
        """The number of joint variables the generated functions take (``<NAME>_NQ``): the
        independent joints (the tree's joints of a closed structure, all of its joints for
        an open robot without mimic joints)."""
        return len(self.independent)

    @property
    def n_frames(self) -> int:
        return len(self.frames)

    @property
    def joints(self) -> tuple[Frame, ...]:
        return tuple(f for f in self.frames if f.is_joint)

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        return tuple(f.q for f in self.joints)

    @property
    def dof(self) -> int:
        return len(self.joints)

    def frame(self, j: int) -> Frame:
        return self.frames[j - 1]

    def chain(self, j: int) -> list[int]:
        """Frames from the first after the base to j, following ant (a tree branch)."""
        path = []
        while j != 0:
            path.append(j)
            j = self.frame(j).ant
        return path[::-1]

    def terminal_frames(self) -> list[int]:
        """Frames that are no frame's antecedent (the end of each branch), in order."""
        ants = {f.ant for f in self.frames}
        return [f.j for f in self.frames if f.j not in ants]

    @functools.cached_property
    def constant_symbols(self) -> dict[sp.Symbol, float]:
        """The table's named constants as symbols (computed once: the robot is frozen;
        callers must not modify the returned dict)."""
        return {symbol(k): v for k, v in sorted(self.constants.items())}


def unknown_inertia(robot: Robot) -> Robot:
    """``robot`` with every inertial parameter symbolic (XXj ... FVj), the unknowns of
    identification: a fixed frame keeps its body only (no joint: no IA, FS, FV), a passive
    joint has no rotor (IA = 0), and a floating base link gets XX0 ... M0."""
    import dataclasses

    body = INERTIAL_KEYS[:10]
    frames = []
    for f in robot.frames:
        keys = INERTIAL_KEYS if f.is_joint else body
        inertia = {k: (symbol(f"{k}{f.j}") if k in keys and not (k == "IA" and f.mu == 0)
                       else sp.Integer(0)) for k in INERTIAL_KEYS}
        frames.append(dataclasses.replace(f, inertia=inertia))
    base = {k: symbol(f"{k}0") for k in body} if robot.floating else robot.base_inertia
    return dataclasses.replace(robot, frames=tuple(frames), notes=(), base_inertia=base)
