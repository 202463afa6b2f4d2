"""Independent references for the derivatives of the dynamics (issue 31): Pinocchio's
analytical derivatives (Carpentier & Mansard, RSS 2018) with symgen's friction and rotor
inertia, in symgen's joint order, for fixed and floating (free-flyer) bases.

The Pinocchio model comes from the table through the independent path of
``helpers.khalil.pinocchio_model`` (numpy Khalil-Kleinfinger -> SE3) with the numeric
standard parameters of ``helpers.dynamics.pinocchio_dynamics`` (armature = IA); nothing here
uses symgen's algebra.

Fixed base (course eqs. [79]-[89] for the IDM, friction FS sign(q̇) + FV q̇, rotor inertia
IA q̈; Pinocchio's rnea has no friction, so it is added here):

- ``rnea_derivatives``: τ, ∂τ/∂q, ∂τ/∂q̇ (= Pinocchio's + diag(FV), away from q̇ = 0
  where sign is flat), ∂τ/∂q̈ = A(q) with IA on the diagonal.
- ``aba_derivatives``: q̈ = A⁻¹(τ - friction - C q̇ - Q) (Pinocchio's aba at τ - friction),
  ∂q̈/∂q (Pinocchio's), ∂q̈/∂q̇ = Pinocchio's - A⁻¹ diag(FV), A⁻¹ = ∂q̈/∂τ.
- ``gravity_derivatives``: Q(q) and ∂Q/∂q.

Floating base. symgen (README "Floating bases") takes the joint variables qj, q̇, the base
twist V0 = [v0; ω0] in frame 0, dV0 = [a0; ω̇0] with a0 the classical acceleration of O_0
in frame 0, R0 (frame 0 in the world) and gravity g in the world (entering as γ = R0ᵀ g).
Pinocchio's free flyer: q = [p; quat (x, y, z, w); qj], v = [v0; ω0; q̇] (the same V0,
local), a = v̇ = [a_s; ω̇0; q̈] with a_s = a0 - ω0 × v0 (the time derivative of the
components of v0 in the moving frame; the "spatial" acceleration), generalized force
[F0; τ] with F0 = [f0; m0] the wrench at O_0 in frame 0 (symgen's F0). Pinocchio's ∂/∂q is
in the tangent space: column k of ∂f/∂q is d/dε f(integrate(q, ε e_k)) at ε = 0, and
integrate moves the base by the right (local) exponential: M(q ⊕ δ) = M(q) exp6(δ), so
δ = [δp; δθ; δqj] with δp a displacement in frame 0 and δθ a rotation vector in frame 0
(R0 -> R0 exp([δθ]×)); ∂/∂v holds v̇ = [a_s; ω̇0; q̈] fixed (checked numerically in
tests/test_derivatives_reference.py against central differences through pin.integrate).

What symgen should output for a floating base, to compare directly with Pinocchio: the
derivatives of [F0; τ] (IDM) and of v̇ = [a_s; ω̇0; q̈] (DDM) with respect to δ (6 + n
columns) and v = [v0; ω0; q̇] (6 + n columns), at fixed v̇ (IDM) or fixed [F0; τ] (DDM):
exactly ``rnea_derivatives_floating`` / ``aba_derivatives_floating``. Written with the
derivatives in symgen's own variables (subscript c: at fixed classical a0, R0 -> R0
exp([δθ]×)) and A the floating inertia matrix (A[:, :3] = ∂[F0; τ]/∂a0):

- ∂/∂δp = 0 (translation invariance: nothing depends on the base position);
- ∂/∂δθ = ∂/∂γ [γ]× = -A[:, :3] [γ]× (gravity is a base acceleration -γ), the same in both
  conventions since a_s does not depend on the configuration;
- ∂/∂qj, ∂/∂q̇: the same in both conventions;
- ∂/∂v0 = (∂/∂v0)_c + A[:, :3] [ω0]×, where (∂/∂v0)_c = 0: with the classical
  acceleration of O_0 given, Newton-Euler never uses v0;
- ∂/∂ω0 = (∂/∂ω0)_c - A[:, :3] [v0]×;
  (both from a0 = a_s + ω0 × v0: ∂(ω0 × v0)/∂v0 = [ω0]×, ∂(ω0 × v0)/∂ω0 = -[v0]×).
- DDM: v̇ = [a0 - ω0 × v0; ω̇0; q̈] from symgen's dV0 and q̈, so the a_s rows are
  (∂a0/∂x)_c - ∂(ω0 × v0)/∂x: -[ω0]× on the v0 columns, +[v0]× on the ω0 columns; the
  other rows, and every ∂/∂δ, ∂/∂τ column, are unchanged; ∂v̇/∂[F0; τ] = A⁻¹.

``to_classical`` / ``from_classical`` convert between the two (tests check both against
central differences of pin.rnea / pin.aba written in symgen's variables).

Pinocchio 4.x (Python): ``computeRNEADerivatives(model, data, q, v, a)`` returns
(dtau_dq, dtau_dv, dtau_da = M), ``computeABADerivatives(model, data, q, v, tau)`` returns
(ddq_dq, ddq_dv, ddq_dtau = Minv) and leaves q̈ in data.ddq,
``computeGeneralizedGravityDerivatives(model, data, q)`` returns dg_dq; every matrix
nv x nv, and rnea, aba and both derivatives include model.armature. In C++ the same
functions fill data.dtau_dq, data.dtau_dv, data.M, data.ddq_dq, data.ddq_dv, data.Minv
(M and Minv to be read from their upper triangle), and the gravity one takes the output
matrix as a fourth argument.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dynamics import friction, pinocchio_dynamics


def skew(w) -> np.ndarray:
    """[w]×: skew(w) @ x = w × x."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _sym(M: np.ndarray) -> np.ndarray:
    """The full symmetric matrix from one whose upper triangle is right (Pinocchio fills
    only the upper triangle of M and Minv in some versions and paths)."""
    return np.triu(M) + np.triu(M, 1).T


