"""Generated files: strict C99 with gcc and clang, float variant, banner, determinism."""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.generated import compilers
from helpers.tables import TABLE_PATHS

from symgen import __version__
from symgen.codegen import build as codegen
from symgen.description import table

ROOT = Path(__file__).resolve().parent.parent
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
COMPILERS = compilers()


@functools.cache
def _render(name, scalar="double"):
    """The robot's files; its models come from the session's generated robot when there
    is one (building them is most of the time)."""
    from conftest import _CACHE

    if name in _CACHE and _CACHE[name].built is not None:
        robot, built = _CACHE[name].robot, _CACHE[name].built
    else:
        robot = table.load(TABLE_PATHS[name])
        built = codegen.build_models(robot)
    return codegen.render(robot, built, scalar=scalar)


@pytest.mark.parametrize("scalar", ["double", "float"])
@pytest.mark.parametrize("cc", COMPILERS)
def test_c_compiles_strict(generated, robot_name, cc, scalar, tmp_path):
    files = _render(robot_name, scalar)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    # the header must also be usable from a translation unit of its own
    (tmp_path / "use.c").write_text(f'#include "{robot_name}.h"\nint main(void) {{ return 0; }}\n')
    flags = [*STRICT, "-O2"] + (["-Wdouble-promotion"] if scalar == "float" else [])
    # the double source was compiled with these flags by gcc and clang when the session
    # generated the robot (helpers.generated.CFLAGS): only the float one is compiled here
    from helpers.generated import CFLAGS

    assert set(STRICT) <= set(CFLAGS)
    if scalar == "double":
        assert files[f"{robot_name}.c"] == (generated.folder / f"{robot_name}.c").read_text()
    sources = ["use.c"] if scalar == "double" else [f"{robot_name}.c", "use.c"]
    for src in sources:
        proc = subprocess.run([cc, *flags, "-c", src, "-o", "/dev/null"], cwd=tmp_path,
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr[-3000:]


@pytest.mark.parametrize("cc", COMPILERS)
def test_header_is_usable_from_cpp(cc, tmp_path):
    """A C++ translation unit includes the header, calls the DGM, and links with the C
    object (the header's extern "C" guard)."""
    cxx = {"gcc": "g++", "clang": "clang++"}[cc]
    if not shutil.which(cxx):
        pytest.fail(f"{cxx} is missing") if os.environ.get("CI") else pytest.skip(cxx)
    files = _render("rx90")
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "use.cpp").write_text(
        '#include "rx90.h"\n#include <cstdio>\nint main() {\n'
        '  const double q[6] = {0, 0, 0, 0, 0, 0};\n  double T[16];\n'
        '  rx90_dgm(q, T);\n  std::printf("%.6f %.6f\\n", T[3], T[11]);\n  return 0;\n}\n')
    subprocess.run([cc, *STRICT, "-O2", "-c", "rx90.c", "-o", "rx90.o"], cwd=tmp_path,
                   check=True)
    subprocess.run([cxx, "-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "use.cpp",
                    "rx90.o", "-o", "use", "-lm"], cwd=tmp_path, check=True)
    out = subprocess.run(["./use"], cwd=tmp_path, capture_output=True, text=True, check=True)
    # q = 0: the wrist centre at (D3, 0, RL4) = (0.45, 0, 0.45), course example 2
    assert out.stdout.split() == ["0.450000", "0.450000"]


def test_other_compilers_build_the_same_functions(generated):
    """The clang build is loaded and called: every function gives what the gcc build gives
    (which the Pinocchio tests check) on random inputs."""
    import numpy as np

    if not generated.c_other:
        pytest.skip("only gcc here")
    rng = np.random.default_rng(5)
    for cc, lib in generated.c_other.items():
        for name, fn in generated.c.functions.items():
            for _ in range(3):
                inputs = [rng.uniform(-1.5, 1.5, a.size) for a in fn.args if not a.is_output]
                st_g, out_g = generated.c.call_status(name, *inputs)
                st_o, out_o = lib.call_status(name, *inputs)
                assert st_g == st_o, (cc, name)
                pairs = zip(out_g, out_o) if isinstance(out_g, list) else [(out_g, out_o)]
                for a, b in pairs:
                    np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-11,
                                               err_msg=f"{cc} {name}")
        if generated.igm is not None:
            qc = rng.uniform(-1, 1, generated.robot.dof)
            geom = np.full(len(generated.robot.parameters), 0.4) \
                if generated.robot.parameters else None
            T = np.asarray(generated.py.dgm(qc, *([] if geom is None else [geom])))
            g = generated.c_igm(T, qc, geom)
            o = generated.c_igm(T, qc, geom, lib=lib)
            assert g[0] == o[0]
            np.testing.assert_allclose(g[1], o[1], atol=1e-9)


