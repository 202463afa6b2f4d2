"""Motion generation (course section 2): point-to-point laws in joint space, synchronized
on the slowest joint, and the straight line in operational space.

Every joint-space law has the form q(t) = qi + r(t) D, D = qf - qi (eqs. [90], [91]);
``JointTrajectory.sample(t)`` returns q, qd, qdd for a scalar or an array of times.

- ``quintic``: r = 10 s^3 - 15 s^4 + 6 s^5, s = t / tf (eq. [92]), minimum time [95]-[96];
- ``bang_bang``: constant acceleration then deceleration (eq. [97]), minimum time [100];
- ``trapezoid``: trapezoidal velocity, homothetic synchronization (eqs. [101]-[119]);
- ``smooth_trapezoid``: the same with 4th-degree acceleration phases, continuous
  acceleration (eqs. [120]-[129]).
The PDF's third pieces of [119] and [129] are garbled; they are the symmetric counterparts
of the first pieces, r(t) = 1 - r_1(tf - t), which is what is implemented (and checked
for continuity in the tests).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


class MotionError(ValueError):
    """Bad input to a motion law (negative limits, zero duration, NaN...)."""


def _vec(name, x, n=None):
    a = np.atleast_1d(np.asarray(x, dtype=float))
    if a.ndim != 1 or (n is not None and a.size != n):
        raise MotionError(f"{name}: expected a vector of {n} values, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise MotionError(f"{name}: non-finite value in {a}")
    return a


def _limits(name, x, n):
    a = _vec(name, x, n) if np.ndim(x) else np.full(n, float(x))
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise MotionError(f"{name}: limits must be positive and finite, got {a}")
    return a


@dataclass(frozen=True)
class JointTrajectory:
    qi: np.ndarray
    qf: np.ndarray
    tf: float
    law: str
    _r: Callable  # r(t) -> (r, rd, rdd) arrays, t clipped to [0, tf]
    tau: float = 0.0  # acceleration phase (trapezoids)

    @property
    def D(self) -> np.ndarray:
        return self.qf - self.qi

    def sample(self, t):
        """q, qd, qdd at time(s) t: arrays of shape (n,) or (len(t), n)."""
        ts = np.asarray(t, dtype=float)
        tt = np.clip(ts, 0.0, self.tf)
        r, rd, rdd = self._r(tt)
        inside = (ts >= 0) & (ts <= self.tf)
        rd = np.where(inside, rd, 0.0)
        rdd = np.where(inside, rdd, 0.0)
        D = self.D
        q = self.qi + np.multiply.outer(r, D)
        return q, np.multiply.outer(rd, D), np.multiply.outer(rdd, D)


def _check(qi, qf, kv, ka):
    qi = _vec("qi", qi)
    qf = _vec("qf", qf, qi.size)
    return qi, qf, _limits("kv", kv, qi.size), _limits("ka", ka, qi.size)


def _duration(tf):
    if tf is None:
        return None
    if not (isinstance(tf, (int, float)) and math.isfinite(tf) and tf > 0):
        raise MotionError(f"tf: duration must be positive and finite, got {tf!r}")
    return float(tf)


def quintic(qi, qf, kv, ka, tf=None) -> JointTrajectory:
    """Fifth-degree polynomial (eq. [92]); tf minimum for the limits if not given."""
    qi, qf, kv, ka = _check(qi, qf, kv, ka)
    D = np.abs(qf - qi)
    t_min = float(np.max(np.maximum(15 * D / (8 * kv), np.sqrt(10 * D / (math.sqrt(3) * ka)))))
    tf = _duration(tf) or t_min
    if tf <= 0:
        return _still(qi, qf, "quintic")

    def r(t):
        s = t / tf
        return (10 * s**3 - 15 * s**4 + 6 * s**5, (30 * s**2 - 60 * s**3 + 30 * s**4) / tf,
                (60 * s - 180 * s**2 + 120 * s**3) / tf**2)

    return JointTrajectory(qi, qf, tf, "quintic", r)


def bang_bang(qi, qf, kv, ka, tf=None) -> JointTrajectory:
    """Constant acceleration up to tf/2, then constant deceleration (eq. [97])."""
    qi, qf, kv, ka = _check(qi, qf, kv, ka)
    D = np.abs(qf - qi)
    t_min = float(np.max(np.maximum(2 * D / kv, 2 * np.sqrt(D / ka))))
    tf = _duration(tf) or t_min
    if tf <= 0:
        return _still(qi, qf, "bang-bang")

    def r(t):
        s = t / tf
        first = s <= 0.5
        return (np.where(first, 2 * s**2, -1 + 4 * s - 2 * s**2),
                np.where(first, 4 * s, 4 - 4 * s) / tf,
                np.where(first, 4.0, -4.0) / tf**2 + 0 * s)

    return JointTrajectory(qi, qf, tf, "bang-bang", r)


def _synchronize(D, kv, ka, factor):
    """Homothetic synchronization, eq. [118] for any reference joint: the largest common
    lambda (velocity ratio) and upsilon (acceleration ratio). ``factor`` is 1 for the
    trapezoid (tau = lambda kv / (upsilon ka)) and 3/2 for the smoothed one (eq. [124])."""
    moving = D > 0
    k = int(np.argmax(moving))  # reference joint (any joint that moves)
    lam = min([1.0] + [kv[j] * D[k] / (kv[k] * D[j]) for j in range(D.size) if moving[j]])
    ups = min([1.0] + [ka[j] * D[k] / (ka[k] * D[j]) for j in range(D.size) if moving[j]])
    tau = factor * lam * kv[k] / (ups * ka[k])
    tf = tau + D[k] / (lam * kv[k])
    return tau, tf


def _still(qi, qf, law):
    return JointTrajectory(qi, qf, 0.0, law, lambda t: (np.ones_like(t), 0 * t, 0 * t))


def trapezoid(qi, qf, kv, ka) -> JointTrajectory:
    """Trapezoidal velocity, all joints homothetic (eqs. [101]-[119])."""
    qi, qf, kv, ka = _check(qi, qf, kv, ka)
    D = np.abs(qf - qi)
    if not np.any(D > 0):
        return _still(qi, qf, "trapezoid")
    kv = np.where(D > kv**2 / ka, kv, np.sqrt(D * ka))  # [101], [102]
    kv = np.where(kv > 0, kv, 1.0)
    tau, tf = _synchronize(D, kv, ka, 1.0)

    def r(t):
        a = t <= tau
        c = t >= tf - tau
        r0 = np.where(a, t**2 / (2 * tau * (tf - tau)),
                      np.where(c, 1 - (tf - t) ** 2 / (2 * tau * (tf - tau)),
                               (2 * t - tau) / (2 * (tf - tau))))
        r1 = np.where(a, t / (tau * (tf - tau)),
                      np.where(c, (tf - t) / (tau * (tf - tau)), 1 / (tf - tau)))
        r2 = np.where(a, 1 / (tau * (tf - tau)),
                      np.where(c, -1 / (tau * (tf - tau)), 0.0))
        return r0, r1, r2

    return JointTrajectory(qi, qf, tf, "trapezoid", r, tau)


def smooth_trapezoid(qi, qf, kv, ka) -> JointTrajectory:
    """Trapezoidal velocity with 4th-degree acceleration phases (eqs. [120]-[129])."""
    qi, qf, kv, ka = _check(qi, qf, kv, ka)
    D = np.abs(qf - qi)
    if not np.any(D > 0):
        return _still(qi, qf, "smooth-trapezoid")
    kv = np.where(D > 1.5 * kv**2 / ka, kv, np.sqrt(2.0 / 3.0 * D * ka))  # [127], [128]
    kv = np.where(kv > 0, kv, 1.0)
    tau, tf = _synchronize(D, kv, ka, 1.5)
    c0 = 1.0 / (2 * (tf - tau))

    def first(t):
        return (c0 * (2 * t**3 / tau**2 - t**4 / tau**3),
                c0 * (6 * t**2 / tau**2 - 4 * t**3 / tau**3),
                c0 * (12 * t / tau**2 - 12 * t**2 / tau**3))

    def r(t):
        a = t <= tau
        c = t >= tf - tau
        f0, f1, f2 = first(np.where(a, t, 0.0))
        g0, g1, g2 = first(np.where(c, tf - t, 0.0))
        r0 = np.where(a, f0, np.where(c, 1 - g0, (2 * t - tau) / (2 * (tf - tau))))
        r1 = np.where(a, f1, np.where(c, g1, 1 / (tf - tau)))
        r2 = np.where(a, f2, np.where(c, -g2, 0.0))
        return r0, r1, r2

    return JointTrajectory(qi, qf, tf, "smooth-trapezoid", r, tau)


LAWS = {"quintic": quintic, "bang-bang": bang_bang, "trapezoid": trapezoid,
        "smooth-trapezoid": smooth_trapezoid}


# -- straight line in operational space --------------------------------------------------------

def _skew(u):
    return np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])


def rot(u, a):
    """rot(u, alpha), Rodrigues."""
    K = _skew(u)
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def axis_angle(R) -> tuple[np.ndarray, float]:
    """u, alpha with rot(u, alpha) = R (eq. [133]); robust when S alpha is small: near
    alpha = 0 any axis will do, near alpha = pi the symmetric part gives u (eq. [134])."""
    c = max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1)))
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = 0.5 * np.linalg.norm(v)
    a = math.atan2(s, c)
    if c > 0 or s > 1e-6:  # away from alpha = pi the skew part gives the axis
        return (v / (2 * s) if s > 0 else np.array([0.0, 0.0, 1.0])), a
    # alpha ~ pi: R = 2 u u^T - I (+ O(s)); take the largest column of (R + I)/2
    B = (R + np.eye(3)) / 2
    k = int(np.argmax(np.diag(B)))
    u = B[:, k] / math.sqrt(max(B[k, k], 1e-300))
    if np.linalg.norm(v) > 0 and u @ v < 0:
        u = -u
    return u / np.linalg.norm(u), a


@dataclass(frozen=True)
class LineTrajectory:
    """0T_E(t) from Ti to Tf: translation along the segment, rotation about u (eqs.
    [130]-[137]), both with the same interpolation r(t) of a joint-space law."""

    Ti: np.ndarray
    Tf: np.ndarray
    u: np.ndarray  # in the initial tool frame
    alpha: float
    law: JointTrajectory  # two "joints": distance D and angle alpha

    @property
    def tf(self) -> float:
        return self.law.tf

    def r(self, t):
        q, qd, qdd = self.law.sample(t)
        D = np.linalg.norm(self.Tf[:3, 3] - self.Ti[:3, 3])
        return _ratio(q, qd, qdd, D, self.alpha)

    def pose(self, t: float) -> np.ndarray:
        r, _, _ = self.r(t)
        T = np.eye(4)
        T[:3, 3] = self.Ti[:3, 3] + r * (self.Tf[:3, 3] - self.Ti[:3, 3])
        T[:3, :3] = self.Ti[:3, :3] @ rot(self.u, r * self.alpha)
        return T

    def twist(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """[V; w] of the tool in frame 0, and its time derivative."""
        r, rd, rdd = self.r(t)
        dP = self.Tf[:3, 3] - self.Ti[:3, 3]
        u0 = self.Ti[:3, :3] @ self.u
        return (np.concatenate([rd * dP, rd * self.alpha * u0]),
                np.concatenate([rdd * dP, rdd * self.alpha * u0]))


def _ratio(q, qd, qdd, D, alpha):
    # both "joints" follow the same r(t): take it from the one that moves most
    if D >= abs(alpha) and D > 0:
        return q[0] / D, qd[0] / D, qdd[0] / D
    if alpha != 0:
        return q[1] / alpha, qd[1] / alpha, qdd[1] / alpha
    return 1.0, 0.0, 0.0


def line(Ti, Tf, kv=(1.0, 1.0), ka=(2.0, 2.0), law: str = "quintic") -> LineTrajectory:
    """Straight line of the tool between two poses; kv, ka = (translation, rotation) limits."""
    Ti = np.asarray(Ti, dtype=float)
    Tf = np.asarray(Tf, dtype=float)
    for name, T in (("Ti", Ti), ("Tf", Tf)):
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise MotionError(f"{name}: expected a finite 4x4 homogeneous matrix")
    u, alpha = axis_angle(Ti[:3, :3].T @ Tf[:3, :3])
    D = float(np.linalg.norm(Tf[:3, 3] - Ti[:3, 3]))
    if law not in LAWS:
        raise MotionError(f"law: unknown {law!r}; choose from {', '.join(LAWS)}")
    jt = LAWS[law]([0.0, 0.0], [D, alpha], kv, ka)
    return LineTrajectory(Ti, Tf, u, alpha, jt)


def follow_line(module, traj: LineTrajectory, q0, times, geom=(), tol=1e-12, iters=20):
    """Joint positions, velocities, accelerations along a line (eqs. [155]-[157]) with a
    generated Python module: Newton iterations on its dgm and Jacobian for q, then
    qd = J^-1 Xd and qdd = J^-1 (Xdd - J'qd) (pseudo-inverse for n != 6)."""
    jac = module.jacobian_tool if hasattr(module, "jacobian_tool") else module.jacobian
    q = np.array(q0, dtype=float)
    out_q, out_qd, out_qdd = [], [], []
    for t in np.atleast_1d(times):
        Td = traj.pose(float(t))
        for _ in range(iters):
            T = module.dgm(q, *geom)
            dp = Td[:3, 3] - T[:3, 3]
            R = Td[:3, :3] @ T[:3, :3].T
            u, a = axis_angle(R)
            err = np.concatenate([dp, a * u])  # rotation vector of the error, frame 0
            if np.linalg.norm(err) < tol:
                break
            J = np.reshape(jac(q, *geom), (6, -1))
            q = q + np.linalg.lstsq(J, err, rcond=None)[0]
        J = np.reshape(jac(q, *geom), (6, -1))
        xd, xdd = traj.twist(float(t))
        qd = np.linalg.lstsq(J, xd, rcond=None)[0]
        h = 1e-6  # J'qd of the controlled point, by a central difference along qd
        jdqd = (np.reshape(jac(q + h * qd, *geom), (6, -1))
                - np.reshape(jac(q - h * qd, *geom), (6, -1))) @ qd / (2 * h)
        qdd = np.linalg.lstsq(J, xdd - jdqd, rcond=None)[0]
        out_q.append(q.copy())
        out_qd.append(qd)
        out_qdd.append(qdd)
    return np.array(out_q), np.array(out_qd), np.array(out_qdd)
