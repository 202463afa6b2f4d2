"""``symgen diff``: what changed in the models, not only in the text.

Each side is a robot table (built in memory), a generated folder, or either of them at a git
revision (``REV:path``). Both sides are read the same way: the generated C gives, per
function, its arguments, its op count, the expression of every output element and the
functions it calls; the generated Python gives numbers. A function is *unchanged* when its C
text is identical and so is that of every function it calls (ctc_step calls idm, the
iterative igm the Jacobian); *equal* when it differs but both sides' Python gives the same
outputs on the same random inputs (the method and the largest relative difference are
reported; IGM solutions compared as sets, revolute joints modulo 2 pi); *changed* otherwise,
with the output elements that differ, their old and new expressions and the change in op
counts; *not compared* when it differs and cannot be evaluated (a C function the Python
module does not have, the ``*_batch`` ones; or one that raised on every input).
"""

from __future__ import annotations

import importlib.util
import json
import re
import subprocess
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

SAMPLES = 20
RTOL = 1e-9
NOT_COMPARED = "not compared"

_FUNC = re.compile(r"^/\* (?P<doc>.*?)(?: Cost: (?P<ops>[^*]*?)\.)? \*/\n"
                   r"(?P<ret>void|int) (?P<name>\w+)\((?P<args>[^)]*)\)\n\{\n(?P<body>.*?)\n\}",
                   re.S | re.M)
_ARG = re.compile(r"^(?P<const>const )?(?:double|float|int) (?P<name>\w+)\[(?P<size>\d+)\]$")
_OUT = re.compile(r"^\s*(?P<out>\w+)\[(?P<k>\d+)\] = (?P<expr>.*);$")
_DEF = re.compile(r"^\s*const (?:double|float|int) (?P<name>\w+) = (?P<expr>.*);$")
_NUMBER = re.compile(r"^-?[0-9.]+(?:e[-+]?\d+)?f?$")
# every function definition of the C file, helpers included (static lanes, sincos, ...)
_DEFN = re.compile(r"^(?:static )?(?:inline )?(?:void|int|double|float) (?P<name>\w+)"
                   r"\((?P<args>[^)]*)\)\n\{\n(?P<body>.*?)\n\}$", re.S | re.M)
_CALL = re.compile(r"\b(\w+)\(")


class DiffInputError(Exception):
    """Bad input: a side that is neither a table nor a generated folder."""


@dataclass
class CFunction:
    name: str  # without the robot prefix
    text: str
    ops: str
    inputs: list[tuple[str, int]]
    outputs: list[tuple[str, int]]
    elements: dict[str, str]  # "T[3]" -> printed expression
    constants: dict[str, str] = field(default_factory=dict)  # "D3" -> "0.45"


@dataclass
class Side:
    label: str
    robot: str
    functions: dict[str, CFunction]
    module: object
    # every C function (helpers included), its text with the robot's prefix made '@', and
    # the functions of the file it calls
    texts: dict[str, str] = field(default_factory=dict)
    calls: dict[str, set[str]] = field(default_factory=dict)

    def closure(self, name: str) -> dict[str, str]:
        """The text of the C function ``name`` (without the robot prefix) and of every
        function it calls, directly or not."""
        key = f"{self.robot}_{name}" if f"{self.robot}_{name}" in self.texts else name
        seen, todo = {}, [key]
        while todo:
            k = todo.pop()
            if k in seen or k not in self.texts:
                continue
            seen[k] = self.texts[k]
            todo += sorted(self.calls.get(k, ()))
        return {k.replace(self.robot + "_", "@", 1): v for k, v in seen.items()}


@dataclass
class FunctionDiff:
    name: str
    status: str  # unchanged, equal, changed, not compared, added, removed
    ops_old: str = ""
    ops_new: str = ""
    method: str = ""
    max_rel_diff: float = 0.0
    elements: list[dict] = field(default_factory=list)  # changed elements


@dataclass
class Report:
    old: str
    new: str
    robot: str
    functions: list[FunctionDiff]
    old_robot: str = ""  # when it differs from ``robot``, two different robots

    @property
    def robots_differ(self) -> bool:
        return bool(self.old_robot) and self.old_robot != self.robot

    @property
    def note(self) -> str:
        return (f"two different robots: {self.old_robot} -> {self.robot}; functions are "
                "matched by name" if self.robots_differ else "")

    @property
    def changed(self) -> bool:
        return any(f.status not in ("unchanged", "equal", NOT_COMPARED)
                   for f in self.functions)

    @property
    def not_compared(self) -> list[str]:
        return [f.name for f in self.functions if f.status == NOT_COMPARED]


