"""The ``symgen`` command line."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import click
import numpy as np

from . import backends
from .codegen import build as codegen
from .codegen.writer import (
    OutputError,
    check_files,
    check_folders,
    diff_folder,
    os_error_message,
    write_files,
    write_folders,
)
from .description import table
from .description.describe import summary
from .description.errors import TableError
from .models.registry import DEFAULT_MODELS, MODELS
from .version import __version__

EXIT_BAD_INPUT = 2


def _csv(allowed):
    def convert(ctx, param, value):
        if value is None:
            return None
        items = [v.strip() for v in value.split(",") if v.strip()]
        bad = [v for v in items if v not in allowed]
        if bad or not items:
            raise click.BadParameter(
                f"unknown {', '.join(bad) or 'empty list'}; choose from {', '.join(allowed)}")
        return tuple(items)
    return convert


def _model_list(ctx, param, value):
    """--models: names of the registry, 'default' standing for the default list."""
    items = _csv((*MODELS, "default"))(ctx, param, value)
    out: list[str] = []
    for m in items:
        for name in (DEFAULT_MODELS if m == "default" else (m,)):
            if name not in out:
                out.append(name)
    return tuple(out)


def _fail(problems) -> None:
    """Bad input: one line per problem on stderr, exit code 2."""
    for pr in problems:
        click.echo(str(pr), err=True)
    sys.exit(EXIT_BAD_INPUT)


def _load_all(paths) -> list:
    robots, problems = [], []
    for p in paths:
        try:
            robots.append(table.load(p))
        except TableError as exc:
            problems.extend(exc.problems)
    if problems:
        _fail(problems)
    for r in robots:
        for note in r.notes:
            click.echo(str(note), err=True)
    names = {}
    for r in robots:
        if r.name in names:
            click.echo(f"{r.path}:1:1: name: robot name {r.name!r} is also used by "
                       f"{names[r.name]}", err=True)
            sys.exit(EXIT_BAD_INPUT)
        names[r.name] = r.path
    return robots


class _Group(click.Group):
    """Every command: an error from the file system or a refused output folder is one line
    on stderr naming the path and the cause, exit code 2 (never a traceback)."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except OutputError as exc:
            click.echo(f"symgen: {exc}", err=True)
        except OSError as exc:
            click.echo(f"symgen: {os_error_message(exc)}", err=True)
        sys.exit(EXIT_BAD_INPUT)


@click.group(cls=_Group)
@click.version_option(__version__, prog_name="symgen")
def main():
    """Symbolic models of robots (serial chains, trees, floating bases; Khalil-Kleinfinger
    notation) as C, Python, C++ and MATLAB/Octave, and their identification from logs."""


