"""Models of a robot with coupled (mimic) joints, in its independent joints.

A mimic joint j is a joint of the tree whose variable is no input but follows an
independent joint m: q_j = k q_m + c (table key ``mimic``, URDF's ``<mimic>``). The
coupling is a linear constraint with a constant Jacobian, the closed structures' G =
dq/dq_a = [I; W] with W constant (Khalil & Dombre, ch. 7, and ``closed_models``): its
rows are the tree's joints, its columns the independent ones; G[j, m] = k. Since W is
constant, qd_j = k qd_m and qdd_j = k qdd_m (no w term), so that every model in the
independent joints is the tree's model

- with q_j, qd_j, qdd_j assigned from the independent ones at the start of the program
  (the closed programs' way), and
- projected at its end by the virtual work (course eq. [49] with q = G q_a + c): Jacobians
  J G, joint torques G' Gamma (the mimic joint's friction FS sign(qd_j) + FV qd_j and rotor
  inertia IA qdd_j are in its tree torque, so they reach the master as k times that),
  inertia and Coriolis matrices G' A G and G' C G (Christoffel symbols transform as a
  tensor under a constant linear map), gravity G' Q;
- the DDM solves the projected system, qdd_a = (G' A G)^-1 (Gamma_a - G' H), by LDL';
- the regressor is G' Phi, on the base parameters of the coupled robot: the couplings make
  more columns dependent (two links turned by the same joint group), found by the rank of
  G' Phi on random states (Gautier's method, ``numerics.base_parameters.from_samples``).

Pinocchio models the same thing (``buildModelFromUrdf(path, mimic=True)``: a mimic joint
has nq = nv = 0 and reads its primary's coordinate), and its rnea and crba return these
projected quantities.
"""

from __future__ import annotations

import sympy as sp

from ..multibody.robot import Robot, index_label, symbol
from ..symbolic.program import Input, Optimized, Program
from .dynamics import fused_dynamics, ldl_solve
from .dynamics import regressor as tree_regressor

# outputs that the coupling does not change (poses, operational velocities and
# accelerations, parameter vectors): the substitution of the mimic variables suffices
UNCHANGED = ("T", "V", "Jdqd", "base", "U", "chi_closed")
STATE = ("q", "qd", "qdd")


def g_matrix(robot: Robot) -> sp.Matrix:
    """G = dq/dq_a: rows the tree's joints (table order), columns the independent ones;
    1 on an independent joint's own row, the multiplier k on its mimic joints' rows."""
    col = {f.j: c for c, f in enumerate(robot.independent)}
    G = sp.zeros(robot.dof, robot.nq)
    for r, f in enumerate(robot.joints):
        if f.mimic is None:
            G[r, col[f.j]] = 1
        else:
            G[r, col[f.mimic.joint]] = f.mimic.multiplier
    return G


def coupling_text(robot: Robot) -> str:
    """``q2 = 0.1 - 0.5*q1, q5 = 2*q4``: the couplings, for documentation."""
    from ..symbolic.readable import text

    def one(f) -> str:
        m = f.mimic
        return f"q{f.j} = {text(m.multiplier * robot.frame(m.joint).q + m.offset)}"

    return ", ".join(one(f) for f in robot.joints if f.mimic is not None)


def _state_input(robot: Robot, name: str, old: Input) -> Input:
    syms = tuple(symbol(f"{name}{f.j}") for f in robot.independent)
    if name == "q":
        units = ", ".join(f"q{f.j} {'m' if f.sigma == 1 else 'rad'}" for f in robot.independent)
        doc = f"independent joint variables [{units}] (mimic joints: {coupling_text(robot)})"
    else:
        doc = old.doc.replace("joint ", "independent joint ", 1)
    return Input(name, syms, doc, old.parameter)


def substitute(robot: Robot, prog: Program, which=STATE) -> Program:
    """``prog`` (a tree program, modified in place) with its state inputs ``which`` reduced to
    the independent joints, and the mimic joints' q, qd, qdd assigned first."""
    names = {i.name for i in prog.inputs}
    first = []
    for f in robot.joints:
        if f.mimic is None:
            continue
        m, k, c = f.mimic.joint, f.mimic.multiplier, f.mimic.offset
        for w in which:
            if w in names:
                e = k * symbol(f"{w}{m}") + (c if w == "q" else 0)
                first.append((symbol(f"{w}{f.j}"), sp.sympify(e)))
    prog.inputs = [(_state_input(robot, i.name, i) if i.name in which else i)
                   for i in prog.inputs]
    for s, _ in first:
        prog.reserve(s.name)
    prog.assignments = first + list(prog.assignments)
    return prog


