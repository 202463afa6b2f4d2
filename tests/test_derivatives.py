"""The derivative models (``--models ...,derivatives``, symgen/models/derivatives.py) in C
(gcc and clang) and Python:

- against Pinocchio's computeRNEADerivatives, computeABADerivatives and
  computeGeneralizedGravityDerivatives with symgen's friction and rotor inertia
  (``helpers.derivatives_reference``: models built from the table through the independent
  numpy Khalil-Kleinfinger path), fixed bases and free flyers (Pinocchio's tangent-space
  convention), and on real URDFs (the Panda and Solo 12 of example-robot-data, Pinocchio's
  own URDF parser);
- against central differences (one Richardson step) of the generated idm, ddm, gravity,
  idm_floating and ddm_floating themselves, on every bundled open robot (the floating
  models on the floating ones);
- batches equal to the scalar calls (C, bit for bit; the NumPy batches too), the C++ and
  MATLAB/Octave backends equal to the C and the Python on the RX-90, and no derivative
  models for a closed structure (README "Derivatives").

All to 1e-9 of the largest entry. The robots with the longest builds run under
``python -m pytest -m slow``."""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from helpers import derivatives_reference as dr
from helpers.dynamics import gravity_values, standard_values, std_vector
from helpers.generated import (
    CLibrary,
    check_c_batches,
    compile_shared,
    compilers,
    import_module,
)
from helpers.khalil import geom_vector, numeric_values
from helpers.tables import TABLE_PATHS

from symgen.codegen import build as codegen
from symgen.codegen.writer import write_folder
from symgen.description import table
from symgen.models.registry import applicable

pin = pytest.importorskip("pinocchio")

RTOL = 1e-9
# the default run: a fixed-base chain (rx90), a planar one and a branching floating tree with
# a prismatic joint (its fixed-base models too); the fixed-base tree5 and the larger arms
# are in the slow run (python -m pytest -m slow tests/test_derivatives.py)
FAST = ["rx90", "planar3r", "floating_tree"]
SLOW = ["tree5", "stanford", "puma560", "scara", "lwr4", "ur5", "panda", "solo12"]
ROBOTS = FAST + [pytest.param(r, marks=pytest.mark.slow) for r in SLOW]
FLOATING = ["floating_tree", pytest.param("solo12", marks=pytest.mark.slow)]
MODELS = ("idm", "ddm", "gravity", "derivatives")


def _close(got, want, what):
    want = np.asarray(want, float)
    scale = 1.0 + np.abs(want).max()
    err = np.abs(np.asarray(got, float).reshape(want.shape) - want).max() / scale
    assert err <= RTOL, f"{what}: {err:.2e} of the largest entry"


@dataclasses.dataclass
class Generated:
    robot: object
    py: object
    libs: dict  # compiler -> CLibrary
    programs: dict
    std: dict
    params: dict  # input name -> values (geom, base, std, grav)
    gravity: np.ndarray
    built: object

    def args(self, name, **state):
        return [state[i.name] if i.name in state else self.params[i.name]
                for i in self.programs[name].inputs]

    def call(self, name, **state):
        """The outputs of ``name`` from every C library and from Python (all equal to 1e-12
        of their size), as arrays; the C of gcc."""
        args = self.args(name, **state)
        outs = {cc: lib.call(name, *args) for cc, lib in self.libs.items()}
        py = getattr(self.py, name)(*args)
        py = py if isinstance(py, tuple) else (py,)
        ref = outs["gcc"] if isinstance(outs["gcc"], list) else [outs["gcc"]]
        for cc, out in outs.items():
            out = out if isinstance(out, list) else [out]
            for a, b in zip(out, ref):
                assert np.allclose(a, b, rtol=0, atol=1e-12 * (1 + np.abs(b).max())), cc
        for a, b in zip(py, ref):
            assert np.allclose(np.ravel(a), b, rtol=0, atol=1e-12 * (1 + np.abs(b).max()))
        return ref


_CACHE: dict[str, Generated] = {}