@main.command()
@click.argument("tables", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("-o", "--output", default="generated", show_default=True,
              type=click.Path(file_okay=False), help="folder receiving one sub-folder per robot")
@click.option("--lang", "languages", default="c,python", show_default=True,
              callback=_csv(backends.NAMES),
              help="comma-separated target languages: " + ", ".join(backends.NAMES))
@click.option("--models", default="default", show_default=True,
              callback=_model_list, help="comma-separated models to generate; 'default' is "
              "the default list (" + ",".join(DEFAULT_MODELS) + "), e.g. default,derivatives")
@click.option("--float", "use_float", is_flag=True, help="use float instead of double in C")
@click.option("--check", is_flag=True,
              help="write nothing; exit 1 with a diff when the files on disk differ")
@click.option("-q", "--quiet", is_flag=True, help="print only errors and diffs")
@click.option("--force", is_flag=True,
              help="replace OUTPUT/<name>/ even when it holds files symgen did not write")
@click.option("-j", "--jobs", default=0, type=click.IntRange(0, 64),
              help="parallel processes: over the tables when there are several, over one "
                   "table's models otherwise [default: 0, one per core]")
def build(tables, output, languages, models, use_float, check, quiet, force, jobs):
    """Generate the models of each robot TABLE into OUTPUT/<name>/."""
    import os

    robots = _load_all(tables)
    if not check:  # before the work: a refused folder is said at once
        check_folders([Path(output) / robot.name for robot in robots], force)
    scalar = "float" if use_float else "double"
    jobs = jobs or os.cpu_count() or 1
    if jobs > 1 and len(robots) > 1:
        import concurrent.futures

        work = [(robot, models, languages, scalar, quiet, 1) for robot in robots]
        with concurrent.futures.ProcessPoolExecutor(min(jobs, len(robots))) as pool:
            results = list(pool.map(_build_one, work))  # in table order: output is the same
    else:
        results = [_build_one((robot, models, languages, scalar, quiet, jobs))
                   for robot in robots]

    if check:
        stale = False
        for robot, _, files, _ in results:
            d = diff_folder(Path(output) / robot.name, files)
            if d:
                stale = True
                click.echo(d, nl=False)
                click.echo(f"{Path(output) / robot.name}: out of date", err=True)
            elif not quiet:
                click.echo(f"{Path(output) / robot.name}: up to date")
        sys.exit(1 if stale else 0)

    write_folders([(Path(output) / robot.name, files) for robot, _, files, _ in results],
                  force=force)
    for robot, built, files, seconds in results:
        target = Path(output) / robot.name
        if quiet:
            continue
        click.echo(f"{robot.name}: wrote {', '.join(str(target / f) for f in sorted(files))} "
                   f"in {seconds:.2f} s")
        for name, ops in codegen.cost_summary(robot, built, languages, models):
            click.echo(f"  {robot.name}_{name:<16} {ops}")


def _build_one(item):
    """One table's models and files (a worker of build -j): (robot, built, files, s)."""
    robot, models, languages, scalar, quiet, jobs = item
    t0 = time.perf_counter()

    def progress(model, seconds):
        if not quiet:
            click.echo(f"  {robot.name}: {model} built in {seconds:.2f} s", err=True)

    if not quiet:
        left = left_out(robot, models)
        if left:
            why = "a closed structure" if robot.closed else "a robot with mimic joints"
            click.echo(f"{robot.path}: not generated for {why}: {', '.join(left)}", err=True)
    built = codegen.build_models(robot, models, progress, jobs=jobs,
                                 printing=(languages, scalar))
    files = codegen.render(robot, built, languages, scalar, models)
    return robot, built, files, time.perf_counter() - t0


def left_out(robot, models) -> list[str]:
    """The optional models asked for (directly or through a group) that ``applicable``
    leaves out for this robot: a closed structure's or a coupled robot's derivatives."""
    from .models.registry import applicable

    keys = codegen.resolve(models)
    kept = set(applicable(robot, keys))
    return [k for k in keys if k not in kept and MODELS[k].optional]


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
def singularities(table_path):
    """Print the factored Jacobian determinant of TABLE and the singular configurations."""
    from .review.singularities import report

    (robot,) = _load_all([table_path])
    click.echo(report(robot))


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.option("--law", type=click.Choice(["ctc", "pid", "pd-g"]), default="ctc",
              show_default=True)
@click.option("--trajectory", type=click.Choice(["quintic", "bang-bang", "trapezoid",
                                                 "smooth-trapezoid", "line"]),
              default="quintic", show_default=True)
@click.option("--from", "start", default=None,
              help="initial joint positions q1,q2,... [default: 0 each]")
@click.option("--to", "target", default=None,
              help="final joint positions q1,q2,... [default: 0.5 each]")
@click.option("--omega", default=20.0, show_default=True, type=click.FloatRange(0, min_open=True),
              help="closed-loop bandwidth (rad/s), positive")
@click.option("--model-error", default=0.0, show_default=True,
              type=click.FloatRange(-1, min_open=True),
              help="relative error on the controller's inertial parameters (eq. [165]), "
                   "above -1")
@click.option("--dt", default=1e-3, show_default=True,
              type=click.FloatRange(0, 0.1, min_open=True),
              help="control period (s), above 0 and at most 0.1")
@click.option("--values", "values_path", default=None, type=click.Path(dir_okay=False),
              help="YAML mapping SYMBOL: number for the table's symbolic lengths and "
                   "inertial parameters (M2: 3.0, D3: 0.45, ...)")
@click.option("-o", "--output", default="simulation", show_default=True,
              type=click.Path(file_okay=False))
@click.option("--force", is_flag=True,
              help="replace OUTPUT/<name>.csv and .png even when they are files symgen did "
                   "not write")
def simulate(table_path, law, trajectory, start, target, omega, model_error, dt,
             values_path, output, force):
    """Simulate TABLE under a control law along a trajectory; write CSV and PNG.

    What the table leaves symbolic and --values does not give is assumed (lengths 0.5 m,
    random physically consistent inertia, no friction, gravity -9.81 m/s^2 along its
    axis), as are speed and acceleration limits the table does not give; each assumption is
    said on stderr."""
    from .control import run as sim_mod

    (robot,) = _load_all([table_path])
    values = _read_values(values_path, robot) if values_path else None

    def joints(text, default, hint):
        if not text:
            return [default] * robot.nq
        try:
            vals = [float(x) for x in text.split(",")]
        except ValueError:
            vals = []
        if len(vals) != robot.nq or not np.all(np.isfinite(vals)):
            _fail([f"{hint}: expected {robot.nq} numbers q1,...,q{robot.nq} (one per "
                   f"independent joint of {robot.name}), got {text!r}"])
        return vals

    q_target = joints(target, 0.5, "--to")
    q_start = joints(start, 0.0, "--from")
    name = f"{robot.name}_{law}_{trajectory}"
    check_files([Path(output) / n for n in sim_mod.output_names(name)], force)
    assumed: list[str] = []
    try:
        sim, traj = sim_mod.run(robot, law, trajectory, q_target, omega, model_error, dt,
                                q_start=q_start, values=values, assumed=assumed)
    except sim_mod.SingularStart as exc:
        _fail([f"note: {a}" for a in assumed] + [f"--from: {exc}"])
    for a in assumed:
        click.echo(f"note: {a}", err=True)
    err = np.abs(sim.q - sim.q_d).max(axis=0)
    notes: list[str] = []
    paths = sim_mod.write(sim, Path(output), name,
                          f"{robot.name}: {law} on a {trajectory} move (tf = {traj.tf:.2f} s)",
                          notes, force=force)
    for note in notes:
        click.echo(f"note: {note}", err=True)
    click.echo(f"{name}: peak tracking error per joint (rad): "
               + " ".join(f"{e:.2e}" for e in err))
    click.echo("wrote " + ", ".join(str(p) for p in paths))


def _read_values(path: str, robot) -> dict[str, float]:
    """--values: a YAML mapping of symbol names (the table's parameters, inertial symbols
    such as M2 or XX3) to numbers; bad input is file:line:col, exit 2."""
    from .description.yamlnodes import DuplicateKeyError, YamlSyntaxError, load_located

    try:
        root = load_located(Path(path).read_text(encoding="utf-8"))
    except (YamlSyntaxError, DuplicateKeyError) as exc:
        _fail([f"{path}:{exc.line}:{exc.col}: values: {exc}"])
    import sympy as sp

    known = {s.name for s in robot.parameters} | {
        str(e) for f in robot.frames for e in f.inertia.values() if e.is_Symbol} | {
        s.name for g in robot.gravity for s in sp.sympify(g).free_symbols}
    if not root.is_map():
        _fail([f"{path}:{root.line}:{root.col}: values: expected a mapping SYMBOL: number"])
    out, bad = {}, []
    for key, node in root.value.items():
        v = node.value
        if key not in known:
            bad.append(f"{path}:{node.key_line}:{node.key_col}: {key}: not a symbolic length, "
                       f"inertial parameter or gravity component of {robot.name}")
        elif isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
            bad.append(f"{path}:{node.line}:{node.col}: {key}: expected a finite number")
        else:
            out[key] = float(v)
    if bad:
        _fail(bad)
    return out


@main.command("import-urdf")
@click.argument("urdf", type=click.Path(dir_okay=False))
@click.option("--base", help="first link of the chain (default: the root link)")
@click.option("--tip", help="last link of the chain (default: the only end below the base)")
@click.option("--tips", default=None, metavar="A,B,...",
              help="several end links: the tree they span below the base (ant, gamma, b; "
                   "a fixed frame at each tip)")
@click.option("--tree", "whole_tree", is_flag=True,
              help="every movable joint below the base, as a tree")
@click.option("--name", help="robot name (default: from the URDF)")
@click.option("--gravity", default=None, metavar="GX,GY,GZ",
              help="gravity in the URDF's root link (the world) [default: 0,0,-9.81]")
@click.option("--floating", is_flag=True,
              help="the base link floats (a free 6-DOF base): floating-base models; with "
                   "no --tip/--tips, the whole tree")
@click.option("--literal-angles", is_flag=True,
              help="keep angles the URDF rounds (1.5708) as written instead of reading "
                   "them as multiples of pi/2")
@click.option("--strict", is_flag=True,
              help="refuse link inertias outside the triangle inequality, as for a table "
                   "(default: imported with a warning, inertia_check: warn)")
@click.option("--loops", "loops_path", default=None, type=click.Path(dir_okay=False),
              help="a loop list (YAML) naming the joints that close loops: imports the "
                   "closed structure (the whole tree below the base and one cut frame per "
                   "loop)")
@click.option("--actuated", default=None, metavar="J1,J2,...",
              help="with --loops: the independent joints; the loops' other joints are "
                   "passive (default: chosen, see the note)")
@click.option("--passive", default=None, metavar="J1,J2,...",
              help="with --loops: the joints the loops determine")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="table to write, e.g. robots/panda.yaml")
