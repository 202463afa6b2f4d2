"""Floating-base models against Pinocchio with a free-flyer root joint (its velocity in the
base's local frame; its acceleration the spatial one, a_spatial = a0 - w0 x v0): the
generated C (gcc and clang) and Python of idm_floating (rnea), inertia_floating (crba),
ddm_floating (aba), com_floating (centerOfMass, jacobianCenterOfMass)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.dynamics import friction, pinocchio_dynamics, standard_values, std_vector
from helpers.generated import generate
from helpers.tables import TABLE_PATHS

pin = pytest.importorskip("pinocchio")

FLOATING = [name for name in ("floating_tree",) if name in TABLE_PATHS]


@pytest.fixture(scope="module", params=FLOATING)
def floating(request, generated_root):
    from conftest import _CACHE

    name = request.param
    if name not in _CACHE:
        _CACHE[name] = generate(TABLE_PATHS[name], generated_root)
    g = _CACHE[name]
    rng = np.random.default_rng(5)
    std = standard_values(g.robot, rng)
    model, ids, data = pinocchio_dynamics(g.robot, std, np.array([0.0, 0.0, -9.81]),
                                         floating=True)
    return g, std, model, data, rng


def _state(robot, rng):
    n = robot.dof
    quat = pin.Quaternion(rng.normal(size=4)).normalized()
    s = dict(qj=rng.uniform(-1.2, 1.2, n), qd=rng.normal(size=n), qdd=rng.normal(size=n),
             R0=quat.toRotationMatrix(), pos=rng.normal(size=3), v0=rng.normal(size=3),
             w0=rng.normal(size=3), a_spatial=rng.normal(size=3), wd0=rng.normal(size=3))
    s["q"] = np.concatenate([s["pos"], quat.coeffs(), s["qj"]])
    s["v"] = np.concatenate([s["v0"], s["w0"], s["qd"]])
    s["a0"] = s["a_spatial"] + np.cross(s["w0"], s["v0"])  # classical
    return s


def _both(g, name, *args):
    """C (gcc; clang must agree) and Python, as flat arrays."""
    c = g.c.call(name, *args)
    for other in g.c_other.values():
        for x, y in zip(c, other.call(name, *args)):
            np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-13)
    py = getattr(g.py, name)(*args)
    py = py if isinstance(py, tuple) else (py,)
    outs = [np.ravel(x) for x in c] if isinstance(c, (list, tuple)) else [np.ravel(c)]
    for x, y in zip(outs, py):
        np.testing.assert_allclose(np.ravel(y), x, rtol=1e-12, atol=1e-12)
    return outs


def _params(g, std):
    s = std_vector(g.robot, std)
    return [s] if s.size else []


def test_idm_floating_against_rnea(floating):
    g, std, model, data, rng = floating
    for _ in range(20):
        s = _state(g.robot, rng)
        a = np.concatenate([s["a_spatial"], s["wd0"], s["qdd"]])
        ref = pin.rnea(model, data, s["q"], s["v"], a)
        F0, tau = _both(g, "idm_floating", s["qj"], s["qd"], s["qdd"], np.r_[s["v0"], s["w0"]],
                        np.r_[s["a0"], s["wd0"]], s["R0"].ravel(), *_params(g, std))
        scale = 1.0 + np.abs(ref).max()
        np.testing.assert_allclose(F0, ref[:6], atol=1e-10 * scale)
        np.testing.assert_allclose(tau, ref[6:] + friction(g.robot, std, s["qd"]),
                                   atol=1e-10 * scale)


def test_inertia_floating_against_crba(floating):
    g, std, model, data, rng = floating
    n = g.robot.dof + 6
    for _ in range(20):
        s = _state(g.robot, rng)
        M = pin.crba(model, data, s["q"])
        M = np.triu(M) + np.triu(M, 1).T
        (A,) = _both(g, "inertia_floating", s["qj"], *_params(g, std))
        np.testing.assert_allclose(A.reshape(n, n), M, atol=1e-12 * (1 + np.abs(M).max()))


def test_ddm_floating_against_aba(floating):
    g, std, model, data, rng = floating
    for _ in range(20):
        s = _state(g.robot, rng)
        tau = rng.normal(size=g.robot.dof)
        fext = rng.normal(size=6)
        dV0, qdd = _both(g, "ddm_floating", s["qj"], s["qd"], np.r_[s["v0"], s["w0"]],
                         s["R0"].ravel(), tau, fext, *_params(g, std))
        # Pinocchio: the base's generalized force is the wrench in its frame; no friction
        ref = pin.aba(model, data, s["q"], s["v"],
                      np.r_[fext, tau - friction(g.robot, std, s["qd"])])
        a0_ref = ref[:3] + np.cross(s["w0"], s["v0"])
        scale = 1.0 + np.abs(ref).max()
        np.testing.assert_allclose(dV0, np.r_[a0_ref, ref[3:6]], atol=1e-9 * scale)
        np.testing.assert_allclose(qdd, ref[6:], atol=1e-9 * scale)


def test_com_and_momentum_floating_against_pinocchio(floating):
    g, std, model, data, rng = floating
    total = sum(i.mass for i in model.inertias)
    for _ in range(20):
        s = _state(g.robot, rng)
        mass, c, Jc = _both(g, "com_floating", s["qj"], *_params(g, std))
        assert mass[0] == pytest.approx(total, rel=1e-14)
        pin.centerOfMass(model, data, s["q"])
        np.testing.assert_allclose(s["R0"] @ c + s["pos"], data.com[0], atol=1e-12)
        J = pin.jacobianCenterOfMass(model, data, s["q"])  # world axes, local base velocity
        np.testing.assert_allclose(s["R0"] @ Jc.reshape(3, -1), J, atol=1e-12)
        (h,) = _both(g, "momentum_floating", s["qj"], s["qd"], np.r_[s["v0"], s["w0"]],
                     *_params(g, std))
        hg = pin.computeCentroidalMomentum(model, data, s["q"], s["v"])
        np.testing.assert_allclose(s["R0"] @ h[:3], hg.linear, atol=1e-12)
        np.testing.assert_allclose(s["R0"] @ h[3:], hg.angular, atol=1e-12)


def test_floating_table_errors(tmp_path):
    import symgen

    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nbase: flying\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match=r"bad.yaml:2:7: base: expected fixed or "
                       "floating"):
        symgen.load(bad)
    bad.write_text("name: b\nbase_inertia: {M: 1}\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match="only a floating base"):
        symgen.load(bad)
    bad.write_text("name: b\nbase: floating\nbase_inertia: {M: -1}\nframes:\n  - {j: 1}\n")
    with pytest.raises(symgen.TableError, match="mass must not be negative"):
        symgen.load(bad)


# --- real robots from example-robot-data, imported with --floating ---

def _imported(urdf: str, root):
    """(robot, Python module, C libraries, Pinocchio free-flyer model of the URDF) of the
    floating-base models only."""
    from helpers.erd import ERD
    from helpers.generated import CLibrary, compile_shared, compilers, import_module

    from symgen.backends.c.printer import print_function
    from symgen.codegen import build as codegen
    from symgen.codegen.writer import write_folder
    from symgen.description import table
    from symgen.formats.urdf import tree as urdf_tree
    from symgen.formats.urdf.chain import to_yaml

    if ERD is None:
        pytest.skip("example-robot-data is not installed")
    path = str(ERD / urdf)
    data, warnings = urdf_tree.import_tree(path, None, None, floating=True)
    (root / "robot.yaml").write_text(to_yaml(data, warnings))
    robot = table.load(root / "robot.yaml")
    built = codegen.build_models(robot, ("floating",), jobs=2)
    folder = root / robot.name
    write_folder(folder, codegen.render(robot, built, models=("floating",)))
    functions = [print_function(b.program, robot.name) for b in built]
    for f in functions:
        object.__setattr__(f, "name", f.name[len(robot.name) + 1:])
    libs = [CLibrary(compile_shared([folder / f"{robot.name}.c"],
                                    folder / f"lib_{cc}.so", cc), robot.name, functions)
            for cc in compilers()]
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    return robot, import_module(folder / f"{robot.name}.py", robot.name), libs, model


def _against_pinocchio(robot, py, libs, model, trials: int = 10):
    """Every floating-base model in C (gcc, clang) and Python against Pinocchio's model
    built from the same URDF with a free flyer; joints matched by their URDF names."""
    data = model.createData()
    n = robot.dof
    assert model.nv == n + 6
    iv = [model.joints[model.getJointId(f.label)].idx_v for f in robot.joints]
    iq = [model.joints[model.getJointId(f.label)].idx_q for f in robot.joints]
    perm = list(range(6)) + iv
    rng = np.random.default_rng(12)
    for _ in range(trials):
        qj, qd, qdd = rng.uniform(-1, 1, n), rng.normal(size=n), rng.normal(size=n)
        quat = pin.Quaternion(rng.normal(size=4)).normalized()
        R0 = quat.toRotationMatrix()
        v0, w0, a_sp, wd0 = (rng.normal(size=3) for _ in range(4))
        q = np.zeros(model.nq)
        q[:3] = rng.normal(size=3)
        q[3:7] = quat.coeffs()
        q[iq] = qj
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[:6], a[:6] = np.r_[v0, w0], np.r_[a_sp, wd0]
        v[iv], a[iv] = qd, qdd
        a0 = a_sp + np.cross(w0, v0)
        ref = pin.rnea(model, data, q, v, a)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        tau_in, fext = rng.normal(size=n), rng.normal(size=6)
        u = np.zeros(model.nv)
        u[:6], u[iv] = fext, tau_in
        acc = pin.aba(model, data, q, v, u)
        pin.centerOfMass(model, data, q)
        Jcom = pin.jacobianCenterOfMass(model, data, q)
        scale = 1.0 + np.abs(ref).max()
        pF0, ptau = py.idm_floating(qj, qd, qdd, np.r_[v0, w0], np.r_[a0, wd0], R0.ravel())
        np.testing.assert_allclose(pF0, ref[:6], atol=1e-10 * scale)
        np.testing.assert_allclose(ptau, ref[iv], atol=1e-10 * scale)
        for lib in libs:
            F0, tau = lib.call("idm_floating", qj, qd, qdd, np.r_[v0, w0], np.r_[a0, wd0],
                               R0.ravel())
            np.testing.assert_allclose(F0, ref[:6], atol=1e-10 * scale)
            np.testing.assert_allclose(tau, ref[iv], atol=1e-10 * scale)
            A = lib.call("inertia_floating", qj).reshape(n + 6, n + 6)
            np.testing.assert_allclose(A, M[np.ix_(perm, perm)], atol=1e-12 * (1 + M.max()))
            dV0, qdd_out = lib.call("ddm_floating", qj, qd, np.r_[v0, w0], R0.ravel(), tau_in,
                                    fext)
            big = 1e-8 * (1 + np.abs(acc).max())
            np.testing.assert_allclose(dV0, np.r_[acc[:3] + np.cross(w0, v0), acc[3:6]],
                                       atol=big)
            np.testing.assert_allclose(qdd_out, acc[iv], atol=big)
            mass, c, Jc = lib.call("com_floating", qj)
            assert mass[0] == pytest.approx(sum(i.mass for i in model.inertias), rel=1e-12)
            np.testing.assert_allclose(R0 @ c + q[:3], data.com[0], atol=1e-12)
            # Pinocchio's columns in our joint order, as for A
            np.testing.assert_allclose(R0 @ Jc.reshape(3, -1), Jcom[:, perm], atol=1e-12)
            h = lib.call("momentum_floating", qj, qd, np.r_[v0, w0])
            hg = pin.computeCentroidalMomentum(model, data, q, v)
            np.testing.assert_allclose(R0 @ h[:3], hg.linear, atol=1e-12 * scale)
            np.testing.assert_allclose(R0 @ h[3:], hg.angular, atol=1e-12 * scale)


def test_solo12_floating_models_against_pinocchio_from_the_urdf(tmp_path):
    """A quadruped, 12 joints on four legs (default run)."""
    robot, py, libs, model = _imported("solo_description/robots/solo12.urdf", tmp_path)
    assert robot.dof == 12
    _against_pinocchio(robot, py, libs, model)


@pytest.mark.slow
def test_humanoid_floating_models_against_pinocchio_from_the_urdf(tmp_path):
    """A humanoid, Unitree G1 with 29 joints (python -m pytest -m slow)."""
    robot, py, libs, model = _imported("g1_description/urdf/g1_29dof_rev_1_0.urdf", tmp_path)
    assert robot.dof == 29
    _against_pinocchio(robot, py, libs, model, trials=5)


def test_floating_round_trip_through_urdf(tmp_path):
    """export-urdf then import-urdf --floating: the same floating-base dynamics (the table's
    frames may differ, the models may not)."""
    from click.testing import CliRunner

    import symgen
    from symgen.cli import main

    src = TABLE_PATHS["floating_tree"]
    urdf, back = tmp_path / "ft.urdf", tmp_path / "back.yaml"
    for args in (["export-urdf", str(src), "-o", str(urdf)],
                 ["import-urdf", str(urdf), "--floating", "-o", str(back)]):
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 0, res.output
    mods = []
    for path in (src, back):
        robot = symgen.load(path)
        assert robot.floating
        built = symgen.build(robot, ["floating"])
        files = symgen.render(robot, built, ["python"], models=["floating"])
        folder = tmp_path / f"gen_{path.stem}"
        symgen.write(folder / robot.name, files)
        mods.append(symgen.generated_module(robot.name, folder))
    rng = np.random.default_rng(3)
    for _ in range(10):
        args = (rng.uniform(-1, 1, 4), rng.normal(size=4), rng.normal(size=4),
                rng.normal(size=6), rng.normal(size=6),
                pin.Quaternion(rng.normal(size=4)).normalized().toRotationMatrix().ravel())
        a, b = (m.idm_floating(*args) for m in mods)
        for x, y in zip(a, b):
            np.testing.assert_allclose(x, y, rtol=1e-9, atol=1e-9)


def _base_parameter_models(robot, tmp_path):
    """regressor_floating and base_parameters_floating of ``robot``: the Python module and
    the C compiled by gcc and clang."""
    from helpers.generated import CLibrary, compile_shared, compilers, import_module

    from symgen.backends.c.printer import print_function
    from symgen.codegen import build as codegen
    from symgen.codegen.writer import write_folder

    models = ("floating_regressor",)
    built = codegen.build_models(robot, models, jobs=2)
    folder = tmp_path / robot.name
    write_folder(folder, codegen.render(robot, built, ("c", "python"), models=models))
    functions = [print_function(b.program, robot.name) for b in built]
    for f in functions:
        object.__setattr__(f, "name", f.name[len(robot.name) + 1:])
    libs = [CLibrary(compile_shared([folder / f"{robot.name}.c"], folder / f"lib_{cc}.so",
                                    cc), robot.name, functions) for cc in compilers()]
    py = import_module(folder / f"{robot.name}.py", f"{robot.name}_base")
    kept = built[-1].program.outputs[0].doc.split(": ")[-1].split(", ")
    return py, libs, kept


def _check_base_parameters(robot, std, model, iq, iv, tmp_path, trials: int = 30):
    """Phi_f times base_parameters_floating(chi_std) is Pinocchio's free-flyer rnea plus
    friction (C, gcc and clang, and Python); the number of base parameters, rotor inertia
    and friction apart, is the rank of Pinocchio's joint torque regressor. ``iq``, ``iv``:
    Pinocchio's configuration and velocity index of each table joint."""
    from symgen.models.floating import standard_symbols
    from symgen.multibody.robot import unknown_inertia

    py, libs, kept = _base_parameter_models(robot, tmp_path)
    names = [s.name for s in standard_symbols(unknown_inertia(robot))]
    values = {f"{k}{j}": float(v) for j, p in std.items() for k, v in p.items()}
    chi_std = np.array([values[n] for n in names])
    chi = py.base_parameters_floating(chi_std)
    for lib in libs:
        np.testing.assert_allclose(lib.call("base_parameters_floating", chi_std), chi,
                                   rtol=1e-13, atol=1e-13)
    data = model.createData()
    n = robot.dof
    rows_of_table = list(range(6)) + list(iv)
    rng = np.random.default_rng(11)
    rows = []
    for _ in range(trials):
        s = _state(robot, rng)
        q, v, a = np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv)
        q[:3], q[3:7], q[iq] = s["pos"], s["q"][3:7], s["qj"]
        v[:6], v[iv] = np.r_[s["v0"], s["w0"]], s["qd"]
        a[:6], a[iv] = np.r_[s["a_spatial"], s["wd0"]], s["qdd"]
        ref = pin.rnea(model, data, q, v, a)[rows_of_table]
        ref[6:] += friction(robot, std, s["qd"])
        args = (s["qj"], s["qd"], s["qdd"], np.r_[s["v0"], s["w0"]], np.r_[s["a0"], s["wd0"]],
                s["R0"].ravel())
        atol = 1e-10 * (1 + np.abs(ref).max())
        Phi = py.regressor_floating(*args)
        np.testing.assert_allclose(Phi @ chi, ref, atol=atol)
        for lib in libs:
            np.testing.assert_allclose(lib.call("regressor_floating", *args),
                                       np.ravel(Phi), rtol=1e-12, atol=1e-12)
        rows.append(pin.computeJointTorqueRegressor(model, data, q, v, a).copy())
    sv = np.linalg.svd(np.vstack(rows), compute_uv=False)
    rank = int((sv > 1e-9 * sv[0]).sum())
    assert len([k for k in kept if not k.startswith(("IA", "FS", "FV"))]) == rank
    assert len(kept) < len(names)
    assert Phi.shape == (6 + n, len(kept))