def _generate(name, root) -> Generated:
    if name in _CACHE:
        return _CACHE[name]
    robot = table.load(TABLE_PATHS[name])
    models = MODELS + (("floating",) if robot.floating else ())
    built = codegen.build_models(robot, models, jobs=2)
    folder = root / robot.name
    write_folder(folder, codegen.render(robot, built, ("c", "python"), models=models))
    from symgen.backends.c.printer import print_function

    functions = [print_function(b.program, robot.name) for b in built]
    for f in functions:
        object.__setattr__(f, "name", f.name[len(robot.name) + 1:])
    libs = {cc: CLibrary(compile_shared([folder / f"{robot.name}.c"],
                                        folder / f"lib{robot.name}_{cc}.so", cc),
                         robot.name, functions) for cc in compilers()}
    programs = {b.program.name: b.program for b in built}
    rng = np.random.default_rng(3)
    std = standard_values(robot, rng)
    g, grav = gravity_values(robot)
    params = {"std": std_vector(robot, std), "grav": grav,
              "geom": geom_vector(robot, numeric_values(robot))}
    gen = Generated(robot, import_module(folder / f"{robot.name}.py", robot.name), libs,
                    programs, std, params, g, built)
    if "base_parameters" in programs:
        params["base"] = libs["gcc"].call("base_parameters", *gen.args("base_parameters"))
    _CACHE[name] = gen
    return gen


@pytest.fixture(scope="module", params=ROBOTS)
def gen(request, tmp_path_factory):
    return _generate(request.param, tmp_path_factory.mktemp("derivatives"))


@pytest.fixture(scope="module", params=FLOATING)
def fgen(request, tmp_path_factory):
    return _generate(request.param, tmp_path_factory.mktemp("derivatives"))


def _state(robot, rng):
    n = robot.dof
    q = rng.uniform(-np.pi, np.pi, n)
    for k, f in enumerate(robot.joints):
        if f.sigma == 1:
            q[k] = rng.uniform(-0.3, 0.3)
    qd = rng.uniform(0.2, 2.0, n) * rng.choice([-1.0, 1.0], n)  # away from sign's jump
    return q, qd, rng.uniform(-3, 3, n), rng.uniform(-5, 5, n)


def _mat(x, rows):
    return np.asarray(x).reshape(rows, -1)


# --- fixed base: Pinocchio -------------------------------------------------------------

def test_fixed_base_against_pinocchio(gen):
    robot, n = gen.robot, gen.robot.dof
    ref = dr.reference(robot, gen.std, gen.gravity)
    rng = np.random.default_rng(11)
    for _ in range(5):
        q, qd, qdd, tau = _state(robot, rng)
        _, tq, tv, _ = dr.rnea_derivatives(ref, q, qd, qdd)
        dq, dv = gen.call("idm_derivatives", q=q, qd=qd, qdd=qdd)
        _close(_mat(dq, n), tq, "dtau/dq")
        _close(_mat(dv, n), tv, "dtau/dqd")
        a, aq, av, Minv = dr.aba_derivatives(ref, q, qd, tau)
        out = gen.call("ddm_derivatives", q=q, qd=qd, tau=tau)
        for got, want, what in zip(out, (a, aq, av, Minv), ("qdd", "dqdd/dq", "dqdd/dqd",
                                                            "Minv")):
            _close(_mat(got, n) if want.ndim == 2 else got, want, what)
        _, gq = dr.gravity_derivatives(ref, q)
        (dg,) = [gen.call("gravity_derivatives", q=q)]
        _close(_mat(dg, n), gq, "dQ/dq")


# --- fixed base: central differences of the generated models ---------------------------

def test_fixed_base_against_differences_of_the_generated_models(gen):
    rng = np.random.default_rng(12)
    for _ in range(3):
        _fixed_differences_trial(gen, *_state(gen.robot, rng))


