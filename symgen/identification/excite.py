"""Exciting trajectories for identification: periodic Fourier series per joint (Swevers,
Ganseman, Tukel, De Schutter & Van Brussel, IEEE Trans. Robotics and Automation 1997):

    q_j(t)   = q0_j + sum_l  a_jl/(l w) sin(l w t) - b_jl/(l w) cos(l w t)
    qd_j(t)  =        sum_l  a_jl cos(l w t) + b_jl sin(l w t)
    qdd_j(t) =        sum_l -a_jl l w sin(l w t) + b_jl l w cos(l w t)

w = 2 pi / period. The coefficients minimize the condition number of the observation
matrix W (base parameters and offsets, :mod:`.model`) stacked over the samples of one
period (scipy.optimize SLSQP), subject to the course's limits (section 2): the joint range,
kv and ka of the table, on a grid four times denser than the samples. Every constraint is
linear in the coefficients, so its Jacobian is exact; the trajectory starts and ends at
rest (qd = qdd = 0 at t = 0)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..multibody.robot import Robot
from .model import IdentificationModel

DEFAULT_KV = {0: 1.0, 1: 0.5}  # rad/s, m/s when the table gives no kv
DEFAULT_KA = {0: 4.0, 1: 2.0}
DEFAULT_RANGE = {0: (-np.pi, np.pi), 1: (-0.5, 0.5)}
MARGIN = 0.95  # share of each limit the trajectory may use


@dataclass
class Limits:
    lo: np.ndarray
    hi: np.ndarray
    kv: np.ndarray
    ka: np.ndarray
    notes: list[str] = field(default_factory=list)


def limits(robot: Robot) -> Limits:
    lo, hi, kv, ka, assumed = [], [], [], [], []
    for f in robot.joints:
        r = f.limits or DEFAULT_RANGE[f.sigma]
        if f.limits is None:
            assumed.append(f"range of joint {f.j} {r[0]:.3g}..{r[1]:.3g}")
        mid, half = 0.5 * (r[0] + r[1]), 0.5 * (r[1] - r[0]) * MARGIN
        lo.append(mid - half)
        hi.append(mid + half)
        kv.append(MARGIN * (f.kv if f.kv else DEFAULT_KV[f.sigma]))
        ka.append(MARGIN * (f.ka if f.ka else DEFAULT_KA[f.sigma]))
        if not f.kv:
            assumed.append(f"kv{f.j} = {DEFAULT_KV[f.sigma]}")
        if not f.ka:
            assumed.append(f"ka{f.j} = {DEFAULT_KA[f.sigma]}")
    notes = [f"the table gives no {', '.join(assumed)}: assumed"] if assumed else []
    return Limits(*(np.array(x) for x in (lo, hi, kv, ka)), notes)


@dataclass
class Fourier:
    period: float
    q0: np.ndarray  # (n,)
    a: np.ndarray  # (n, H)
    b: np.ndarray  # (n, H)

    @property
    def harmonics(self) -> int:
        return self.a.shape[1]

    def basis(self, t: np.ndarray):
        """(Sq, Cq, Sv, Cv, Sa, Ca): q = q0 + a Sq' + b Cq', qd = a Sv' + b Cv', ..."""
        w = 2 * np.pi / self.period
        lw = w * np.arange(1, self.harmonics + 1)
        s, c = np.sin(np.outer(t, lw)), np.cos(np.outer(t, lw))
        return s / lw, -c / lw, c, s, -s * lw, c * lw

    def states(self, t: np.ndarray):
        Sq, Cq, Sv, Cv, Sa, Ca = self.basis(t)
        q = self.q0 + Sq @ self.a.T + Cq @ self.b.T
        qd = Sv @ self.a.T + Cv @ self.b.T
        qdd = Sa @ self.a.T + Ca @ self.b.T
        return q, qd, qdd


def _pack(f: Fourier) -> np.ndarray:
    return np.concatenate([f.q0, f.a.ravel(), f.b.ravel()])


def _unpack(x, n, H, period) -> Fourier:
    return Fourier(period, x[:n], x[n:n + n * H].reshape(n, H), x[n + n * H:].reshape(n, H))


def _linear_constraints(n, H, period, lim: Limits, grid: np.ndarray):
    """G x <= h for the range, kv and ka on ``grid``, and E x = 0 for the rest at t = 0."""
    f = Fourier(period, np.zeros(n), np.zeros((n, H)), np.zeros((n, H)))
    Sq, Cq, Sv, Cv, Sa, Ca = f.basis(grid)
    rows, rhs = [], []
    m = grid.size
    for j in range(n):
        def block(S, C, j=j):
            B = np.zeros((m, n + 2 * n * H))
            B[:, n + j * H:n + (j + 1) * H] = S
            B[:, n + n * H + j * H:n + n * H + (j + 1) * H] = C
            return B
        Bq = block(Sq, Cq)
        Bq[:, j] = 1.0
        Bv, Ba = block(Sv, Cv), block(Sa, Ca)
        rows += [Bq, -Bq, Bv, -Bv, Ba, -Ba]
        rhs += [np.full(m, lim.hi[j]), np.full(m, -lim.lo[j]), np.full(m, lim.kv[j]),
                np.full(m, lim.kv[j]), np.full(m, lim.ka[j]), np.full(m, lim.ka[j])]
    G, h = np.vstack(rows), np.concatenate(rhs)
    E = []
    for j in range(n):  # qd(0) = sum a_jl = 0, qdd(0) = sum b_jl l w = 0
        e = np.zeros(n + 2 * n * H)
        e[n + j * H:n + (j + 1) * H] = 1.0
        E.append(e)
        e = np.zeros(n + 2 * n * H)
        e[n + n * H + j * H:n + n * H + (j + 1) * H] = np.arange(1, H + 1)
        E.append(e)
    return G, h, np.array(E)


@dataclass
class Excitation:
    trajectory: Fourier
    condition_number: float
    start_condition_number: float
    iterations: int
    max_violation: float  # of the table's limits, on a grid 20 times denser than the samples
    limits: Limits


def condition(model: IdentificationModel, f: Fourier, t: np.ndarray) -> float:
    W = model.observation(*f.states(t)).reshape(-1, len(model.names))
    s = np.linalg.svd(W, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else np.inf


def _one_blas_thread():
    """A context in which BLAS and LAPACK run on one thread (threadpoolctl, when installed).

    Each cost evaluation is one SVD of a W of a few thousand rows and some tens of columns,
    and the gradient is taken by finite differences (a few hundred SVDs per iteration). On
    such sizes OpenBLAS's threads spend their time waiting for each other, the more so on a
    machine shared with other work: measured on a loaded 2-core machine, 160 ms of CPU per
    SVD of the Panda's 1400 x 69 W with two threads, 5 ms with one."""
    import contextlib

    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


