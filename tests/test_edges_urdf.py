"""Issue 28, sections 3, 4 and 5: real URDFs and users' mistakes through ``symgen
import-urdf``, and the export -> import round trip.

Every URDF here is a small hand-written file in tests/urdf_cases/ (arm3.urdf, a three-joint
arm, and one copy of it per defect, its line numbers unchanged); a few checks run on
example-robot-data's own files when it is installed. The command runs in a subprocess from
a temporary folder holding a copy of the file, so that messages are seen as a user sees them
and name the file as the user gave it. References are Pinocchio's reading of the same URDF
and numpy products of the table's elementary transforms (tests/helpers/edges.py), never
symgen's output."""

from __future__ import annotations

import re
import shutil
import site
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
import yaml
from helpers.edges import (
    CASES,
    ROOT,
    assert_clean_refusal,
    module_of,
    pinocchio_of,
    symgen_cli,
    table_poses_match_urdf,
)

import symgen

pin = pytest.importorskip("pinocchio")


def _erd() -> Path | None:
    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    return None


ERD = _erd()
needs_erd = pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")


def _here(tmp_path: Path, case: str) -> str:
    """Copy tests/urdf_cases/CASE into tmp_path; the name to give on the command line."""
    shutil.copy(CASES / case, tmp_path / case)
    return case


def _line_of(case: str, fragment: str) -> int:
    """The 1-based line of the fixture holding ``fragment`` (fixtures checked, not trusted)."""
    lines = (CASES / case).read_text().splitlines()
    hits = [k + 1 for k, line in enumerate(lines) if fragment in line]
    assert len(hits) == 1, (case, fragment, hits)
    return hits[0]


def _lines_at(text: str, case: str, line: int) -> list[str]:
    """The message lines that start with CASE:LINE: (a column may follow)."""
    pat = re.compile(rf"^(note: |warning: )?{re.escape(case)}:{line}:(\d+:)? ")
    return [ln for ln in text.splitlines() if pat.search(ln)]


# --- section 3: every malformed value named at its own line ---------------------------------

MALFORMED = [
    # (fixture, fragment on the bad line, element named, attribute named)
    ("mass_word.urdf", 'value="four"', "link link2", "mass"),
    ("xyz_word.urdf", 'xyz="0.0 zero 0.0"', "joint joint3", "xyz"),
    ("xyz_two.urdf", 'xyz="0.0 0.0"', "joint joint3", "xyz"),
    ("ixx_word.urdf", 'ixx="abc"', "link link2", "ixx"),
    ("lower_word.urdf", 'lower="low"', "joint joint3", "lower"),
    ("damping_word.urdf", 'damping="x"', "joint joint3", "damping"),
    ("rpy_comma.urdf", 'rpy="1.5707963, 1.3089969 1.5707963"', "joint joint3", "rpy"),
]


@pytest.mark.parametrize("case,fragment,element,attribute", MALFORMED,
                         ids=[c[0].removesuffix(".urdf") for c in MALFORMED])
def test_malformed_value_is_named_at_its_line(case, fragment, element, attribute, tmp_path):
    """Issue 28 §3 'Tracebacks': a value that is no number (or the wrong count of numbers,
    or a comma between them: urdfdom refuses those too) is ``FILE.urdf:LINE: joint NAME:
    ... ATTRIBUTE ...``, exit 2, no traceback, no table written."""
    name = _here(tmp_path, case)
    line = _line_of(case, fragment)
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    at = _lines_at(res.err, name, line)
    assert at, f"no message at {name}:{line}:\n{res.err}"
    assert any(element in ln and attribute in ln for ln in at), res.err
    assert not (tmp_path / "out.yaml").exists()


def test_inertial_without_mass_is_named_at_its_line(tmp_path):
    """An <inertial> with no <mass> (today an AttributeError traceback)."""
    case = "no_mass.urdf"
    name = _here(tmp_path, case)
    lines = (CASES / case).read_text().splitlines()
    line = 19  # link2's <inertial>; its <mass> line (21) is blank in this copy
    assert "<inertial>" in lines[line - 1] and lines[20] == "" and "link2" in lines[17]
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    at = _lines_at(res.err, name, line)
    assert any("link link2" in ln and "mass" in ln for ln in at), res.err
    assert not (tmp_path / "out.yaml").exists()


