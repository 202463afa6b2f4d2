"""``symgen report``: the robot's models as a person reads them, like the course.

The report is a list of sections made of plain blocks (text, tables, equations, preformatted
text); :mod:`symgen.review.report_math` turns each equation into LaTeX or MathML, and the templates
in ``templates/report`` place them in Markdown, LaTeX or a self-contained HTML page (MathML:
the browser renders the formulas, nothing is fetched at view time).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

from ..multibody.robot import Robot, index_label
from ..multibody.transforms import ELEMENT_NAMES


@dataclass
class Block:
    kind: str  # text, table, equations, pre
    text: str = ""
    header: list[str] = field(default_factory=list)
    rows: list[list[str]] = field(default_factory=list)
    equations: list[tuple[str, sp.Expr]] = field(default_factory=list)


@dataclass
class Section:
    title: str
    blocks: list[Block]


def _program(built, name):
    return next((b for b in built if b.program.name == name), None)


def course_names(e: sp.Expr) -> sp.Expr:
    """sin(q2 + q3) -> S23, cos(q1) -> C1: the course's compact notation."""
    def named(f):
        terms = sp.Add.make_args(f.args[0])
        if all(t.is_Symbol and re.fullmatch(r"q\d+", t.name) for t in terms):
            labels = sorted(int(t.name[1:]) for t in terms)
            return sp.Symbol(("S" if isinstance(f, sp.sin) else "C")
                             + index_label(*labels), real=True)
        return f

    return e.replace(lambda x: isinstance(x, (sp.sin, sp.cos)), named)


def _outputs(prog, contract: bool = False) -> list[sp.Expr]:
    """Outputs with every intermediate substituted but nothing expanded: the nested
    (factored) forms of the recursive computation, as the course prints them. ``contract``
    also tries to contract sums of angles (C23 C3 + S23 S3 = C2) in short elements."""
    out = []
    for e in (e for o in prog.expand_outputs() for e in o):
        if contract and 0 < sp.count_ops(e) <= 40:
            shorter = sp.trigsimp(sp.expand(e))
            if sp.count_ops(shorter) < sp.count_ops(e):
                e = shorter
        out.append(course_names(e))
    return out


def geometry_section(robot: Robot) -> Section:
    from ..description.describe import parameter_rows

    header, rows = parameter_rows(robot, ("j", "ant", "σ", "μ", "γ", "b", "α", "d", "θ", "r"))
    blocks = [Block("table", header=header, rows=rows)]
    if robot.constants:
        blocks.append(Block("text", text="Constants: " + ", ".join(
            f"{k} = {v:g}" for k, v in sorted(robot.constants.items())) + "."))
    return Section("Geometric parameters (Khalil-Kleinfinger)", blocks)


