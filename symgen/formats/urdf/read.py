"""Reading a URDF file: links (mass, centre of mass, inertia) and joints (type, origin, axis,
limits, dynamics, mimic), every element with its line and column, with the angles an author
rounded read as the multiples of pi/2 they stand for (``Snaps``).

The XML is read the way urdfdom (the parser of ROS and Pinocchio, built on TinyXML) reads
it: element names are taken as written, so that elements of a prefix the file never
declares (Drake's ``<drake:collision_filter_group>``) or of any namespace are read as
unknown elements and ignored, not refused; only the elements URDF defines are read. Every
value is checked where it is written: a value that is not a number, the wrong count of
numbers (urdfdom separates them by spaces only: ``"1.57, 0 0"`` is refused by it too), a
non-finite number, a negative mass, an ``<inertial>`` without ``<mass>`` or ``<inertia>``,
a zero joint axis, an unknown joint type, a joint naming a link that does not exist, two
joints moving one link, or a loop of joints is one problem ``FILE:LINE:COL: joint NAME:
origin rpy: ...`` (or ``link NAME: inertial mass: ...``) of :class:`URDFError`, all of a
file's problems at once.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

import numpy as np

from ...description.errors import Problem, TableError


class URDFError(TableError):
    pass


def _err(path, what, message, at: tuple[int, int] | None = None):
    """A one-problem URDFError at ``at`` = (line, column) of the file, 1-based (1:1 when
    the problem is about the file as a whole)."""
    line, col = at or (1, 1)
    return URDFError([Problem(str(path), line, col, what, message)])


def _rpy(r, p, y):
    cr, sr, cp, sp_, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                               math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                     [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                     [-sp_, cp * sr, cp * cr]])


# An angle of the URDF within this of a multiple of pi/2 is read as that multiple whatever
# the digits written (3.1415926535849 for pi): its effect on a pose is below SNAP_ANGLE
# times the arm's reach, within the 1e-11 the import keeps against the URDF.
SNAP_ANGLE = 1e-11
# An angle written with at least this many decimals that is a multiple of pi/2 rounded at
# those decimals (1.5708, 3.1416, -1.571) is the author's rounding of it, read exactly too
# (unless import-urdf --literal-angles); the poses then differ from the file's literal
# numbers by the amount the table's note gives.
ROUNDED_DECIMALS = 3
# A length below this (m) is rounding noise of a frame computation and is written as 0.
SNAP_LENGTH = 1e-11

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


@dataclass
class Snaps:
    """What reading numbers as exact changed, for the table's comments."""

    angle: float = 0.0  # largest change of an angle within SNAP_ANGLE
    length: float = 0.0
    rounded: float = 0.0  # largest change of an author-rounded angle (1.5708 -> pi/2)
    literal: bool = False  # --literal-angles: keep author-rounded angles as written
    pose: float = 0.0  # measured effect of the rounded ones on the tool pose (m)
    parallel: float = 0.0  # largest angle between axes read as parallel (frames.py)
    far: float = 0.0  # where their exact common perpendicular would have been (m)
    inertia: bool = False  # the parallel reading weighs the inertias' rounding too

    def note(self) -> str | None:
        parts = ([f"angles moved by at most {self.angle:.1e} rad (to multiples of pi/2)"]
                 if self.angle else [])
        parts += [f"lengths by at most {self.length:.1e} m (to 0)"] if self.length else []
        parts += [f"axes {self.parallel:.1e} rad from parallel read as parallel (their exact "
                  f"Khalil-Kleinfinger frame would be {self.far:.1e} m away, its rounding"
                  + (" (of the poses, or of the inertias about it)" if self.inertia else "")
                  + " larger than the change)"] if self.parallel > 1e-15 else []
        out = "numbers read as exact: " + ", ".join(parts) if parts else ""
        if self.rounded:
            out += ("; " if out else "") + (
                f"angles the URDF rounds (1.5708 for pi/2) read as multiples of pi/2, "
                f"changed by up to {self.rounded:.1e} rad: the tool pose differs from the "
                f"file's literal numbers by up to {self.pose:.1e} m (import-urdf "
                "--literal-angles keeps them)")
        return out or None


