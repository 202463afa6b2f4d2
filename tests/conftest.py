"""Shared fixtures: every robot in robots/ and tests/tables/, generated into a temporary
folder once per session, its Python module imported and its C compiled into a shared library
by gcc and by clang."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from helpers.generated import GeneratedRobot, generate  # noqa: E402
from helpers.tables import ROBOT_NAMES, TABLE_PATHS  # noqa: E402


@pytest.fixture(scope="session")
def generated_root(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("generated")


_CACHE: dict[str, GeneratedRobot] = {}


@pytest.fixture(scope="session", params=ROBOT_NAMES)
def robot_name(request) -> str:
    return request.param


@pytest.fixture(scope="session")
def generated(robot_name, generated_root) -> GeneratedRobot:
    if robot_name not in _CACHE:
        _CACHE[robot_name] = generate(TABLE_PATHS[robot_name], generated_root)
    return _CACHE[robot_name]


def open_structure_only(g: GeneratedRobot) -> None:
    """The IGM, the IKM and the computed-torque step are not generated for a closed
    structure's equivalent tree (its passive joints are no inputs)."""
    if g.robot.closed:
        pytest.skip("open structures only")


# --- under CI a skip must say that a test does not apply, never that a tool is missing ---

# reasons of per-robot tests that do not apply to a robot; every other skip (a compiler,
# Chromium, example-robot-data missing) fails the run when CI is set
ALLOWED_SKIPS = (r" only$", r"^closed form$", r"^no projection requested$",
                 r"^no block form \(eq\. \[36\]\) for this robot$", r": no closed form \(",
                 r"^the table fixes inertial parameters at 0: they have no column$",
                 r"^serial chain only$")
_SKIPS: list[tuple[str, str]] = []


def pytest_runtest_logreport(report):
    if report.skipped and isinstance(report.longrepr, tuple):
        reason = report.longrepr[2].removeprefix("Skipped: ")
        _SKIPS.append((report.nodeid, reason))


def pytest_sessionfinish(session, exitstatus):
    import os
    import re

    if not os.environ.get("CI"):
        return
    bad = [(n, r) for n, r in _SKIPS if not any(re.search(p, r) for p in ALLOWED_SKIPS)]
    if bad:
        print("\nskips not allowed under CI (a missing tool is a failure):")
        for nodeid, reason in bad:
            print(f"  {nodeid}: {reason}")
        session.exitstatus = 1


# The per-robot checks that are long on the 36-joint equivalent tree of the hexapod
# (robots/hexapod.yaml), run with -m slow; every model of the hexapod keeps a check in the
# default run (its tree's dgm, jacobian, idm, inertia, gravity, h, regressor against
# Pinocchio in test_geometry, test_kinematics, test_dynamics, test_independent; its C
# compiled strictly in double by gcc and clang; its parallel and closed models in
# test_parallel). Measured on the shared 2-core machine (2026-12-18, loaded): 127 s, 119 s,
# 56 s and 42 s.
SLOW_PER_ROBOT = {
    ("test_every_function_equals_the_c_and_its_batch_the_scalar_calls", "hexapod"),
    ("test_c_compiles_strict", "hexapod-gcc-float"),
    ("test_c_compiles_strict", "hexapod-clang-float"),
    ("test_pinocchio_conversion_matches_plain_product", "hexapod"),
}


@pytest.hookimpl(tryfirst=True)  # before -m 'not slow' deselects
def pytest_collection_modifyitems(config, items):
    for item in items:
        spec = getattr(item, "callspec", None)
        if spec is not None and (item.originalname, spec.id) in SLOW_PER_ROBOT:
            item.add_marker(pytest.mark.slow)