@pytest.mark.parametrize("case,fragment,element,word", [
    ("axis_zero.urdf", '<axis xyz="0 0 0"/>', "joint joint3", "axis"),
    ("mass_nan.urdf", 'value="nan"', "link link2", "mass"),
    ("mass_negative.urdf", 'value="-2.0"', "link link2", "mass"),
], ids=["axis_zero", "mass_nan", "mass_negative"])
def test_bad_physics_is_named_in_the_urdf_not_the_unwritten_table(case, fragment, element,
                                                                   word, tmp_path):
    """Issue 28 §3 'Wrong place named': today a zero axis comes out as
    ``out.yaml:49:22: E[2][3]: nan`` and a NaN or negative mass as ``frames[2].inertia.M``
    of the table that was never written. The message names the URDF element and line."""
    name = _here(tmp_path, case)
    line = _line_of(case, fragment)
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    assert "out.yaml" not in res.err and "frames[" not in res.err, res.err
    at = _lines_at(res.err, name, line)
    assert any(element in ln and word in ln for ln in at), res.err
    assert not (tmp_path / "out.yaml").exists()


# --- vendor inertias outside the triangle inequality ----------------------------------------

def test_vendor_inertia_outside_triangle_inequality_imports_with_a_warning(tmp_path):
    """Issue 28 §3: link2 carries the principal moments of a public xArm6 URDF's link3
    (0.00202 + 0.00430 < 0.00731). Pinocchio reads the file; import-urdf imports it, with a
    warning naming the URDF's link and line, and the table it writes loads (the numbers
    are the vendor's: mass 2, XX about O_j from the file)."""
    case = "triangle.urdf"
    name = _here(tmp_path, case)
    line = _line_of(case, 'ixx="0.00202"')
    model = pinocchio_of(CASES / case)  # Pinocchio reads it
    assert abs(model.inertias[model.getJointId("joint2")].mass - 2.0) < 1e-15
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert "Traceback" not in res.text
    assert res.rc == 0, res.text
    warned = [ln for ln in res.err.splitlines() if "link2" in ln and "triangle" in ln]
    assert warned, res.err
    assert any(re.search(rf"{re.escape(name)}:({line}|18|19):", ln) for ln in warned), warned
    robot = symgen.load(tmp_path / "out.yaml")
    masses = sorted(float(f.inertia["M"]) for f in robot.frames)
    assert masses == [1.0, 2.0, 3.0]


