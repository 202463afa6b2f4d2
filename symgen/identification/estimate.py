"""Weighted least squares with standard deviations (Gautier & Khalil; Khalil & Dombre
ch. 12, "the weighted least-squares solution"):

1. ordinary least squares on the stacked system y = W x gives the residual of each joint's
   equations, hence sigma_j^2 = |rho_j|^2 / (r - c / n) (r samples, c parameters);
2. every equation of joint j is divided by sigma_j and the system solved again;
3. with the weighted residual variance s^2 = |rho_w|^2 / (n r - c), the covariance of x is
   s^2 (Ww' Ww)^-1: sigma_x, and the relative standard deviation %sigma = 100 sigma_x/|x|.
   Filtered and decimated residuals are still correlated from one sample to the next
   (lag-one autocorrelation rho of about 0.25 on simulated logs, where sigma_x then came
   out 13 % too small against the true errors); sigma_x is multiplied by
   sqrt((1 + rho) / (1 - rho)), the effective-sample-size correction of an AR(1) residual.

A system whose columns are dependent on the data (a joint that does not move, a trajectory
that does not excite a parameter) is refused with the parameters involved."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# scaled-column condition number past which the data cannot separate the parameters
MAX_CONDITION = 1e8
MIN_JOINT_RANGE = 1e-3  # rad or m: a joint whose range is below this never moved


class EstimateError(Exception):
    """The data cannot determine the parameters (the message says which and why)."""


@dataclass
class Estimate:
    names: list[str]
    x: np.ndarray
    sigma: np.ndarray
    joint_sigma: np.ndarray  # the weights' sigma_j (N m or N)
    condition_number: float  # of the weighted observation matrix
    equations: int
    autocorrelation: float = 0.0  # lag-one, of the weighted residual
    inflation: float = 1.0  # applied to sigma

    @property
    def rsd(self) -> np.ndarray:
        """Relative standard deviation in percent (inf for a zero estimate)."""
        with np.errstate(divide="ignore"):
            return np.where(self.x != 0, 100.0 * self.sigma / np.abs(self.x), np.inf)


def check_excitation(W: np.ndarray, names: list[str], q: np.ndarray,
                     labels: list[str]) -> None:
    """Refuse data that cannot separate the parameters, naming joints and parameters."""
    still = [(lab, float(np.ptp(q[:, j]))) for j, lab in enumerate(labels)
             if np.ptp(q[:, j]) < MIN_JOINT_RANGE]
    if still:
        raise EstimateError(
            "joint " + ", ".join(f"{lab} (range {r:.2g})" for lab, r in still) + " never "
            "moves in the log: the parameters of its link, rotor and friction cannot be "
            "identified; move every joint (symgen excite writes such a trajectory)")
    A = W.reshape(-1, W.shape[-1])
    norms = np.linalg.norm(A, axis=0)
    zero = [n for n, v in zip(names, norms) if v <= 1e-12 * max(norms.max(), 1e-300)]
    if zero:
        raise EstimateError(f"the log does not excite {', '.join(zero)} at all")
    _, s, vt = np.linalg.svd(A / norms, full_matrices=False)
    cond = s[0] / s[-1] if s[-1] > 0 else np.inf
    if cond > MAX_CONDITION:
        v = np.abs(vt[-1])
        worst = [names[k] for k in np.argsort(-v)[:4] if v[k] > 0.1]
        raise EstimateError(
            f"the log cannot separate {', '.join(worst)} (condition number {cond:.3g} of the "
            "scaled observation matrix): the trajectory does not excite them independently; "
            "record a richer one (symgen excite)")


def _solve(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least squares by QR with column scaling: (x, R of the scaled columns, scales)."""
    scale = np.linalg.norm(A, axis=0)
    scale[scale == 0] = 1.0
    Q, R = np.linalg.qr(A / scale)
    x = np.linalg.solve(R, Q.T @ b) / scale
    return x, R, scale


def wls(W: np.ndarray, y: np.ndarray, names: list[str]) -> Estimate:
    """Weighted least squares of y (r, n) = W (r, n, c) x (module text)."""
    r, n, c = W.shape
    if r * n <= c:
        raise EstimateError(f"{r * n} equations for {c} parameters: the log is too short")
    A = W.reshape(-1, c)
    x0, *_ = _solve(A, y.reshape(-1))
    res = (y - W @ x0).reshape(r, n)
    dof = max(r - c / n, 1.0)
    sig = np.sqrt((res ** 2).sum(axis=0) / dof)
    sig = np.maximum(sig, 1e-12 * max(sig.max(), 1e-300) + 1e-300)
    Aw = (W / sig[None, :, None]).reshape(-1, c)
    bw = (y / sig[None, :]).reshape(-1)
    x, R, scale = _solve(Aw, bw)
    rw = bw - Aw @ x
    s2 = float(rw @ rw) / max(r * n - c, 1)
    Rinv = np.linalg.inv(R)
    cov_scaled = s2 * (Rinv @ Rinv.T)
    rw2 = rw.reshape(r, n)
    if r > 2:
        num = float(np.sum(rw2[1:] * rw2[:-1]))
        rho = float(np.clip(num / max(float(np.sum(rw2 * rw2)), 1e-300), 0.0, 0.9))
    else:
        rho = 0.0
    inflation = float(np.sqrt((1.0 + rho) / (1.0 - rho)))
    sigma = inflation * np.sqrt(np.diag(cov_scaled)) / scale
    return Estimate(list(names), x, sigma, sig, float(np.linalg.cond(Aw)), r * n, rho,
                    inflation)


def predict(W: np.ndarray, x: np.ndarray) -> np.ndarray:
    return W @ x


def rms(residual: np.ndarray) -> np.ndarray:
    """Per joint RMS of a (samples, n) residual (NaN when there is no sample)."""
    if residual.shape[0] == 0:
        return np.full(residual.shape[1], np.nan)
    return np.sqrt(np.mean(residual ** 2, axis=0))
