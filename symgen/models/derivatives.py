"""Derivatives of the dynamics for optimal control (optional model ``derivatives``).

Fixed base (joint variables q, qd, qdd; course eqs. [79]-[89] with friction
FS sign(qd) + FV qd and rotor inertia IA qdd, in the base inertial parameters):

- ``idm_derivatives``: dtau/dq and dtau/dqd at (q, qd, qdd) (dtau/dqdd is A(q));
- ``gravity_derivatives``: dQ/dq;
- ``ddm_derivatives``: qdd of the direct dynamic model and, at that qdd, dqdd/dq =
  -A^-1 dtau/dq and dqdd/dqd = -A^-1 dtau/dqd (the identity Carpentier & Mansard's ABA
  derivatives use, RSS 2018), with A^-1 = dqdd/dtau from the factors of the unrolled LDL'
  of A (``ldl_factors``, ``ldl_inverse``).

FV is on the diagonal of dtau/dqd; FS sign(qd) is flat away from qd = 0 (where it jumps)
and contributes nothing. Floating base (``base: floating``, the conventions of
``floating.py``), in Pinocchio's free-flyer convention so that results compare directly:
rows [F0; tau] (IDM) or vdot = [a0 - w0 x v0; wd0; qdd] (DDM), columns the tangent
delta = [dp; dtheta; dq] (R0 -> R0 exp([dtheta]x), dp a displacement in frame 0, on which
nothing depends) and the velocity [v0; w0; qd], at fixed vdot (IDM) or fixed [F0; tau]
(DDM): ``idm_floating_derivatives`` and ``ddm_floating_derivatives``.

Two ways to the same matrices; the cheaper after optimization is kept
(``passes.cheapest``):

``forward``: forward-mode differentiation of the Newton-Euler program
(``symbolic.differentiate``) in the 2n directions q, qd, with CSE across them.

``recursion`` (the default winner): the Newton-Euler recursion differentiated in the local
frames. Spatial vectors are [linear; angular] at the frame's origin, in its frame: v_j the
twist of link j, a_j its spatial acceleration (a_0 = [-g; 0]), S_j the joint axis ([0; z]
revolute, [z; 0] prismatic), I^c_j the composite inertia of the subtree D_j (link j and
every link after it), F_j = [E_j; N_j] the wrench joint j transmits, tau_j = S_j . F_j.

1. d/dq_k changes only the transform kX_ant(k), so the links of D_k see their base's
   motion turn about the joint axis: dv_k = v_k x S_k; d/dqd_k gives dv_k = S_k. The
   combination alpha = da + v x dv then goes from frame k to every link of D_k through
   the frame transforms alone (the Coriolis terms v_j x S_j qd_j of the recursion cancel
   in it): alpha_k = a_k^- x S_k + v_k^- x (v_k^- x S_k) for q_k, 2 v_k x S_k for qd_k
   (a_k^-, v_k^- the parent's acceleration and twist seen in frame k).
2. A subtree's wrench answers to such a perturbation through its composite quantities:
   dF_j = I^c_j alpha_j + [2 dw x H_j; Jd_j dw + dw x K_j], dw the angular part of dv_j,
   H_j and K_j the linear and angular momentum of D_j (at O_j) and Jd_j the rate of its
   rotational inertia. (The rate of a moving link's spatial inertia is an inertia of mass 0
   with first moment H: Jd = w^ J - J w^ - (u^ c^ + c^ u^) for a link of twist [u; w] and
   first moment c; rates compose between frames like inertias, eq. [?]'s composite links;
   the linear part of dv drops out of the response.)
3. Hence, for i in D_k: dtau_i/dx_k = rho_i . alpha_k + gamma_i . dw_k, with rho_i =
   I^c_i S_i (the composite-inertia algorithm's column of A, ``inertia.py``) and gamma_i
   a pure moment (Jd_i z + z x K_i revolute, 2 z x H_i prismatic, taken along the axis),
   both carried from frame i down to frame k by wrench transports; for i before k:
   dtau_i/dx_k = S_i . iX_k* Phi_k, Phi_k = dF_k, plus S_k x* F_k for q_k (the joint
   turning the wrench it transmits).

Per pair of joints this costs a few wrench transports and dot products, the composite
quantities O(n): the Panda's dtau/dq and dtau/dqd take 3060 operations against 5293 by
forward mode (README "Derivatives"). A floating base is the root of every subtree: its
velocity columns are the same formulas seeded at frame 0 (dv_0 = e_m, alpha_0 =
v_0 x e_m, the spatial acceleration held), its orientation columns move gravity
(alpha_0 = [e x g0; 0]), its rows are the wrenches carried to O_0.
"""

