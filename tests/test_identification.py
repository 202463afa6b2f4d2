"""symgen identify / excite on logs simulated by Pinocchio (``rnea`` with armature, plus
friction, torque offsets, noise, jittered host time stamps, samples read twice and samples
missing): the true parameters are known, so every estimate is checked against them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from helpers import logs
from helpers.dynamics import pinocchio_dynamics

import symgen
from symgen.cli import main
from symgen.identification import consistent as cons
from symgen.identification import estimate, log, model, pipeline, signals

pytest.importorskip("scipy")
pin = pytest.importorskip("pinocchio")

ROOT = Path(__file__).resolve().parent.parent
PANDA = str(ROOT / "robots" / "panda.yaml")
PUMA = str(ROOT / "robots" / "puma560.yaml")
_MODELS: dict[str, model.IdentificationModel] = {}


def ident_model(path: str) -> model.IdentificationModel:
    if path not in _MODELS:
        _MODELS[path] = model.build(symgen.load(path))
    return _MODELS[path]


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture(scope="module")
def puma_log(tmp_path_factory):
    robot = symgen.load(PUMA)
    sim = logs.simulate(robot, seed=3)
    path = tmp_path_factory.mktemp("puma") / "log.csv"
    logs.write_csv(path, sim)
    return robot, sim, path


def true_chi(m: model.IdentificationModel, sim) -> np.ndarray:
    return np.concatenate([m.K @ sim.truth.vector(m.unknown), sim.truth.offsets])


def test_model_reproduces_pinocchio_with_the_true_parameters():
    """W [K phi; FO] on exact states equals Pinocchio's torques: the compiled regressor,
    the grouping relations K and the offsets are right (no signal processing involved)."""
    for path in (PUMA, PANDA):
        robot = symgen.load(path)
        m = ident_model(path)
        rng = np.random.default_rng(7)
        truth = logs.true_robot(robot, rng)
        t = np.linspace(0, 10, 300)
        q, qd, qdd = logs.multisine(robot, t, rng)
        tau = logs.torques(robot, truth, q, qd, qdd)
        chi = np.concatenate([m.K @ truth.vector(m.unknown), truth.offsets])
        pred = m.observation(q, qd, qdd) @ chi
        np.testing.assert_allclose(pred, tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())


def test_time_base_rebuilds_missing_samples_exactly_without_jitter():
    rng = np.random.default_rng(0)
    k = np.flatnonzero(rng.uniform(size=5000) >= 0.01)
    t = 2.0 + k * 1e-3
    clean, period, jitter = signals.time_base(t, None, "log")
    assert period == pytest.approx(1e-3, rel=1e-12)
    np.testing.assert_allclose(clean - clean[0], (k - k[0]) * 1e-3, atol=1e-12)
    assert jitter < 1e-12


def test_time_base_reduces_jitter():
    rng = np.random.default_rng(1)
    k = np.flatnonzero(rng.uniform(size=20000) >= 0.005)
    t = k * 1e-3 + rng.uniform(-1e-3, 1e-3, k.size)
    clean, period, jitter = signals.time_base(t, None, "log")
    err = (clean - clean[0]) - (k - k[0]) * 1e-3
    raw = (t - t[0]) - (k - k[0]) * 1e-3
    assert np.sqrt(np.mean((err - err.mean()) ** 2)) < 0.5 * np.sqrt(np.mean(raw ** 2))
    assert np.all(np.diff(clean) > 0)
    assert jitter == pytest.approx(1e-3 / np.sqrt(3), rel=0.3)


def _z(m, res, sim) -> np.ndarray:
    return (res.estimate.x - true_chi(m, sim)) / res.estimate.sigma


def test_identified_base_parameters_within_three_sigma(puma_log, tmp_path):
    """Four logs with every defect (noise, jitter, repeats, gaps): the errors against the
    true parameters, in units of the reported sigma: all but 1 % within 3 sigma, none past
    4. The jitter's share of the residual makes sigma conservative here (spread about 0.5),
    never optimistic."""
    robot, sim, path = puma_log
    m = ident_model(PUMA)
    res = pipeline.identify(robot, path, model=m)
    s = res.settings
    assert s.duplicates > 0 and s.missing > 0 and s.cutoff_automatic
    assert 0.4 < s.bandwidth_hz < 0.7  # 5 harmonics of a 10 s period: 0.5 Hz
    # the torque noise is 0.05 N m: the filtered residual is far below it
    assert res.wls.rms_validation.max() < 0.06
    zs = [_z(m, res, sim)]
    for seed in (20, 21, 22):
        other = logs.simulate(robot, seed=seed)
        p = tmp_path / f"log{seed}.csv"
        logs.write_csv(p, other)
        zs.append(_z(m, pipeline.identify(robot, p, model=m), other))
    z = np.concatenate(zs)
    assert np.mean(np.abs(z) < 3.0) >= 0.99, np.sort(np.abs(z))[-5:]
    assert np.abs(z).max() < 4.0
    assert z.std() < 1.3, z.std()


def test_sigma_is_honest_on_noise(tmp_path):
    """Logs whose only defect is noise (torque 0.05 N m, position 1e-5 rad): the errors in
    units of sigma spread like standard normal draws (between 0.7 and 1.3)."""
    robot = symgen.load(PUMA)
    m = ident_model(PUMA)
    zs = []
    for seed in (30, 31, 32, 33):
        sim = logs.simulate(robot, seed=seed, jitter=0.0, duplicates=0.0, missing=0.0)
        p = tmp_path / f"log{seed}.csv"
        logs.write_csv(p, sim)
        zs.append(_z(m, pipeline.identify(robot, p, model=m), sim))
    z = np.concatenate(zs)
    assert 0.7 < z.std() < 1.3, z.std()
    assert np.mean(np.abs(z) < 3.0) >= 0.99


def test_measured_velocities_and_npz(puma_log, tmp_path):
    robot, _, _ = puma_log
    sim = logs.simulate(robot, seed=5, velocities=True, jitter=0.0)
    csv_path = tmp_path / "v.csv"
    logs.write_csv(csv_path, sim)
    npz_path = tmp_path / "v.npz"
    np.savez(npz_path, t=sim.t, q=sim.q, qd=sim.qd, tau=sim.tau)
    m = ident_model(PUMA)
    a = pipeline.identify(robot, csv_path, model=m)
    b = pipeline.identify(robot, npz_path, model=m)
    assert a.settings.velocities == "measured"
    # the CSV holds 9 significant digits, the archive all of them
    np.testing.assert_allclose(a.estimate.x, b.estimate.x, rtol=1e-4, atol=1e-4)
    z = _z(m, a, sim)
    assert np.mean(np.abs(z) < 3.0) >= 0.95 and np.abs(z).max() < 4.0


def test_consistent_panda_end_to_end(tmp_path):
    """Panda, random true bodies far from the URDF's: CLI, every file, a physically
    consistent table that loads and whose Pinocchio torques match the measurements."""
    robot = symgen.load(PANDA)
    sim = logs.simulate(robot, seed=11)
    path = tmp_path / "panda_log.csv"
    logs.write_csv(path, sim)
    out = tmp_path / "ident"
    res = run("identify", PANDA, path, "--consistent", "-o", out)
    assert res.exit_code == 0, res.output
    names = sorted(p.name for p in out.iterdir())
    assert names == [".symgen-manifest", "identified.yaml", "panda_identified.yaml",
                     "report.md", "residuals.png", "summary.json", "torque_validation.png"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["consistent"] is True
    assert summary["n_parameters"] == 62 + 7
    assert len(summary["rms_validation"]) == 7
    assert summary["rms_validation_all"] <= 1.05 * np.sqrt(
        np.mean(np.square(summary["rms_validation_wls"])))
    ident = yaml.safe_load((out / "identified.yaml").read_text())
    assert ident["consistent"]["rms_validation"] == summary["rms_validation"]
    assert {p["name"] for p in ident["parameters"]} >= {"ZZR1", "FO7", "FS3"}
    # the identified table: loads, masses positive, A(q) positive definite
    table = symgen.load(out / "panda_identified.yaml")
    std = {f.j: {k: float(v) for k, v in f.inertia.items()} for f in table.frames}
    assert all(std[f.j]["M"] > 0 for f in table.frames)
    model_pin, _, data = pinocchio_dynamics(table, std, np.array([0, 0, -9.81]))
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = rng.uniform(*np.array([f.limits for f in table.joints]).T)
        A = pin.crba(model_pin, data, q)
        assert np.linalg.eigvalsh(0.5 * (A + A.T)).min() > 0
    # Pinocchio with the identified table (and identified offsets) reproduces the torques
    offsets = np.array([ident["consistent"]["base_parameters"][f"FO{j}"] for j in range(1, 8)])
    t = np.linspace(0, 10, 400)
    q, qd, qdd = logs.multisine(robot, t, np.random.default_rng(11))
    truth_tau = logs.torques(robot, sim.truth, q, qd, qdd)
    ident_truth = logs.TrueRobot(std, offsets)
    tau = logs.torques(table, ident_truth, q, qd, qdd)
    rel = np.sqrt(np.mean((tau - truth_tau) ** 2)) / np.sqrt(np.mean(truth_tau ** 2))
    assert rel < 0.01, rel
    report = (out / "report.md").read_text()
    assert "![torque_validation.png](torque_validation.png)" in report
    assert (out / "torque_validation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_consistent_when_least_squares_is_not(puma_log):
    """Noisy, short data: the least-squares set has no physical standard set near the
    table's, the semidefinite program's does and costs little residual."""
    robot, _, _ = puma_log
    m = ident_model(PUMA)
    sim = logs.simulate(robot, seed=2, seconds=8.0, tau_noise=1.0, period=8.0)
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "noisy.csv"
        logs.write_csv(p, sim)
        plain = pipeline.identify(robot, p, model=m)
        est_like = pipeline.identify(robot, p, model=m, want_consistent=True)
    assert est_like.consistent
    assert not cons.problems(m, est_like.standard)
    assert cons.inertia_positive(m, m.K @ est_like.standard) > 0
    assert not plain.consistent and plain.standard is None  # no table written
    assert any("pseudo-inertia" in p for p in plain.physical_problems)
    # on held-out samples the consistent set does about as well (here: better)
    assert est_like.standard_fit.rms_validation_all < 1.05 * plain.wls.rms_validation_all


def test_identify_is_deterministic(puma_log, tmp_path):
    robot, _, path = puma_log
    a, b = tmp_path / "a", tmp_path / "b"
    assert run("identify", PUMA, path, "--consistent", "-o", a).exit_code == 0
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    subprocess.run([sys.executable, "-m", "symgen", "identify", PUMA, str(path),
                    "--consistent", "-o", str(b)], check=True, env=env, capture_output=True)
    for f in sorted(p.name for p in a.iterdir()):
        assert (a / f).read_bytes() == (b / f).read_bytes(), f


# --- bad logs: a clear message naming file and line, exit 2, nothing written ---

def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _rows(sim, stop=None):
    n = sim.q.shape[1]
    head = ",".join(["t", *(f"q{j}" for j in range(1, n + 1)),
                     *(f"tau{j}" for j in range(1, n + 1))])
    body = [",".join(f"{v:.9g}" for v in (sim.t[k], *sim.q[k], *sim.tau[k]))
            for k in range(sim.t.size if stop is None else stop)]
    return [head, *body]


@pytest.fixture(scope="module")
def short_sim():
    return logs.simulate(symgen.load(PUMA), seed=4, seconds=12.0)


def _refused(tmp_path, text, *expected):
    path = _write(tmp_path / "bad.csv", text)
    out = tmp_path / "out"
    res = run("identify", PUMA, path, "-o", out)
    assert res.exit_code == 2, res.output
    for e in expected:
        assert e in res.output, res.output
    assert "Traceback" not in res.output
    assert not out.exists()
    return res.output


def test_bad_log_wrong_column_count(tmp_path, short_sim):
    rows = _rows(short_sim)
    rows[40] = rows[40] + ",1.0"
    _refused(tmp_path, "\n".join(rows) + "\n", "bad.csv:41:1: row: 14 fields where the "
             "header has 13")


def test_bad_log_missing_column(tmp_path, short_sim):
    rows = [r.rsplit(",", 1)[0] for r in _rows(short_sim)]
    _refused(tmp_path, "\n".join(rows) + "\n", "bad.csv:1:1: header: no column tau6")


def test_bad_log_not_a_number(tmp_path, short_sim):
    rows = _rows(short_sim)
    cells = rows[10].split(",")
    cells[3] = "abc"
    rows[10] = ",".join(cells)
    _refused(tmp_path, "\n".join(rows) + "\n", "bad.csv:11:4: q3: 'abc' is not a number")


def test_bad_log_time_goes_back(tmp_path, short_sim):
    rows = _rows(short_sim)
    half = len(rows) // 2
    rows = rows[:1] + rows[half:] + rows[1:half]  # two logs joined in the wrong order
    _refused(tmp_path, "\n".join(rows) + "\n", "t: time goes back by", "the log is not in "
             "time order")


def test_bad_log_too_few_samples(tmp_path, short_sim):
    _refused(tmp_path, "\n".join(_rows(short_sim, 30)) + "\n", "30 samples")


def test_bad_log_too_many_nan(tmp_path, short_sim):
    rows = _rows(short_sim)
    for k in range(1, len(rows), 10):
        rows[k] = rows[k].replace(rows[k].split(",")[2], "nan", 1)
    _refused(tmp_path, "\n".join(rows) + "\n", "have a NaN, Inf or empty field",
             "not usable")


def test_a_few_nan_are_dropped_with_a_note(tmp_path, short_sim):
    rows = _rows(short_sim)
    rows[100] = rows[100].replace(rows[100].split(",")[5], "nan", 1)
    path = _write(tmp_path / "few.csv", "\n".join(rows) + "\n")
    res = run("identify", PUMA, path, "-o", tmp_path / "out")
    assert res.exit_code == 0, res.output
    assert "1 of" in res.output and "first: line 101" in res.output


def test_joint_that_never_moves(tmp_path):
    robot = symgen.load(PUMA)
    sim = logs.simulate(robot, seed=6, seconds=12.0)
    sim.q[:, 3] = 0.2 + 1e-6 * np.random.default_rng(0).normal(size=sim.t.size)
    p = tmp_path / "still.csv"
    logs.write_csv(p, sim)
    res = run("identify", PUMA, p, "-o", tmp_path / "out")
    assert res.exit_code == 2
    assert "never moves" in res.output and "q4" in res.output


def test_rank_deficient_log_names_the_parameters():
    m = ident_model(PUMA)
    rng = np.random.default_rng(0)
    q = rng.uniform(-1, 1, (300, 6))
    W = m.observation(q, rng.normal(size=(300, 6)), rng.normal(size=(300, 6)))
    k = m.names.index("FV2")
    W[:, :, k] = W[:, :, m.names.index("FO2")]  # a trajectory that cannot separate them
    with pytest.raises(estimate.EstimateError, match="cannot separate .*FV2|cannot separate"
                       ".*FO2"):
        estimate.check_excitation(W, m.names, q, [f"q{j}" for j in range(1, 7)])


def test_log_reader_errors_name_the_file(tmp_path):
    with pytest.raises(log.LogError, match="empty"):
        log.read(_write(tmp_path / "e.csv", "\n"), 3)
    with pytest.raises(log.LogError, match="appears twice"):
        log.read(_write(tmp_path / "d.csv", "t,q1,q1,tau1\n0,1,1,1\n"), 1)


def test_symbolic_geometry_is_refused_or_given_values(tmp_path):
    res = run("excite", ROOT / "robots" / "planar3r.yaml", "-o", tmp_path / "t.yaml")
    assert res.exit_code == 2 and "have no value" in res.output


# --- exciting trajectories ---

def test_excite_respects_limits_and_lowers_the_condition_number(tmp_path):
    values = _write(tmp_path / "v.yaml", "L1: 0.5\nL2: 0.4\nL3: 0.3\nG3: -9.81\n")
    out = tmp_path / "traj.yaml"
    res = run("excite", ROOT / "robots" / "planar3r.yaml", "--values", values, "-o", out,
              "--iterations", "15", "--samples", "100")
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load(out.read_text())
    assert doc["condition_number"] < doc["condition_number_start"]
    # the samples follow the series written in the YAML (evaluated here independently)
    data = np.loadtxt(tmp_path / "traj.csv", delimiter=",", skiprows=1)
    t = data[:, 0]
    w = 2 * np.pi / doc["period_s"]
    robot = symgen.load(ROOT / "robots" / "planar3r.yaml")
    for k, j in enumerate(doc["joints"]):
        q = np.full_like(t, j["q0"])
        qd = np.zeros_like(t)
        for ll, (a, b) in enumerate(zip(j["a"], j["b"]), start=1):
            q += a / (ll * w) * np.sin(ll * w * t) - b / (ll * w) * np.cos(ll * w * t)
            qd += a * np.cos(ll * w * t) + b * np.sin(ll * w * t)
        np.testing.assert_allclose(data[:, 1 + k], q, atol=1e-9)
        np.testing.assert_allclose(data[:, 4 + k], qd, atol=1e-9)
        f = robot.joints[k]
        lo, hi = f.limits if f.limits else (-np.pi, np.pi)
        assert lo <= q.min() and q.max() <= hi
        assert abs(qd[0]) < 1e-9 and abs(data[0, 7 + k]) < 1e-9  # starts at rest
    assert doc["max_limit_violation"] == 0.0


def test_excited_trajectory_identifies(tmp_path):
    """The loop: excite, record (Pinocchio), identify within 3 sigma."""
    robot = symgen.load(PUMA)
    m = ident_model(PUMA)
    from symgen.identification import excite

    ex = excite.optimize(m, harmonics=4, period=8.0, samples=100, iterations=10)
    assert ex.condition_number < ex.start_condition_number
    rng = np.random.default_rng(9)
    truth = logs.true_robot(robot, rng)
    t = np.arange(16000) / 1000.0
    q, qd, qdd = ex.trajectory.states(t)
    tau = logs.torques(robot, truth, q, qd, qdd) + rng.normal(scale=0.05, size=q.shape)
    sim = logs.SimLog(t, q + rng.normal(scale=1e-5, size=q.shape), tau, None, truth, tau)
    p = tmp_path / "ex.csv"
    logs.write_csv(p, sim)
    res = pipeline.identify(robot, p, model=m)
    z = _z(m, res, sim)
    assert np.mean(np.abs(z) < 3.0) >= 0.95 and np.abs(z).max() < 4.0