def test_clang_is_available_in_ci():
    if os.environ.get("CI"):
        assert "clang" in COMPILERS, ".ci/run must install clang"


def test_banner_has_version_and_no_timestamp():
    files = _render("rx90")
    for name, text in files.items():
        head = "\n".join(text.splitlines()[:3])
        assert f"generated by symgen {__version__}" in head, name
        assert "Do not edit" in head, name
        assert "2026" not in text and "UTC" not in text


def test_header_documents_layout_and_costs():
    h = _render("planar3r")["planar3r.h"]
    assert "row-major" in h and "PLANAR3R_NGEOM 3" in h and "PLANAR3R_GEOM_L2 1" in h
    assert "void planar3r_dgm(const double q[3], const double geom[3], double T[16]);" in h
    assert "Cost: " in h and " mul, " in h


def test_output_is_byte_identical_across_hash_seeds(tmp_path):
    """Robots covering every model kind (tree-free 6R with closed-form inverses, a
    prismatic SCARA, a closed loop in closed form and one solved iteratively), built under
    two hash seeds."""
    outs = []
    for seed in ("0", "12345"):
        out = tmp_path / seed
        env = {**os.environ, "PYTHONHASHSEED": seed}
        subprocess.run([sys.executable, "-m", "symgen.cli", "build", "-q", "-o", str(out),
                        *(str(ROOT / "robots" / f"{r}.yaml")
                          for r in ("rx90", "scara", "fourbar", "slidercrank"))],
                       env=env, check=True)
        outs.append({p.relative_to(out): p.read_bytes() for p in sorted(out.rglob("*"))
                     if p.is_file()})
    assert outs[0].keys() == outs[1].keys() and outs[0] == outs[1]


def test_generated_folder_is_up_to_date():
    """What is committed in generated/ is what symgen produces now, for the RX-90 (CI runs
    ``symgen build --check robots/*.yaml`` for every robot). One table: its models are
    built and its languages printed in parallel processes, where ``build robots/*.yaml``
    gives each table one process: the files must not depend on it."""
    proc = subprocess.run([sys.executable, "-m", "symgen.cli", "build", "--check", "-q",
                           "-o", str(ROOT / "generated"), str(ROOT / "robots" / "rx90.yaml")],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]


def test_templates_contain_no_algebra():
    """Templates only place printed strings: no arithmetic on model data inside them."""
    for path in (ROOT / "templates").rglob("*.j2"):
        text = path.read_text()
        for forbidden in ("sympy", "expand", "simplify", "subs("):
            assert forbidden not in text, (path, forbidden)


def test_every_template_ships_in_the_wheel():
    """pyproject's package-data must cover every template of every backend and report (a
    wheel install has no checkout); every folder of modules must be a package."""
    import fnmatch
    import re

    root = Path(__file__).resolve().parent.parent
    text = (root / "pyproject.toml").read_text()
    # (tomllib is 3.11+; the project supports 3.10)
    section = text.split("[tool.setuptools.package-data]", 1)[1].split("\n[", 1)[0]
    data = {pkg: re.findall(r'"([^"]+)"', pats)
            for pkg, pats in re.findall(r'^"([\w.]+)" = \[(.*)\]$', section, re.M)}
    # packages are found by setuptools (include = ["symgen*"]): a folder of modules without
    # an __init__.py would be left out of the wheel
    assert re.search(r'include = \["symgen\*"\]', text)
    for folder in {p.parent for p in (root / "symgen").rglob("*.py")}:
        assert (folder / "__init__.py").is_file(), folder
    templates = [p for p in (root / "symgen").rglob("*.j2")]
    assert len(templates) >= 10
    missing = []
    for path in templates:
        rel = path.relative_to(root)
        owners = [pkg for pkg in data if rel.as_posix().startswith(pkg.replace(".", "/") + "/")]
        ok = any(fnmatch.fnmatch(rel.relative_to(pkg.replace(".", "/")).as_posix(), pat)
                 for pkg in owners for pat in data[pkg])
        if not ok:
            missing.append(rel.as_posix())
    assert not missing, f"not in package-data: {missing}"