from __future__ import annotations

import sympy as sp

from ..multibody.robot import Robot, index_label, symbol
from ..multibody.transforms import Chain
from ..symbolic.differentiate import derivatives
from ..symbolic.ldl import ldl_factors, ldl_substitute
from ..symbolic.program import Program
from ..symbolic.vectors import cross, hat
from . import base_parameters as bp
from .dynamics import _base_input, _gravity_input, base_of, direct_dynamics_terms
from .geometry import new_program
from .kinematics import _add_rates
from .newton_euler import backward, inverse_dynamics, link_wrench, link_wrenches
from .recursion import FrameState, Recursion

Z = sp.Matrix([0, 0, 1])
ZERO = sp.zeros(3, 1)
_PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def _vec(prog: Program, base: str, v) -> sp.Matrix:
    return sp.Matrix([prog.assign(f"{base}{'XYZ'[k]}", v[k]) for k in range(3)])


def _sym(prog: Program, base: str, m: sp.Matrix) -> sp.Matrix:
    out = sp.zeros(3, 3)
    for r, c in _PAIRS:
        out[r, c] = out[c, r] = prog.assign(f"{base}{'XYZ'[r]}{'XYZ'[c]}", m[r, c])
    return out


def _dot(a, b) -> sp.Expr:
    return sum(x * y for x, y in zip(list(a[0]) + list(a[1]), list(b[0]) + list(b[1])))


