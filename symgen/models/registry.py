"""Which models exist and how to build them, in the order they appear in generated files."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..symbolic.program import Optimized, Program
from . import (
    closed_loop,
    closed_models,
    coupled,
    derivatives,
    dynamics,
    floating,
    fused,
    geometry,
    inverse_geometry,
    inverse_kinematics,
    kinematics,
    parallel_closure,
    parallel_dgm,
    parallel_dynamics,
    parallel_igm,
    parallel_jacobians,
)
from .robot_data import RobotData

CHRISTOFFEL_UP_TO = 8


@dataclass(frozen=True)
class Model:
    """One entry of ``--models``.

    ``kind`` says what ``build`` returns:
    - "programs": a list of functions, each a list of alternative formulations (Programs)
      of the same result, of which codegen keeps the one with the fewest operations;
    - "igm": the inverse geometric model by Paul's method (``BuiltIgm``: nested branches,
      not a straight-line program), or why there is none;
    - "solver": nothing to build: a numeric solver that each backend writes around the
      models it ``requires`` (``build`` is None);
    - "group": nothing to build: a name for the models it ``requires``.
    """

    build: Callable[[RobotData], object] | None
    doc: str
    kind: str = "programs"
    requires: tuple[str, ...] = ()
    dynamic: bool = False  # needs the base parameters (RobotData.base)
    gyro: bool = False  # built around the Newton-Euler IDM (RobotData.gyro)
    optional: bool = False  # generated when asked for, not by default
    open_only: bool = False  # meaningless for a closed structure's equivalent tree
    # not generated for a robot with mimic joints (the tree's closed forms do not apply)
    uncoupled_only: bool = False
    # "floating", "closed" or "parallel": builds nothing for a robot without a floating
    # base, loops, or a parallel table
    only: str | None = None

    def builds_for(self, robot) -> bool:
        """Whether ``build`` has something to build for ``robot`` (a solver has not)."""
        if self.kind in ("solver", "group"):
            return False
        return self.only is None or bool(getattr(robot, self.only))


def _idm(d: RobotData) -> list[list[Program]]:
    r, g, b = d.robot, d.gyro, d.base
    # the IDM itself was built and optimized when its gyroscopic form was chosen
    return ([[Optimized(d.idm)], [dynamics.idm(r, True, g, base=b)],
             [dynamics.idm_wrench(r, g, base=b)]]
            + [[dynamics.idm_wrench(r, g, k, base=b)] for k in geometry.other_leaves(r)]
            + ([[p]] if (p := dynamics.base_parameters_program(r, b)) is not None else []))


def _coriolis(d: RobotData) -> list[list[Program]]:
    # the Christoffel form is the cheaper code up to 8 joints; past that, building it from
    # A(q)'s n^3 derivatives dominates the generation time (280 s at n = 24), and half the
    # derivative of the Newton-Euler velocity torques gives the same matrix in O(n^2)
    if d.robot.dof <= CHRISTOFFEL_UP_TO:
        return [[dynamics.coriolis(d.robot, d.base)]]
    return [[dynamics.coriolis_from_newton_euler(d.robot, d.gyro, d.base)]]


def _floating(d: RobotData) -> list[list[Program]]:
    r = d.robot
    if not r.floating:
        return []
    return [[floating.idm_floating(r, d.gyro)], [floating.inertia_floating(r)],
            [floating.ddm_floating(r, d.gyro)], [floating.com_floating(r)],
            [floating.momentum_floating(r)]]


def _floating_identification(d: RobotData) -> list[list[Program]]:
    """A floating-base robot's regressor on its base parameters, found numerically."""
    r = d.robot
    if not r.floating:
        return []
    full = floating.regressor_floating_full(r, d.gyro)
    nb = d.floating_base(full)
    return [[floating.regressor_floating(full, nb, r)],
            [floating.base_parameters_floating(r, nb)]]


def _closed(d: RobotData) -> list[list[Program]]:
    """A closed structure's models in its actuated joints: the loops' solution
    (``closed_loop``) and each tree model closed by it (``closed_models``); nothing for an
    open structure."""
    r = d.robot
    if not r.closed:
        return []
    if r.parallel:
        return _parallel_closed(d)
    cl, g, b = d.closure, d.gyro, d.base
    c = closed_models
    regressor = c.regressor_closed(cl, dynamics.regressor(r, b))
    rates = closed_loop.loop_rates(cl)
    cb = d.closed_base(regressor, rates)
    return [[closed_loop.passive(cl)], [closed_loop.loop_jacobian(cl)], [rates],
            [c.dgm_closed(cl, geometry.dgm(r, o)) for o in ("backward", "forward")],
            [c.idm_closed(cl, dynamics.idm(r, gyro=g, base=b))],
            [c.inertia_closed(cl, dynamics.inertia(r, "composite", b))],
            [c.gravity_closed(cl, dynamics.gravity(r, b))],
            [c.ddm_closed(cl, dynamics.fused_dynamics(r, g, "composite", b))],
            [c.restrict_regressor(regressor, cb)], [c.base_parameters_closed(cl, cb, b)]]