@dataclass
class Reference:
    """A Pinocchio model of a symgen robot with numeric standard parameters, and the
    permutations between symgen's joint order (``robot.joints``) and Pinocchio's indices
    (depth first; a tree's joints may be numbered differently)."""

    robot: object
    std: dict
    gravity: np.ndarray
    floating: bool
    model: object
    data: object
    iv: np.ndarray  # Pinocchio v index of symgen's joint k (6 + ... for a floating base)
    iq: np.ndarray  # Pinocchio q index of symgen's joint k
    fv: np.ndarray  # FV of every joint, symgen's order

    @property
    def n(self) -> int:
        return self.robot.dof

    @property
    def perm(self) -> np.ndarray:
        """Pinocchio v indices of symgen's variables ([base 6;] joints)."""
        base = list(range(6)) if self.floating else []
        return np.array(base + list(self.iv), dtype=int)

    def friction(self, qd) -> np.ndarray:
        return friction(self.robot, self.std, qd)

    def _cut(self, M: np.ndarray) -> np.ndarray:
        """An nv x nv Pinocchio matrix in symgen's order."""
        p = self.perm
        return M[np.ix_(p, p)]

    def _vec(self, x: np.ndarray) -> np.ndarray:
        return x[self.perm]


def reference(robot, std, gravity, floating: bool = False) -> Reference:
    """The Pinocchio model of ``robot`` with the standard parameters ``std``
    (``helpers.dynamics.standard_values``) and gravity (frame 0 for a fixed base, the world
    for a floating one). ``floating``: a free-flyer root joint carries the base link."""
    model, ids, data = pinocchio_dynamics(robot, std, np.asarray(gravity, float), floating)
    iv = np.array([model.joints[ids[f.j]].idx_v for f in robot.joints], dtype=int)
    iq = np.array([model.joints[ids[f.j]].idx_q for f in robot.joints], dtype=int)
    fv = np.array([float(std[f.j]["FV"]) for f in robot.joints])
    return Reference(robot, std, np.asarray(gravity, float), floating, model, data, iv, iq,
                     fv)


# --- fixed base -------------------------------------------------------------------------

def _fixed_q(ref: Reference, q, pinq=None):
    out = np.zeros(ref.model.nq) if pinq is None else np.array(pinq, float)
    out[ref.iq] = q
    return out


