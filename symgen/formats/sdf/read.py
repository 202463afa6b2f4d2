"""Reading an SDF file (SDFormat 1.0 to 1.11): the links (pose, mass, centre of mass,
inertia) and joints (type, parent, child, pose, axes, limits, dynamics) of its model, every
element with its line and column, every pose resolved into the model frame.

The XML is read by the URDF reader's expat parser (``formats/urdf/read.py``: element names
as written, positions of elements and of their text). Poses follow the SDFormat
specification of the file's version (``<sdf version="...">``):

- a ``<link>``'s pose is relative to the model frame, a ``<joint>``'s to its child link,
  a ``<frame>``'s to the frame it is ``attached_to`` (the model frame by default), an
  ``<inertial>``'s to its link; ``relative_to`` (1.7 and later) names another frame of
  the model (a link, a joint, a ``<frame>``, ``__model__``), and ``frame`` (1.5, 1.6) is
  read as ``relative_to``, as libsdformat's conversion to 1.7 does;
- a joint axis ``<xyz>`` is in the joint frame, unless ``expressed_in`` names another frame
  (1.7 and later), ``<use_parent_model_frame>true`` says the model frame (1.5, 1.6), or the
  version is 1.4 or older (the model frame);
- a pose is ``x y z roll pitch yaw`` (radians; ``degrees="true"`` in 1.9 and later), or
  ``x y z qx qy qz qw`` with ``rotation_format="quat_xyzw"`` (1.9 and later); roll, pitch
  and yaw compose as URDF's (R = Rz(yaw) Ry(pitch) Rx(roll)).

Joint types: revolute, continuous, prismatic, fixed, ball, universal and revolute2 are
read; gearbox and screw (joints that couple two motions) and anything else are refused at
the joint's line, as is a nested ``<model>``, an ``<include>``, a pose naming an unknown
frame or a cycle of ``relative_to``, and every malformed number (not a number, a wrong
count, NaN or infinity, a negative mass, a zero axis). Authors' rounded angles (1.5708)
are read as the multiples of pi/2 they stand for, as for a URDF (``urdf/read.py``,
``Snaps``), unless ``literal``. Problems are :class:`SDFError` lines ``FILE:LINE:COL:
joint NAME: ...``, all of a file's at once.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...description.errors import Problem
from ..urdf import read as U
from ..urdf.read import URDFError

SDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "ball", "universal",
                   "revolute2", "gearbox", "screw")
# |limit| at or above this is SDF's default (+-1e16): no limit
NO_LIMIT = 1e15


class SDFError(URDFError):
    """A problem of an SDF file (a ``URDFError``: the command line reports both alike)."""


@dataclass
class SdfLink:
    name: str
    X: np.ndarray  # the link frame in the model frame
    mass: float | None = None
    com: np.ndarray = field(default_factory=lambda: np.eye(4))  # inertial frame in the link's
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # about the com
    where: dict[str, tuple[int, int]] = field(default_factory=dict)


@dataclass
class SdfJoint:
    name: str
    type: str
    parent: str  # a link, or "world"
    child: str
    X: np.ndarray  # the joint frame in the model frame (at the file's configuration)
    axes: list[np.ndarray]  # unit axes in the joint frame (0, 1 or 2 given by the file)
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None
    damping: float = 0.0
    friction: float = 0.0
    stiffness: float = 0.0  # <spring_stiffness>
    where: dict[str, tuple[int, int]] = field(default_factory=dict)


@dataclass
class SdfModel:
    name: str
    version: tuple[int, int]
    links: dict[str, SdfLink]
    joints: dict[str, SdfJoint]  # in the file's order
    where: tuple[int, int] = (1, 1)
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))  # the model's in the world


def _version(text: str | None) -> tuple[int, int] | None:
    m = re.fullmatch(r"\s*(\d+)\.(\d+)\s*", text or "")
    return (int(m.group(1)), int(m.group(2))) if m else None


class _Values:
    """Numbers read from element text, every problem collected with its position."""

    def __init__(self, source, version):
        self.source, self.version = source, version
        self.problems: list[Problem] = []

    def error(self, at, what: str, message: str) -> None:
        self.problems.append(Problem(self.source.path, at[0], at[1], what, message))

    @staticmethod
    def at(el) -> tuple[int, int]:
        return el.text_at or (el.line, el.col)

    def numbers(self, el, owner: str, label: str, counts=(1,)) -> list[float] | None:
        text = el.text.strip()
        pieces = text.split()
        shown = text if len(text) <= 60 else text[:57] + "..."
        bad = [p for p in pieces if not U._NUMBER.match(p)]
        if bad:
            self.error(self.at(el), owner, f"{label}: {bad[0]!r} is not a number"
                       + (f" in {shown!r}" if len(pieces) > 1 else ""))
            return None
        if len(pieces) not in counts:
            want = " or ".join(str(c) for c in counts)
            self.error(self.at(el), owner, f"{label}: expected {want} number"
                       f"{'s' if max(counts) > 1 else ''} separated by spaces, got "
                       f"{len(pieces)} in {shown!r}")
            return None
        vals = [float(p) for p in pieces]
        if not all(math.isfinite(v) for v in vals):
            self.error(self.at(el), owner, f"{label}: {shown!r} is not a finite number")
            return None
        return vals

    def number(self, el, owner, label, default=None) -> float | None:
        if el is None:
            return default
        v = self.numbers(el, owner, label)
        return None if v is None else v[0]

    def pose(self, el, owner: str, snaps) -> np.ndarray | None:
        """The pose's transform (relative to whatever frame it is relative to)."""
        T = np.eye(4)
        if el is None:
            return T
        fmt = el.get("rotation_format", "euler_rpy") if self.version >= (1, 9) else "euler_rpy"
        if fmt not in ("euler_rpy", "quat_xyzw"):
            self.error((el.line, el.col), owner, f"pose: rotation_format {fmt!r} is not "
                       "euler_rpy or quat_xyzw")
            return None
        if not el.text.strip():
            return T
        vals = self.numbers(el, owner, "pose", (7,) if fmt == "quat_xyzw" else (6,))
        if vals is None:
            return None
        T[:3, 3] = vals[:3]
        if fmt == "quat_xyzw":
            x, y, z, w = vals[3:]
            n = math.sqrt(x * x + y * y + z * z + w * w)
            if n == 0:
                self.error(self.at(el), owner, "pose: the quaternion is zero")
                return None
            x, y, z, w = x / n, y / n, z / n, w / n
            T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
            return T
        degrees = self.version >= (1, 9) and el.get("degrees", "false").strip() in ("true", "1")
        texts = el.text.split()[3:]
        angles = []
        for v, t in zip(vals[3:], texts):
            angles.append(math.radians(v) if degrees else U._snap_angle(v, snaps, t))
        T[:3, :3] = U._rpy(*angles)
        return T


