"""Closed structures against Pinocchio (C++, header-only, -O3), in one process, same
inputs: the generated direct dynamics of the closed structure in its actuated joints
(``ddm_closed``) against ``pinocchio::constraintDynamics`` on the equivalent tree with each
cut joint closed by a 3D point contact (proximal settings: accuracy 1e-12, mu 1e-10, at
most 20 iterations: a planar loop's point contact has a redundant row, which mu = 0 turns
into NaN). Also the generated ``idm_closed`` and ``inertia_closed`` for scale.

    python bench/closed_bench.py [robots/palletizer.yaml ...]

Both sides use the same random physically consistent inertial parameters (seed 0), no
friction. The closed configurations (q, qd) Pinocchio gets come from the generated
passive and loop_rates functions, outside the timed loops; the harness prints the largest
difference between the two accelerations before the timings. Median ns/call over
repetitions of a loop over 1024 random states."""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from pinocchio_bench import TIMING_CPP, include_dirs, inertia_cpp, numeric_without_friction  # noqa: E402

from symgen.codegen import build as codegen  # noqa: E402
from symgen.description import table  # noqa: E402
from symgen.numerics.numeric_robot import kk  # noqa: E402

HARNESS = r"""
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>
extern "C" {
#include "%(name)s.h"
}
""" + TIMING_CPP + r"""
typedef pinocchio::RigidConstraintModel RCM;
typedef pinocchio::RigidConstraintData RCD;
int main() {
    pinocchio::Model model;
    std::vector<int> vidx;  // Pinocchio's velocity index of each table joint
%(model)s
    pinocchio::Data data(model);
    std::vector<RCM> contacts;
    std::vector<RCD> cdatas;
%(contacts)s
    for (auto &c : contacts) cdatas.push_back(RCD(c));
    pinocchio::initConstraintDynamics(model, data, contacts, cdatas);
    pinocchio::ProximalSettings prox(1e-12, 1e-10, 20);
    const int N = 1024, REPS = %(reps)d, NA = %(na)d, NP = %(np)d, NJ = %(nj)d;
    const int act[NA] = {%(act)s}, pas[NP] = {%(pas)s};
    const double lo[NA] = {%(lo)s}, hi[NA] = {%(hi)s};
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<double>> qa(N, std::vector<double>(NA)), qda = qa, tau = qa;
    std::vector<Eigen::VectorXd> qs(N, Eigen::VectorXd::Zero(model.nq)),
        vs(N, Eigen::VectorXd::Zero(model.nv)), ts = vs;
    double zero[NA] = {0}, qp[NP], qdp[NP], qddp[NP];
    for (int i = 0; i < N; ++i) {
        for (int k = 0; k < NA; ++k) {
            qa[i][k] = lo[k] + (hi[k] - lo[k]) * (0.02 + 0.96 * u(gen));
            qda[i][k] = 2 * u(gen) - 1;
            tau[i][k] = 2 * u(gen) - 1;
        }
        %(p)s_passive(qa[i].data(), qp);
        %(p)s_loop_rates(qa[i].data(), qda[i].data(), zero, qdp, qddp);
        for (int k = 0; k < NA; ++k) {
            qs[i][vidx[act[k]]] = qa[i][k];
            vs[i][vidx[act[k]]] = qda[i][k];
            ts[i][vidx[act[k]]] = tau[i][k];
        }
        for (int k = 0; k < NP; ++k) {
            qs[i][vidx[pas[k]]] = qp[k];
            vs[i][vidx[pas[k]]] = qdp[k];
        }
    }
    (void)NJ;
    static double out[%(nout)d];
    double err = 0, sink = 0, size = 0;
    int singular = 0;
    for (int i = 0; i < N; ++i) {
        pinocchio::constraintDynamics(model, data, qs[i], vs[i], ts[i], contacts, cdatas, prox);
        singular += %(p)s_ddm_closed(qa[i].data(), qda[i].data(), tau[i].data(), out);
        for (int k = 0; k < NA; ++k) {
            double d = std::fabs(out[k] - data.ddq[vidx[act[k]]]);
            err = (d > err || d != d) ? d : err;  // a NaN shows
            size = std::max(size, std::fabs(out[k]));
        }
    }
    std::printf("err %%.3g\nsize %%.3g\nsingular %%d\n", err, size, singular);
    {
        std::vector<double> tp, tg, ti, tm;
        for (int r = 0; r < REPS; ++r) {
            double t0 = now();
            for (int i = 0; i < N; ++i) {
                pinocchio::constraintDynamics(model, data, qs[i], vs[i], ts[i], contacts,
                                              cdatas, prox);
                sink += data.ddq[0];
            }
            double t1 = now();
            for (int i = 0; i < N; ++i) {
                %(p)s_ddm_closed(qa[i].data(), qda[i].data(), tau[i].data(), out);
                sink += out[0];
            }
            double t2 = now();
            for (int i = 0; i < N; ++i) {
                %(p)s_idm_closed(qa[i].data(), qda[i].data(), tau[i].data(), out);
                sink += out[0];
            }
            double t3 = now();
            for (int i = 0; i < N; ++i) {
                %(p)s_inertia_closed(qa[i].data(), out);
                sink += out[0];
            }
            double t4 = now();
            tp.push_back((t1 - t0) / N);
            tg.push_back((t2 - t1) / N);
            ti.push_back((t3 - t2) / N);
            tm.push_back((t4 - t3) / N);
        }
        std::printf("times %%.1f %%.1f %%.1f %%.1f\n", median(tp), median(tg), median(ti),
                    median(tm));
    }
    std::printf("sink %%g\n", sink);
}
"""


