"""Several builds of one generated C file linked into one executable: each build's global
symbols renamed by objcopy (``v0_rx90_idm``, ``v1_rx90_idm``, ...), so that a harness can
alternate their loops in every repetition. Timed in separate executables, the same code
moved by up to 1.6x on a shared machine; in one executable the ratios are stable."""

from __future__ import annotations

import subprocess
from pathlib import Path


def compile_renamed(folder: Path, source: str, variants: list[list[str]]) -> list[str]:
    """Compile ``folder/source`` with each list of gcc flags; the objects' names (v0.o,
    v1.o, ...), their symbols prefixed with v0_, v1_, ..."""
    objects = []
    for k, flags in enumerate(variants):
        v = f"v{k}"
        subprocess.run(["gcc", "-std=c99", *flags, "-c", source, "-o", f"{v}.o"],
                       cwd=folder, check=True)
        nm = subprocess.run(["nm", "--defined-only", "-g", f"{v}.o"], cwd=folder,
                            check=True, capture_output=True, text=True).stdout
        renames = [f"--redefine-sym={sym}={v}_{sym}"
                   for sym in (line.split()[-1] for line in nm.splitlines() if line)]
        subprocess.run(["objcopy", *renames, f"{v}.o"], cwd=folder, check=True)
        objects.append(f"{v}.o")
    return objects