def _fixed_differences_trial(gen, q, qd, qdd, tau):
    n = gen.robot.dof
    c = gen.libs["gcc"]

    def idm(q, qd, qdd):
        return c.call("idm", *gen.args("idm", q=q, qd=qd, qdd=qdd))

    def ddm(q, qd, tau):
        return c.call("ddm", *gen.args("ddm", q=q, qd=qd, tau=tau))

    dq, dv = gen.call("idm_derivatives", q=q, qd=qd, qdd=qdd)
    _close(_mat(dq, n), dr.central_jacobian(lambda x: idm(x, qd, qdd), q), "dtau/dq")
    _close(_mat(dv, n), dr.central_jacobian(lambda x: idm(q, x, qdd), qd), "dtau/dqd")
    qdd_out, aq, av, Minv = gen.call("ddm_derivatives", q=q, qd=qd, tau=tau)
    _close(qdd_out, ddm(q, qd, tau), "qdd = ddm")
    _close(_mat(aq, n), dr.central_jacobian(lambda x: ddm(x, qd, tau), q), "dqdd/dq")
    _close(_mat(av, n), dr.central_jacobian(lambda x: ddm(q, x, tau), qd), "dqdd/dqd")
    _close(_mat(Minv, n), dr.central_jacobian(lambda x: ddm(q, qd, x), tau), "Minv")
    # the identity the DDM's derivatives use: dqdd/dx = -A^-1 dtau/dx at qdd
    tq, tv = gen.call("idm_derivatives", q=q, qd=qd, qdd=qdd_out)
    _close(_mat(aq, n), -_mat(Minv, n) @ _mat(tq, n), "-A^-1 dtau/dq")
    _close(_mat(av, n), -_mat(Minv, n) @ _mat(tv, n), "-A^-1 dtau/dqd")
    dg = gen.call("gravity_derivatives", q=q)
    grav = dr.central_jacobian(lambda x: c.call("gravity", *gen.args("gravity", q=x)), q)
    _close(_mat(dg, n), grav, "dQ/dq")


def test_derivative_batches_equal_scalar_calls(gen):
    """The C batches bit for bit (gcc, clang), the NumPy batches to 1e-12."""
    rng = np.random.default_rng(13)
    robot = gen.robot
    names = [k for k in gen.programs if k.endswith("_derivatives")]
    progs = {k: gen.programs[k] for k in names}

    def states(prog):
        out = {}
        for i in prog.inputs:
            if i.parameter:
                continue
            if i.name == "R0":
                out[i.name] = np.array([_rotation(rng).ravel() for _ in range(9)])
            else:
                out[i.name] = rng.uniform(-1, 1, (9, len(i.symbols)))
        return out

    for cc, lib in gen.libs.items():
        assert check_c_batches(lib, progs, states, rng) == len(names), cc
    for name, prog in progs.items():
        batch = states(prog)
        args = [batch[i.name] if i.name in batch else gen.params[i.name]
                for i in prog.inputs]
        many = getattr(gen.py, name)(*args)
        many = many if isinstance(many, tuple) else (many,)
        for k in range(len(next(iter(batch.values())))):
            one = getattr(gen.py, name)(*[a[k] if i.name in batch else a
                                          for i, a in zip(prog.inputs, args)])
            one = one if isinstance(one, tuple) else (one,)
            for a, b in zip(many, one):
                np.testing.assert_allclose(a[k], b, rtol=0,
                                           atol=1e-12 * (1 + np.abs(b).max()))
    assert robot.dof == len(robot.joints)


def _rotation(rng):
    return pin.Quaternion(rng.normal(size=4)).normalized().toRotationMatrix()


# --- floating base ---------------------------------------------------------------------

def test_floating_against_pinocchio(fgen):
    robot, n = fgen.robot, fgen.robot.dof
    ref = dr.reference(robot, fgen.std, fgen.gravity, floating=True)
    rng = np.random.default_rng(14)
    for _ in range(4):
        s = dr.random_floating_state(ref, rng)
        _, tq, tv, _ = dr.rnea_derivatives_floating(ref, s)
        dq, dv = fgen.call("idm_floating_derivatives", q=s.qj, qd=s.qd, qdd=s.qdd, V0=s.V0,
                           dV0=s.dV0, R0=s.R0.ravel())
        _close(_mat(dq, n + 6), tq, "d[F0;tau]/d(delta)")
        _close(_mat(dv, n + 6), tv, "d[F0;tau]/dv")
        tau, F0 = rng.normal(size=n), rng.normal(size=6)
        want = dr.aba_derivatives_floating(ref, s, tau, F0)
        out = fgen.call("ddm_floating_derivatives", q=s.qj, qd=s.qd, V0=s.V0,
                        R0=s.R0.ravel(), tau=tau, F0=F0)
        for got, w, what in zip(out, want, ("vdot", "dvdot/d(delta)", "dvdot/dv", "Minv")):
            _close(_mat(got, n + 6) if w.ndim == 2 else got, w, what)


