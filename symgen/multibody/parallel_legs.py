"""A parallel robot's legs solved in closed form, written once for two kinds of numbers:
sympy expressions named into a program (``Sym``: the generated models) and floats
(``Num``: the table check, the choice of branches, the base parameters' samples).

The table form (``symgen.multibody.parallel``): the platform frame P at the end of a chain of
virtual joints whose coordinates are the platform's operational coordinates x, and every leg
a serial branch from the base whose cut frame c closes on a frame K fixed on P. Once x is
known, every K is known (``platform_pose``) and each leg is a serial chain to a known target:
the origin of c on the origin of K, the cut joint's axis z_c on z_K. A leg is solved as
(Khalil & Dombre's decomposition of an inverse geometric model into a position and an
orientation problem, course §1.2.3):

    joints  =  F (0 or 1 joint)  |  D (1 or 2 revolute joints whose axes meet at S, then
               an optional prismatic joint on the line S W)  |  Wr (0 to 2 revolute joints
               whose axes pass through W, the cut joint's origin)

1. distance: |W - S| = l. With one joint in F, S moves with it: a revolute joint gives the
   course's type-2 equation X sin(t) + Y cos(t) = Z (eq. of type 2, two roots, the branch
   eps of the reference configuration), a prismatic joint a quadratic; with none, S is fixed
   and the prismatic joint of D takes the distance, r = |W - S| - const. The joint found so
   is the leg's actuated one;
2. pointing: the direction of W - S, in the frame before D, fixes D's revolute joints:
   Rz(t1) X Rz(t2) v = u (the z component gives t2 by a type-2 equation, then t1 turns the
   xy components; one joint: t1 alone);
3. orientation: the wrist joints turn z_c onto z_K the same way.

Each angle is carried as its (cos, sin) pair, exact from the equations, and written out as
q = atan2 of the pair turned by the joint's offset (q near 0 at the reference, not wrapped
at the offset).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

from ..symbolic.names import index_label
from .robot import Frame, Robot
from .transforms import kk_matrix


class Unreachable(ValueError):
    """Numeric evaluation: the pose is out of reach of a leg (a negative radicand) or
    singular (a vanishing denominator)."""


# -- two kinds of numbers --------------------------------------------------------------------
class Sym:
    """Sympy expressions, each intermediate named in ``prog`` (``prog.assign``); radicands
    and denominators are guards (the generated function returns 1 instead of NaN)."""

    symbolic = True

    def __init__(self, prog):
        self.prog = prog

    def const(self, e):
        return sp.sympify(e)

    def name(self, label, e):
        return self.prog.assign(label, e)

    def den(self, label, e):
        """A named denominator, guarded."""
        return self.prog.guard(label, e)

    def root(self, label, h):
        """sqrt(h), h guarded positive: h + |h| vanishes when h <= 0 (no real root)."""
        h = self.prog.assign(f"H{label}", h)
        self.prog.guard(f"A{label}", h + sp.Abs(h))
        return self.prog.assign(f"R{label}", sp.sqrt(h))

    def sqrt(self, label, e):
        return self.prog.assign(label, sp.sqrt(e))

    def atan2(self, y, x):
        return sp.atan2(y, x)

    def cos(self, e):
        from ..symbolic.trig import named

        return named(self.prog, sp.cos(e))

    def sin(self, e):
        from ..symbolic.trig import named

        return named(self.prog, sp.sin(e))


class Num:
    """Floats; the table's constants by their values."""

    symbolic = False
    EPS = 1e-12

    def __init__(self, values: dict):
        self.values = values
        self.cache: dict = {}  # the frames' constant parts, as numbers, computed once

    def const(self, e):
        if isinstance(e, (float, int)):
            return float(e)
        got = self.cache.get(e)
        if got is None:
            got = self.cache[e] = float(sp.sympify(e).xreplace(self.values))
        return got

    def name(self, label, e):
        return float(e)

    def den(self, label, e):
        if not abs(e) > self.EPS:
            raise Unreachable(f"{label} vanishes")
        return float(e)

    def root(self, label, h):
        if not h > self.EPS:
            raise Unreachable(f"no real root ({label}: {h:.3g})")
        return math.sqrt(h)

    def sqrt(self, label, e):
        return math.sqrt(e)

    def atan2(self, y, x):
        return math.atan2(y, x)

    def cos(self, e):
        return math.cos(e)

    def sin(self, e):
        return math.sin(e)


