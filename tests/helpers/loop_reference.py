"""Independent references for closed structures with general loops (issue 30).

Only the parsed table is used (each frame's gamma b alpha d theta r, sigma, mu, ant, the
cut frames and the frame each ``closes``, the constants); nothing of symgen's loop analysis,
algebra or generated code. Three pieces:

- :class:`LoopReference`: numpy forward kinematics of every frame (Khalil–Kleinfinger,
  course eq. [3] with gamma and b: ``Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r)``), the
  closure equations of every loop, a Levenberg–Marquardt solver on all of them at once over
  every passive joint (coupled loops solved together), the passive Jacobian by finite
  differences and its singular values, and W = dq_p/dq_a two ways (the constraint Jacobian,
  and differences of solved configurations).
- :class:`PinocchioClosed`: the equivalent tree in Pinocchio with each cut joint added as a
  joint of the tree (massless) and one ``pin.RigidConstraintModel`` per cut (6D, the cut
  joint's frame welded to frame ``closes``), or, for loops whose cut is a revolute joint,
  3D point contacts; the direct dynamics of the closed structure by ``pin.constraintDynamics``
  with the passive joints unactuated, cross-checked by the projection of the tree's
  dynamics on the loop's tangent space (Gᵀ M G q̈_a = Gᵀ (τ − h − M g), G = [I; W]).

Closure equations (Khalil & Dombre, closed chains: the cut frame n+k, carried by link
ant(n+k) with its cut joint at 0, coincides with frame ``closes`` j): for a revolute cut the
origins coincide and the z axes are aligned; for a prismatic cut the frames are equal up to
a translation along z. Written in frame 0:

    revolute   E = [P_c - P_j, z_c x z_j]                   (the README's six equations)
    prismatic  E = [(P_c - P_j) x z_j, vee(R_j^T R_c)]

The solver works on an equivalent smooth set whose zero also rules out z_c = -z_j:
``[P_c - P_j, z_c - z_j]`` (revolute) and ``[(I - z_j z_j^T)(P_c - P_j), log(R_j^T R_c)]``
(prismatic); at a closed configuration both sets have the same Jacobian singular values
(v -> v x z is an isometry of the plane normal to z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .khalil import kk, numeric_values

KEYS = ("gamma", "b", "alpha", "d", "theta", "r")


INERTIAL = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA")


@dataclass(frozen=True)
class NumFrame:
    """One frame of the table in numbers: its parameters at q = 0, its joint, and for a cut
    frame the frame it closes on."""

    j: int
    ant: int
    sigma: int  # 0 revolute, 1 prismatic, 2 fixed
    mu: int
    geo: tuple[float, ...]  # gamma b alpha d theta r, the joint variable at 0
    closes: int | None = None
    inertia: dict | None = None  # Khalil's XX..M (about O_j, frame j) and IA, if numbers
    index: int | None = None  # the joint's position in the tree's q vector (tree joints)


def _numbers(j, sigma, exprs: dict, q) -> tuple[float, ...]:
    """gamma b alpha d theta r with the joint variable q at 0; the variable must enter as
    q + constant (theta of a revolute joint, r of a prismatic one)."""
    out = []
    for k in KEYS:
        e = sp.sympify(exprs.get(k, 0))
        if e.has(q):
            if k != ("theta" if sigma == 0 else "r") or sp.diff(e, q) != 1:
                raise ValueError(f"frame {j}: {k} = {e} is not q{j} + constant")
            e = e.subs(q, 0)
        if e.free_symbols:
            raise ValueError(f"frame {j}: {k} = {e} is not a number")
        out.append(float(e))
    return tuple(out)


def read_table(path) -> tuple[list[NumFrame], np.ndarray, str]:
    """Frames, gravity and name of a table read with PyYAML and sympy alone (not symgen's
    parser: a table that symgen refuses can still be solved). The README's defaults: ant
    j - 1, sigma 0, mu 1 (0 for a fixed or cut frame), theta q_j (revolute) or r q_j
    (prismatic),
    gravity [0, 0, -9.81] when symbolic or absent."""
    import yaml

    with open(path) as fh:
        top = yaml.safe_load(fh)
    consts = {k: sp.Float(v) if isinstance(v, float) else sp.sympify(v)
              for k, v in (top.get("constants") or {}).items()}
    frames = []
    for pos, fr in enumerate(top["frames"], start=1):
        j = int(fr.get("j", pos))
        sigma = int(fr.get("sigma", 0))
        q = sp.Symbol(f"q{j}", real=True)
        local = {**{k: v for k, v in consts.items()}, "pi": sp.pi, f"q{j}": q}
        exprs = {}
        for k in KEYS:
            v = fr.get(k, q if (k == "theta" and sigma == 0) or (k == "r" and sigma == 1)
                       else 0)
            exprs[k] = sp.sympify(v, locals=local) if isinstance(v, str) else sp.sympify(v)
        inertia = fr.get("inertia")
        if inertia is not None:
            vals = {k: sp.sympify(v, locals=local) for k, v in inertia.items()}
            inertia = {k: float(v) for k, v in vals.items() if v.is_number} \
                if all(vals.get(k, sp.Symbol("x")).is_number for k in INERTIAL[:10]) else None
        unactuated = sigma == 2 or fr.get("closes") is not None  # a cut joint is free
        frames.append(NumFrame(j, int(fr.get("ant", j - 1)), sigma,
                               int(fr.get("mu", 0 if unactuated else 1)),
                               _numbers(j, sigma, exprs, q), fr.get("closes"), inertia))
    grav = []
    for v in top.get("gravity", [0, 0, -9.81]):
        e = sp.sympify(v, locals=consts) if isinstance(v, str) else sp.sympify(v)
        grav.append(float(e) if e.is_number else None)
    if None in grav:
        grav = [0.0, 0.0, -9.81]
    return frames, np.array(grav), str(top.get("name", ""))


def robot_frames(robot) -> tuple[list[NumFrame], np.ndarray, str]:
    """The same from a parsed ``symgen.Robot`` (its frames' fields only)."""
    values = numeric_values(robot)
    out = []
    cuts = {c.frame.j: c.closes for c in robot.cuts}
    for f in list(robot.frames) + [c.frame for c in robot.cuts]:
        exprs = {k: sp.sympify(getattr(f, k)).subs(values) for k in KEYS}
        vals = {k: sp.sympify(v).subs(values) for k, v in f.inertia.items()}
        inertia = ({k: float(v) for k, v in vals.items() if v.is_number}
                   if all(vals.get(k, sp.Symbol("x")).is_number for k in INERTIAL[:10])
                   else None)
        out.append(NumFrame(f.j, f.ant, f.sigma, f.mu,
                            _numbers(f.j, f.sigma, exprs, f.q), cuts.get(f.j), inertia))
    grav = [sp.sympify(e).subs(values) for e in robot.gravity]
    g = [float(e) for e in grav] if all(e.is_number for e in grav) else [0.0, 0.0, -9.81]
    return out, np.array(g), robot.name


@dataclass
class Solution:
    """A closure solve: the tree's joints q, the largest closure equation (all six per loop,
    README form) and, per loop, the distance of the origins (m) and the angle of the axes
    (rad; a prismatic cut: the distance off the axis and the rotation angle)."""

    q: np.ndarray
    residual: float
    position: np.ndarray
    angle: np.ndarray
    iterations: int
    converged: bool


def _rot_angle(R: np.ndarray) -> float:
    return float(np.arctan2(np.linalg.norm(_vee(R)) * 2.0, np.trace(R) - 1.0))


def _vee(R: np.ndarray) -> np.ndarray:
    return 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


def _log3(R: np.ndarray) -> np.ndarray:
    """Rotation vector of R (angle below pi)."""
    v = _vee(R)
    s = np.linalg.norm(v)
    a = np.arctan2(s, (np.trace(R) - 1.0) / 2.0)
    return v if s < 1e-15 else v * (a / s)


def kk_of(T: np.ndarray) -> tuple[float, ...]:
    """(gamma, b, alpha, d, theta, r) with Rz(gamma) Tz(b) Rx(alpha) Tx(d) Rz(theta) Tz(r)
    = T: the common normal of z0 and the new z axis gives gamma, b, alpha, d; theta and r
    place the frame on its axis."""
    z, p = T[:3, 2], T[:3, 3]
    e3 = np.array([0.0, 0.0, 1.0])
    n = np.cross(e3, z)
    parallel = np.linalg.norm(n) < 1e-12
    if parallel:  # parallel axes: the normal through the new origin, r = 0
        n = p - (p @ e3) * e3
        if np.linalg.norm(n) < 1e-12:
            n = T[:3, 0] - (T[:3, 0] @ e3) * e3
    n = n / np.linalg.norm(n)
    gamma = np.arctan2(n[1], n[0])
    alpha = np.arctan2(np.cross(e3, z) @ n, e3 @ z)
    if parallel:
        b, d, r = p @ e3, p @ n, 0.0
    else:
        b, d, r = np.linalg.solve(np.c_[e3, n, z], p)
    theta = np.arctan2(np.cross(n, T[:3, 0]) @ z, n @ T[:3, 0])
    out = tuple(clean(v) for v in (gamma, b, alpha, d, theta, r))
    assert np.abs(kk(*out) - T).max() < 1e-15, out
    return out


def clean(x: float) -> float:
    """x rounded to 12 decimals when that moves it by less than 1e-15 (0.49999999999999994
    is 0.5, 4e-17 is 0)."""
    y = round(float(x), 12) + 0.0
    return y if abs(y - x) < 1e-15 else float(x)


def cylinders(parts) -> dict[str, float]:
    """Khalil's inertial parameters (about the frame's origin, in the frame) of a link made
    of solid cylinders, each (A, B, mass, radius) with A and B the centres of its end faces
    in the link's frame."""
    J, ms, m = np.zeros((3, 3)), np.zeros(3), 0.0
    for A, B, mass, rho in parts:
        A, B = np.asarray(A, float), np.asarray(B, float)
        u = B - A
        L = np.linalg.norm(u)
        u = u / L
        c = (A + B) / 2
        Ic = (mass * (3 * rho**2 + L**2) / 12) * (np.eye(3) - np.outer(u, u)) \
            + (mass * rho**2 / 2) * np.outer(u, u)
        J += Ic + mass * (c @ c * np.eye(3) - np.outer(c, c))
        ms += mass * c
        m += mass
    return dict(XX=J[0, 0], XY=J[0, 1], XZ=J[0, 2], YY=J[1, 1], YZ=J[1, 2], ZZ=J[2, 2],
                MX=ms[0], MY=ms[1], MZ=ms[2], M=m, IA=0.0, FS=0.0, FV=0.0)


def fmt(x: float) -> str:
    """A number as the table writes it: a multiple of pi/12 as such, short when it is one,
    else 17 significant digits."""
    k = x / np.pi * 12
    if abs(x) > 0 and abs(k - round(k)) < 1e-13:
        k = int(round(k))
        g = np.gcd(abs(k), 12)
        num, den = k // g, 12 // g
        s = ("-" if num < 0 else "") + (f"{abs(num)}*pi" if abs(num) != 1 else "pi")
        return s if den == 1 else f"{s}/{den}"
    for digits in range(1, 17):
        s = f"{x:.{digits}g}"
        if float(s) == x:
            return s if "e" not in s else repr(float(s))
    return repr(float(x))


def wrap(x):
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(x, dtype=float), 2 * np.pi)


