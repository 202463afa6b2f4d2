"""Base inertial parameters by the numerical method (Gautier 1991; Khalil & Dombre,
ch. 12), where the symbolic regrouping of ``base_parameters`` does not apply:

- a closed structure (``closed``): its model is Gamma_a = Phi_a chi, Phi_a = G' Phi with chi
  the equivalent tree's base parameters; the loops make more columns dependent (the links
  of a parallelogram move together, a loop link's parameters combine with its
  neighbours');
- a robot with mimic joints (``coupled``): Gamma_a = G' Phi chi, the couplings (G
  constant) tying links that one joint group turns;
- a floating-base tree (``floating``): [F0; tau] = Phi_f chi_std, the base link a body of
  its own whose six degrees of freedom are not actuated.

The regressor is evaluated on random states (its generated Python, compiled in memory by
the caller: ``RobotData.evaluate``),
its columns scaled to unit norm and kept in order when they raise the rank (so that, as in
the tree's regrouping, a parameter of an earlier link absorbs those of later ones); each
dropped column is the kept ones times K (least squares, checked to 1e-9), so that

    chi_base = chi_kept + K chi_dropped,   model = Phi[:, kept] chi_base.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

RANK_TOL = 1e-8
SAMPLES = 60


@dataclass(frozen=True)
class NumericBase:
    names: list[str]  # the parameters multiplying the full regressor's columns
    kept: list[int]  # the base parameters: these columns
    K: np.ndarray  # len(kept) x len(dropped)
    dropped: list[int]

    def relations(self) -> list[str]:
        out = []
        for r, k in enumerate(self.kept):
            text = self.names[k]
            for c, d in zip(self.K[r], self.dropped):
                if c != 0:
                    mag = "" if abs(c) == 1 else f"{_num(abs(c))}*"
                    text += f" {'-' if c < 0 else '+'} {mag}{self.names[d]}"
            out.append(text)
        return out


def _num(x: float) -> str:
    return repr(float(x)) if x != round(x) else str(int(round(x)))


def _clean(x: float) -> float:
    """Integers and zeros exact; other coefficients (ratios of lengths) to 12 digits, what
    the least squares give them to."""
    r = round(x)
    if abs(x - r) < 1e-10:
        return float(r)
    return 0.0 if abs(x) < 1e-12 else float(f"{x:.12g}")


def closed(cl, ns: dict, base) -> NumericBase:
    """A closed structure's base parameters. ``ns``: its loop_rates and regressor_closed
    (a column per tree base parameter) as generated Python functions, with ``Singular``;
    ``base``: the tree's."""
    robot = cl.robot
    rng = np.random.default_rng(7)
    an = cl.an
    lims = [f.limits or (-np.pi, np.pi) for f in robot.actuated]
    grav = np.array([-9.81 for g in robot.gravity if not sp.sympify(g).is_number])
    rows = []
    tries = 0
    while len(rows) < SAMPLES and tries < 20 * SAMPLES:
        tries += 1
        qa = np.array([rng.uniform(lo, hi) for lo, hi in lims])
        q = an.solve(qa)
        # a draw the loops cannot reach (a parallel robot's legs: +-pi m without limits)
        # is drawn back towards the reference configuration, which they reach (every draw
        # of the bundled closed robots closes: their samples are unchanged)
        shrink = 0
        while q is None and shrink < 6:
            qa, shrink = qa / 2, shrink + 1
            q = an.solve(qa)
        if q is None:
            continue
        args = {"qa": qa, "qp": q[an.passive], "qda": rng.normal(size=len(qa)),
                "qdda": rng.normal(size=len(qa)), "grav": grav}
        try:
            ns["loop_rates"](*[args[a] for a in _arg_names(ns["loop_rates"])])
            phi = ns["regressor_closed"]
            rows.append(np.asarray(phi(*[args[a] for a in _arg_names(phi)]),
                                   dtype=float).reshape(len(qa), -1))
        except ns["Singular"]:
            continue
    if len(rows) < SAMPLES // 2:
        raise RuntimeError(f"{robot.name}: too few closed states for the base parameters")
    return from_samples(np.vstack(rows), [s.name for s in base.symbols], robot.name)