# -- rigid transforms as (R, p), nested lists --------------------------------------------------
def _mat(alg, M: sp.Matrix):
    """(R, p) of a constant 4x4 sympy matrix."""
    R = [[alg.const(M[i, k]) for k in range(3)] for i in range(3)]
    return R, [alg.const(M[i, 3]) for i in range(3)]


def mul(A, B):
    (Ra, pa), (Rb, pb) = A, B
    R = [[sum(Ra[i][k] * Rb[k][c] for k in range(3)) for c in range(3)] for i in range(3)]
    p = [sum(Ra[i][k] * pb[k] for k in range(3)) + pa[i] for i in range(3)]
    return R, p


def apply(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def apply_t(R, v):
    return [sum(R[k][i] * v[k] for k in range(3)) for i in range(3)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def named_vec(alg, label, v):
    return [alg.name(f"{label}{k + 1}", x) for k, x in enumerate(v)]


def named_mat(alg, label, R):
    return [[alg.name(f"{label}{i + 1}{k + 1}", R[i][k]) for k in range(3)] for i in range(3)]


def identity(alg):
    one, zero = alg.const(1), alg.const(0)
    return [[one if i == k else zero for k in range(3)] for i in range(3)], [zero] * 3


@dataclass
class Angle:
    """A revolute joint's total angle theta (offset included) as its cosine and sine; ``eq``
    = (X, Y, Z, R, eps) when it solves X sin + Y cos = Z, R = sqrt(X^2 + Y^2 - Z^2) (its
    rates follow by implicit differentiation: ``symgen.models.parallel_igm.rate_rules``)."""

    c: object
    s: object
    eq: tuple | None = None

    def rot(self, alg):
        z, o = alg.const(0), alg.const(1)
        return [[self.c, -self.s, z], [self.s, self.c, z], [z, z, o]]


def _cached(alg, key, make):
    """Constant transforms as numbers once per ``Num`` (sympy's matrices are slow)."""
    if alg.symbolic:
        return make()
    got = alg.cache.get(key)
    if got is None:
        got = alg.cache[key] = make()
    return got


def pre(alg, f: Frame):
    """Rz(gamma) Tz(b) Rx(alpha) Tx(d): the frame's constant part before its joint."""
    return _cached(alg, ("pre", f.j),
                   lambda: _mat(alg, kk_matrix(f.gamma, f.b, f.alpha, f.d, 0, 0)))


def offset(f: Frame) -> sp.Expr:
    """theta - q (revolute) or r - q (prismatic): the joint's constant offset."""
    return sp.expand((f.theta if f.sigma == 0 else f.r) - f.q)


def post(alg, f: Frame, total):
    """Rz(theta) Tz(r) with the joint's total value: an Angle (revolute) or r (prismatic);
    a fixed frame's own."""
    if f.sigma == 2:
        return _cached(alg, ("post", f.j),
                       lambda: _mat(alg, kk_matrix(0, 0, 0, 0, f.theta, f.r)))
    if f.sigma == 0:
        rz = (total.rot(alg), [alg.const(0)] * 3)
        return mul(rz, _cached(alg, ("tz", f.j),
                               lambda: _mat(alg, kk_matrix(0, 0, 0, 0, 0, f.r))))
    return mul(_cached(alg, ("rz", f.j), lambda: _mat(alg, kk_matrix(0, 0, 0, 0, f.theta, 0))),
               (identity(alg)[0], [alg.const(0), alg.const(0), total]))


def frame_at(alg, f: Frame, total):
    return mul(pre(alg, f), post(alg, f, total))


def fixed_path(alg, robot: Robot, frames) -> tuple:
    """Product of frames (joints at q = 0) as constants."""
    return _cached(alg, ("path", tuple(frames)), lambda: _fixed_path(alg, robot, frames))


def _fixed_path(alg, robot: Robot, frames) -> tuple:
    T = identity(alg)
    for j in frames:
        f = robot.frame(j)
        T = mul(T, _mat(alg, kk_matrix(f.gamma, f.b, f.alpha, f.d, f.theta, f.r).subs(
            {f.q: 0} if f.q is not None else {})))
    return T


# -- the platform ---------------------------------------------------------------------------
def platform_pose(alg, robot: Robot, coords, platform: int, x):
    """0T = (R, p) of every frame rigidly attached to P (P itself and the fixed frames on
    it) and of the virtual joints' frames: {frame j: (R, p)}. ``x``: each virtual joint's
    total coordinate (theta or r, offset included): numbers, or (symbolic) expressions such
    as q_j + offset, whose sines and cosines get the course's names."""
    T = identity(alg)
    out = {}
    coord_index = {j: k for k, j in enumerate(coords)}
    for j in robot.chain(platform):
        f = robot.frame(j)
        total = None
        if j in coord_index:
            v = x[coord_index[j]]
            total = Angle(alg.cos(v), alg.sin(v)) if f.sigma == 0 else v
        T = mul(T, frame_at(alg, f, total))
        if j in coord_index:
            T = (named_mat(alg, f"RP{index_label(j)}_", T[0]),
                 named_vec(alg, f"PP{index_label(j)}_", T[1]))
        out[j] = T
    out[platform] = T
    on = {platform}
    for f in robot.frames:  # fixed frames on P (their chain: P, then fixed frames)
        if f.sigma == 2 and f.j > platform and f.ant in on:
            out[f.j] = mul(out[f.ant], frame_at(alg, f, None))
            on.add(f.j)
    return out


# -- a leg ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LegPlan:
    """How one leg is solved (found by ``symgen.multibody.parallel``)."""

    index: int  # 0-based
    cut: int  # the cut frame
    target: int  # frame K on the platform (the cut's ``closes``)
    chain: tuple[int, ...]  # frames from the base to the cut's carrier (fixed ones included)
    joints: tuple[int, ...]  # the tree joints among them
    first: int | None  # F: the joint that moves S (None: S fixed on the base)
    pointing: tuple[int, ...]  # D's revolute joints (1 or 2), the last one's origin is S
    prismatic: int | None  # D's prismatic joint on the line S W
    wrist: tuple[int, ...]  # Wr: revolute joints whose axes pass through W
    actuated: int  # the leg's actuated joint: the distance equation's unknown

    @property
    def centre(self) -> int:
        return self.pointing[-1]


def _between(plan: LegPlan, a: int | None, b: int) -> list[int]:
    """Frames of the leg's chain strictly after ``a`` (None: from the base) and before b."""
    chain = list(plan.chain)
    start = 0 if a is None else chain.index(a) + 1
    return chain[start:chain.index(b)]


def _type2(alg, label, X, Y, Z, eps):
    """(cos t, sin t) with X sin t + Y cos t = Z (course: equation of type 2), the root
    ``eps``; guarded: no real root (|Z| > sqrt(X^2 + Y^2)), or X = Y = 0."""
    X, Y, Z = (alg.name(f"{k}T{label}", v) for k, v in (("X", X), ("Y", Y), ("Z", Z)))
    rho2 = alg.den(f"RH{label}", X * X + Y * Y)
    D = alg.root(f"D{label}", rho2 - Z * Z)
    c = alg.name(f"CT{label}", (Y * Z - eps * X * D) / rho2)
    s = alg.name(f"ST{label}", (X * Z + eps * Y * D) / rho2)
    return Angle(c, s, (X, Y, Z, D, eps))


def _turn(alg, label, v, u, norm=None):
    """(cos t, sin t) with Rz(t) v = u in their xy components (the z components agree):
    cos t = (v.u)_xy / |v_xy|^2, sin t = (v x u)_z / |v_xy|^2 (|u_xy| = |v_xy|)."""
    n = norm if norm is not None else alg.den(f"NV{label}", v[0] * v[0] + v[1] * v[1])
    c = alg.name(f"CT{label}", (v[0] * u[0] + v[1] * u[1]) / n)
    s = alg.name(f"ST{label}", (v[0] * u[1] - v[1] * u[0]) / n)
    return Angle(c, s)


def _rot_between(alg, robot, plan, a, b):
    """Rotation from the frame of joint ``a`` (after its joint) to the frame before joint b's
    own rotation: the fixed frames between them and b's Rz(gamma) Rx(alpha)."""
    T = fixed_path(alg, robot, _between(plan, a, b))
    return mul(T, pre(alg, robot.frame(b)))[0]


@dataclass
class LegGeometry:
    """The leg's constants, exact (sympy): where S is, the distance l, the pointing and
    wrist vectors, the prismatic joint's relation r = sign |W - S| - shift."""

    s_first: sp.Matrix  # S in joint F's frame after its joint (F revolute: before Tz(r))
    s_d1: sp.Matrix  # S in the frame before D's first joint
    length2: sp.Expr | None  # l^2 (no prismatic in D)
    v_point: sp.Matrix  # unit vector S -> W in the centre frame (prismatic: its axis, signed)
    sign: int  # prismatic: W - S = sign (r + shift) along its axis
    shift: sp.Expr
    v_cut: sp.Matrix  # z_c in the frame of the last wrist joint (after its joint), or in the
    # centre frame when there is no wrist joint


def geometry(robot: Robot, plan: LegPlan) -> LegGeometry:
    def path(frames, zero=True):
        T = sp.eye(4)
        for j in frames:
            f = robot.frame(j)
            M = kk_matrix(f.gamma, f.b, f.alpha, f.d, f.theta, f.r)
            T = T * (M.subs(f.q, 0) if f.q is not None else M)
        return T

    chain = list(plan.chain)
    c = robot.cuts[[cu.frame.j for cu in robot.cuts].index(plan.cut)].frame
    cut_pre = kk_matrix(c.gamma, c.b, c.alpha, c.d, 0, 0)
    # S in the frame before D's first joint, and in F's frame
    d1 = plan.pointing[0]
    f1 = robot.frame(d1)
    to_centre = kk_matrix(0, 0, 0, 0, f1.theta, f1.r).subs(f1.q, 0) * path(
        chain[chain.index(d1) + 1:chain.index(plan.centre) + 1])
    s_d1 = to_centre[:3, 3]  # S in the frame before D's first joint's rotation
    s_first = sp.zeros(3, 1)
    if plan.first is not None:
        f = robot.frame(plan.first)
        between = path(chain[chain.index(plan.first) + 1:chain.index(d1)])
        T = between * kk_matrix(f1.gamma, f1.b, f1.alpha, f1.d, 0, 0) * to_centre
        if f.sigma == 0:  # S after Rz(theta): Tz(r) S_f
            T = kk_matrix(0, 0, 0, 0, 0, f.r) * T
        else:  # S after Rz(theta_const), before Tz(r)
            T = kk_matrix(0, 0, 0, 0, f.theta, 0) * T
        s_first = T[:3, 3]
    # W in the centre frame, the wrist joints at 0 (their axes pass through W)
    after = chain[chain.index(plan.centre) + 1:]
    if plan.prismatic is None:
        cw = (path(after) * cut_pre)[:3, 3]
        length2 = sp.expand(cw.dot(cw))
        L = sp.sqrt(length2)
        v_point = cw / L
        sign, shift = 1, sp.Integer(0)
    else:
        p = robot.frame(plan.prismatic)
        k = after.index(plan.prismatic)
        A = path(after[:k]) * kk_matrix(p.gamma, p.b, p.alpha, p.d, p.theta, 0)
        z = A[:3, 2]
        a0 = A[:3, 3].dot(z)
        w0 = (path(after[k + 1:]) * cut_pre)[:3, 3][2]
        length2 = None
        total0 = float((offset(p) + a0 + w0).xreplace(dict(robot.constant_symbols)))
        sign = 1 if total0 > 0 else -1
        shift = sp.expand(a0 + w0)
        v_point = sign * z
    # z_c in the last wrist joint's frame (after its joint) or in the centre frame
    last = plan.wrist[-1] if plan.wrist else plan.centre
    tail = chain[chain.index(last) + 1:]
    if plan.wrist:
        fl = robot.frame(last)
        head = kk_matrix(0, 0, 0, 0, 0, fl.r)  # after Rz(theta): its Tz(r) only
    else:
        head = sp.eye(4)
    v_cut = (head * path(tail) * cut_pre)[:3, 2]
    return LegGeometry(s_first, s_d1, length2, v_point, sign, shift, v_cut)


def solve_leg(alg, robot: Robot, plan: LegPlan, geo: LegGeometry, branches: dict,
              TK, known=None) -> dict[int, object]:
    """The totals (Angle or r) of every joint of the leg for the target frame K's pose TK
    = (R, p) in frame 0. ``known``: the actuated joint's total, given (then the distance
    equation is not solved: the closure of a structure whose actuated joints are inputs).
    ``branches``: joint -> +1/-1 for the two-root equations."""
    lab = index_label
    R_K, W = TK
    zK = [R_K[i][2] for i in range(3)]
    out: dict[int, object] = {}
    T = identity(alg)
    if plan.first is not None:
        f = robot.frame(plan.first)
        Tpre = mul(fixed_path(alg, robot, _between(plan, None, plan.first)), pre(alg, f))
        w = named_vec(alg, f"WL{lab(f.j)}_", apply_t(Tpre[0], sub(W, Tpre[1])))
        s = [alg.const(x) for x in geo.s_first]
        L2 = alg.const(geo.length2)
        if known is not None:
            total = known
        elif f.sigma == 0:
            X = w[1] * s[0] - w[0] * s[1]
            Y = w[0] * s[0] + w[1] * s[1]
            Z = (dot(w, w) + dot(s, s) - L2) / 2 - w[2] * s[2]
            total = _type2(alg, lab(f.j), alg.name(f"XL{lab(f.j)}", X),
                           alg.name(f"YL{lab(f.j)}", Y), alg.name(f"ZL{lab(f.j)}", Z),
                           branches[f.j])
        else:  # S moves along z by r: |w - s - r e3| = l
            g = sub(w, s)
            h = alg.root(f"D{lab(f.j)}", L2 - g[0] * g[0] - g[1] * g[1])
            total = alg.name(f"RT{lab(f.j)}", g[2] + branches[f.j] * h)
        out[f.j] = total
        T = mul(Tpre, post(alg, f, total))
        T = (named_mat(alg, f"RF{lab(f.j)}_", T[0]), named_vec(alg, f"PF{lab(f.j)}_", T[1]))
    # the frame before D's first joint, and S
    d1 = robot.frame(plan.pointing[0])
    Tpre = mul(mul(T, fixed_path(alg, robot, _between(plan, plan.first, d1.j))), pre(alg, d1))
    S = [alg.name(f"SL{lab(d1.j)}_{k + 1}", x)
         for k, x in enumerate(mul(Tpre, (identity(alg)[0],
                                          [alg.const(v) for v in geo.s_d1]))[1])]
    d = named_vec(alg, f"DW{lab(d1.j)}_", sub(W, S))
    if plan.prismatic is not None:
        p = robot.frame(plan.prismatic)
        if known is not None:
            out[p.j] = known
            length = (known + alg.const(geo.shift)) * geo.sign
        else:
            length = alg.sqrt(f"LW{lab(p.j)}", dot(d, d))
            out[p.j] = alg.name(f"RT{lab(p.j)}", geo.sign * length - alg.const(geo.shift))
        inv = alg.name(f"IL{lab(p.j)}", 1 / alg.den(f"LD{lab(p.j)}", length))
    else:
        inv = alg.const(1 / sp.sqrt(geo.length2))
    u = [alg.name(f"UL{lab(d1.j)}_{k + 1}", x * inv) for k, x in enumerate(apply_t(Tpre[0], d))]
    v = [alg.const(x) for x in geo.v_point]
    R = Tpre[0]
    if len(plan.pointing) == 2:
        d2 = robot.frame(plan.pointing[1])
        X = _rot_between(alg, robot, plan, d1.j, d2.j)
        a = X[2][0] * v[0] + X[2][1] * v[1]
        b = X[2][1] * v[0] - X[2][0] * v[1]
        c = X[2][2] * v[2]
        t2 = _type2(alg, lab(d2.j), b, a, u[2] - c, branches[d2.j])
        y = apply(X, apply(t2.rot(alg), v))
        t1 = _turn(alg, lab(d1.j), y, u)
        out[d1.j], out[d2.j] = t1, t2
        R = _rmul(R, t1.rot(alg))
        R = _rmul(R, X)
        R = _rmul(R, t2.rot(alg))
    else:
        n = alg.const(v[0] * v[0] + v[1] * v[1])
        t1 = _turn(alg, lab(d1.j), v, u, norm=n)
        out[d1.j] = t1
        R = _rmul(R, t1.rot(alg))
    R = named_mat(alg, f"RC{lab(plan.centre)}_", R)
    # the wrist: z_c onto z_K
    vc = [alg.const(x) for x in geo.v_cut]
    if plan.wrist:
        w1 = robot.frame(plan.wrist[0])
        Rw = _rmul(R, _rot_between(alg, robot, plan, plan.centre, w1.j))
        uk = named_vec(alg, f"ZK{lab(w1.j)}_", apply_t(Rw, zK))
        if len(plan.wrist) == 2:
            w2 = robot.frame(plan.wrist[1])
            X = _rot_between(alg, robot, plan, w1.j, w2.j)
            a = X[2][0] * vc[0] + X[2][1] * vc[1]
            b = X[2][1] * vc[0] - X[2][0] * vc[1]
            c = X[2][2] * vc[2]
            t2 = _type2(alg, lab(w2.j), b, a, uk[2] - c, branches[w2.j])
            y = apply(X, apply(t2.rot(alg), vc))
            out[w1.j], out[w2.j] = _turn(alg, lab(w1.j), y, uk), t2
        else:
            n = alg.const(vc[0] * vc[0] + vc[1] * vc[1])
            out[w1.j] = _turn(alg, lab(w1.j), vc, uk, norm=n)
    return out


def distance_terms(alg, robot: Robot, plan: LegPlan, geo: LegGeometry, total):
    """The leg's distance equation |W - S|^2 = l^2 as functions of its actuated joint's
    total (an Angle, or r): S in frame 0, l^2, dS/dq_a and d(l^2)/dq_a."""
    zero = alg.const(0)
    if plan.first is not None:
        f = robot.frame(plan.first)
        Tpre = mul(fixed_path(alg, robot, _between(plan, None, plan.first)), pre(alg, f))
        s = [alg.const(x) for x in geo.s_first]
        if f.sigma == 0:
            Sp = apply(total.rot(alg), s)
            dSp = [-Sp[1], Sp[0], zero]
        else:
            Sp = [s[0], s[1], s[2] + total]
            dSp = [zero, zero, alg.const(1)]
        S = [a + b for a, b in zip(apply(Tpre[0], Sp), Tpre[1])]
        return S, alg.const(geo.length2), apply(Tpre[0], dSp), zero
    d1 = robot.frame(plan.pointing[0])
    Tpre = mul(fixed_path(alg, robot, _between(plan, None, d1.j)), pre(alg, d1))
    S = [a + b for a, b in zip(apply(Tpre[0], [alg.const(v) for v in geo.s_d1]), Tpre[1])]
    ell = total + alg.const(geo.shift)
    return S, ell * ell, [zero] * 3, 2 * ell


def point_rate(T: dict, coords, robot: Robot, W, k: int):
    """dW/dx_k for a point W fixed on the platform: the k-th virtual joint's screw (its
    axis z, or z x (W - O) for a revolute joint), from the frames of ``platform_pose``."""
    j = coords[k]
    R, p = T[j]
    z = [R[i][2] for i in range(3)]
    if robot.frame(j).sigma == 1:
        return z
    r = sub(W, p)
    return [z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0]]


def _rmul(A, B):
    return [[sum(A[i][k] * B[k][c] for k in range(3)) for c in range(3)] for i in range(3)]


def joint_value(alg, f: Frame, total):
    """q of the joint from its total: a prismatic joint's r minus its offset; a revolute
    joint's angle from (cos, sin) turned back by the offset (q = atan2(sin(t - o),
    cos(t - o)), near 0 at the reference: no jump at the offset's +-pi)."""
    off = offset(f)
    if f.sigma == 1:
        return total - alg.const(off)
    co, so = alg.const(sp.cos(off)), alg.const(sp.sin(off))
    return alg.atan2(total.s * co - total.c * so, total.c * co + total.s * so)


# -- the closure residual, numerically ------------------------------------------------------------
def leg_frames(alg, robot: Robot, plan: LegPlan, totals: dict):
    """0T of the cut frame (cut joint at 0) from the leg's totals."""
    T = identity(alg)
    for j in plan.chain:
        f = robot.frame(j)
        T = mul(T, frame_at(alg, f, totals.get(j)))
    c = robot.cuts[[cu.frame.j for cu in robot.cuts].index(plan.cut)].frame
    return mul(T, pre(alg, c))
