"""Parallel robots against Pinocchio (C++, header-only, -O3), in one process, the same
inputs: the generated direct dynamics (``ddm_closed``: q_a'' for the actuated torques;
``ddm_parallel``: the platform's x'') and inverse dynamics (``idm_closed``, ``idm_parallel``)
against ``pinocchio::constraintDynamics`` on the same equivalent tree (symgen's table:
the virtual joints carrying the platform, the legs from the base), each leg's cut joint a
massless joint of the model welded to its frame K_i on the platform by a 6D contact
(proximal settings: accuracy 1e-12, mu 1e-6, at most 20 iterations: the Delta's legs are
overconstrained, their welds have redundant rows). Pinocchio's factorization needs a
positive joint-space inertia: the zero-length links of the universal and spherical joints
(and the cut joints) get an armature of 1e-9, which moves its answer by about that much
(the largest difference is printed). Pinocchio's ``rnea`` on the tree (the inverse dynamics
without the loops' projection) is timed too, for scale.

    python bench/parallel_bench.py [robots/delta.yaml robots/hexapod.yaml] [--reps 51]

The states: random platform poses around the reference (the tables' working volume), the
tree's joints and rates from the generated IGM and loop rates (outside the timed loops).
Median ns/call over repetitions of a loop over 512 states; op counts of the generated
functions, and the time ``symgen build`` takes to build every model of the robot, C and
Python, in a fresh process (one worker per core)."""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "tests"))

from helpers.loop_reference import LoopReference, PinocchioClosed  # noqa: E402
from pinocchio_bench import PINOCCHIO_FLAGS, TIMING_CPP, include_dirs  # noqa: E402

from symgen.codegen import build as codegen  # noqa: E402
from symgen.codegen.build import python_functions  # noqa: E402
from symgen.description import table  # noqa: E402
from symgen.multibody.parallel import analyze  # noqa: E402

N = 512
MODELS = ("closed", "closed_dynamics", "parallel", "parallel_dynamics")
FUNCTIONS = ("ddm_closed", "ddm_parallel", "idm_closed", "idm_parallel")

HARNESS = r"""
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>
extern "C" {
#include "%(name)s.h"
}
""" + TIMING_CPP + r"""
typedef pinocchio::RigidConstraintModel RCM;
typedef pinocchio::RigidConstraintData RCD;
static pinocchio::SE3 se3(const double *r, const double *p) {
    Eigen::Matrix3d R;
    R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    return pinocchio::SE3(R, Eigen::Vector3d(p[0], p[1], p[2]));
}
%(data)s
int main() {
    pinocchio::Model model;
    for (int j = 0; j < NJ; ++j) {
        const double *P = PLACE[j];
        int id = JTYPE[j] == 0
            ? model.addJoint(PARENT[j], pinocchio::JointModelRZ(), se3(P, P + 9), "j")
            : model.addJoint(PARENT[j], pinocchio::JointModelPZ(), se3(P, P + 9), "j");
        const double *I = INER[j];
        Eigen::Matrix3d J;
        J << I[4], I[5], I[6], I[5], I[7], I[8], I[6], I[8], I[9];
        model.inertias[id] = pinocchio::Inertia(I[0], Eigen::Vector3d(I[1], I[2], I[3]), J);
        model.armature[id - 1] = ARM[j];
    }
    model.gravity.linear(Eigen::Vector3d(GRAV[0], GRAV[1], GRAV[2]));
    pinocchio::Data data(model);
    std::vector<RCM> contacts;
    std::vector<RCD> cdatas;
    for (int c = 0; c < NC; ++c)
        contacts.push_back(RCM(pinocchio::CONTACT_6D, model, CJ1[c],
                               se3(CP1[c], CP1[c] + 9), CJ2[c], se3(CP2[c], CP2[c] + 9),
                               pinocchio::LOCAL));
    for (auto &c : contacts) cdatas.push_back(RCD(c));
    pinocchio::initConstraintDynamics(model, data, contacts, cdatas);
    pinocchio::ProximalSettings prox(1e-12, 1e-6, 20);
    std::vector<Eigen::VectorXd> qs(N), vs(N), ts(N), as(N);
    for (int i = 0; i < N; ++i) {
        qs[i] = Eigen::Map<const Eigen::VectorXd>(PQ[i], model.nq);
        vs[i] = Eigen::Map<const Eigen::VectorXd>(PV[i], model.nv);
        ts[i] = Eigen::Map<const Eigen::VectorXd>(PT[i], model.nv);
        as[i] = Eigen::Map<const Eigen::VectorXd>(PA[i], model.nv);
    }
    static double out[64];
    double err = 0, size = 0, sink = 0;
    int singular = 0;
    for (int i = 0; i < N; ++i) {
        pinocchio::constraintDynamics(model, data, qs[i], vs[i], ts[i], contacts, cdatas, prox);
        singular += %(p)s_ddm_closed(QA[i], %(xarg)sQDA[i], TAU[i], out);
        for (int k = 0; k < NA; ++k) {
            double d = std::fabs(out[k] - data.ddq[ACT[k]]);
            err = (d > err || d != d) ? d : err;  // a NaN shows
            size = std::max(size, std::fabs(out[k]));
        }
    }
    std::printf("err %%.3g\nsize %%.3g\nsingular %%d\n", err, size, singular);
    std::vector<double> t[6];
    for (int r = 0; r < REPS; ++r) {
        double t0 = now();
        for (int i = 0; i < N; ++i) {
            pinocchio::constraintDynamics(model, data, qs[i], vs[i], ts[i], contacts, cdatas,
                                          prox);
            sink += data.ddq[0];
        }
        double t1 = now();
        for (int i = 0; i < N; ++i) {
            pinocchio::rnea(model, data, qs[i], vs[i], as[i]);
            sink += data.tau[0];
        }
        double t2 = now();
        for (int i = 0; i < N; ++i) {
            %(p)s_ddm_closed(QA[i], %(xarg)sQDA[i], TAU[i], out);
            sink += out[0];
        }
        double t3 = now();
        for (int i = 0; i < N; ++i) {
            %(p)s_ddm_parallel(X[i], XD[i], TAU[i], out);
            sink += out[0];
        }
        double t4 = now();
        for (int i = 0; i < N; ++i) {
            %(p)s_idm_closed(QA[i], %(xarg)sQDA[i], QDDA[i], out);
            sink += out[0];
        }
        double t5 = now();
        for (int i = 0; i < N; ++i) {
            %(p)s_idm_parallel(X[i], XD[i], XDD[i], out);
            sink += out[0];
        }
        double t6 = now();
        double ts_[7] = {t0, t1, t2, t3, t4, t5, t6};
        for (int k = 0; k < 6; ++k) t[k].push_back((ts_[k + 1] - ts_[k]) / N);
    }
    std::printf("times");
    for (int k = 0; k < 6; ++k) std::printf(" %%.1f", median(t[k]));
    std::printf("\nsink %%g\n", sink);
}
"""


