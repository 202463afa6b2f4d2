"""Khalil-Kleinfinger frames for the joint axes of a URDF, chosen closest to the URDF's own
link frames.

At q = 0 every joint axis is a line. Frame j must have z_j on axis j, pointing along the
URDF's axis (so that q_j is the URDF's joint value), and x_j on a common perpendicular of
axis j and the axis of a successor (course section 1.2.1; Khalil & Kleinfinger's trees,
Khalil & Dombre section 7.2): that fixes the frame when the two axes are skew or meet,
up to the sign of x_j; it leaves the origin free along axis j when they are parallel, and
x_j free too when they coincide or frame j has no successor. Among the valid frames,
:func:`place_joint` takes the one closest to the URDF link frame that joint j moves (the
sign of x_j nearest the link's x axis, the free origin at the link's origin, a free x_j
along the link's x axis), so that a URDF whose link frames are Khalil-Kleinfinger frames
(every export-urdf, Franka's) gives back those frames, with zero offsets where the file
allows; frame 0 is the link that carries joint 1 when it is valid (:func:`place_base`).
:func:`decompose` gives the (gamma, b, alpha, d, theta, r) of a frame in its antecedent.

The constructions are stable for nearly parallel axes, which meet far away: the direction
of the common perpendicular is the cross product of the two axes computed exactly
(rational arithmetic on the doubles, rounded once), so that it is perpendicular to both to
a few units of 1e-16 however small the angle between them, and the feet come from the
cross products, not from 1 - cos^2 (which loses every digit below sqrt(1e-16)).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from ...numerics.numeric_robot import kk
from .read import SNAP_LENGTH

# Two axes whose unit vectors' cross product is below this are parallel: the pose error
# of treating them so is below PARALLEL times the robot's reach (1e-14 m for 1 m).
PARALLEL = 1e-14
# A URDF link frame within this (relative to its distance from the base, at least 1 m)
# of a valid Khalil-Kleinfinger frame is that frame: what is left is rounding of the
# file's numbers (an export-urdf of a table writes them to 1e-16).
VALID = 1e-13
# Cosine below which the URDF link's x axis does not choose the sign of x_j.
TIE = 1e-9


def exact_cross(a, b) -> np.ndarray:
    """a x b with each component exact before one rounding (the doubles as rationals):
    perpendicular to a and b to rounding however close to parallel they are."""
    fa, fb = [Fraction(float(v)) for v in a], [Fraction(float(v)) for v in b]
    return np.array([float(fa[1] * fb[2] - fa[2] * fb[1]), float(fa[2] * fb[0] - fa[0] * fb[2]),
                     float(fa[0] * fb[1] - fa[1] * fb[0])])


def rigid_inverse(T) -> np.ndarray:
    """The inverse of a rigid transform, (R^T, -R^T p)."""
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def unit(v) -> np.ndarray:
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def frame(origin, z, x) -> np.ndarray:
    """The homogeneous frame with axes x, z x x, z at ``origin``."""
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def common_perpendicular(p1, u1, p2, u2):
    """Of the lines (p1, u1) and (p2, u2), unit directions: ``(foot on line 1, unit
    direction u1 x u2 / |u1 x u2|, foot on line 2)``, or None when they are parallel."""
    n = exact_cross(u1, u2)
    nn = float(n @ n)
    if math.sqrt(nn) <= PARALLEL:
        return None
    w = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)
    s = float(np.cross(w, u2) @ n) / nn
    t = float(np.cross(w, u1) @ n) / nn
    return p1 + s * u1, n / math.sqrt(nn), p2 + t * u2


# The rounding of a table's products of transforms, per metre of the lengths they carry
# (a few 1e-16 per factor, for tens of factors): what an exact frame at distance D loses.
ROUNDING = 1e-15


def read_as_parallel(p1, u1, p2, u2, size: float) -> tuple[float, float] | None:
    """(angle, distance of the meeting point) of the axis lines (p1, u1) and (p2, u2)
    when they are to be read as parallel, else None. Nearly parallel axes meet far away,
    D from p1, where the common perpendicular, and so a Khalil-Kleinfinger frame, must be:
    the exact table then loses about ROUNDING * D to rounding, while reading the axes as
    parallel moves the robot by at most the angle times its size. The more accurate of the
    two is taken: parallel when angle * size < ROUNDING * D (1.3e-13 rad between Romeo's
    finger axes, whose exact frame would be 8e10 m away), exact otherwise (4.6e-5 rad,
    2.5 km away: rounding 2.5e-12 m)."""
    n = exact_cross(u1, u2)
    angle = float(np.linalg.norm(n))
    if angle <= PARALLEL:
        return angle, math.inf
    normal = common_perpendicular(p1, u1, p2, u2)
    dist = float(np.linalg.norm(normal[0] - p1))
    return (angle, dist) if angle * size < ROUNDING * dist else None


def snap_parallel(p1, u1, p2, u2, size: float, snaps) -> np.ndarray:
    """u2, or +-u1 when the two axes are read as parallel (:func:`read_as_parallel`),
    the change recorded in ``snaps`` (read.Snaps: the note, and the self-check's
    tolerance)."""
    par = read_as_parallel(p1, u1, p2, u2, size)
    if par is None or par[0] == 0:
        return u2
    if par[0] > 1e-15:
        snaps.parallel = max(snaps.parallel, par[0])
        snaps.far = max(snaps.far, par[1]) if math.isfinite(par[1]) else snaps.far
    return u1 if u1 @ u2 > 0 else -u1


def _signed(x, guide, toward=None):
    """+-x: nearest ``guide`` (a URDF link's x axis), else pointing ``toward``, else x."""
    c = float(x @ guide) if guide is not None else 0.0
    if abs(c) > TIE:
        return x if c > 0 else -x
    if toward is not None and np.linalg.norm(toward) > SNAP_LENGTH:
        return x if x @ toward >= 0 else -x
    return x


def _projected(x, z):
    """x made perpendicular to the unit z, unit; None when x is (nearly) along z."""
    if x is None:
        return None
    v = x - (x @ z) * z
    nv = np.linalg.norm(v)
    return v / nv if nv > 1e-6 else None


def any_perpendicular(z) -> np.ndarray:
    v = np.cross(z, [1.0, 0, 0])
    if np.linalg.norm(v) < 1e-6:
        v = np.cross(z, [0, 1.0, 0])
    return unit(v)


def _candidate(guide, p, u, succ, fallback_x=None):
    """The valid frame on axis line (p, u) for the successor line ``succ`` = (p2, u2),
    closest to the URDF link frame ``guide``."""
    gx, go = guide[:3, 0], guide[:3, 3]
    o_free = p + float((go - p) @ u) * u  # the link's origin, on the axis
    if succ is None:
        x = _projected(gx, u)
        if x is None:
            x = _projected(fallback_x, u)
        return frame(o_free, u, x if x is not None else any_perpendicular(u))
    p2, u2 = succ
    normal = common_perpendicular(p, u, p2, u2)
    if normal is not None:
        a, x, b = normal
        return frame(a, u, _signed(x, gx, b - a))
    v = (p2 - p) - float((p2 - p) @ u) * u
    if np.linalg.norm(v) > SNAP_LENGTH:  # parallel: x towards the other line
        return frame(o_free, u, _signed(unit(v), gx))
    return _candidate(guide, p, u, None, fallback_x)  # the same line: x free


def _close(F, guide, scale) -> bool:
    return (np.abs(F[:3, 0] - guide[:3, 0]).max() <= 1e-9
            and np.abs(F[:3, 3] - guide[:3, 3]).max() <= VALID * scale)


def place_joint(guide, p, u, successors, fallback_x=None) -> np.ndarray:
    """Frame j on the axis line (p, u) (u the URDF's axis direction, unit): x_j on the
    common perpendicular with the first successor line (point, unit direction) of
    ``successors`` for which that frame is the URDF link frame ``guide`` (4x4, at q = 0),
    else the first successor; the sign of x_j and the free origin and x_j nearest the
    link frame. No successor: x_j the link's x axis made perpendicular to z_j (or
    ``fallback_x`` so made, or any), origin the link's."""
    scale = 1.0 + float(np.abs(guide[:3, 3]).max())
    cands = [_candidate(guide, p, u, s, fallback_x) for s in successors]
    for F in cands:
        if _close(F, guide, scale):
            return F
    return cands[0] if cands else _candidate(guide, p, u, None, fallback_x)


def valid_base(C, line) -> bool:
    """Whether frame C can be the antecedent of a frame on ``line`` = (p, u) without branch
    parameters: its x axis perpendicular to the line and meeting it."""
    p, u = line
    x, o = C[:3, 0], C[:3, 3]
    scale = 1.0 + float(np.abs(o).max()) + float(np.abs(p).max())
    if abs(float(x @ u)) > VALID:
        return False
    n = exact_cross(x, u)
    return abs(float((p - o) @ unit(n))) <= VALID * scale


def place_base(guides, successors, first) -> np.ndarray:
    """Frame 0 of a fixed base: the first URDF link frame of ``guides`` (the link that
    carries joint 1, then the base link) that is a valid antecedent of one of the
    ``successors`` lines (Z = that link's placement, often I); else ``first``, frame 1 at
    q = 0 (alpha_1 = d_1 = 0, theta_1 = q_1, r_1 = 0: the placement goes into Z whole,
    rather than a frame turned by a few 1e-7 rad towards an axis offset by the file's
    rounding)."""
    for C in guides:
        if any(valid_base(C, s) for s in successors):
            return C
    return first


def decompose(A, F, hints: dict | None = None, size: float | None = None,
              snaps=None) -> tuple[float, ...]:
    """(gamma, b, alpha, d, theta, r) with A Rot(z, gamma) Trans(z, b) Rot(x, alpha)
    Trans(x, d) Rot(z, theta) Trans(z, r) = F, F's z axis on its joint's line: x' (the x
    axis after gamma, b) on the common perpendicular of z_A and z_F, its sign nearest x_A
    (|gamma| <= pi/2), else towards F's line, else z_A x z_F. When the axes are parallel b
    is free: ``hints["b"]`` (export-urdf's, from the table) or 0; when they coincide gamma
    is free too: ``hints["gamma"]`` or 0. With ``size`` (the robot's), axes to be read as
    parallel (:func:`read_as_parallel`) are, the change recorded in ``snaps``."""
    hints = hints or {}
    za, xa, oa = A[:3, 2], A[:3, 0], A[:3, 3]
    zf, of = F[:3, 2], F[:3, 3]
    normal = common_perpendicular(oa, za, of, zf)
    if normal is not None and size is not None and snaps is not None \
            and snap_parallel(oa, za, of, zf, size, snaps) is not zf:
        normal = None
    if normal is not None:
        a, x, c = normal
        x = _signed(x, xa, c - a)
        b = float((a - oa) @ za)
    else:
        b = float(hints.get("b", 0.0))
        v = (of - oa) - float((of - oa) @ za) * za
        if np.linalg.norm(v) > SNAP_LENGTH:
            x = _signed(unit(v), xa)
        else:
            g = float(hints.get("gamma", 0.0))
            x = math.cos(g) * xa + math.sin(g) * np.cross(za, xa)
    gamma = math.atan2(float(np.cross(xa, x) @ za), float(xa @ x))
    M = rigid_inverse(A @ kk(gamma=gamma, b=b)) @ F
    alpha = math.atan2(-M[1, 2], M[2, 2])
    theta = math.atan2(-M[0, 1], M[0, 0])
    d = M[0, 3]
    r = -M[1, 3] * math.sin(alpha) + M[2, 3] * math.cos(alpha)
    return gamma, b, alpha, d, theta, r
