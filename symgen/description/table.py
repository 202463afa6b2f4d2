"""Robot tables (YAML) -> validated :class:`~symgen.multibody.robot.Robot`.

Every problem is reported as ``file:line:col: field: what is wrong``; all problems of a file
are collected before :class:`~symgen.description.errors.TableError` is raised.
"""

from __future__ import annotations

import keyword
import re
from pathlib import Path

import sympy as sp

from ..multibody.robot import GEOMETRIC_KEYS, INERTIAL_KEYS, Cut, Frame, Robot, symbol
from .checker import Checker, describe_value, unique_list
from .errors import Problem, TableError
from .physical import check_physical
from .yamlnodes import DuplicateKeyError, Located, YamlSyntaxError, load_located

TOP_KEYS = ("name", "title", "source", "constants", "parameters", "gravity", "base",
            "base_inertia", "base_inertia_check", "frames", "Z", "E", "kinematics", "igm",
            "parallel")
BASE_BODY_KEYS = INERTIAL_KEYS[:10]
KINEMATICS_KEYS = ("projections", "frames")
IGM_KEYS = ("fixed", "task")
TASK_ELEMENTS = ("sx", "sy", "sz", "nx", "ny", "nz", "ax", "ay", "az", "Px", "Py", "Pz")
FRAME_KEYS = ("j", "label", "ant", "sigma", "mu", *GEOMETRIC_KEYS, "inertia", "inertia_check",
              "limits", "kv", "ka", "closes", "mimic")
# inertia_check: error (default) refuses numeric inertia outside the triangle inequality;
# warn (written by import-urdf for a vendor's numbers) says so and keeps it
INERTIA_CHECKS = ("error", "warn")

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_XML = re.compile(r"^\ufeff?\s*<(\?xml|!--|robot\b)")
_QNAME = re.compile(r"^q(\d+)$")
_RESERVED = re.compile(r"^(q\d+|[SC]\d+|(" + "|".join(INERTIAL_KEYS) + r")\d+|pi|G[123])$")


def _reserved_by(name: str) -> str | None:
    """The output language that reserves ``name`` (a robot's name prefixes its symbols and
    names its C++ namespace), or None."""
    from .. import backends

    for lang in backends.NAMES:
        if name in backends.get(lang).reserved:
            return backends.get(lang).description.split()[0]
    return None


def load(path: str | Path) -> Robot:
    """Read and validate a robot table. Raises :class:`TableError` listing every problem."""
    path = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise TableError([Problem(path, 1, 1, "file", f"cannot read: {exc.strerror}")]) from None
    except UnicodeDecodeError:
        raise TableError([Problem(path, 1, 1, "file", "not UTF-8 text")]) from None
    return loads(text, path)


def loads(text: str, path: str = "<string>") -> Robot:
    """Validate a robot table given as YAML text."""
    ck = Checker(path)
    if _XML.match(text):  # a URDF given where a table is expected: say so in one line
        raise TableError([Problem(path, 1, 1, "file", "this is XML (a URDF?), not a robot "
                                  "table: import a URDF with symgen import-urdf FILE -o "
                                  "TABLE.yaml")])
    try:
        root = load_located(text)
    except YamlSyntaxError as exc:
        raise TableError([Problem(path, exc.line, exc.col, "yaml", exc.message)]) from None
    except DuplicateKeyError as exc:
        msg = f"duplicate key (first given on line {exc.first_line})"
        raise TableError([Problem(path, exc.line, exc.col, exc.key, msg)]) from None
    robot = _build(ck, root)
    if ck.problems:
        raise TableError(ck.problems)
    assert robot is not None
    return robot


