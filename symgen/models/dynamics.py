"""Dynamic models (course section 1.4): inverse dynamics with base or standard parameters,
inertia matrix, gravity, Coriolis/centrifugal terms, H, direct dynamics, identification model.

All of them run the Newton-Euler model of ``newton_euler.py`` (the inertia matrix also by
composite links in ``inertia.py``), with the base inertial parameters of
``symgen.models.base_parameters`` unless stated otherwise.
"""

from __future__ import annotations

import sympy as sp

from ..multibody.robot import INERTIAL_KEYS, Robot, index_label, symbol
from ..symbolic.differentiate import derivatives, joint_label
from ..symbolic.ldl import ldl_factors, ldl_substitute
from ..symbolic.program import Program
from . import base_parameters as bp
from .geometry import new_program, terminal
from .kinematics import _add_rates
from .newton_euler import inverse_dynamics


def base_of(robot: Robot, base: bp.BaseParameters | None = None) -> bp.BaseParameters:
    """``base`` when given (a build computes it once, ``RobotData.base``, and passes it to
    every model), else the base parameters of ``robot`` computed now."""
    return base if base is not None else bp.compute(robot)


def _symbolic(exprs) -> list[sp.Symbol]:
    return [s for s in exprs if s.is_Symbol]


def _gravity_input(prog: Program, robot: Robot) -> tuple[sp.Expr, ...]:
    syms = sorted({s for g in robot.gravity for s in sp.sympify(g).free_symbols
                   if s.name in ("G1", "G2", "G3")}, key=lambda s: s.name)
    if syms:
        prog.add_input("grav", syms, "symbolic gravity components [" +
                       ", ".join(s.name for s in syms) + "] (m/s^2, in frame 0)",
                       parameter=True)
    return tuple(robot.gravity)


def _base_input(prog: Program, base: bp.BaseParameters, all_symbolic: bool = False):
    """Slots for the Newton-Euler model; the symbolic base parameters become the input."""
    if all_symbolic:
        slots = {j: dict(keys) for j, keys in base.symbol_slots.items()}
        syms = base.symbols
    else:
        slots = base.slots
        syms = [symbol(n) for n in base.inputs]
    if syms:
        prog.add_input("base", syms, "base inertial parameters, in the order of "
                       + _base_order(base), parameter=True)
    return slots


def _standard_input(prog: Program, robot: Robot):
    slots = {f.j: dict(f.inertia) for f in robot.frames}
    syms = [f.inertia[k] for f in robot.frames for k in INERTIAL_KEYS
            if f.inertia[k].is_Symbol]
    if syms:
        prog.add_input("std", syms, "standard inertial parameters XXj XYj XZj YYj YZj ZZj "
                       "MXj MYj MZj Mj IAj FSj FVj, frame by frame", parameter=True)
    return slots


def _torque_output(prog: Program, robot: Robot, name: str, taus, doc: str):
    prog.add_output(name, (robot.dof,), taus, doc)


def idm(robot: Robot, standard: bool = False, gyro: str = "jw",
        friction: bool = True, base: bp.BaseParameters | None = None) -> Program:
    base = None if standard else base_of(robot, base)
    name = "idm_standard" if standard else "idm"
    params = "standard" if standard else "base"
    prog = new_program(robot, name,
                       f"Inverse dynamic model by Newton-Euler with the {params} inertial "
                       "parameters: joint torques for q, qd, qdd (eqs. [79]-[89], with "
                       "friction FS sign(qd) + FV qd and rotor inertia IA qdd).")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    slots = _standard_input(prog, robot) if standard else _base_input(prog, base)
    g = _gravity_input(prog, robot)
    taus = inverse_dynamics(prog, robot, slots, qd, qdd, g, gyro=gyro, friction=friction)
    _torque_output(prog, robot, "tau", taus, "joint torques/forces [N m or N]")
    return prog


GYRO = ("jw", "grouped", "dv")


def best_idm(robot: Robot, base: bp.BaseParameters | None = None) -> tuple[str, Program]:
    """The form of J wd + w x (J w) that makes this robot's IDM cheapest after the full
    optimization, and that IDM, optimized: a build chooses the form once
    (``RobotData.gyro``) for every Newton-Euler based model and keeps the winner as its
    ``idm`` (building it again would give the same program)."""
    from ..symbolic.passes import cheapest

    base = base_of(robot, base)
    # as every model's alternatives are chosen
    k, opt, _ = cheapest([idm(robot, gyro=g, base=base) for g in GYRO])
    return GYRO[k], opt


def best_gyro(robot: Robot, base: bp.BaseParameters | None = None) -> str:
    """The cheapest form of the gyroscopic term for this robot (``best_idm``)."""
    return best_idm(robot, base)[0]


