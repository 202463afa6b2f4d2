"""The across-state vectorized batches of the generated C (``-D<NAME>_VECTOR_BATCH=1``):
blocks of <NAME>_LANES states in one loop that the compiler vectorizes. Each state of a
batch equals, bit for bit, the scalar function of the same build (which uses the same
sine/cosine kernel with ``-D<NAME>_VECTOR_TRIG=1``), including the tail of a count that is
not a multiple of the block, the blocks that fall back to the scalar function (an angle
beyond the kernel's range, a singular state), and the float build; the vector code matches
Pinocchio; gcc and clang do vectorize the loop."""

from __future__ import annotations

import ctypes
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from helpers.dynamics import Setup, friction
from helpers.generated import CFLAGS, CLibrary, check_c_batches, compilers, render_float
from helpers.khalil import random_state

VECTOR = ("rx90", "panda", "tree5", "fourbar", "slidercrank", "floating_tree")
N = 29  # three blocks of 8 and a tail of 5


def _avx2() -> bool:
    try:
        return " avx2" in Path("/proc/cpuinfo").read_text()
    except OSError:
        return False


def _builds() -> list[list[str]]:
    """Generic x86-64 (no vector instructions beyond SSE2: the lanes still run, slower),
    and AVX2 where this machine can run it. Bit for bit needs a*b + c never fused into
    one FMA: -ffp-contract=off, and -fno-tree-slp-vectorize because gcc 12's SLP pass
    still writes vfmsubadd in scalar code with contraction off. Otherwise the two differ
    in the last bits (test_fused_multiply_adds_stay_within_1e_13)."""
    exact = ["-O3", "-ffp-contract=off", "-fno-tree-slp-vectorize"]
    return [exact] + ([[*exact, "-march=x86-64-v3"]] if _avx2() else [])


def _fastest(builds: list[list[str]]) -> list[list[str]]:
    """The vector build only (every robot), or the generic one without AVX2; the generic
    build, which exercises the same lanes without vector instructions, runs on the RX-90."""
    return builds[-1:]


_LIBS: dict[tuple, tuple[Path, str]] = {}  # each build compiled once (-O3: up to 10 s)

# what each compiler says of the loops it vectorized
REPORTS = {"gcc": (["-fopt-info-vec-optimized"],
                   r":(\d+):\d+: optimized: loop vectorized using 32 byte"),
           "clang": (["-Rpass=loop-vectorize"], r":(\d+):\d+: remark: vectorized loop")}


def _compile(folder: Path, name: str, cc: str, flags, tmp_path, tag: str):
    """(shared library, the compiler's messages) of ``folder/name.c`` with both options."""
    key = (str(folder), name, cc, tuple(flags))
    if key not in _LIBS:
        guard = name.upper()
        out = tmp_path / f"lib{name}_vb_{cc}_{tag}.so"
        res = subprocess.run([cc, *CFLAGS, *flags, f"-D{guard}_VECTOR_BATCH=1",
                              f"-D{guard}_VECTOR_TRIG=1", "-shared", "-fPIC", "-o", str(out),
                              str(folder / f"{name}.c"), "-lm"],
                             check=True, capture_output=True, text=True)
        _LIBS[key] = (out, res.stderr)
    return _LIBS[key]


def _library(folder: Path, name: str, cc: str, flags, tmp_path, tag: str) -> Path:
    return _compile(folder, name, cc, flags, tmp_path, tag)[0]


def _states(prog, rng, dtype):
    """N random states, with an angle beyond the kernel's range in the first block and an
    all-zero state (singular for most functions that divide) in the second: both blocks go
    back to the scalar function; the third block is the lanes' own, for every function."""
    states = [i for i in prog.inputs if not i.parameter]
    batch = {i.name: rng.uniform(-1.2, 1.2, (N, len(i.symbols))).astype(dtype)
             for i in states}
    first = states[0].name
    batch[first][2] += 1500.0
    for i in states:
        batch[i.name][11] = 0.0
    return batch


def _check_batches(lib: CLibrary, programs, rng, dtype, tol: float = 0.0) -> int:
    return check_c_batches(lib, programs, lambda prog: _states(prog, rng, dtype), rng,
                           dtype, tol)


def test_vector_batch_equals_the_scalar_function_bit_for_bit(generated, tmp_path):
    g = generated
    if g.robot.name not in VECTOR:
        pytest.skip("selected robots only")
    functions = list(g.c.functions.values())
    builds = _builds() if g.robot.name == "rx90" else _fastest(_builds())
    for cc in compilers():
        for k, flags in enumerate(builds):
            lib = CLibrary(_library(g.folder, g.robot.name, cc, flags, tmp_path, str(k)),
                           g.robot.name, functions)
            assert _check_batches(lib, g.programs, np.random.default_rng(7), float) >= 3


