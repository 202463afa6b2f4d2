"""Programs -> optimized programs -> printed functions -> files, through jinja2 templates."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

from .. import backends
from ..backends.function import Arg
from ..description.describe import parameter_table
from ..models.inverse_geometry import BuiltIgm, build_igm  # noqa: F401 (part of the API)
from ..models.registry import DEFAULT_MODELS, MODELS, REQUIRES, applicable
from ..models.robot_data import RobotData
from ..multibody.robot import Robot
from ..symbolic import passes
from ..symbolic.opcount import OpCount, count_program
from ..symbolic.program import Packed, Program
from ..version import __version__
from . import scheduler

LANGUAGES = backends.DEFAULT


@dataclass
class BuiltModel:
    program: Program  # optimized
    ops: OpCount
    seconds: float


def resolve(models) -> tuple[str, ...]:
    """The requested models plus what they need (transitively), in registry order."""
    wanted = set(models)
    while True:
        more = set().union(*(set(REQUIRES.get(m, ())) for m in wanted)) - wanted
        if not more:
            break
        wanted |= more
    return tuple(m for m in MODELS if m in wanted)


class BuiltSet(list):
    """The built programs, in registry order, the inverse geometric model, and the per-robot
    results they were built with."""

    igm: BuiltIgm | None = None
    data: RobotData | None = None

    def __init__(self, *args):
        super().__init__(*args)
        # (language, program name) -> printed function, when the build printed them
        self.printed: dict = {}
        self.printed_scalar: str | None = None


DYNAMIC = tuple(k for k, m in MODELS.items() if m.dynamic)
NEEDS_GYRO = tuple(k for k, m in MODELS.items() if m.gyro)


def _build_one(data: RobotData, key: str):
    """One registry entry: the IGM, nothing for a solver, or its programs, each the cheapest
    of its alternatives once optimized."""
    model = MODELS[key]
    if model.kind == "igm":
        return model.build(data)
    if model.kind in ("solver", "group"):
        return []
    t0 = time.perf_counter()
    out = []
    for alternatives in model.build(data):
        _, opt, ops = passes.cheapest(alternatives)
        out.append(BuiltModel(opt, ops, time.perf_counter() - t0))
    return out


def _task(data: RobotData, key: str, printing):
    """One task of a parallel build, in a worker process: the base parameters, the
    gyroscopic form (with its optimized IDM), or a registry entry's programs, each printed
    there in every language of ``printing`` = (languages, scalar) when given, so that the
    printing of one model overlaps the building of the next."""
    t0 = time.perf_counter()
    if key == "base":
        return data.base, time.perf_counter() - t0, {}
    if key == "templates":
        return backends.compile_templates(printing[0]), time.perf_counter() - t0, {}
    if key == "gyro":
        # the parent hands the IDM on to the idm task only: packed
        return (data.gyro, Packed(data.idm)), time.perf_counter() - t0, {}
    value = _build_one(data, key)
    seconds = time.perf_counter() - t0
    printed = {}
    if printing is not None and MODELS[key].kind == "programs":
        languages, scalar = printing
        for lang in (lang for lang in backends.NAMES if lang in languages):
            backend = backends.get(lang)
            if backend.print_program:
                for b in value:
                    printed[(lang, b.program.name)] = backend.print_program(
                        b.program, data.robot, scalar)
        # printed here in every language: the parent needs the signatures only
        value = [dataclasses.replace(b, program=b.program.signature()) for b in value]
    return value, seconds, printed


def _graph(robot: Robot, keys) -> dict[str, tuple[str, ...]]:
    """The tasks of a parallel build and what each waits for: the dynamic models wait for
    the base parameters, the Newton-Euler based ones for the gyroscopic form too. Entries
    that build nothing for this robot are left to the parent."""
    keys = [k for k in keys if MODELS[k].builds_for(robot)]
    graph: dict[str, tuple[str, ...]] = {}
    if any(k in DYNAMIC for k in keys):
        graph["base"] = ()
        if any(k in NEEDS_GYRO for k in keys):
            graph["gyro"] = ("base",)
    for k in keys:
        graph[k] = (("base", "gyro") if k in NEEDS_GYRO else ("base",)
                    if k in DYNAMIC else ())
    return graph


def build_models(robot: Robot, models=DEFAULT_MODELS, progress=None,
                 jobs: int = 1, printing=None) -> BuiltSet:
    """The requested models (and what they need), in registry order. The per-robot results
    every dynamic model uses (``RobotData``: base parameters, the form of the gyroscopic
    term) are computed once and passed to every builder. ``jobs`` > 1 builds in that many
    processes (``symgen.codegen.scheduler``): those results are tasks of their own, the models that
    do not need them start at once, and with ``printing`` = (languages, scalar) each
    worker prints the programs it built (``built.printed``, for ``render``) and sends back
    their signatures only (``Program.signature``). The programs are the same either way."""
    keys = applicable(robot, resolve(models))
    built = BuiltSet()
    data = RobotData(robot, evaluate=python_functions)
    built.data = data
    results: dict[str, tuple] = {}
    if jobs > 1 and len(keys) > 1:
        def args(key):
            # a task gets what it uses only (at n = 24 the base parameters take 0.2 s to
            # unpickle, the chosen IDM 0.2 s more)
            if key == "idm":
                return data, key, printing
            if key in DYNAMIC or key == "gyro":
                return dataclasses.replace(data, _idm=None), key, printing
            return dataclasses.replace(data, _base=None, _gyro=None, _idm=None), key, printing

        def on_result(key, result):
            value, seconds, printed = result
            if key == "base":
                data._base = value
            elif key == "gyro":
                data._gyro, data._idm = value
            elif key == "templates":
                backends.TEMPLATE_CODE.code.update(value)
            else:
                results[key] = (value, seconds)
                built.printed.update(printed)
                if progress:
                    progress(key, seconds)

        graph = _graph(robot, keys)
        if printing is not None:
            graph["templates"] = ()  # compiled in a worker, for the render
        scheduler.run(graph, _expected_cost(robot), args, _task, jobs, on_result)
        if printing is not None:
            built.printed_scalar = printing[1]
    for key in keys:
        if key in results:
            value, seconds = results[key]
        else:
            t0 = time.perf_counter()
            value = _build_one(data, key)
            seconds = time.perf_counter() - t0
            if progress:
                progress(key, seconds)
        if MODELS[key].kind == "igm":
            from ..models.geometry import other_leaves
            from ..models.inverse_geometry import pose_program

            built.igm = value
            if value.program is None:
                built.append(BuiltModel(pose_program(robot), OpCount(), 0.0))
            for k in other_leaves(robot):  # each other leaf: an iterative IGM of its own
                built.append(BuiltModel(pose_program(robot, k), OpCount(), 0.0))
        else:
            built.extend(value)
    return built


# relative build times (with printing) of the models, measured on a 6-joint arm (the RX-90)
# and on the 24-joint synthetic chain of bench/scaling.py, to start the longest chains of
# work first; a robot of more than 12 joints takes the second
_COST_SMALL = {"base": 2, "gyro": 4, "idm": 6.5, "inertia": 2.5, "coriolis": 9, "regressor": 6,
               "ddm": 4, "h": 1.5, "jacobian": 5, "velocity": 4, "ijacobian": 5, "igm": 11,
               "dgm": 0.6, "transforms": 0.4, "jdot_qdot": 1, "acceleration": 1,
               "gravity": 1, "templates": 4, "idm_derivatives": 60, "ddm_derivatives": 100,
               "gravity_derivatives": 8, "idm_floating_derivatives": 60,
               "ddm_floating_derivatives": 120}
_COST_LARGE = {"base": 7, "gyro": 4, "idm": 6, "inertia": 11, "coriolis": 26,
               "regressor": 16, "ddm": 8, "h": 2, "jacobian": 17, "velocity": 16,
               "dgm": 1, "transforms": 0.5, "jdot_qdot": 1.2, "acceleration": 1.3,
               "gravity": 0.5, "templates": 0.2, "idm_derivatives": 60,
               "ddm_derivatives": 100, "gravity_derivatives": 8,
               "idm_floating_derivatives": 60, "ddm_floating_derivatives": 120}


def _expected_cost(robot: Robot) -> dict[str, float]:
    return _COST_LARGE if robot.dof > 12 else _COST_SMALL


def cost_summary(robot: Robot, built: BuiltSet, languages=LANGUAGES,
                 models=DEFAULT_MODELS) -> list[tuple[str, str]]:
    """Every generated function and its cost, for the build's summary: the straight-line
    programs' op counts, then the IGM, the IKM and the computed-torque step."""
    from ..symbolic.opcount import count_assignments

    out = [(b.program.name, str(b.ops)) for b in built]
    igm = getattr(built, "igm", None)
    if igm is not None:
        if igm.program is not None:
            ops = count_assignments(igm.program.assignments())
            out.append(("igm", f"{ops} (all {igm.program.max_solutions} solutions; "
                               "closed form)"))
        else:
            out.append(("igm", "iterative: Levenberg-Marquardt steps on transforms and "
                               "jacobian"))
        from ..models.geometry import other_leaves

        for k in other_leaves(robot):
            out.append((f"igm_frame_{k}", "iterative: Levenberg-Marquardt steps on transforms "
                                          f"and jacobian_frame_{k}"))
    names = {b.program.name for b in built}
    if "ikm" in applicable(robot, resolve(models)) and "jacobian" in names:
        n = robot.dof
        out.append(("ikm", "jacobian + LU of the 6 x 6 J, damped least squares near "
                           "singularities" if n == 6 else
                           f"jacobian + damped least squares ({n} joints, J 6 x {n}"
                           + ("; null-space term" if n > 6 else "") + ")"))
    if "ctc" in applicable(robot, models) and "idm" in names:
        n = robot.nq
        out.append(("ctc_step", f"idm + {2 * n} mul, {4 * n} add"))
    if "c" in languages:  # the C batches: every function with a state input, in a loop
        out += [(f"{b.program.name}_batch", f"{b.program.name} on count states (C)")
                for b in built if any(not i.parameter for i in b.program.inputs)]
    return out