def parallel(st, ns: dict, base) -> NumericBase:
    """A parallel robot's base parameters as a closed structure's: ``ns["regressor_parallel"]``
    (Gamma_a = Phi_x chi, a column per tree base parameter) on platform poses around the
    reference configuration (``ParallelStructure.sample_poses``) and random rates."""
    robot = st.robot
    rng = np.random.default_rng(7)
    fn = ns["regressor_parallel"]
    grav = np.array([-9.81 for g in robot.gravity if not sp.sympify(g).is_number])
    rows = []
    for x in st.sample_poses(SAMPLES, rng, spread=3.0):
        args = {"x": x, "xd": rng.normal(size=st.m), "xdd": rng.normal(size=st.m),
                "grav": grav}
        try:
            rows.append(np.asarray(fn(*[args[a] for a in _arg_names(fn)]),
                                   dtype=float).reshape(st.m, -1))
        except ns["Singular"]:
            continue
    if len(rows) < SAMPLES // 2:
        raise RuntimeError(f"{robot.name}: too few platform poses for the base parameters")
    return from_samples(np.vstack(rows), [s.name for s in base.symbols], robot.name)


def floating(robot, ns: dict, names) -> NumericBase:
    """A floating-base tree's base parameters: ``ns["regressor_floating"]`` its regressor
    as a generated Python function (a column per symbolic standard parameter, ``names``)."""
    fn = ns["regressor_floating"]
    rng = np.random.default_rng(8)
    n = robot.dof
    grav = np.array([-9.81 for g in robot.gravity if not sp.sympify(g).is_number])
    rows = []
    for _ in range(SAMPLES + 4 * n):
        lims = [f.limits or (-np.pi, np.pi) for f in robot.joints]
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        args = {"q": np.array([rng.uniform(lo, hi) for lo, hi in lims]),
                "qd": rng.normal(size=n), "qdd": rng.normal(size=n),
                "V0": rng.normal(size=6), "dV0": rng.normal(size=6),
                "R0": (Q * np.sign(np.linalg.det(Q))).ravel(), "grav": grav}
        rows.append(np.asarray(fn(*[args[a] for a in _arg_names(fn)]),
                               dtype=float).reshape(6 + n, -1))
    return from_samples(np.vstack(rows), names, robot.name)


def coupled(robot, ns: dict, names) -> NumericBase:
    """The base parameters of a robot with mimic joints: ``ns["regressor"]`` its projected
    regressor G' Phi (``models.coupled.regressor_full``, a column per tree base parameter,
    ``names``) as a generated Python function, sampled on random independent states."""
    fn = ns["regressor"]
    rng = np.random.default_rng(9)
    m = robot.nq
    grav = np.array([-9.81 for g in robot.gravity if not sp.sympify(g).is_number])
    lims = [f.limits or (-np.pi, np.pi) for f in robot.independent]
    rows = []
    for _ in range(SAMPLES + 4 * m):
        args = {"q": np.array([rng.uniform(lo, hi) for lo, hi in lims]),
                "qd": rng.normal(size=m), "qdd": rng.normal(size=m), "grav": grav}
        rows.append(np.asarray(fn(*[args[a] for a in _arg_names(fn)]),
                               dtype=float).reshape(m, -1))
    return from_samples(np.vstack(rows), names, robot.name)


def from_samples(W: np.ndarray, names: list[str], what: str) -> NumericBase:
    """The base parameters of the regressor sampled as W (rows: samples, columns: the
    parameters ``names``)."""
    norms = np.linalg.norm(W, axis=0)
    live = [c for c in range(W.shape[1]) if norms[c] > 1e-12 * norms.max()]
    S = W[:, live] / norms[live]
    kept_local: list[int] = []
    for c in range(S.shape[1]):  # unit columns: a dependent one leaves sv ~ 1e-14
        trial = kept_local + [c]
        if np.linalg.svd(S[:, trial], compute_uv=False)[-1] > RANK_TOL:
            kept_local = trial
    kept = [live[c] for c in kept_local]
    dropped = [c for c in range(W.shape[1]) if c not in kept]
    K = np.zeros((len(kept), len(dropped)))
    if dropped:
        K, *_ = np.linalg.lstsq(W[:, kept], W[:, dropped], rcond=None)
        err = np.abs(W[:, kept] @ K - W[:, dropped]).max()
        if err > 1e-9 * max(1.0, np.abs(W).max()):
            raise RuntimeError(f"{what}: a dropped column of the regressor is no "
                               f"combination of the kept ones ({err:.2g})")
        K = np.vectorize(_clean)(K)
    return NumericBase(list(names), kept, K, dropped)


def _arg_names(fn) -> list[str]:
    import inspect

    return list(inspect.signature(fn).parameters)
