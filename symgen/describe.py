"""Human-readable text for robot tables (``symgen show``, header comments)."""

from __future__ import annotations

from .robot import Robot


def parameter_table(robot: Robot) -> str:
    """The geometric parameters as a text table like the course's table 1."""
    cols = ("j", "ant", "sigma", "mu", "gamma", "b", "alpha", "d", "theta", "r")
    rows = []
    for f in robot.frames:
        rows.append([str(f.j), str(f.ant), str(f.sigma), str(f.mu),
                     *(str(getattr(f, k)) for k in ("gamma", "b", "alpha", "d", "theta", "r"))])
    # drop the tree/actuation columns when they carry only their defaults
    keep = [True] * len(cols)
    if all(f.ant == f.j - 1 for f in robot.frames):
        keep[1] = False
    if all(f.mu == (1 if f.is_joint else 0) for f in robot.frames):
        keep[3] = False
    for k in (4, 5):
        if all(r[k] == "0" for r in rows):
            keep[k] = False
    header = [c for c, k in zip(cols, keep) if k]
    rows = [[v for v, k in zip(r, keep) if k] for r in rows]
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
    out.append("")
    out.append(parameter_table(robot))
    if robot.constants:
        out.append("")
        out.append("constants: " + ", ".join(f"{k} = {v!r}" for k, v in
                                             sorted(robot.constants.items())))
    if robot.parameters:
        out.append("symbolic parameters: " + ", ".join(s.name for s in robot.parameters))
    out.append("gravity (frame 0): [" + ", ".join(str(g) for g in robot.gravity) + "]")
    for key in ("Z", "E"):
        m = getattr(robot, key)
        if m is not None:
            out.append(f"{key} = {m.tolist()}")
    return "\n".join(out)