def ikm_data(robot: Robot, built: list[BuiltModel]) -> dict | None:
    """What every backend needs to write the numeric inverse kinematic model (arguments
    named and sized; each backend declares them in its language)."""
    if not applicable(robot, ("ikm",)) or not any(b.program.name == "jacobian"
                                                   for b in built):
        return None
    n = robot.nq
    redundant = n > 6
    geom = bool(robot.parameters)
    frame = robot.frames[-1].j
    params = [Arg("q", "", "joint variables", n, False),
              Arg("xdot", "", f"[Vx Vy Vz wx wy wz] wanted for frame {frame}, in frame 0",
                  6, False)]
    if redundant:
        params.append(Arg("z", "", "joint velocity projected on the null space of J (eq. "
                          "[39]); alpha grad(phi) gives eq. [40]", n, False))
    if geom:
        params.append(Arg("geom", "", "symbolic geometric parameters",
                          len(robot.parameters), False))
    params += [Arg("qdot", "", "joint velocities", n, True),
               Arg("info", "", "[smallest singular value of J, manipulability "
                   "sqrt(det(J J^T))]", 2, True)]
    return dict(n=n, k=min(n, 6), redundant=redundant, square=(n == 6), frame=frame,
                geom=geom, params=params)


def igm_data(robot: Robot, igm: BuiltIgm | None) -> dict | None:
    """The closed-form solver (``program``, printed by each backend), or what the iterative
    one needs."""
    if igm is None:
        return None
    n = robot.nq
    geom = bool(robot.parameters)
    from ..models.geometry import other_leaves

    ctx = dict(n=n, k=min(n, 6), geom=geom, stalled=igm.stalled, frame=robot.frames[-1].j,
               frames=robot.n_frames, geom_arg=", geom" if geom else "", program=None,
               # a tree's other leaves: iterative IGMs on transforms and jacobian_frame_<k>
               leaves=[dict(frame=k) for k in other_leaves(robot)])
    if igm.program is None:
        ctx["max_solutions"] = 1
        return ctx
    prog = igm.program
    ctx.update(program=prog, max_solutions=prog.max_solutions,
               order=_branch_order(prog), steps=[
                   dict(joint=f"q{st.joint.label}", kind=st.solution.kind, source=st.source,
                        text=st.solution.text) for st in prog.solution.steps])
    return ctx


