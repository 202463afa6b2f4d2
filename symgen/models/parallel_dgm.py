"""Direct geometric model of a parallel robot: the platform coordinates x from the actuated
joints q_a, from the legs' distance equations |W_i(x) - S_i(q_ai)| = l_i
(``symgen.multibody.parallel_legs``).

- A platform that translates in space with three legs (a Delta: W_i = P + c_i, c_i
  constant): P lies on the three spheres of centres S_i - c_i and radii l_i. With
  e = C_2 - C_1, f = C_3 - C_1, y = P - C_1: 2 e.y = r_1^2 - r_2^2 + |e|^2 and
  2 f.y = r_1^2 - r_3^2 + |f|^2 give y's component in the centres' plane, |y| = r_1 its
  component along n = e x f, +-sqrt(r_1^2 - |y_plane|^2) / |n|: two assembly modes, mirror
  images through the centres' plane. The one of the reference configuration is ``x``, the
  other ``x_other``; a trajectory that crosses no type-2 singularity (P in the centres'
  plane) stays in one mode. Status 1 where the spheres do not meet, or the centres are
  aligned.
- A platform that translates in a plane with two planar legs (a five-bar): the two circles
  of centres S_i - c_i, radii sqrt(l_i^2 - h_i^2) (h_i the constant offset off the plane)
  meet at P = C_1 + a (C_2 - C_1) +- h perp(C_2 - C_1), a = (r_1^2 - r_2^2 + d^2) / (2 d^2),
  h^2 = r_1^2 / d^2 - a^2; the same two modes and status.
- Otherwise (a platform that turns: the planar 3-RRR, the Gough-Stewart platform): NEWTON
  iterations on F(x, q_a) = 0 from the seed x0 (the previous control period's pose),
  x <- x - A^-1 F, written out (a fixed cost); status 1 when A is singular on the way or
  the constraints are not met to NEWTON_TOL (|F_i| in m^2, about 2 l_i times the distance
  error) at the end.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from ..multibody import parallel_legs as pl
from ..multibody.parallel import ParallelStructure
from ..symbolic.names import index_label
from . import parallel_igm as igm
from .parallel_jacobians import Constraints, actuated_inputs, actuated_totals
from .parallel_linalg import solve

NEWTON_STEPS = 8
NEWTON_TOL = 1e-10


class Exact(pl.Sym):
    """Sympy expressions, nothing named (constants of the geometry)."""

    def __init__(self):
        super().__init__(None)

    def name(self, label, e):
        return sp.sympify(e)

    den = name

    def cos(self, e):
        return sp.cos(e)

    def sin(self, e):
        return sp.sin(e)


def _translation(st: ParallelStructure):
    """P's position as p0 + M x for a platform that only translates (exact), and the
    offsets c_i = W_i - P (constant)."""
    alg = Exact()
    xs = igm.coordinate_symbols(st, "xt")
    T = pl.platform_pose(alg, st.robot, st.coordinates, st.platform, list(xs))
    p = sp.Matrix(T[st.platform][1])
    zero = dict.fromkeys(xs, 0)
    p0 = p.xreplace(zero)
    M = p.jacobian(sp.Matrix(xs))
    offs = [sp.Matrix(T[lp.target][1]) - p for lp in st.legs]
    return p0, M, [sp.simplify(c) for c in offs]


def _centres(alg, st: ParallelStructure, at, offs):
    """Centres C_i = S_i - c_i and squared radii of the legs' spheres."""
    C, r2 = [], []
    for i, (lp, tot) in enumerate(zip(st.legs, at)):
        S, l2, _, _ = pl.distance_terms(alg, st.robot, lp, st.geometry[lp.index], tot)
        C.append(pl.named_vec(alg, f"CS{index_label(i + 1)}_",
                              [s - alg.const(c) for s, c in zip(S, offs[i])]))
        r2.append(alg.name(f"RS{index_label(i + 1)}", l2))
    return C, r2