def test_base_array_doc_names_the_list_it_follows():
    """A table that fixes some inertial parameters: `base` holds only the symbolic base
    parameters, in the order of <NAME>_BASE_INPUT_NAMES, not of <NAME>_BASE_NAMES."""
    text = (TABLE_PATHS["planar3r"].read_text() + "\n").replace(
        "name: planar3r", "name: partial")
    robot = table.loads(text)
    last = robot.frames[-1]
    import dataclasses

    import sympy as sp
    numeric = {k: sp.Float(v) for k, v in zip(
        ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"),
        (0.01, 0, 0, 0.02, 0, 0.03, 0.1, 0, 0, 1.0))}
    robot = dataclasses.replace(robot, frames=robot.frames[:-1] + (
        dataclasses.replace(last, inertia={**last.inertia, **numeric}),))
    h = codegen.render(robot, codegen.build_models(robot, ("idm",)), ("c",),
                       models=("idm",))["partial.h"]
    assert "#define PARTIAL_BASE_INPUT_NAMES" in h
    docs = [line for line in h.splitlines() if "base[" in line and "in the order of" in line]
    assert docs and all("PARTIAL_BASE_INPUT_NAMES" in line for line in docs), docs


FLOAT_MODELS = ("dgm", "jacobian", "idm", "inertia", "gravity", "ddm")


@pytest.mark.parametrize("name", ["rx90_offsets", "twist45", "panda"])
def test_float_build_runs_and_its_accuracy(name, tmp_path, capsys):
    """The --float C is compiled, loaded and called, with libm's sinf/cosf and with the
    float sine/cosine kernel (-D<NAME>_VECTOR_TRIG=1): against the double build on random
    states its relative error is a few float ulps amplified by the conditioning (printed;
    asserted below 1e-4 relative to each output's size)."""
    import numpy as np
    from helpers.generated import CLibrary, compile_shared
    from helpers.khalil import geom_vector, numeric_values, random_state

    from symgen.backends.c.printer import print_function

    robot = table.load(TABLE_PATHS[name])
    built = codegen.build_models(robot, FLOAT_MODELS)
    libs = {}
    # "float_vt": the float build with its sines and cosines by the float kernel
    for variant in ("double", "float", "float_vt"):
        scalar = variant[:5].rstrip("_") if variant != "double" else "double"
        folder = tmp_path / variant
        folder.mkdir()
        for fname, text in codegen.render(robot, built, ("c",), scalar,
                                          models=FLOAT_MODELS).items():
            (folder / fname).write_text(text)
        extra = ["-Wdouble-promotion"] if scalar == "float" else []
        if variant == "float_vt":
            extra.append(f"-D{name.upper()}_VECTOR_TRIG=1")
        so = compile_shared([folder / f"{name}.c"], folder / "lib.so", extra=extra)
        fns = [print_function(b.program, name, scalar) for b in built]
        for f in fns:
            object.__setattr__(f, "name", f.name[len(name) + 1:])
        libs[variant] = CLibrary(so, name, fns, np.float32 if scalar == "float" else np.float64)
    rng = np.random.default_rng(51)
    worst = {}
    geom = [geom_vector(robot, numeric_values(robot))] if robot.parameters else []
    for _ in range(50):
        q, qd, qdd = random_state(robot, rng)
        tau = rng.uniform(-5, 5, robot.dof)
        state = {"q": q, "qd": qd, "qdd": qdd, "tau": tau, "geom": geom[0] if geom else None}
        for fn_name, fn in libs["double"].functions.items():
            inputs = []
            for a in fn.args:
                if a.is_output:
                    continue
                inputs.append(state[a.name] if a.name in state and state[a.name] is not None
                              else np.full(a.size, 0.3))  # symbolic parameters
            ref = np.atleast_1d(libs["double"].call(fn_name, *inputs))
            for variant in ("float", "float_vt"):
                got = np.atleast_1d(libs[variant].call(fn_name, *inputs)).astype(np.float64)
                err = np.abs(got - ref).max() / max(1.0, np.abs(ref).max())
                key = fn_name + (" (kernel)" if variant == "float_vt" else "")
                worst[key] = max(worst.get(key, 0.0), err)
    with capsys.disabled():
        print(f"\n{name} --float, largest error relative to double: "
              + ", ".join(f"{k} {v:.1e}" for k, v in sorted(worst.items())))
    assert all(v < 1e-4 for v in worst.values()), worst