def test_strict_import_keeps_the_triangle_refusal_at_the_urdf_line(tmp_path):
    """``import-urdf --strict``: the same file refused, exit 2, the message naming the URDF
    (file:line, link2), not the YAML that was never written."""
    case = "triangle.urdf"
    name = _here(tmp_path, case)
    line = _line_of(case, 'ixx="0.00202"')
    res = symgen_cli("import-urdf", name, "--strict", "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    assert "out.yaml" not in res.err, res.err
    assert any("link2" in ln and "triangle" in ln
               for ln in _lines_at(res.err, name, line) + _lines_at(res.err, name, 18)
               + _lines_at(res.err, name, 19)), res.err
    assert not (tmp_path / "out.yaml").exists()


def test_hand_written_table_outside_triangle_inequality_is_still_refused():
    """The refusal stays for hand-written tables (guard for the fix above; passes today)."""
    with pytest.raises(symgen.TableError, match="triangle inequality"):
        symgen.load(ROOT / "tests" / "bad_tables" / "inertia_triangle.yaml")


# --- "internal error, please report it" -----------------------------------------------------

def test_axes_meeting_far_away_import_or_say_which_joint(tmp_path):
    """Issue 28 §3: joint2 turned by rpy="1.57075" (4.6e-5 rad short of pi/2, as in a
    public quadruped's URDF) makes axes 1 and 2 meet about 2.5 km away; today the import
    self-check fails at 9.1e-10 with 'internal error, please report it'. Either the table
    reproduces the URDF (tool pose against Pinocchio to 1e-9), or the message names the
    joint and says what to do; never 'internal error'."""
    case = "near_half_pi.urdf"
    name = _here(tmp_path, case)
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert "Traceback" not in res.text
    assert "internal error" not in res.text, res.text
    if res.rc == 0:
        robot = symgen.load(tmp_path / "out.yaml")
        table_poses_match_urdf(robot, CASES / case, "tool", atol=1e-9)
    else:
        assert_clean_refusal(res)
        assert "joint2" in res.err or "joint1" in res.err, res.err


@needs_erd
def test_icub_with_literal_angles_imports_or_says_which_joint(tmp_path):
    """Issue 28 §3: the iCub with --literal-angles fails today with 'the frames built for
    this tree reproduce its poses only to 2.0e-06: internal error, please report it'."""
    urdf = ERD / "icub_description" / "robots" / "icub.urdf"
    res = symgen_cli("import-urdf", urdf, "--floating", "--literal-angles", "-o", "icub.yaml",
                     cwd=tmp_path)
    assert "Traceback" not in res.text
    assert "internal error" not in res.text, res.text
    if res.rc == 0:
        robot = symgen.load(tmp_path / "icub.yaml")
        table_poses_match_urdf(robot, urdf, None, floating=True, atol=1e-9, samples=3)
    else:
        assert_clean_refusal(res)
        assert re.search(r"joint \S+", res.err), res.err


# --- files other tools read -----------------------------------------------------------------

def test_drake_collision_filter_groups_are_ignored_like_urdfdom(tmp_path):
    """Issue 28 §3: <drake:collision_filter_group> elements (prefix never declared) are
    refused today ('unbound prefix: line 62, column 2'); Pinocchio (urdfdom) reads the file.
    The import must give the very table of the same file without them."""
    case = "drake_filter_groups.urdf"
    assert pinocchio_of(CASES / case).nq == 3
    name = _here(tmp_path, case)
    base = _here(tmp_path, "arm3.urdf")
    res = symgen_cli("import-urdf", name, "--name", "arm3", "-o", "drake.yaml", cwd=tmp_path)
    assert "Traceback" not in res.text
    assert res.rc == 0, res.text
    ref = symgen_cli("import-urdf", base, "--name", "arm3", "-o", "arm3.yaml", cwd=tmp_path)
    assert ref.rc == 0, ref.text

    def body(path):
        data = yaml.safe_load(path.read_text())
        return {k: v for k, v in data.items() if k not in ("title", "source")}

    assert body(tmp_path / "drake.yaml") == body(tmp_path / "arm3.yaml")


# --- smaller ----------------------------------------------------------------------------------

def test_robot_without_links_says_so(tmp_path):
    """``<robot name="x"/>``: today 'urdf: several root links []: choose one with --base'."""
    name = _here(tmp_path, "empty_robot.urdf")
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    assert "several root links" not in res.err, res.err
    assert res.err.startswith(f"{name}:"), res.err
    assert re.search(r"\bno (<link>|links?)\b", res.err), res.err


def test_broken_xml_is_reported_at_its_line_and_column(tmp_path):
    """A broken tag at line 32, column 21 (1-based, as every symgen message): today
    'broken_tag.urdf:1:1: urdf: cannot read: not well-formed (invalid token): line 32,
    column 20' (expat's 0-based column inside the text, 1:1 in front)."""
    case = "broken_tag.urdf"
    name = _here(tmp_path, case)
    line = _line_of(case, '<link name="tool" </link>')
    col = (CASES / case).read_text().splitlines()[line - 1].index("</link>") + 1
    assert (line, col) == (32, 21)
    res = symgen_cli("import-urdf", name, "-o", "out.yaml", cwd=tmp_path)
    assert_clean_refusal(res)
    assert res.err.startswith(f"{name}:{line}:{col}:"), res.err


def test_build_given_a_urdf_does_not_print_the_file(tmp_path):
    """``symgen build arm3.urdf``: today one line of 2 000 characters quoting the whole
    file ('expected a mapping, got str '<?xml ...'). One short line naming the file."""
    name = _here(tmp_path, "arm3.urdf")
    res = symgen_cli("build", name, "-o", "gen", cwd=tmp_path)
    assert_clean_refusal(res)
    assert res.err.startswith(f"{name}:"), res.err
    assert len(res.err.strip().splitlines()) <= 2, res.err
    assert len(res.err) < 300, f"{len(res.err)} characters:\n{res.err}"
    assert "<inertia" not in res.err and "<robot" not in res.err
    assert not (tmp_path / "gen").exists()


@pytest.mark.parametrize("options", [["--tree"], ["--floating"],
                                     ["--tips", "foot_left,foot_right"]],
                         ids=["tree", "floating", "tips"])
def test_import_counts_joints_not_tip_frames(options, tmp_path):
    """legs.urdf: four revolute joints and two fixed feet. Today 'wrote out.yaml: 6 joints'
    (the feet's fixed frames counted as joints; ANYmal: '16 joints' for 12)."""
    name = _here(tmp_path, "legs.urdf")
    assert pinocchio_of(CASES / "legs.urdf").nq == 4
    res = symgen_cli("import-urdf", name, *options, "-o", "out.yaml", cwd=tmp_path)
    assert res.rc == 0, res.text
    robot = symgen.load(tmp_path / "out.yaml")
    assert robot.dof == 4 and sum(f.sigma == 2 for f in robot.frames) == 2
    assert re.search(r"\b4 joints\b", res.out), res.out
    assert not re.search(r"\b6 joints\b", res.out), res.out


@needs_erd
def test_anymal_import_says_twelve_joints(tmp_path):
    urdf = ERD / "anymal_b_simple_description" / "robots" / "anymal.urdf"
    res = symgen_cli("import-urdf", urdf, "--floating", "-o", "anymal.yaml", cwd=tmp_path)
    assert res.rc == 0, res.text
    assert symgen.load(tmp_path / "anymal.yaml").dof == 12
    assert re.search(r"\b12 joints\b", res.out), res.out


# --- section 5: export-urdf then import-urdf gives the same table ---------------------------

def _body(m: float, c, size) -> dict[str, float]:
    """A box of mass m, sides ``size``, centre of mass c in frame j: the table's inertia
    about O_j (parallel-axis theorem with first moments), physically consistent."""
    a, b, h = size
    Ic = np.diag([m * (b * b + h * h), m * (a * a + h * h), m * (a * a + b * b)]) / 12
    c = np.asarray(c, dtype=float)
    J = Ic + m * (c @ c * np.eye(3) - np.outer(c, c))
    return dict(XX=J[0, 0], XY=J[0, 1], XZ=J[0, 2], YY=J[1, 1], YZ=J[1, 2], ZZ=J[2, 2],
                MX=m * c[0], MY=m * c[1], MZ=m * c[2], M=m)


def _values_for(robot) -> dict[str, float]:
    """Numbers for every symbol export-urdf needs: lengths, inertial parameters, gravity."""
    rng = np.random.default_rng(5)
    values = {s.name: float(rng.uniform(0.2, 0.6)) for s in robot.parameters}
    for f in robot.frames:
        body = _body(float(rng.uniform(0.5, 4.0)), rng.uniform(-0.1, 0.1, 3),
                     rng.uniform(0.05, 0.3, 3))
        body.update(IA=float(rng.uniform(0, 0.05)), FS=float(rng.uniform(0, 0.3)),
                    FV=float(rng.uniform(0, 0.3)))
        for k, e in f.inertia.items():
            if isinstance(e, sp.Symbol):
                values[e.name] = float(body[k])
    for g in robot.gravity:
        for s in sp.sympify(g).free_symbols:
            values[s.name] = -9.81
    for k, e in robot.base_inertia.items():
        if isinstance(e, sp.Symbol):
            values[e.name] = 1.0 if k in ("XX", "YY", "ZZ", "M") else 0.0
    return values


def _numbers(robot, values: dict) -> dict:
    """The table as numbers: per frame ant, sigma, mu, gamma, b, alpha, d, the constant
    offset of theta (modulo 2 pi for a revolute joint) and of r, inertia, limits, kv, ka;
    Z and E (identity when absent), gravity, floating base and its inertia."""
    subs = {sp.Symbol(k, real=True): v for k, v in {**robot.constants, **values}.items()}

    def num(e, q=None):
        e = sp.sympify(e)
        if q is not None:
            e = e - q
        return float(e.subs(subs))

    def mat(m):
        return np.eye(4) if m is None else np.array(m.subs(subs), dtype=float)

    frames = []
    for f in robot.frames:
        frames.append(dict(
            ant=f.ant, sigma=f.sigma, mu=f.mu, gamma=num(f.gamma), b=num(f.b),
            alpha=num(f.alpha), d=num(f.d), theta=num(f.theta, f.q if f.sigma == 0 else None),
            r=num(f.r, f.q if f.sigma == 1 else None),
            inertia={k: num(v) for k, v in f.inertia.items()},
            limits=None if f.limits is None else tuple(map(float, f.limits)),
            kv=f.kv, ka=f.ka))
    return dict(frames=frames, Z=mat(robot.Z), E=mat(robot.E),
                gravity=[num(g) for g in robot.gravity], floating=robot.floating,
                base_inertia={k: num(v) for k, v in robot.base_inertia.items()})


def _differences(a: dict, b: dict, tol: float = 1e-9) -> list[str]:
    out = []
    if len(a["frames"]) != len(b["frames"]):
        out.append(f"{len(a['frames'])} frames -> {len(b['frames'])}")
    for j, (fa, fb) in enumerate(zip(a["frames"], b["frames"]), start=1):
        for k in fa:
            va, vb = fa[k], fb[k]
            if k == "inertia":
                out += [f"frame {j} {p}: {va[p]:.6g} -> {vb.get(p, float('nan')):.6g}"
                        for p in va if not abs(va[p] - vb.get(p, np.inf)) <= tol * max(
                            1.0, abs(va[p]))]
            elif k == "theta" and fa["sigma"] == 0:  # an offset of 2 pi is no change
                if not abs((va - vb + np.pi) % (2 * np.pi) - np.pi) <= tol:
                    out.append(f"frame {j} theta offset: {va:.6g} -> {vb:.6g}")
            elif isinstance(va, float):
                if not abs(va - vb) <= tol:
                    out.append(f"frame {j} {k}: {va:.6g} -> {vb:.6g}")
            elif k == "limits" and va is not None and vb is not None:
                if not np.allclose(va, vb, rtol=0, atol=tol):
                    out.append(f"frame {j} limits: {va} -> {vb}")
            elif va != vb:
                out.append(f"frame {j} {k}: {va} -> {vb}")
    for k in ("Z", "E"):
        if not np.allclose(a[k], b[k], rtol=0, atol=tol):
            out.append(f"{k}: {np.round(a[k], 6).tolist()} -> {np.round(b[k], 6).tolist()}")
    if not np.allclose(a["gravity"], b["gravity"], rtol=0, atol=tol):
        out.append(f"gravity: {a['gravity']} -> {b['gravity']}")
    if a["floating"] != b["floating"]:
        out.append(f"floating: {a['floating']} -> {b['floating']}")
    for k, v in a["base_inertia"].items():
        if not abs(v - b["base_inertia"].get(k, np.inf)) <= tol * max(1.0, abs(v)):
            out.append(f"base {k}: {v} -> {b['base_inertia'].get(k)}")
    return out


def _round_trip(table_path: Path, tmp_path: Path):
    """export-urdf (with --values for what the table leaves symbolic) then import-urdf
    (--floating for a floating base, --tree for a tree); (original, values, imported)."""
    robot = symgen.load(table_path)
    values = _values_for(robot)
    args = []
    if values:
        (tmp_path / "values.yaml").write_text(yaml.safe_dump(values))
        args = ["--values", "values.yaml"]
    res = symgen_cli("export-urdf", table_path, *args, "-o", "rt.urdf", cwd=tmp_path)
    if res.rc == 2 and "closed loops" in res.err:
        pytest.skip("open structures only")  # a URDF cannot describe closed loops
    assert res.rc == 0, res.text
    extra = []
    m = re.search(r"import with --gravity (\S+)", res.err)
    if m:
        extra = ["--gravity", m.group(1)]
    if robot.floating:
        extra.append("--floating")
    elif len(robot.terminal_frames()) > 1:
        extra.append("--tree")
    back = symgen_cli("import-urdf", "rt.urdf", *extra, "-o", "rt.yaml", cwd=tmp_path)
    assert back.rc == 0, back.text
    return robot, values, symgen.load(tmp_path / "rt.yaml")


BUNDLED = sorted(p.name for p in (ROOT / "robots").glob("*.yaml"))


@pytest.mark.parametrize("table_name", BUNDLED)
def test_export_import_round_trip_gives_the_same_table(table_name, tmp_path):
    """Issue 28 §5: import-urdf(export-urdf(T)) is T itself (with the --values numbers in
    place of its symbols): the same frames, offsets (revolute ones modulo 2 pi), Z and E
    (identity when absent), inertia, limits, and no kv/ka the table did not have. Labels,
    name, title and source are not compared. Closed structures are skipped (export refuses
    them). Today: PUMA 560 and the RX-90 come back with alpha signs flipped, offsets
    'q2 - pi' and Z = Rz(pi) or E = Rz(pi), and 'kv: 10.0' on every joint."""
    robot, values, back = _round_trip(ROOT / "robots" / table_name, tmp_path)
    diffs = _differences(_numbers(robot, values), _numbers(back, {}))
    assert not diffs, f"{len(diffs)} differences:\n" + "\n".join(diffs[:40])


def test_puma560_round_trip_keeps_frame_0_and_invents_no_velocity_limit(tmp_path):
    """The PUMA 560 case of issue 28 §5 said plainly: no Z = Rz(pi), the thetas q2 and q3
    with no offset, and no 'kv' (the exported velocity="10" is not the table's)."""
    robot, _, back = _round_trip(ROOT / "robots" / "puma560.yaml", tmp_path)
    Z = np.eye(4) if back.Z is None else np.array(back.Z, dtype=float)
    assert np.allclose(Z, np.eye(4)), f"Z = {Z.tolist()}"
    assert [str(f.theta) for f in back.frames] == [str(f.theta) for f in robot.frames]
    assert [f.kv for f in back.frames] == [f.kv for f in robot.frames] == [None] * 6
    text = (tmp_path / "rt.urdf").read_text()
    assert 'velocity="10"' not in text, "export-urdf writes a velocity limit the table lacks"


# --- section 4: mimic joints (fixtures, and the test of the feature to come) ----------------

GRIPPER = CASES / "robotiq_2f85_like.urdf"
# joint -> (multiplier k, offset c) of q = k q_finger_joint + c, as the fixture writes them
GRIPPER_MIMIC = {"left_inner_knuckle_joint": (1.0, 0.0), "left_inner_finger_joint": (-1.0, 0.0),
                 "right_outer_knuckle_joint": (1.0, 0.0),
                 "right_inner_knuckle_joint": (1.0, 0.02),
                 "right_inner_finger_joint": (-1.0, 0.0)}


def test_gripper_fixture_is_what_it_claims():
    """The Robotiq 2F-85-like fixture, checked against Pinocchio 4 (passes today): five
    mimic joints of finger_joint, two negative, one offset; Pinocchio's mimic model
    (``buildModelFromUrdf(path, mimic=True)``) has one coordinate, and equals the full
    model at q_m = k q + c (pad poses) with torques and inertia projected on the master
    (tau = G^T tau_full, A = G^T A_full G, G the constant column of the k's): what symgen's
    mimic support will be checked against."""
    full = pinocchio_of(GRIPPER)
    mim = pinocchio_of(GRIPPER, mimic=True)
    assert (full.nq, mim.nq, mim.nv) == (6, 1, 1)
    assert sum(k < 0 for k, _ in GRIPPER_MIMIC.values()) == 2
    df, dm = full.createData(), mim.createData()
    G, c = np.zeros(full.nv), np.zeros(full.nq)
    for name, (k, off) in {"finger_joint": (1.0, 0.0), **GRIPPER_MIMIC}.items():
        jm = full.joints[full.getJointId(name)]
        G[jm.idx_v], c[jm.idx_q] = k, off
    rng = np.random.default_rng(4)
    for _ in range(10):
        q, qd, qdd = rng.uniform(0, 0.8, 1), rng.uniform(-2, 2, 1), rng.uniform(-2, 2, 1)
        qf = G * q[0] + c
        pin.framesForwardKinematics(mim, dm, q)
        pin.framesForwardKinematics(full, df, qf)
        for pad in ("left_pad", "right_pad"):
            np.testing.assert_allclose(dm.oMf[mim.getFrameId(pad)].homogeneous,
                                       df.oMf[full.getFrameId(pad)].homogeneous, atol=1e-14)
        tau = pin.rnea(mim, dm, q, qd, qdd)
        tau_full = pin.rnea(full, df, qf, G * qd[0], G * qdd[0])
        np.testing.assert_allclose(tau, [G @ tau_full], rtol=1e-12, atol=1e-15)
        A, Af = pin.crba(mim, dm, q), pin.crba(full, df, qf)
        Af = np.triu(Af) + np.triu(Af, 1).T
        np.testing.assert_allclose(A, [[G @ Af @ G]], rtol=1e-12)


def test_mimic_gripper_imports_and_matches_pinocchio_mimic_model(tmp_path):
    """Issue 28 §4: ``import-urdf --tree`` on the gripper writes a table whose mimic
    joints are frames of the tree with ``mimic: {joint, multiplier, offset}`` (q_j = k
    q_master + c, the constant W = [k] of the closed structures' G = [I; W]); the
    generated functions take the independent joints only (here one, finger_joint:
    ``robot.nq == 1``; ``robot.dof`` stays the tree's six joints, on which the models are
    built before their projection). Every generated model is in the masters'
    coordinates: ``dgm`` / ``dgm_frame_<k>`` give the pads' poses (the tips' fixed frames,
    labelled left_pad and right_pad) at q_m = k q + c, ``idm`` gives G^T tau_full (torques
    projected on the master) plus the master's friction (the mimic joints have none), and
    ``inertia`` gives G^T A G; all against Pinocchio 4's
    ``buildModelFromUrdf(path, mimic=True)`` (rnea, crba, oMf), to 1e-11. (The previous
    version of this test asked for ``robot.dof == 1`` and ``robot.joints`` = the masters:
    the design keeps the mimic joints in ``robot.joints``, the tree every model is built
    on, and names the inputs ``robot.independent``.)"""
    shutil.copy(GRIPPER, tmp_path / GRIPPER.name)
    res = symgen_cli("import-urdf", GRIPPER.name, "--tree", "-o", "gripper.yaml", cwd=tmp_path)
    assert "Traceback" not in res.text
    assert res.rc == 0, res.text
    robot = symgen.load(tmp_path / "gripper.yaml")
    model = pinocchio_of(GRIPPER, mimic=True)
    data = model.createData()
    assert robot.nq == model.nv == 1
    assert [f.label for f in robot.independent] == ["finger_joint"]
    pads = {f.label: f.j for f in robot.frames if f.sigma == 2}
    assert set(pads) >= {"left_pad", "right_pad"}, pads
    py = module_of(robot, ("dgm", "idm", "inertia"), tmp_path / "gen")
    last = robot.frames[-1].j
    fv = float(robot.independent[0].inertia["FV"])
    fs = float(robot.independent[0].inertia["FS"])
    rng = np.random.default_rng(44)
    for _ in range(20):
        q, qd, qdd = rng.uniform(0, 0.8, 1), rng.uniform(-2, 2, 1), rng.uniform(-2, 2, 1)
        pin.framesForwardKinematics(model, data, q)
        for label in ("left_pad", "right_pad"):
            k = pads[label]
            fn = py.dgm if k == last else getattr(py, f"dgm_frame_{k}")
            np.testing.assert_allclose(np.reshape(fn(q), (4, 4)),
                                       data.oMf[model.getFrameId(label)].homogeneous,
                                       atol=1e-11, err_msg=label)
        tau = pin.rnea(model, data, q, qd, qdd) + fv * qd + fs * np.sign(qd)
        np.testing.assert_allclose(py.idm(q, qd, qdd), tau, rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(np.reshape(py.inertia(q), (1, 1)),
                                   pin.crba(model, data, q), rtol=1e-10)


@pytest.mark.parametrize("case,options,tip", [("arm3.urdf", [], "tool"),
                                              ("legs.urdf", ["--tree"], None),
                                              ("legs.urdf", ["--floating"], None)],
                         ids=["chain", "tree", "floating"])
def test_pose_check_of_these_tests_agrees_on_the_base_fixtures(case, options, tip, tmp_path):
    """Control (passes today): the numpy-against-Pinocchio pose check used above accepts
    the imports of the unaltered fixtures, to 1e-12, so that its failures mean the URDF."""
    name = _here(tmp_path, case)
    res = symgen_cli("import-urdf", name, *options, "-o", "out.yaml", cwd=tmp_path)
    assert res.rc == 0, res.text
    robot = symgen.load(tmp_path / "out.yaml")
    table_poses_match_urdf(robot, CASES / case, tip, floating="--floating" in options,
                           atol=1e-12)