def idm_alternatives(robot: Robot, standard: bool = False,
                     base: bp.BaseParameters | None = None) -> list[Program]:
    """J wd + w x (J w) through J w (SYMORO), through the products w_k w_l, or grouped by
    parameter on those products: the cheapest wins."""
    return [idm(robot, standard, g, base=base) for g in GYRO]


def idm_wrench(robot: Robot, gyro: str = "jw", n: int | None = None,
               base: bp.BaseParameters | None = None) -> Program:
    """The IDM with an external wrench on link n: the terminal one (``idm_wrench``) or a
    tree's other leaf (``idm_wrench_frame_<n>``)."""
    last = terminal(robot)
    n = last if n is None else n
    prog = new_program(robot, "idm_wrench" if n == last else f"idm_wrench_frame_{n}",
                       f"Inverse dynamic model with an external wrench: the "
                       f"{'terminal ' if n == last else ''}link {n} exerts fe = [f; m] on "
                       f"the environment (in frame {n}, at O{n}).")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    fe = [symbol(f"FE{k}") for k in ("X", "Y", "Z")] + [symbol(f"ME{k}") for k in "XYZ"]
    prog.add_input("fe", fe, f"[fx fy fz mx my mz] exerted by link {n} on the environment, "
                   f"in frame {n}")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    taus = inverse_dynamics(prog, robot, slots, qd, qdd, g,
                            fe=(n, sp.Matrix(fe[:3]), sp.Matrix(fe[3:])), gyro=gyro)
    _torque_output(prog, robot, "tau", taus, "joint torques/forces [N m or N]")
    return prog


def _base_order(base) -> str:
    """Which list names the entries of a `base` array: all base parameters, or only those
    that stay symbolic (the header's <NAME>_BASE_INPUT_NAMES) when some are numbers."""
    guard = base.robot.name.upper()
    if len(base.inputs) != len(base.names):
        return f"{guard}_BASE_INPUT_NAMES (the symbolic ones of {guard}_BASE_NAMES)"
    return f"{guard}_BASE_NAMES"


def base_parameters_program(robot: Robot,
                            base: bp.BaseParameters | None = None) -> Program | None:
    base = base_of(robot, base)
    symbolic = set(base.inputs)
    sym = [(n, v) for n, v in zip(base.names, base.values) if n in symbolic]
    if not sym:
        return None
    prog = new_program(robot, "base_parameters",
                       "Base inertial parameters from the standard ones (grouping "
                       "relations, Khalil & Bennis regrouping plus the base rules).")
    prog.inputs = [i for i in prog.inputs if i.name != "q"]
    _standard_input(prog, robot)
    prog.add_output("base", (len(sym),), [v for _, v in sym],
                    f"base inertial parameters in the order of {_base_order(base)}")
    return prog


def gravity(robot: Robot, base: bp.BaseParameters | None = None) -> Program:
    prog = new_program(robot, "gravity", "Gravity torques Q(q) (the IDM with qd = qdd = 0).")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    zeros = [0] * robot.dof
    taus = inverse_dynamics(prog, robot, slots, zeros, zeros, g, friction=False)
    _torque_output(prog, robot, "Q", taus, "gravity torques [N m or N]")
    return prog


def h_vector(robot: Robot, gyro: str = "jw", base: bp.BaseParameters | None = None
             ) -> Program:
    prog = new_program(robot, "h", "H(q, qd) = C(q, qd) qd + Q(q) + friction: the IDM "
                       "with qdd = 0, so that A(q) qdd + H = Gamma (eq. [43]).")
    (qd,) = _add_rates(prog, robot, "qd")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    taus = inverse_dynamics(prog, robot, slots, qd, [0] * robot.dof, g, gyro=gyro)
    _torque_output(prog, robot, "H", taus, "H(q, qd) [N m or N]")
    return prog


def _inertia_columns(prog: Program, robot: Robot, slots) -> sp.Matrix:
    """A(q) column by column: the IDM with qd = 0, g = 0, qdd = e_k (IA on the diagonal)."""
    n = robot.dof
    cols = []
    for k in range(n):
        e = [0] * n
        e[k] = 1
        cols.append(inverse_dynamics(prog, robot, slots, [0] * n, e, [0, 0, 0],
                                     friction=False))
    return sp.Matrix(n, n, lambda r, c: cols[c][r])


