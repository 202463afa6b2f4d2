"""``symgen import-sdf``: an SDF model as a table, its closed loops as cut frames.

The model is read (``read.py``), its spanning tree and cut joints found (``tree.py``), the
tree imported as a URDF tree is (``urdf/tree.py``: every movable joint below the base, the
frames closest to the file's joint frames) and each cut joint turned into a cut frame
(``formats/cuts.py``). The base is the model's root link (the one link no joint moves,
fixed in the world at its pose; ``world`` when a joint attaches the model to it), or
``base``; gravity is -9.81 along z of the model frame unless ``gravity``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...description.errors import Problem
from .. import cuts as C
from ..urdf import chain as U
from ..urdf.tree import import_tree
from . import read as S
from . import tree as T


def import_sdf(path, base: str | None = None, name: str | None = None, gravity=None,
               literal_angles: bool = False, floating: bool = False, strict: bool = False,
               actuated: list[str] | None = None, passive: list[str] | None = None,
               cuts: list[str] | None = None, model: str | None = None
               ) -> tuple[dict, list[str]]:
    """The table (plain data for YAML) and notes; raises ``SDFError`` (a ``TableError``)
    with every problem at its line."""
    run = T.read_all(path, model, cuts)
    probe = run(U.Snaps(literal=literal_angles))
    sdf: S.SdfModel = run.model
    roots, hints = run.roots, run.hints
    cut_joints = probe[3]
    uses_world = any(j.parent == T.WORLD for j in probe[2].values()
                     if not j.name.startswith(f"{T.WORLD}->"))
    if base is None:
        if uses_world and not floating:
            base = T.WORLD
        elif len(roots) == 1:
            base = roots[0]
        else:
            lines = ", ".join(f"{r} (line {sdf.links[r].where['link'][0]})" for r in roots)
            raise S.SDFError([Problem(str(path), *sdf.where, "sdf", f"several root links "
                                      f"(links no joint moves): {lines}: choose one with "
                                      "--base")])
    if base != T.WORLD and base not in sdf.links:
        raise S.SDFError([Problem(str(path), *sdf.where, "--base", f"no link named {base!r}")])
    notes = []
    if np.abs(sdf.pose - np.eye(4)).max() > 0:
        notes.append(f"the model's <pose> (line {sdf.where[0]}) places it in a world; the "
                     "table is in the model frame, gravity along -z of it unless --gravity")
    for j in sdf.joints.values():  # what a table cannot hold, said at the file's line
        if j.stiffness:
            at = j.where.get("dynamics", j.where["joint"])
            notes.append(f"{path}:{at[0]}:{at[1]}: joint {j.name}: spring_stiffness "
                         f"{j.stiffness:g} left out: a table has no joint springs (the joint "
                         "is free in the models; add the spring's torque to its input)")
    if cut_joints and floating:
        c = cut_joints[0]
        raise S.SDFError([c.problem("closes a loop: closed loops on a floating base are not "
                                    "supported (symgen's closed models are for a fixed base); "
                                    "import without --floating (the base link fixed)")])
    if cut_joints:
        table, warnings = C.import_closed(path, run, base, name, gravity, literal_angles,
                                          strict, actuated, passive, hints, kind="sdf")
    else:
        if actuated or passive:
            raise S.SDFError([Problem(str(path), *sdf.where, "--actuated" if actuated
                                      else "--passive", "the model has no closed loop: every "
                                      "joint is actuated")])

        def reader(snaps):
            return run(snaps)[:3]

        table, warnings = import_tree(path, base, None, name, gravity, literal_angles,
                                      floating, strict, reader=reader, inertia_parallel=True)
    kind = "a closed structure" if cut_joints else "a tree"
    table["title"] = f"{sdf.name} (imported from SDF {sdf.version[0]}.{sdf.version[1]}, " \
                     f"{kind} from {base})"
    table["source"] = f"symgen import-sdf {Path(path).name} --base {base}" + (
        " --floating" if floating else "")
    if name is None:
        table["name"] = U._c_name(sdf.name)
    return table, notes + [w.replace("import-urdf", "import-sdf").replace("URDF", "SDF")
                   for w in warnings]