def _is_reduced(robot: Robot, prog: Program) -> bool:
    q = next((i for i in prog.inputs if i.name in STATE), None)
    return q is None or len(q.symbols) == robot.nq


def reduce(robot: Robot, prog) -> Program:
    """The tree program ``prog`` (a Program, or an ``Optimized`` one) in the independent
    joints: the mimic variables substituted, the joint-space outputs projected by G. A
    program without joint state (the base parameters) or already reduced is returned as
    it is."""
    if isinstance(prog, Optimized):
        if _is_reduced(robot, prog.program):
            return prog
        prog = prog.program
    if _is_reduced(robot, prog):
        return prog
    prog = substitute(robot, prog.copy())
    project(robot, prog, g_matrix(robot))
    return prog


def _project_rows(prog: Program, G: sp.Matrix, exprs, cols: int, label: str) -> list:
    """G' X for X (n x cols, row-major ``exprs``), its elements named ``label``<r><c>."""
    n, m = G.shape
    out = []
    for a in range(m):
        for c in range(cols):
            idx = index_label(a + 1, c + 1) if cols > 1 else index_label(a + 1)
            out.append(prog.assign(f"{label}{idx}", sum(G[k, a] * exprs[k * cols + c]
                                                        for k in range(n) if G[k, a] != 0)))
    return out


def project(robot: Robot, prog: Program, G: sp.Matrix) -> None:
    """Rewrite the joint-space outputs of ``prog`` in the independent joints (in place)."""
    n, m = G.shape
    Gt = G.T
    for idx, o in enumerate(prog.outputs):
        name, shape = o.name, tuple(o.shape)
        if name == "J" and shape == (6, n):
            J = sp.Matrix(6, n, o.exprs)
            JG = [prog.assign(f"JG{index_label(r + 1, c + 1)}",
                              sum(J[r, k] * G[k, c] for k in range(n) if G[k, c] != 0))
                  for r in range(6) for c in range(m)]
            new = (JG, (6, m), o.doc.replace(f"6 x {n}", f"6 x {m}")
                   + "; columns: the independent joints (J G)")
        elif name in ("tau", "Q", "H") and shape == (n,):
            new = (_project_rows(prog, G, o.exprs, 1, f"{name}A"), (m,),
                   o.doc + " on the independent joints (G' tau: the mimic joints' "
                   "torques, friction and rotor inertia included, projected)")
        elif name in ("A", "C") and shape == (n, n):
            X = sp.Matrix(n, n, o.exprs)
            XG = sp.zeros(n, m)
            for r in range(n):
                for c in range(m):
                    XG[r, c] = prog.assign(f"{name}G{index_label(r + 1, c + 1)}",
                                           sum(X[r, k] * G[k, c] for k in range(n)
                                               if G[k, c] != 0))
            Y = sp.zeros(m, m)
            for r in range(m):
                for c in range(m):
                    if name == "A" and c < r:
                        Y[r, c] = Y[c, r]
                        continue
                    Y[r, c] = prog.assign(f"{name}A{index_label(r + 1, c + 1)}",
                                          sum(Gt[r, k] * XG[k, c] for k in range(n)
                                              if Gt[r, k] != 0))
            new = (list(Y), (m, m), f"G' {name} G, {m} x {m} row-major, in the independent "
                   "joints")
        elif name == "Phi" and len(shape) == 2 and shape[0] == n:
            cols = shape[1]
            new = (_project_rows(prog, G, o.exprs, cols, "PA"), (m, cols),
                   f"G' Phi, {m} x {cols} row-major")
        elif name in UNCHANGED or name.startswith("_") or (name == "A" and shape == (6,)):
            continue
        else:
            raise ValueError(f"{prog.name}: no projection on the independent joints is "
                             f"known for its output {name} {shape}")
        exprs, shape, doc = new
        prog.outputs[idx] = type(o)(name, shape, exprs, doc)


