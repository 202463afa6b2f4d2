"""Writing generated folders atomically, and comparing them with what is on disk."""

from __future__ import annotations

import difflib
import os
import shutil
from pathlib import Path


def write_folder(target: Path, files: dict[str, str]) -> None:
    """Replace ``target`` by a folder holding exactly ``files``.

    Everything is written into a staging folder next to the target first, then swapped in
    with renames, so a failure at any point leaves the previous folder intact.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tag = f"{os.getpid()}"
    staging = target.parent / f".{target.name}.staging-{tag}"
    old = target.parent / f".{target.name}.old-{tag}"
    if staging.exists():
        shutil.rmtree(staging)
    staging.mkdir()
    try:
        for name, text in sorted(files.items()):
            with open(staging / name, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
        if target.exists():
            os.replace(target, old)
        try:
            os.replace(staging, target)
        except OSError:
            if old.exists():
                os.replace(old, target)
            raise
        if old.exists():
            shutil.rmtree(old)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def diff_folder(target: Path, files: dict[str, str]) -> str:
    """Unified diff from the files on disk to ``files``; empty when identical."""
    target = Path(target)
    chunks = []
    on_disk = sorted(p.name for p in target.iterdir() if p.is_file()) if target.is_dir() else []
    for name in sorted(set(on_disk) | set(files)):
        path = target / name
        old = path.read_text(encoding="utf-8") if path.is_file() else ""
        new = files.get(name, "")
        if old != new:
            chunks.extend(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                fromfile=f"{path} (on disk)" if path.is_file() else "/dev/null",
                tofile=f"{path} (generated)" if name in files else "/dev/null",
            ))
    return "".join(chunks)
