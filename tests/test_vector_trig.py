"""The vectorizable sine/cosine path of the generated C (``-D<NAME>_VECTOR_TRIG=1``): its
kernel against libm (within 1 ulp, libm itself beyond |x| = 1000 and for non-finite
angles), and every generated function built with it against the default build (which the
other tests check against Pinocchio), with gcc and clang."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from helpers.generated import CFLAGS, CLibrary, compilers, render_float

VECTOR = ("rx90", "panda", "tree5", "fourbar", "slidercrank")


def _vector_library(g, cc: str, tmp_path, extra: str = ""):
    name = g.robot.name
    src = tmp_path / f"{name}_vt_{cc}.c"
    src.write_text(f'#include "{g.folder / name}.c"\n{extra}')
    out = tmp_path / f"lib{name}_vt_{cc}.so"
    import subprocess

    subprocess.run([cc, *CFLAGS, f"-I{g.folder}", f"-D{name.upper()}_VECTOR_TRIG=1",
                    "-shared", "-fPIC", "-o", str(out), str(src), "-lm"], check=True,
                   capture_output=True, text=True)
    return out


def test_kernel_within_one_ulp_of_libm(generated, tmp_path):
    g = generated
    if g.robot.name != "rx90":
        pytest.skip("RX-90 only")
    wrapper = ("void test_sincos(int n, const double *x, double *s, double *c)"
               " { rx90_sincos(n, x, s, c); }\n")
    P = ctypes.POINTER(ctypes.c_double)
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-1000, 1000, 300000), rng.uniform(-4, 4, 100000),
                        np.arange(-40, 41) * np.pi / 4])
    for cc in compilers():
        lib = ctypes.CDLL(str(_vector_library(g, cc, tmp_path, wrapper)))

        def sincos(v, lib=lib):
            v = np.ascontiguousarray(v, dtype=float)
            s, c = np.empty_like(v), np.empty_like(v)
            lib.test_sincos(len(v), v.ctypes.data_as(P), s.ctypes.data_as(P),
                            c.ctypes.data_as(P))
            return s, c

        s, c = sincos(x)
        for got, ref in ((s, np.sin(x)), (c, np.cos(x))):
            ulps = np.abs(got - ref) / np.spacing(np.abs(ref))
            assert ulps.max() <= 1.0, (cc, ulps.max())
        # beyond the reduction's range, and for non-finite angles: libm's own values
        special = np.array([1000.5, -2e5, 1e300, 0.0, -0.0, 1e-300])
        s, c = sincos(special)
        np.testing.assert_array_equal(s, np.sin(special))
        np.testing.assert_array_equal(c, np.cos(special))
        s, c = sincos(np.array([0.3, np.inf, np.nan]))
        assert np.isnan(s[1:]).all() and np.isnan(c[1:]).all() and s[0] == np.sin(0.3)


def test_vector_trig_build_equals_the_default(generated, tmp_path):
    """Every function: the vector-trig build (gcc, clang) equals the default build to
    1e-13 (the kernel's 1 ulp, propagated); the batches call these functions."""
    g = generated
    if g.robot.name not in VECTOR:
        pytest.skip("selected robots only")
    rng = np.random.default_rng(4)
    functions = list(g.c.functions.values())
    for cc in compilers():
        vt = CLibrary(_vector_library(g, cc, tmp_path), g.robot.name, functions)
        checked = 0
        for name in g.programs:
            if name not in g.c.functions:
                continue
            fn = g.c.functions[name]
            ins = [a for a in fn.args if not a.is_output]
            for _ in range(5):
                args = [rng.uniform(-1.5, 1.5, a.size) for a in ins]
                st_ref, ref = g.c.call_status(name, *args)
                st, got = vt.call_status(name, *args)
                assert st == st_ref, name
                for x, y in zip(got if isinstance(got, list) else [got],
                                ref if isinstance(ref, list) else [ref]):
                    np.testing.assert_allclose(x, y, rtol=1e-13, atol=1e-13, err_msg=name)
            checked += 1
        assert checked >= 5


def test_float_kernel_accuracy(generated, tmp_path):
    """The float kernel (--float): within 1 float ulp of the exact sine and cosine for
    |x| <= 1000 (exact: libm in double, rounded to float)."""
    g = generated
    if g.robot.name != "rx90":
        pytest.skip("RX-90 only")
    folder = render_float(g, tmp_path / "float")
    src = tmp_path / "k.c"
    src.write_text(f'#include "{folder}/rx90.c"\n'
                   "void test_sincos(int n, const float *x, float *s, float *c)"
                   " { rx90_sincos(n, x, s, c); }\n")
    import subprocess

    for cc in compilers():
        so = tmp_path / f"k_{cc}.so"
        subprocess.run([cc, *CFLAGS, "-Wdouble-promotion", f"-I{folder}",
                        "-DRX90_VECTOR_TRIG=1", "-shared", "-fPIC", "-o", str(so), str(src),
                        "-lm"], check=True, capture_output=True, text=True)
        lib = ctypes.CDLL(str(so))
        P = ctypes.POINTER(ctypes.c_float)
        rng = np.random.default_rng(5)
        for limit, ulps_max in ((10.0, 1.0), (1000.0, 1.0)):
            x = rng.uniform(-limit, limit, 200000).astype(np.float32)
            s, c = np.empty_like(x), np.empty_like(x)
            lib.test_sincos(len(x), x.ctypes.data_as(P), s.ctypes.data_as(P),
                            c.ctypes.data_as(P))
            for got, ref in ((s, np.sin(x.astype(float))), (c, np.cos(x.astype(float)))):
                ref32 = ref.astype(np.float32)
                ulps = np.abs(got.astype(float) - ref32) / np.spacing(np.abs(ref32))
                assert ulps.max() <= ulps_max, (cc, limit, ulps.max())
