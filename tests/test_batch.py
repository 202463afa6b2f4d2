"""The generated Python evaluates N states at once: every function called with (N, n)
state arrays returns, with a leading N axis, what N scalar calls return."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.generated import check_c_batches


def test_batch_equals_scalar_calls(generated):
    g = generated
    rng = np.random.default_rng(81)
    N = 12
    checked = 0
    for name, prog in g.programs.items():
        states = [i for i in prog.inputs if not i.parameter]
        if not states:
            continue
        batch = {i.name: rng.uniform(-1.2, 1.2, (N, len(i.symbols))) for i in states}
        params = {i.name: rng.uniform(0.2, 0.8, len(i.symbols)) for i in prog.inputs
                  if i.parameter}
        args = [batch[i.name] if i.name in batch else params[i.name] for i in prog.inputs]
        fn = getattr(g.py, name)
        try:
            got = fn(*args)
        except g.py.Singular:
            continue  # some state of the batch is singular for a random parameter set
        ref = []
        for k in range(N):
            one = [batch[i.name][k] if i.name in batch else params[i.name]
                   for i in prog.inputs]
            ref.append(fn(*one))
        if isinstance(got, tuple):  # several outputs (idm_floating: F0, tau)
            for k, part in enumerate(got):
                np.testing.assert_allclose(part, np.array([r[k] for r in ref]), rtol=1e-12,
                                           atol=1e-12, err_msg=f"{name} output {k}")
        else:
            np.testing.assert_allclose(got, np.array(ref), rtol=1e-12, atol=1e-12,
                                       err_msg=name)
        checked += 1
    assert checked >= 5


def test_batch_of_the_regressor_on_20000_states(generated):
    """20 000 states of the Panda's identification model in one call (time printed)."""
    import time

    g = generated
    if g.robot.name != "panda":
        pytest.skip("Panda only")
    rng = np.random.default_rng(82)
    q, qd, qdd = (rng.uniform(-1, 1, (20000, 7)) for _ in range(3))
    t0 = time.perf_counter()
    Phi = g.py.regressor(q, qd, qdd)
    seconds = time.perf_counter() - t0
    assert Phi.shape[:2] == (20000, 7)
    print(f"\npanda regressor, 20000 states: {seconds:.3f} s")


def test_c_batch_equals_scalar_calls_bit_for_bit(generated):
    """<name>_<model>_batch(count, ...) gives, state by state, exactly the scalar C
    function's output (the same code in a loop), for gcc and clang; a function that
    divides returns the number of singular states."""
    g = generated
    rng = np.random.default_rng(83)

    def states(prog):
        return {i.name: rng.uniform(-1.2, 1.2, (9, len(i.symbols))) for i in prog.inputs
                if not i.parameter}

    for lib in [g.c, *g.c_other.values()]:
        assert check_c_batches(lib, g.programs, states, rng) >= 5