def _build(ck: Checker, root: Located) -> Robot | None:
    top = ck.mapping(root, "", TOP_KEYS)
    if top is None:
        return None

    # -- name -----------------------------------------------------------------------------------
    name = None
    if "name" not in top:
        ck.error(root, "name", "missing (a C identifier used as prefix of every generated symbol)")
    else:
        node = top["name"]
        v = node.value
        if not isinstance(v, str) or not _IDENT.match(v):
            ck.error(node, "name", f"must be a C identifier, got {describe_value(v)}")
        elif _reserved_by(v):
            ck.error(node, "name", f"{v!r} is a {_reserved_by(v)} keyword")
        else:
            name = v
    texts = {}
    for key in ("title", "source"):
        if key in top:
            if not isinstance(top[key].value, str):
                ck.error(top[key], key, f"expected text, got {describe_value(top[key].value)}")
            else:
                texts[key] = top[key].value

    # -- constants and parameters ---------------------------------------------------------------
    declared: dict[str, Located] = {}
    constants: dict[str, float] = {}
    parameters: list[sp.Symbol] = []

    def declare(node: Located, field: str, sym: str) -> bool:
        if not isinstance(sym, str) or not _IDENT.match(sym):
            ck.error(node, field, f"{sym!r} is not a valid symbol name", key=True)
            return False
        if _RESERVED.match(sym):
            ck.error(node, field, f"{sym!r} is a reserved name (joint variables, S/C, "
                     "inertial parameters and G1..G3 are named by symgen)", key=True)
            return False
        if sym in declared:
            ck.error(node, field, f"{sym!r} is declared twice (first on line "
                     f"{declared[sym].key_line or declared[sym].line})", key=True)
            return False
        declared[sym] = node
        return True

    if "constants" in top:
        cmap = ck.mapping(top["constants"], "constants", tuple(top["constants"].value or ())
                          if top["constants"].is_map() else ())
        for key, node in (cmap or {}).items():
            if declare(node, f"constants.{key}", key):
                val = ck.real(node, f"constants.{key}")
                if val is not None:
                    constants[key] = val
    if "parameters" in top:
        pnode = top["parameters"]
        if not pnode.is_list():
            ck.error(pnode, "parameters", f"expected a list of symbol names, got "
                     f"{describe_value(pnode.value)}")
        else:
            for i, item in enumerate(pnode.value):
                item.key_line, item.key_col = item.line, item.col
                if declare(item, f"parameters[{i}]", item.value):
                    parameters.append(symbol(item.value))

    names = {k: symbol(k) for k in declared}
    zero_constants = {symbol(k): 0 for k, v in constants.items() if v == 0.0}
    nonzero_constants = {k: v for k, v in constants.items() if v != 0.0}

    def value(node: Located, field: str, extra: dict[str, sp.Symbol] | None = None):
        allowed = dict(names)
        if extra:
            allowed.update(extra)
        e = ck.expr(node, field, allowed)
        if e is None:
            return None
        return e.subs(zero_constants) if zero_constants else e

    # -- gravity --------------------------------------------------------------------------------
    gravity: tuple = (sp.Integer(0), sp.Integer(0), symbol("G3"))
    if "gravity" in top:
        gnode = top["gravity"]
        if not gnode.is_list() or len(gnode.value) != 3:
            ck.error(gnode, "gravity", "expected a list of 3 components [gx, gy, gz] in frame 0")
        else:
            g = [value(c, f"gravity[{i}]", {f"G{i + 1}": symbol(f"G{i + 1}")})
                 for i, c in enumerate(gnode.value)]
            if all(x is not None for x in g):
                gravity = tuple(g)

    # -- frames ---------------------------------------------------------------------------------
    frames: list[Frame] = []
    cuts: tuple[Cut, ...] = ()
    if "frames" not in top:
        ck.error(root, "frames", "missing (one entry per frame j = 1..n)")
    elif not top["frames"].is_list() or not top["frames"].value:
        ck.error(top["frames"], "frames", "expected a non-empty list, one entry per frame")
    else:
        labels: dict[str, int] = {}
        for idx, fnode in enumerate(top["frames"].value):
            f = _frame(ck, fnode, idx + 1, value, labels)
            if f is not None:
                frames.append(f)
        if not ck.problems:
            frames, cuts = _cuts(ck, top["frames"].value, frames)

    # -- base and tool frames ------------------------------------------------------------------
    mats = {}
    for key in ("Z", "E"):
        if key in top:
            mats[key] = _placement(ck, top[key], key, value)

    floating, base_inertia = _base(ck, top, value)
    if frames and not ck.problems:
        from .mimic import resolve as resolve_mimics

        frames = resolve_mimics(ck, top["frames"].value, frames, value, tuple(parameters),
                                top["base"] if floating else None, bool(cuts))

    kin = _kinematics(ck, top.get("kinematics"), len(frames)) if "kinematics" in top else {}
    igm = _igm(ck, top["igm"], frames) if "igm" in top else {}
    parallel = _parallel(ck, top["parallel"], frames, cuts) if "parallel" in top else {}

    if ck.problems or name is None:
        return None
    robot = Robot(
        notes=tuple(ck.notes),
        kinematics=kin,
        igm=igm,
        name=name,
        frames=tuple(frames),
        constants=nonzero_constants,
        parameters=tuple(parameters),
        gravity=gravity,
        Z=mats.get("Z"),
        E=mats.get("E"),
        title=texts.get("title", ""),
        source=texts.get("source", ""),
        path=ck.path,
        floating=floating,
        base_inertia=base_inertia,
        cuts=cuts,
        parallel=parallel,
    )
    if cuts and floating:
        ck.error(top["base"], "base", "closed loops on a floating base are not supported: "
                 "model the loops on a fixed base")
    elif cuts or robot.passive:
        if not parallel or _leg_actuators(ck, top["frames"].value, robot):
            _check_loops(ck, top["frames"].value, robot)
    if parallel and not ck.problems:
        _check_parallel(ck, top, robot)
    return robot