@click.option("--force", is_flag=True,
              help="replace OUTPUT even when it is a file symgen did not write")
def import_urdf(urdf, base, tip, tips, whole_tree, name, gravity, floating, literal_angles,
                strict, loops_path, actuated, passive, output, force):
    """Turn the serial chain of URDF between two links into a robot table."""
    from .formats.urdf import chain as urdf_mod
    from .formats.urdf import import_chain

    g = _gravity_option(gravity)
    tip_list = [t.strip() for t in tips.split(",") if t.strip()] if tips else None
    if sum(x is not None and x is not False for x in (tip, tip_list, whole_tree or None)) > 1:
        _fail(["give one of --tip, --tips and --tree"])
    if loops_path is None and (actuated or passive):
        _fail(["--actuated and --passive choose the joints of closed loops: give --loops"])
    if loops_path is not None and (tip or tip_list or whole_tree or floating):
        _fail(["--loops imports the closed structure below the base (every movable joint): "
               "no --tip, --tips, --tree" + ("; closed loops on a floating base are not "
                                            "supported" if floating else "")])
    try:
        if loops_path is not None:
            from .formats import cuts as cuts_mod
            from .formats.urdf import loops as loops_mod

            run = loops_mod.read_all(urdf, loops_path)
            _robot, links, _joints, _cuts = run(None)
            if base is None:
                roots = [n for n in links if n not in {j.child for j in _joints.values()}]
                base = roots[0] if len(roots) == 1 else None
                if base is None:
                    _fail([f"{urdf}: several root links {roots}: choose one with --base"])
            act = _names(actuated) if actuated else run.actuated
            data, warnings = cuts_mod.import_closed(urdf, run, base, name, g, literal_angles,
                                                    strict, act, _names(passive),
                                                    run.hints, kind="urdf",
                                                    choice_at=None if actuated
                                                    else run.actuated_at)
            data["source"] = (f"symgen import-urdf {Path(urdf).name} --loops "
                              f"{Path(loops_path).name} --base {base}")
        elif whole_tree or (tip_list and len(tip_list) > 1) or floating:
            from .formats.urdf import tree as urdf_tree

            if floating and tip is not None:
                tip_list = [tip]
            data, warnings = urdf_tree.import_tree(urdf, base, tip_list, name, g,
                                                   literal_angles, floating, strict)
        else:
            data, warnings = import_chain(urdf, base, tip_list[0] if tip_list
                                                   else tip, name, g, literal_angles, strict)
        text = urdf_mod.to_yaml(data, warnings)
        table.loads(text, output)  # what we write must be a valid table
    except TableError as exc:
        _fail(exc.problems)
    for w in warnings:  # a warning at a line of the URDF starts with its path already
        click.echo(w if w.startswith(f"{urdf}:") else f"note: {w}", err=True)
    write_files({Path(output): text}, force=force)
    _report_written(output, data)


