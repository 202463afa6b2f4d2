"""A second code generator as a competitor: CasADi (SX graphs, ``Function.generate`` writes
C) against symgen's generated C, in one executable, on the same random states.

    python bench/casadi_bench.py [robots/rx90.yaml robots/puma560.yaml ...]

For each table, with the same random physically consistent inertial parameters on both
sides (seed 0, no friction; needs ``pip install casadi``), CasADi gets a textbook recursive
Newton-Euler (the course's eqs. [79]-[89] on 4x4 transforms of the same
Khalil-Kleinfinger parameters), the mass matrix as the Jacobian of that RNEA with respect
to qdd (CasADi's own automatic differentiation), and the forward kinematics as the product
of the link transforms. Both outputs are checked equal (1e-12) before timing. Both C files
are compiled with gcc -O2 into one harness that alternates the loops over 4096 distinct
inputs and prints the median ns/call, the ratio, and the floor: the time of the n sines
and cosines alone."""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from pinocchio_bench import numeric_without_friction  # noqa: E402

from symgen import codegen, table  # noqa: E402

FUNCS = ("dgm", "idm", "inertia")


def casadi_functions(robot):
    """dgm, idm and inertia of ``robot`` (numeric) as CasADi functions of SX."""
    import casadi as ca

    n = robot.dof
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    col = {f.j: k for k, f in enumerate(robot.joints)}

    def num(e, f):
        e = sp.sympify(e).subs({sp.Symbol(k, real=True): v for k, v in robot.constants.items()})
        if f.q is not None:
            e = e.subs(f.q, 0)
        return float(e)

    def rz(a):
        c, s = ca.cos(a), ca.sin(a)
        return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        return ca.DM([[1, 0, 0], [0, c, -s], [0, s, c]])

    R, P = {}, {}  # ant(j)R_j and ant(j)P_j
    for f in robot.frames:
        g = {k: num(getattr(f, k), f) for k in ("gamma", "b", "alpha", "d", "theta", "r")}
        th = g["theta"] + (q[col[f.j]] if f.sigma == 0 else 0)
        r = g["r"] + (q[col[f.j]] if f.sigma == 1 else 0)
        A0 = rz(g["gamma"]) @ rx(g["alpha"])
        R[f.j] = A0 @ rz(th)
        P[f.j] = ca.vertcat(0, 0, g["b"]) + A0 @ ca.vertcat(g["d"], 0, 0) \
            + R[f.j] @ ca.vertcat(0, 0, r)
    # forward kinematics of the last frame
    Rw, Pw = {0: ca.SX.eye(3)}, {0: ca.SX.zeros(3, 1)}
    for f in robot.frames:
        Rw[f.j] = Rw[f.ant] @ R[f.j]
        Pw[f.j] = Pw[f.ant] + Rw[f.ant] @ P[f.j]
    last = robot.frames[-1].j
    T = ca.vertcat(ca.horzcat(Rw[last], Pw[last]), ca.DM([[0, 0, 0, 1]]))
    # textbook RNEA in each link's frame (course eqs. [79]-[89])
    g0 = ca.DM([float(sp.sympify(x)) for x in robot.gravity])
    z = ca.DM([0, 0, 1])
    w, wd, vd = {0: ca.SX.zeros(3, 1)}, {0: ca.SX.zeros(3, 1)}, {0: -g0}
    F, M = {}, {}
    for f in robot.frames:
        A = R[f.j].T
        i = f.ant
        wi = A @ w[i]
        k = col.get(f.j)
        if f.sigma == 0:
            w[f.j] = wi + z * qd[k]
            wd[f.j] = A @ wd[i] + z * qdd[k] + ca.cross(wi, z * qd[k])
        else:
            w[f.j], wd[f.j] = wi, A @ wd[i]
        vd[f.j] = A @ (vd[i] + ca.cross(wd[i], P[f.j]) + ca.cross(w[i], ca.cross(w[i], P[f.j])))
        if f.sigma == 1:
            vd[f.j] = vd[f.j] + z * qdd[k] + 2 * ca.cross(wi, z * qd[k])
        p = {kk: float(v) for kk, v in f.inertia.items()}
        J = ca.DM([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                   [p["XZ"], p["YZ"], p["ZZ"]]])
        MS = ca.DM([p["MX"], p["MY"], p["MZ"]])
        F[f.j] = p["M"] * vd[f.j] + ca.cross(wd[f.j], MS) + ca.cross(w[f.j],
                                                                    ca.cross(w[f.j], MS))
        M[f.j] = J @ wd[f.j] + ca.cross(w[f.j], J @ w[f.j]) + ca.cross(MS, vd[f.j])
    fo, mo = {}, {}
    tau = [None] * n
    for f in reversed(robot.frames):
        fj, mj = F[f.j], M[f.j]
        for c in robot.frames:
            if c.ant == f.j:
                fc = R[c.j] @ fo[c.j]
                fj = fj + fc
                mj = mj + R[c.j] @ mo[c.j] + ca.cross(P[c.j], fc)
        fo[f.j], mo[f.j] = fj, mj
        if f.is_joint:
            k = col[f.j]
            tau[k] = (fj[2] if f.sigma == 1 else mj[2]) + float(f.inertia["IA"]) * qdd[k]
    tau = ca.vertcat(*tau)
    A = ca.jacobian(tau, qdd)
    return {
        "dgm": ca.Function("cas_dgm", [q], [ca.reshape(T.T, 16, 1)]),
        "idm": ca.Function("cas_idm", [q, qd, qdd], [tau]),
        "inertia": ca.Function("cas_inertia", [q], [ca.reshape(A.T, n * n, 1)]),
    }


