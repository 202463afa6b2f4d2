"""Human-readable text for robot tables (``symgen show``, header comments)."""

from __future__ import annotations

from ..multibody.robot import Robot
from ..symbolic.readable import text


def parameter_rows(robot: Robot, headers=None) -> tuple[list[str], list[list[str]]]:
    """The geometric parameters like the course's table 1: column names and rows, without
    the tree/actuation and gamma/b columns when they carry only their defaults."""
    cols = headers or ("j", "ant", "sigma", "mu", "gamma", "b", "alpha", "d", "theta", "r")
    rows = []
    # a closed structure's cut frames come last, with the frame each closes on
    frames = [(f, "") for f in robot.frames] + [(c.frame, str(c.closes)) for c in robot.cuts]
    for f, closes in frames:
        rows.append([str(f.j), str(f.ant), str(f.sigma), str(f.mu),
                     *(text(getattr(f, k)) for k in ("gamma", "b", "alpha", "d", "theta", "r"))]
                    + ([closes] if robot.cuts else [])
                    + ([_mimic_text(robot, f)] if robot.coupled else []))
    if robot.cuts:
        cols = (*cols, "closes")
    if robot.coupled:
        cols = (*cols, "mimic")
    keep = [True] * len(cols)
    if all(f.ant == f.j - 1 for f in robot.frames):
        keep[1] = False
    if all(f.mu == (1 if f.is_joint else 0) for f in robot.frames):
        keep[3] = False
    for k in (4, 5):
        if all(r[k] == "0" for r in rows):
            keep[k] = False
    header = [c for c, k in zip(cols, keep) if k]
    return header, [[v for v, k in zip(r, keep) if k] for r in rows]


def _mimic_text(robot: Robot, f) -> str:
    """``q3 = -q1 + 0.02`` for a mimic joint (its coupling), empty otherwise."""
    if f.mimic is None:
        return ""
    m = f.mimic
    return f"q{f.j} = {text(m.multiplier * robot.frame(m.joint).q + m.offset)}"


def parameter_table(robot: Robot) -> str:
    """The geometric parameters as a text table like the course's table 1."""
    return _aligned(*parameter_rows(robot))


def _aligned(header, rows) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip()]
    lines.append("  ".join("-" * w for w in widths))
    for r in rows:
        lines.append("  ".join(v.ljust(w) for v, w in zip(r, widths)).rstrip())
    return "\n".join(lines)