def _default_contraction(cc: str) -> list[str]:
    """AVX2 with the compiler's own contraction (FMA), and its vectorization report."""
    return ["-O3", "-march=x86-64-v3", *REPORTS[cc][0]]


def test_fused_multiply_adds_stay_within_1e_13(generated, tmp_path):
    """With the compilers' default contraction and AVX2 (FMA), batch and scalar agree to
    1e-13 of each output's magnitude."""
    g = generated
    if g.robot.name != "rx90":
        pytest.skip("RX-90 only")
    if not _avx2():
        pytest.skip("AVX2 only")
    functions = list(g.c.functions.values())
    for cc in compilers():
        lib = CLibrary(_library(g.folder, g.robot.name, cc, _default_contraction(cc),
                                tmp_path, "fma"), g.robot.name, functions)
        assert _check_batches(lib, g.programs, np.random.default_rng(7), float, 1e-13) >= 10


def test_float_vector_batch_equals_the_scalar_function(generated, tmp_path):
    g = generated
    if g.robot.name != "rx90":
        pytest.skip("RX-90 only")
    folder = render_float(g, tmp_path / "float")
    functions = list(g.c.functions.values())  # the same arrays, of float
    for cc in compilers():
        for k, flags in enumerate(_fastest(_builds())):
            lib = CLibrary(_library(folder, g.robot.name, cc, flags, tmp_path, f"f{k}"),
                           g.robot.name, functions, dtype=np.float32)
            assert _check_batches(lib, g.programs, np.random.default_rng(8),
                                  np.float32) >= 10


def test_vector_batch_against_pinocchio(generated, tmp_path):
    """The lanes themselves (no state falls back) against Pinocchio's rnea and crba."""
    import pinocchio as pin

    g = generated
    if g.robot.name not in ("rx90", "panda", "tree5"):
        pytest.skip("selected robots only")
    s = Setup(g)
    n = g.robot.dof
    rng = np.random.default_rng(9)
    states = [random_state(g.robot, rng) for _ in range(N)]
    q, qd, qdd = (np.ascontiguousarray([st[i] for st in states]) for i in range(3))
    dbl = ctypes.POINTER(ctypes.c_double)
    for cc in compilers():
        for k, flags in enumerate(_fastest(_builds())):  # compiled for the test above
            lib = ctypes.CDLL(str(_library(g.folder, g.robot.name, cc, flags, tmp_path,
                                           f"p{k}")))
            tau = np.zeros((N, n))
            A = np.zeros((N, n * n))
            args = {"q": q, "qd": qd, "qdd": qdd, **s.params}
            for name, out in (("idm", tau), ("inertia", A)):
                fn = g.c.functions[name]
                ins = [np.ascontiguousarray(args[a.name], dtype=float) for a in fn.args
                       if not a.is_output]
                getattr(lib, f"{g.robot.name}_{name}_batch")(
                    ctypes.c_int(N), *[b.ctypes.data_as(dbl) for b in ins],
                    out.ctypes.data_as(dbl))
            for i in range(N):
                ref = pin.rnea(s.model, s.data, q[i], qd[i], qdd[i]) + friction(
                    g.robot, s.std, qd[i])
                scale = max(1.0, np.abs(ref).max())
                np.testing.assert_allclose(tau[i], ref, rtol=0, atol=1e-12 * scale)
                M = pin.crba(s.model, s.data, q[i])
                M = np.triu(M) + np.triu(M, 1).T
                np.testing.assert_allclose(A[i].reshape(n, n), M, rtol=0,
                                           atol=1e-12 * max(1.0, np.abs(M).max()))


def test_the_lane_loops_are_vectorized(generated, tmp_path):
    """gcc and clang report the lane loop of the dgm, idm and inertia as vectorized for
    AVX2 (a compile only: any x86-64 machine can check it)."""
    g = generated
    if g.robot.name != "rx90":
        pytest.skip("RX-90 only")
    lines = (g.folder / "rx90.c").read_text().splitlines()
    loops = {}
    for name in ("dgm", "idm", "inertia"):
        start = lines.index(next(x for x in lines
                                 if x.startswith(f"static int rx90_{name}_lanes(")))
        loops[name] = next(i for i in range(start, len(lines))
                           if lines[i].strip() == "for (int l = 0; l < RX90_LANES; ++l) {") + 1
    for cc in compilers():
        _, report = _compile(g.folder, "rx90", cc, _default_contraction(cc), tmp_path, "fma")
        vectorized = {int(m.group(1)) for m in re.finditer(REPORTS[cc][1], report)}
        for name, line in loops.items():
            assert line in vectorized, (cc, name, line)