def _relative_to(el, version) -> str:
    """The frame a pose element names (``relative_to``, or 1.5/1.6's ``frame``)."""
    if el is None:
        return ""
    name = el.get("relative_to") if version >= (1, 7) else el.get("frame")
    return (name or "").strip()


def parse(path: str | Path, snaps: U.Snaps | None = None, model: str | None = None
          ) -> SdfModel:
    """The model of the file (``model``: its name, when a ``<world>`` holds several), its
    poses resolved into the model frame. Raises :class:`SDFError` with every problem."""
    root, source = U._read_xml(path, "sdf")

    def err(at, what, message):
        return SDFError([Problem(source.path, at[0], at[1], what, message)])

    if root.tag != "sdf":
        raise err((root.line, root.col), "sdf", f"the root element is <{root.tag}>, not "
                  "<sdf>: not an SDF file" + (" (a URDF: use import-urdf)"
                                              if root.tag == "robot" else ""))
    version = _version(root.get("version"))
    if version is None:
        raise err((root.line, root.col), "sdf", f"version {root.get('version')!r}: expected "
                  "<sdf version=\"1.x\"> (the poses' meaning depends on it)")
    if version > (1, 11) or version[0] != 1:
        raise err(source.attribute(root, "version")[0], "sdf", f"version "
                  f"{root.get('version')}: SDFormat 1.0 to 1.11 are read")
    models = root.findall("model")
    for w in root.findall("world"):
        models += w.findall("model")
        inc = w.find("include")
        if inc is not None:
            raise err((inc.line, inc.col), "sdf", "<include>: the model is in another file; "
                      "import that file")
    inc = root.find("include")
    if inc is not None:
        raise err((inc.line, inc.col), "sdf", "<include>: the model is in another file; "
                  "import that file")
    if not models:
        raise err((root.line, root.col), "sdf", "no <model>: nothing to import")
    if model is not None:
        chosen = [m for m in models if m.get("name") == model]
        if not chosen:
            raise err((root.line, root.col), "--model", f"no model named {model!r} (the "
                      f"file's: {', '.join(str(m.get('name')) for m in models)})")
        mel = chosen[0]
    elif len(models) > 1:
        raise err((models[1].line, models[1].col), "sdf", "several models ("
                  + ", ".join(str(m.get("name")) for m in models) + "): import one (--model)")
    else:
        mel = models[0]
    return _model(mel, source, version, snaps, err)