def _fixed_v(ref: Reference, x):
    out = np.zeros(ref.model.nv)
    out[ref.iv] = x
    return out


def rnea(ref: Reference, q, qd, qdd) -> np.ndarray:
    """τ of symgen's IDM: Pinocchio's rnea (armature IA) + FS sign(q̇) + FV q̇."""
    import pinocchio as pin

    tau = pin.rnea(ref.model, ref.data, _fixed_q(ref, q), _fixed_v(ref, qd), _fixed_v(ref, qdd))
    return tau[ref.iv] + ref.friction(qd)


def rnea_derivatives(ref: Reference, q, qd, qdd):
    """(τ, ∂τ/∂q, ∂τ/∂q̇, ∂τ/∂q̈ = A) of the IDM with friction and rotor inertia, n x n in
    symgen's order, from pin.computeRNEADerivatives."""
    import pinocchio as pin

    assert not ref.floating
    dq, dv, da = pin.computeRNEADerivatives(ref.model, ref.data, _fixed_q(ref, q),
                                            _fixed_v(ref, qd), _fixed_v(ref, qdd))
    tau = ref.data.tau[ref.iv] + ref.friction(qd)
    return (tau, ref._cut(dq).copy(), ref._cut(dv) + np.diag(ref.fv),
            ref._cut(_sym(np.asarray(da))).copy())


def aba(ref: Reference, q, qd, tau) -> np.ndarray:
    """q̈ of symgen's DDM: Pinocchio's aba at τ - friction."""
    import pinocchio as pin

    u = _fixed_v(ref, np.asarray(tau, float) - ref.friction(qd))
    return pin.aba(ref.model, ref.data, _fixed_q(ref, q), _fixed_v(ref, qd), u)[ref.iv]


def aba_derivatives(ref: Reference, q, qd, tau):
    """(q̈, ∂q̈/∂q, ∂q̈/∂q̇, A⁻¹ = ∂q̈/∂τ) of the DDM with friction and rotor inertia, from
    pin.computeABADerivatives at τ - friction (∂q̈/∂q̇ gets -A⁻¹ diag(FV))."""
    import pinocchio as pin

    assert not ref.floating
    u = _fixed_v(ref, np.asarray(tau, float) - ref.friction(qd))
    dq, dv, dtau = pin.computeABADerivatives(ref.model, ref.data, _fixed_q(ref, q),
                                             _fixed_v(ref, qd), u)
    Minv = ref._cut(_sym(np.asarray(dtau)))
    qdd = ref.data.ddq[ref.iv].copy()
    return qdd, ref._cut(dq).copy(), ref._cut(dv) - Minv @ np.diag(ref.fv), Minv


def gravity(ref: Reference, q) -> np.ndarray:
    import pinocchio as pin

    return pin.computeGeneralizedGravity(ref.model, ref.data, _fixed_q(ref, q))[ref.iv].copy()


def gravity_derivatives(ref: Reference, q):
    """(Q, ∂Q/∂q) from pin.computeGeneralizedGravityDerivatives."""
    import pinocchio as pin

    qq = _fixed_q(ref, q)
    dQ = pin.computeGeneralizedGravityDerivatives(ref.model, ref.data, qq)
    return gravity(ref, q), ref._cut(np.asarray(dQ)).copy()


# --- floating base ----------------------------------------------------------------------

@dataclass
class FloatingState:
    """One state in both conventions. symgen: qj, qd, V0 = [v0; ω0], dV0 = [a0; ω̇0]
    (classical a0), R0, qdd; Pinocchio: q = [p; quat; qj], v = [V0; qd],
    a = [a0 - ω0 × v0; ω̇0; qdd] (its indices)."""

    qj: np.ndarray
    qd: np.ndarray
    V0: np.ndarray
    R0: np.ndarray
    pos: np.ndarray
    dV0: np.ndarray | None = None
    qdd: np.ndarray | None = None

    def pin_q(self, ref: Reference) -> np.ndarray:
        import pinocchio as pin

        q = np.zeros(ref.model.nq)
        q[:3] = self.pos
        q[3:7] = pin.Quaternion(np.asarray(self.R0, float)).normalized().coeffs()
        q[ref.iq] = self.qj
        return q

    def pin_v(self, ref: Reference) -> np.ndarray:
        v = np.zeros(ref.model.nv)
        v[:6] = self.V0
        v[ref.iv] = self.qd
        return v

    def pin_a(self, ref: Reference) -> np.ndarray:
        a = np.zeros(ref.model.nv)
        v0, w0 = self.V0[:3], self.V0[3:]
        a[:3] = self.dV0[:3] - np.cross(w0, v0)
        a[3:6] = self.dV0[3:]
        a[ref.iv] = self.qdd
        return a