def _decimals(text: str) -> int:
    """Digits written after the decimal point (0 for exponent forms)."""
    t = text.strip().lstrip("+-")
    if "e" in t.lower() or "." not in t:
        return 0
    return len(t.split(".", 1)[1])


def _snap_angle(x: float, snaps: Snaps | None = None, text: str | None = None) -> float:
    k = round(x / (math.pi / 2))
    exact = k * (math.pi / 2)
    if x == exact:
        return x
    if abs(x - exact) <= SNAP_ANGLE:
        if snaps is not None and abs(x - exact) > 1e-14:  # below: a double's last digits
            snaps.angle = max(snaps.angle, abs(x - exact))
        return exact
    if text is not None and snaps is not None and not snaps.literal:
        dec = _decimals(text)
        if dec >= ROUNDED_DECIMALS and abs(x - exact) <= 0.5 * 10.0 ** -dec * (1 + 1e-9):
            snaps.rounded = max(snaps.rounded, abs(x - exact))
            return exact
    return x


@dataclass
class Link:
    name: str
    mass: float | None = None
    com: np.ndarray = field(default_factory=lambda: np.eye(4))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    # (line, column) of the elements read: "link", "inertial", "mass", "inertia"
    where: dict[str, tuple[int, int]] = field(default_factory=dict)


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None  # <limit effort>: the import of closed loops prefers
    # joints with an effort limit as the actuated ones (formats/cuts.py)
    damping: float = 0.0
    friction: float = 0.0
    mimic: str | None = None  # the joint this one follows (q = k q_master + c)
    rotor_inertia: float = 0.0  # IA, from symgen's own <symgen rotor_inertia=".."/>
    # (line, column) of the elements read: "joint", "origin", "axis", "limit", ...
    where: dict[str, tuple[int, int]] = field(default_factory=dict)
    # symgen's own <symgen .../> element (written by export-urdf): the maximum acceleration
    # ka, and the branch parameters gamma, b where the geometry leaves them free
    ka: float | None = None
    hints: dict[str, float] = field(default_factory=dict)


# --- the XML, with positions -----------------------------------------------------------------

class _Element:
    """An XML element as urdfdom sees it: its name as written (prefix included), its
    attributes, children, and the line and column of its start tag; its text (the
    character data directly inside it, which SDF uses for values) and where that text's
    first non-blank character is."""

    __slots__ = ("tag", "attrib", "children", "line", "col", "text", "text_at")

    def __init__(self, tag: str, attrib: dict, line: int, col: int):
        self.tag, self.attrib, self.children = tag, attrib, []
        self.line, self.col = line, col
        self.text = ""
        self.text_at: tuple[int, int] | None = None

    def get(self, key: str, default=None):
        return self.attrib.get(key, default)

    def find(self, tag: str):
        """The first child named ``tag`` (TinyXML's FirstChildElement)."""
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list:
        return [c for c in self.children if c.tag == tag]

    def iter(self):
        yield self
        for c in self.children:
            yield from c.iter()


class _Source:
    """The text of the file and the elements read from it, for the positions of
    attributes (expat gives those of elements only)."""

    def __init__(self, path, text: str):
        self.path = str(path)
        self.text = text
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def offset(self, line: int, col: int) -> int:
        return self.starts[line - 1] + col - 1 if 0 < line <= len(self.starts) else 0

    def position(self, offset: int) -> tuple[int, int]:
        import bisect

        k = bisect.bisect_right(self.starts, offset) - 1
        return k + 1, offset - self.starts[k] + 1

    def attribute(self, el: _Element, name: str) -> tuple[tuple[int, int], tuple[int, int]]:
        """((line, col) of the attribute's name, (start, end) offsets of its value) in
        ``el``'s start tag; the element's own position when it cannot be found."""
        start = self.offset(el.line, el.col)
        end = self.text.find(">", start)
        m = re.compile(rf"(?<![\w:.-]){re.escape(name)}\s*=\s*([\"'])(.*?)\1", re.S).search(
            self.text, start, end if end >= 0 else len(self.text))
        if m is None:
            return (el.line, el.col), (-1, -1)
        return self.position(m.start()), (m.start(2), m.end(2))


