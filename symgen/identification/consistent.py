"""Standard parameters from identified base parameters, and physically consistent ones.

A body's parameters about O_j (XX..ZZ, MX MY MZ, M) are physically consistent when its
pseudo-inertia matrix (Wensing, Kim & Slotine, "Linear matrix inequalities for physically
consistent inertial parameter identification", IEEE RA-L 2017)

    P = [[S, h], [h', m]],   S = tr(I)/2 * 1 - I,   h = (MX, MY, MZ)

is positive definite: m > 0, the inertia about the centre of mass positive definite with
the triangle inequalities. With rotor inertias and friction coefficients >= 0 and the
pseudo-inertias positive definite, A(q) is positive definite at every q.

``consistent`` minimizes the weighted residual |Aw [K phi; FO] - bw|^2 over the standard
parameters phi under these constraints, a semidefinite program (cvxpy, Clarabel), with a
small pull towards the table's numbers to choose among the sets that give the same base
parameters."""

from __future__ import annotations

import numpy as np

from .model import IdentificationModel

EPS = 1e-7  # smallest eigenvalue kept in a pseudo-inertia (kg, kg m, kg m^2)
PULL = 1e-6  # weight of |phi - prior|^2 against the weighted residual (per equation)


def _blocks(model: IdentificationModel):
    """(frame, start index in phi, is_joint) for every frame."""
    out, k = [], 0
    for f in model.unknown.frames:
        out.append((f.j, k, f.is_joint))
        k += 13 if f.is_joint else 10
    return out


def pseudo_inertia(p: np.ndarray) -> np.ndarray:
    """4x4 pseudo-inertia of one body's XX XY XZ YY YZ ZZ MX MY MZ M."""
    XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M = p
    inertia = np.array([[XX, XY, XZ], [XY, YY, YZ], [XZ, YZ, ZZ]])
    P = np.zeros((4, 4))
    P[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    P[:3, 3] = P[3, :3] = (MX, MY, MZ)
    P[3, 3] = M
    return P


def _from_pseudo(P: np.ndarray) -> np.ndarray:
    S = P[:3, :3]
    inertia = np.trace(S) * np.eye(3) - S
    return np.array([inertia[0, 0], inertia[0, 1], inertia[0, 2], inertia[1, 1],
                     inertia[1, 2], inertia[2, 2], P[0, 3], P[1, 3], P[2, 3], P[3, 3]])


def problems(model: IdentificationModel, phi: np.ndarray) -> list[str]:
    """What makes ``phi`` physically impossible (empty when consistent)."""
    out = []
    for j, k, joint in _blocks(model):
        lam = np.linalg.eigvalsh(pseudo_inertia(phi[k:k + 10]))
        if lam.min() <= 0:
            out.append(f"frame {j}: pseudo-inertia not positive definite (smallest "
                       f"eigenvalue {lam.min():.3g}; mass {phi[k + 9]:.3g} kg)")
        if joint:
            for name, v in zip(("IA", "FS", "FV"), phi[k + 10:k + 13]):
                if v < 0:
                    out.append(f"frame {j}: {name}{j} = {v:.3g} < 0")
    return out


def inertia_positive(model: IdentificationModel, chi: np.ndarray, samples: int = 1000,
                     seed: int = 0) -> float:
    """Smallest eigenvalue of A(q) over random q within the limits, A from the regressor:
    A e_k = Phi(q, 0, e_k) chi - Phi(q, 0, 0) chi."""
    rng = np.random.default_rng(seed)
    n = model.n
    lo = np.array([f.limits[0] if f.limits else -np.pi for f in model.robot.joints])
    hi = np.array([f.limits[1] if f.limits else np.pi for f in model.robot.joints])
    q = rng.uniform(lo, hi, (samples, n))
    zero = np.zeros((samples, n))
    base = model.batch_regressor(q, zero, zero) @ chi
    A = np.empty((samples, n, n))
    for k in range(n):
        e = np.zeros((samples, n))
        e[:, k] = 1.0
        A[:, :, k] = model.batch_regressor(q, zero, e) @ chi - base
    A = 0.5 * (A + A.transpose(0, 2, 1))
    return float(np.linalg.eigvalsh(A).min())


def nearest_standard(model: IdentificationModel, chi: np.ndarray) -> np.ndarray:
    """The standard set closest to the table's numbers whose base parameters are ``chi``:
    phi = prior + pinv(K) (chi - K prior). Not necessarily physical."""
    K = model.K
    return model.prior + np.linalg.pinv(K) @ (chi - K @ model.prior)


def consistent(model: IdentificationModel, Aw: np.ndarray, bw: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
    """(phi, offsets): the physically consistent standard set minimizing the weighted
    residual of the stacked system Aw [K phi; FO] = bw (module text)."""
    import cvxpy as cp

    n, p = model.n, model.K.shape[1]
    scale = np.linalg.norm(Aw, axis=0)
    scale[scale == 0] = 1.0
    Q, R = np.linalg.qr(Aw / scale)
    target = Q.T @ bw
    Rs = R * scale  # Aw = Q R diag(scale): acts on the unscaled parameters
    phi = cp.Variable(p)
    fo = cp.Variable(n)
    z = cp.hstack([model.K @ phi, fo])
    residual = cp.sum_squares(Rs @ z - target)
    pull = PULL * Aw.shape[0] * cp.sum_squares(phi - model.prior)
    cons = []
    for _, k, joint in _blocks(model):
        XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M = (phi[k + i] for i in range(10))
        tr = 0.5 * (XX + YY + ZZ)
        P = cp.bmat([[tr - XX, -XY, -XZ, MX], [-XY, tr - YY, -YZ, MY],
                     [-XZ, -YZ, tr - ZZ, MZ], [MX, MY, MZ, M]])
        cons.append(0.5 * (P + P.T) >> EPS * np.eye(4))
        if joint:
            cons.append(phi[k + 10:k + 13] >= 0)
    prob = cp.Problem(cp.Minimize(residual + pull), cons)
    try:
        prob.solve(solver=cp.CLARABEL)
    except cp.SolverError:
        prob.solve(solver=cp.SCS, eps=1e-9, max_iters=200000)
    if phi.value is None:
        raise RuntimeError(f"the semidefinite program did not solve ({prob.status})")
    out = np.array(phi.value, dtype=float)
    for _, k, joint in _blocks(model):  # the solver's last digits may break P > 0 by 1e-9
        lam, V = np.linalg.eigh(pseudo_inertia(out[k:k + 10]))
        if lam.min() < EPS:
            out[k:k + 10] = _from_pseudo(V @ np.diag(np.maximum(lam, EPS)) @ V.T)
        if joint:
            out[k + 10:k + 13] = np.maximum(out[k + 10:k + 13], 0.0)
    return out, np.array(fo.value, dtype=float)