class LoopReference:
    """Forward kinematics, closure equations and closure solver of a closed structure.

    Build it with :meth:`from_table` (PyYAML and sympy only: also for tables symgen
    refuses) or :meth:`from_robot` (a parsed ``symgen.Robot``)."""

    def __init__(self, frames: list[NumFrame], gravity=(0.0, 0.0, -9.81), name: str = "",
                 rng=None):
        self.name = name
        self.gravity = np.asarray(gravity, dtype=float)
        joints = [f for f in frames if f.sigma != 2 and f.closes is None]
        self.n = len(joints)
        index = {f.j: k for k, f in enumerate(joints)}
        self.frames = [NumFrame(f.j, f.ant, f.sigma, f.mu, f.geo, f.closes, f.inertia,
                                index.get(f.j)) for f in frames]
        self.by_j = {f.j: f for f in self.frames}
        self.cut_frames = [f for f in self.frames if f.closes is not None]
        self.closes = [f.closes for f in self.cut_frames]
        self.actuated = [index[f.j] for f in joints if f.mu == 1]
        self.passive = [index[f.j] for f in joints if f.mu == 0]
        self.joint_frames = [f.j for f in joints]
        self.n_loops = len(self.cut_frames)
        # the tree joints above each frame (its chain)
        self.chain = {0: []}
        for f in self.frames:
            self.chain[f.j] = self.chain[f.ant] + ([f.index] if f.index is not None else [])
        # inertial parameters: the table's numbers, a random consistent body otherwise
        from symgen.numerics.numeric_robot import random_body

        rng = rng or np.random.default_rng(0)
        self.inertia = {}
        for f in self.frames:
            if f.closes is not None:
                continue
            body = random_body(rng)
            if f.inertia is not None:
                body = {**{k: 0.0 for k in INERTIAL}, **f.inertia}
            elif f.sigma == 2:
                body = {k: 0.0 for k in INERTIAL}
            self.inertia[f.j] = body

    @classmethod
    def from_table(cls, path, **kw) -> LoopReference:
        frames, g, name = read_table(path)
        return cls(frames, g, name, **kw)

    @classmethod
    def from_robot(cls, robot, **kw) -> LoopReference:
        frames, g, name = robot_frames(robot)
        return cls(frames, g, name, **kw)

    # -- geometry ---------------------------------------------------------------------------
    def transforms(self, q) -> dict[int, np.ndarray]:
        """0Tj of every tree frame at joint values q (table joint order), and of every cut
        frame with its cut joint at 0."""
        q = np.asarray(q, dtype=float)
        T = {0: np.eye(4)}
        for f in self.frames:
            g, b, a, d, th, r = f.geo
            if f.index is not None:
                if f.sigma == 0:
                    th += q[f.index]
                else:
                    r += q[f.index]
            T[f.j] = T[f.ant] @ kk(g, b, a, d, th, r)
        return T

    def _pairs(self, T):
        for c in self.cut_frames:
            yield c, T[c.j], T[c.closes]

    def closure(self, q) -> np.ndarray:
        """The six closure equations of every loop (README form, frame 0), stacked."""
        out = []
        for c, Tc, Tj in self._pairs(self.transforms(q)):
            dp, zc, zj = Tc[:3, 3] - Tj[:3, 3], Tc[:3, 2], Tj[:3, 2]
            if c.sigma == 0:
                out += [dp, np.cross(zc, zj)]
            else:
                out += [np.cross(dp, zj), _vee(Tj[:3, :3].T @ Tc[:3, :3])]
        return np.concatenate(out)

    def errors(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Per loop: the distance of the origins (prismatic cut: off the axis) and the angle
        between the z axes (prismatic cut: the relative rotation), z_c = -z_j counting pi."""
        pos, ang = [], []
        for c, Tc, Tj in self._pairs(self.transforms(q)):
            dp, zc, zj = Tc[:3, 3] - Tj[:3, 3], Tc[:3, 2], Tj[:3, 2]
            if c.sigma == 0:
                pos.append(np.linalg.norm(dp))
                ang.append(np.arctan2(np.linalg.norm(np.cross(zc, zj)), zc @ zj))
            else:
                pos.append(np.linalg.norm(dp - (dp @ zj) * zj))
                ang.append(_rot_angle(Tj[:3, :3].T @ Tc[:3, :3]))
        return np.array(pos), np.array(ang)

    def closure_error(self, q) -> float:
        """The largest closure equation of all loops (README form, frame 0)."""
        return float(np.abs(self.closure(q)).max())

    def _solver_rows(self, q):
        """Smooth closure equations and their Jacobian (every tree joint), by the screw of
        each joint: d P / d q_k = z_k x (P - O_k) (revolute) or z_k, d z / d q_k = z_k x z."""
        T = self.transforms(q)
        axes = {}
        for f in self.frames:
            if f.index is not None:
                axes[f.index] = (T[f.j][:3, 2], T[f.j][:3, 3], f.sigma)
        rows, jac = [], []
        for (c, Tc, Tj), j in zip(self._pairs(T), self.closes):
            side_a, side_b = set(self.chain[c.j]), set(self.chain[j])
            Pc, Pj, zc, zj = Tc[:3, 3], Tj[:3, 3], Tc[:3, 2], Tj[:3, 2]
            dp = Pc - Pj
            proj = np.eye(3) - np.outer(zj, zj)
            if c.sigma == 0:
                rows += [dp, zc - zj]
            else:
                rows += [proj @ dp, _log3(Tj[:3, :3].T @ Tc[:3, :3])]
            J = np.zeros((6, self.n))
            for k, (z, o, sig) in axes.items():
                on_a, on_b = k in side_a, k in side_b
                if not (on_a or on_b):
                    continue
                w = z if sig == 0 else np.zeros(3)  # the joint's angular rate
                wa, wb = (w if on_a else 0 * w), (w if on_b else 0 * w)
                if sig == 0:
                    dPc = np.cross(z, Pc - o) if on_a else np.zeros(3)
                    dPj = np.cross(z, Pj - o) if on_b else np.zeros(3)
                else:
                    dPc, dPj = (z if on_a else 0 * z), (z if on_b else 0 * z)
                if c.sigma == 0:
                    J[:3, k] = dPc - dPj
                    J[3:, k] = np.cross(wa, zc) - np.cross(wb, zj)
                else:
                    dzj = np.cross(wb, zj)
                    J[:3, k] = proj @ (dPc - dPj) - (np.outer(dzj, zj)
                                                     + np.outer(zj, dzj)) @ dp
                    J[3:, k] = Tj[:3, :3].T @ (wa - wb)
            jac.append(J)
        return np.concatenate(rows), np.vstack(jac)

    # -- solving ----------------------------------------------------------------------------
    def full(self, qa, qp) -> np.ndarray:
        q = np.zeros(self.n)
        q[self.actuated] = qa
        q[self.passive] = qp
        return q

    def solve(self, qa, seed=None, tol: float = 1e-15, max_iter: int = 200) -> Solution:
        """Levenberg–Marquardt on every loop's equations at once over all passive joints,
        from ``seed`` (the passive joints; default 0), until every equation is below ``tol``
        or at the rounding floor; converged when every equation is below 1e-12."""
        q = self.full(qa, np.zeros(len(self.passive)) if seed is None else seed)
        p = self.passive
        r, J = self._solver_rows(q)
        cost, lam, it = r @ r, 1e-8, 0
        for it in range(1, max_iter + 1):  # noqa: B007 (reported)
            if np.abs(r).max() < tol:
                break
            Jp = J[:, p]
            H, g = Jp.T @ Jp, Jp.T @ r
            step = np.linalg.solve(H + lam * (np.diag(np.diag(H)) + 1e-12 * np.eye(len(p))),
                                   -g)
            qn = q.copy()
            qn[p] += step
            rn, Jn = self._solver_rows(qn)
            if rn @ rn < cost:
                q, r, J, cost = qn, rn, Jn, rn @ rn
                lam = max(lam / 10.0, 1e-12)
            else:
                lam *= 10.0
                if lam > 1e12 or np.abs(r).max() < 1e-14:
                    break  # at the rounding floor (or stuck)
        pos, ang = self.errors(q)
        res = self.closure_error(q)
        return Solution(q, res, pos, ang, it, bool(np.abs(r).max() < 1e-12))

    def track(self, qa_path, seed, max_split: int = 6) -> list[Solution]:
        """Continuation along a path of actuated values, each solve seeded by the previous
        one; a step that does not converge is split in halves (up to ``max_split`` times)."""
        out, qp = [], np.asarray(seed, dtype=float)
        prev = None
        for qa in np.atleast_2d(np.asarray(qa_path, dtype=float).T).T:
            qa = np.atleast_1d(qa)
            start = qa if prev is None else prev
            sol = self._continue(start, qa, qp, max_split)
            out.append(sol)
            qp, prev = sol.q[self.passive], qa
        return out

    def _continue(self, qa0, qa1, qp, depth):
        sol = self.solve(qa1, qp)
        if sol.converged or depth == 0:
            return sol
        mid = self._continue(qa0, (qa0 + qa1) / 2, qp, depth - 1)
        return self._continue((qa0 + qa1) / 2, qa1, mid.q[self.passive], depth - 1)

    # -- first order ------------------------------------------------------------------------
    def jacobian_fd(self, q, h: float = 1e-6) -> np.ndarray:
        """d closure / d q (README form, every loop, every tree joint) by central
        differences."""
        q = np.asarray(q, dtype=float)
        cols = []
        for k in range(self.n):
            e = np.zeros(self.n)
            e[k] = h
            cols.append((self.closure(q + e) - self.closure(q - e)) / (2 * h))
        return np.array(cols).T

    def passive_singular_values(self, q) -> np.ndarray:
        """Singular values of the passive Jacobian on all six equations of every loop
        (finite differences): the mechanism is singular (Gosselin–Angeles type 2 for the
        passive joints) where the smallest is 0."""
        return np.linalg.svd(self.jacobian_fd(q)[:, self.passive], compute_uv=False)

    def jacobian(self, q) -> np.ndarray:
        """d E / d q of the solver's equations (every loop, every tree joint), from the
        joints' screws; at a closed configuration it has the singular values of the README
        form's."""
        return self._solver_rows(q)[1]

    def jacobian_closed(self, q) -> np.ndarray:
        """d closure / d q of the README form at a closed q, from the screws. Revolute cut:
        the position rows as they are, the axis rows d(z_c x z_j) = -[z]x d(z_c - z_j).
        Prismatic cut: (P_c - P_j) = s z at closure, so d((P_c - P_j) x z_j) = -[z]x of the
        solver's d((I - z z^T)(P_c - P_j)), and d vee = d log at the identity."""
        J = self.jacobian(q).copy()
        T = self.transforms(q)
        for k, c in enumerate(self.cut_frames):
            z = T[c.closes][:3, 2]
            S = np.array([[0, -z[2], z[1]], [z[2], 0, -z[0]], [-z[1], z[0], 0]])
            rows = slice(6 * k + 3, 6 * k + 6) if c.sigma == 0 else slice(6 * k, 6 * k + 3)
            J[rows] = -S @ J[rows]
        return J

    def W(self, q) -> np.ndarray:
        """dq_p/dq_a = -Jp^+ Ja at a closed q (screw Jacobian)."""
        J = self.jacobian(q)
        return -np.linalg.lstsq(J[:, self.passive], J[:, self.actuated], rcond=1e-10)[0]

    def W_fd(self, q) -> np.ndarray:
        """dq_p/dq_a = -Jp^+ Ja from the finite-difference Jacobian of the README form."""
        J = self.jacobian_fd(q)
        return -np.linalg.lstsq(J[:, self.passive], J[:, self.actuated], rcond=1e-9)[0]

    def W_solve(self, q, h: float = 1e-6) -> np.ndarray:
        """dq_p/dq_a by central differences of closure solves seeded at q."""
        q = np.asarray(q, dtype=float)
        qa, qp = q[self.actuated], q[self.passive]
        cols = []
        for k in range(len(qa)):
            e = np.zeros(len(qa))
            e[k] = h
            a = self.solve(qa + e, qp).q[self.passive]
            b = self.solve(qa - e, qp).q[self.passive]
            cols.append((a - b) / (2 * h))
        return np.array(cols).T

    def cut_joint(self, q) -> np.ndarray:
        """The cut joints' values at a closed configuration: the angle from the cut frame's
        x axis (its joint at 0) to frame ``closes``' x axis about z (revolute), or the
        offset along z (prismatic)."""
        T = self.transforms(q)
        out = []
        for c, Tc, Tj in self._pairs(T):
            if c.sigma == 0:
                xc, xj, z = Tc[:3, 0], Tj[:3, 0], Tc[:3, 2]
                out.append(np.arctan2(np.cross(xc, xj) @ z, xc @ xj))
            else:
                out.append((Tj[:3, 3] - Tc[:3, 3]) @ Tc[:3, 2])
        return np.array(out)


# --- Pinocchio ---------------------------------------------------------------------------
def _inertia(pin, p):
    """pin.Inertia from Khalil's parameters about O_j in frame j (XX..ZZ, MX MY MZ, M)."""
    m = float(p["M"])
    ms = np.array([p["MX"], p["MY"], p["MZ"]], dtype=float)
    J = np.array([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                  [p["XZ"], p["YZ"], p["ZZ"]]], dtype=float)
    c = ms / m if m > 0 else np.zeros(3)
    return pin.Inertia(m, c, J - m * (c @ c * np.eye(3) - np.outer(c, c)))


class PinocchioClosed:
    """The equivalent tree in Pinocchio, the cut joints added as massless joints, and one
    ``RigidConstraintModel`` per cut.

    ``mode``:
      - "6d": the cut joint is a joint of the Pinocchio model (revolute about z or prismatic
        along z of the cut frame, no mass) and a CONTACT_6D welds its frame to frame
        ``closes`` (exact for every cut; overconstrained loops have redundant rows, which the
        proximal iterations absorb);
      - "3d": a CONTACT_3D of the cut frame's origin on frame ``closes``' origin, and for a
        spatial loop with a revolute cut a second CONTACT_3D of the points at ``axis_length``
        along both z axes (together a revolute joint: two points on its axis); the cut joint
        is no joint of the model.
    Passive joints (and cut joints) are unactuated; friction is left out. Pinocchio's
    factorization needs a positive joint-space inertia: the cut joints and every passive
    joint carrying no body (zero-length links) get an armature ``eps``, whose torque is
    given back (see :meth:`constraint_dynamics`) and which :meth:`tree_terms` takes out of M.
    Mode "3d" is reliable only where the passive joints carry bodies (the proximal
    iterations do not converge on the redundant point contacts of legs of massless links,
    as in the parallel robots: use "6d" there)."""

    def __init__(self, ref: LoopReference, inertia: dict | None = None, gravity=None,
                 mode: str = "6d", axis_length: float = 0.1, eps: float = 1e-9):
        import pinocchio as pin

        self.pin, self.ref, self.mode = pin, ref, mode
        self.eps = eps
        std = ref.inertia if inertia is None else inertia
        model = pin.Model()
        children: dict[int, list] = {}
        include_cuts = mode == "6d"
        frames = [f for f in ref.frames if f.index is not None or f.sigma == 2
                  or (include_cuts and f.j in {c.j for c in ref.cut_frames})]
        cut_js = {c.j for c in ref.cut_frames}
        for f in frames:
            children.setdefault(f.ant, []).append(f)
        order, stack = [], list(reversed(children.get(0, [])))
        while stack:  # depth first: Pinocchio takes every subtree's joints contiguous
            f = stack.pop()
            order.append(f)
            stack.extend(reversed(children.get(f.j, [])))
        joint_of, in_joint = {0: 0}, {0: pin.SE3.Identity()}
        self.idx_v: dict[int, int] = {}  # table frame j (joint or cut) -> velocity index
        self.eps_v: list[int] = []  # velocity indices given the armature eps
        for f in order:
            M = kk(*f.geo)
            se3 = in_joint[f.ant] * pin.SE3(M[:3, :3], M[:3, 3])
            parent = joint_of[f.ant]
            if f.sigma == 2:
                joint_of[f.j], in_joint[f.j] = parent, se3
                continue
            jm = pin.JointModelRZ() if f.sigma == 0 else pin.JointModelPZ()
            jid = model.addJoint(parent, jm, se3, f"joint{f.j}")
            joint_of[f.j], in_joint[f.j] = jid, pin.SE3.Identity()
            self.idx_v[f.j] = model.joints[jid].idx_v
            iv = model.joints[jid].idx_v
            if f.j not in cut_js:
                model.inertias[jid] = _inertia(pin, std[f.j])
                model.armature[iv] = float(std[f.j].get("IA", 0.0))

        for f in order:  # a fixed frame's body rides on the joint that carries it
            if f.sigma == 2 and f.j in std and float(std[f.j]["M"]) > 0:
                model.appendBodyToJoint(joint_of[f.j], _inertia(pin, std[f.j]), in_joint[f.j])
        for f in order:  # massless unactuated joints (cut joints, zero-length links)
            if f.sigma == 2 or f.mu == 1 and f.j not in cut_js:
                continue
            jid, iv = joint_of[f.j], self.idx_v[f.j]
            body = model.inertias[jid]
            if model.armature[iv] == 0.0 and body.mass == 0.0 and not body.inertia.any():
                model.armature[iv] = eps
                self.eps_v.append(iv)
        model.gravity.linear[:] = ref.gravity if gravity is None else gravity
        self.model, self.data = model, model.createData()
        self.joint_of, self.in_joint = joint_of, in_joint
        self.v_tree = [self.idx_v[j] for j in ref.joint_frames]
        self.v_cut = [self.idx_v[c.j] for c in ref.cut_frames] if include_cuts else []
        self.constraints = pin.StdVec_RigidConstraintModel()
        self.cdatas = pin.StdVec_RigidConstraintData()
        for c, j in zip(ref.cut_frames, ref.closes):
            if include_cuts:
                cms = [pin.RigidConstraintModel(pin.ContactType.CONTACT_6D, model,
                                                joint_of[c.j], pin.SE3.Identity(),
                                                joint_of[j], in_joint[j], pin.LOCAL)]
            else:
                M = kk(*ref.by_j[c.j].geo)
                pc = in_joint[c.ant] * pin.SE3(M[:3, :3], M[:3, 3])
                pj = in_joint[j]
                cms = [pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model,
                                                joint_of[c.ant], pc, joint_of[j], pj,
                                                pin.LOCAL_WORLD_ALIGNED)]
                if c.sigma == 0 and not self._planar():
                    shift = pin.SE3(np.eye(3), np.array([0.0, 0.0, axis_length]))
                    cms.append(pin.RigidConstraintModel(
                        pin.ContactType.CONTACT_3D, model, joint_of[c.ant], pc * shift,
                        joint_of[j], pj * shift, pin.LOCAL_WORLD_ALIGNED))
            for cm in cms:
                self.constraints.append(cm)
                self.cdatas.append(cm.createData())
        self.cdata = model.createData()
        pin.initConstraintDynamics(model, self.cdata, self.constraints, self.cdatas)

    def _planar(self) -> bool:
        """Every joint axis parallel to z0 at random configurations (a planar structure)."""
        rng = np.random.default_rng(0)
        for _ in range(2):
            T = self.ref.transforms(rng.uniform(-np.pi, np.pi, self.ref.n))
            zs = np.array([T[f.j][:3, 2] for f in self.ref.frames if f.sigma != 2])
            if np.abs(np.cross(zs, zs[0])).max() > 1e-12:
                return False
        return True

    # -- states -----------------------------------------------------------------------------
    def state(self, q, qd):
        """Pinocchio q and v of a closed tree state (table order q, qd), the cut joints'
        values and velocities included in mode "6d"."""
        pq, pv = np.zeros(self.model.nq), np.zeros(self.model.nv)
        pq[self.v_tree], pv[self.v_tree] = q, qd
        if self.v_cut:
            pq[self.v_cut] = self.ref.cut_joint(q)
            J = self.constraint_jacobian(pq)
            # the cut joints' rates make the constraint velocities vanish
            rhs = -J[:, self.v_tree] @ qd
            pv[self.v_cut] = np.linalg.lstsq(J[:, self.v_cut], rhs, rcond=1e-10)[0]
        return pq, pv

    def constraint_jacobian(self, pq) -> np.ndarray:
        pin = self.pin
        d = self.model.createData()
        pin.computeJointJacobians(self.model, d, pq)
        rows = []
        for cm in self.constraints:
            cd = cm.createData()
            rows.append(pin.getConstraintJacobian(self.model, d, cm, cd))
        return np.vstack(rows)

    def velocity(self, q, qda) -> np.ndarray:
        """The tree's joint rates for actuated rates qda at a closed q (W from the reference
        solver's constraint Jacobian)."""
        qd = np.zeros(self.ref.n)
        qd[self.ref.actuated] = qda
        qd[self.ref.passive] = self.ref.W(q) @ np.asarray(qda, dtype=float)
        return qd

    def constraint_dynamics(self, q, qd, tau_a, mu: float = 1e-10, max_iter: int = 200,
                            accuracy: float = 1e-14):
        """q̈ of the tree joints (table order) and the constraint forces, by
        ``pin.constraintDynamics`` at a closed state (q, qd) with the actuated torques tau_a
        and every passive (and cut) joint unactuated.

        The armature eps of the cut joints and of passive joints carrying no body adds the
        torque -eps q̈ on them; it is given back as an input torque, q̈ from the
        previous solve (three solves: the error is O(eps^3))."""
        pin = self.pin
        pq, pv = self.state(q, qd)
        tau = np.zeros(self.model.nv)
        tau[np.array(self.v_tree)[self.ref.actuated]] = tau_a
        prox = pin.ProximalSettings(accuracy, mu, max_iter)
        for _ in range(3 if self.eps_v else 1):
            a = np.array(pin.constraintDynamics(self.model, self.cdata, pq, pv, tau,
                                                self.constraints, self.cdatas, prox))
            tau[self.eps_v] = self.eps * a[self.eps_v]
        return a[self.v_tree], np.array(self.cdata.lambda_c), prox

    def direct_dynamics(self, qa, qda, tau_a, seed=None):
        """The closed structure's direct dynamics in its actuated joints: passive joints by
        the reference solver, their rates by W, then ``constraint_dynamics``; returns
        (q̈_a, the whole solution)."""
        sol = self.ref.solve(qa, seed)
        qd = self.velocity(sol.q, qda)
        qdd, lam, _ = self.constraint_dynamics(sol.q, qd, tau_a)
        return qdd[self.ref.actuated], sol, qd, qdd, lam

    def tree_terms(self, q, qd):
        """M (crba, without the regularizing armature) and h (rnea at zero acceleration)
        of the tree, the cut joints left out."""
        pin = self.pin
        pq, pv = np.zeros(self.model.nq), np.zeros(self.model.nv)
        pq[self.v_tree], pv[self.v_tree] = q, qd
        d = self.model.createData()
        M = pin.crba(self.model, d, pq)
        M = np.triu(M) + np.triu(M, 1).T
        M[self.eps_v, self.eps_v] -= self.eps  # the regularizing armature out
        h = pin.rnea(self.model, d, pq, pv, np.zeros(self.model.nv))
        t = self.v_tree
        return M[np.ix_(t, t)], h[t]

    def drift(self, q, qd, h: float = 1e-4) -> np.ndarray:
        """q̈_p at q̈_a = 0 (the loops' second-order term w = -Jp^+ (dJ/dt) q̇), dJ/dt q̇
        by fourth-order central differences of the reference's closure Jacobian along q̇."""
        ref = self.ref
        qd = np.asarray(qd, dtype=float)
        Jp_ = ref.jacobian(q)[:, ref.passive]
        Jq = ref.jacobian
        dJ = (8 * (Jq(q + h * qd) - Jq(q - h * qd)) - Jq(q + 2 * h * qd)
              + Jq(q - 2 * h * qd)) / (12 * h)
        return -np.linalg.lstsq(Jp_, dJ @ qd, rcond=1e-10)[0]

    def projected_dynamics(self, q, qd, tau_a) -> np.ndarray:
        """q̈_a from the tree's M and h projected on the loops' tangent space:
        Gᵀ M G q̈_a = τ_a − Gᵀ (h + M g), G = [I; W], g = [0; w] (virtual work)."""
        ref = self.ref
        M, hv = self.tree_terms(q, qd)
        G = np.zeros((ref.n, len(ref.actuated)))
        G[ref.actuated] = np.eye(len(ref.actuated))
        G[ref.passive] = ref.W(q)
        gvec = np.zeros(ref.n)
        gvec[ref.passive] = self.drift(q, qd)
        return np.linalg.solve(G.T @ M @ G, np.asarray(tau_a) - G.T @ (hv + M @ gvec))