def _turned(R, th):
    return R @ pin.exp3(np.asarray(th, float))


def test_floating_against_differences_of_the_generated_models(fgen):
    """Pinocchio's convention written with the generated idm_floating and ddm_floating:
    the tangent of the base orientation R0 -> R0 exp([dtheta]x), no dependence on the base
    position, the velocity v = [v0; w0; qd] at fixed vdot = [a0 - w0 x v0; wd0; qdd]
    (the IDM) or fixed [F0; tau] (the DDM)."""
    rng = np.random.default_rng(15)
    for _ in range(2):
        qj, qd, qdd, _ = _state(fgen.robot, rng)
        _floating_differences_trial(fgen, qj, qd, qdd, rng.normal(size=6), _rotation(rng),
                                    rng.normal(size=3), rng.normal(size=3))


def _floating_differences_trial(fgen, qj, qd, qdd, V0, R0, a_s, wd0):
    n = fgen.robot.dof
    c = fgen.libs["gcc"]
    nv = n + 6

    def idm(qj, qd, qdd, V0, a_s, wd0, R0):  # [F0; tau] at the spatial base acceleration
        dV0 = np.r_[a_s + np.cross(V0[3:], V0[:3]), wd0]
        F0, tau = c.call("idm_floating", *fgen.args("idm_floating", q=qj, qd=qd, qdd=qdd,
                                                    V0=V0, dV0=dV0, R0=R0.ravel()))
        return np.r_[F0, tau]

    def ddm(qj, qd, V0, R0, tau, F0):  # Pinocchio's vdot
        dV0, qdd = c.call("ddm_floating", *fgen.args("ddm_floating", q=qj, qd=qd, V0=V0,
                                                     R0=R0.ravel(), tau=tau, F0=F0))
        return np.r_[dV0[:3] - np.cross(V0[3:], V0[:3]), dV0[3:], qdd]

    dV0 = np.r_[a_s + np.cross(V0[3:], V0[:3]), wd0]
    # the wrench and torques of this motion: the DDM's accelerations stay of its size
    # (Solo 12's light legs turn random torques into accelerations of 1e4, whose
    # differences keep only 1e-9 of the derivatives)
    F0, tau = np.split(idm(qj, qd, qdd, V0, a_s, wd0, R0), [6])
    dq, dv = (_mat(x, nv) for x in fgen.call(
        "idm_floating_derivatives", q=qj, qd=qd, qdd=qdd, V0=V0, dV0=dV0, R0=R0.ravel()))
    assert np.abs(dq[:, :3]).max() == 0.0
    _close(dq[:, 3:6], dr.central_jacobian(
        lambda t: idm(qj, qd, qdd, V0, a_s, wd0, _turned(R0, t)), np.zeros(3)), "dtheta")
    _close(dq[:, 6:], dr.central_jacobian(
        lambda x: idm(x, qd, qdd, V0, a_s, wd0, R0), qj), "dq")
    _close(dv, dr.central_jacobian(
        lambda v: idm(qj, v[6:], qdd, v[:6], a_s, wd0, R0), np.r_[V0, qd]), "dv")
    vd, xq, xv, Minv = fgen.call("ddm_floating_derivatives", q=qj, qd=qd, V0=V0,
                                 R0=R0.ravel(), tau=tau, F0=F0)
    _close(vd, ddm(qj, qd, V0, R0, tau, F0), "vdot = ddm_floating")
    _close(vd, np.r_[a_s, wd0, qdd], "ddm_floating(idm_floating)")
    xq, xv, Minv = (_mat(x, nv) for x in (xq, xv, Minv))
    assert np.abs(xq[:, :3]).max() == 0.0
    _close(xq[:, 3:6], dr.central_jacobian(
        lambda t: ddm(qj, qd, V0, _turned(R0, t), tau, F0), np.zeros(3)), "dtheta")
    _close(xq[:, 6:], dr.central_jacobian(lambda x: ddm(x, qd, V0, R0, tau, F0), qj), "dq")
    _close(xv, dr.central_jacobian(lambda v: ddm(qj, v[6:], v[:6], R0, tau, F0),
                                   np.r_[V0, qd]), "dv")
    _close(Minv, dr.central_jacobian(lambda u: ddm(qj, qd, V0, R0, u[6:], u[:6]),
                                     np.r_[F0, tau]), "Minv")