def test_floating_base_parameters_against_pinocchio(tmp_path):
    """The floating test tree, random consistent parameters, Pinocchio built from the
    table by the test helpers."""
    from symgen.description import table
    from symgen.multibody.robot import unknown_inertia

    robot = table.load(TABLE_PATHS["floating_tree"])
    std = standard_values(unknown_inertia(robot), np.random.default_rng(11))
    model, ids, _ = pinocchio_dynamics(robot, std, np.array([0.0, 0.0, -9.81]),
                                       floating=True)
    iq = [model.joints[ids[f.j]].idx_q for f in robot.joints]
    iv = [model.joints[ids[f.j]].idx_v for f in robot.joints]
    _check_base_parameters(robot, std, model, iq, iv, tmp_path)


@pytest.mark.slow
def test_solo12_base_parameters_against_pinocchio_from_the_urdf(tmp_path):
    """Solo 12 imported with --floating, its URDF's own inertia: Phi_f chi_f against
    pin.buildModelFromUrdf with a free flyer, joints matched by their URDF names (90 s: the
    default run checks the floating base parameters on the bundled tables above)."""
    from helpers.erd import ERD

    from symgen.description import table
    from symgen.formats.urdf import tree as urdf_tree
    from symgen.formats.urdf.chain import to_yaml

    if ERD is None:
        pytest.skip("example-robot-data is not installed")
    path = str(ERD / "solo_description/robots/solo12.urdf")
    data, warnings = urdf_tree.import_tree(path, None, None, floating=True)
    (tmp_path / "solo12.yaml").write_text(to_yaml(data, warnings))
    robot = table.load(tmp_path / "solo12.yaml")
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    std = {j: {k: float(v) for k, v in p.items()} for j, p in
           [(0, robot.base_inertia), *((f.j, f.inertia) for f in robot.frames)]}
    iq = [model.joints[model.getJointId(f.label)].idx_q for f in robot.joints]
    iv = [model.joints[model.getJointId(f.label)].idx_v for f in robot.joints]
    _check_base_parameters(robot, std, model, iq, iv, tmp_path, trials=10)