def _parallel_closed(d: RobotData) -> list[list[Program]]:
    """A parallel robot's closed-structure models in its actuated joints, its loops solved
    through the platform (``parallel_closure``): the passive joints, W, the rates, the
    DGM, and the identification models, the closed structure's base parameters found on
    the regressor in platform coordinates (``parallel_dynamics``) which comes with them;
    the dynamic models are ``closed_dynamics`` (another task of a parallel build)."""
    r, st = d.robot, d.parallel
    cl, b = d.closure, d.base
    c, pd = closed_models, parallel_dynamics
    full = pd.regressor_parallel_full(st, b)
    cb = d.parallel_base(full)
    return [[parallel_closure.passive(cl)], [parallel_closure.loop_jacobian(cl)],
            [parallel_closure.loop_rates(cl)],
            [c.dgm_closed(cl, geometry.dgm(r, o)) for o in ("backward", "forward")],
            [c.restrict_regressor(c.regressor_closed(cl, dynamics.regressor(r, b)), cb)],
            [c.base_parameters_closed(cl, cb, b)], [pd.restrict(full, cb, r)]]


def _parallel_closed_dynamics(d: RobotData) -> list[list[Program]]:
    """A parallel robot's closed-structure dynamics in its actuated joints (the closed
    models' IDM, inertia matrix, gravity and DDM, through the platform); nothing for another
    robot (their closed dynamics come with ``closed``)."""
    r = d.robot
    if not r.parallel:
        return []
    cl, g, b = d.closure, d.gyro, d.base
    c = closed_models
    return [[c.idm_closed(cl, dynamics.idm(r, gyro=g, base=b))],
            [c.inertia_closed(cl, dynamics.inertia(r, "composite", b))],
            [c.gravity_closed(cl, dynamics.gravity(r, b))],
            [c.ddm_closed(cl, dynamics.fused_dynamics(r, g, "composite", b))]]


def _parallel_dynamics(d: RobotData) -> list[list[Program]]:
    """A parallel robot's dynamics in its platform coordinates (Khalil-Ibrahim's
    projection, ``parallel_dynamics``; the regressor comes with the closed models, whose
    base parameters it gives); nothing for another robot."""
    if not d.robot.parallel:
        return []
    st, g, b = d.parallel, d.gyro, d.base
    pd = parallel_dynamics
    return [[pd.idm_parallel(st, g, b)], [pd.inertia_parallel(st, b)],
            [pd.ddm_parallel(st, g, b)]]


def _parallel(d: RobotData) -> list[list[Program]]:
    """A parallel robot's geometric and kinematic models in its platform coordinates;
    nothing for another robot."""
    if not d.robot.parallel:
        return []
    st = d.parallel
    j = parallel_jacobians
    return [[parallel_igm.igm_parallel(st)], [parallel_dgm.dgm_parallel(st)],
            [j.jacobians_parallel(st)], [j.ikm_parallel(st)], [j.dkm_parallel(st)],
            [j.singularity_parallel(st)]]


def _ddm(d: RobotData) -> list[list[Program]]:
    if d.robot.coupled:  # the projected system's own LDL' (coupled)
        return [[coupled.ddm(d.robot, d.gyro, d.base)]]
    return [[dynamics.ddm(d.robot, d.gyro, d.base)]]


def _derivatives(which: str):
    """The derivative models (``derivatives``): the differentiated recursion and forward
    mode over the Newton-Euler program where both apply, the cheaper kept."""
    D = derivatives

    def build(d: RobotData) -> list[list[Program]]:
        r, g, b = d.robot, d.gyro, d.base
        if which == "idm":
            return [[D.idm_derivatives(r, m, g, b) for m in D.METHODS]]
        if which == "ddm":
            return [[D.ddm_derivatives(r, m, g, b) for m in D.METHODS]]
        if which == "gravity":
            return [[D.gravity_derivatives(r, m, b) for m in D.METHODS]]
        if not r.floating:
            return []
        if which == "idm_floating":
            return [[D.idm_floating_derivatives(r, g)]]
        return [[D.ddm_floating_derivatives(r, g)]]

    return build