def _cuts(ck: Checker, fnodes: list[Located], frames: list[Frame]
          ) -> tuple[list[Frame], tuple[Cut, ...]]:
    """Split the table into its equivalent tree (frames 1..n) and the cut frames n+1..n+B,
    which come last and name with ``closes`` the frame they coincide with."""
    cut_at = [k for k, node in enumerate(fnodes) if node.is_map() and "closes" in node.value]
    if not cut_at:
        return frames, ()
    n = cut_at[0]
    tree, cuts = frames[:n], []
    for k, (node, f) in enumerate(zip(fnodes[n:], frames[n:]), start=n):
        fld = f"frames[{k + 1}]"
        fmap = node.value
        if "closes" not in fmap:
            ck.error(node, fld, f"the cut frames (with closes) come last: frame {k + 1} "
                     f"follows the cut frame {n + 1}")
            continue
        c = ck.integer(fmap["closes"], f"{fld}.closes")
        if c is None:
            continue
        if not 1 <= c <= n:
            ck.error(fmap["closes"], f"{fld}.closes", f"must name a frame of the tree "
                     f"(1..{n}), got {c}")
            continue
        if f.ant > n:
            ck.error(fmap.get("ant", node), f"{fld}.ant", f"a cut frame is carried by a "
                     f"frame of the tree (0..{n}), got {f.ant}")
            continue
        if c == f.ant:
            ck.error(fmap["closes"], f"{fld}.closes", f"frame {c} is the cut frame's own "
                     "antecedent: the loop encloses nothing")
            continue
        if f.sigma == 2:
            ck.error(fmap.get("sigma", node), f"{fld}.sigma", "a cut frame is a joint: "
                     "0 (revolute) or 1 (prismatic)")
            continue
        if "mu" in fmap and f.mu == 1:
            ck.error(fmap["mu"], f"{fld}.mu", "a cut joint is passive: must be 0")
            continue
        for key in ("inertia", "limits", "kv", "ka"):
            if key in fmap:
                ck.error(fmap[key], f"{fld}.{key}", "a cut frame carries no link: "
                         f"no {key}", key=True)
        cuts.append(Cut(frame=Frame(j=f.j, ant=f.ant, sigma=f.sigma, mu=0, q=f.q,
                                    label=f.label, **f.geometry()), closes=c))
    return tree, tuple(cuts)


def _leg_actuators(ck: Checker, fnodes: list[Located], robot: Robot) -> bool:
    """A parallel robot's legs have one actuated joint each, said at the leg that has not
    (before the loops' count of degrees of freedom, which could only name a joint of some
    leg); True when every leg has its one."""
    ok = True
    for k, cut in enumerate(robot.cuts):
        joints = [j for j in robot.chain(cut.frame.ant) if robot.frame(j).is_joint]
        acts = [j for j in joints if robot.frame(j).mu == 1]
        if len(acts) == 1 or not joints:
            continue
        j = acts[-1] if acts else joints[0]
        node = fnodes[j - 1]
        if node.is_map() and "mu" in node.value:
            node = node.value["mu"]
        ck.error(node, f"frames[{j}].mu", f"leg {k + 1} (cut frame {cut.frame.j}, joints "
                 f"{', '.join(map(str, joints))}) has {len(acts)} actuated joints: one per leg")
        ok = False
    return ok


