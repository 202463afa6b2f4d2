"""The compiled Python module (``<name>_compiled.py``): the generated C behind the NumPy
module's names and shapes, through ctypes. Checked against the C called through the tests'
own ctypes wrapper (helpers.generated.CLibrary), against Pinocchio, and for its fallback when
no C compiler is there."""

from __future__ import annotations

import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from helpers.dynamics import Setup, friction
from helpers.generated import import_module
from helpers.khalil import random_state

import symgen

ROOT = Path(__file__).resolve().parent.parent


def _compiled(g):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a fallback would warn: fail instead
        mod = import_module(g.folder / f"{g.robot.name}_compiled.py", f"{g.robot.name}_c")
    assert mod.COMPILED, mod.WHY_NOT_COMPILED
    return mod


def _inputs(spec, rng, count=None):
    inputs, _, _ = spec
    return [rng.uniform(-1.2, 1.2, (count, size) if count and varies else size)
            if varies else rng.uniform(0.2, 0.8, size) for _, size, varies in inputs]


def test_every_function_equals_the_c_and_its_batch_the_scalar_calls(generated):
    g = generated
    mod = _compiled(g)
    rng = np.random.default_rng(301)
    checked = 0
    for name, spec in mod._FUNCTIONS.items():
        args = _inputs(spec, rng)
        try:
            got = getattr(mod, name)(*args)
        except mod.Singular:
            status, _ = g.c.call_status(name, *args)
            assert status, f"{name}: Singular raised where the C returns 0"
            continue
        ref = g.c.call(name, *args)
        got_parts = got if isinstance(got, tuple) else (got,)
        ref_parts = ref if isinstance(ref, list) else [ref]
        py = getattr(g.py, name)(*args)  # the NumPy module: the same shapes
        py_parts = py if isinstance(py, tuple) else (py,)
        for part, r, p in zip(got_parts, ref_parts, py_parts, strict=True):
            assert part.shape == np.shape(p), name
            np.testing.assert_allclose(part.ravel(), r, rtol=1e-14, atol=1e-14, err_msg=name)
        if any(varies for _, _, varies in spec[0]):
            N = 9
            bargs = _inputs(spec, rng, N)
            try:
                batch = getattr(mod, name)(*bargs)
            except mod.Singular:
                continue
            batch_parts = batch if isinstance(batch, tuple) else (batch,)
            for k in range(N):
                one = [a[k] if varies else a for a, (_, _, varies) in zip(bargs, spec[0])]
                single = getattr(mod, name)(*one)
                single = single if isinstance(single, tuple) else (single,)
                for b, s in zip(batch_parts, single, strict=True):
                    np.testing.assert_array_equal(b[k], s, err_msg=f"{name} state {k}")
        checked += 1
    assert checked >= 4


def test_wrong_sizes_are_refused_not_broadcast(generated):
    g = generated
    mod = _compiled(g)
    name = "dgm" if "dgm" in mod._FUNCTIONS else next(iter(mod._FUNCTIONS))
    args = _inputs(mod._FUNCTIONS[name], np.random.default_rng(302))
    with pytest.raises(ValueError, match="values, expected"):
        getattr(mod, name)(*[a[:-1] if a.size > 1 else a for a in args])
    with pytest.raises(ValueError, match="values, expected"):
        getattr(mod, name)(*[0.5 if k == 0 else a for k, a in enumerate(args)])
    with pytest.raises(TypeError):
        getattr(mod, name)()