def optimize(model: IdentificationModel, harmonics: int = 5, period: float = 10.0,
             samples: int = 200, iterations: int = 60, seed: int = 0) -> Excitation:
    with _one_blas_thread():
        return _optimize(model, harmonics, period, samples, iterations, seed)


def _optimize(model, harmonics, period, samples, iterations, seed) -> Excitation:
    from scipy import optimize as opt

    robot = model.robot
    n, H = robot.dof, harmonics
    lim = limits(robot)
    t = np.arange(samples) * period / samples
    grid = np.arange(4 * samples) * period / (4 * samples)
    G, h, E = _linear_constraints(n, H, period, lim, grid)
    rng = np.random.default_rng(seed)
    # a feasible start: random coefficients, the rest condition imposed, then scaled down
    mid = 0.5 * (lim.lo + lim.hi)
    x0 = np.concatenate([mid, rng.normal(size=2 * n * H)])
    x0[n:] -= np.linalg.lstsq(E[:, n:], E[:, n:] @ x0[n:], rcond=None)[0]
    base = np.concatenate([mid, np.zeros(2 * n * H)])
    slack = h - G @ base
    used = G[:, n:] @ x0[n:]
    x0[n:] *= 0.5 * float(np.min(slack[used > 0] / used[used > 0]))
    start = condition(model, _unpack(x0, n, H, period), t)

    def cost(x):
        c = condition(model, _unpack(x, n, H, period), t)
        return float(np.log(c)) if np.isfinite(c) else 1e3

    res = opt.minimize(
        cost, x0, method="SLSQP",
        constraints=[{"type": "ineq", "fun": lambda x: h - G @ x, "jac": lambda x: -G},
                     {"type": "eq", "fun": lambda x: E @ x, "jac": lambda x: E}],
        options={"maxiter": iterations, "ftol": 1e-6})
    x = res.x if cost(res.x) <= cost(x0) and np.all(G @ res.x <= h + 1e-9) else x0
    best = _unpack(x, n, H, period)
    dense = np.arange(20 * samples) * period / (20 * samples)
    q, qd, qdd = best.states(dense)
    # against the table's limits (the optimization kept MARGIN of them, on a coarser grid)
    mid = 0.5 * (lim.lo + lim.hi)
    hi, lo = mid + (lim.hi - mid) / MARGIN, mid + (lim.lo - mid) / MARGIN
    over = max(float(np.max(q - hi)), float(np.max(lo - q)),
               float(np.max(np.abs(qd) - lim.kv / MARGIN)),
               float(np.max(np.abs(qdd) - lim.ka / MARGIN)))
    return Excitation(best, condition(model, best, t), start, int(res.nit), max(over, 0.0),
                      lim)