def _gravity_option(gravity):
    g = None
    if gravity is not None:
        try:
            g = [float(v) for v in gravity.split(",")]
        except ValueError:
            g = []
        if len(g) != 3 or not all(np.isfinite(g)):
            _fail([f"--gravity: expected three numbers gx,gy,gz, got {gravity!r}"])
    return g


def _names(text):
    return [t.strip() for t in text.split(",") if t.strip()] if text else None


@main.command("import-sdf")
@click.argument("sdf", type=click.Path(dir_okay=False))
@click.option("--base", help="the base link (default: the model's root link, or world when "
                             "a joint attaches the model to it)")
@click.option("--model", "model_name", default=None,
              help="the model to import when the file's world holds several")
@click.option("--name", help="robot name (default: the model's)")
@click.option("--gravity", default=None, metavar="GX,GY,GZ",
              help="gravity in the model frame [default: 0,0,-9.81]")
@click.option("--floating", is_flag=True,
              help="the base link floats (a free 6-DOF base): floating-base models; "
                   "not with closed loops")
@click.option("--actuated", default=None, metavar="J1,J2,...",
              help="the independent joints of the loops; the loops' other joints are "
                   "passive (default: chosen, see the note)")
@click.option("--passive", default=None, metavar="J1,J2,...",
              help="the joints the loops determine")