def _check_loops(ck: Checker, fnodes: list[Located], robot: Robot) -> None:
    """A closed structure must close at its reference configuration (every q = 0) and
    have as many actuated joints as it has degrees of freedom (``symgen.multibody.loops``)."""
    from ..multibody.loops import LoopError, analyze

    try:
        analyze(robot)
    except LoopError as exc:
        node = fnodes[exc.frame - 1] if exc.frame and exc.frame <= len(fnodes) else None
        if node is not None and exc.key and node.is_map() and exc.key in node.value:
            node = node.value[exc.key]
        field = f"frames[{exc.frame}]" + (f".{exc.key}" if exc.key else "") if exc.frame \
            else "frames"
        ck.error(node, field, exc.message)


def _parallel(ck: Checker, node: Located, frames, cuts) -> dict:
    """``parallel: {platform: P, coordinates: [j, ...]}``: a parallel robot in symgen's
    table form (the platform P at the end of a chain of virtual joints whose coordinates
    are the platform's; every leg a branch from the base cut on the platform), checked
    further by ``symgen.multibody.parallel`` once the loops are."""
    # what the frames must say is checked only on frames read without a problem: a typo in
    # a frame (its cut frame unread) must not read as a structure without loops
    frames_read = not ck.problems
    pmap = ck.mapping(node, "parallel", ("platform", "coordinates"))
    if pmap is None:
        return {}
    out: dict = {}
    for key in ("platform", "coordinates"):
        if key not in pmap:
            ck.error(node, f"parallel.{key}", "missing (parallel: {platform: P, "
                     "coordinates: [frames of the virtual joints, in the order of x]})")
    if not cuts and frames_read:
        ck.error(node, "parallel", "a parallel robot has loops: every leg ends with a cut "
                 "frame (closes) on the platform")
    n = len(frames) if frames_read else 10 ** 9  # frame numbers range-checked on read frames
    if "platform" in pmap:
        p = ck.integer(pmap["platform"], "parallel.platform")
        if p is not None and not 1 <= p <= n:
            cut = any(c.frame.j == p for c in cuts)
            ck.error(pmap["platform"], "parallel.platform", f"frame {p} is not a frame of the "
                     f"tree (1..{n})" + ("; it is a cut frame: the platform is the frame the "
                                         "legs' cut frames close on" if cut else ""))
        elif p is not None:
            out["platform"] = p

    def frame(item, fld):
        v = ck.integer(item, fld)
        if v is not None and not 1 <= v <= n:
            ck.error(item, fld, f"frame {v} is not a frame of the tree (1..{n})")
            return None
        return v

    if "coordinates" in pmap:
        vals = unique_list(ck, pmap["coordinates"], "parallel.coordinates",
                           "a list of frame numbers", frame,
                           lambda v: f"frame {v} is listed twice")
        if vals is not None:
            out["coordinates"] = tuple(vals)
    return out if len(out) == 2 else {}


def _check_parallel(ck: Checker, top: dict, robot: Robot) -> None:
    """A parallel robot's structure (``symgen.multibody.parallel``): virtual joints, the
    platform, the legs and how each is solved; a problem is located on the frame (or the
    ``parallel`` key) it concerns."""
    from ..multibody.parallel import ParallelError, analyze

    try:
        analyze(robot)
    except ParallelError as exc:
        fnodes = top["frames"].value
        node = top["parallel"]
        field = "parallel" + (f".{exc.key}" if exc.key else "")
        if exc.frame and exc.frame <= len(fnodes):
            node = fnodes[exc.frame - 1]
            field = f"frames[{exc.frame}]"
            if exc.key and node.is_map() and exc.key in node.value:
                node = node.value[exc.key]
                field += f".{exc.key}"
        elif exc.key and top["parallel"].is_map() and exc.key in top["parallel"].value:
            node = top["parallel"].value[exc.key]
        ck.error(node, field, exc.message)