def _se3(M) -> str:
    rot = ", ".join(repr(float(x)) for x in M[:3, :3].ravel())
    pos = ", ".join(repr(float(x)) for x in M[:3, 3])
    return (f"[](){{ Eigen::Matrix3d R; R << {rot}; "
            f"return pinocchio::SE3(R, Eigen::Vector3d({pos})); }}()")


def _numbers(f, values) -> list[float]:
    return [float(sp.sympify(getattr(f, k)).subs(values).subs({f.q: 0} if f.q else {}))
            for k in ("gamma", "b", "alpha", "d", "theta", "r")]


def model_code(robot) -> tuple[str, str]:
    """The tree, joints added depth first (Pinocchio's tree algorithms need contiguous
    subtrees), inertias and gravity; and the point contact of each cut joint."""
    values = dict(robot.constant_symbols)
    joint_of, in_joint = {0: 0}, {0: np.eye(4)}
    children: dict[int, list] = {}
    for f in robot.frames:
        children.setdefault(f.ant, []).append(f)
    order, stack = [], list(reversed(children.get(0, [])))
    while stack:
        f = stack.pop()
        order.append(f)
        stack.extend(reversed(children.get(f.j, [])))
    lines = [f"    vidx.assign({robot.dof}, 0);"]
    index = {f.j: k for k, f in enumerate(robot.joints)}
    pid = 0
    for f in order:
        M = in_joint[f.ant] @ kk(*_numbers(f, values))
        if not f.is_joint:
            joint_of[f.j], in_joint[f.j] = joint_of[f.ant], M
            if float(f.inertia["M"]) or any(float(f.inertia[k]) for k in ("XX", "YY", "ZZ")):
                # a fixed frame's body (the five-bar's pin C) rides on its joint
                lines.append(f"    {{ pinocchio::Inertia body; "
                             f"{inertia_cpp('body', f.inertia)} "
                             f"model.appendBodyToJoint({joint_of[f.ant]}, body, {_se3(M)}); }}")
            continue
        pid += 1
        joint = "JointModelRZ" if f.sigma == 0 else "JointModelPZ"
        lines.append(
            f"    {{ int id = model.addJoint({joint_of[f.ant]}, pinocchio::{joint}(), "
            f"{_se3(M)}, \"j{f.j}\");\n"
            f"      {inertia_cpp('model.inertias[id]', f.inertia)} "
            f"model.armature[id - 1] = {float(f.inertia['IA'])!r};\n"
            f"      vidx[{index[f.j]}] = model.joints[id].idx_v(); }}")
        joint_of[f.j], in_joint[f.j] = pid, np.eye(4)
    g = ", ".join(repr(float(x)) for x in robot.gravity)
    lines.append(f"    model.gravity.linear(Eigen::Vector3d({g}));")
    contacts = []
    for cut in robot.cuts:
        f = cut.frame
        Ma = in_joint[f.ant] @ kk(*_numbers(f, values))
        contacts.append(
            f"    contacts.push_back(RCM(pinocchio::CONTACT_3D, model, {joint_of[f.ant]}, "
            f"{_se3(Ma)}, {joint_of[cut.closes]}, {_se3(in_joint[cut.closes])}, "
            "pinocchio::LOCAL_WORLD_ALIGNED));")
    return "\n".join(lines), "\n".join(contacts)