def _array(name: str, rows, ctype: str = "double") -> str:
    rows = [np.atleast_1d(np.asarray(r, dtype=float)) for r in rows]
    width = max(len(r) for r in rows)
    body = ",\n".join("  {" + ", ".join(repr(float(v)) for v in r) + "}" for r in rows)
    return f"static const {ctype} {name}[{len(rows)}][{width}] = {{\n{body}}};"


def _ints(name: str, values) -> str:
    return f"static const int {name}[{len(values)}] = {{{', '.join(map(str, values))}}};"


def _place(M) -> list[float]:
    return list(np.asarray(M.rotation).ravel()) + list(np.asarray(M.translation))


def states(robot, built, rng):
    """Platform poses and rates, the tree's joints and rates (generated Python), and the
    actuated ones, for N states."""
    st = analyze(robot)
    ns = python_functions(robot, [b.program for b in built])
    xs = st.sample_poses(N, rng, spread=4.0)
    act = [k for k, f in enumerate(robot.joints) if f.mu == 1]
    pas = [k for k, f in enumerate(robot.joints) if f.mu == 0]
    out = []
    for x in xs:
        q = ns["igm_parallel"](x)
        qa = q[act]
        xd = 0.5 * rng.normal(size=st.m)
        qda = ns["ikm_parallel"](x, qa, xd)
        extra = [x] if st.dgm == "newton" else []
        qdda = rng.normal(size=st.m)
        qdp, _ = ns["loop_rates"](qa, *extra, qda, qdda)
        qd = np.zeros(robot.dof)
        qd[act], qd[pas] = qda, qdp
        out.append(dict(x=x, xd=xd, xdd=rng.normal(size=st.m), qa=qa, qda=qda, qdda=qdda,
                        tau=rng.normal(size=st.m) * (100.0 if st.m == 6 else 5.0), q=q,
                        qd=qd))
    return st, out