def _read_xml(path, kind: str = "urdf") -> tuple[_Element, _Source]:
    """The root element of the file, read by expat without namespace processing (as
    TinyXML: ``drake:member`` is a name like any other); ``kind`` names the file's format
    in the messages."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise _err(path, kind, f"cannot read: {exc.strerror or exc}") from None
    source = _Source(path, data.decode("utf-8", errors="replace"))
    parser = expat.ParserCreate()
    stack: list[_Element] = []
    roots: list[_Element] = []

    def start(tag, attrib):
        el = _Element(tag, attrib, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        (stack[-1].children if stack else roots).append(el)
        stack.append(el)

    def end(tag):
        stack.pop()

    def text(chunk):
        if not stack:
            return
        el = stack[-1]
        if el.text_at is None and chunk.strip():
            lead = chunk[:len(chunk) - len(chunk.lstrip())]
            line, col = parser.CurrentLineNumber, parser.CurrentColumnNumber + 1
            if "\n" in lead:
                line += lead.count("\n")
                col = len(lead) - lead.rfind("\n")
            else:
                col += len(lead)
            el.text_at = (line, col)
        el.text += chunk

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:  # expat's column is 0-based
        raise _err(path, kind, f"not well-formed XML: {expat.ErrorString(exc.code)}",
                   (exc.lineno, exc.offset + 1)) from None
    return roots[0], source


# --- values ----------------------------------------------------------------------------------

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


class _Reader:
    """Values read from elements, every problem collected with its position."""

    def __init__(self, source: _Source):
        self.source = source
        self.problems: list[Problem] = []

    def error(self, at: tuple[int, int], what: str, message: str) -> None:
        self.problems.append(Problem(self.source.path, at[0], at[1], what, message))

    def numbers(self, el: _Element | None, attr: str, count: int, default: str | None,
                owner: str, label: str, optional: bool = False) -> list[float] | None:
        """``count`` finite numbers separated by spaces in ``el``'s attribute (``default``
        when absent; None: required, or None when absent if ``optional``); None after
        reporting a problem."""
        text = el.get(attr) if el is not None else None
        if text is None:
            if optional:
                return None
            if default is None:
                self.error((el.line, el.col) if el is not None else (1, 1), owner,
                           f"{label}: missing")
                return None
            text = default
        at = self.source.attribute(el, attr)[0] if el is not None and attr in el.attrib \
            else ((el.line, el.col) if el is not None else (1, 1))
        pieces = text.split()
        bad = [p for p in pieces if not _NUMBER.match(p)]
        shown = text if len(text) <= 60 else text[:57] + "..."
        if bad:
            hint = (" (URDF separates numbers by spaces, not commas; urdfdom and Pinocchio "
                    "refuse it too)") if any("," in p for p in bad) else ""
            where = "" if len(pieces) == 1 else f" in {attr}={shown!r}"
            self.error(at, owner, f"{label}: {bad[0]!r} is not a number{where}{hint}")
            return None
        if len(pieces) != count:
            self.error(at, owner, f"{label}: expected {count} number"
                       f"{'s' if count > 1 else ''} separated by spaces, got {len(pieces)} "
                       f"in {attr}={shown!r}")
            return None
        vals = [float(p) for p in pieces]
        if not all(math.isfinite(v) for v in vals):
            self.error(at, owner, f"{label}: {attr}={shown!r} is not a finite number")
            return None
        return vals

    def number(self, el, attr, default, owner, label, optional=False) -> float | None:
        v = self.numbers(el, attr, 1, default, owner, label, optional)
        return None if v is None else v[0]

    def origin(self, el: _Element | None, owner: str, label: str,
               snaps: Snaps | None) -> np.ndarray:
        T = np.eye(4)
        if el is None:
            return T
        xyz = self.numbers(el, "xyz", 3, "0 0 0", owner, f"{label} xyz")
        rpy = self.numbers(el, "rpy", 3, "0 0 0", owner, f"{label} rpy")
        if xyz is not None:
            T[:3, 3] = xyz
        if rpy is not None:
            texts = el.get("rpy", "0 0 0").split()
            T[:3, :3] = _rpy(*[_snap_angle(v, snaps, t) for v, t in zip(rpy, texts)])
        return T


def _pos(el: _Element) -> tuple[int, int]:
    return el.line, el.col


def _root(path) -> tuple[_Element, _Source]:
    root, source = _read_xml(path)
    if root.tag != "robot":
        raise _err(path, "urdf", f"the root element is <{root.tag}>, not <robot>: not a URDF",
                   _pos(root))
    xacro = next((el for el in root.iter() if el.tag.startswith("xacro:")), None)
    if xacro is not None:
        raise _err(path, "urdf", f"<{xacro.tag}> is a xacro macro: expand the file first "
                   "(xacro FILE.urdf.xacro > FILE.urdf), then import the URDF", _pos(xacro))
    return root, source


def as_read(path: str | Path, literal_angles: bool = False) -> str:
    """The URDF's text with every rpy angle as import-urdf reads it (author-rounded
    multiples of pi/2 exact), the rest of the file unchanged: a reference for other tools
    (Pinocchio) on the same numbers."""
    root, source = _root(path)
    snaps = Snaps(literal=literal_angles)
    edits = []
    for el in root.iter():
        if el.tag == "origin" and el.get("rpy"):
            texts = el.get("rpy").split()
            if all(_NUMBER.match(t) for t in texts):
                snapped = [_snap_angle(float(t), snaps, t) for t in texts]
                if snapped == [float(t) for t in texts]:
                    continue
                new = " ".join(t if v == float(t) else repr(v) for t, v in zip(texts, snapped))
                span = source.attribute(el, "rpy")[1]
                if span[0] >= 0:
                    edits.append((span, new))
    text = source.text
    for (a, b), new in sorted(edits, reverse=True):
        text = text[:a] + new + text[b:]
    return text


def parse(path: str | Path, snaps: Snaps | None = None
          ) -> tuple[str, dict[str, Link], dict[str, Joint]]:
    """The robot's name, its links and joints by name. Raises :class:`URDFError` with
    every problem of the file, each at its line and column."""
    root, source = _root(path)
    rd = _Reader(source)
    robot = root.get("name") or Path(path).stem
    links: dict[str, Link] = {}
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            rd.error(_pos(el), "link", "no name")
            continue
        if name in links:
            rd.error(_pos(el), f"link {name}", f"defined twice (first on line "
                     f"{links[name].where['link'][0]})")
            continue
        link = Link(name, where={"link": _pos(el)})
        links[name] = link
        inertial = el.find("inertial")
        if inertial is None:
            continue
        owner = f"link {name}"
        link.where["inertial"] = _pos(inertial)
        mass = inertial.find("mass")
        inertia = inertial.find("inertia")
        if mass is None:
            rd.error(_pos(inertial), owner, "inertial: no <mass value=\"..\"/> (urdfdom "
                     "drops such an <inertial>; give the link's mass)")
        else:
            link.where["mass"] = _pos(mass)
            m = rd.number(mass, "value", None, owner, "inertial mass")
            if m is not None and m < 0:
                rd.error(source.attribute(mass, "value")[0], owner,
                         f"inertial mass: {m:g} is negative (a mass is positive, or 0 for a "
                         "massless link)")
            elif m is not None:
                link.mass = m
        link.com = rd.origin(inertial.find("origin"), owner, "inertial origin", snaps)
        if inertia is None:
            rd.error(_pos(inertial), owner, "inertial: no <inertia ixx=\"..\" .. izz=\"..\"/>")
            link.mass = None
            continue
        link.where["inertia"] = _pos(inertia)
        g = {k: rd.number(inertia, k, None, owner, f"inertial inertia {k}")
             for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        if any(v is None for v in g.values()):
            continue
        link.inertia = np.array([[g["ixx"], g["ixy"], g["ixz"]],
                                 [g["ixy"], g["iyy"], g["iyz"]],
                                 [g["ixz"], g["iyz"], g["izz"]]])
    if not links and not rd.problems:
        raise _err(path, f"robot {robot}", "no links: a URDF lists its <link> elements "
                   "and the <joint> elements between them", _pos(root))
    joints: dict[str, Joint] = {}
    for el in root.findall("joint"):
        j = _joint(rd, el, links, joints, snaps)
        if j is not None:
            joints[j.name] = j
    if not rd.problems:
        _check_tree(rd, links, joints)
    if rd.problems:
        raise URDFError(rd.problems)
    return robot, links, joints


def _joint(rd: _Reader, el: _Element, links: dict, joints: dict, snaps) -> Joint | None:
    name = el.get("name")
    if not name:
        rd.error(_pos(el), "joint", "no name")
        return None
    owner = f"joint {name}"
    if name in joints:
        rd.error(_pos(el), owner, f"defined twice (first on line {joints[name].where['joint'][0]})")
        return None
    kind = el.get("type")
    if kind not in JOINT_TYPES:
        rd.error(rd.source.attribute(el, "type")[0], owner,
                 "no type" if kind is None else f"unknown type {kind!r} (URDF's are "
                 f"{', '.join(JOINT_TYPES)})")
        return None
    ends = {}
    for key in ("parent", "child"):
        e = el.find(key)
        if e is None or not e.get("link"):
            rd.error(_pos(e if e is not None else el), owner, f"no <{key} link=\"..\"/>")
        elif e.get("link") not in links:
            rd.error(rd.source.attribute(e, "link")[0], owner,
                     f"{key} link {e.get('link')!r} is not a <link> of the file")
        else:
            ends[key] = e.get("link")
    j = Joint(name=name, type=kind, parent=ends.get("parent", ""), child=ends.get("child", ""),
              origin=rd.origin(el.find("origin"), owner, "origin", snaps),
              axis=np.array([1.0, 0.0, 0.0]), where={"joint": _pos(el)})
    for key in ("origin", "axis", "limit", "dynamics", "mimic"):
        if el.find(key) is not None:
            j.where[key] = _pos(el.find(key))
    axis = el.find("axis")
    if kind in ("revolute", "continuous", "prismatic", "planar") and axis is not None:
        a = rd.numbers(axis, "xyz", 3, "1 0 0", owner, "axis xyz")
        if a is not None:
            if np.linalg.norm(a) == 0:
                rd.error(rd.source.attribute(axis, "xyz")[0], owner,
                         f"axis xyz={axis.get('xyz')!r} has no direction: give the unit "
                         "vector of the joint axis in the child link's frame")
            else:
                j.axis = np.array(a)
    limit = el.find("limit")
    if limit is not None:
        j.lower = rd.number(limit, "lower", None, owner, "limit lower", optional=True)
        j.upper = rd.number(limit, "upper", None, owner, "limit upper", optional=True)
        j.velocity = rd.number(limit, "velocity", None, owner, "limit velocity", optional=True)
        j.effort = rd.number(limit, "effort", None, owner, "limit effort", optional=True)
    dyn = el.find("dynamics")
    if dyn is not None:
        j.damping = rd.number(dyn, "damping", "0", owner, "dynamics damping") or 0.0
        j.friction = rd.number(dyn, "friction", "0", owner, "dynamics friction") or 0.0
    mimic = el.find("mimic")
    if mimic is not None:
        j.mimic = mimic.get("joint")
    extra = el.find("symgen")  # written by export-urdf; other URDF readers ignore it
    if extra is not None:
        j.where["symgen"] = _pos(extra)
        if extra.get("rotor_inertia"):
            j.rotor_inertia = rd.number(extra, "rotor_inertia", None, owner,
                                        "symgen rotor_inertia") or 0.0
        if extra.get("ka"):
            j.ka = rd.number(extra, "ka", None, owner, "symgen ka")
        for key in ("gamma", "b"):
            if extra.get(key):
                v = rd.number(extra, key, None, owner, f"symgen {key}")
                if v is not None:
                    j.hints[key] = v
    return j


def _check_tree(rd: _Reader, links: dict, joints: dict) -> None:
    """Each link moved by one joint at most, and no loop of joints (URDF describes trees)."""
    by_child: dict[str, Joint] = {}
    for j in joints.values():
        if j.child in by_child:
            first = by_child[j.child]
            rd.error(j.where["joint"], f"joint {j.name}", f"link {j.child} is already the child "
                     f"of joint {first.name} (line {first.where['joint'][0]}): a URDF is a "
                     "tree, each link has one parent")
        else:
            by_child[j.child] = j
    if rd.problems:
        return
    for j in joints.values():
        seen, link = [], j.child
        while link in by_child and link not in seen:
            seen.append(link)
            link = by_child[link].parent
        if link in seen and link == j.child:
            loop = [by_child[n].name for n in seen]
            rd.error(j.where["joint"], f"joint {j.name}", "the joints "
                     f"{', '.join(loop)} form a loop: a URDF is a tree")
            return