def dgm_section(robot: Robot, built) -> Section | None:
    b = _program(built, "dgm")
    if b is None:
        return None
    outs = _outputs(b.program)
    names = [n for row in ELEMENT_NAMES for n in row]
    eqs = [(n, outs[4 * (k // 4) + k % 4]) for k, n in enumerate(names)]
    return Section("Direct geometric model", [
        Block("text", text=b.program.doc + " Elements of T, with Sj = sin(θj), "
              "Cjk = cos(θj + θk):"),
        Block("equations", equations=eqs)])


def jacobian_section(robot: Robot, built) -> Section | None:
    cands = [b for b in built if b.program.name.startswith("jacobian")
             and not b.program.name.startswith("jacobian_frame")
             and b.program.name != "jacobian_tool"]
    if not cands:
        return None
    best = min(cands, key=lambda b: (b.ops.total, b.program.name))
    out = best.program.outputs[0]
    J = sp.Matrix(out.shape[0], out.shape[1], _outputs(best.program, contract=True))
    n = robot.frames[-1].j
    proj = best.program.name.split("_")[1] if "_" in best.program.name else "0"
    blocks = [Block("text", text=f"The simplest Jacobian, {proj}J{n} (rows [v; ω] of O{n} "
                    f"in frame {proj}), {best.ops}:"),
              Block("equations", equations=[(f"{proj}J{n}", J)])]
    try:
        blocks += singular_blocks(robot)
    except Exception as exc:  # a robot without a square projection: say so, keep going
        blocks.append(Block("text", text=f"No determinant: {exc}"))
    return Section("Jacobian and singular configurations", blocks)


def singular_blocks(robot: Robot) -> list[Block]:
    """What :func:`symgen.review.singularities.analyse` computed, said plainly: det of a
    square J, or the maximal minors of another; the singular sets, each checked
    numerically; the candidates that are not singular, and why."""
    from .singularities import analyse, names_text
    from .singularities import report as singular_text

    s = analyse(robot)
    if s.unfactored:
        return [Block("text", text=singular_text(robot).split(": ", 1)[1])]
    checked = (f"each checked numerically: the rank of J drops at {s.points} configurations "
               "found on it")
    where = [Block("text", text=f"Where {names_text(s)}.")] if s.names else []
    if s.square:
        blocks = [Block("equations", equations=[(s.matrix, s.determinant)]), *where]
        if s.sets:
            blocks += [Block("text", text=f"Singular when one of these vanishes ({checked}):"),
                       Block("equations", equations=[("0", c) for c in s.conditions])]
        else:
            blocks.append(Block("text", text="The determinant has no real zero: never "
                                "singular."))
    else:
        blocks = [Block("text", text=f"J is not square: the {len(s.minors)} {s.matrix}:"),
                  Block("equations", equations=[(f"M{k}", m)
                                                for k, m in enumerate(s.minors, 1)]), *where]
        if s.sets:
            blocks += [Block("text", text="Singular when every minor vanishes, that is on "
                             "these sets, where all the equations of a line hold (the common "
                             f"zeros of one factor of each minor; {checked}):"),
                       Block("equations", equations=[("0", eqs) for eqs in s.sets])]
        else:
            blocks.append(Block("text", text="Singular when every minor vanishes: never (J "
                                f"keeps full rank {min(len(s.rows), robot.dof)})."))
    if s.rejected:
        blocks.append(Block("text", text="Not singular: " + "; ".join(
            (" and ".join(f"{e} = 0" for e in eqs) + ": " if eqs else "") + why
            for eqs, why in s.rejected) + "."))
    return blocks


def igm_section(robot: Robot, built) -> Section | None:
    igm = getattr(built, "igm", None)
    if igm is None:
        return None
    from ..description.describe import igm_report

    return Section("Inverse geometric model",
                   [Block("pre", text=igm_report(robot, igm, seconds=False))])


def base_section(robot: Robot, built) -> Section | None:
    if _program(built, "idm") is None:
        return None
    from ..models.robot_data import RobotData

    base = (getattr(built, "data", None) or RobotData(robot)).base
    eqs = [(n, v) for n, v in zip(base.names, base.values) if v != sp.Symbol(n, real=True)]
    c = base.counts()
    blocks = [Block("text", text=f"{len(base.names)} base parameters ({c['inertial']} "
                    f"inertial, {c['IA']} rotor inertias, {c['friction']} friction): "
                    + ", ".join(base.names) + ".")]
    if eqs:
        blocks += [Block("text", text="Grouping relations:"), Block("equations", equations=eqs)]
    return Section("Base inertial parameters", blocks)


def idm_section(robot: Robot, built) -> Section | None:
    b = _program(built, "idm")
    if b is None:
        return None
    p = b.program
    eqs = [(s.name, e) for s, e in p.assignments]
    eqs += [(f"{o.name}{k + 1}", e) for o in p.outputs for k, e in enumerate(o.exprs)]
    return Section("Inverse dynamic model (Newton-Euler, base parameters)", [
        Block("text", text=f"{p.doc} The sequence of intermediate equations, {b.ops}:"),
        Block("equations", equations=eqs)])


def ops_section(built) -> Section:
    rows = [[b.program.name, str(b.ops.mul), str(b.ops.add), str(b.ops.div), str(b.ops.fn)]
            for b in built]
    igm = getattr(built, "igm", None)
    if igm is not None and igm.program is not None:
        from ..symbolic.opcount import count_assignments

        o = count_assignments(list(igm.program.assignments()))
        rows.append(["igm", str(o.mul), str(o.add), str(o.div), str(o.fn)])
    return Section("Operation counts", [Block("table", header=["function", "mul", "add",
                                                               "div", "fn"], rows=rows)])


def build_report(robot: Robot, built) -> list[Section]:
    sections = [geometry_section(robot), dgm_section(robot, built),
                jacobian_section(robot, built), igm_section(robot, built),
                base_section(robot, built), idm_section(robot, built), ops_section(built)]
    return [s for s in sections if s is not None]


FORMATS = {"md": "report.md.j2", "tex": "report.tex.j2", "html": "report.html.j2"}


def render(robot: Robot, sections: list[Section], fmt: str) -> str:
    from ..backends import environment
    from ..version import __version__
    from . import report_math as mp

    eq = mp.latex_equation if fmt in ("md", "tex") else mp.mathml_equation
    esc = {"html": mp.html_escape, "tex": mp.tex_escape}.get(fmt, str)
    pre = mp.html_escape if fmt == "html" else str  # LaTeX's verbatim takes text as is

    def block(b: Block) -> dict:
        return dict(kind=b.kind, text=(pre if b.kind == "pre" else esc)(b.text),
                    header=[esc(h) for h in b.header],
                    rows=[[esc(v) for v in r] for r in b.rows],
                    equations=[eq(lhs, e) for lhs, e in b.equations])

    printed = [dict(title=esc(s.title), blocks=[block(b) for b in s.blocks]) for s in sections]
    return environment(Path(__file__).parent).get_template(FORMATS[fmt]).render(
        title=esc(robot.title or robot.name), name=esc(robot.name),
        source=esc(robot.source), sections=printed, version=__version__)