def _regressor(d: RobotData) -> list[list[Program]]:
    """The regressor on the base parameters; with mimic joints, G' Phi on the coupled
    robot's base parameters (found numerically) and their relation to the tree's."""
    if not d.robot.coupled:
        return [[dynamics.regressor(d.robot, d.base)]]
    full = coupled.regressor_full(d.robot, d.base)
    nb = d.coupled_base(full)
    return [[coupled.restrict_regressor(d.robot, full, nb)],
            [coupled.base_parameters_mimic(d.robot, nb, d.base)]]


MODELS: dict[str, Model] = {
    # a tree's other leaves get dgm_frame_<k> (and jacobian_frame_<k>) too
    "dgm": Model(lambda d: [[geometry.dgm(d.robot, "backward", k),
                             geometry.dgm(d.robot, "forward", k)]
                            for k in [None, *geometry.other_leaves(d.robot)]],
                 "direct geometric model (and a tree's other leaves)"),
    "transforms": Model(lambda d: [[geometry.transforms(d.robot)]], "0Tj of every frame"),
    "jacobian": Model(lambda d: [kinematics.jacobian_alternatives(d.robot)]
                      + ([[kinematics.tool_jacobian(d.robot)]] if d.robot.E is not None else [])
                      + kinematics.extra_jacobians(d.robot),
                      "Jacobians: 0Jn, projections, frames, tool"),
    "velocity": Model(lambda d: [kinematics.velocity_alternatives(d.robot)],
                      "operational velocity"),
    "jdot_qdot": Model(lambda d: [[kinematics.jdot_qdot(d.robot)]], "J'q' (eq. [157])"),
    "acceleration": Model(lambda d: [[kinematics.acceleration(d.robot)]],
                          "operational acceleration"),
    "ijacobian": Model(lambda d: inverse_kinematics.ijacobian_models(d.robot),
                       "inverse Jacobians in closed form (eq. [37])", open_only=True,
                       uncoupled_only=True),
    "ikm": Model(None, "inverse kinematic model: LU or damped least squares on the "
                 "generated Jacobian, written by each backend", kind="solver",
                 requires=("jacobian",), open_only=True),
    "idm": Model(_idm, "inverse dynamics (base and standard parameters, external wrench)",
                 dynamic=True, gyro=True),
    "inertia": Model(lambda d: [dynamics.inertia_alternatives(d.robot, d.base)],
                     "inertia matrix A(q)", dynamic=True),
    "gravity": Model(lambda d: [[dynamics.gravity(d.robot, d.base)]], "gravity torques Q(q)",
                     dynamic=True),
    "coriolis": Model(_coriolis, "Coriolis matrix C(q, qd)", dynamic=True, gyro=True),
    "h": Model(lambda d: [[dynamics.h_vector(d.robot, d.gyro, d.base)]], "H = C qd + Q + "
               "friction", dynamic=True, gyro=True),
    "ddm": Model(_ddm, "direct dynamics",
                 dynamic=True, gyro=True),
    "regressor": Model(_regressor,
                       "identification model Phi (eq. [140])", dynamic=True),
    # a floating base (table: base: floating): F0 and tau, the (6+n)^2 inertia matrix, the
    # base and joint accelerations, the centre of mass and its Jacobian, the centroidal
    # momentum; nothing for a fixed base
    "floating": Model(_floating, "floating-base dynamics", dynamic=True, gyro=True,
                      only="floating"),
    "floating_regressor": Model(_floating_identification, "floating-base identification "
                                "model on its base parameters (numerical)", dynamic=True,
                                gyro=True, optional=True, only="floating"),
    # the iterative fallback of the IGM runs on transforms, the Jacobian and ikm's solver
    "igm": Model(lambda d: inverse_geometry.build_igm(d.robot),
                 "inverse geometric model by Paul's method", kind="igm",
                 requires=("transforms", "ikm"), open_only=True),
    "ctc": Model(None, "computed-torque control step around the generated IDM, written by "
                 "each backend", kind="solver", requires=("idm",), dynamic=True,
                 open_only=True),
    # a closed structure (cut frames in the table): passive joints, W, the rates, and the
    # DGM, IDM, inertia, gravity, DDM and regressor in the actuated joints
    "closed": Model(_closed, "closed-loop models in the actuated joints", dynamic=True,
                    gyro=True, only="closed"),
    # a parallel robot's closed dynamics (IDM, inertia, gravity, DDM in the actuated
    # joints), apart from its other closed models so that a build makes them in parallel
    "closed_dynamics": Model(_parallel_closed_dynamics, "a parallel robot's closed-loop "
                             "dynamics in the actuated joints", dynamic=True, gyro=True,
                             only="parallel"),
    # a parallel robot (table key parallel): IGM leg by leg, DGM, Gosselin-Angeles
    # Jacobians, IKM, DKM, singularity tests in the platform coordinates, and the dynamics
    # in them (the regressor in them comes with the closed models: it gives their base
    # parameters)
    "parallel": Model(_parallel, "parallel-robot models in the platform coordinates",
                      only="parallel"),
    "parallel_dynamics": Model(_parallel_dynamics, "parallel-robot dynamics in the platform "
                               "coordinates", dynamic=True, gyro=True, only="parallel"),
    "dynamics": Model(lambda d: [[dynamics.fused_dynamics(d.robot, d.gyro, m, d.base)
                                  for m in ("composite", "columns")]],
                      "tau, A and Q of one state in one call, sharing intermediates",
                      dynamic=True, gyro=True, optional=True),
    # derivatives for optimal control (``derivatives`` asks for all of them): dtau/dq and
    # dtau/dqd; the DDM with dqdd/dq, dqdd/dqd and A^-1; dQ/dq; a floating base's IDM and
    # DDM derivatives in Pinocchio's free-flyer convention
    "idm_derivatives": Model(_derivatives("idm"), "dtau/dq and dtau/dqd of the IDM",
                             dynamic=True, gyro=True, optional=True, open_only=True,
                             uncoupled_only=True),
    "ddm_derivatives": Model(_derivatives("ddm"), "the DDM with dqdd/dq, dqdd/dqd and "
                             "A^-1", dynamic=True, gyro=True, optional=True, open_only=True,
                             uncoupled_only=True),
    "gravity_derivatives": Model(_derivatives("gravity"), "dQ/dq", dynamic=True,
                                 optional=True, open_only=True, uncoupled_only=True),
    "idm_floating_derivatives": Model(_derivatives("idm_floating"), "derivatives of "
                                      "idm_floating (free-flyer convention)", dynamic=True,
                                      gyro=True, optional=True, only="floating"),
    "ddm_floating_derivatives": Model(_derivatives("ddm_floating"), "ddm_floating and its "
                                      "derivatives (free-flyer convention)", dynamic=True,
                                      gyro=True, optional=True, only="floating"),
    "derivatives": Model(None, "every derivative model that applies", kind="group",
                         requires=("idm_derivatives", "ddm_derivatives", "gravity_derivatives",
                                   "idm_floating_derivatives", "ddm_floating_derivatives"),
                         optional=True),
    "kinematics": Model(lambda d: [fused.kinematics_alternatives(d.robot)],
                        "T, J and J'qd of one state in one call, sharing intermediates",
                        optional=True),
}