def run(path: Path, reps: int):
    robot = table.load(path)
    if not robot.closed:
        raise SystemExit(f"{path}: not a closed structure")
    robot = numeric_without_friction(robot)
    robot = dataclasses.replace(robot, gravity=tuple(
        sp.Float(-9.81) if not sp.sympify(x).is_number else x for x in robot.gravity))
    built = codegen.build_models(robot, ("closed", "closed_dynamics"), jobs=2)
    act = [k for k, f in enumerate(robot.joints) if f.mu == 1]
    pas = [k for k, f in enumerate(robot.joints) if f.mu == 0]
    lims = [f.limits or (-np.pi, np.pi) for f in robot.actuated]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name, text in codegen.render(robot, built, ("c",),
                                         models=("closed", "closed_dynamics")).items():
            (tmp / name).write_text(text)
        subprocess.run(["gcc", "-std=c99", "-O2", "-c", f"{robot.name}.c", "-o", "gen.o"],
                       cwd=tmp, check=True)
        model, contacts = model_code(robot)
        src = HARNESS % dict(
            name=robot.name, p=robot.name, model=model, contacts=contacts, reps=reps,
            na=len(act), np=len(pas), nj=robot.dof, act=", ".join(map(str, act)),
            pas=", ".join(map(str, pas)), lo=", ".join(repr(lo) for lo, _ in lims),
            hi=", ".join(repr(hi) for _, hi in lims), nout=robot.dof ** 2 + 16)
        (tmp / "h.cpp").write_text(src)
        inc = [f"-I{d}" for d in include_dirs()]
        subprocess.run(["g++", "-O3", "-std=c++17", "-DNDEBUG", "-Wno-deprecated-declarations",
                        "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
                        "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
                        *inc, "h.cpp", "gen.o", "-o", "h"], cwd=tmp, check=True)
        res = subprocess.run([str(tmp / "h")], capture_output=True, text=True, check=True)
    out = dict(line.split(maxsplit=1) for line in res.stdout.splitlines())
    t_pin, t_ddm, t_idm, t_inertia = map(float, out["times"].split())
    if int(out["singular"]):
        raise SystemExit(f"{path}: {out['singular']} singular states")
    print(f"{robot.name}: largest |qdd_a| {float(out['size']):.3g}")
    return robot, float(out["err"]), t_pin, t_ddm, t_idm, t_inertia, built


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--reps", type=int, default=51)
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / n for n in (
        "fourbar.yaml", "fivebar.yaml", "palletizer.yaml")]
    print(f"{'robot':<12} {'ddm_closed':>10} {'constraintDynamics':>19} {'ratio':>6} "
          f"{'|diff|':>8} {'idm_closed':>10} {'inertia_closed':>14}   ddm_closed ops")
    for path in paths:
        robot, err, t_pin, t_ddm, t_idm, t_in, built = run(path, args.reps)
        ops = next(b.ops for b in built if b.program.name == "ddm_closed")
        print(f"{robot.name:<12} {t_ddm:>10.1f} {t_pin:>19.1f} {t_ddm / t_pin:>6.2f} "
              f"{err:>8.1e} {t_idm:>10.1f} {t_in:>14.1f}   {ops}")


if __name__ == "__main__":
    main()
