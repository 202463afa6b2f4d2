"""URDF ``<mimic joint="M" multiplier="k" offset="c"/>`` -> the table's ``mimic`` key.

A mimic joint's variable is q = k q_M + c (urdfdom's defaults: k = 1, c = 0). The
importers make the joints the table's frames with ``mimic: {joint: frame of M,
multiplier: k, offset: c}`` (their table variable is the URDF's: z_j along the URDF axis,
the theta or r offset placing the frame), so that every model is in the independent
joints (``symgen.models.coupled``). A chain of couplings (a mimic of a mimic) is resolved
to the independent joint at its end; a cycle, an unknown master, a master of another type
and a multiplier that is not a number are refused by joint name.

A mimic joint off the imported chain or tree whose master is on it moves the links it
carries with that master: they are modelled (the importers add them as branches,
``extra_tips``), not locked, since locking them would put their mass at the wrong place
and their pads' frames at a pose they never have."""

from __future__ import annotations

from dataclasses import dataclass

from .read import _err, _root

MOVABLE = {"revolute": 0, "continuous": 0, "prismatic": 1}


@dataclass(frozen=True)
class Coupling:
    master: str  # the independent joint at the end of the chain of couplings
    multiplier: float
    offset: float


def _number(path, joint: str, key: str, text: str | None, default: float,
            at: tuple[int, int] | None = None) -> float:
    if text is None or text.strip() == "":
        return default
    try:
        v = float(text)
    except ValueError:
        raise _err(path, f"joint {joint}", f"mimic {key}: expected a number, got "
                   f"{text!r}", at) from None
    if v != v or v in (float("inf"), float("-inf")):
        raise _err(path, f"joint {joint}", f"mimic {key}: not finite ({text})", at)
    return v


def couplings(path, joints: dict, warnings: list | None = None) -> dict[str, Coupling]:
    """Every mimic joint of the file (``joints``: ``read.parse``'s) -> its coupling to an
    independent joint, chains of couplings resolved. A ``<mimic>`` in a fixed joint is
    ignored, as urdfdom and Pinocchio ignore it (example-robot-data's Talos grippers), with
    a note in ``warnings``."""
    root = _root(path)[0]  # read as read.parse reads it (undeclared prefixes ignored)
    direct: dict[str, tuple[str, float, float]] = {}
    for el in root.findall("joint"):
        m = el.find("mimic")
        name = el.get("name")
        if m is None or name not in joints:
            continue
        if joints[name].type == "fixed":
            if warnings is not None:
                warnings.append(f"joint {name} is fixed: its <mimic> is ignored")
            continue
        master = m.get("joint")
        if not master:
            raise _err(path, f"joint {name}", "<mimic> without joint=\"...\"")
        if master not in joints:
            raise _err(path, f"joint {name}", f"follows joint {master} (<mimic>), which the "
                       "file does not have")
        at = (m.line, m.col)
        k = _number(path, name, "multiplier", m.get("multiplier"), 1.0, at)
        c = _number(path, name, "offset", m.get("offset"), 0.0, at)
        if k == 0:
            raise _err(path, f"joint {name}", "mimic multiplier 0: the joint never moves "
                       "(make it a fixed joint)")
        direct[name] = (master, k, c)
    out: dict[str, Coupling] = {}
    for name in direct:
        seen = [name]
        k, c = 1.0, 0.0
        cur = name
        while cur in direct:
            master, k1, c1 = direct[cur]
            k, c = k * k1, k * c1 + c  # q = k (k1 q_master + c1) + c
            if master in seen:
                raise _err(path, f"joint {name}", "its <mimic> couplings form a cycle ("
                           + " -> ".join(seen + [master]) + "): one joint must be "
                           "independent")
            seen.append(master)
            cur = master
        mj, me = joints[cur], joints[name]
        if mj.type not in MOVABLE or me.type not in MOVABLE:
            bad = name if me.type not in MOVABLE else cur
            raise _err(path, f"joint {name}", f"follows joint {cur} (<mimic>), but joint "
                       f"{bad} is {joints[bad].type}: only revolute, continuous and "
                       "prismatic joints are coupled")
        if MOVABLE[mj.type] != MOVABLE[me.type]:
            raise _err(path, f"joint {name}", f"({me.type}) follows joint {cur} "
                       f"({mj.type}) (<mimic>): a mimic joint follows a joint of its own "
                       "type")
        out[name] = Coupling(cur, k, c)
    return out


def table_key(c: Coupling, number: dict[str, int]) -> dict:
    """The table's ``mimic`` value for coupling ``c``, the master's frame from ``number``."""
    out: dict = {"joint": number[c.master]}
    if c.multiplier != 1:
        out["multiplier"] = int(c.multiplier) if c.multiplier == int(c.multiplier) \
            else c.multiplier
    if c.offset != 0:
        out["offset"] = c.offset
    return out


def extra_tips(base: str, tips: list[str], joints: dict, by_child: dict, children: dict,
               cps: dict[str, Coupling], ancestors, joints_on) -> list[str]:
    """Links to add as tips so that every mimic joint off the paths from ``base`` to
    ``tips`` whose master is on them is modelled with the links it carries: the leaves
    below each such joint whose path adds only mimic joints of the tree's joints (or fixed
    joints), in name order. Repeated until nothing is added (a follower below a
    follower)."""
    tips = list(tips)
    added: list[str] = []
    while True:
        used = {j.name for t in tips for j in joints_on(t, base, by_child)
                if j.type != "fixed"}
        new = []
        for name, c in sorted(cps.items()):
            j = joints[name]
            if name in used or c.master not in used or base not in ancestors(j.child,
                                                                              by_child):
                continue
            for leaf in _leaves(j.child, children):
                path = joints_on(leaf, base, by_child)
                if all(p.type == "fixed" or p.name in used or (
                        p.name in cps and cps[p.name].master in used) for p in path):
                    if leaf not in tips and leaf not in new:
                        new.append(leaf)
        if not new:
            return added
        tips = new + tips
        added = new + added


def _leaves(link: str, children: dict) -> list[str]:
    out, stack = [], [link]
    while stack:
        n = stack.pop()
        kids = children.get(n, [])
        if not kids:
            out.append(n)
        stack.extend(sorted((j.child for j in kids), reverse=True))
    return sorted(out)