def _base(ck: Checker, top: dict, value) -> tuple[bool, dict]:
    """``base: fixed`` (default) or ``floating`` (a free 6-DOF base: frame 0 moves), and
    the base link's inertial parameters (about O_0, in frame 0; symbolic XX0..M0 unless
    given)."""
    floating = False
    if "base" in top:
        node = top["base"]
        if node.value not in ("fixed", "floating"):
            ck.error(node, "base", f"expected fixed or floating, got {describe_value(node.value)}")
        floating = node.value == "floating"
    inertia = {k: symbol(f"{k}0") for k in BASE_BODY_KEYS}
    if "base_inertia" in top:
        node = top["base_inertia"]
        if not floating:
            ck.error(node, "base_inertia", "only a floating base (base: floating) has "
                     "inertial parameters that matter")
            return floating, {}
        imap = ck.mapping(node, "base_inertia", BASE_BODY_KEYS)
        for key, item in (imap or {}).items():
            e = value(item, f"base_inertia.{key}")
            if e is not None:
                inertia[key] = e
        if imap is not None:
            if inertia["M"].is_number and inertia["M"] < 0:
                ck.error(imap.get("M", node), "base_inertia.M", "mass must not be negative")
            else:
                check_physical(ck, node, "base_inertia", inertia,
                               _inertia_check(ck, top.get("base_inertia_check"),
                                              "base_inertia_check"))
    return floating, (inertia if floating else {})


def _frame(ck: Checker, fnode: Located, j: int, value, labels) -> Frame | None:
    fld = f"frames[{j}]"
    fmap = ck.mapping(fnode, fld, FRAME_KEYS)
    if fmap is None:
        return None
    before = len(ck.problems)
    if "j" in fmap:
        jj = ck.integer(fmap["j"], f"{fld}.j")
        if jj is not None and jj != j:
            ck.error(fmap["j"], f"{fld}.j",
                     f"frames must be listed in order: entry {j} says j = {jj}")
    label = None
    if "label" in fmap:
        label = fmap["label"].value
        if not isinstance(label, str):
            ck.error(fmap["label"], f"{fld}.label", f"expected text, got {describe_value(label)}")
            label = None
        elif label in labels:
            ck.error(fmap["label"], f"{fld}.label",
                     f"duplicate label {label!r} (also frame {labels[label]})")
        else:
            labels[label] = j
    sigma = 0
    if "sigma" in fmap:
        s = ck.integer(fmap["sigma"], f"{fld}.sigma", allowed=(0, 1, 2))
        sigma = s if s is not None else 0
    ant = j - 1
    if "ant" in fmap:
        a = ck.integer(fmap["ant"], f"{fld}.ant")
        if a is not None:
            if not 0 <= a < j:
                ck.error(fmap["ant"], f"{fld}.ant",
                         f"antecedent must satisfy 0 <= ant < j = {j}, got {a}")
            else:
                ant = a
    mu = 1 if sigma != 2 else 0
    if "mu" in fmap:
        m = ck.integer(fmap["mu"], f"{fld}.mu", allowed=(0, 1))
        if m is not None:
            if sigma == 2 and m == 1:
                ck.error(fmap["mu"], f"{fld}.mu", "a fixed frame (sigma = 2) cannot be actuated")
            mu = m

    qj = symbol(f"q{j}")
    geo: dict[str, sp.Expr] = {k: sp.Integer(0) for k in GEOMETRIC_KEYS}
    if sigma == 0:
        geo["theta"] = qj
    elif sigma == 1:
        geo["r"] = qj
    for key in GEOMETRIC_KEYS:
        if key not in fmap:
            continue
        node = fmap[key]
        qnames = {f"q{k}": symbol(f"q{k}") for k in range(1, max(100, j) + 1)}
        e = value(node, f"{fld}.{key}", qnames)
        if e is None:
            continue
        qs = sorted((s for s in e.free_symbols if _QNAME.match(s.name)), key=lambda s: s.name)
        for s in qs:
            if s != qj:
                k = int(_QNAME.match(s.name).group(1))
                ck.error(node, f"{fld}.{key}", f"{s.name} is the variable of joint {k}, "
                         f"not of frame {j}")
        geo[key] = e
    if len(ck.problems) == before:
        _check_joint_variable(ck, fmap, fld, sigma, geo, qj)

    inertia: dict[str, sp.Expr] = {}
    for key in INERTIAL_KEYS:
        if (sigma == 2 and key in ("IA", "FS", "FV")) or (mu == 0 and key == "IA"):
            inertia[key] = sp.Integer(0)  # no joint, or a passive joint: no rotor
        else:
            inertia[key] = symbol(f"{key}{j}")
    if "inertia" in fmap:
        imap = ck.mapping(fmap["inertia"], f"{fld}.inertia", INERTIAL_KEYS)
        for key, node in (imap or {}).items():
            if key in INERTIAL_KEYS:
                e = value(node, f"{fld}.inertia.{key}")
                if e is not None:
                    if sigma == 2 and key in ("IA", "FS", "FV") and e != 0:
                        ck.error(node, f"{fld}.inertia.{key}",
                                 "a fixed frame has no joint: must be 0")
                    inertia[key] = e
        if imap and "M" in imap and inertia["M"].is_number and inertia["M"] < 0:
            ck.error(imap["M"], f"{fld}.inertia.M", "mass must not be negative")
        elif imap is not None:
            check_physical(ck, fmap["inertia"], f"{fld}.inertia", inertia,
                           _inertia_check(ck, fmap.get("inertia_check"),
                                          f"{fld}.inertia_check"))
            missing = [k for k in INERTIAL_KEYS if k not in imap and inertia[k].is_Symbol]
            if missing and len(missing) < len(INERTIAL_KEYS):
                ck.warn(fmap["inertia"], f"{fld}.inertia",
                        f"warning: {' '.join(missing)} not given: they stay symbolic inputs "
                        f"({', '.join(str(inertia[k]) for k in missing)}); give them as 0 "
                        "if they are zero")

    limits = None
    if "limits" in fmap:
        lnode = fmap["limits"]
        if not lnode.is_list() or len(lnode.value) != 2:
            ck.error(lnode, f"{fld}.limits", "expected [lower, upper]")
        else:
            lo = ck.expr(lnode.value[0], f"{fld}.limits[0]", {})
            hi = ck.expr(lnode.value[1], f"{fld}.limits[1]", {})
            if lo is not None and hi is not None:
                if sigma == 2:
                    ck.error(lnode, f"{fld}.limits", "a fixed frame has no joint limits")
                elif not float(lo) < float(hi):
                    ck.error(lnode, f"{fld}.limits", f"lower limit {float(lo):g} must be below "
                             f"upper limit {float(hi):g}")
                else:
                    limits = (float(lo), float(hi))
    rates = {}
    for key in ("kv", "ka"):
        if key in fmap:
            v = ck.real(fmap[key], f"{fld}.{key}")
            if v is not None:
                if v <= 0:
                    ck.error(fmap[key], f"{fld}.{key}", f"must be positive, got {v:g}")
                else:
                    rates[key] = v

    if len(ck.problems) != before:
        return None
    return Frame(j=j, ant=ant, sigma=sigma, mu=mu, q=qj if sigma != 2 else None,
                 inertia=inertia, limits=limits, label=label, **geo, **rates)