@click.option("--cut", "cut_joints", default=None, metavar="J1,J2,...",
              help="the joints that close the loops (default: for a link that several "
                   "joints move, every one but the first in the file)")
@click.option("--literal-angles", is_flag=True,
              help="keep angles the SDF rounds (1.5708) as written instead of reading "
                   "them as multiples of pi/2")
@click.option("--strict", is_flag=True,
              help="refuse link inertias outside the triangle inequality")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="table to write, e.g. robots/cassie.yaml")
@click.option("--force", is_flag=True,
              help="replace OUTPUT even when it is a file symgen did not write")
def import_sdf(sdf, base, model_name, name, gravity, floating, actuated, passive, cut_joints,
               literal_angles, strict, output, force):
    """Turn an SDF model into a robot table: its tree, and one cut frame per closed loop."""
    from .formats.sdf import importer
    from .formats.urdf import chain as urdf_mod

    g = _gravity_option(gravity)
    try:
        data, warnings = importer.import_sdf(sdf, base, name, g, literal_angles, floating,
                                             strict, _names(actuated), _names(passive),
                                             _names(cut_joints), model_name)
        text = urdf_mod.to_yaml(data, warnings).replace(
            "# Imported by symgen from a URDF", "# Imported by symgen from an SDF model")
        table.loads(text, output)  # what we write must be a valid table
    except TableError as exc:
        _fail(exc.problems)
    for w in warnings:
        click.echo(w if w.startswith(f"{sdf}:") else f"note: {w}", err=True)
    write_files({Path(output): text}, force=force)
    _report_written(output, data)


def _report_written(output, data) -> None:
    joints = sum(f["sigma"] != 2 and "closes" not in f for f in data["frames"])
    mimics = sum("mimic" in f for f in data["frames"])
    cuts = sum("closes" in f for f in data["frames"])
    fixed = sum(f["sigma"] == 2 for f in data["frames"])
    passive = sum(f.get("mu") == 0 and "closes" not in f for f in data["frames"])
    click.echo(f"wrote {output}: {joints} joints"
               + (f" ({mimics} of them mimic joints)" if mimics else "")
               + (f" ({passive} of them passive)" if passive else "")
               + (f", {fixed} fixed frame{'s' * (fixed > 1)}" if fixed else "")
               + (f", {cuts} cut frame{'s' * (cuts > 1)} (closed loops)" if cuts else ""))


