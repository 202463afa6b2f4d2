"""Identification benchmark: a simulated log of a 7-joint arm (Panda table, random physically
consistent bodies far from the URDF's, friction, torque offsets), 20 000 samples at 1 kHz
with torque noise 0.05 N m, position noise 1e-5 rad, host time stamps jittered by +-1 ms,
0.5 % of the samples read twice and 0.5 % missing; the torques from Pinocchio's rnea.

Prints the time of ``symgen identify --consistent`` end to end (a fresh process) and of its
steps, the held-out RMS of least squares and of the consistent set, and how the estimates
sit against the true parameters (errors in units of the reported sigma).

    python bench/identification.py [--samples 20000] [--docs docs/identification]

``--docs`` copies the report and its plots there (the README's worked example)."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))  # the Pinocchio log simulator of the tests

from helpers import logs  # noqa: E402

import symgen  # noqa: E402
from symgen.identification import model, pipeline  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", default=str(ROOT / "robots" / "panda.yaml"))
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--docs", default=None, help="copy the report and plots to this folder")
    args = ap.parse_args()
    robot = symgen.load(args.table)
    sim = logs.simulate(robot, seed=args.seed, seconds=args.samples / 1000.0)
    with tempfile.TemporaryDirectory() as tmp:
        log_path = Path(tmp) / f"{robot.name}_log.csv"
        logs.write_csv(log_path, sim)
        out = Path(tmp) / "ident"
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "symgen", "identify", args.table,
                               str(log_path), "--consistent", "-o", str(out)],
                              capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if proc.returncode:
            sys.exit(proc.stderr)
        summary = json.loads((out / "summary.json").read_text())
        m = model.build(robot)
        res = pipeline.identify(robot, log_path, model=m)
        chi = np.concatenate([m.K @ sim.truth.vector(m.unknown), sim.truth.offsets])
        z = (res.estimate.x - chi) / res.estimate.sigma
        if args.docs:
            docs = Path(args.docs)
            docs.mkdir(parents=True, exist_ok=True)
            for name in ("report.md", "torque_validation.png", "residuals.png"):
                shutil.copy(out / name, docs / name)
    print(f"{robot.name}: {sim.t.size} samples, {robot.dof} joints, "
          f"{len(res.estimate.names)} parameters")
    print(f"symgen identify --consistent, end to end (fresh process): {wall:.2f} s")
    for k, v in res.seconds.items():
        print(f"  {k:<22} {v:.3f} s")
    print(f"regressor stack (W for {sim.t.size} samples): "
          f"{res.seconds['observation_matrix']:.3f} s")
    print(f"held-out RMS, least squares: {res.wls.rms_validation_all:.4f} N m; consistent: "
          f"{summary['rms_validation_all']:.4f} N m (consistent: {summary['consistent']})")
    print(f"condition number {res.estimate.condition_number:.4g}, cutoff "
          f"{res.settings.cutoff_hz:.3g} Hz, decimation {res.settings.decimation}")
    print(f"errors against the truth in sigma: max {np.abs(z).max():.2f}, spread "
          f"{z.std():.2f}, within 3 sigma {100 * np.mean(np.abs(z) < 3):.1f} %")


if __name__ == "__main__":
    main()
