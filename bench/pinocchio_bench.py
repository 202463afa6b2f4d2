"""Pinocchio (C++, header-only, -O3) against the generated C, in one process, same inputs.

    python bench/pinocchio_bench.py [robots/rx90.yaml ...]

Needs Pinocchio's and Eigen's headers: ``pip install pin cmeel-eigen`` (the ``test`` extra
installs pin). The harness builds the Pinocchio model from the robot table (joint j = frame
j, as in the tests), compiles the generated C with gcc -O2 and the harness with g++ -O3,
then alternates the two implementations over the same 4096 random inputs and prints the
median ns/call of each and their ratio.
"""

from __future__ import annotations

import argparse
import site
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symgen import codegen, table  # noqa: E402

PAIRS = {
    # generated function -> (Pinocchio call, label)
    "transforms": ("pinocchio::forwardKinematics(model, data, qv);", "forwardKinematics"),
    "jacobian": ("pinocchio::computeJointJacobians(model, data, qv); "
                 "pinocchio::getJointJacobian(model, data, NJ, "
                 "pinocchio::LOCAL_WORLD_ALIGNED, Jp);",
                 "computeJointJacobians+getJointJacobian"),
}

HARNESS = r"""
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>
extern "C" {
#include "%(name)s.h"
}
static double now() {
    return std::chrono::duration<double, std::nano>(
        std::chrono::steady_clock::now().time_since_epoch()).count();
}
int main() {
    pinocchio::Model model;
%(joints)s
    pinocchio::Data data(model);
    const int N = 4096, NQ = %(nq)d, REPS = %(reps)d;
    const pinocchio::JointIndex NJ = %(nq)d;
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    std::vector<Eigen::VectorXd> qs(N, Eigen::VectorXd(NQ));
    for (auto &q : qs) for (int k = 0; k < NQ; ++k) q[k] = u(gen);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jp(6, NQ);
    Jp.setZero();
    static double out[%(nout)d];
    double sink = 0;
    std::vector<double> tp, tg;
    for (int r = 0; r < REPS; ++r) {
        double t0 = now();
        for (int i = 0; i < N; ++i) { const Eigen::VectorXd &qv = qs[i]; %(pin_call)s
                                      sink += Jp(0, 0) + data.oMi[NJ].translation()[0]; }
        double t1 = now();
        for (int i = 0; i < N; ++i) { %(gen_call)s; sink += out[3]; }
        double t2 = now();
        tp.push_back((t1 - t0) / N);
        tg.push_back((t2 - t1) / N);
    }
    std::sort(tp.begin(), tp.end());
    std::sort(tg.begin(), tg.end());
    std::printf("%%.1f %%.1f %%g\n", tp[REPS / 2], tg[REPS / 2], sink);
}
"""


def include_dirs() -> list[str]:
    for base in site.getsitepackages():
        prefix = Path(base) / "cmeel.prefix" / "include"
        if (prefix / "pinocchio").is_dir() and (prefix / "eigen3").is_dir():
            return [str(prefix), str(prefix / "eigen3")]
    raise SystemExit("Pinocchio/Eigen headers not found: pip install pin cmeel-eigen")


def kk(gamma, b, alpha, d, theta, r):
    def rz(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])

    def t(x=0.0, z=0.0):
        m = np.eye(4)
        m[0, 3], m[2, 3] = x, z
        return m

    return rz(gamma) @ t(z=b) @ rx(alpha) @ t(x=d) @ rz(theta) @ t(z=r)


def joints_code(robot) -> str:
    values = {sp.Symbol(k, real=True): v for k, v in robot.constants.items()}
    values.update({s: 0.5 for s in robot.parameters})
    lines = []
    for f in robot.frames:
        g = [float(sp.sympify(getattr(f, k)).subs(values).subs({f.q: 0}))
             for k in ("gamma", "b", "alpha", "d", "theta", "r")]
        M = kk(*g)
        rot = ", ".join(repr(float(x)) for x in M[:3, :3].ravel())
        pos = ", ".join(repr(float(x)) for x in M[:3, 3])
        joint = "JointModelRZ" if f.sigma == 0 else "JointModelPZ"
        lines.append(
            f"    {{ Eigen::Matrix3d R; R << {rot}; Eigen::Vector3d p({pos});\n"
            f"      model.addJoint({f.ant}, pinocchio::{joint}(), pinocchio::SE3(R, p), "
            f"\"j{f.j}\"); }}")
    return "\n".join(lines)


def run(path: Path, reps: int) -> list[tuple[str, str, float, float]]:
    robot = table.load(path)
    if any(not f.is_joint for f in robot.frames):
        return []
    built = codegen.build_models(robot, ("transforms", "jacobian"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name, text in codegen.render(robot, built, ("c",)).items():
            (tmp / name).write_text(text)
        subprocess.run(["gcc", "-std=c99", "-O2", "-c", f"{robot.name}.c", "-o", "gen.o"],
                       cwd=tmp, check=True)
        geom = ", geom" if robot.parameters else ""
        for fn, (pin_call, label) in PAIRS.items():
            nout = 16 * robot.n_frames if fn == "transforms" else 6 * robot.dof
            gen_call = (f"static const double geom[{max(1, len(robot.parameters))}] = {{0.5}}; "
                        f"{robot.name}_{fn}(qs[i].data(){geom}, out)")
            src = HARNESS % dict(name=robot.name, joints=joints_code(robot), nq=robot.dof,
                                 reps=reps, nout=nout, pin_call=pin_call, gen_call=gen_call)
            (tmp / "h.cpp").write_text(src)
            inc = [f"-I{d}" for d in include_dirs()]
            subprocess.run(["g++", "-O3", "-std=c++17", "-DNDEBUG",
                            "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
                            "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
                            *inc, "h.cpp", "gen.o", "-o", "h"], cwd=tmp, check=True)
            out = subprocess.run([str(tmp / "h")], capture_output=True, text=True, check=True)
            t_pin, t_gen = (float(x) for x in out.stdout.split()[:2])
            rows.append((f"{robot.name}_{fn}", label, t_gen, t_pin))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--reps", type=int, default=51)
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / "rx90.yaml"]
    print(f"{'generated':<22} {'ns':>7}   {'Pinocchio':<40} {'ns':>7} {'ratio':>6}")
    for path in paths:
        for gen, label, t_gen, t_pin in run(path, args.reps):
            print(f"{gen:<22} {t_gen:>7.1f}   {label:<40} {t_pin:>7.1f} {t_gen / t_pin:>6.2f}")


if __name__ == "__main__":
    main()