def _model(mel, source, version, snaps, err) -> SdfModel:
    rd = _Values(source, version)
    name = mel.get("name") or Path(source.path).stem
    for el in mel.children:
        if el.tag in ("model", "include"):
            raise err((el.line, el.col), f"model {name}", f"a nested <{el.tag}>: import the "
                      "model it holds on its own (nested models are not read)")
    # every named frame of the model: (kind, element, default frame it is relative to)
    frames: dict[str, tuple[str, object]] = {}
    for el in mel.children:
        if el.tag not in ("link", "joint", "frame"):
            continue
        fname = el.get("name")
        owner = el.tag
        if not fname:
            rd.error((el.line, el.col), owner, "no name")
            continue
        if fname in frames or fname in ("world", "__model__"):
            first = frames.get(fname)
            rd.error((el.line, el.col), f"{owner} {fname}", "the name is already taken"
                     + (f" (line {first[1].line})" if first else " (a reserved frame name)"))
            continue
        frames[fname] = (owner, el)
    if rd.problems:
        raise SDFError(rd.problems)
    resolved: dict[str, np.ndarray | None] = {"__model__": np.eye(4), "": np.eye(4)}
    visiting: list[str] = []

    def child_of(el) -> str:
        c = el.find("child")
        return c.text.strip() if c is not None else ""

    def resolve(fname: str, used_at) -> np.ndarray | None:
        """The frame's pose in the model frame (None after reporting a problem)."""
        if fname in resolved:
            return resolved[fname]
        if fname == "world":
            rd.error(used_at, "pose", "relative_to 'world': a model's poses are relative to "
                     "its own frames (the world's is outside the model)")
            return None
        if fname not in frames:
            rd.error(used_at, "pose", f"relative_to {fname!r}: no link, joint or frame of "
                     "that name in the model")
            return None
        if fname in visiting:
            rd.error(used_at, "pose", "relative_to makes a cycle: "
                     + " -> ".join(visiting[visiting.index(fname):] + [fname]))
            return None
        kind, el = frames[fname]
        visiting.append(fname)
        pel = el.find("pose")
        rel = _relative_to(pel, version)
        if not rel:  # the default frame of each element
            if kind == "joint":
                rel = child_of(el)
            elif kind == "frame":
                rel = (el.get("attached_to") or "").strip() if version >= (1, 7) else ""
            if rel == fname:
                rel = ""
        at = (pel.line, pel.col) if pel is not None else (el.line, el.col)
        base = resolve(rel, at) if rel else np.eye(4)
        local = rd.pose(pel, f"{kind} {fname}", snaps)
        visiting.pop()
        out = None if base is None or local is None else base @ local
        resolved[fname] = out
        return out

    links: dict[str, SdfLink] = {}
    for lname, (kind, el) in frames.items():
        if kind != "link":
            continue
        X = resolve(lname, (el.line, el.col))
        link = SdfLink(lname, X if X is not None else np.eye(4), where={"link": (el.line,
                                                                                 el.col)})
        links[lname] = link
        inertial = el.find("inertial")
        if inertial is None:
            continue
        owner = f"link {lname}"
        link.where["inertial"] = (inertial.line, inertial.col)
        pel = inertial.find("pose")
        rel = _relative_to(pel, version)
        if rel and rel != lname:
            rd.error((pel.line, pel.col), owner, f"inertial pose relative_to {rel!r}: an "
                     "inertial's pose is read in its own link's frame only")
        com = rd.pose(pel, owner, snaps)
        mass = inertial.find("mass")
        inertia = inertial.find("inertia")
        if mass is None:
            rd.error((inertial.line, inertial.col), owner, "inertial: no <mass> (SDF's "
                     "default of 1 kg is a placeholder; give the link's mass)")
            continue
        link.where["mass"] = (mass.line, mass.col)
        m = rd.number(mass, owner, "inertial mass")
        if m is not None and m < 0:
            rd.error(rd.at(mass), owner, f"inertial mass: {m:g} is negative (a mass is "
                     "positive, or 0 for a massless link)")
            m = None
        if inertia is None:
            rd.error((inertial.line, inertial.col), owner, "inertial: no <inertia> (SDF's "
                     "default, 1 kg m^2 about each axis, is a placeholder; give ixx..izz)")
            continue
        link.where["inertia"] = (inertia.line, inertia.col)
        g = {}
        for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            e = inertia.find(k)
            if e is None and k in ("ixx", "iyy", "izz"):
                rd.error((inertia.line, inertia.col), owner, f"inertial inertia: no <{k}> "
                         "(SDF's default of 1 is a placeholder)")
                g[k] = None
            else:
                g[k] = rd.number(e, owner, f"inertial inertia {k}", 0.0)
        if m is None or com is None or any(v is None for v in g.values()):
            continue
        link.mass, link.com = m, com
        link.inertia = np.array([[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]],
                                 [g["ixz"], g["iyz"], g["izz"]]])
    joints: dict[str, SdfJoint] = {}
    for jname, (kind, el) in frames.items():
        if kind == "joint":
            j = _joint(rd, el, jname, links, frames, resolve, version, snaps)
            if j is not None:
                joints[jname] = j
    if not links and not rd.problems:
        raise err((mel.line, mel.col), f"model {name}", "no links: nothing to import")
    mpose = rd.pose(mel.find("pose"), f"model {name}", snaps)
    if rd.problems:
        raise SDFError(rd.problems)
    return SdfModel(name, version, links, joints, (mel.line, mel.col), mpose)