def summary(robot: Robot) -> str:
    out = [f"{robot.name}: {robot.title}" if robot.title else robot.name]
    if robot.source:
        out.append(f"source: {robot.source}")
    kinds = "".join("RP-"[f.sigma] for f in robot.frames)
    out.append(f"{robot.dof} joints ({kinds}), {robot.n_frames} frames")
    if robot.coupled:
        out.append(f"coupled: {robot.dof - robot.nq} mimic joints follow the "
                   f"{robot.nq} independent ones ("
                   + ", ".join(f"q{f.j}" for f in robot.independent)
                   + "), the models' inputs")
    if robot.cuts:
        act = ", ".join(f"q{f.j}" for f in robot.actuated)
        out.append(f"closed: {len(robot.cuts)} loop{'s' if len(robot.cuts) > 1 else ''} "
                   f"(cut frames {', '.join(str(c.frame.j) for c in robot.cuts)}), "
                   f"{len(robot.actuated)} actuated joints ({act})")
    if robot.parallel:
        coords = robot.parallel["coordinates"]
        names = ", ".join(("theta" if robot.frame(j).sigma == 0 else "r") + str(j)
                          for j in coords)
        out.append(f"parallel: platform frame {robot.parallel['platform']}, coordinates "
                   f"x = ({names}) of the virtual joints {', '.join(map(str, coords))}")
    out.append("")
    out.append(parameter_table(robot))
    if robot.constants:
        out.append("")
        out.append("constants: " + ", ".join(f"{k} = {v!r}" for k, v in
                                             sorted(robot.constants.items())))
    if robot.parameters:
        out.append("symbolic parameters: " + ", ".join(s.name for s in robot.parameters))
    if robot.floating:
        out.append("base: floating (frame 0 is the base link's frame and moves); gravity in "
                   "the world: [" + ", ".join(text(g) for g in robot.gravity) + "]")
        out.append("base link (about O_0, in frame 0): " + ", ".join(
            f"{k} = {text(v)}" for k, v in robot.base_inertia.items()))
    else:
        out.append("gravity (frame 0): [" + ", ".join(text(g) for g in robot.gravity) + "]")
    for key in ("Z", "E"):
        m = getattr(robot, key)
        if m is not None:
            out.append(f"{key} = [" + ", ".join(
                "[" + ", ".join(text(v) for v in row) + "]" for row in m.tolist()) + "]")
    def opt(v):
        return text(v) if v is not None else "-"

    limited = [f for f in robot.joints if f.limits or f.kv or f.ka]
    if limited:
        out += ["", "joint limits (rad or m), maximum velocity kv and acceleration ka:"]
        out.append(_aligned(("j", "lower", "upper", "kv", "ka"), [
            [str(f.j), *(map(opt, f.limits) if f.limits else ("-", "-")), opt(f.kv),
             opt(f.ka)] for f in limited]))
    if any(e.is_number for f in robot.frames for e in f.inertia.values()):
        keys = list(robot.frames[0].inertia)
        out += ["", "inertial parameters (about O_j, in frame j; a name where symbolic):"]
        out.append(_aligned(("j", *keys), [[str(f.j), *(text(f.inertia[k]) for k in keys)]
                                           for f in robot.frames]))
    return "\n".join(out)


def igm_report(robot, built, seconds: bool = True) -> str:
    """The inverse geometric model as the course writes eq. [18]: per joint, the equation
    type, the equations it comes from and the solution; then the named elements used.
    ``seconds``: say how long the solution took (the console does; a report file, which
    must be the same for the same table, does not)."""
    import sympy as sp

    lines = [f"Inverse geometric model of {robot.title or robot.name} "
             f"(Paul's method, course section 1.2.3)"]
    if built.program is None:
        lines += [f"No closed form: {built.stalled}.",
                  "The generated igm is iterative (Levenberg-Marquardt on the generated "
                  "Jacobian, from q_current)."]
        return "\n".join(lines) + "\n"
    sol = built.program.solution
    if sol.on_T:
        pose = ("T itself (the task's elements of Z 0Tn E; Z and E are fixed links of the "
                "chain)")
    else:
        pose = (f"the pose of frame {robot.frames[-1].j} "
                + ("(T with Z and E removed)" if robot.Z is not None or robot.E is not None
                   else "(T)"))
    lines.append(f"U0 = {pose}; {sol.n_solutions} branches"
                 + (f"; solved in {built.seconds:.2f} s." if seconds else "."))
    if sol.fixed:
        lines.append("Fixed (inputs, from q_current): "
                     + ", ".join(f"q{j.label}" for j in sol.fixed))
    if sol.task:
        lines.append("Task elements used: " + ", ".join(sol.task))
    lhs = dict(sol.lhs)
    used: list[sp.Symbol] = []

    def need(e):
        for s in sorted(e.free_symbols, key=lambda s: s.name):
            if s in lhs and s not in used:
                need(lhs[s])
                used.append(s)

    for st in sol.steps:
        s = st.solution
        lines.append("")
        lines.append(f"q{st.joint.label}: {s.kind} ({s.branches} "
                     f"solution{'s' if s.branches > 1 else ''}), from {st.source}")
        lines += [f"    {t}" for t in s.text]
        for _, e in s.pre:
            need(e)
        for e in (s.y, s.x, s.value):
            if e is not None:
                need(e)
    if used:
        lines += ["", "with the elements of jT0 U0 (eq. [17]):"]
        lines += [f"    {s} = {text(lhs[s])}" for s in sorted(used, key=_natural)]
    return "\n".join(lines) + "\n"


def _natural(s):
    import re

    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s.name)]