HARNESS = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "%(name)s.h"
#include "cas.h"
#define N 4096
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a,
    y = *(const double *)b; return (x > y) - (x < y); }
static double median(double *v, int n) { qsort(v, n, sizeof *v, cmp); return v[n / 2]; }
static double qs[N][%(n)d], vs[N][%(n)d], as[N][%(n)d], out[%(nout)d], out2[%(nout)d];
int main(void) {
    const int REPS = %(reps)d, n = %(n)d;
    srand(1);
    for (int i = 0; i < N; ++i) for (int k = 0; k < n; ++k) {
        qs[i][k] = 6.0 * rand() / RAND_MAX - 3; vs[i][k] = 6.0 * rand() / RAND_MAX - 3;
        as[i][k] = 6.0 * rand() / RAND_MAX - 3; }
    casadi_int iw[64]; double w[%(nw)d]; const double *arg[4]; double *res[1];
    double sink = 0, maxerr = 0;
%(blocks)s
    { double tt[101]; for (int r = 0; r < REPS; ++r) { double t0 = now();
        for (int i = 0; i < N; ++i) for (int k = 0; k < n; ++k) {
            sink += sin(qs[i][k]) + cos(qs[i][k]); }
        tt[r] = (now() - t0) / N; }
      printf("trig %%.1f\n", median(tt, REPS)); }
    printf("maxerr %%g sink %%g\n", maxerr, sink);
    return 0;
}
"""

BLOCK = r"""
    { double ts[101], tc[101];
      for (int r = 0; r < REPS; ++r) {
        double t0 = now();
        for (int i = 0; i < N; ++i) { %(gen)s; sink += out[1]; }
        double t1 = now();
        for (int i = 0; i < N; ++i) { %(args)s res[0] = out2; cas_%(fn)s(arg, res, iw, w, 0);
                                      sink += out2[1]; }
        double t2 = now();
        ts[r] = (t1 - t0) / N; tc[r] = (t2 - t1) / N; }
      for (int i = 0; i < 64; ++i) { %(gen)s; %(args)s res[0] = out2;
          cas_%(fn)s(arg, res, iw, w, 0);
          for (int k = 0; k < %(size)d; ++k) { double e = fabs(out[k] - out2[k]) /
              (1 + fabs(out[k])); if (e > maxerr) maxerr = e; } }
      printf("%(fn)s %%.1f %%.1f\n", median(ts, REPS), median(tc, REPS)); }
"""


def run(path: Path, reps: int):
    import casadi as ca

    robot = numeric_without_friction(table.load(path))
    if robot.parameters or any(not sp.sympify(g).is_number for g in robot.gravity):
        import dataclasses

        robot = dataclasses.replace(robot, gravity=(0, 0, -9.81))
    if robot.Z is not None or robot.E is not None or robot.parameters:
        raise SystemExit(f"{path}: the CasADi side models no Z, E or symbolic lengths")
    built = codegen.build_models(robot, FUNCS)
    n = robot.dof
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for fname, text in codegen.render(robot, built, ("c",), models=FUNCS).items():
            (tmp / fname).write_text(text)
        fns = casadi_functions(robot)
        gen = ca.CodeGenerator("cas.c", {"with_header": True})
        for f in fns.values():
            gen.add(f)
        gen.generate(str(tmp) + "/")
        nw = max(int(f.sz_w()) for f in fns.values()) + 16
        calls = {"dgm": (f"{robot.name}_dgm(qs[i], out)", "arg[0] = qs[i];", 16),
                 "idm": (f"{robot.name}_idm(qs[i], vs[i], as[i], out)",
                         "arg[0] = qs[i]; arg[1] = vs[i]; arg[2] = as[i];", n),
                 "inertia": (f"{robot.name}_inertia(qs[i], out)", "arg[0] = qs[i];", n * n)}
        blocks = "".join(BLOCK % dict(fn=k, gen=g, args=a, size=sz)
                         for k, (g, a, sz) in calls.items())
        src = HARNESS % dict(name=robot.name, n=n, nout=max(16, n * n), nw=nw, reps=reps,
                             blocks=blocks)
        (tmp / "h.c").write_text(src)
        subprocess.run(["gcc", "-O2", "-o", "h", "h.c", f"{robot.name}.c", "cas.c", "-lm"],
                       cwd=tmp, check=True, capture_output=True, text=True)
        res = subprocess.run([str(tmp / "h")], capture_output=True, text=True, check=True)
    rows, trig, err = [], None, None
    for line in res.stdout.splitlines():
        parts = line.split()
        if parts[0] in calls:
            rows.append((parts[0], float(parts[1]), float(parts[2])))
        elif parts[0] == "trig":
            trig = float(parts[1])
        elif parts[0] == "maxerr":
            err = float(parts[1])
    if err is None or err > 1e-12:
        raise SystemExit(f"{path}: symgen and CasADi differ by {err}")
    return robot.name, rows, trig, err


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--reps", type=int, default=51)
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / "rx90.yaml",
                                               ROOT / "robots" / "puma560.yaml"]
    print(f"{'function':<18} {'symgen ns':>10} {'CasADi ns':>10} {'ratio':>6}")
    for path in paths:
        name, rows, trig, err = run(path, args.reps)
        for fn, t_s, t_c in rows:
            print(f"{name + '_' + fn:<18} {t_s:>10.1f} {t_c:>10.1f} {t_s / t_c:>6.2f}")
        print(f"{name}: {len(rows)} functions equal to 1e-12 (largest difference {err:.1e}); "
              f"the n sines and cosines alone: {trig:.1f} ns")


if __name__ == "__main__":
    main()