@main.command("export-urdf")
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.option("--values", "values_path", default=None, type=click.Path(dir_okay=False),
              help="YAML mapping SYMBOL: number for the table's symbolic lengths, inertial "
                   "parameters and gravity")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False))
@click.option("--force", is_flag=True,
              help="replace OUTPUT even when it is a file symgen did not write")
def export_urdf(table_path, values_path, output, force):
    """Write TABLE as a URDF (one link per frame; Z, E as fixed joints from `world` and to
    `tool`). import-urdf --tip tool reads it back."""
    from .formats.urdf import write as urdf_write

    (robot,) = _load_all([table_path])
    values = _read_values(values_path, robot) if values_path else None
    try:
        text, notes = urdf_write.export(robot, values)
    except TableError as exc:
        _fail(exc.problems)
    write_files({Path(output): text}, force=force)
    for note in notes:
        click.echo(f"note: {note}", err=True)
    click.echo(f"wrote {output}")


@main.command()
@click.argument("sides", nargs=-1, metavar="[OLD] NEW")
@click.option("--git", "rev", default=None, metavar="REV",
              help="compare NEW at git revision REV with NEW (OLD omitted)")
@click.option("--format", "fmt", type=click.Choice(["text", "markdown", "json"]),
              default="text", show_default=True)
@click.option("--samples", default=20, show_default=True,
              help="random inputs per function for the numeric equality test")
@click.option("--check", is_flag=True,
              help="CI mode: exit 1 also when a function could not be compared")
def diff(sides, rev, fmt, samples, check):
    """What changed between two versions of a robot's models, function by function.

    OLD and NEW are robot tables, generated folders, or REV:path for either at a git
    revision (symgen diff HEAD~1:robots/rx90.yaml robots/rx90.yaml). Exit 0 when nothing
    changed mathematically, 1 otherwise, 2 on bad input; with --check, 1 also when a
    function differs and could not be evaluated ('not compared')."""
    from .review import diff as diff_mod

    if rev is not None and len(sides) == 1:
        old, new = f"{rev}:{sides[0]}", sides[0]
    elif rev is None and len(sides) == 2:
        old, new = sides
    else:
        _fail(["give OLD and NEW, or --git REV and NEW"])
    try:
        rep = diff_mod.compare(old, new, samples=samples)
    except diff_mod.DiffInputError as exc:
        _fail([str(exc)])
    except TableError as exc:
        _fail(exc.problems)
    if fmt == "json":
        click.echo(diff_mod.as_json(rep))
    else:
        click.echo(diff_mod.as_text(rep, markdown=fmt == "markdown"), nl=False)
    sys.exit(1 if rep.changed or (check and rep.not_compared) else 0)


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.option("--fixed", default=None, metavar="J,...",
              help="joints given as inputs (redundant robots); overrides the table's igm.fixed")
@click.option("--task", default=None, metavar="Px,Py,...",
              help="pose elements the solution may use (n < 6); overrides igm.task")
def igm(table_path, fixed, task):
    """Solve TABLE's inverse geometric model by Paul's method and print the solution like
    the course's eq. [18]. Without a closed form, say so and what the generated igm does
    instead (iterative, from the current configuration): exit 0 either way, exit 2 on bad
    input."""
    import dataclasses

    from .description.describe import igm_report
    from .description.table import TASK_ELEMENTS

    (robot,) = _load_all([table_path])
    over = dict(robot.igm)
    try:
        if fixed is not None:
            over["fixed"] = tuple(int(v) for v in fixed.split(",") if v.strip())
        if task is not None:
            over["task"] = tuple(v.strip() for v in task.split(",") if v.strip())
    except ValueError:
        _fail([f"--fixed: expected joint numbers, got {fixed!r}"])
    joints = {f.j for f in robot.joints}
    bad = [f"--fixed: frame {v} is not a joint" for v in over.get("fixed", ()) if v not in joints]
    bad += [f"--task: unknown pose element {v!r}" for v in over.get("task", ())
            if v not in TASK_ELEMENTS]
    if bad:
        _fail(bad)
    built = codegen.build_igm(dataclasses.replace(robot, igm=over))
    click.echo(igm_report(robot, built), nl=False)


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.option("-o", "--output", default="reports", show_default=True,
              help="folder; the report goes to OUTPUT/<name>/")