def _branch_order(prog) -> str:
    """Solution s in binary, most significant bit first, is the list of branch choices."""
    signs = [f"eps of q{b.comment.split(':')[0][1:]}" for b in prog.blocks if b.branches > 1]
    if not signs:
        return "a single solution"
    return ("solution s = " + " ".join(f"b{k}" for k in range(len(signs))) + " in binary, "
            "bit = 0 for eps = +1, 1 for eps = -1: " + ", ".join(
                f"b{k}: {name}" for k, name in enumerate(signs)))


def _base_context(robot: Robot, built: list[BuiltModel]) -> dict | None:
    """Names and grouping relations of the base parameters, for the headers."""
    if not any(i.name == "base" for b in built for i in b.program.inputs) and \
            not any(b.program.name == "regressor" for b in built):
        return None
    data = getattr(built, "data", None) or RobotData(robot)
    base = data.base
    return dict(
        names=base.names,
        inputs=base.inputs,
        relations=[f"{n} = {v}" for n, v in zip(base.names, base.values)],
        eliminated=base.eliminated,
        ties=[f"{n} = {e}" for n, e in base.ties.items()],
        counts=base.counts(),
    )


def ctc_data(robot: Robot, built: list[BuiltModel]) -> dict | None:
    """The computed-torque step (eqs. [159]-[161]) calls the generated IDM with
    w = qdd_d + Kd (qd_d - qd) + Kp (q_d - q): its arguments, named and sized."""
    idm = next((b.program for b in built if b.program.name == "idm"), None)
    if idm is None or not applicable(robot, ("ctc",)):
        return None
    n = robot.nq
    state = [Arg(nm, "", doc, n, False) for nm, doc in (
        ("q", "measured joint positions"), ("qd", "measured joint velocities"),
        ("q_des", "desired joint positions"), ("qd_des", "desired joint velocities"),
        ("qdd_des", "desired joint accelerations"), ("kp", "position gains Kp (1/s^2)"),
        ("kd", "velocity gains Kd (1/s)"))]
    params = [Arg(i.name, "", i.doc, len(i.symbols), False) for i in idm.inputs
              if i.parameter]
    out = [Arg("tau", "", "joint torques for this control period", n, True)]
    return dict(n=n, params=state + params + out, idm_params=[a.name for a in params])