def random_floating_state(ref: Reference, rng) -> FloatingState:
    import pinocchio as pin

    n = ref.n
    R0 = pin.Quaternion(rng.normal(size=4)).normalized().toRotationMatrix()
    qj = rng.uniform(-1.2, 1.2, n)
    for k, f in enumerate(ref.robot.joints):
        if f.sigma == 1:
            qj[k] = rng.uniform(-0.3, 0.3)
    qd = rng.uniform(0.2, 1.5, n) * rng.choice([-1.0, 1.0], n)  # away from q̇ = 0 (sign)
    return FloatingState(qj=qj, qd=qd, V0=rng.normal(size=6), R0=R0, pos=rng.normal(size=3),
                         dV0=rng.normal(size=6), qdd=rng.normal(size=n))


def rnea_floating(ref: Reference, s: FloatingState) -> np.ndarray:
    """[F0; τ] of symgen's idm_floating: Pinocchio's rnea with the free flyer (+ friction)."""
    import pinocchio as pin

    out = pin.rnea(ref.model, ref.data, s.pin_q(ref), s.pin_v(ref), s.pin_a(ref))
    out = ref._vec(out).copy()
    out[6:] += ref.friction(s.qd)
    return out


def rnea_derivatives_floating(ref: Reference, s: FloatingState):
    """([F0; τ], ∂/∂δ, ∂/∂v, A) in Pinocchio's convention (tangent δ = [δp; δθ; δqj] in
    frame 0, v = [v0; ω0; q̇], at fixed v̇ = [a_s; ω̇0; q̈]), (6+n) x (6+n), symgen's joint
    order, friction on the joint block."""
    import pinocchio as pin

    assert ref.floating
    dq, dv, da = pin.computeRNEADerivatives(ref.model, ref.data, s.pin_q(ref), s.pin_v(ref),
                                            s.pin_a(ref))
    out = ref._vec(ref.data.tau).copy()
    out[6:] += ref.friction(s.qd)
    dv = ref._cut(dv).copy()
    dv[6:, 6:] += np.diag(ref.fv)
    return out, ref._cut(dq).copy(), dv, ref._cut(_sym(np.asarray(da))).copy()


def aba_floating(ref: Reference, s: FloatingState, tau, F0) -> np.ndarray:
    """v̇ = [a_s; ω̇0; q̈] (Pinocchio's convention) for joint torques τ and the wrench F0
    on the base (frame 0), friction subtracted from τ."""
    import pinocchio as pin

    u = np.zeros(ref.model.nv)
    u[:6] = F0
    u[ref.iv] = np.asarray(tau, float) - ref.friction(s.qd)
    return ref._vec(pin.aba(ref.model, ref.data, s.pin_q(ref), s.pin_v(ref), u)).copy()


def aba_derivatives_floating(ref: Reference, s: FloatingState, tau, F0):
    """(v̇, ∂v̇/∂δ, ∂v̇/∂v, A⁻¹ = ∂v̇/∂[F0; τ]) in Pinocchio's convention, symgen's order."""
    import pinocchio as pin

    assert ref.floating
    u = np.zeros(ref.model.nv)
    u[:6] = F0
    u[ref.iv] = np.asarray(tau, float) - ref.friction(s.qd)
    dq, dv, dtau = pin.computeABADerivatives(ref.model, ref.data, s.pin_q(ref), s.pin_v(ref),
                                             u)
    Minv = ref._cut(_sym(np.asarray(dtau))).copy()
    dv = ref._cut(dv).copy()
    dv[:, 6:] -= Minv[:, 6:] @ np.diag(ref.fv)
    return ref._vec(ref.data.ddq).copy(), ref._cut(dq).copy(), dv, Minv