@click.option("--format", "formats", default="md,tex,html", show_default=True,
              callback=_csv(("md", "tex", "html")))
@click.option("--force", is_flag=True,
              help="replace OUTPUT/<name>/ even when it holds files symgen did not write")
def report(table_path, output, formats, force):
    """Write TABLE's models as a person reads them: the parameter table, the DGM in the
    course's nested form, the simplest Jacobian and its determinant, the IGM equations, the
    base parameters with their relations, the IDM's intermediate equations, op counts."""
    import os

    from .review import report as report_mod

    (robot,) = _load_all([table_path])
    check_folders([Path(output) / robot.name], force)  # before the work
    # in one process per core, as build does (the report reads the programs themselves)
    built = codegen.build_models(robot, jobs=os.cpu_count() or 1)
    sections = report_mod.build_report(robot, built)
    files = {f"{robot.name}.{fmt}": report_mod.render(robot, sections, fmt) for fmt in formats}
    folder = Path(output) / robot.name
    write_folders([(folder, files)], force=force)
    for name in sorted(files):
        click.echo(f"wrote {folder / name}")


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
def show(table_path):
    """Print the parsed TABLE like the course's table 1."""
    (robot,) = _load_all([table_path])
    click.echo(summary(robot))


def _needs(*modules: str) -> None:
    """Identification's optional dependencies: one line and exit 2 when missing."""
    import importlib.util

    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        _fail([f"symgen: this command needs {', '.join(missing)}: pip install "
               "'symgen[ident]'"])


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.argument("log_path", metavar="LOG", type=click.Path(dir_okay=False, exists=True))
@click.option("--validate", default=0.3, show_default=True,
              type=click.FloatRange(0, 0.9, max_open=True),
              help="share of the log, at its end, held out for validation")
@click.option("--cutoff", default="auto", show_default=True, metavar="auto|HZ",
              help="low-pass cutoff of positions, velocities and torques")
@click.option("--consistent", "want_consistent", is_flag=True,
              help="physically consistent standard parameters (semidefinite program)")
@click.option("-o", "--output", default="ident", show_default=True,
              type=click.Path(file_okay=False))
@click.option("--values", "values_path", default=None, type=click.Path(dir_okay=False),
              help="YAML mapping SYMBOL: number for the table's symbolic lengths and gravity")
@click.option("--force", is_flag=True,
              help="replace OUTPUT even when it holds files symgen did not write")