# --- real URDFs ------------------------------------------------------------------------

def _erd():
    from helpers.erd import ERD

    if ERD is None:
        pytest.skip("example-robot-data is not installed")
    return ERD


@pytest.mark.slow
def test_panda_against_pinocchio_from_its_urdf(tmp_path_factory):
    """robots/panda.yaml (imported from example-robot-data's panda.urdf) against
    pin.buildModelFromUrdf of that file, the fingers locked; the URDF's damping is FV."""
    urdf = _erd() / "panda_description/urdf/panda.urdf"
    gen = _generate("panda", tmp_path_factory.mktemp("derivatives"))
    robot, n = gen.robot, gen.robot.dof
    full = pin.buildModelFromUrdf(str(urdf))
    labels = [f.label for f in robot.joints]
    lock = [full.getJointId(nm) for nm in full.names[1:] if nm not in labels]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    assert [model.names[i] for i in range(1, model.njoints)] == labels
    data = model.createData()
    fv = np.array([float(f.inertia["FV"]) for f in robot.joints])
    fs = np.array([float(f.inertia["FS"]) for f in robot.joints])
    rng = np.random.default_rng(16)
    for _ in range(5):
        q, qd, qdd, tau = _state(robot, rng)
        tq, tv, _ = pin.computeRNEADerivatives(model, data, q, qd, qdd)
        dq, dv = gen.call("idm_derivatives", q=q, qd=qd, qdd=qdd)
        _close(_mat(dq, n), tq, "dtau/dq")
        _close(_mat(dv, n), tv + np.diag(fv), "dtau/dqd")
        u = tau - fv * qd - fs * np.sign(qd)
        aq, av, Minv = pin.computeABADerivatives(model, data, q, qd, u)
        Minv = np.triu(Minv) + np.triu(Minv, 1).T
        out = gen.call("ddm_derivatives", q=q, qd=qd, tau=tau)
        for got, want, what in zip(out, (data.ddq, aq, av - Minv @ np.diag(fv), Minv),
                                   ("qdd", "dqdd/dq", "dqdd/dqd", "Minv")):
            _close(_mat(got, n) if np.ndim(want) == 2 else got, want, what)