def _inertia_check(ck: Checker, node: Located | None, fld: str) -> bool:
    """``inertia_check: warn``: whether numeric inertia outside the triangle inequality is
    a warning (a vendor's numbers, kept as they are) rather than an error."""
    if node is None:
        return False
    if node.value not in INERTIA_CHECKS:
        ck.error(node, fld, f"expected {' or '.join(INERTIA_CHECKS)}, got "
                 f"{describe_value(node.value)}")
        return False
    return node.value == "warn"


def _check_joint_variable(ck, fmap, fld, sigma, geo, qj):
    where = {0: "theta", 1: "r"}.get(sigma)
    for key in GEOMETRIC_KEYS:
        e = geo[key]
        if qj not in e.free_symbols:
            continue
        node = fmap.get(key)
        if sigma == 2:
            ck.error(node, f"{fld}.{key}", f"a fixed frame (sigma = 2) has no joint variable, "
                     f"but {key} uses {qj}")
        elif key != where:
            kind = "prismatic" if sigma == 1 else "revolute"
            ck.error(node, f"{fld}.{key}", f"a {kind} joint has its variable in {where}, "
                     f"not in {key} (set sigma = {1 - sigma} for a "
                     f"{'revolute' if sigma == 1 else 'prismatic'} joint)")
    if where is not None:
        e = geo[where]
        if qj not in e.free_symbols:
            ck.error(fmap.get(where), f"{fld}.{where}",
                     f"joint variable {qj} missing: {where} must be {qj} plus an optional "
                     f"constant offset")
        elif sp.expand(e - qj).has(qj):
            ck.error(fmap.get(where), f"{fld}.{where}",
                     f"must be {qj} plus a constant offset (q = qc + q0), got {e}")