def python_functions(robot: Robot, programs) -> dict:
    """The programs' generated Python module (the Python backend's own), executed here: a
    namespace holding one function per program and ``Singular`` (for the numerical base
    parameters, ``RobotData.evaluate``)."""
    built = [BuiltModel(p, count_program(p), 0.0) for p in programs]
    text = render(robot, built, ("python",), models=())[f"{robot.name}.py"]
    ns: dict = {}
    exec(compile(text, f"<symgen: generated Python of {robot.name}>", "exec"), ns)
    return ns


def render(robot: Robot, built: list[BuiltModel], languages=LANGUAGES,
           scalar: str = "double", models=DEFAULT_MODELS) -> dict[str, str]:
    """File name (relative to the robot's output folder) -> text, for every language asked
    (``symgen.backends``). The functions that a parallel build printed in its workers
    (``build_models`` with ``printing``) are placed as they are, the others printed here.
    The files are the same either way."""
    source = Path(robot.path).name if robot.path else "<string>"
    common = dict(
        version=__version__,
        robot=robot,
        source=source,
        table=parameter_table(robot),
        scalar=scalar,
        # a denominator below this is zero: about 4500 ulps of 1 in double; in float the
        # same 1e-12 would be meaningless (its ulp of 1 is 1.2e-7), so 1e-6f, 8 ulps
        singular_eps="1e-6f" if scalar == "float" else "1e-12",
        guard=robot.name.upper(),
        constants=sorted(robot.constants.items()),
        p=robot.name,
        base=_base_context(robot, built),
    )
    inp = backends.RenderInput(
        robot=robot, built=list(built), models=tuple(models), scalar=scalar, common=common,
        ikm=ikm_data(robot, built) if "ikm" in applicable(robot, resolve(models)) else None,
        ctc=ctc_data(robot, built) if "ctc" in applicable(robot, models) else None,
        igm=igm_data(robot, getattr(built, "igm", None)))
    langs = [lang for lang in backends.NAMES if lang in languages]
    inp.languages = tuple(langs)
    if getattr(built, "printed_scalar", None) == scalar:
        inp.printed.update(built.printed)  # printed by the build's workers
    files: dict[str, str] = {}
    for lang in langs:
        files.update(backends.get(lang).render(inp))
    return files
