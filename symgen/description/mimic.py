"""The ``mimic`` key of a table's frame: a coupled joint q_j = multiplier q_joint + offset
(a gear, a belt, a gripper's linkage; URDF's ``<mimic>``), validated with the position of
every value.

``mimic: {joint: J, multiplier: K, offset: C}``: J names the independent joint followed
(its frame number, or its label), K (default 1, not 0) and C (default 0, in the joint's
unit) are numbers or expressions of the table's constants. The master is a joint of the
same type (revolute follows revolute, prismatic follows prismatic) that follows no other
joint: a chain of couplings is written resolved (the message gives the resolved K and C),
which also excludes cycles. Closed structures and floating bases with mimic joints are
refused (their models are not projected on the coupling)."""

from __future__ import annotations

import dataclasses

import sympy as sp

from ..multibody.robot import Frame, Mimic
from .checker import Checker, describe_value
from .yamlnodes import Located

MIMIC_KEYS = ("joint", "multiplier", "offset")


def _text(e: sp.Expr) -> str:
    return str(sp.nsimplify(e) if e.is_Float and sp.nsimplify(e).is_Rational else e)


def resolve(ck: Checker, fnodes: list[Located], frames: list[Frame], value,
            parameters: tuple, floating_node: Located | None,
            closed: bool) -> list[Frame]:
    """``frames`` with every ``mimic`` key read into ``Frame.mimic``; problems go to ``ck``.
    ``value(node, field)`` reads an expression of the declared symbols; ``parameters``: the
    symbolic geometric parameters (not allowed in K and C: the coupling is a number);
    ``floating_node``: the ``base: floating`` node, if any; ``closed``: the table has cut
    frames."""
    nodes = {k + 1: n for k, n in enumerate(fnodes) if n.is_map() and "mimic" in n.value}
    if not nodes:
        return frames
    by_j = {f.j: f for f in frames}
    labels = {f.label: f.j for f in frames if f.label}
    raw: dict[int, tuple[int, sp.Expr, sp.Expr, Located]] = {}
    for j, fnode in nodes.items():
        fld = f"frames[{j}].mimic"
        node = fnode.value["mimic"]
        if closed:
            ck.error(node, fld, "mimic joints in a closed structure are not supported: "
                     "describe the coupling as a loop, or leave the loops out", key=True)
            continue
        f = by_j.get(j)
        if f is None:
            continue
        if floating_node is not None:
            ck.error(node, fld, "mimic joints on a floating base are not supported: model "
                     "the coupled joints on a fixed base, or make them independent joints",
                     key=True)
            continue
        if not f.is_joint:
            ck.error(node, fld, "a fixed frame (sigma = 2) has no joint variable to couple",
                     key=True)
            continue
        if "mu" in fnode.value and f.mu == 0:
            ck.error(fnode.value["mu"], f"frames[{j}].mu", "a mimic joint is driven by its "
                     "master: it is not a passive joint of a loop (leave mu out)")
            continue
        mmap = ck.mapping(node, fld, MIMIC_KEYS)
        if mmap is None:
            continue
        if "joint" not in mmap:
            ck.error(node, f"{fld}.joint", "missing: the frame number (or label) of the "
                     "joint this one follows")
            continue
        jnode = mmap["joint"]
        ref = jnode.value
        if isinstance(ref, str) and ref in labels:
            master = labels[ref]
        elif isinstance(ref, int) and not isinstance(ref, bool):
            master = ref
        elif isinstance(ref, str):
            known = ", ".join(sorted(labels)) or "none"
            ck.error(jnode, f"{fld}.joint", f"no frame has the label {ref!r} (labels: "
                     f"{known})")
            continue
        else:
            ck.error(jnode, f"{fld}.joint", f"expected a frame number or a frame's label, "
                     f"got {describe_value(ref)}")
            continue
        if master not in by_j:
            ck.error(jnode, f"{fld}.joint", f"frame {master} does not exist "
                     f"(frames 1..{len(frames)})")
            continue
        mf = by_j[master]
        if master == j:
            ck.error(jnode, f"{fld}.joint", "a joint cannot follow itself")
            continue
        if not mf.is_joint:
            ck.error(jnode, f"{fld}.joint", f"frame {master} is a fixed frame (sigma = 2), "
                     "not a joint")
            continue
        if mf.sigma != f.sigma:
            kinds = {0: "revolute", 1: "prismatic"}
            ck.error(jnode, f"{fld}.joint", f"frame {master} is a {kinds[mf.sigma]} joint, "
                     f"frame {j} a {kinds[f.sigma]} one: a mimic joint follows a joint of "
                     "its own type")
            continue
        coef = {}
        for key, default in (("multiplier", sp.Integer(1)), ("offset", sp.Integer(0))):
            if key not in mmap:
                coef[key] = default
                continue
            e = value(mmap[key], f"{fld}.{key}")
            if e is None:
                break
            bad = sorted(s.name for s in e.free_symbols if s in set(parameters))
            if bad:
                ck.error(mmap[key], f"{fld}.{key}", f"must be a number or an expression of "
                         f"constants; {', '.join(bad)} is a symbolic parameter")
                break
            coef[key] = e
        else:
            if coef["multiplier"].is_number and coef["multiplier"] == 0:
                ck.error(mmap["multiplier"], f"{fld}.multiplier", "must not be 0 (a joint "
                         "that never moves is a fixed frame: sigma = 2)")
                continue
            raw[j] = (master, coef["multiplier"], coef["offset"], jnode)
    for j, (master, k, c, jnode) in raw.items():
        if master in raw or (master in nodes and master not in raw):
            if master in raw:  # resolved suggestion: q_j = k (k2 q_m2 + c2) + c
                m2, k2, c2, _ = raw[master]
                hint = (f": write mimic: {{joint: {m2}, multiplier: {_text(sp.expand(k * k2))}"
                        f", offset: {_text(sp.expand(k * c2 + c))}}}" if m2 != j else
                        " (a cycle of couplings: one of them must be an independent joint)")
            else:
                hint = ""
            ck.error(jnode, f"frames[{j}].mimic.joint", f"frame {master} is itself a mimic "
                     f"joint; follow its master instead{hint}")
    if ck.problems:
        return frames
    return [dataclasses.replace(f, mimic=Mimic(*raw[f.j][:3])) if f.j in raw else f
            for f in frames]