def _kinematics(ck: Checker, node: Located, nframes: int) -> dict:
    """``kinematics: {projections: [i, ...], frames: [k, ...]}``: extra Jacobians iJn and
    0Jk."""
    kmap = ck.mapping(node, "kinematics", KINEMATICS_KEYS)
    out: dict[str, tuple[int, ...]] = {}
    for key, lo in (("projections", 0), ("frames", 1)):
        if not kmap or key not in kmap:
            continue

        def frame(item, fld, lo=lo):
            v = ck.integer(item, fld)
            if v is not None and not lo <= v <= nframes:
                ck.error(item, fld, f"frame {v} does not exist (frames {lo}..{nframes})")
                return None
            return v

        vals = unique_list(ck, kmap[key], f"kinematics.{key}", "a list of frame numbers",
                            frame, lambda v: f"frame {v} is listed twice")
        if vals is not None:
            out[key] = vals
    return out


def _igm(ck: Checker, node: Located, frames) -> dict:
    """``igm: {fixed: [j, ...], task: [Px, Py, ...]}``: joints given as inputs to the inverse
    geometric model (redundant robots) and the elements of the pose it may use (n < 6)."""
    imap = ck.mapping(node, "igm", IGM_KEYS)
    out: dict[str, tuple] = {}
    if not imap:
        return out
    joints = {f.j for f in frames if f.is_joint}

    def joint(item, fld):
        v = ck.integer(item, fld)
        if v is not None and v not in joints:
            ck.error(item, fld, f"frame {v} is not a joint")
            return None
        return v

    def element(item, fld):
        if item.value not in TASK_ELEMENTS:
            ck.error(item, fld, f"unknown pose element {item.value!r} (expected one of "
                     f"{', '.join(TASK_ELEMENTS)})")
            return None
        return item.value

    for key, check in (("fixed", joint), ("task", element)):
        if key in imap:
            vals = unique_list(ck, imap[key], f"igm.{key}", "a list", check,
                                lambda v: f"{v} is listed twice")
            if vals is not None:
                out[key] = vals
    return out


def _placement(ck: Checker, node: Located, key: str, value) -> sp.Matrix | None:
    """``Z``/``E`` as KK parameters {gamma, b, alpha, d, theta, r} or a 4x4 matrix."""
    from ..multibody.transforms import kk_matrix

    if node.is_map():
        pmap = ck.mapping(node, key, GEOMETRIC_KEYS)
        if pmap is None:
            return None
        geo = {}
        for k in GEOMETRIC_KEYS:
            geo[k] = value(pmap[k], f"{key}.{k}") if k in pmap else sp.Integer(0)
        if any(v is None for v in geo.values()):
            return None
        return kk_matrix(**geo)
    if node.is_list() and len(node.value) == 4 and all(r.is_list() and len(r.value) == 4
                                                       for r in node.value):
        rows = [[value(c, f"{key}[{i}][{k}]") for k, c in enumerate(r.value)]
                for i, r in enumerate(node.value)]
        if any(c is None for r in rows for c in r):
            return None
        m = sp.Matrix(rows)
        if list(m[3, :]) != [0, 0, 0, 1]:
            ck.error(node, key, "last row of a homogeneous transform must be [0, 0, 0, 1]")
            return None
        rot = m[:3, :3]
        if all(x.is_number for x in rot):
            err = (rot.T * rot - sp.eye(3)).evalf()
            if max(abs(float(x)) for x in err) > 1e-9 or abs(float(rot.det()) - 1) > 1e-9:
                ck.error(node, key, "rotation part is not orthonormal with determinant +1")
                return None
        return m
    ck.error(node, key, "expected {gamma, b, alpha, d, theta, r} or a 4x4 matrix")
    return None


def is_c_identifier(text: str) -> bool:
    """A name every output language accepts."""
    return bool(_IDENT.match(text)) and _reserved_by(text) is None and not keyword.iskeyword(text)