def classical_base_acceleration(s: FloatingState, vdot) -> np.ndarray:
    """symgen's dV0 = [a0; ω̇0] from Pinocchio's v̇: a0 = a_s + ω0 × v0."""
    v0, w0 = s.V0[:3], s.V0[3:]
    return np.r_[vdot[:3] + np.cross(w0, v0), vdot[3:6]]


def gravity_floating(ref: Reference, s: FloatingState) -> np.ndarray:
    import pinocchio as pin

    return ref._vec(pin.computeGeneralizedGravity(ref.model, ref.data, s.pin_q(ref))).copy()


def gravity_derivatives_floating(ref: Reference, s: FloatingState):
    """(Q, ∂Q/∂δ) with the free flyer: Q's base rows are the wrench that holds the robot
    still; ∂/∂δp = 0, ∂/∂δθ = -A[:, :3] [R0ᵀ g]×."""
    import pinocchio as pin

    dQ = pin.computeGeneralizedGravityDerivatives(ref.model, ref.data, s.pin_q(ref))
    return gravity_floating(ref, s), ref._cut(np.asarray(dQ)).copy()


def to_classical(s: FloatingState, A, d_dv, rows: str = "idm"):
    """∂/∂v in symgen's own variables from Pinocchio's convention (columns v0, ω0 change).

    ``rows="idm"``: d_dv = ∂[F0; τ]/∂v at fixed v̇ -> at fixed dV0 = [a0; ω̇0; q̈]
    (subtract A[:, :3] [ω0]× from the v0 columns, add A[:, :3] [v0]× to the ω0 columns).
    ``rows="ddm"``: d_dv = ∂v̇/∂v at fixed [F0; τ] -> ∂[a0; ω̇0; q̈]/∂v (add [ω0]× to the
    a0 rows' v0 columns, subtract [v0]× from their ω0 columns); ``A`` unused."""
    v0, w0 = s.V0[:3], s.V0[3:]
    out = np.array(d_dv, float)
    if rows == "idm":
        out[:, 0:3] -= A[:, :3] @ skew(w0)
        out[:, 3:6] += A[:, :3] @ skew(v0)
    else:
        out[0:3, 0:3] += skew(w0)
        out[0:3, 3:6] -= skew(v0)
    return out


def from_classical(s: FloatingState, A, d_dv, rows: str = "idm"):
    """The inverse of ``to_classical``."""
    v0, w0 = s.V0[:3], s.V0[3:]
    out = np.array(d_dv, float)
    if rows == "idm":
        out[:, 0:3] += A[:, :3] @ skew(w0)
        out[:, 3:6] -= A[:, :3] @ skew(v0)
    else:
        out[0:3, 0:3] -= skew(w0)
        out[0:3, 3:6] += skew(v0)
    return out


def gravity_in_base(ref: Reference, s: FloatingState) -> np.ndarray:
    """γ = R0ᵀ g, gravity in frame 0 (symgen's floating models' only use of R0)."""
    return np.asarray(s.R0, float).T @ ref.gravity


# --- central differences ----------------------------------------------------------------

def central_jacobian(f, x, plus=None, h: float = 1e-3, dim: int | None = None) -> np.ndarray:
    """∂f/∂x by central differences with one Richardson step (error O(h⁴)):
    (4 D(h/2) - D(h)) / 3. ``plus(x, e)`` moves x by the tangent vector e of size ``dim``
    (default: x + e, dim = len(x))."""
    x = np.asarray(x, float)
    if plus is None:
        def plus(x, e):
            return x + e
    dim = len(x) if dim is None else dim
    cols = []
    for k in range(dim):
        def d(step, k=k):
            e = np.zeros(dim)
            e[k] = step
            return (np.asarray(f(plus(x, e)), float)
                    - np.asarray(f(plus(x, -e)), float)) / (2 * step)
        cols.append((4 * d(h / 2) - d(h)) / 3)
    return np.array(cols).T