def run(path: Path, reps: int):
    robot = table.load(path)
    if not robot.parallel:
        raise SystemExit(f"{path}: not a parallel robot (no parallel key)")
    rng = np.random.default_rng(0)
    built = codegen.build_models(robot, MODELS, jobs=2)
    st, sts = states(robot, built, rng)
    loops = LoopReference.from_table(path)
    pc = PinocchioClosed(loops)
    model = pc.model
    pq, pv, pt, pa = [], [], [], []
    act_v = [pc.v_tree[k] for k in loops.actuated]
    for s in sts:
        q_, v_ = pc.state(s["q"], s["qd"])
        tau = np.zeros(model.nv)
        tau[act_v] = s["tau"]
        pq.append(q_)
        pv.append(v_)
        pt.append(tau)
        pa.append(np.random.default_rng(1).normal(size=model.nv))
    data = [f"static const int N = {N}, REPS = {reps}, NJ = {model.njoints - 1}, "
            f"NC = {len(pc.constraints)}, NA = {st.m};",
            _ints("PARENT", [model.parents[j] for j in range(1, model.njoints)]),
            _ints("JTYPE", [0 if model.joints[j].shortname() == "JointModelRZ" else 1
                            for j in range(1, model.njoints)]),
            _array("PLACE", [_place(model.jointPlacements[j]) for j in range(1, model.njoints)]),
            _array("INER", [[model.inertias[j].mass, *model.inertias[j].lever,
                             *np.asarray(model.inertias[j].inertia)[np.triu_indices(3)]]
                            for j in range(1, model.njoints)]),
            "static const double ARM[] = {" + ", ".join(
                repr(float(model.armature[model.joints[j].idx_v]))
                for j in range(1, model.njoints)) + "};",
            "static const double GRAV[3] = {" + ", ".join(
                repr(float(v)) for v in model.gravity.linear) + "};",
            _ints("CJ1", [c.joint1_id for c in pc.constraints]),
            _ints("CJ2", [c.joint2_id for c in pc.constraints]),
            _array("CP1", [_place(c.joint1_placement) for c in pc.constraints]),
            _array("CP2", [_place(c.joint2_placement) for c in pc.constraints]),
            _ints("ACT", act_v),
            _array("PQ", pq), _array("PV", pv), _array("PT", pt), _array("PA", pa)]
    for key in ("x", "xd", "xdd", "qa", "qda", "qdda", "tau"):
        data.append(_array(key.upper(), [s[key] for s in sts]))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # every model, C and Python, as a user builds them (a fresh process)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "symgen", "build", "-q", str(path), "-o",
                        str(tmp / "all")], check=True, capture_output=True)
        build_seconds = time.perf_counter() - t0
        for name, text in codegen.render(robot, built, ("c",), models=MODELS).items():
            (tmp / name).write_text(text)
        subprocess.run(["gcc", "-std=c99", "-O2", "-c", f"{robot.name}.c", "-o", "gen.o"],
                       cwd=tmp, check=True)
        src = HARNESS % dict(name=robot.name, p=robot.name, data="\n".join(data),
                             xarg="X[i], " if st.dgm == "newton" else "")
        (tmp / "h.cpp").write_text(src)
        inc = [f"-I{d}" for d in include_dirs()]
        subprocess.run(["g++", *PINOCCHIO_FLAGS, "-Wno-deprecated-declarations", *inc,
                        "h.cpp", "gen.o", "-o", "h"], cwd=tmp, check=True)
        res = subprocess.run([str(tmp / "h")], capture_output=True, text=True, check=True)
    out = dict(line.split(maxsplit=1) for line in res.stdout.splitlines())
    if int(out["singular"]):
        raise SystemExit(f"{path}: {out['singular']} singular states")
    times = list(map(float, out["times"].split()))
    ops = {b.program.name: b.ops for b in built if b.program.name in FUNCTIONS}
    return robot, float(out["err"]), float(out["size"]), times, ops, build_seconds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--reps", type=int, default=51)
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / n for n in (
        "delta.yaml", "hexapod.yaml")]
    for path in paths:
        robot, err, size, t, ops, secs = run(path, args.reps)
        t_pin, t_rnea = t[0], t[1]
        print(f"{robot.name}: constraintDynamics {t_pin:.0f} ns, tree rnea {t_rnea:.0f} ns; "
              f"largest |ddm_closed - constraintDynamics| {err:.2g} (|qdd_a| up to "
              f"{size:.3g}); symgen build {secs:.1f} s")
        for name, tt in zip(FUNCTIONS, t[2:]):
            print(f"  {name:<14} {tt:8.0f} ns  {tt / t_pin:5.2f} of constraintDynamics  "
                  f"{ops[name]}")


if __name__ == "__main__":
    main()