def _spheres(alg, st, at, offs, eps):
    C, r2 = _centres(alg, st, at, offs)
    e, f = pl.sub(C[1], C[0]), pl.sub(C[2], C[0])
    e = pl.named_vec(alg, "ES", e)
    f = pl.named_vec(alg, "FS", f)
    a = alg.name("AS", r2[0] - r2[1] + pl.dot(e, e))
    b = alg.name("BS", r2[0] - r2[2] + pl.dot(f, f))
    n = pl.named_vec(alg, "NS", [e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2],
                                 e[0] * f[1] - e[1] * f[0]])
    n2 = alg.den("N2S", pl.dot(n, n))
    ee, ff, ef = pl.dot(e, e), pl.dot(f, f), pl.dot(e, f)
    al = alg.name("ALS", (ff * a - ef * b) / (2 * n2))
    be = alg.name("BES", (ee * b - ef * a) / (2 * n2))
    y = pl.named_vec(alg, "YS", [al * u + be * v for u, v in zip(e, f)])
    g = alg.root("S", (r2[0] - pl.dot(y, y)) / n2)
    return [[C[0][k] + y[k] + s * g * n[k] for k in range(3)] for s in (eps, -eps)]


def _circles(alg, st, at, offs, eps):
    e1, e2, nrm = st.plane
    C, r2 = _centres(alg, st, at, offs)
    # in-plane coordinates and radii (the offsets off the plane are constants)
    h2 = []
    for i, lp in enumerate(st.legs):
        h = float(_plane_offset(st, lp, offs[i], nrm))
        h2.append(h * h)
    P2 = [[alg.name(f"CP{index_label(i + 1, k + 1)}", pl.dot(C[i], [alg.const(v) for v in e]))
           for k, e in enumerate((e1, e2))] for i in range(2)]
    R2 = [alg.name(f"RP{index_label(i + 1)}", r2[i] - alg.const(h2[i])) for i in range(2)]
    dx = alg.name("DXC", P2[1][0] - P2[0][0])
    dy = alg.name("DYC", P2[1][1] - P2[0][1])
    dd = alg.den("DDC", dx * dx + dy * dy)
    k1 = alg.name("K1C", (R2[0] - R2[1] + dd) / (2 * dd))
    hh = alg.root("C", R2[0] / dd - k1 * k1)
    out = []
    for s in (eps, -eps):
        u = [P2[0][0] + k1 * dx - s * hh * dy, P2[0][1] + k1 * dy + s * hh * dx]
        # back to frame 0 (the plane through the reference pose)
        out.append(u)
    return out


def _plane_offset(st, lp, off, nrm):
    """h_i = (W_i - S_i) . n at the reference (constant: the leg moves in the plane)."""
    totals = st.solve(st.x_ref)
    alg = st.num
    f = st.robot.frame(lp.actuated)
    S, _, _, _ = pl.distance_terms(alg, st.robot, lp, st.geometry[lp.index], totals[f.j])
    W = st.targets(st.x_ref)[lp.target][1]
    return float(np.dot(np.subtract(W, S), nrm))


def _to_coordinates(alg, st, P, p0, M, planar=False):
    """x from P's position (or its in-plane coordinates): M x = P - p0."""
    if planar:
        e1, e2, _ = st.plane
        Mp = sp.Matrix([[sum(float(e[r]) * M[r, c] for r in range(3)) for c in range(2)]
                        for e in (e1, e2)])
        p0p = [sum(float(e[r]) * p0[r] for r in range(3)) for e in (e1, e2)]
        Mi = Mp.inv()
        return [sum(Mi[r, c] * (P[c] - p0p[c]) for c in range(2)) for r in range(2)]
    Mi = M.inv()
    return [sum(Mi[r, c] * (P[c] - p0[c]) for c in range(3)) for r in range(3)]


