"""iLQR reaching with the Panda, on symgen's generated models only (from Python).

    python examples/ilqr_reaching.py [--iterations 60] [--horizon 100] [--pinocchio]
                                     [--plot docs/ilqr_reaching.png] [--out examples/out]

The arm starts at rest and must bring its tool (the hand's TCP, ``robots/panda.yaml``'s E)
to a point 0.35 m away in one second, at rest, with torques close to gravity compensation.
Iterative LQR (Li & Todorov 2004; Tassa, Erez & Todorov 2012, with their regularization
and line search) on the state x = [q; qd], the control u = tau and a semi-implicit Euler
step of the direct dynamic model:

    qd+ = qd + h qdd(q, qd, u),   q+ = q + h qd+

Each iteration needs, along the trajectory, qdd and its derivatives (``ddm_derivatives``:
dqdd/dq, dqdd/dqd and A^-1 = dqdd/dtau), the gravity torques and their derivative
(``gravity``, ``gravity_derivatives``: the running cost is |u - Q(q)|^2 in R), and the
tool's position and Jacobian at the end (``dgm``, ``jacobian_tool``). They come from the
generated C through ``panda_compiled.py`` (symgen.generated_module(..., compiled=True)),
the linearization of the whole trajectory in one batched call. The models are generated
into ``--out`` on the first run (about 10 s), then reused.

``--pinocchio`` runs the same loop on Pinocchio's analytical derivatives
(computeABADerivatives, computeGeneralizedGravityDerivatives, the frame Jacobian) of the
same URDF (example-robot-data's panda.urdf, fingers locked; the URDF's damping added as
symgen's viscous friction FV) and prints both times per iteration; the two converge to
the same trajectory.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
MODELS = ("dgm", "jacobian", "ddm", "gravity", "ddm_derivatives", "gravity_derivatives")


def generated_panda(out: Path):
    """The compiled Python module of the Panda's models, generated into ``out`` once, and
    the table (its placement Z of frame 0 in the base link)."""
    import symgen

    robot = symgen.load(ROOT / "robots" / "panda.yaml")
    folder = out / "panda"
    if not (folder / "panda_compiled.py").is_file():
        built = symgen.build(robot, MODELS)
        symgen.write(folder, symgen.render(robot, built, ["c", "python"], models=MODELS))
    return symgen.generated_module("panda", out, compiled=True), robot


class Symgen:
    """The dynamics and the tool's kinematics from the generated module: dgm is the tool's
    pose in the base link (Z 0Tn E), jacobian_tool its Jacobian in frame 0, turned into the
    base link by Z's rotation."""

    def __init__(self, panda, robot):
        self.m = panda
        self.n = 7
        self.RZ = np.array(robot.Z, dtype=float)[:3, :3]

    def qdd(self, q, qd, u):
        return self.m.ddm(q, qd, u)

    def linearize(self, Q, QD, U):
        """qdd, dqdd/dq, dqdd/dqd, A^-1 at every step (arrays of states: one call)."""
        return self.m.ddm_derivatives(Q, QD, U)

    def gravity(self, Q):
        return self.m.gravity(Q), self.m.gravity_derivatives(Q)

    def tool(self, q):
        """Tool position in frame 0 and its 3 x n Jacobian."""
        return self.m.dgm(q)[:3, 3].copy(), self.RZ @ self.m.jacobian_tool(q)[:3]


