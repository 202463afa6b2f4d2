"""The inverse geometric model for every form of task, with a tool frame E and a base frame
Z: every solution marked valid puts the task's elements of Z 0Tn E (course eq. [10]) at
the target to 1e-9, whatever the target's elements outside the task are; a reachable
target gets a valid solution; the generated C and Python agree.

Task forms: the full pose (6 joints), position only ([Px, Py, Pz], a 3R arm), position in a
plane ([Px, Py], a planar arm with its third joint fixed), position and a rotation about
z ([Px, Py, sx, sy] with a base frame that is not a turn about z), position and one
direction ([Px, Py, Pz, nx, ny] on a SCARA, [Px, Py, Pz, ax, ay, az] on a 5-axis arm),
orientation only (the RX-90's wrist with its arm fixed), position only with the wrist
fixed. Reference: numpy products of the table's elementary transforms (tests/helpers)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers.edges import ROOT, module_of, tool_pose_numpy
from helpers.generated import compilers, generate

import symgen

ELEMENT = {f"{v}{x}": (r, c) for c, v in enumerate("snaP") for r, x in enumerate("xyz")}


def _rot(axis, angle) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _random_placement(rng, scale: float = 1.0) -> dict:
    return {"alpha": float(rng.uniform(-0.6, 0.6)) * scale,
            "d": float(rng.uniform(0, 0.1)) * scale,
            "theta": float(rng.uniform(-0.6, 0.6)) * scale,
            "r": float(rng.uniform(0.02, 0.15)) * scale}


def _table(base: str, seed: int, frames=None, igm=None, Z=False, E=True):
    data = yaml.safe_load((ROOT / "robots" / base).read_text())
    data.pop("kinematics", None)
    rng = np.random.default_rng(seed)
    if frames is not None:
        data["frames"] = data["frames"][:frames]
    if igm is not None:
        data["igm"] = igm
    if E:
        data["E"] = _random_placement(rng)
    if Z:
        data["Z"] = _random_placement(rng)
    if data.get("parameters"):
        data["constants"] = {**(data.get("constants") or {}),
                             **{p: float(rng.uniform(0.2, 0.5)) for p in data["parameters"]}}
        del data["parameters"]
    data["name"] = f"{data['name']}_form{seed}"
    return data


# name: (bundled table, seed, number of frames kept, igm key, random Z)
FORMS = {
    "full pose, random Z and E": ("rx90.yaml", 1, None, None, True),
    "position of a 3R arm": ("rx90.yaml", 2, 3, {"task": ["Px", "Py", "Pz"]}, True),
    "position in the plane, joint 3 fixed": (
        "planar3r.yaml", 3, None, {"fixed": [3], "task": ["Px", "Py"]}, False),
    "plane task, base frame out of the plane": (
        "planar3r.yaml", 4, None, {"task": ["Px", "Py", "sx", "sy"]}, True),
    "SCARA position and n in the plane": (
        "scara.yaml", 5, None, {"task": ["Px", "Py", "Pz", "nx", "ny"]}, False),
    "orientation only, arm fixed": (
        "rx90.yaml", 6, None, {"fixed": [1, 2, 3], "task": [
            "sx", "sy", "sz", "nx", "ny", "nz", "ax", "ay", "az"]}, True),
    "5-axis position and approach": (
        "rx90.yaml", 7, 5, {"task": ["Px", "Py", "Pz", "ax", "ay", "az"]}, False),
}


def _outside_task(T: np.ndarray, task, rng) -> np.ndarray:
    """T with its elements outside the task changed, those of the task kept: the position
    when the task has none of it (Px, Py kept with Pz changed for a plane task); the
    orientation by any rotation when the task has no orientation, a turn about the one
    column the task names, nothing when it names two or more."""
    out = T.copy()
    for r, x in enumerate("xyz"):
        if f"P{x}" not in task:
            out[r, 3] += rng.uniform(0.05, 0.3)
    cols = {e[0] for e in task if e[0] != "P"}
    if not cols:
        out[:3, :3] = _rot(rng.normal(size=3), rng.uniform(0.5, 2.5))
    elif len(cols) == 1:
        k = "sna".index(next(iter(cols)))
        out[:3, :3] = T[:3, :3] @ _rot(np.eye(3)[k], rng.uniform(0.5, 2.5))
    return out


def _start(robot, q, rng):
    """q_current near q; the fixed joints at q exactly (the target was made with them)."""
    fixed = set(robot.igm.get("fixed", ()))
    return np.array([v if f.j in fixed else v + rng.normal(scale=0.1)
                     for f, v in zip(robot.joints, q)])


def _check(robot, igm_all, samples: int = 12, seed: int = 0):
    """(misses, reachable targets without a valid solution, valid solutions seen)."""
    task = tuple(robot.igm.get("task") or ELEMENT)
    rng = np.random.default_rng(seed)
    misses, empty, seen = [], 0, 0
    for _ in range(samples):
        q = np.array([rng.uniform(*(f.limits or ((-2.0, 2.0) if f.sigma == 0
                                                   else (-0.3, 0.3)))) for f in robot.joints])
        T = tool_pose_numpy(robot, q)
        for target in (T, _outside_task(T, task, rng)):
            sols, valid = igm_all(target, _start(robot, q, rng))
            if not np.any(np.asarray(valid) > 0):
                empty += 1
            for s, v in zip(sols, valid):
                if v <= 0:
                    continue
                seen += 1
                reached = tool_pose_numpy(robot, s)
                err = max(abs(reached[ELEMENT[e]] - target[ELEMENT[e]]) for e in task)
                if err > 1e-9:
                    misses.append(f"q = {np.round(s, 4).tolist()} misses by {err:.3g}")
    return misses, empty, seen


@pytest.mark.parametrize("form", list(FORMS))
def test_every_task_form_valid_solutions_reach_the_task(form):
    base, seed, frames, igm, Z = FORMS[form]
    data = _table(base, seed, frames, igm, Z)
    robot = symgen.loads(yaml.safe_dump(data, sort_keys=False), f"{data['name']}.yaml")
    py = module_of(robot, ("dgm", "jacobian", "igm"))
    misses, empty, seen = _check(robot, py.igm_all)
    assert not misses, f"{len(misses)} valid solutions miss the task:\n" + "\n".join(misses[:8])
    if "ITERATIVE" not in py.igm_all.__doc__:
        # a closed form: every reachable target, its elements outside the task changed or
        # not, has a valid solution (the iterative fallback asks for the whole pose)
        assert empty == 0, f"{empty} reachable targets got no valid solution"
    assert seen > 0


def test_five_axis_with_a_tool_offset_is_refused_by_name():
    """Position and approach direction of a 5-axis arm with a general tool offset: the
    approach of T is R5 a_E, no equation of Paul's types isolates a joint; the solver says
    so in terms of the task's elements of Z 0Tn E, and the iterative fallback is used
    (whose valid solutions are checked by the test above)."""
    from symgen.models.inverse_geometry import build_igm

    base, seed, frames, igm, Z = FORMS["5-axis position and approach"]
    data = _table(base, seed, frames, igm, Z)
    robot = symgen.loads(yaml.safe_dump(data, sort_keys=False), "five.yaml")
    built = build_igm(robot)
    assert built.program is None
    assert "stalled" in built.stalled and "Z 0Tn E" in built.stalled, built.stalled


def test_tool_position_task_without_a_tool_keeps_the_course_solution():
    """The SCARA of the course, no tool frame: its solution does not change form (the
    stages are those of U0 = 0T4, eq. [16])."""
    from symgen.models.inverse_geometry import build_igm

    robot = symgen.load(ROOT / "robots" / "scara.yaml")
    steps = build_igm(robot).program.solution.steps
    assert all("U0" in st.source and "combined" not in st.source for st in steps)


@pytest.mark.skipif(not compilers(), reason="needs a C compiler (gcc or clang) only")
@pytest.mark.parametrize("table", ["rrp.yaml", "scara_tool.yaml"])
def test_c_igm_checks_every_solution_like_python(table, tmp_path):
    """The generated C igm of the tables of issue 28 (a tool frame and a task): the same
    valid flags and solutions as the Python, and every valid one reaches the task."""
    g = generate(Path(ROOT / "tests" / "tables_edges" / table), tmp_path)
    robot = g.robot

    def c_igm_all(T, q_current):
        _, q, valid = g.c_igm(T, q_current)
        qp, vp = g.py.igm_all(T, q_current)
        np.testing.assert_array_equal(valid, vp)
        np.testing.assert_allclose(q, qp, atol=1e-12)
        return q, valid

    misses, empty, seen = _check(robot, c_igm_all, samples=10, seed=4)
    assert not misses, "\n".join(misses[:8])
    assert empty == 0 and seen > 0