@pytest.mark.slow
def test_solo12_against_pinocchio_from_its_urdf(tmp_path_factory):
    """robots/solo12.yaml (import-urdf --floating of example-robot-data's solo12.urdf)
    against pin.buildModelFromUrdf(solo12.urdf, JointModelFreeFlyer()), joints matched by
    their URDF names; Pinocchio's state is its own (q with a quaternion, v, a)."""
    urdf = _erd() / "solo_description/robots/solo12.urdf"
    gen = _generate("solo12", tmp_path_factory.mktemp("derivatives"))
    robot, n = gen.robot, gen.robot.dof
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    iv = [model.joints[model.getJointId(f.label)].idx_v for f in robot.joints]
    iq = [model.joints[model.getJointId(f.label)].idx_q for f in robot.joints]
    perm = np.array(list(range(6)) + iv)
    assert np.all([float(f.inertia["FV"]) == 0 for f in robot.joints])
    rng = np.random.default_rng(17)
    for _ in range(4):
        qj, qd, qdd, tau = _state(robot, rng)
        quat = pin.Quaternion(rng.normal(size=4)).normalized()
        q = np.zeros(model.nq)
        q[:3], q[3:7], q[iq] = rng.normal(size=3), quat.coeffs(), qj
        V0, a_s, wd0 = rng.normal(size=6), rng.normal(size=3), rng.normal(size=3)
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[:6], v[iv], a[:6], a[iv] = V0, qd, np.r_[a_s, wd0], qdd
        tq, tv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
        R0 = quat.toRotationMatrix()
        dV0 = np.r_[a_s + np.cross(V0[3:], V0[:3]), wd0]
        dq, dv = gen.call("idm_floating_derivatives", q=qj, qd=qd, qdd=qdd, V0=V0, dV0=dV0,
                          R0=R0.ravel())
        _close(_mat(dq, n + 6), tq[np.ix_(perm, perm)], "d[F0;tau]/d(delta)")
        _close(_mat(dv, n + 6), tv[np.ix_(perm, perm)], "d[F0;tau]/dv")
        F0 = rng.normal(size=6)
        u = np.zeros(model.nv)
        u[:6], u[iv] = F0, tau
        aq, av, Minv = pin.computeABADerivatives(model, data, q, v, u)
        Minv = np.triu(Minv) + np.triu(Minv, 1).T
        out = gen.call("ddm_floating_derivatives", q=qj, qd=qd, V0=V0, R0=R0.ravel(),
                       tau=tau, F0=F0)
        want = (data.ddq[perm], aq[np.ix_(perm, perm)], av[np.ix_(perm, perm)],
                Minv[np.ix_(perm, perm)])
        for got, w, what in zip(out, want, ("vdot", "dvdot/d(delta)", "dvdot/dv", "Minv")):
            _close(_mat(got, n + 6) if w.ndim == 2 else got, w, what)


# --- other backends, closed structures -------------------------------------------------

def test_cpp_and_octave_derivatives_equal_c_and_python(tmp_path):
    """The RX-90's derivative models through the C++ header (g++ and clang++) against the
    C, and through GNU Octave against the Python module."""
    gen = _generate("rx90", tmp_path / "c")
    robot = gen.robot
    folder = tmp_path / "other"
    write_folder(folder, codegen.render(robot, gen.built, ("cpp", "matlab"), models=MODELS))
    rng = np.random.default_rng(18)
    q, qd, qdd, tau = _state(robot, rng)
    names = ("idm_derivatives", "ddm_derivatives", "gravity_derivatives")
    state = dict(q=q, qd=qd, qdd=qdd, tau=tau)
    want = {k: gen.call(k, **{i.name: state[i.name] for i in gen.programs[k].inputs
                              if i.name in state}) for k in names}
    cxx = [c for c in ("g++", "clang++") if shutil.which(c)]
    for cc in cxx:
        lines = ["#include <cstdio>", '#include "rx90.hpp"', "int main() {"]
        for k in names:
            prog = gen.programs[k]
            args = []
            for i in prog.inputs:
                vals = gen.args(k, **state)[prog.inputs.index(i)]
                lines.append(f"  double in_{k}_{i.name}[] = {{"
                             + ", ".join(repr(float(x)) for x in np.ravel(vals)) + "};")
                args.append(f"in_{k}_{i.name}")
            for o in prog.outputs:
                lines.append(f"  double out_{k}_{o.name}[{o.size}];")
                args.append(f"out_{k}_{o.name}")
            lines.append(f"  rx90::{k}<double>({', '.join(args)});")
            for o in prog.outputs:
                lines.append(f'  for (int i = 0; i < {o.size}; ++i) std::printf("%.17g\\n", '
                             f"out_{k}_{o.name}[i]);")
        lines.append("}")
        (folder / "main.cpp").write_text("\n".join(lines))
        subprocess.run([cc, "-std=c++17", "-Wall", "-Wextra", "-Werror", "-O1", "main.cpp",
                        "-o", "main"], cwd=folder, check=True, capture_output=True)
        got = np.array(subprocess.run([str(folder / "main")], check=True, capture_output=True,
                                      text=True).stdout.split(), float)
        flat = np.concatenate([np.ravel(x) for k in names for x in want[k]])
        np.testing.assert_allclose(got, flat, rtol=0, atol=1e-12 * (1 + np.abs(flat).max()))
    if not shutil.which("octave"):
        pytest.skip("GNU Octave is not installed")
    for k in names:
        prog = gen.programs[k]
        vals = gen.args(k, **state)
        argv = ", ".join("[" + "; ".join(repr(float(x)) for x in np.ravel(v)) + "]"
                         for v in vals)
        outs = ", ".join(f"o{m}" for m in range(len(prog.outputs)))
        script = (f"addpath('{folder}'); [{outs}] = rx90_{k}({argv}); "
                  + " ".join(f"printf('%.17g\\n', o{m});" for m in range(len(prog.outputs))))
        res = subprocess.run(["octave", "--no-gui", "--quiet", "--eval", script],
                             check=True, capture_output=True, text=True)
        got = np.array(res.stdout.split(), float)
        py = getattr(gen.py, k)(*vals)
        flat = np.concatenate([np.ravel(x) for x in (py if isinstance(py, tuple) else (py,))])
        np.testing.assert_allclose(got, flat, rtol=0, atol=1e-12 * (1 + np.abs(flat).max()))