class Composite:
    """The quantities of the differentiated recursion, frame by frame, in local frames:
    the Newton-Euler kinematics (w, V, wd, VP) and transmitted wrenches (E, N), composite
    inertias (J^c, MS^c, M^c), momenta (H, K) and inertia rates (Jd) of every subtree.
    ``base``: frame 0's state when it moves (a floating base, whose link is ``slots[0]``)."""

    def __init__(self, prog: Program, robot: Robot, slots, qd, qdd, gravity, gyro="jw",
                 velocity: bool = True, base: FrameState | None = None):
        from .inertia import _composite

        self.prog, self.robot, self.slots = prog, robot, slots
        self.floating = base is not None
        chain = self.chain = Chain(prog, robot)
        self.qd = dict(zip((f.j for f in robot.joints), qd))
        self.qdd = dict(zip((f.j for f in robot.joints), qdd))
        vd0 = None if base is not None else [-g for g in gravity]
        rec = self.rec = Recursion(prog, chain, robot, qd, qdd, vd0, velocity=velocity,
                                   base=base)
        wrenches = link_wrenches(prog, rec, robot, slots, gyro)
        self.f, self.m = backward(prog, chain, robot, wrenches)
        children: dict[int, list[int]] = {}
        for fr in robot.frames:
            children.setdefault(fr.ant, []).append(fr.j)
        self.children = children
        frames = [fr.j for fr in reversed(robot.frames)] + ([0] if self.floating else [])
        if self.floating:  # the base link's wrench and the children's, at O_0
            F, M = link_wrench(prog, rec, 0, slots[0], gyro)
            for k in children.get(0, []):
                A = chain.rotation(0, k)
                fk = sp.Matrix([prog.assign(f"FDI{index_label(k)}{a}", e)
                                for a, e in zip((1, 2, 3), A * self.f[k])])
                F = F + fk
                M = M + A * self.m[k] + cross(chain.position(0, k), fk)
            self.f[0] = sp.Matrix([prog.assign(f"E0{a}", e) for a, e in zip((1, 2, 3), F)])
            self.m[0] = sp.Matrix([prog.assign(f"N0{a}", e) for a, e in zip((1, 2, 3), M)])
        self.comp: dict[int, tuple] = {}
        for j in frames:
            self.comp[j] = _composite(prog, chain, j, slots[j], children.get(j, []),
                                      self.comp)
        self.H: dict[int, sp.Matrix] = {}
        self.K: dict[int, sp.Matrix] = {}
        self.Jd: dict[int, sp.Matrix] = {}
        if velocity:
            for j in frames:
                self._momentum(j)

    def _momentum(self, j: int) -> None:
        """H, K (momentum of D_j at O_j) and Jd (rate of its rotational inertia)."""
        prog, p, st = self.prog, self.slots[j], self.rec.state[j]
        w, u = st.w, st.v
        J = sp.Matrix([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                       [p["XZ"], p["YZ"], p["ZZ"]]])
        c = sp.Matrix([p["MX"], p["MY"], p["MZ"]])
        lab = index_label(j)
        h = u * p["M"] + cross(w, c)
        k = cross(c, u) + J * w
        jd = hat(w) * J - J * hat(w) - (hat(u) * hat(c) + hat(c) * hat(u))
        for kid in self.children.get(j, []):
            R = self.chain.rotation(j, kid)
            P = self.chain.position(j, kid)
            s = _vec(prog, f"HS{index_label(kid)}", R * self.H[kid])
            h = h + s
            k = k + R * self.K[kid] + cross(P, s)
            ph, sh = hat(P), hat(s)
            jd = jd + R * self.Jd[kid] * R.T - (sh * ph + ph * sh)
        self.H[j] = _vec(prog, f"HL{lab}", h)
        self.K[j] = _vec(prog, f"HA{lab}", k)
        self.Jd[j] = _sym(prog, f"JD{lab}", jd)

    # -- spatial algebra in frame j --------------------------------------------------------
    def axis(self, j: int):
        """S_j as (linear, angular)."""
        return (Z, ZERO) if self.robot.frame(j).sigma == 1 else (ZERO, Z)

    def inertia_times(self, j: int, lin, ang):
        """I^c_j [lin; ang] = [M lin + ang x MS; MS x lin + J ang]."""
        Jc, MSc, Mc = self.comp[j]
        return lin * Mc + cross(ang, MSc), cross(MSc, lin) + Jc * ang

    def response(self, j: int, dv, alpha):
        """dF_j for the perturbation (dv, alpha) of D_j's base (item 2 of the module)."""
        f, m = self.inertia_times(j, *alpha)
        if self.H and any(x != 0 for x in dv[1]):
            w = dv[1]
            f = f + 2 * cross(w, self.H[j])
            m = m + self.Jd[j] * w + cross(w, self.K[j])
        return f, m

    def force_up(self, j: int, f, m, tag: str):
        """A wrench at O_j in frame j, carried to O_ant(j) in frame ant(j), named."""
        i = self.robot.frame(j).ant
        R = self.chain.rotation(i, j)
        f2 = _vec(self.prog, f"{tag}F", R * f)
        m2 = _vec(self.prog, f"{tag}N", R * m + cross(self.chain.position(i, j), f2))
        return f2, m2

    def moment_up(self, j: int, m, tag: str):
        i = self.robot.frame(j).ant
        return _vec(self.prog, f"{tag}N", self.chain.rotation(i, j) * m)

    def seeds(self, k: int, with_qd: bool = True) -> dict:
        """(dv, alpha) of d/dq_k and d/dqd_k at frame k, each as ((lin, ang), (lin, ang))."""
        fr = self.robot.frame(k)
        st = self.rec.state[k]
        qd, qdd = self.qd[k], self.qdd[k]
        prog, lab = self.prog, index_label(k)
        W = st.wi  # the parent's angular velocity, in frame k
        Vk = st.v if st.v is not None else ZERO  # velocity of O_k
        V = Vk - Z * qd if fr.sigma == 1 else Vk  # ... before the joint
        Sl, Sa = self.axis(k)
        # the parent's spatial acceleration in frame k: a_k - S_k qdd_k - v_k x S_k qd_k
        if fr.sigma == 1:
            wdm = st.wd
            lin_a = st.vd - cross(st.w, Vk) - Z * qdd - cross(st.w, Z) * qd
        else:
            wdm = st.wd - Z * qdd - cross(W, Z) * qd
            lin_a = st.vd - cross(W, Vk)
        # v^- x S = [W x Sl + V x Sa; W x Sa]
        dl = _vec(prog, f"DVQL{lab}", cross(W, Sl) + cross(V, Sa))
        da = _vec(prog, f"DVQA{lab}", cross(W, Sa))
        # alpha = a^- x S + v^- x (v^- x S)
        al = cross(wdm, Sl) + cross(lin_a, Sa) + cross(W, dl) + cross(V, da)
        aa = cross(wdm, Sa) + cross(W, da)
        out = {"q": ((dl, da), (_vec(prog, f"ALQL{lab}", al), _vec(prog, f"ALQA{lab}", aa)))}
        if with_qd:
            out["qd"] = ((Sl, Sa), (2 * dl, 2 * da))
        return out

    def base_seeds(self, with_qd: bool, g0) -> dict:
        """A floating base's columns at frame 0: ("q", m) for dtheta_m (gravity g0 turns
        in frame 0: alpha = [e_m x g0; 0]) and ("qd", m) for v0, w0 (dv = e_m, alpha =
        v_0 x e_m with the spatial acceleration held)."""
        st = self.rec.state[0]
        v0, w0 = st.v, st.w
        out = {}
        for m in range(3):
            e = sp.Matrix([1 if i == m else 0 for i in range(3)])
            out[("q", 3 + m)] = ((ZERO, ZERO), (cross(e, g0), ZERO))
            if with_qd:
                out[("qd", m)] = ((e, ZERO), (cross(w0, e), ZERO))
                out[("qd", 3 + m)] = ((ZERO, e), (cross(v0, e), cross(w0, e)))
        return out