class Pinocchio:
    """The same quantities from Pinocchio (its own URDF parser), friction FV added."""

    def __init__(self, fv):
        import site

        import pinocchio as pin

        erd = None
        for base in site.getsitepackages():
            p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
            if p.is_dir():
                erd = p
        if erd is None:
            raise SystemExit("--pinocchio needs example-robot-data (pip install "
                             "example-robot-data)")
        full = pin.buildModelFromUrdf(str(erd / "panda_description/urdf/panda.urdf"))
        lock = [full.getJointId(nm) for nm in full.names[1:] if "finger" in nm]
        self.model = pin.buildReducedModel(full, lock, pin.neutral(full))
        self.data = self.model.createData()
        self.frame = self.model.getFrameId("panda_hand_tcp")
        self.pin, self.fv, self.n = pin, np.asarray(fv), 7

    def qdd(self, q, qd, u):
        return self.pin.aba(self.model, self.data, q, qd, u - self.fv * qd)

    def linearize(self, Q, QD, U):
        pin, m, d = self.pin, self.model, self.data
        out = [np.zeros((len(Q), self.n))] + [np.zeros((len(Q), self.n, self.n))
                                              for _ in range(3)]
        for k, (q, qd, u) in enumerate(zip(Q, QD, U)):
            dq, dv, Minv = pin.computeABADerivatives(m, d, q, qd, u - self.fv * qd)
            Minv = np.triu(Minv) + np.triu(Minv, 1).T
            out[0][k], out[1][k], out[3][k] = d.ddq, dq, Minv
            out[2][k] = dv - Minv * self.fv  # -A^-1 diag(FV)
        return out

    def gravity(self, Q):
        pin, m, d = self.pin, self.model, self.data
        G = np.array([pin.computeGeneralizedGravity(m, d, q) for q in Q])
        dG = np.array([pin.computeGeneralizedGravityDerivatives(m, d, q) for q in Q])
        return G, dG

    def tool(self, q):
        pin, m, d = self.pin, self.model, self.data
        pin.framesForwardKinematics(m, d, q)
        pin.computeJointJacobians(m, d, q)
        J = pin.getFrameJacobian(m, d, self.frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return d.oMf[self.frame].translation.copy(), J[:3]


class Problem:
    """Costs: sum_k 1/2 (u_k - Q(q_k))' R (u_k - Q(q_k)) + w_v |qd_k|^2 / 2, and at the end
    w_p |p(q_T) - p*|^2 / 2 + w_t |qd_T|^2 / 2."""

    def __init__(self, dyn, target, horizon, h, r=1e-2, wv=1e-2, wp=1e5, wt=300):
        self.dyn, self.target, self.T, self.h = dyn, np.asarray(target), horizon, h
        self.r, self.wv, self.wp, self.wt = r, wv, wp, wt
        self.n = dyn.n

    def rollout(self, x0, U, X=None, K=None, k_ff=None, alpha=1.0):
        """States from x0 under U (or the feedback policy around X when K is given)."""
        n, h = self.n, self.h
        Xn = np.zeros((self.T + 1, 2 * n))
        Un = np.array(U, float)
        Xn[0] = x0
        for t in range(self.T):
            if K is not None:
                Un[t] = U[t] + alpha * k_ff[t] + K[t] @ (Xn[t] - X[t])
            q, qd = Xn[t, :n], Xn[t, n:]
            qd2 = qd + h * self.dyn.qdd(q, qd, Un[t])
            Xn[t + 1] = np.r_[q + h * qd2, qd2]
        return Xn, Un

    def cost(self, X, U):
        n = self.n
        G, _ = self.dyn.gravity(X[:-1, :n])
        run = 0.5 * self.r * np.sum((U - G) ** 2) + 0.5 * self.wv * np.sum(X[:-1, n:] ** 2)
        p, _ = self.dyn.tool(X[-1, :n])
        return run + 0.5 * self.wp * np.sum((p - self.target) ** 2) \
            + 0.5 * self.wt * np.sum(X[-1, n:] ** 2)

    def backward(self, X, U, mu):
        """Feedforward k and gains K from the linearized dynamics and quadratized cost;
        None when Q_uu is not positive definite (more regularization). The derivatives of
        every step are taken at once (batched); the recursion itself is sequential."""
        n, h, T, r = self.n, self.h, self.T, self.r
        Q, QD = X[:-1, :n], X[:-1, n:]
        _, Aq, Av, Minv = self.dyn.linearize(Q, QD, U)
        G, dG = self.dyn.gravity(Q)
        eye = np.eye(n)
        # x+ = [q + h qd+; qd+], qd+ = qd + h qdd: fx, fu of every step
        fv = np.concatenate([h * Aq, eye + h * Av], axis=2)  # d qd+/dx, (T, n, 2n)
        top = np.concatenate([np.broadcast_to(eye, (T, n, n)),
                              np.broadcast_to(h * eye, (T, n, n))], axis=2) + h * fv
        fx = np.concatenate([top, fv], axis=1)
        fu = np.concatenate([h * h * Minv, h * Minv], axis=1)
        res = U - G
        lx = np.concatenate([-r * np.einsum("tji,tj->ti", dG, res), self.wv * QD], axis=1)
        lu = r * res
        lxx = np.zeros((T, 2 * n, 2 * n))
        lxx[:, :n, :n] = r * np.einsum("tki,tkj->tij", dG, dG)
        lxx[:, n:, n:] = self.wv * eye
        lux = np.concatenate([-r * dG, np.zeros((T, n, n))], axis=2)
        p, Jp = self.dyn.tool(X[-1, :n])
        Vx = np.concatenate([self.wp * Jp.T @ (p - self.target), self.wt * X[-1, n:]])
        Vxx = np.zeros((2 * n, 2 * n))
        Vxx[:n, :n] = self.wp * Jp.T @ Jp
        Vxx[n:, n:] = self.wt * eye
        k_ff, K = np.zeros((T, n)), np.zeros((T, n, 2 * n))
        for t in reversed(range(T)):
            A, B = fx[t], fu[t]
            VA, VB = Vxx @ A, Vxx @ B
            Qx, Qu = lx[t] + A.T @ Vx, lu[t] + B.T @ Vx
            Qxx, Quu, Qux = lxx[t] + A.T @ VA, r * eye + B.T @ VB, lux[t] + B.T @ VA
            BB, BA = B.T @ B, B.T @ A
            try:
                np.linalg.cholesky(Quu + mu * BB)
            except np.linalg.LinAlgError:
                return None
            sol = np.linalg.solve(Quu + mu * BB, np.column_stack([Qu, Qux + mu * BA]))
            k_ff[t], K[t] = -sol[:, 0], -sol[:, 1:]
            KQ = K[t].T @ Quu
            Vx = Qx + KQ @ k_ff[t] + K[t].T @ Qu + Qux.T @ k_ff[t]
            Vxx = Qxx + KQ @ K[t] + K[t].T @ Qux + Qux.T @ K[t]
            Vxx = 0.5 * (Vxx + Vxx.T)
        return k_ff, K


def ilqr(problem: Problem, x0, iterations: int, tol: float = 1e-7, verbose: bool = True):
    """(states, controls, cost per iteration, seconds per iteration)."""
    n = problem.n
    U, _ = problem.dyn.gravity(np.tile(x0[:n], (problem.T, 1)))  # hold still
    X, U = problem.rollout(x0, U)
    J = problem.cost(X, U)
    costs, seconds = [J], []
    mu = 1e-6
    for it in range(iterations):
        t0 = time.perf_counter()
        step = None
        while step is None:
            step = problem.backward(X, U, mu)
            if step is None:
                mu = max(mu * 10, 1e-6)
        k_ff, K = step
        accepted = False
        for alpha in 0.5 ** np.arange(10):
            Xn, Un = problem.rollout(x0, U, X, K, k_ff, alpha)
            Jn = problem.cost(Xn, Un)
            if Jn < J:
                accepted = True
                break
        seconds.append(time.perf_counter() - t0)
        if not accepted:
            mu = max(mu * 10, 1e-6)
            if mu > 1e10:
                break
            continue
        mu = max(mu / 10, 1e-9)
        done = (J - Jn) < tol * J
        X, U, J = Xn, Un, Jn
        costs.append(J)
        if verbose:
            print(f"  iteration {it + 1:3d}: cost {J:.6g} (step {alpha:g})")
        if done:
            break
    return X, U, np.array(costs), np.array(seconds)


def plot(path: Path, problem, X, U, costs, h):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = problem.n
    t = np.arange(len(X)) * h
    P = np.array([problem.dyn.tool(x[:n])[0] for x in X])
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ax[0].semilogy(np.arange(len(costs)), costs, "o-", ms=3)
    ax[0].set(xlabel="iteration", ylabel="cost", title="iLQR cost")
    for j in range(n):
        ax[1].plot(t, X[:, j], label=f"q{j + 1}")
    ax[1].set(xlabel="t (s)", ylabel="rad", title="joint trajectory")
    ax[1].legend(fontsize=7, ncol=2)
    ax[2].plot(t, np.linalg.norm(P - problem.target, axis=1) * 1000)
    ax[2].set(xlabel="t (s)", ylabel="mm", title="tool to target distance")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=60)
    ap.add_argument("--horizon", type=int, default=100, help="steps of h = 0.01 s")
    ap.add_argument("--plot", type=Path, default=None, help="PNG of the cost and trajectory")
    ap.add_argument("--pinocchio", action="store_true",
                    help="the same loop on Pinocchio's derivatives, for the time")
    ap.add_argument("--out", type=Path, default=ROOT / "examples" / "out",
                    help="folder of the generated models")
    args = ap.parse_args(argv)
    h = 0.01
    panda, robot = generated_panda(args.out)
    dyn = Symgen(panda, robot)
    q0 = np.array([0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8])
    x0 = np.r_[q0, np.zeros(7)]
    start = dyn.tool(q0)[0]
    target = start + np.array([0.15, 0.25, 0.2])
    print(f"tool from {np.round(start, 3)} to {np.round(target, 3)} m in "
          f"{args.horizon * h:g} s")
    problem = Problem(dyn, target, args.horizon, h)
    X, U, costs, secs = ilqr(problem, x0, args.iterations)
    err = np.linalg.norm(dyn.tool(X[-1, :7])[0] - target)
    print(f"symgen: {len(costs) - 1} iterations, cost {costs[0]:.4g} -> {costs[-1]:.4g}, "
          f"final distance {err * 1000:.2f} mm, speed {np.linalg.norm(X[-1, 7:]):.2e} rad/s, "
          f"{np.median(secs) * 1000:.1f} ms per iteration (median)")
    t0 = time.perf_counter()
    for _ in range(10):
        dyn.linearize(X[:-1, :7], X[:-1, 7:], U)
    lin = (time.perf_counter() - t0) / 10
    print(f"  linearization of the {args.horizon} steps (ddm_derivatives, one batch): "
          f"{lin * 1e3:.3f} ms")
    if args.pinocchio:
        pdyn = Pinocchio([float(f.inertia["FV"]) for f in robot.joints])
        pproblem = Problem(pdyn, target, args.horizon, h)
        PX, PU, pcosts, psecs = ilqr(pproblem, x0, args.iterations, verbose=False)
        t0 = time.perf_counter()
        for _ in range(10):
            pdyn.linearize(X[:-1, :7], X[:-1, 7:], U)
        plin = (time.perf_counter() - t0) / 10
        print(f"pinocchio: {len(pcosts) - 1} iterations, cost {pcosts[-1]:.4g}, "
              f"{np.median(psecs) * 1000:.1f} ms per iteration (median); linearization "
              f"{plin * 1e3:.3f} ms; trajectories differ by "
              f"{np.abs(PX - X).max():.1e} rad")
    if args.plot:
        plot(args.plot, problem, X, U, costs, h)
        print(f"wrote {args.plot}")
    return costs


if __name__ == "__main__":
    main()