def _joint(rd: _Values, el, name: str, links, frames, resolve, version, snaps
           ) -> SdfJoint | None:
    owner = f"joint {name}"
    kind = (el.get("type") or "").strip()
    if kind not in SDF_JOINT_TYPES:
        rd.error(rd.source.attribute(el, "type")[0], owner,
                 "no type" if not kind else f"unknown type {kind!r} (SDF's are "
                 f"{', '.join(SDF_JOINT_TYPES)})")
        return None
    ends = {}
    for key in ("parent", "child"):
        e = el.find(key)
        text = e.text.strip() if e is not None else ""
        if not text:
            rd.error((e or el).line and ((e.line, e.col) if e is not None else (el.line, el.col)),
                     owner, f"no <{key}>")
        elif text == "world" and key == "parent":
            ends[key] = text
        elif text not in links:
            what = "a <frame>, not a link" if text in frames else "not a <link> of the model"
            rd.error(rd.at(e), owner, f"{key} {text!r} is {what}")
        else:
            ends[key] = text
    if len(ends) < 2:
        return None
    if ends["parent"] == ends["child"]:
        rd.error(rd.at(el.find("child")), owner, f"parent and child are both {ends['child']!r}")
        return None
    X = resolve(name, (el.line, el.col))
    j = SdfJoint(name, kind, ends["parent"], ends["child"],
                 X if X is not None else np.eye(4), [], where={"joint": (el.line, el.col)})
    for tag, idx in (("axis", 0), ("axis2", 1)):
        ax = el.find(tag)
        if ax is None:
            continue
        j.where[tag] = (ax.line, ax.col)
        xyz = ax.find("xyz")
        a = np.array([0.0, 0.0, 1.0])
        if xyz is not None:
            vals = rd.numbers(xyz, owner, f"{tag} xyz", (3,))
            if vals is None:
                continue
            a = np.array(vals)
            if np.linalg.norm(a) == 0:
                rd.error(rd.at(xyz), owner, f"{tag} xyz {xyz.text.strip()!r} has no "
                         "direction: give the unit vector of the joint axis")
                continue
            # the frame the axis is written in
            frame_R = None
            if version < (1, 5):
                frame_R = np.eye(3)  # SDF 1.4: the parent model frame
            elif version < (1, 7):
                upm = ax.find("use_parent_model_frame")
                if upm is not None and upm.text.strip() in ("true", "1"):
                    frame_R = np.eye(3)
            else:
                exp = (xyz.get("expressed_in") or "").strip()
                if exp == "__model__":
                    frame_R = np.eye(3)
                elif exp:
                    F = resolve(exp, rd.source.attribute(xyz, "expressed_in")[0])
                    frame_R = F[:3, :3] if F is not None else None
                    if F is None:
                        continue
            if frame_R is not None:  # into the joint frame
                a = j.X[:3, :3].T @ (frame_R @ a)
        a = a / np.linalg.norm(a)
        while len(j.axes) < idx:
            j.axes.append(np.array([0.0, 0.0, 1.0]))
        j.axes.append(a)
        if idx == 0:
            lim = ax.find("limit")
            if lim is not None:
                j.where["limit"] = (lim.line, lim.col)
                lo = rd.number(lim.find("lower"), owner, "axis limit lower")
                hi = rd.number(lim.find("upper"), owner, "axis limit upper")
                j.lower = lo if lo is not None and abs(lo) < NO_LIMIT else None
                j.upper = hi if hi is not None and abs(hi) < NO_LIMIT else None
                v = rd.number(lim.find("velocity"), owner, "axis limit velocity")
                j.velocity = v if v is not None and v > 0 else None
                e = rd.number(lim.find("effort"), owner, "axis limit effort")
                j.effort = e if e is not None and e >= 0 else None
            dyn = ax.find("dynamics")
            if dyn is not None:
                j.where["dynamics"] = (dyn.line, dyn.col)
                j.damping = rd.number(dyn.find("damping"), owner, "axis dynamics damping",
                                      0.0) or 0.0
                j.friction = rd.number(dyn.find("friction"), owner, "axis dynamics friction",
                                       0.0) or 0.0
                j.stiffness = rd.number(dyn.find("spring_stiffness"), owner,
                                        "axis dynamics spring_stiffness", 0.0) or 0.0
    if kind in ("revolute", "continuous", "prismatic", "gearbox", "screw") and not j.axes:
        j.axes = [np.array([0.0, 0.0, 1.0])]  # the default <xyz>
    if kind in ("universal", "revolute2") and len(j.axes) < 2:
        rd.error((el.line, el.col), owner, f"a {kind} joint needs <axis> and <axis2>")
        return None
    return j