def recursion_derivatives(prog: Program, robot: Robot, slots, qd, qdd, gravity,
                          with_qd: bool = True, gyro: str = "jw", friction: bool = True,
                          comp: Composite | None = None, g0=None) -> dict:
    """{(kind, row, column): derivative}, kind "q" (q, or the tangent delta of a floating
    base) or "qd" (qd, or [v0; w0; qd]); rows and columns index the joints in table order,
    after the 6 base rows and columns of a floating base (``comp`` built with its state,
    ``g0`` gravity in frame 0)."""
    c = comp or Composite(prog, robot, slots, qd, qdd, gravity, gyro, velocity=with_qd)
    kinds = ("q", "qd") if with_qd else ("q",)
    off = 6 if c.floating else 0
    joints = robot.joints
    index = {f.j: off + k for k, f in enumerate(joints)}
    out: dict[tuple[str, int, int], sp.Expr] = {}
    seeds = {f.j: c.seeds(f.j, with_qd) for f in joints}

    def torque(fr, f, m):
        return f[2] if fr.sigma == 1 else m[2]

    def base_rows(kind, col, f, m):
        for r in range(3):
            out[(kind, r, col)] = f[r]
            out[(kind, 3 + r, col)] = m[r]

    # Phi_k: the diagonal, the rows of k's ancestors (and a floating base's rows)
    for fk in joints:
        k = fk.j
        lab = index_label(k)
        for kind in kinds:
            dv, alpha = seeds[k][kind]
            f, m = c.response(k, dv, alpha)
            if kind == "q":  # S_k x* F_k
                Sl, Sa = c.axis(k)
                f = f + cross(Sa, c.f[k])
                m = m + cross(Sa, c.m[k]) + cross(Sl, c.f[k])
            tag = f"PHI{kind.upper()}"
            f, m = _vec(prog, f"{tag}F{lab}", f), _vec(prog, f"{tag}N{lab}", m)
            out[(kind, index[k], index[k])] = torque(fk, f, m)
            node = k
            while node != 0 and (robot.frame(node).ant != 0 or c.floating):
                f, m = c.force_up(node, f, m, f"{tag}{index_label(k, robot.frame(node).ant)}")
                node = robot.frame(node).ant
                if node == 0:
                    base_rows(kind, index[k], f, m)
                elif robot.frame(node).is_joint:
                    out[(kind, index[node], index[k])] = torque(robot.frame(node), f, m)
    # the rows of k's descendants: rho_i and gamma_i carried down to k (and to frame 0)
    base = c.base_seeds(with_qd, g0) if c.floating else {}
    for fi in joints:
        i = fi.j
        Jc, MSc, Mc = c.comp[i]
        if fi.sigma == 1:
            rho = (Z * Mc, cross(MSc, Z))
            gam = (2 * c.H[i][1], -2 * c.H[i][0], 0) if with_qd else None
        else:
            rho = (cross(Z, MSc), Jc[:, 2])
            gam = ((c.Jd[i][0, 2] + c.K[i][1], c.Jd[i][1, 2] - c.K[i][0], c.Jd[i][2, 2])
                   if with_qd else None)
        rf, rm = rho
        gm = sp.Matrix(gam) if gam is not None else None
        node = i
        while node != 0 and (robot.frame(node).ant != 0 or c.floating):
            tag = index_label(i, robot.frame(node).ant)
            rf, rm = c.force_up(node, rf, rm, f"AR{tag}")
            if gm is not None:
                gm = c.moment_up(node, gm, f"GR{tag}")
            node = robot.frame(node).ant
            if node == 0:
                cols = base.items()
            elif robot.frame(node).is_joint:
                cols = (((kind, index[node]), seeds[node][kind]) for kind in kinds)
            else:
                continue
            for (kind, col), ((_, da), alpha) in cols:
                val = _dot((rf, rm), alpha)
                if gm is not None:
                    val = val + sum(g * x for g, x in zip(gm, da))
                out[(kind, index[i], col)] = val
    if c.floating:  # the base rows of the base columns: D_0 is the whole robot
        for (kind, col), (dv, alpha) in base.items():
            base_rows(kind, col, *c.response(0, dv, alpha))
    if friction and with_qd:
        for fr in joints:
            key = ("qd", index[fr.j], index[fr.j])
            out[key] = out[key] + slots[fr.j]["FV"]
    return out


