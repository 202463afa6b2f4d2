"""symgen diff: unchanged, equal but rewritten, changed; tables, folders, git revisions."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

from click.testing import CliRunner

from symgen.cli import main

ROOT = Path(__file__).resolve().parent.parent
SCARA = ROOT / "robots" / "scara.yaml"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def test_table_against_its_committed_folder_is_unchanged():
    res = run("diff", ROOT / "generated" / "scara", SCARA)
    assert res.exit_code == 0, res.output
    assert "no mathematical change" in res.output
    statuses = {line.split()[1] for line in res.output.splitlines()[1:] if line.startswith("  ")}
    assert statuses == {"unchanged"}


def test_a_new_link_length_changes_the_geometry_not_the_gravity_free_models(tmp_path):
    new = tmp_path / "scara.yaml"
    new.write_text(SCARA.read_text().replace("D2: 0.4", "D2: 0.45"))
    res = run("diff", SCARA, new, "--format", "json")
    assert res.exit_code == 1
    rep = json.loads(res.output)
    by = {f["name"]: f for f in rep["functions"]}
    assert rep["changed"] and by["dgm"]["status"] == "changed"
    els = {e["element"]: e for e in by["dgm"]["elements"]}
    assert els["constant D2"]["old"] == "0.4" and els["constant D2"]["new"] == "0.45"
    assert "T[3]" in els and "C1" in els["T[3]"]["new"]  # Px = C1 D2 + C12 D3
    assert by["dgm"]["method"].startswith("numeric: 20 random inputs")
    md = run("diff", SCARA, new, "--format", "markdown")
    assert md.output.startswith("### symgen diff: scara")
    assert "| `dgm` | changed |" in md.output and "**changed mathematically**" in md.output


def test_rewritten_but_equal_is_exit_0(tmp_path):
    """A named constant written as its number: every function's text changes, no model."""
    new = tmp_path / "scara.yaml"
    new.write_text(SCARA.read_text().replace("d: D3,", "d: 0.3,"))
    res = run("diff", SCARA, new)
    assert res.exit_code == 0, res.output
    assert "dgm                    equal" in res.output
    assert "largest relative difference" in res.output


def test_git_revisions(tmp_path):
    repo = tmp_path / "repo"
    (repo / "robots").mkdir(parents=True)
    table = repo / "robots" / "scara.yaml"
    shutil.copy(SCARA, table)
    git = ["git", "-c", "user.email=t@t", "-c", "user.name=t"]
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    subprocess.run([*git, "add", "."], cwd=repo, check=True)
    subprocess.run([*git, "commit", "-qm", "scara"], cwd=repo, check=True)
    table.write_text(SCARA.read_text().replace("D3: 0.3", "D3: 0.35"))
    res = run("diff", f"HEAD:{table}", table)
    assert res.exit_code == 1 and "dgm                    changed" in res.output
    res = run("diff", "--git", "HEAD", table)
    assert res.exit_code == 1
    subprocess.run(["git", "checkout", "-q", "--", "."], cwd=repo, check=True)
    assert run("diff", "--git", "HEAD", table).exit_code == 0


def test_bad_input_is_exit_2(tmp_path):
    res = run("diff", tmp_path / "nothing.yaml", SCARA)
    assert res.exit_code == 2 and "no such table or folder" in res.output
    (tmp_path / "empty").mkdir()
    res = run("diff", tmp_path / "empty", SCARA)
    assert res.exit_code == 2 and "not a generated folder" in res.output
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: r\nframes: 3\n")
    res = run("diff", bad, SCARA)
    assert res.exit_code == 2 and "bad.yaml:2" in res.output


def test_diff_of_two_different_robots_says_so():
    root = Path(__file__).resolve().parent.parent
    res = CliRunner().invoke(main, ["diff", str(root / "robots" / "scara.yaml"),
                                    str(root / "robots" / "planar3r.yaml"), "--samples", "2"])
    assert res.exit_code == 1
    assert "note: two different robots: scara -> planar3r" in res.output