def test_dynamics_against_pinocchio(generated):
    """idm, inertia and ddm of the compiled module against rnea, crba and aba, one state at
    a time and 2000 states in one call."""
    import pinocchio as pin

    g = generated
    if g.robot.closed or g.robot.floating:
        pytest.skip("open fixed-base structures only")
    mod = _compiled(g)
    s = Setup(g)
    rng = np.random.default_rng(303)
    n = g.robot.dof

    def args(name, **state):
        return [state[k] if k in state else s.params[k]
                for k, _, _ in mod._FUNCTIONS[name][0]]

    qs = np.array([np.concatenate(random_state(g.robot, rng)) for _ in range(2000)])
    q, qd, qdd = qs[:, :n], qs[:, n:2 * n], qs[:, 2 * n:]
    tau = mod.idm(*args("idm", q=q, qd=qd, qdd=qdd))
    for k in range(0, 2000, 97):
        ref = pin.rnea(s.model, s.data, q[k], qd[k], qdd[k]) + friction(g.robot, s.std, qd[k])
        np.testing.assert_allclose(tau[k], ref, rtol=1e-10, atol=1e-10 * (1 + abs(ref).max()))
        np.testing.assert_allclose(mod.idm(*args("idm", q=q[k], qd=qd[k], qdd=qdd[k])),
                                   tau[k], rtol=0, atol=0)
        M = pin.crba(s.model, s.data, q[k])
        M = np.triu(M) + np.triu(M, 1).T
        A = mod.inertia(*args("inertia", q=q[k]))
        np.testing.assert_allclose(A, M, rtol=1e-10, atol=1e-10 * abs(M).max())
        acc = mod.ddm(*args("ddm", q=q[k], qd=qd[k], tau=tau[k]))
        np.testing.assert_allclose(acc, qdd[k], rtol=1e-8, atol=1e-8)


def _run(code: str, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, cwd=ROOT, timeout=300)


def test_fallback_without_a_compiler_and_the_cache(tmp_path):
    """No compiler: a warning, COMPILED False, every function the NumPy module's. With one:
    compiled once, the second import loads the cached library."""
    out = tmp_path / "out"
    subprocess.run([sys.executable, "-m", "symgen", "build", "-q", "--models", "dgm,idm",
                    "robots/rx90.yaml", "-o", str(out)], cwd=ROOT, check=True,
                   capture_output=True)
    code = (f"import symgen, numpy as np; m = symgen.generated_module('rx90', {str(out)!r}, "
            "compiled=True); print(m.COMPILED, m.dgm is m._py.dgm); "
            "print(np.round(m.dgm([0.1] * 6)[0, 3], 12))")
    env = {k: v for k, v in os.environ.items() if k != "CC"}
    none = _run(code, {**env, "PATH": str(tmp_path / "empty")})
    assert none.returncode == 0, none.stderr
    assert none.stdout.split()[:2] == ["False", "True"]
    assert "no C compiler found" in none.stderr and "using rx90.py (NumPy)" in none.stderr
    # a CC that is not there is said, not replaced silently by another compiler
    missing = _run(code, {**env, "CC": str(tmp_path / "no-such-cc")})
    assert missing.returncode == 0, missing.stderr
    assert missing.stdout.split()[:2] == ["False", "True"]
    assert "no-such-cc is not found" in missing.stderr
    # CC with options: the program, then its options before SYMGEN_CFLAGS
    with_options = _run(code, {**env, "CC": "cc -DSYMGEN_TEST_OPTION=1"})
    assert with_options.returncode == 0 and with_options.stdout.split()[:2] == ["True", "False"]
    first = _run(code, env)
    assert first.returncode == 0, first.stderr
    assert first.stdout.split()[:2] == ["True", "False"]
    assert first.stdout.split()[2] == none.stdout.split()[2]  # the same pose either way
    libs = sorted((out / "rx90" / "__pycache__").glob("rx90_compiled-*.so"),
                  key=lambda p: p.stat().st_mtime_ns)
    assert len(libs) == 2  # CC with options, and cc: one library each
    libs = libs[-1:]  # cc's, the last compiled
    stamp = libs[0].stat().st_mtime_ns
    time.sleep(0.01)
    second = _run(code, env)
    assert second.returncode == 0 and second.stdout == first.stdout
    assert libs[0].stat().st_mtime_ns == stamp  # loaded, not compiled again
    # the build still owns its folder: __pycache__ is disposable, --check passes
    check = subprocess.run([sys.executable, "-m", "symgen", "build", "--check", "-q",
                            "--models", "dgm,idm", "robots/rx90.yaml", "-o", str(out)],
                           cwd=ROOT, capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr


def test_api_names_the_missing_module(tmp_path):
    with pytest.raises(FileNotFoundError, match="--lang c,python"):
        symgen.generated_module("rx90", tmp_path, compiled=True)