def inertia(robot: Robot, method: str = "composite",
            base: bp.BaseParameters | None = None) -> Program:
    prog = new_program(robot, "inertia", "Inertia matrix A(q), symmetric positive definite, "
                       "rotor inertias IA on the diagonal (eq. [43]).")
    slots = _base_input(prog, base_of(robot, base))
    if method == "composite":
        from .inertia import composite_inertia

        A = composite_inertia(prog, robot, slots)
    else:
        A = _inertia_columns(prog, robot, slots)
    n = robot.dof
    names = [[f"A{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    A = prog.assign_matrix(names, A)
    prog.add_output("A", (n, n), list(A), f"A(q), {n} x {n} row-major")
    return prog


def fused_dynamics(robot: Robot, gyro: str = "jw", method: str = "composite",
                   base: bp.BaseParameters | None = None) -> Program:
    """``dynamics``: the IDM tau, the inertia matrix A and the gravity torques Q of one
    state in one function, sharing every intermediate (the sines and cosines, the
    rotations, the velocities): a controller that needs all three pays the trigonometry
    once. The same equations as idm, inertia and gravity."""
    n = robot.dof
    prog = new_program(robot, "dynamics", "Fused dynamics: the joint torques tau of the IDM "
                       "(eqs. [79]-[89], with friction and rotor inertia), the inertia matrix "
                       "A(q) and the gravity torques Q(q) of one state, sharing their "
                       "intermediates.")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    taus = inverse_dynamics(prog, robot, slots, qd, qdd, g, gyro=gyro)
    _torque_output(prog, robot, "tau", taus, "joint torques/forces [N m or N]")
    if method == "composite":
        from .inertia import composite_inertia

        A = composite_inertia(prog, robot, slots)
    else:
        A = _inertia_columns(prog, robot, slots)
    names = [[f"A{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    A = prog.assign_matrix(names, A)
    prog.add_output("A", (n, n), list(A), f"A(q), {n} x {n} row-major")
    zeros = [0] * n
    Q = inverse_dynamics(prog, robot, slots, zeros, zeros, g, friction=False)
    _torque_output(prog, robot, "Q", Q, "gravity torques [N m or N]")
    return prog


# A(q) column by column (n IDM passes) is not among the inertia model's alternatives: it
# never came out cheaper than the composite links, on any table of robots/, any chain of
# bench/zoo.py (28 real robots, 2 to 7 joints: 1.2x the composite form's operations for the
# UR arms, 3.2x for the Panda) or the synthetic chains (2.0x at n = 4, 2.9x at 12, 3.4x at 24),
# and building and optimizing it took 60 % of the inertia model's generation time. It stays
# as ``inertia(robot, "columns")``, a second way to the same matrix.


def inertia_alternatives(robot: Robot, base: bp.BaseParameters | None = None
                         ) -> list[Program]:
    return [inertia(robot, "composite", base_of(robot, base))]


def coriolis(robot: Robot, base: bp.BaseParameters | None = None) -> Program:
    """C(q, qd) in the Christoffel form of eq. [49]: C_ij = sum_k c_i,jk qd_k with
    c_i,jk = (dA_ij/dq_k + dA_ik/dq_j - dA_jk/dq_i) / 2, so that dA/dt - 2C is skew."""
    n = robot.dof
    prog = new_program(robot, "coriolis", "Coriolis and centrifugal matrix C(q, qd) of "
                       "eq. [49] (Christoffel symbols): C qd is the Coriolis/centrifugal "
                       "torque and dA/dt - 2C is skew-symmetric.")
    (qd,) = _add_rates(prog, robot, "qd")
    slots = _base_input(prog, base_of(robot, base))
    from .inertia import composite_inertia

    A = composite_inertia(prog, robot, slots)
    names = [[f"A{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    A = prog.assign_matrix(names, A)
    prog.add_output("_A", (n, n), list(A), "")
    (dA,) = derivatives(prog, list(robot.q), joint_label(robot))
    prog.outputs = []
    D = [[dA[r * n + c] for c in range(n)] for r in range(n)]  # D[r][c][k] = dA_rc/dq_k
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = sum((D[i][j][k] + D[i][k][j] - D[j][k][i]) * qd[k]
                          for k in range(n)) / 2
    names = [[f"CC{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    C = prog.assign_matrix(names, C)
    prog.add_output("C", (n, n), list(C), f"C(q, qd), {n} x {n} row-major")
    return prog


def coriolis_from_newton_euler(robot: Robot, gyro: str = "jw",
                               base: bp.BaseParameters | None = None) -> Program:
    """The same C(q, qd) as the Christoffel form, as half the derivative of the
    velocity torques with respect to qd: h_i = sum_jk c_i,jk qd_j qd_k with c_i,jk symmetric
    in j, k, so dh_i/dqd_j = 2 sum_k c_i,jk qd_k = 2 C_ij. h is the Newton-Euler IDM with
    qdd = 0, no gravity and no friction: n derivatives of a program of size O(n), O(n^2),
    where the Christoffel form takes the n^3 derivatives of A(q)."""
    n = robot.dof
    prog = new_program(robot, "coriolis", "Coriolis and centrifugal matrix C(q, qd) of "
                       "eq. [49] (Christoffel symbols): C qd is the Coriolis/centrifugal "
                       "torque and dA/dt - 2C is skew-symmetric.")
    (qd,) = _add_rates(prog, robot, "qd")
    slots = _base_input(prog, base_of(robot, base))
    taus = inverse_dynamics(prog, robot, slots, qd, [0] * n, [0, 0, 0], friction=False,
                            gyro=gyro)
    prog.add_output("_h", (n,), list(taus), "")
    (dh,) = derivatives(prog, list(qd), lambda k: f"qd{joint_label(robot)(k)}")
    prog.outputs = []
    C = sp.Matrix(n, n, lambda i, j: dh[i][j] / 2)
    names = [[f"CC{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    C = prog.assign_matrix(names, C)
    prog.add_output("C", (n, n), list(C), f"C(q, qd), {n} x {n} row-major")
    return prog


def direct_dynamics_terms(prog: Program, robot: Robot, base: bp.BaseParameters | None,
                          gyro: str = "jw"):
    """What a direct dynamic model starts from, eq. [43]: its inputs (qd, the torques
    GAMINj, the base parameters, gravity) and H(q, qd) by Newton-Euler at qdd = 0 and A(q)
    by composite links, named Aij; (qd, tau, slots, gravity, H, A). Shared by ``ddm`` and
    ``derivatives.ddm_derivatives``."""
    from .inertia import composite_inertia

    n = robot.dof
    qd, = _add_rates(prog, robot, "qd")
    tau = [symbol(f"GAMIN{f.j}") for f in robot.joints]
    prog.add_input("tau", tau, "joint torques/forces [N m or N]")
    slots = _base_input(prog, base_of(robot, base))
    g = _gravity_input(prog, robot)
    H = inverse_dynamics(prog, robot, slots, qd, [0] * n, g, gyro=gyro)
    A = composite_inertia(prog, robot, slots)
    names = [[f"A{index_label(r + 1, c + 1)}" for c in range(n)] for r in range(n)]
    return qd, tau, slots, g, H, prog.assign_matrix(names, A)


def ddm(robot: Robot, gyro: str = "jw", base: bp.BaseParameters | None = None
        ) -> Program:
    """qdd = A^-1 (Gamma - H) by an unrolled LDL' factorization of A (no inverse formed)."""
    n = robot.dof
    prog = new_program(robot, "ddm", "Direct dynamic model qdd = A(q)^-1 (Gamma - H(q, qd)) "
                       "(eq. [43]), solved by an LDL' factorization of A written out "
                       "(no inverse formed).")
    qd, tau, slots, g, H, A = direct_dynamics_terms(prog, robot, base, gyro)
    x = ldl_solve(prog, A, [t - h for t, h in zip(tau, H)],
                  [f"QDD{index_label(k + 1)}" for k in range(n)])
    prog.add_output("qdd", (n,), x, "joint accelerations [rad/s^2 or m/s^2]")
    return prog


def ldl_solve(prog: Program, A: sp.Matrix, rhs, out_names) -> list[sp.Expr]:
    """x with A x = rhs by an LDL' factorization written out (A = L D L', L unit lower
    triangular): no inverse formed; each pivot DLk is a guarded denominator. The right-hand
    side is named Rk after the factorization."""
    L, inv = ldl_factors(prog, A)
    rhs = [prog.assign(f"R{index_label(k + 1)}", r) for k, r in enumerate(rhs)]
    return ldl_substitute(prog, L, inv, rhs, [f"Y{index_label(k + 1)}" for k in range(len(rhs))],
                          out_names)


def regressor(robot: Robot, base: bp.BaseParameters | None = None) -> Program:
    """Identification model Gamma = Phi(q, qd, qdd) chi (eq. [140]), chi the base
    parameters (friction and the rotor inertias that are not regrouped included)."""
    base = base_of(robot, base)
    prog = new_program(robot, "regressor",
                       "Identification model: Gamma = Phi(q, qd, qdd) chi (eq. [140]), chi "
                       f"the base parameters in the order of {robot.name.upper()}_BASE_NAMES.")
    qd, qdd = _add_rates(prog, robot, "qd", "qdd")
    g = _gravity_input(prog, robot)
    # every base parameter a symbol, the ties in their place
    slots = {j: dict(keys) for j, keys in base.symbol_slots.items()}
    taus = inverse_dynamics(prog, robot, slots, qd, qdd, g)
    prog.add_output("_tau", (robot.dof,), taus, "")
    chi = base.symbols
    (Phi,) = derivatives(prog, chi, lambda k: chi[k].name)
    prog.outputs = []
    prog.add_output("Phi", (robot.dof, len(chi)), [x for row in Phi for x in row],
                    f"Phi, {robot.dof} x {len(chi)} row-major; column k multiplies chi[k]")
    return prog