def ddm(robot: Robot, gyro: str = "jw", base=None) -> Program:
    """qdd_a = A_a^-1 (Gamma_a - H_a), A_a = G' A G and H_a = G' Gamma_tree(q, qd, 0) (the
    couplings are linear: qdd = G qdd_a, no w term), solved by LDL' (no inverse formed);
    from the fused tree dynamics (tau, A)."""
    prog = fused_dynamics(robot, gyro, "composite", base)
    prog.name = "ddm"
    prog.doc = ("Direct dynamic model in the independent joints: qdd = A_a^-1 (Gamma - H_a), "
                "A_a = G' A G, H_a = G' H (the mimic joints follow: q = G q_a + c), solved "
                "by an LDL' factorization written out (no inverse formed).")
    # qdd = 0 in the tree (H): every joint's acceleration assigned 0 first
    zeros = [(symbol(f"qdd{f.j}"), sp.Integer(0)) for f in robot.joints]
    prog.inputs = [i for i in prog.inputs if i.name != "qdd"]
    prog.assignments = zeros + list(prog.assignments)
    substitute(robot, prog, ("q", "qd"))
    G = g_matrix(robot)
    prog.outputs = [o for o in prog.outputs if o.name in ("tau", "A")]
    project(robot, prog, G)
    H = next(o for o in prog.outputs if o.name == "tau").exprs
    Aflat = next(o for o in prog.outputs if o.name == "A").exprs
    m = robot.nq
    Aa = sp.Matrix(m, m, Aflat)
    tau = [symbol(f"GAMIN{f.j}") for f in robot.independent]
    x = ldl_solve(prog, Aa, [t - h for t, h in zip(tau, H)],
                  [f"QDD{index_label(k + 1)}" for k in range(m)])
    prog.outputs = []
    prog.add_output("qdd", (m,), x, "independent joint accelerations [rad/s^2 or m/s^2]")
    idx = next((k for k, i in enumerate(prog.inputs) if i.parameter), len(prog.inputs))
    prog.inputs.insert(idx, Input("tau", tuple(tau), "independent joint torques/forces "
                                  "[N m or N]"))
    prog.reserve("tau", *(s.name for s in tau))
    return prog


def regressor_full(robot: Robot, base=None) -> Program:
    """G' Phi: the tree's regressor projected, a column per tree base parameter (some of
    them dependent once coupled)."""
    return reduce(robot, tree_regressor(robot, base))


def restrict_regressor(robot: Robot, prog: Program, nb) -> Program:
    """The coupled regressor on the coupled robot's base parameters only: the kept columns
    of G' Phi (``numerics.base_parameters.from_samples``)."""
    prog = prog.copy()
    o = next(o for o in prog.outputs if o.name == "Phi")
    rows, cols = o.shape
    exprs = [o.exprs[r * cols + c] for r in range(rows) for c in nb.kept]
    prog.outputs[prog.outputs.index(o)] = type(o)(
        "Phi", (rows, len(nb.kept)), exprs,
        f"Phi, {rows} x {len(nb.kept)} row-major; column k multiplies the coupled robot's "
        "base parameter k (base_parameters_mimic)")
    prog.doc = ("Identification model in the independent joints: Gamma = Phi(q, qd, qdd) "
                "chi_mimic, chi_mimic the base parameters of the coupled robot "
                "(base_parameters_mimic: the numerical rank of G' Phi, Gautier's method; "
                f"mimic joints: {coupling_text(robot)}).")
    return prog


def base_parameters_mimic(robot: Robot, nb, base) -> Program:
    """chi_mimic = chi_kept + K chi_dropped from the tree's base parameters chi."""
    prog = Program(name="base_parameters_mimic", doc="", constants={})
    chi = base.symbols
    prog.add_input("chi", chi, f"the tree's base parameters, in the order of "
                   f"{robot.name.upper()}_BASE_NAMES")
    out = []
    for r, k in enumerate(nb.kept):
        out.append(chi[k] + sum((int(c) if c == int(c) else sp.Float(c)) * chi[d]
                                for c, d in zip(nb.K[r], nb.dropped) if c != 0))
    prog.doc = (f"Base inertial parameters of the robot with its mimic joints "
                f"({len(nb.kept)}, against {len(chi)} for its tree): "
                + "; ".join(nb.relations()) + ".")
    prog.add_output("chi_mimic", (len(out),), out, "the coupled robot's base parameters, "
                    "the columns of regressor, named after their first term: "
                    + ", ".join(nb.names[k] for k in nb.kept))
    return prog