def inline(prog: Program, sub: Program, exprs):
    """Append ``sub``'s assignments to ``prog`` (equal expressions reuse ``prog``'s names)
    and return ``exprs`` (expressions of ``sub``) in ``prog``'s names."""
    mapping: dict[sp.Symbol, sp.Expr] = {}
    for s, e in sub.assignments:
        mapping[s] = prog.assign(s.name, e.xreplace(mapping))
    return [e.xreplace(mapping) for e in exprs]


def forward_derivatives(prog: Program, robot: Robot, slots, qd, qdd, gravity,
                        with_qd: bool = True, gyro: str = "jw", friction: bool = True,
                        **_) -> dict:
    """The same dictionary (fixed base) by forward-mode differentiation of the
    Newton-Euler program, built apart (``qdd`` may be names of ``prog``: they are held
    fixed, as partial derivatives want) and inlined into ``prog``."""
    sub = Program(name="_derivatives", doc="", constants=dict(prog.constants))
    sub.reserve(*prog._names)
    # without friction: FS sign(qd) is flat (no DiracDelta), FV is added on the diagonal
    taus = inverse_dynamics(sub, robot, slots, qd, qdd, gravity, friction=False, gyro=gyro)
    n = robot.dof
    sub.add_output("_tau", (n,), taus, "")
    variables = list(robot.q) + (list(qd) if with_qd else [])
    (d,) = derivatives(sub, variables)
    flat = inline(prog, sub, [x for row in d for x in row])
    width = len(variables)
    out = {}
    for i in range(n):
        for k in range(n):
            out[("q", i, k)] = flat[i * width + k]
            if with_qd:
                out[("qd", i, k)] = flat[i * width + n + k]
    if friction and with_qd:
        for k, fr in enumerate(robot.joints):
            out[("qd", k, k)] = out[("qd", k, k)] + slots[fr.j]["FV"]
    return out


METHODS = {"recursion": recursion_derivatives, "forward": forward_derivatives}


def _matrix(d: dict, kind: str, size: int) -> sp.Matrix:
    return sp.Matrix(size, size, lambda r, c: d.get((kind, r, c), sp.Integer(0)))


def _add_matrix(prog: Program, name: str, M: sp.Matrix, doc: str) -> None:
    prog.add_output(name, M.shape, list(M), doc)