def _in_independent_joints(build):
    """``build`` whose every program, for a robot with mimic joints, is reduced to the
    independent joints (``coupled.reduce``: the tree's program with the mimic variables
    assigned first and its joint-space outputs projected by G)."""
    def run(d: RobotData):
        out = build(d)
        if not d.robot.coupled:
            return out
        return [[coupled.reduce(d.robot, p) for p in alternatives] for alternatives in out]

    return run


MODELS = {k: (Model(**{**m.__dict__, "build": _in_independent_joints(m.build)})
              if m.kind == "programs" else m) for k, m in MODELS.items()}


def massless_joints(robot) -> list[int]:
    """Joints whose whole subtree carries no body and no rotor (every inertial parameter
    given as 0: a parallel robot's zero-length links of universal and spherical joints at
    the end of a leg): the tree's inertia matrix has a zero row for each, so it has no
    direct dynamic model."""
    import sympy as sp

    def empty(f):
        return all(sp.sympify(v) == 0 for k, v in f.inertia.items() if k not in ("FS", "FV"))

    carries = {f.j: not empty(f) for f in robot.frames}
    for f in reversed(robot.frames):
        if carries[f.j] and f.ant:
            carries[f.ant] = True
    return [f.j for f in robot.joints if not carries[f.j]]


def applicable(robot, keys) -> tuple[str, ...]:
    """``keys`` without the models a closed structure's equivalent tree, or a robot with
    mimic joints, has no use for, and without the tree's direct dynamics when a joint
    carries no mass (``massless_joints``: its inertia matrix is singular; the closed
    structure's is not: ``ddm_closed``)."""
    singular = "ddm" in keys and bool(massless_joints(robot))
    return tuple(k for k in keys if not (robot.closed and MODELS[k].open_only)
                 and not (robot.coupled and MODELS[k].uncoupled_only)
                 and not (singular and k == "ddm"))


OPTIONAL = tuple(k for k, m in MODELS.items() if m.optional)
REQUIRES = {k: m.requires for k, m in MODELS.items() if m.requires}
DEFAULT_MODELS = tuple(k for k, m in MODELS.items() if not m.optional)