def files(robot: Robot, ex: Excitation, samples: int, csv_name: str) -> tuple[str, str]:
    """(trajectory YAML, CSV of one period's samples t, q, qd, qdd)."""
    import csv
    import io

    import yaml

    from ..symbolic.readable import rounded
    from ..version import __version__

    def _num(x, digits=12):
        return rounded(x, digits)

    f = ex.trajectory
    t = np.arange(samples) * f.period / samples
    q, qd, qdd = f.states(t)
    joints = []
    for k, fr in enumerate(robot.joints):
        joints.append({
            "joint": fr.j, "label": fr.label or f"q{fr.j}", "q0": _num(f.q0[k]),
            "a": [_num(v) for v in f.a[k]], "b": [_num(v) for v in f.b[k]],
            "range": [_num(q[:, k].min(), 6), _num(q[:, k].max(), 6)],
            "max_velocity": _num(np.abs(qd[:, k]).max(), 6),
            "max_acceleration": _num(np.abs(qdd[:, k]).max(), 6)})
    doc = {
        "robot": robot.name,
        "form": "q_j(t) = q0_j + sum_l a_jl/(l w) sin(l w t) - b_jl/(l w) cos(l w t), "
                "w = 2 pi / period (Swevers et al. 1997); qd = qdd = 0 at t = 0",
        "period_s": _num(f.period), "harmonics": f.harmonics,
        "condition_number": _num(ex.condition_number, 6),
        "condition_number_start": _num(ex.start_condition_number, 6),
        "condition_of": f"W of the base parameters and offsets over {samples} samples of "
                       "one period (unweighted)",
        "iterations": ex.iterations,
        "limits_margin": MARGIN,
        "max_limit_violation": _num(ex.max_violation, 3),
        "samples": csv_name,
        "joints": joints,
    }
    head = (f"# exciting trajectory for {robot.name}: generated by symgen {__version__} "
            "(symgen excite). Do not edit.\n")
    yaml_text = head + yaml.safe_dump(doc, sort_keys=False, width=100, default_flow_style=None)
    n = robot.dof
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["t", *(f"q{j}" for j in range(1, n + 1)), *(f"qd{j}" for j in range(1, n + 1)),
                *(f"qdd{j}" for j in range(1, n + 1))])
    for k in range(t.size):
        w.writerow([f"{t[k]:.9g}", *(f"{v:.12g}" for v in (*q[k], *qd[k], *qdd[k]))])
    return yaml_text, buf.getvalue()