def idm_derivatives(robot: Robot, method: str = "recursion", gyro: str = "jw",
                    base: bp.BaseParameters | None = None) -> Program:
    n = robot.dof
    prog = new_program(robot, "idm_derivatives",
                       "Derivatives of the inverse dynamic model (eqs. [79]-[89] with friction "
                       "and rotor inertia): dtau/dq and dtau/dqd at (q, qd, qdd); dtau/dqdd is "
                       "A(q) (inertia). FV is on the diagonal of dtau/dqd; the derivative of "
                       "FS sign(qd) is taken as 0 (it is, away from qd = 0).")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    d = METHODS[method](prog, robot, slots, qd, qdd, g, gyro=gyro)
    _add_matrix(prog, "dtau_dq", _matrix(d, "q", n), f"dtau/dq, {n} x {n} row-major "
                "(row i: tau_i; column k: q_k)")
    _add_matrix(prog, "dtau_dqd", _matrix(d, "qd", n), f"dtau/dqd, {n} x {n} row-major")
    return prog


def gravity_derivatives(robot: Robot, method: str = "recursion",
                        base: bp.BaseParameters | None = None) -> Program:
    n = robot.dof
    prog = new_program(robot, "gravity_derivatives",
                       "Derivative of the gravity torques: dQ/dq (the IDM's dtau/dq at "
                       "qd = qdd = 0; symmetric: the Hessian of the potential energy).")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    zeros = [sp.Integer(0)] * n
    d = METHODS[method](prog, robot, slots, zeros, zeros, g, with_qd=False, friction=False)
    _add_matrix(prog, "dQ_dq", _matrix(d, "q", n), f"dQ/dq, {n} x {n} row-major")
    return prog


# -- the LDL' factors of A, and what they solve ------------------------------------------

def ldl_apply(prog: Program, L: sp.Matrix, inv, rhs, names) -> list[sp.Expr]:
    """x with L D L' x = rhs (forward, diagonal and backward substitution), named."""
    return ldl_substitute(prog, L, inv, rhs, [f"Y{n}" for n in names], names)


def ldl_inverse(prog: Program, L: sp.Matrix, inv) -> sp.Matrix:
    """A^-1 = L'^-1 D^-1 L^-1 from the factors: the unit lower triangular X = L^-1 first
    (X_ij = -sum_{j<=k<i} L_ik X_kj), then the upper triangle of X' D^-1 X, symmetric."""
    n = L.shape[0]
    X = sp.eye(n)
    for j in range(n):
        for i in range(j + 1, n):
            X[i, j] = prog.assign(f"LI{index_label(i + 1, j + 1)}",
                                  -sum(L[i, k] * X[k, j] for k in range(j, i)))
    out = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            out[i, j] = out[j, i] = prog.assign(
                f"MI{index_label(i + 1, j + 1)}",
                sum(X[k, i] * inv[k] * X[k, j] for k in range(j, n)))
    return out


def _times(prog: Program, Minv: sp.Matrix, D: sp.Matrix, label: str, skip=()) -> sp.Matrix:
    """-A^-1 D, named; the columns in ``skip`` are left 0 (given in closed form)."""
    n, m = D.shape
    return sp.Matrix(n, m, lambda r, c: sp.Integer(0) if c in skip else prog.assign(
        f"{label}{index_label(r + 1, c + 1)}",
        -sum(Minv[r, k] * D[k, c] for k in range(n) if D[k, c] != 0)))


def elimination_order(robot: Robot, floating: bool = False) -> list[int]:
    """Rows and columns of A in the order the LDL' eliminates them: the joints from the last
    back to the first, a floating base's six last. Every frame comes after its table
    successors, so that A_ij = 0 for i, j on different branches stays 0 in L (no fill-in:
    the factors of a tree keep its branch-induced sparsity, Featherstone 2005)."""
    off = 6 if floating else 0
    return [off + k for k in reversed(range(robot.dof))] + list(range(off))