def _mode(st, offs, p0, M):
    """The root of the reference configuration (+1 or -1)."""
    alg = st.num
    at = []
    for j in st.actuated_legs():
        f = st.robot.frame(j)
        t = float(pl.offset(f).xreplace(st.values))
        at.append(pl.Angle(math.cos(t), math.sin(t)) if f.sigma == 0 else t)
    offs_n = [[alg.const(v) for v in c] for c in offs]
    fn = _spheres if st.dgm == "spheres" else _circles
    best = None
    for eps in (1, -1):
        P = fn(alg, st, at, offs_n, eps)[0]
        x = _to_coordinates(alg, st, P, [float(v.xreplace(st.values)) for v in p0],
                            M.xreplace(st.values), st.dgm == "circles")
        err = float(np.abs(np.array(x, dtype=float) - st.x_ref).max())
        if best is None or err < best[0]:
            best = (err, eps)
    return best[1]


def closed_form(prog, st: ParallelStructure):
    """The two assembly modes' coordinates (the reference's first) from the program's
    actuated joint symbols: spheres or circles."""
    alg = pl.Sym(prog)
    p0, M, offs = _translation(st)
    eps = _mode(st, offs, p0, M)
    fn = _spheres if st.dgm == "spheres" else _circles
    modes = fn(alg, st, actuated_totals(alg, st), offs, eps)
    return [_to_coordinates(alg, st, P, p0, M, st.dgm == "circles") for P in modes]


def newton(prog, st: ParallelStructure, seed) -> list:
    """NEWTON_STEPS Newton iterations on F(x, q_a) = 0 from ``seed``, status guard."""
    alg = pl.Sym(prog)
    at = actuated_totals(alg, st)
    x = list(seed)
    m = st.m
    for it in range(1, NEWTON_STEPS + 1):
        c = Constraints(prog, st, x, at, label=f"N{it}")
        (step,) = solve(prog, c.A, [c.F], f"N{it}")
        x = [prog.assign(f"XN{index_label(it, k + 1)}", x[k] - step[k]) for k in range(m)]
    c = Constraints(prog, st, x, at, label="NF")
    res = sum(f * f for f in c.F)
    prog.guard("NEWTON_OK", sp.Max(0, 1 - res / sp.Float(NEWTON_TOL ** 2)))
    return x


def dgm_parallel(st: ParallelStructure):
    robot = st.robot
    m = st.m
    if st.dgm in ("spheres", "circles"):
        prog = igm.new_program(robot, "dgm_parallel", "Direct geometric model of the "
                               "parallel robot in closed form: the platform coordinates x "
                               "from the actuated joints q_a, the intersection of the legs' "
                               + ("three spheres" if st.dgm == "spheres" else "two circles")
                               + " (x: the assembly mode of the reference configuration, "
                               "x_other: the other one); returns 1 where they do not meet.")
        actuated_inputs(prog, st)
        xs = closed_form(prog, st)
        prog.add_output("x", (m,), xs[0], "platform coordinates, the assembly mode of the "
                        "reference configuration")
        prog.add_output("x_other", (m,), xs[1], "platform coordinates, the other assembly "
                        "mode")
        return prog
    prog = igm.new_program(robot, "dgm_parallel", "Direct geometric model of the parallel "
                           f"robot: the platform coordinates x from the actuated joints q_a "
                           f"by {NEWTON_STEPS} Newton iterations on the legs' constraints "
                           "F(x, q_a) = 0 from the seed x0 (the previous solution), x <- x - "
                           f"A^-1 F; returns 1 if A is singular on the way or |F| is not "
                           f"below {NEWTON_TOL:g} at the end.")
    actuated_inputs(prog, st)
    seed = igm.add_coordinates(prog, st, "x0", "xs", "seed of the platform coordinates (the "
                               "previous solution)")
    prog.add_output("x", (m,), newton(prog, st, seed), "platform coordinates")
    return prog