# -- reading a side -------------------------------------------------------------------------
def _git_file(rev: str, path: str) -> str:
    res = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True,
                         cwd=_git_root(path))
    if res.returncode != 0:
        raise DiffInputError(f"{rev}:{path}: {res.stderr.strip() or 'not in git'}")
    return res.stdout


def _git_root(path: str) -> str:
    here = Path(path).resolve()
    start = here if here.is_dir() else here.parent
    while not start.exists():
        start = start.parent
    res = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True,
                         text=True, cwd=start)
    if res.returncode != 0:
        raise DiffInputError(f"{path}: not inside a git repository")
    return res.stdout.strip()


def _relative(path: str) -> str:
    root = Path(_git_root(path))
    return str(Path(path).resolve().relative_to(root))


def materialize(spec: str, tmp: Path) -> Path:
    """A local path for a side: itself, or its content at a git revision (``REV:path``)."""
    if Path(spec).exists():
        return Path(spec)
    if ":" not in spec:
        raise DiffInputError(f"{spec}: no such table or folder")
    rev, path = spec.split(":", 1)
    rel = _relative(path)
    root = _git_root(path)
    listing = subprocess.run(["git", "ls-tree", "-r", "--name-only", rev, "--", rel],
                             capture_output=True, text=True, cwd=root)
    if listing.returncode != 0:
        raise DiffInputError(f"{spec}: {listing.stderr.strip()}")
    names = [n for n in listing.stdout.splitlines() if n]
    if not names:
        raise DiffInputError(f"{spec}: not in revision {rev}")
    out = tmp / f"rev_{abs(hash(spec))}"
    if names == [rel]:  # a file
        out.mkdir(parents=True)
        target = out / Path(rel).name
        target.write_text(_git_file(rev, rel))
        return target
    for n in names:
        target = out / Path(n).relative_to(rel)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(_git_file(rev, n))
    return out