class Factored:
    """The LDL' factors of A taken in ``order``, and what they solve, in A's own order."""

    def __init__(self, prog: Program, A: sp.Matrix, order: list[int]):
        self.prog, self.order = prog, order
        self.L, self.inv = ldl_factors(prog, A.extract(order, order))

    def solve(self, rhs, names) -> list[sp.Expr]:
        o = self.order
        xp = ldl_apply(self.prog, self.L, self.inv, [rhs[i] for i in o], [names[i] for i in o])
        x = [None] * len(o)
        for k, i in enumerate(o):
            x[i] = xp[k]
        return x

    def inverse(self) -> sp.Matrix:
        Mp = ldl_inverse(self.prog, self.L, self.inv)
        n = len(self.order)
        out = sp.zeros(n, n)
        for a, i in enumerate(self.order):
            for b, j in enumerate(self.order):
                out[i, j] = Mp[a, b]
        return out


def ddm_derivatives(robot: Robot, method: str = "recursion", gyro: str = "jw",
                    base: bp.BaseParameters | None = None) -> Program:
    n = robot.dof
    prog = new_program(robot, "ddm_derivatives",
                       "Direct dynamic model and its derivatives: qdd = A^-1 (Gamma - H) by "
                       "the LDL' of A written out (as ddm), dqdd/dq = -A^-1 dtau/dq and "
                       "dqdd/dqd = -A^-1 dtau/dqd at that qdd (dtau as idm_derivatives), and "
                       "A^-1 = dqdd/dGamma from the same factors.")
    qd, tau, slots, g, H, A = direct_dynamics_terms(prog, robot, base, gyro)
    fac = Factored(prog, A, elimination_order(robot))
    rhs = [prog.assign(f"R{index_label(k + 1)}", t - h) for k, (t, h) in enumerate(zip(tau, H))]
    qdd = fac.solve(rhs, [f"QDD{index_label(k + 1)}" for k in range(n)])
    d = METHODS[method](prog, robot, slots, qd, qdd, g, gyro=gyro)
    Minv = fac.inverse()
    prog.add_output("qdd", (n,), qdd, "joint accelerations [rad/s^2 or m/s^2]")
    _add_matrix(prog, "dqdd_dq", _times(prog, Minv, _matrix(d, "q", n), "XQ"),
                f"dqdd/dq, {n} x {n} row-major")
    _add_matrix(prog, "dqdd_dqd", _times(prog, Minv, _matrix(d, "qd", n), "XV"),
                f"dqdd/dqd, {n} x {n} row-major")
    _add_matrix(prog, "Minv", Minv, f"A^-1 = dqdd/dtau, {n} x {n} row-major")
    return prog


# -- floating base -------------------------------------------------------------------------

def _floating_state(prog: Program, robot: Robot, with_accel: bool):
    from .floating import DV0_DOC, V0_DOC, _gravity0, _slots, _twist

    v0, w0 = _twist(prog, "V0", V0_DOC)
    a = _twist(prog, "dV0", DV0_DOC) if with_accel else None
    g0 = _gravity0(prog, robot)
    slots = _slots(prog, robot)
    return (v0, w0), a, g0, slots


def idm_floating_derivatives(robot: Robot, gyro: str = "jw") -> Program:
    nv = robot.dof + 6
    prog = new_program(robot, "idm_floating_derivatives",
                       "Derivatives of idm_floating in Pinocchio's free-flyer convention: "
                       "d[F0; tau]/d(delta) and d[F0; tau]/dv at fixed vdot = [a0 - w0 x v0; "
                       "wd0; qdd], delta = [dp; dtheta; dq] (R0 -> R0 exp([dtheta]x)), v = "
                       "[v0; w0; qd]; friction as idm_floating's.")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    (v0, w0), (a0, wd0), g0, slots = _floating_state(prog, robot, True)
    base = FrameState(w0, wd0, _vec(prog, "VP0", a0 - g0), v0)
    c = Composite(prog, robot, slots, qd, qdd, None, gyro, base=base)
    d = recursion_derivatives(prog, robot, slots, qd, qdd, None, comp=c, g0=g0)
    cols = f"columns [dp (3), dtheta (3), q (n)] of the tangent delta, {nv} x {nv} row-major"
    _add_matrix(prog, "dF_dq", _matrix(d, "q", nv), "d[F0; tau]/d(delta), rows [F0; tau], "
                + cols)
    _add_matrix(prog, "dF_dv", _matrix(d, "qd", nv), "d[F0; tau]/dv, rows [F0; tau], columns "
                f"[v0 (3), w0 (3), qd (n)], {nv} x {nv} row-major")
    return prog


