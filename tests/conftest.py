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