def test_no_derivative_models_for_closed_structures():
    """A closed structure's derivatives in its actuated joints would need dG/dq_a, the
    second derivatives of the loop solution: not generated (README "Derivatives")."""
    for name in ("fourbar", "fivebar", "slidercrank", "palletizer"):
        robot = table.load(TABLE_PATHS[name])
        assert robot.closed
        assert not {"idm_derivatives", "ddm_derivatives", "gravity_derivatives"} & set(
            applicable(robot, ("idm_derivatives", "ddm_derivatives", "gravity_derivatives")))


def test_no_derivative_models_for_mimic_joints(tmp_path):
    """A fixed base with mimic joints: the derivatives would be G' dtau/dq G (not written
    yet), so they are left out, and ``symgen build`` says so (README "Derivatives"); mimic
    joints on a floating base are refused by the table reader."""
    from helpers.edges import symgen_cli

    from symgen.cli import left_out

    path = Path(__file__).resolve().parent / "tables_mimic" / "coupled_tree.yaml"
    robot = table.load(path)
    assert robot.coupled and not robot.floating
    wanted = ("idm_derivatives", "ddm_derivatives", "gravity_derivatives")
    assert not set(wanted) & set(applicable(robot, wanted))
    assert left_out(robot, ("idm", "derivatives")) == list(wanted)
    assert left_out(table.load(TABLE_PATHS["rx90"]), ("idm", "derivatives")) == []
    res = symgen_cli("build", "--force", "-o", tmp_path, "--models", "derivatives", path)
    assert res.rc == 0, res.text
    assert ("not generated for a robot with mimic joints: idm_derivatives, "
            "ddm_derivatives, gravity_derivatives") in res.err
    assert "derivatives(" not in (tmp_path / "coupled_tree" / "coupled_tree.h").read_text()


def test_models_option_default_plus_derivatives(tmp_path):
    """``--models default,derivatives``: the default list's files plus the derivative
    models; ``--models default`` is what no --models gives, file for file."""
    import sys

    table_path = str(TABLE_PATHS["planar3r"])

    def build(out, *models):
        subprocess.run([sys.executable, "-m", "symgen", "build", "-q", "--lang", "python",
                        *models, "-o", str(out), table_path], check=True, capture_output=True)
        return {p.name: p.read_bytes() for p in (out / "planar3r").iterdir() if p.is_file()}

    plain, default = build(tmp_path / "a"), build(tmp_path / "b", "--models", "default")
    assert plain == default
    text = build(tmp_path / "c", "--models", "default,derivatives")["planar3r.py"].decode()
    for name in ("idm_derivatives", "ddm_derivatives", "gravity_derivatives", "def ddm(",
                 "def igm("):
        assert name in text, name