def identify(table_path, log_path, validate, cutoff, want_consistent, values_path, output,
             force):
    """Identify TABLE's base parameters, friction and torque offsets from LOG (CSV with a
    header t, q1..qn, [qd1..qdn], tau1..taun, or .npz with the same names): weighted least
    squares on the filtered, decimated log; with --consistent, the nearest physically
    consistent standard parameters. Writes identified.yaml, summary.json, report.md and
    its plots, and the identified table."""
    _needs("scipy", *(("cvxpy",) if want_consistent else ()))
    from .identification import estimate, log, model, pipeline
    from .identification import output as out

    check_folders([Path(output)], force)  # before the identification
    (robot,) = _load_all([table_path])
    if values_path:
        robot = model.with_values(robot, _read_values(values_path, robot))
    cutoff_hz = None
    if cutoff != "auto":
        try:
            cutoff_hz = float(cutoff)
        except ValueError:
            cutoff_hz = -1.0
        if not (np.isfinite(cutoff_hz) and cutoff_hz > 0):
            _fail([f"--cutoff: expected auto or a frequency in Hz, got {cutoff!r}"])
    try:
        res = pipeline.identify(robot, log_path, validate, cutoff_hz, want_consistent)
    except log.LogError as exc:
        _fail(exc.problems)
    except (estimate.EstimateError, model.ModelError) as exc:
        _fail([f"{log_path}: {exc}"])
    for note in res.notes:
        click.echo(f"note: {note}", err=True)
    bad = res.poorly_determined()
    if bad:
        click.echo(f"warning: %sigma above {pipeline.RSD_WARN:g} %: {', '.join(bad)}",
                   err=True)
    files = out.files(res)
    write_folders([(Path(output), files)], force=force)
    fit = res.final
    click.echo(f"{robot.name}: {len(res.estimate.names)} parameters from "
               f"{res.estimate.equations} equations, condition number "
               f"{res.estimate.condition_number:.4g}, cutoff {res.settings.cutoff_hz:.3g} Hz")
    click.echo("  held-out RMS per joint: " + " ".join(f"{v:.4g}" for v in fit.rms_validation)
               + f" (all {fit.rms_validation_all:.4g})"
               + (", physically consistent" if res.consistent else ""))
    click.echo(f"wrote {', '.join(str(Path(output) / f) for f in sorted(files))}")


@main.command()
@click.argument("table_path", metavar="TABLE", type=click.Path(dir_okay=False))
@click.option("--harmonics", default=5, show_default=True, type=click.IntRange(1, 20))
@click.option("--period", default=10.0, show_default=True, type=click.FloatRange(0.1, 1e4),
              help="period of the trajectory (s)")
@click.option("--samples", default=200, show_default=True, type=click.IntRange(10, 100000),
              help="samples per period in the condition number")
@click.option("--iterations", default=40, show_default=True, type=click.IntRange(0, 10000),
              help="SLSQP iterations at most")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="trajectory YAML; the samples go to the same name with .csv")
@click.option("--values", "values_path", default=None, type=click.Path(dir_okay=False),
              help="YAML mapping SYMBOL: number for the table's symbolic lengths and gravity")
@click.option("--force", is_flag=True,
              help="replace the YAML and CSV even when they are files symgen did not write")
def excite(table_path, harmonics, period, samples, iterations, output, values_path, force):
    """Optimize a periodic Fourier-series trajectory that excites TABLE's base parameters:
    minimum condition number of the observation matrix within the joint range, kv and ka."""
    _needs("scipy")
    from .identification import excite as ex_mod
    from .identification import model

    if Path(output).suffix.lower() == ".csv":
        _fail([f"-o {output}: name the trajectory YAML (traj.yaml); the samples go next to "
               "it as .csv"])
    outputs = (Path(output), Path(output).with_suffix(".csv"))
    check_files(outputs, force)  # before the optimization, which takes minutes
    (robot,) = _load_all([table_path])
    if values_path:
        robot = model.with_values(robot, _read_values(values_path, robot))
    try:
        m = model.build(robot)
    except model.ModelError as exc:
        _fail([str(exc)])
    ex = ex_mod.optimize(m, harmonics, period, samples, iterations)
    for note in ex.limits.notes:
        click.echo(f"note: {note}", err=True)
    yaml_text, csv_text = ex_mod.files(robot, ex, samples, outputs[1].name)
    write_files({outputs[0]: yaml_text, outputs[1]: csv_text}, force=force)
    click.echo(f"{robot.name}: condition number {ex.condition_number:.4g} (start "
               f"{ex.start_condition_number:.4g}, {ex.iterations} iterations); wrote {output} "
               f"and {outputs[1]}")


def run() -> None:
    """The ``symgen`` program: ``main``, then the end of the process without the
    interpreter's last garbage collections over sympy's objects (0.1 s of every command):
    whatever is alive when the command ends is frozen (``gc.freeze``), so that those
    collections skip it. ``main`` itself leaves the garbage collector as it found it, for
    callers that run commands in a longer process."""
    import gc

    try:
        main(prog_name="symgen")
    finally:
        gc.freeze()


if __name__ == "__main__":  # pragma: no cover
    run()
