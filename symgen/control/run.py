"""``symgen simulate``: a robot table, a motion law and a control law, integrated on the
generated models; CSV and PNG results (plots need the optional matplotlib)."""

from __future__ import annotations

import csv
import dataclasses
import importlib.util
import tempfile
from pathlib import Path

import numpy as np
import sympy as sp

from .. import motion
from ..codegen import build as codegen
from ..codegen.writer import write_files, write_folder
from ..multibody.robot import Robot
from ..numerics.numeric_robot import with_numeric_inertia
from . import laws as control

MODELS = ("idm", "inertia", "gravity", "ddm", "dgm", "jacobian")


def numeric_model(robot: Robot, seed: int, scale: float = 1.0, name: str = "",
                  values: dict[str, float] | None = None,
                  assumed: list[str] | None = None) -> control.Model:
    """Generate the robot's dynamic models with numeric parameters and import them:
    ``values`` (symbol name -> number) for symbolic lengths and inertial parameters, then
    0.5 m for the lengths still symbolic and random physically consistent inertia where the
    table leaves it symbolic; all inertia scaled by ``scale`` (model errors, eq. [165]).
    What was assumed is appended to ``assumed``, one sentence each."""
    values = dict(values or {})
    assumed = [] if assumed is None else assumed
    gravity = []
    for g in robot.gravity:
        g = sp.sympify(g)
        g = g.subs({s: values[s.name] for s in g.free_symbols if s.name in values})
        if not g.is_number:  # numeric_robot.with_numeric_inertia: -9.81 along that axis
            assumed.append(f"gravity {g} = -9.81 m/s^2" if g.is_Symbol else
                           f"gravity {g} taken as -9.81 m/s^2")
            assumed[-1] += "; give it with --values"
        gravity.append(g)
    frames = []
    for f in robot.frames:
        frames.append(dataclasses.replace(f, inertia={
            k: (sp.Float(values[str(e)]) if e.is_Symbol and str(e) in values else e)
            for k, e in f.inertia.items()}))
    r = dataclasses.replace(robot, frames=tuple(frames), gravity=tuple(gravity))
    still = sorted({str(e) for f in r.frames for k, e in f.inertia.items()
                    if e.is_Symbol and k not in ("FS", "FV")}, key=lambda t: (len(t), t))
    if any(e.is_Symbol for f in r.frames for k, e in f.inertia.items() if k in ("FS", "FV")):
        assumed.append("symbolic friction (FS, FV) set to 0")
    if still:
        assumed.append(f"{len(still)} symbolic inertial parameters got random physically "
                       f"consistent values (seed {seed}): {', '.join(still[:8])}"
                       + (", ..." if len(still) > 8 else "") + "; give them with --values")
    r = with_numeric_inertia(r, np.random.default_rng(seed))
    lengths = {s.name: values.get(s.name, 0.5) for s in robot.parameters}
    guessed = [k for k in lengths if k not in values]
    if guessed:
        assumed.append(f"symbolic lengths set to 0.5 m: {', '.join(guessed)}; give them with "
                       "--values")
    r = dataclasses.replace(r, parameters=(), constants={**r.constants, **lengths})
    if scale != 1.0:
        r = dataclasses.replace(r, frames=tuple(dataclasses.replace(
            f, inertia={k: (v * scale if k not in ("FS", "FV") else v)
                        for k, v in f.inertia.items()}) for f in r.frames))
    r = dataclasses.replace(r, name=name or f"{robot.name}_sim")
    built = codegen.build_models(r, MODELS)
    with tempfile.TemporaryDirectory(prefix="symgen-sim-") as tmp:
        folder = Path(tmp) / r.name
        write_folder(folder, codegen.render(r, built, ("python",), models=MODELS))
        spec = importlib.util.spec_from_file_location(r.name, folder / f"{r.name}.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    return control.Model(mod)


class SingularStart(ValueError):
    """The straight line starts at a singular configuration of the robot."""


def run(robot: Robot, law: str, trajectory: str, q_target, omega: float, model_error: float,
        dt: float, seed: int = 0, q_start=None, values=None, assumed=None):
    n = robot.nq  # the independent joints (the tree's with no mimic joints)
    assumed = [] if assumed is None else assumed
    plant = numeric_model(robot, seed, values=values, assumed=assumed)
    ctrl_model = plant if model_error == 0 else numeric_model(
        robot, seed, 1.0 + model_error, f"{robot.name}_ctrl", values=values)
    kv = np.array([f.kv or 1.0 for f in robot.independent])
    ka = np.array([f.ka or 2.0 for f in robot.independent])
    if trajectory != "line":
        no_kv = [f"kv{f.j}" for f in robot.independent if not f.kv]
        no_ka = [f"ka{f.j}" for f in robot.independent if not f.ka]
        if no_kv or no_ka:
            assumed.append("the table gives no " + ", ".join(no_kv + no_ka) + ": the "
                           "trajectory takes kv = 1, ka = 2 (rad/s, rad/s^2 or m/s, m/s^2) "
                           "there")
    q0 = np.zeros(n) if q_start is None else np.asarray(q_start, dtype=float)
    qf = np.asarray(q_target, dtype=float)
    if trajectory == "line":
        sv = np.linalg.svd(np.asarray(plant.jacobian(q0), dtype=float), compute_uv=False)
        if sv[-1] < 1e-3 * max(sv[0], 1e-12):
            raise SingularStart(
                f"the start q = {','.join(f'{v:g}' for v in q0)} is a singular "
                f"configuration (smallest singular value of J {sv[-1]:.1e}): the inverse "
                "kinematic model cannot follow a line from there; choose another --from")
        # the tool on a straight line between the poses at q0 and q_target; the joint
        # reference by the iterative inverse kinematic model along it (eqs. [155]-[157])
        traj = motion.line(plant.dgm(q0), plant.dgm(qf), kv=(0.5, 1.0), ka=(1.0, 2.0))
        assumed.append("the tool's line takes at most 0.5 m/s and 1 rad/s, 1 m/s^2 and "
                       "2 rad/s^2")
        times = np.arange(0.0, traj.tf + dt / 2, dt)
        ref = motion.follow_line(plant, traj, q0, times)

        def desired(t):
            k = min(int(round(t / dt)), times.size - 1)
            hold = t > traj.tf
            return (ref[0][k], 0 * ref[1][k] if hold else ref[1][k],
                    0 * ref[2][k] if hold else ref[2][k])
    else:
        traj = motion.LAWS[trajectory](q0, qf, kv, ka)

        def desired(t):
            return traj.sample(t)
    w = np.full(n, omega)
    if law == "ctc":
        Kp, Kd = control.ctc_gains(w)
        ctrl = control.ComputedTorque(ctrl_model, Kp, Kd)
    else:
        a = control.max_diagonal_inertia(ctrl_model, np.random.default_rng(seed + 1), 200)
        Kp, Kd, KI = control.pid_gains(a, w)
        ctrl = (control.PID(Kp, Kd, KI) if law == "pid"
                else control.PDGravity(ctrl_model, Kp, Kd))
    sim = control.simulate(plant, ctrl, desired, q0, np.zeros(n), traj.tf + 0.5, dt)
    return sim, traj


def output_names(name: str) -> list[str]:
    """The files :func:`write` makes for a run called ``name``: its CSV, and its PNG when
    matplotlib is installed."""
    has_plot = importlib.util.find_spec("matplotlib") is not None
    return [f"{name}.csv"] + ([f"{name}.png"] if has_plot else [])


def files(sim, name: str, title: str, notes: list[str] | None = None
          ) -> dict[str, str | bytes]:
    """The CSV (t, q, qd, q_des, tau) and, with matplotlib, the PNG of a run, by file name.
    Without matplotlib, a sentence saying so is appended to ``notes``."""
    import io

    n = sim.q.shape[1]
    with io.StringIO(newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["t"] + [f"q{j + 1}" for j in range(n)] + [f"qd{j + 1}" for j in range(n)]
                   + [f"q{j + 1}_des" for j in range(n)] + [f"tau{j + 1}" for j in range(n)])
        for k in range(sim.t.size):
            w.writerow([f"{sim.t[k]:.6g}", *(f"{v:.9g}" for v in sim.q[k]),
                        *(f"{v:.9g}" for v in sim.qd[k]), *(f"{v:.9g}" for v in sim.q_d[k]),
                        *(f"{v:.9g}" for v in sim.tau[k])])
        out: dict[str, str | bytes] = {f"{name}.csv": fh.getvalue()}
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        if notes is not None:
            notes.append("no PNG written: matplotlib is not installed (pip install "
                         "'symgen[plot]', or pip install matplotlib)")
        return out
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for j in range(n):
        ax[0].plot(sim.t, sim.q_d[:, j], "--", lw=0.8)
        ax[0].plot(sim.t, sim.q[:, j], lw=1, label=f"q{j + 1}")
        ax[1].plot(sim.t, (sim.q_d[:, j] - sim.q[:, j]) * 1e3, lw=1, label=f"e{j + 1}")
        ax[2].plot(sim.t, sim.tau[:, j], lw=1, label=f"tau{j + 1}")
    ax[0].set_ylabel("q, q_d (rad)")
    ax[1].set_ylabel("tracking error (mrad)")
    ax[2].set_ylabel("torque (N m)")
    ax[2].set_xlabel("t (s)")
    ax[0].set_title(title)
    for a in ax:
        a.grid(True, lw=0.3)
        a.legend(fontsize=7, ncol=n)
    fig.tight_layout()
    buf = io.BytesIO()
    try:
        fig.savefig(buf, dpi=90, format="png")
    finally:
        plt.close(fig)
    out[f"{name}.png"] = buf.getvalue()
    return out


def write(sim, out: Path, name: str, title: str, notes: list[str] | None = None,
          force: bool = False) -> list[Path]:
    """:func:`files` into the folder ``out``, under symgen's rule for outputs
    (:func:`symgen.codegen.writer.write_files`: a file there that symgen did not write is
    kept, :class:`~symgen.codegen.writer.OutputError`, unless ``force``)."""
    contents = files(sim, name, title, notes)
    paths = {Path(out) / n: c for n, c in contents.items()}
    write_files(paths, force=force)
    return list(paths)
