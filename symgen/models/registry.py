"""Which models exist and how to build them, in the order they appear in generated files."""

from __future__ import annotations

from collections.abc import Callable

from ..program import Program
from ..robot import Robot
from . import dynamics, floating, geometry, inverse_kinematics, kinematics

CHRISTOFFEL_UP_TO = 8

# Each model gives a list of functions; each function is a list of alternative formulations
# of the same result, of which codegen keeps the one with the fewest operations.
MODELS: dict[str, Callable[[Robot], list[list[Program]]]] = {
    # a tree's other leaves get dgm_frame_<k> (and jacobian_frame_<k>) too
    "dgm": lambda r: [[geometry.dgm(r, "backward", k), geometry.dgm(r, "forward", k)]
                      for k in [None, *geometry.other_leaves(r)]],
    "transforms": lambda r: [[geometry.transforms(r)]],
    "jacobian": lambda r: [kinematics.jacobian_alternatives(r)]
    + ([[kinematics.tool_jacobian(r)]] if r.E is not None else [])
    + kinematics.extra_jacobians(r),
    "velocity": lambda r: [kinematics.velocity_alternatives(r)],
    "jdot_qdot": lambda r: [[kinematics.jdot_qdot(r)]],
    "acceleration": lambda r: [[kinematics.acceleration(r)]],
    "ijacobian": inverse_kinematics.ijacobian_models,
    # numeric solver written by the templates around the generated Jacobian
    "ikm": lambda r: [],
    "idm": lambda r: [[dynamics.idm(r, gyro=dynamics.best_gyro(r))],
                      [dynamics.idm(r, True, dynamics.best_gyro(r))],
                      [dynamics.idm_wrench(r, dynamics.best_gyro(r))]]
    + [[dynamics.idm_wrench(r, dynamics.best_gyro(r), k)] for k in geometry.other_leaves(r)]
    + ([[p]] if (p := dynamics.base_parameters_program(r)) is not None else []),
    "inertia": lambda r: [dynamics.inertia_alternatives(r)],
    "gravity": lambda r: [[dynamics.gravity(r)]],
    # the Christoffel form is the cheaper code up to 8 joints; past that, building it from
    # A(q)'s n^3 derivatives dominates the generation time (280 s at n = 24), and half the
    # derivative of the Newton-Euler velocity torques gives the same matrix in O(n^2)
    "coriolis": lambda r: [[dynamics.coriolis(r)] if r.dof <= CHRISTOFFEL_UP_TO else
                           [dynamics.coriolis_from_newton_euler(r, dynamics.best_gyro(r))]],
    "h": lambda r: [[dynamics.h_vector(r, dynamics.best_gyro(r))]],
    "ddm": lambda r: [[dynamics.ddm(r, dynamics.best_gyro(r))]],
    "regressor": lambda r: [[dynamics.regressor(r)]],
    # a floating base (table: base: floating): F0 and tau, the (6+n)^2 inertia matrix, the
    # base and joint accelerations, the centre of mass and its Jacobian; nothing otherwise
    "floating": lambda r: [[floating.idm_floating(r, dynamics.best_gyro(r))],
                           [floating.inertia_floating(r)],
                           [floating.ddm_floating(r, dynamics.best_gyro(r))],
                           [floating.com_floating(r)],
                           [floating.momentum_floating(r)]] if r.floating else [],
    # inverse geometric model by Paul's method, built by codegen (not a Program: branches)
    "igm": lambda r: [],
    # computed-torque controller step, written by the templates around the generated IDM
    "ctc": lambda r: [],
    # optional: tau, A and Q of one state in one call, sharing intermediates
    "dynamics": lambda r: [[dynamics.fused_dynamics(r, dynamics.best_gyro(r), m)
                            for m in ("composite", "columns")]],
}

# generated when asked for (--models or the table), not by default
OPTIONAL = ("dynamics",)

# models that need others to be generated too
REQUIRES = {"ikm": ("jacobian",), "ctc": ("idm",),
            # the iterative fallback of the IGM runs on transforms, the Jacobian and ikm's solver
            "igm": ("transforms", "ikm")}

DEFAULT_MODELS = tuple(m for m in MODELS if m not in OPTIONAL)
