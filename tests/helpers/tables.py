"""The tables every per-robot test runs on: the bundled robots, and test tables exercising
what none of them has (pi/4 twists, pi/2 offsets in the IGM, D3 != RL4)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
ROBOT_FILES = sorted((ROOT / "robots").glob("*.yaml")) + sorted(
    (ROOT / "tests" / "tables").glob("*.yaml"))
ROBOT_NAMES = [p.stem for p in ROBOT_FILES]
TABLE_PATHS = {p.stem: p for p in ROBOT_FILES}
