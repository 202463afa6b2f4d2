"""Where example-robot-data's robots are (the pip package installs them under the cmeel
prefix of site-packages), and the skip for tests that need them. Under CI a skip for a
missing package fails the run (tests/conftest.py)."""

from __future__ import annotations

import site
from pathlib import Path

import pytest


def robots_folder() -> Path | None:
    """example-robot-data's ``robots`` folder, or None when the package is not installed."""
    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    return None


ERD = robots_folder()
needs_erd = pytest.mark.skipif(ERD is None, reason="example-robot-data is not installed")