def _built_and_loaded(name: str, models, tmp_path):
    """(robot, built, programs by name, Python module, C libraries for gcc and clang) of
    the models asked for."""
    from helpers.generated import CLibrary, compile_shared, import_module

    from symgen.backends.c.printer import print_function
    from symgen.codegen.writer import write_folder

    robot = table.load(TABLE_PATHS[name])
    built = codegen.build_models(robot, models)
    write_folder(tmp_path / name, codegen.render(robot, built, models=models))
    py = import_module(tmp_path / name / f"{name}.py", name)
    fns = [print_function(b.program, name) for b in built]
    for f in fns:
        object.__setattr__(f, "name", f.name[len(name) + 1:])
    libs = [CLibrary(compile_shared([tmp_path / name / f"{name}.c"],
                                    tmp_path / f"lib_{cc}.so", cc), name, fns)
            for cc in COMPILERS]
    return robot, built, {b.program.name: b for b in built}, py, libs


@pytest.mark.parametrize("name", ["rx90_offsets", "panda", "tree5"])
def test_fused_dynamics_equals_idm_inertia_gravity(name, tmp_path):
    """--models ...,dynamics: one function giving tau, A and Q equal to idm, inertia and
    gravity (which the Pinocchio tests check), in C and in Python, sharing the trig."""
    import numpy as np
    from helpers.khalil import random_state

    robot, built, progs, py, libs = _built_and_loaded(
        name, ("idm", "inertia", "gravity", "dynamics"), tmp_path)
    assert progs["dynamics"].ops.fn <= progs["idm"].ops.fn  # the trig once
    rng = np.random.default_rng(91)

    def args(prog, state):
        return [state[i.name] if i.name in state else rng_params[i.name] for i in prog.inputs]

    rng_params = {i.name: rng.uniform(0.2, 0.8, len(i.symbols))
                  for b in built for i in b.program.inputs if i.parameter}
    for _ in range(20):
        q, qd, qdd = random_state(robot, rng)
        state = {"q": q, "qd": qd, "qdd": qdd}
        tau, A, Q = py.dynamics(*args(progs["dynamics"].program, state))
        np.testing.assert_allclose(tau, py.idm(*args(progs["idm"].program, state)),
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(A, py.inertia(*args(progs["inertia"].program, state)),
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(Q, py.gravity(*args(progs["gravity"].program, state)),
                                   rtol=1e-12, atol=1e-12)
        for lib in libs:  # gcc and clang
            c_tau, c_A, c_Q = lib.call("dynamics", *args(progs["dynamics"].program, state))
            np.testing.assert_allclose(c_tau, tau, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(c_A, np.ravel(A), rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(c_Q, Q, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", ["rx90", "panda", "tree5"])
def test_fused_kinematics_equals_dgm_jacobian_jdot_qdot(name, tmp_path):
    """--models ...,kinematics: one function giving T, J and J'qd equal to dgm, jacobian and
    jdot_qdot (which the Pinocchio tests check), in C and in Python, sharing the trig."""
    import numpy as np
    from helpers.khalil import random_state

    robot, built, progs, py, libs = _built_and_loaded(
        name, ("dgm", "jacobian", "jdot_qdot", "kinematics"), tmp_path)
    assert progs["kinematics"].ops.fn <= progs["jdot_qdot"].ops.fn + progs["dgm"].ops.fn
    rng = np.random.default_rng(92)
    params = {i.name: rng.uniform(0.2, 0.8, len(i.symbols))
              for b in built for i in b.program.inputs if i.parameter}

    def args(prog, state):
        return [state[i.name] if i.name in state else params[i.name] for i in prog.inputs]

    for _ in range(20):
        q, qd, _ = random_state(robot, rng)
        state = {"q": q, "qd": qd}
        T, J, Jdqd = py.kinematics(*args(progs["kinematics"].program, state))
        np.testing.assert_allclose(T, py.dgm(*args(progs["dgm"].program, state)),
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(J, py.jacobian(*args(progs["jacobian"].program, state)),
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(Jdqd, py.jdot_qdot(*args(progs["jdot_qdot"].program,
                                                           state)), rtol=1e-12, atol=1e-12)
        for lib in libs:  # gcc and clang
            c_T, c_J, c_Jdqd = lib.call("kinematics", *args(progs["kinematics"].program, state))
            np.testing.assert_allclose(c_T, np.ravel(T), rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(c_J, np.ravel(J), rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(c_Jdqd, Jdqd, rtol=1e-12, atol=1e-12)