def _import(path: Path, tag: str):
    spec = importlib.util.spec_from_file_location(f"symgen_diff_{tag}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def parse_c(text: str, robot: str) -> dict[str, CFunction]:
    out = {}
    for m in _FUNC.finditer(text):
        name = m.group("name")
        if not name.startswith(robot + "_"):
            continue
        ins, outs = [], []
        for a in (x.strip() for x in m.group("args").split(",")):
            am = _ARG.match(a)
            if am is None:
                continue
            (ins if am.group("const") else outs).append((am.group("name"), int(am.group("size"))))
        elements, defs = {}, {}
        for line in m.group("body").splitlines():
            dm = _DEF.match(line)
            if dm:
                defs[dm.group("name")] = dm.group("expr")
            om = _OUT.match(line)
            if om and any(om.group("out") == o for o, _ in outs):
                elements[f"{om.group('out')}[{om.group('k')}]"] = om.group("expr")
        for key, e in elements.items():
            chain = e
            while chain in defs:  # a bare intermediate: show what it is
                chain = defs[chain]
                e += f" = {chain}"
            elements[key] = e
        consts = {k: v for k, v in defs.items() if _NUMBER.match(v)}
        short = name[len(robot) + 1:]
        out[short] = CFunction(short, m.group(0), (m.group("ops") or "").strip(), ins, outs,
                               elements, consts)
    return out


def load_side(spec: str, tmp: Path, tag: str) -> Side:
    path = materialize(spec, tmp)
    if path.is_file():
        from ..codegen import build as codegen
        from ..description import table

        robot = table.load(path)
        files = codegen.render(robot, codegen.build_models(robot))
        folder = tmp / f"{tag}_{robot.name}"
        folder.mkdir(parents=True, exist_ok=True)
        for name, text in files.items():
            (folder / name).write_text(text)
        name = robot.name
    else:
        folder = path
        cs = sorted(folder.glob("*.c"))
        if len(cs) != 1 or not (folder / (cs[0].stem + ".py")).exists():
            raise DiffInputError(f"{spec}: not a generated folder (one NAME.c and NAME.py)")
        name = cs[0].stem
    text = (folder / f"{name}.c").read_text()
    functions = parse_c(text, name)
    texts, calls = {}, {}
    for m in _DEFN.finditer(text):
        texts[m.group("name")] = m.group(0).replace(name + "_", "@")
        calls[m.group("name")] = set(_CALL.findall(m.group("body")))
    for k in calls:
        calls[k] = {c for c in calls[k] if c in texts and c != k}
    return Side(spec, name, functions, _import(folder / f"{name}.py", tag), texts, calls)


# -- comparing ------------------------------------------------------------------------------
def _dgm_args(side: Side, q: np.ndarray, given: dict, rng) -> list[np.ndarray]:
    dgm = side.functions["dgm"]
    return [q if name == "q" else given.get(name, rng.uniform(0.2, 0.8, size))
            for name, size in dgm.inputs]


def _random_inputs(side: Side, fn: CFunction, rng) -> list[np.ndarray]:
    out = []
    for name, size in fn.inputs:
        lo, hi = (0.2, 0.8) if name == "geom" else (-1.5, 1.5)
        out.append(rng.uniform(lo, hi, size))
    if fn.name == "igm" and "dgm" in side.functions:
        # a reachable pose: the DGM of a random configuration, q_current near it (where the
        # iterative igm starts; the closed form reads it at singular poses only)
        given = {n: v for (n, _), v in zip(fn.inputs, out)}
        q = rng.uniform(-1.5, 1.5, dict(side.functions["dgm"].inputs)["q"])
        out[0] = np.ravel(side.module.dgm(*_dgm_args(side, q, given, rng)))
        if len(out) > 1 and out[1].size == q.size:
            out[1] = q + rng.normal(scale=0.05, size=q.size)
    return out


def _python_name(side: Side, name: str) -> str | None:
    """The Python function that computes the C function ``name``, if the module has it
    (the closed-form and iterative igm are igm_all; a ``*_batch`` has none)."""
    call = "igm_all" if name == "igm" else name
    return call if callable(getattr(side.module, call, None)) else None


def _revolute(side: Side, n: int, rng) -> np.ndarray:
    """Which joints are revolute: the DGM is 2 pi-periodic in them (all False without a
    DGM: solutions are then compared as numbers)."""
    out = np.zeros(n, dtype=bool)
    if "dgm" not in side.functions or _python_name(side, "dgm") is None:
        return out
    q = rng.uniform(-1.5, 1.5, n)
    args = _dgm_args(side, q, {}, rng)
    k_q = [name for name, _ in side.functions["dgm"].inputs].index("q")
    T0 = np.ravel(side.module.dgm(*args))
    for k in range(n):
        moved = list(args)
        moved[k_q] = q.copy()
        moved[k_q][k] += 2 * np.pi
        out[k] = np.allclose(np.ravel(side.module.dgm(*moved)), T0, atol=1e-9)
    return out


def _solution_sets(a, b, revolute: np.ndarray) -> tuple[bool, float, int, int]:
    """Two igm_all results as sets: the valid solutions (and their validity code) matched
    one to one, revolute joints modulo 2 pi. (same, largest distance, counts)."""
    def valid(res):
        q, v = np.atleast_2d(np.asarray(res[0], dtype=float)), np.ravel(res[1])
        return [(row, int(c)) for row, c in zip(q, v) if c > 0]

    va, vb = valid(a), valid(b)
    if len(va) != len(vb):
        return False, float("inf"), len(va), len(vb)
    left, worst = list(vb), 0.0
    for qa, ca in va:
        best, where = float("inf"), None
        for k, (qb, cb) in enumerate(left):
            if cb != ca or qb.shape != qa.shape:
                continue
            d = qa - qb
            d[revolute[:d.size]] = np.angle(np.exp(1j * d[revolute[:d.size]]))
            dist = float(np.max(np.abs(d) / np.maximum(1.0, np.abs(qa)))) if d.size else 0.0
            if dist < best:
                best, where = dist, k
        if where is None or best > RTOL * 10:
            return False, best, len(va), len(vb)
        worst = max(worst, best)
        left.pop(where)
    return True, worst, len(va), len(vb)


def _call(side: Side, call: str, inputs):
    try:
        return getattr(side.module, call)(*inputs)
    except Exception as exc:  # Singular and the like: compared as outcomes
        return type(exc).__name__


def compare_function(old: Side, new: Side, name: str, samples: int, seed: int) -> FunctionDiff:
    fo, fn = old.functions.get(name), new.functions.get(name)
    if fo is None:
        return FunctionDiff(name, "added", ops_new=fn.ops)
    if fn is None:
        return FunctionDiff(name, "removed", ops_old=fo.ops)
    d = FunctionDiff(name, "unchanged", fo.ops, fn.ops)
    closure_old, closure_new = old.closure(name), new.closure(name)
    if closure_old == closure_new:
        return d
    if fo.inputs != fn.inputs or fo.outputs != fn.outputs:
        d.status = "changed"
        d.method = "text (the signature differs)"
        return d
    call = _python_name(old, name)
    if call is None or _python_name(new, name) != call:
        d.status = NOT_COMPARED
        own = f"@{name}"
        d.method = ("the Python module has no such function to evaluate; "
                    + ("its C text is the same, not that of a function it calls"
                       if closure_old.get(own) == closure_new.get(own) else
                       "its C text differs"))
        return d
    rng = np.random.default_rng(seed)
    revolute = (_revolute(old, dict(fo.inputs).get("q_current", 0),
                          np.random.default_rng(seed + 1)) if name == "igm" else None)
    worst, compared, raised = 0.0, 0, set()
    bad: dict[str, tuple[float, float]] = {}
    for _ in range(samples):
        inputs = _random_inputs(old, fo, rng)
        ra = _call(old, call, inputs)
        for _ in range(50 if name == "igm" else 0):
            # a pose the old IGM solves (a random configuration may be outside the limits)
            if not isinstance(ra, str) and np.any(np.ravel(ra[1]) > 0):
                break
            inputs = _random_inputs(old, fo, rng)
            ra = _call(old, call, inputs)
        rb = _call(new, call, inputs)
        if isinstance(ra, str) or isinstance(rb, str):
            if ra != rb:
                bad.setdefault("outcome", (float("nan"), float("nan")))
            else:
                raised.add(ra)
            continue
        if name == "igm":
            same, dist, na, nb = _solution_sets(ra, rb, revolute)
            if not same:
                bad.setdefault("solution set", (float(na), float(nb)))
            if np.isfinite(dist):
                worst = max(worst, dist)
            compared += bool(na or nb)  # no solution on either side: nothing learned
            continue
        compared += 1
        a, b = (r if isinstance(r, tuple) else (r,) for r in (ra, rb))
        va = np.concatenate([np.ravel(np.asarray(r, dtype=float)) for r in a])
        vb = np.concatenate([np.ravel(np.asarray(r, dtype=float)) for r in b])
        if va.shape != vb.shape:
            bad.setdefault("shape", (float(va.size), float(vb.size)))
            continue
        flat_names = [f"{o}[{k}]" for o, size in fo.outputs for k in range(size)]
        if len(flat_names) != va.size:  # Python returns more (ikm's status) or reshapes
            flat_names = [f"result[{k}]" for k in range(va.size)]
        scale = np.maximum(np.maximum(np.abs(va), np.abs(vb)), 1.0)
        rel = np.abs(va - vb) / scale
        worst = max(worst, float(np.max(rel)) if rel.size else 0.0)
        for k in np.nonzero(rel > RTOL)[0]:
            bad.setdefault(flat_names[k], (float(va[k]), float(vb[k])))
    what = ("solution sets (valid solutions matched one to one, revolute joints modulo "
            "2 pi)" if name == "igm" else "outputs")
    d.method = (f"numeric: {samples} random inputs, {what}, relative tolerance {RTOL:g}"
                + (f"; {samples - compared} raised {', '.join(sorted(raised))} on both "
                   "sides" if compared < samples and raised else ""))
    d.max_rel_diff = worst
    if not bad:
        if compared == 0:
            d.status = NOT_COMPARED
            d.method = (f"every one of {samples} random inputs raised "
                        f"{', '.join(sorted(raised))} on both sides: nothing compared"
                        if raised else f"no solution on either side for {samples} random "
                        "poses: nothing compared")
            return d
        d.status = "equal"
        return d
    d.status = "changed"
    for c in sorted(set(fo.constants) | set(fn.constants)):
        a, b = fo.constants.get(c, "-"), fn.constants.get(c, "-")
        if a != b:
            d.elements.append(dict(element=f"constant {c}", old=a, new=b, old_value=float("nan"),
                                   new_value=float("nan")))
    for el, (va, vb) in bad.items():
        d.elements.append(dict(element=el, old=fo.elements.get(el, ""),
                               new=fn.elements.get(el, ""), old_value=va, new_value=vb))
    return d


def compare(old_spec: str, new_spec: str, samples: int = SAMPLES, seed: int = 0) -> Report:
    with tempfile.TemporaryDirectory() as tmp:
        old = load_side(old_spec, Path(tmp), "old")
        new = load_side(new_spec, Path(tmp), "new")
        names = list(old.functions) + [n for n in new.functions if n not in old.functions]
        funcs = [compare_function(old, new, n, samples, seed) for n in names]
    return Report(old_spec, new_spec, new.robot, funcs, old.robot)


# -- printing -------------------------------------------------------------------------------
def as_json(rep: Report) -> str:
    return json.dumps(dict(old=rep.old, new=rep.new, robot=rep.robot, old_robot=rep.old_robot,
                           robots_differ=rep.robots_differ, changed=rep.changed,
                           not_compared=rep.not_compared,
                           functions=[asdict(f) for f in rep.functions]), indent=2,
                      sort_keys=True)


def as_text(rep: Report, markdown: bool = False) -> str:
    lines = []
    if markdown:
        lines += [f"### symgen diff: {rep.robot}", "", f"`{rep.old}` → `{rep.new}`", ""]
        lines += [f"**{rep.note}**", ""] if rep.robots_differ else []
        lines += [
                  "| function | status | cost before | cost after |", "|---|---|---|---|"]
        for f in rep.functions:
            lines.append(f"| `{f.name}` | {f.status} | {f.ops_old} | {f.ops_new} |")
    else:
        lines.append(f"{rep.robot}: {rep.old} -> {rep.new}")
        if rep.robots_differ:
            lines.append(f"note: {rep.note}")
        for f in rep.functions:
            cost = f"  [{f.ops_old} -> {f.ops_new}]" if f.ops_old != f.ops_new else ""
            lines.append(f"  {f.name:<22} {f.status}{cost}")
    details = [f for f in rep.functions if f.status in ("equal", "changed") and f.method]
    for f in details:
        lines.append("")
        head = f"`{f.name}`" if markdown else f.name
        lines.append(f"{head}: {f.status} ({f.method}"
                     + (f"; largest relative difference {f.max_rel_diff:.1e})"
                        if f.method.startswith("numeric") else ")"))
        for el in f.elements[:12]:
            if el["element"].startswith("constant"):
                lines.append(f"- {el['element']}: `{el['old']}` → `{el['new']}`" if markdown
                             else f"    {el['element']}: {el['old']} -> {el['new']}")
                continue
            texts = el["old"] or el["new"]  # the printed expressions, when there are any
            if markdown:
                lines += [f"- `{el['element']}`: {el['old_value']:.6g} → {el['new_value']:.6g}"]
                lines += [f"  - old: `{el['old']}`", f"  - new: `{el['new']}`"] if texts else []
            else:
                lines += [f"    {el['element']}: {el['old_value']:.6g} -> {el['new_value']:.6g}"]
                lines += [f"      old: {el['old']}", f"      new: {el['new']}"] if texts else []
        if len(f.elements) > 12:
            lines.append(f"    ... and {len(f.elements) - 12} more elements")
    skipped = [f for f in rep.functions if f.status == NOT_COMPARED]
    if skipped:
        lines += ["", f"{len(skipped)} not compared (neither equal nor changed: not evaluated):"]
        by_reason: dict[str, list[str]] = {}
        for f in skipped:
            by_reason.setdefault(f.method, []).append(f.name)
        for reason, names in by_reason.items():
            shown = ", ".join(f"`{n}`" if markdown else n for n in names)
            lines.append(f"- {shown}: {reason}" if markdown else f"    {shown}: {reason}")
    if rep.changed:
        verdict = "changed mathematically"
    elif skipped:
        verdict = (f"no mathematical change in what was compared; {len(skipped)} functions "
                   "not compared")
    else:
        verdict = "no mathematical change"
    lines += ["", f"**{verdict}**" if markdown else verdict]
    return "\n".join(lines) + "\n"