def as_read(path: str | Path, literal_angles: bool = False) -> str:
    """The SDF's text with every pose angle as import-sdf reads it (author-rounded
    multiples of pi/2 exact), the rest of the file unchanged: a reference for other tools
    on the same numbers."""
    root, source = U._read_xml(path, "sdf")
    snaps = U.Snaps(literal=literal_angles)
    edits = []
    version = _version(root.get("version")) or (1, 7)
    for el in root.iter():
        if el.tag != "pose" or not el.text.strip() or el.text_at is None:
            continue
        if version >= (1, 9) and (el.get("rotation_format", "euler_rpy") != "euler_rpy"
                                  or el.get("degrees", "false").strip() in ("true", "1")):
            continue
        texts = el.text.split()
        if len(texts) != 6 or not all(U._NUMBER.match(t) for t in texts):
            continue
        snapped = [U._snap_angle(float(t), snaps, t) for t in texts[3:]]
        if snapped == [float(t) for t in texts[3:]]:
            continue
        new = " ".join(texts[:3] + [t if v == float(t) else repr(v)
                                    for t, v in zip(texts[3:], snapped)])
        start = source.offset(*el.text_at)
        end = source.text.find("<", start)
        edits.append(((start, end), new + source.text[start:end][len(el.text.strip()):]))
    text = source.text
    for (a, b), new in sorted(edits, reverse=True):
        text = text[:a] + new + text[b:]
    return text