def ddm_floating_derivatives(robot: Robot, gyro: str = "jw") -> Program:
    from .floating import _matrix as floating_inertia
    from .floating import _run

    n = robot.dof
    nv = n + 6
    prog = new_program(robot, "ddm_floating_derivatives",
                       "Direct dynamics of the floating-base robot and its derivatives in "
                       "Pinocchio's free-flyer convention: vdot = [a0 - w0 x v0; wd0; qdd] "
                       "(the classical a0 of ddm_floating less w0 x v0), dvdot/d(delta) and "
                       "dvdot/dv = -A^-1 d[F0; tau]/d(...) at that vdot (idm_floating_"
                       "derivatives), and A^-1 = dvdot/d[F0; tau], by the LDL' of A written "
                       "out.")
    (qd,) = _add_rates(prog, robot, "qd")
    (v0, w0), _, g0, slots = _floating_state(prog, robot, False)
    tau = [symbol(f"GAMIN{f.j}") for f in robot.joints]
    prog.add_input("tau", tau, "joint torques/forces [N m or N]")
    fext = [symbol(f"FB{a}") for a in "XYZ"] + [symbol(f"MB{a}") for a in "XYZ"]
    prog.add_input("F0", fext, "[f; m] external wrench on the base at O_0, in frame 0")
    # the reading order of ddm_floating: the wrench at rest, A, then the factors
    zero = (sp.zeros(3, 1), sp.zeros(3, 1))
    C0, Ct = _run(prog, robot, slots, qd, [0] * n, (v0, w0), zero, g0, gyro)
    A = floating_inertia(prog, robot, slots)
    fac = Factored(prog, A, elimination_order(robot, floating=True))
    rhs = [prog.assign(f"R{index_label(k + 1)}", r) for k, r in
           enumerate([fe - x for fe, x in zip(fext, C0)] + [t - x for t, x in zip(tau, Ct)])]
    names = [f"DVB{k}" for k in range(1, 7)] + [f"QDD{index_label(f.j)}" for f in robot.joints]
    x = fac.solve(rhs, names)
    a0, wd0, qdd = sp.Matrix(x[:3]), sp.Matrix(x[3:6]), x[6:]
    base = FrameState(w0, wd0, _vec(prog, "VP0", a0 - g0), v0)
    c = Composite(prog, robot, slots, qd, qdd, None, gyro, base=base)
    d = recursion_derivatives(prog, robot, slots, qd, qdd, None, comp=c, g0=g0)
    Minv = fac.inverse()
    a_s = a0 - cross(w0, v0)
    prog.add_output("vdot", (nv,), list(a_s) + list(wd0) + list(qdd),
                    "vdot = [a0 - w0 x v0 (3); wd0 (3); qdd (n)]: Pinocchio's free-flyer "
                    "acceleration (the spatial acceleration of the base, in frame 0)")
    # d[F0; tau]/d(dtheta) = -A[:, :3] [g0]x and d[F0; tau]/dv0 = A[:, :3] [w0]x (gravity
    # and the base's classical acceleration turn with the base; A[:, :3] = d/da0), so
    # A^-1 gives those columns in closed form: [[g0]x; 0] and -[[w0]x; 0]
    dq = _times(prog, Minv, _matrix(d, "q", nv), "XQ", skip=range(6))
    dv = _times(prog, Minv, _matrix(d, "qd", nv), "XV", skip=range(3))
    for r in range(3):
        for c in range(3):
            dq[r, 3 + c] = hat(g0)[r, c]
            dv[r, c] = -hat(w0)[r, c]
    _add_matrix(prog, "dvdot_dq", dq, f"dvdot/d(delta), columns [dp; dtheta; q], {nv} x "
                f"{nv} row-major")
    _add_matrix(prog, "dvdot_dv", dv, f"dvdot/dv, columns [v0; w0; qd], {nv} x {nv} "
                "row-major")
    _add_matrix(prog, "Minv", Minv, f"A^-1 = dvdot/d[F0; tau], {nv} x {nv} row-major")
    return prog


__all__ = ["idm_derivatives", "ddm_derivatives", "gravity_derivatives",
           "idm_floating_derivatives", "ddm_floating_derivatives"]
