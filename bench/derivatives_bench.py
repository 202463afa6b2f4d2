"""Derivatives of the dynamics (issue 31): Pinocchio's analytical derivatives (Carpentier &
Mansard, RSS 2018; header-only, g++ -O3), CasADi-generated C of the Jacobian of a textbook
RNEA, forward-mode dual numbers over symgen's C++ header, and symgen's own derivative
models when it has them, in one executable on the same inputs, checked equal before timing.

    python bench/derivatives_bench.py [robots/rx90.yaml ...] [--reps 21] [--symgen DIR]

Robots (default: the RX-90 with random consistent parameters, the Panda, Solo 12 with a
free flyer): the table with numbers everywhere (``builds.numeric_robot``: random consistent
inertia of seed 0 where symbolic, no friction on either side since Pinocchio has none;
rotor inertia IA as Pinocchio's armature). The Pinocchio model is written from the table
as in ``pinocchio_bench`` / ``floating_bench`` (joint j = frame j placed by its
Khalil-Kleinfinger parameters at q = 0), and its results for the first state are checked
in Python against ``tests/helpers/derivatives_reference`` (the tests' independent model).

Families timed (median ns/call over ``--reps`` passes over 1024 random states in loops of
32 states, every implementation of a family alternated loop by loop; the least median of
``--runs`` runs of the executable. On the loaded shared machine, loops over all 1024 states
(3-10 ms for the derivatives) were mostly cut by other processes' time slices: Pinocchio's
derivatives and the scalar duals then read 10 µs instead of 3 µs):

- ``idm``: Pinocchio rnea (baseline) and computeRNEADerivatives (∂τ/∂q, ∂τ/∂q̇; for the
  free flyer in its tangent space at fixed v̇), symgen's idm (baseline), CasADi's C of
  jacobian(rnea, q) and jacobian(rnea, q̇) (``casadi_bench``'s RNEA; fixed bases), the
  generated C++ ``idm`` / ``idm_floating`` on a dual number (one direction a pass: 2n
  passes, 2n + 9 with a free flyer) and on a vector dual (every direction in one pass).
- ``ddm``: Pinocchio aba and computeABADerivatives (q̈, ∂q̈/∂q, ∂q̈/∂q̇, A⁻¹), symgen's
  ddm, the generated ``ddm`` / ``ddm_floating`` on a vector dual (3n directions: A⁻¹
  comes as ∂q̈/∂τ).
- ``gravity`` (fixed bases): computeGeneralizedGravity and its derivatives, symgen's
  gravity, CasADi's jacobian, a vector dual over ``gravity``.

symgen's derivative models are timed (and checked) when the C header declares them
(``SYMGEN_FIXED`` / ``SYMGEN_FLOATING`` below give the signatures the harness calls; a
declared function whose number of arguments differs is reported and left out): by default
the script builds the models of this numeric robot with every derivative model symgen's
registry has; ``--symgen DIR`` takes ``DIR/<name>.c`` and ``DIR/<name>.h`` instead (generated
from the same numeric table: ``bench_robot`` below). Outputs are row-major; a free flyer's
derivatives are in Pinocchio's convention (tests/helpers/derivatives_reference.py): rows
[F0; τ] (IDM) or v̇ = [a0 - ω0 × v0; ω̇0; q̈] (DDM), columns δ = [δp; δθ; δqj] (∂/∂q) and
[v0; ω0; q̇] (∂/∂v). The generated C (symgen's and CasADi's) is compiled with gcc -O2
(``--cflags`` to change it, e.g. ``--cflags=-Os``), the C++ of the dual numbers and the
harness with g++ -O3. The C++ harness is written into bench/out/derivatives/."""

from __future__ import annotations

import argparse
import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from builds import numeric_robot  # noqa: E402
from pinocchio_bench import PINOCCHIO_FLAGS, TIMING_CPP, include_dirs, inertias_code  # noqa: E402
from pinocchio_bench import joints_code as fixed_joints_code  # noqa: E402

import symgen  # noqa: E402

OUT = ROOT / "bench" / "out" / "derivatives"
NSTATES = 1024
NCHECK = 16

# symgen's derivative models the harness calls when the header declares them:
# function -> (family, number of arguments, call, [(output, Pinocchio reference buffer)])
SYMGEN_FIXED = {
    "idm_derivatives": ("idm", 5, "{p}_idm_derivatives(Q[i], QD[i], QDD[i], o0, o1)",
                        [("o0", "r_dq"), ("o1", "r_dv")]),
    "ddm_derivatives": ("ddm", 7, "{p}_ddm_derivatives(Q[i], QD[i], TAU[i], o0, o1, o2, o3)",
                        [("o0", "r_qdd"), ("o1", "r_adq"), ("o2", "r_adv"), ("o3", "r_minv")]),
    "gravity_derivatives": ("gravity", 2, "{p}_gravity_derivatives(Q[i], o0)",
                            [("o0", "r_dg")]),
}
SYMGEN_FLOATING = {
    "idm_floating_derivatives": (
        "idm", 8, "{p}_idm_floating_derivatives(Q[i], QD[i], QDD[i], V0[i], DV0[i], R0[i], "
        "o0, o1)", [("o0", "r_dq"), ("o1", "r_dv")]),
    "ddm_floating_derivatives": (
        "ddm", 10, "{p}_ddm_floating_derivatives(Q[i], QD[i], V0[i], R0[i], TAU[i], F0[i], "
        "o0, o1, o2, o3)", [("o0", "r_qdd"), ("o1", "r_adq"), ("o2", "r_adv"),
                            ("o3", "r_minv")]),
}
# the derivative models asked of symgen's registry (unknown names are ignored by build)
DERIVATIVE_MODELS = ("derivatives", "idm_derivatives", "ddm_derivatives",
                     "gravity_derivatives", "floating_derivatives")

DUAL = r"""
// Forward-mode automatic differentiation: a value and W directional derivatives.
#include <cmath>
namespace ad {
template <int W> struct VD {
    double v, d[W];
    VD() : v(0.0) { for (int k = 0; k < W; ++k) d[k] = 0.0; }
    VD(double x) : v(x) { for (int k = 0; k < W; ++k) d[k] = 0.0; }
    friend VD operator+(const VD& a, const VD& b) {
        VD r(a.v + b.v); for (int k = 0; k < W; ++k) r.d[k] = a.d[k] + b.d[k]; return r; }
    friend VD operator-(const VD& a, const VD& b) {
        VD r(a.v - b.v); for (int k = 0; k < W; ++k) r.d[k] = a.d[k] - b.d[k]; return r; }
    friend VD operator*(const VD& a, const VD& b) {
        VD r(a.v * b.v);
        for (int k = 0; k < W; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
        return r; }
    friend VD operator/(const VD& a, const VD& b) {
        double inv = 1.0 / b.v, q = a.v * inv; VD r(q);
        for (int k = 0; k < W; ++k) r.d[k] = (a.d[k] - q * b.d[k]) * inv;
        return r; }
    friend VD operator+(const VD& a, double b) { VD r(a); r.v += b; return r; }
    friend VD operator+(double b, const VD& a) { VD r(a); r.v += b; return r; }
    friend VD operator-(const VD& a, double b) { VD r(a); r.v -= b; return r; }
    friend VD operator-(double b, const VD& a) {
        VD r(b - a.v); for (int k = 0; k < W; ++k) r.d[k] = -a.d[k]; return r; }
    friend VD operator*(const VD& a, double b) {
        VD r(a.v * b); for (int k = 0; k < W; ++k) r.d[k] = a.d[k] * b; return r; }
    friend VD operator*(double b, const VD& a) { return a * b; }
    friend VD operator/(const VD& a, double b) { return a * (1.0 / b); }
    friend VD operator-(const VD& a) {
        VD r(-a.v); for (int k = 0; k < W; ++k) r.d[k] = -a.d[k]; return r; }
    friend bool operator>(const VD& a, const VD& b) { return a.v > b.v; }
    friend bool operator<(const VD& a, const VD& b) { return a.v < b.v; }
    friend bool operator>(const VD& a, double b) { return a.v > b; }
    friend bool operator<(const VD& a, double b) { return a.v < b; }
    friend VD sin(const VD& a) { return chain(a, std::sin(a.v), std::cos(a.v)); }
    friend VD cos(const VD& a) { return chain(a, std::cos(a.v), -std::sin(a.v)); }
    friend VD sqrt(const VD& a) { double s = std::sqrt(a.v); return chain(a, s, 0.5 / s); }
    friend VD abs(const VD& a) { return a.v < 0 ? -a : a; }
    friend VD atan2(const VD& y, const VD& x) {
        double r = 1.0 / (x.v * x.v + y.v * y.v); VD o(std::atan2(y.v, x.v));
        for (int k = 0; k < W; ++k) o.d[k] = (x.v * y.d[k] - y.v * x.d[k]) * r;
        return o; }
    static VD chain(const VD& a, double f, double df) {
        VD r(f); for (int k = 0; k < W; ++k) r.d[k] = df * a.d[k]; return r; }
};
}  // namespace ad
"""

# the dual-number wrappers (extern "C"), fixed base: directions q (n), q̇ (n) [, τ (n)]
DUAL_FIXED = r"""
template <int W> static void idm_dirs(int first, const double* q, const double* qd,
                                      const double* qdd, double* dq, double* dv) {
    typedef ad::VD<W> S;
    S Q[N], QD[N], QDD[N], T[N];
    for (int k = 0; k < N; ++k) {
        Q[k] = S(q[k]); QD[k] = S(qd[k]); QDD[k] = S(qdd[k]);
        if (k >= first && k < first + W) Q[k].d[k - first] = 1.0;
        if (N + k >= first && N + k < first + W) QD[k].d[N + k - first] = 1.0;
    }
    NAME::idm<S>(Q, QD, QDD, T);
    for (int r = 0; r < N; ++r) for (int j = 0; j < W; ++j) {
        int c = first + j;
        if (c < N) dq[r * N + c] = T[r].d[j]; else dv[r * N + c - N] = T[r].d[j];
    }
}
extern "C" void dual_idm_derivatives(const double* q, const double* qd, const double* qdd,
                                     double* dq, double* dv) {
    for (int c = 0; c < 2 * N; ++c) idm_dirs<1>(c, q, qd, qdd, dq, dv);
}
extern "C" void vdual_idm_derivatives(const double* q, const double* qd, const double* qdd,
                                      double* dq, double* dv) {
    idm_dirs<2 * N>(0, q, qd, qdd, dq, dv);
}
extern "C" void vdual_ddm_derivatives(const double* q, const double* qd, const double* tau,
                                      double* qdd, double* dq, double* dv, double* minv) {
    typedef ad::VD<3 * N> S;
    S Q[N], QD[N], TAU[N], A[N];
    for (int k = 0; k < N; ++k) {
        Q[k] = S(q[k]); QD[k] = S(qd[k]); TAU[k] = S(tau[k]);
        Q[k].d[k] = 1.0; QD[k].d[N + k] = 1.0; TAU[k].d[2 * N + k] = 1.0;
    }
    NAME::ddm<S>(Q, QD, TAU, A);
    for (int r = 0; r < N; ++r) {
        qdd[r] = A[r].v;
        for (int c = 0; c < N; ++c) {
            dq[r * N + c] = A[r].d[c]; dv[r * N + c] = A[r].d[N + c];
            minv[r * N + c] = A[r].d[2 * N + c];
        }
    }
}
extern "C" void vdual_gravity_derivatives(const double* q, double* dg) {
    typedef ad::VD<N> S;
    S Q[N], G[N];
    for (int k = 0; k < N; ++k) { Q[k] = S(q[k]); Q[k].d[k] = 1.0; }
    NAME::gravity<S>(Q, G);
    for (int r = 0; r < N; ++r) for (int c = 0; c < N; ++c) dg[r * N + c] = G[r].d[c];
}
"""

# free flyer, in Pinocchio's convention: directions θ (3, R0 -> R0 exp([θ]x)), qj (n),
# v0, ω0 (6), q̇ (n) [, F0 (6), τ (n)]; the IDM at fixed a_s = a0 - ω0 x v0
DUAL_FLOATING = r"""
static const int NV = N + 6, WI = 2 * N + 9, WD = 3 * N + 15;
template <class S> static void seed(int first, int W, const double* q, const double* qd,
                                    const double* V0, const double* R0, S* Q, S* QD, S* V,
                                    S* R) {
    for (int k = 0; k < N; ++k) {
        Q[k] = S(q[k]); QD[k] = S(qd[k]);
        int c = 3 + k; if (c >= first && c < first + W) Q[k].d[c - first] = 1.0;
        c = N + 9 + k; if (c >= first && c < first + W) QD[k].d[c - first] = 1.0;
    }
    for (int k = 0; k < 6; ++k) {
        V[k] = S(V0[k]);
        int c = N + 3 + k; if (c >= first && c < first + W) V[k].d[c - first] = 1.0;
    }
    for (int k = 0; k < 9; ++k) R[k] = S(R0[k]);
    for (int e = 0; e < 3; ++e) {  // d(R0 exp([θ]x))/dθ_e = R0 [e_e]x
        if (e < first || e >= first + W) continue;
        double K[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        if (e == 0) { K[5] = -1; K[7] = 1; }
        if (e == 1) { K[2] = 1; K[6] = -1; }
        if (e == 2) { K[1] = -1; K[3] = 1; }
        for (int a = 0; a < 3; ++a) for (int b = 0; b < 3; ++b) {
            double s = 0; for (int c = 0; c < 3; ++c) s += R0[3 * a + c] * K[3 * c + b];
            R[3 * a + b].d[e - first] = s; }
    }
}
static void put(int c, double x, double* dq, double* dv, int r) {
    // global direction c -> column of dF/d(delta q) (delta p columns stay 0) or dF/dv
    if (c < 3) dq[r * NV + 3 + c] = x;
    else if (c < 3 + N) dq[r * NV + 6 + c - 3] = x;
    else if (c < N + 9) dv[r * NV + c - 3 - N] = x;
    else dv[r * NV + 6 + c - N - 9] = x;
}
template <int W> static void idm_dirs(int first, const double* q, const double* qd,
                                      const double* qdd, const double* V0, const double* dV0,
                                      const double* R0, double* dq, double* dv) {
    typedef ad::VD<W> S;
    S Q[N], QD[N], QDD[N], V[6], DV[6], R[9], F[6], T[N];
    seed<S>(first, W, q, qd, V0, R0, Q, QD, V, R);
    for (int k = 0; k < N; ++k) QDD[k] = S(qdd[k]);
    // a0 = a_s + w0 x v0 with a_s = dV0 - w0 x v0 at the point, held fixed
    double as[3] = {dV0[0] - (V0[4] * V0[2] - V0[5] * V0[1]),
                    dV0[1] - (V0[5] * V0[0] - V0[3] * V0[2]),
                    dV0[2] - (V0[3] * V0[1] - V0[4] * V0[0])};
    DV[0] = as[0] + (V[4] * V[2] - V[5] * V[1]);
    DV[1] = as[1] + (V[5] * V[0] - V[3] * V[2]);
    DV[2] = as[2] + (V[3] * V[1] - V[4] * V[0]);
    for (int k = 3; k < 6; ++k) DV[k] = S(dV0[k]);
    NAME::idm_floating<S>(Q, QD, QDD, V, DV, R, F, T);
    for (int j = 0; j < W; ++j) {
        for (int r = 0; r < 6; ++r) put(first + j, F[r].d[j], dq, dv, r);
        for (int r = 0; r < N; ++r) put(first + j, T[r].d[j], dq, dv, 6 + r);
    }
}
extern "C" void dual_idm_floating_derivatives(const double* q, const double* qd,
        const double* qdd, const double* V0, const double* dV0, const double* R0, double* dq,
        double* dv) {
    for (int k = 0; k < NV * NV; ++k) dq[k] = 0.0;
    for (int c = 0; c < WI; ++c) idm_dirs<1>(c, q, qd, qdd, V0, dV0, R0, dq, dv);
}
extern "C" void vdual_idm_floating_derivatives(const double* q, const double* qd,
        const double* qdd, const double* V0, const double* dV0, const double* R0, double* dq,
        double* dv) {
    for (int k = 0; k < NV * NV; ++k) dq[k] = 0.0;
    idm_dirs<WI>(0, q, qd, qdd, V0, dV0, R0, dq, dv);
}
extern "C" void vdual_ddm_floating_derivatives(const double* q, const double* qd,
        const double* V0, const double* R0, const double* tau, const double* F0, double* vdot,
        double* dq, double* dv, double* minv) {
    typedef ad::VD<WD> S;
    S Q[N], QD[N], V[6], R[9], TAU[N], FE[6], DV[6], A[N];
    seed<S>(0, WD, q, qd, V0, R0, Q, QD, V, R);
    for (int k = 0; k < 6; ++k) { FE[k] = S(F0[k]); FE[k].d[WI + k] = 1.0; }
    for (int k = 0; k < N; ++k) { TAU[k] = S(tau[k]); TAU[k].d[WI + 6 + k] = 1.0; }
    NAME::ddm_floating<S>(Q, QD, V, R, TAU, FE, DV, A);
    S out[NV];  // vdot = [a0 - w0 x v0; dw0; qdd]
    out[0] = DV[0] - (V[4] * V[2] - V[5] * V[1]);
    out[1] = DV[1] - (V[5] * V[0] - V[3] * V[2]);
    out[2] = DV[2] - (V[3] * V[1] - V[4] * V[0]);
    for (int k = 3; k < 6; ++k) out[k] = DV[k];
    for (int k = 0; k < N; ++k) out[6 + k] = A[k];
    for (int k = 0; k < NV * NV; ++k) dq[k] = 0.0;
    for (int r = 0; r < NV; ++r) {
        vdot[r] = out[r].v;
        for (int j = 0; j < WI; ++j) put(j, out[r].d[j], dq, dv, r);
        for (int c = 0; c < NV; ++c) minv[r * NV + c] = out[r].d[WI + c];
    }
}
"""

# Pinocchio's side, a translation unit of its own that does not read symgen's header: its
# object (minutes to compile at -O3) is reused while symgen's code changes. It draws the
# inputs of both sides, fills the reference outputs and holds the timed Pinocchio calls.
PIN = r"""
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <cstdio>
#include <random>
#include <vector>
#include "sizes.h"
double Q[NS][N], QD[NS][N], QDD[NS][N], TAU[NS][N], V0[NS][6], DV0[NS][6], R0[NS][9],
    F0[NS][6];
static pinocchio::Model model;
static pinocchio::Data* pdata;
static std::vector<Eigen::VectorXd> qs, vs, as, us;
static Eigen::MatrixXd G;
extern "C" void pin_init(void) {
%(model)s
    pdata = new pinocchio::Data(model);
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    qs.assign(NS, Eigen::VectorXd(model.nq));
    vs.assign(NS, Eigen::VectorXd(NV));
    as = vs;
    us = vs;
    G = Eigen::MatrixXd::Zero(NV, NV);
    for (int i = 0; i < NS; ++i) {
%(inputs)s
    }
}
// the reference outputs for state i, row-major, M and Minv symmetric from their upper
// triangle; the first state is printed (the Python side checks it against the tests'
// independent reference)
extern "C" void pin_reference(int i, double* r_dq, double* r_dv, double* r_qdd, double* r_adq,
                              double* r_adv, double* r_minv, double* r_dg) {
    pinocchio::Data& data = *pdata;
    pinocchio::computeRNEADerivatives(model, data, qs[i], vs[i], as[i]);
    for (int a = 0; a < NV; ++a) for (int b = 0; b < NV; ++b) {
        r_dq[NV * a + b] = data.dtau_dq(a, b); r_dv[NV * a + b] = data.dtau_dv(a, b); }
    pinocchio::computeABADerivatives(model, data, qs[i], vs[i], us[i]);
    for (int a = 0; a < NV; ++a) {
        r_qdd[a] = data.ddq[a];
        for (int b = 0; b < NV; ++b) {
            r_adq[NV * a + b] = data.ddq_dq(a, b); r_adv[NV * a + b] = data.ddq_dv(a, b);
            r_minv[NV * a + b] = a <= b ? data.Minv(a, b) : data.Minv(b, a); } }
    pinocchio::computeGeneralizedGravityDerivatives(model, data, qs[i], G);
    for (int a = 0; a < NV; ++a) for (int b = 0; b < NV; ++b) r_dg[NV * a + b] = G(a, b);
    if (i == 0) {
        std::printf("state");
        for (int k = 0; k < model.nq; ++k) std::printf(" %%.17g", qs[0][k]);
        for (int k = 0; k < NV; ++k) std::printf(" %%.17g", vs[0][k]);
        for (int k = 0; k < NV; ++k) std::printf(" %%.17g", as[0][k]);
        for (int k = 0; k < NV; ++k) std::printf(" %%.17g", us[0][k]);
        std::printf("\n");
        const double* refs[6] = {r_dq, r_dv, r_adq, r_adv, r_minv, r_dg};
        const char* names[6] = {"dtau_dq", "dtau_dv", "ddq_dq", "ddq_dv", "Minv", "dg_dq"};
        for (int m = 0; m < 6; ++m) {
            std::printf("ref %%s", names[m]);
            for (int k = 0; k < NV * NV; ++k) std::printf(" %%.17g", refs[m][k]);
            std::printf("\n"); }
    }
}
// the timed calls: each returns a value of its output for the sink
extern "C" double pin_rnea(int i) {
    pinocchio::rnea(model, *pdata, qs[i], vs[i], as[i]); return pdata->tau[0]; }
extern "C" double pin_rnea_derivatives(int i) {
    pinocchio::computeRNEADerivatives(model, *pdata, qs[i], vs[i], as[i]);
    return pdata->dtau_dq(1, 0); }
extern "C" double pin_aba(int i) {
    pinocchio::aba(model, *pdata, qs[i], vs[i], us[i]); return pdata->ddq[0]; }
extern "C" double pin_aba_derivatives(int i) {
    pinocchio::computeABADerivatives(model, *pdata, qs[i], vs[i], us[i]);
    return pdata->ddq_dq(1, 0); }
extern "C" double pin_gravity(int i) {
    pinocchio::computeGeneralizedGravity(model, *pdata, qs[i]); return pdata->g[0]; }
extern "C" double pin_gravity_derivatives(int i) {
    pinocchio::computeGeneralizedGravityDerivatives(model, *pdata, qs[i], G);
    return G(1, 0); }
"""

SIZES = r"""
#pragma once
enum { N = %(n)d, NV = %(nv)d, NS = %(nstates)d, NCHECK = %(ncheck)d, BLK = 32 };
#ifdef __cplusplus
extern "C" {
#endif
extern double Q[NS][N], QD[NS][N], QDD[NS][N], TAU[NS][N], V0[NS][6], DV0[NS][6], R0[NS][9],
    F0[NS][6];
void pin_init(void);
void pin_reference(int, double*, double*, double*, double*, double*, double*, double*);
double pin_rnea(int), pin_rnea_derivatives(int), pin_aba(int), pin_aba_derivatives(int),
    pin_gravity(int), pin_gravity_derivatives(int);
#ifdef __cplusplus
}
#endif
"""

# the harness: symgen's C, CasADi's C and the dual numbers against Pinocchio's references,
# then the timed loops (every implementation of a family alternated loop by loop)
HARNESS = r"""
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include "sizes.h"
extern "C" {
#include "%(name)s.h"
%(casadi_include)s
%(dual_decls)s
}
""" + TIMING_CPP + r"""
// timed loops of BLK states (a few hundred µs): a loop that a time slice of another
// process interrupts is an outlier of the median, not the norm, on a loaded machine
static double o0[NV * NV], o1[NV * NV], o2[NV * NV], o3[NV * NV];
static double r_dq[NV * NV], r_dv[NV * NV], r_qdd[NV], r_adq[NV * NV], r_adv[NV * NV],
    r_minv[NV * NV], r_dg[NV * NV];
static void worst(double* err, const double* x, const double* ref, int size) {
    double scale = 1.0;
    for (int k = 0; k < size; ++k) scale = std::max(scale, std::fabs(ref[k]));
    for (int k = 0; k < size; ++k) *err = std::max(*err, std::fabs(x[k] - ref[k]) / scale);
}
int main(int argc, char** argv) {
    const int REPS = argc > 1 ? std::atoi(argv[1]) : 21;
    pin_init();
    double sink = 0;
%(casadi_work)s
    for (int i = 0; i < NCHECK; ++i) {
        pin_reference(i, r_dq, r_dv, r_qdd, r_adq, r_adv, r_minv, r_dg);
%(checks)s
    }
%(errors)s
%(blocks)s
    std::printf("sink %%g\n", sink);
    return 0;
}
"""

FIXED_INPUTS = r"""
        for (int k = 0; k < N; ++k) {
            Q[i][k] = qs[i][k] = 3 * u(gen); QD[i][k] = vs[i][k] = 3 * u(gen);
            QDD[i][k] = as[i][k] = 3 * u(gen); TAU[i][k] = us[i][k] = 3 * u(gen); }"""

FLOATING_INPUTS = r"""
        Eigen::Quaterniond quat(u(gen), u(gen), u(gen), u(gen));
        quat.normalize();
        qs[i].head<3>() << u(gen), u(gen), u(gen);
        qs[i].segment<4>(3) = quat.coeffs();
        Eigen::Matrix3d R = quat.toRotationMatrix();
        for (int k = 0; k < 9; ++k) R0[i][k] = R(k / 3, k % 3);
        for (int k = 0; k < 6; ++k) {
            V0[i][k] = vs[i][k] = u(gen); as[i][k] = u(gen); F0[i][k] = us[i][k] = u(gen); }
        // symgen's dV0: the classical acceleration a0 = a_s + w0 x v0
        Eigen::Vector3d v0 = vs[i].head<3>(), w0 = vs[i].segment<3>(3);
        Eigen::Vector3d a0 = as[i].head<3>() + w0.cross(v0);
        for (int k = 0; k < 3; ++k) { DV0[i][k] = a0[k]; DV0[i][3 + k] = as[i][3 + k]; }
        for (int k = 0; k < N; ++k) {
            Q[i][k] = qs[i][7 + k] = u(gen); QD[i][k] = vs[i][6 + k] = u(gen);
            QDD[i][k] = as[i][6 + k] = u(gen); TAU[i][k] = us[i][6 + k] = u(gen); }"""


@dataclasses.dataclass
class Impl:
    family: str
    label: str
    call: str  # one state, index i
    sink: str  # a value of its output, summed so the call is not optimized away
    outputs: list  # [(buffer, reference buffer, size)]


def bench_robot(path: Path):
    """The robot as both sides see it: numbers everywhere, no friction."""
    robot = symgen.load(path)
    if not robot.floating:
        return numeric_robot(Path(path))
    fixed = [f for f in robot.frames if not f.is_joint]
    if any(f.j < robot.dof for f in fixed) or any(
            any(float(v) for v in f.inertia.values()) for f in fixed):
        raise SystemExit(f"{path}: fixed frames must be massless leaves after the joints")
    return dataclasses.replace(robot, frames=tuple(
        dataclasses.replace(f, inertia={**f.inertia, "FS": sp.Integer(0), "FV": sp.Integer(0)})
        for f in robot.frames))


def floating_model_code(robot) -> str:
    from floating_bench import joints_code

    return ("    model.addJoint(0, pinocchio::JointModelFreeFlyer(), pinocchio::SE3::Identity(), "
            "\"base\");\n" + joints_code(robot))


def casadi_code(robot, folder: Path):
    """cas.c with cas_idm_derivatives(q, qd, qdd) -> (dtau/dq, dtau/dqd) and
    cas_gravity_derivatives(q) -> dQ/dq (row-major), from casadi_bench's textbook RNEA."""
    import casadi as ca
    from casadi_bench import casadi_functions

    n = robot.dof
    idm = casadi_functions(robot)["idm"]
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    tau = idm(q, qd, qdd)
    z = ca.SX.zeros(n, 1)

    def flat(J):  # dense (CasADi writes only the structural nonzeros otherwise), row-major
        return ca.reshape(ca.densify(J).T, n * n, 1)

    fns = [ca.Function("cas_idm_derivatives", [q, qd, qdd],
                       [flat(ca.jacobian(tau, q)), flat(ca.jacobian(tau, qd))]),
           ca.Function("cas_gravity_derivatives", [q], [flat(ca.jacobian(idm(q, z, z), q))])]
    gen = ca.CodeGenerator("cas.c", {"with_header": True})
    for f in fns:
        gen.add(f)
    gen.generate(str(folder) + "/")
    nw = max(int(f.sz_w()) for f in fns) + 16
    niw = max(int(f.sz_iw()) for f in fns) + 16
    ops = {f.name(): int(f.n_instructions()) for f in fns}
    return nw, niw, ops


def declared(header: str, prefix: str, table: dict):
    """symgen derivative functions of ``table`` that the header declares with the expected
    number of arguments; the others are reported."""
    found = []
    for fn, (family, nargs, call, outs) in table.items():
        for variant in (fn, f"proto_{fn}"):  # ``--prototype``'s forward mode too
            m = re.search(rf"\b{prefix}_{variant}\(([^)]*)\);", header)
            if not m:
                continue
            if len(m.group(1).split(",")) != nargs:
                print(f"  {prefix}_{variant}: {len(m.group(1).split(','))} arguments, the "
                      f"harness calls it with {nargs}: left out (update SYMGEN_* in this "
                      "script)")
                continue
            found.append((variant, family, call.format(p=prefix).replace(
                f"{prefix}_{fn}(", f"{prefix}_{variant}("), outs))
    return found


def implementations(robot, header: str, casadi: bool):
    p, n = robot.name, robot.dof
    nv = n + 6 if robot.floating else n
    sq = nv * nv
    impls = [
        Impl("idm", "pinocchio rnea", "sink += pin_rnea(i)", "0", []),
        Impl("idm", "pinocchio computeRNEADerivatives", "sink += pin_rnea_derivatives(i)",
             "0", []),
        Impl("ddm", "pinocchio aba", "sink += pin_aba(i)", "0", []),
        Impl("ddm", "pinocchio computeABADerivatives", "sink += pin_aba_derivatives(i)", "0",
             []),
    ]
    if robot.floating:
        impls += [
            Impl("idm", f"symgen {p}_idm_floating",
                 f"{p}_idm_floating(Q[i], QD[i], QDD[i], V0[i], DV0[i], R0[i], o0, o0 + 6)",
                 "o0[7]", []),
            Impl("ddm", f"symgen {p}_ddm_floating",
                 f"{p}_ddm_floating(Q[i], QD[i], V0[i], R0[i], TAU[i], F0[i], o0, o0 + 6)",
                 "o0[7]", []),
            Impl("idm", "dual idm_floating, 2n+9 passes",
                 "dual_idm_floating_derivatives(Q[i], QD[i], QDD[i], V0[i], DV0[i], R0[i], o0, "
                 "o1)", "o0[1]", [("o0", "r_dq", sq), ("o1", "r_dv", sq)]),
            Impl("idm", "vector dual idm_floating, 1 pass",
                 "vdual_idm_floating_derivatives(Q[i], QD[i], QDD[i], V0[i], DV0[i], R0[i], "
                 "o0, o1)", "o0[1]", [("o0", "r_dq", sq), ("o1", "r_dv", sq)]),
            Impl("ddm", "vector dual ddm_floating, 1 pass",
                 "vdual_ddm_floating_derivatives(Q[i], QD[i], V0[i], R0[i], TAU[i], F0[i], o0, "
                 "o1, o2, o3)", "o1[1]", [("o0", "r_qdd", nv), ("o1", "r_adq", sq),
                                          ("o2", "r_adv", sq), ("o3", "r_minv", sq)]),
        ]
        table = SYMGEN_FLOATING
    else:
        impls += [
            Impl("idm", f"symgen {p}_idm", f"{p}_idm(Q[i], QD[i], QDD[i], o0)", "o0[0]", []),
            Impl("ddm", f"symgen {p}_ddm", f"{p}_ddm(Q[i], QD[i], TAU[i], o0)", "o0[0]", []),
            Impl("gravity", "pinocchio computeGeneralizedGravity", "sink += pin_gravity(i)",
                 "0", []),
            Impl("gravity", "pinocchio computeGeneralizedGravityDerivatives",
                 "sink += pin_gravity_derivatives(i)", "0", []),
            Impl("gravity", f"symgen {p}_gravity", f"{p}_gravity(Q[i], o0)", "o0[0]", []),
            Impl("idm", "dual idm, 2n passes",
                 "dual_idm_derivatives(Q[i], QD[i], QDD[i], o0, o1)", "o0[1]",
                 [("o0", "r_dq", sq), ("o1", "r_dv", sq)]),
            Impl("idm", "vector dual idm, 1 pass",
                 "vdual_idm_derivatives(Q[i], QD[i], QDD[i], o0, o1)", "o0[1]",
                 [("o0", "r_dq", sq), ("o1", "r_dv", sq)]),
            Impl("ddm", "vector dual ddm, 1 pass",
                 "vdual_ddm_derivatives(Q[i], QD[i], TAU[i], o0, o1, o2, o3)", "o1[1]",
                 [("o0", "r_qdd", nv), ("o1", "r_adq", sq), ("o2", "r_adv", sq),
                  ("o3", "r_minv", sq)]),
            Impl("gravity", "vector dual gravity, 1 pass",
                 "vdual_gravity_derivatives(Q[i], o0)", "o0[1]", [("o0", "r_dg", sq)]),
        ]
        if casadi:
            impls += [
                Impl("idm", "casadi jacobian(rnea)",
                     "cas_arg[0] = Q[i]; cas_arg[1] = QD[i]; cas_arg[2] = QDD[i]; "
                     "cas_res[0] = o0; cas_res[1] = o1; "
                     "cas_idm_derivatives(cas_arg, cas_res, cas_iw, cas_w, 0)", "o0[1]",
                     [("o0", "r_dq", sq), ("o1", "r_dv", sq)]),
                Impl("gravity", "casadi jacobian(gravity)",
                     "cas_arg[0] = Q[i]; cas_res[0] = o0; "
                     "cas_gravity_derivatives(cas_arg, cas_res, cas_iw, cas_w, 0)", "o0[1]",
                     [("o0", "r_dg", sq)]),
            ]
        table = SYMGEN_FIXED
    sizes = {"r_qdd": nv}
    for fn, family, call, outs in declared(header, p, table):
        impls.append(Impl(family, f"symgen {p}_{fn}", call, f"{outs[0][0]}[1]",
                          [(o, r, sizes.get(r, sq)) for o, r in outs]))
    return impls


def harness(robot, impls, casadi_sizes) -> tuple[str, str, str, str]:
    """(h.cpp, pin.cpp, sizes.h, dual.cpp)."""
    n = robot.dof
    nv = n + 6 if robot.floating else n
    checks, errors = [], []
    for k, im in enumerate(impls):
        if not im.outputs:
            continue
        checks.append(f"        {{ {im.call}; " + " ".join(
            f"worst(&err{k}, {o}, {r}, {size});" for o, r, size in im.outputs) + " }")
        errors.append(f'    std::printf("err %s\\t%%g\\n", err{k});' % im.label)
    err_decl = "".join(f"    double err{k} = 0;\n" for k, im in enumerate(impls) if im.outputs)
    blocks = []
    for family in ("idm", "ddm", "gravity"):
        group = [im for im in impls if im.family == family]
        if not group:
            continue
        loops = []
        for k, im in enumerate(group):
            loops.append(f"            {{ double t0 = now(); for (int i = i0; i < i0 + BLK; "
                         f"++i) {{ {im.call}; sink += {im.sink}; }} t[{k}].push_back((now() - "
                         f"t0) / BLK); }}")
        prints = "".join(f'        std::printf("time {family}\\t{im.label}\\t%.1f\\n", '
                         f"median(t[{k}]));\n" for k, im in enumerate(group))
        blocks.append(f"    {{ std::vector<double> t[{len(group)}];\n"
                      f"        for (int r = 0; r < REPS * (NS / BLK); ++r) {{\n"
                      f"            const int i0 = (r % (NS / BLK)) * BLK;\n" + "\n".join(loops)
                      + "\n        }\n" + prints + "    }")
    if robot.floating:
        model = floating_model_code(robot)
        inputs = FLOATING_INPUTS
    else:
        model = fixed_joints_code(robot) + "\n" + inertias_code(robot)
        inputs = FIXED_INPUTS
    if casadi_sizes is not None:
        nw, niw = casadi_sizes
        cas_work = (f"    static casadi_int cas_iw[{niw}]; static double cas_w[{nw}];\n"
                    "    const double *cas_arg[3]; double *cas_res[2];")
        cas_inc = '#include "cas.h"'
    else:
        cas_work, cas_inc = "", ""
    if robot.floating:
        decls = ("void dual_idm_floating_derivatives(const double*, const double*, const double*,"
                 " const double*, const double*, const double*, double*, double*);\n"
                 "void vdual_idm_floating_derivatives(const double*, const double*, const double*,"
                 " const double*, const double*, const double*, double*, double*);\n"
                 "void vdual_ddm_floating_derivatives(const double*, const double*, const double*,"
                 " const double*, const double*, const double*, double*, double*, double*, "
                 "double*);")
        dual = DUAL_FLOATING
    else:
        decls = ("void dual_idm_derivatives(const double*, const double*, const double*, "
                 "double*, double*);\n"
                 "void vdual_idm_derivatives(const double*, const double*, const double*, "
                 "double*, double*);\n"
                 "void vdual_ddm_derivatives(const double*, const double*, const double*, "
                 "double*, double*, double*, double*);\n"
                 "void vdual_gravity_derivatives(const double*, double*);")
        dual = DUAL_FIXED
    src = HARNESS % dict(name=robot.name, casadi_include=cas_inc,
                         casadi_work=cas_work + "\n" + err_decl, dual_decls=decls,
                         checks="\n".join(checks), errors="\n".join(errors),
                         blocks="\n".join(blocks))
    pin_src = PIN % dict(model=model, inputs=inputs)
    sizes = SIZES % dict(n=n, nv=nv, nstates=NSTATES, ncheck=NCHECK)
    dual_src = (f'#include "{robot.name}.hpp"\n' + DUAL
                + f"static const int N = {n};\n"
                + dual.replace("NAME::", f"{robot.name}::"))
    return src, pin_src, sizes, dual_src


def check_reference(robot, lines: dict) -> float:
    """The harness's Pinocchio results for its first state against the tests' reference
    (tests/helpers/derivatives_reference: the model built through helpers.khalil)."""
    sys.path.insert(0, str(ROOT / "tests"))
    from helpers import derivatives_reference as dr
    from helpers.dynamics import standard_values

    std = standard_values(robot, np.random.default_rng(0))  # every value is the table's
    g = np.array([float(x) for x in robot.gravity])
    ref = dr.reference(robot, std, g, floating=robot.floating)
    m = ref.model
    x = lines["state"]
    q, v, a, u = np.split(x, [m.nq, m.nq + m.nv, m.nq + 2 * m.nv])
    nv = m.nv
    got = {k: lines[k].reshape(nv, nv) for k in ("dtau_dq", "dtau_dv", "ddq_dq", "ddq_dv",
                                                  "Minv", "dg_dq")}
    perm = ref.perm
    assert list(perm) == list(range(nv)), "the harness numbers joints as the table does"
    if robot.floating:
        R0 = __import__("pinocchio").Quaternion(q[3:7]).toRotationMatrix()
        s = dr.FloatingState(qj=q[7:], qd=v[6:], V0=v[:6], R0=R0, pos=q[:3],
                             dV0=np.r_[a[:3] + np.cross(v[3:6], v[:3]), a[3:6]], qdd=a[6:])
        _, dq, dv, _ = dr.rnea_derivatives_floating(ref, s)
        _, adq, adv, minv = dr.aba_derivatives_floating(ref, s, u[6:], u[:6])
        _, dg = dr.gravity_derivatives_floating(ref, s)
    else:
        _, dq, dv, _ = dr.rnea_derivatives(ref, q, v, a)
        _, adq, adv, minv = dr.aba_derivatives(ref, q, v, u)
        _, dg = dr.gravity_derivatives(ref, q)
    want = dict(dtau_dq=dq, dtau_dv=dv, ddq_dq=adq, ddq_dv=adv, Minv=minv, dg_dq=dg)
    return max(np.abs(got[k] - w).max() / (1 + np.abs(w).max()) for k, w in want.items())


def _skew_cols(d_a, w):
    """Columns of d_a [w]x, d_a a list of 3 columns (lists of expressions)."""
    sk = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    rows = len(d_a[0])
    return [[sum(d_a[c][r] * sk[c][k] for c in range(3)) for r in range(rows)]
            for k in range(3)]


def prototype_models(robot, built) -> list:
    """``--prototype``: forward mode over symgen's optimized programs (symgen.differentiate's
    derivatives, then passes.optimize) with the signatures the harness calls, named
    ``proto_<model>``: the baseline the generator's methods were chosen against (forward
    mode through the DDM's LDL' program, and over idm_floating in symgen's variables). A free
    flyer's
    derivatives are taken in symgen's variables (qj, q̇, V0, a0, R0) and put in Pinocchio's
    convention by the formulas of tests/helpers/derivatives_reference.py (∂/∂δθ_e =
    Σ ∂/∂R0 ∘ R0 [e]×; ∂/∂v0 += ∂/∂a0 [ω0]×, ∂/∂ω0 -= ∂/∂a0 [v0]×)."""
    from symgen.codegen import build as codegen
    from symgen.symbolic import passes
    from symgen.symbolic.differentiate import derivatives

    progs = symgen.programs(built)
    n = robot.dof
    made = []

    def finish(prog, name, outputs):
        prog.outputs = []
        for oname, shape, exprs, doc in outputs:
            prog.add_output(oname, shape, exprs, doc)
        prog.name = "proto_" + name
        opt = passes.optimize(prog)
        made.append(codegen.BuiltModel(opt, codegen.count_program(opt), 0.0))

    def fresh(prog):
        return prog.copy()

    def mat(d, cols):
        return [d[r][c] for r in range(len(d)) for c in cols]

    def inputs(prog):
        return {i.name: list(i.symbols) for i in prog.inputs}

    if not robot.floating:
        prog = fresh(progs["idm"])
        x = inputs(prog)
        (d,) = derivatives(prog, x["q"] + x["qd"])
        finish(prog, "idm_derivatives", [
            ("dtau_dq", (n, n), mat(d, range(n)), "dtau/dq"),
            ("dtau_dqd", (n, n), mat(d, range(n, 2 * n)), "dtau/dqd")])
        prog = fresh(progs["gravity"])
        (d,) = derivatives(prog, inputs(prog)["q"])
        finish(prog, "gravity_derivatives", [("dQ_dq", (n, n), mat(d, range(n)), "")])
        prog = fresh(progs["ddm"])
        x = inputs(prog)
        qdd = list(prog.outputs[0].exprs)
        (d,) = derivatives(prog, x["q"] + x["qd"] + x["tau"])
        finish(prog, "ddm_derivatives", [
            ("qdd", (n,), qdd, ""), ("dqdd_dq", (n, n), mat(d, range(n)), ""),
            ("dqdd_dqd", (n, n), mat(d, range(n, 2 * n)), ""),
            ("Minv", (n, n), mat(d, range(2 * n, 3 * n)), "")])
        return made
    nv = n + 6

    def theta_cols(d, first, R):
        """∂/∂δθ_e = Σ_ab ∂/∂R_ab (R [e]x)_ab, from the 9 columns of ∂/∂R0 at ``first``."""
        K = [[[0, 0, 0], [0, 0, -1], [0, 1, 0]], [[0, 0, 1], [0, 0, 0], [-1, 0, 0]],
             [[0, -1, 0], [1, 0, 0], [0, 0, 0]]]
        cols = []
        for e in range(3):
            RK = [[sum(R[3 * a + c] * K[e][c][b] for c in range(3)) for b in range(3)]
                  for a in range(3)]
            cols.append([sum(d[r][first + 3 * a + b] * RK[a][b] for a in range(3)
                             for b in range(3)) for r in range(len(d))])
        return cols

    if "idm_floating" in progs:
        prog = fresh(progs["idm_floating"])
        x = inputs(prog)
        V, A0, R = x["V0"], x["dV0"][:3], x["R0"]
        (dF, dt) = derivatives(prog, x["q"] + x["qd"] + V + A0 + R)
        d = dF + dt  # rows [F0; tau]
        col = {"q": 0, "qd": n, "V0": 2 * n, "a0": 2 * n + 6, "R0": 2 * n + 9}
        da = [[d[r][col["a0"] + c] for r in range(nv)] for c in range(3)]
        wx, vx = _skew_cols(da, V[3:]), _skew_cols(da, V[:3])
        th = theta_cols(d, col["R0"], R)
        dq = [[0] * 3 + [th[e][r] for e in range(3)] + [d[r][c] for c in range(n)]
              for r in range(nv)]
        dv = [[d[r][col["V0"] + k] + wx[k][r] for k in range(3)]
              + [d[r][col["V0"] + 3 + k] - vx[k][r] for k in range(3)]
              + [d[r][col["qd"] + c] for c in range(n)] for r in range(nv)]
        finish(prog, "idm_floating_derivatives", [
            ("dF_dq", (nv, nv), [e for row in dq for e in row], ""),
            ("dF_dv", (nv, nv), [e for row in dv for e in row], "")])
    return made


def _compile(folder: Path, cmd: list[str], inputs: list[str], out: str) -> str:
    """Run ``cmd -o out`` in ``folder`` unless ``out`` was built by the same command from
    the same inputs (a stamp of their hash beside it): the harness with Pinocchio's
    derivatives takes minutes to compile at -O3."""
    import hashlib

    h = hashlib.sha256(" ".join(cmd).encode())
    for f in inputs:
        h.update((folder / f).read_bytes())
    stamp = folder / (out + ".stamp")
    if not ((folder / out).exists() and stamp.exists() and stamp.read_text() == h.hexdigest()):
        subprocess.run([*cmd, "-o", out], cwd=folder, check=True)
        stamp.write_text(h.hexdigest())
    return out


def run(path: Path, reps: int, runs: int, symgen_dir: Path | None, casadi: bool,
        prototype: bool = False, cflags: tuple[str, ...] = ("-O2",)):
    robot = bench_robot(path)
    name = robot.name
    folder = OUT / name
    folder.mkdir(parents=True, exist_ok=True)
    models = ("floating",) if robot.floating else ("idm", "inertia", "gravity", "ddm")
    built = symgen.build(robot, models + DERIVATIVE_MODELS)
    if prototype:
        built.extend(prototype_models(robot, built))
    files = symgen.render(robot, built, ("c", "cpp"), models=models + DERIVATIVE_MODELS)
    for fname, text in files.items():
        (folder / fname).write_text(text)
    if symgen_dir is not None:
        for ext in ("c", "h"):
            (folder / f"{name}.{ext}").write_text((symgen_dir / f"{name}.{ext}").read_text())
    header = (folder / f"{name}.h").read_text()
    cas_sizes, cas_ops = None, {}
    if casadi and not robot.floating:
        nw, niw, cas_ops = casadi_code(robot, folder)
        cas_sizes = (nw, niw)
    impls = implementations(robot, header, cas_sizes is not None)
    src, pin_src, sizes, dual_src = harness(robot, impls, cas_sizes)
    (folder / "h.cpp").write_text(src)
    (folder / "pin.cpp").write_text(pin_src)
    (folder / "sizes.h").write_text(sizes)
    (folder / "dual.cpp").write_text(dual_src)
    inc = [f"-I{d}" for d in include_dirs()]
    objs = []
    headers = [f"{name}.h", f"{name}.hpp"] + (["cas.h"] if cas_sizes else [])
    for c in [f"{name}.c"] + (["cas.c"] if cas_sizes else []):
        objs.append(_compile(folder, ["gcc", "-std=c99", *cflags, "-c", c], [c, *headers],
                             c[:-2] + ".o"))
    objs.append(_compile(folder, ["g++", "-O3", "-std=c++17", "-c", "dual.cpp"],
                         ["dual.cpp", *headers], "dual.o"))
    objs.append(_compile(folder, ["g++", *PINOCCHIO_FLAGS, *inc, "-c", "pin.cpp"],
                         ["pin.cpp", "sizes.h"], "pin.o"))
    objs.append(_compile(folder, ["g++", "-O3", "-std=c++17", "-c", "h.cpp"],
                         ["h.cpp", "sizes.h", *headers], "h.o"))
    subprocess.run(["g++", *objs, "-o", "h"], cwd=folder, check=True)
    best: dict = {}
    for _ in range(runs):  # the least median of several runs: the machine is shared
        res = subprocess.run([str(folder / "h"), str(reps)], capture_output=True, text=True,
                             check=True)
        for line in res.stdout.splitlines():
            if line.startswith("time "):
                family, label, ns = line[5:].split("\t")
                best[(family, label)] = min(float(ns), best.get((family, label), np.inf))
    times = [(family, label, ns) for (family, label), ns in best.items()]
    errs, lines = {}, {}
    for line in res.stdout.splitlines():
        if line.startswith("time "):
            continue
        elif line.startswith("err "):
            label, e = line[4:].split("\t")
            errs[label] = float(e)
        elif line.startswith("state "):
            lines["state"] = np.array([float(x) for x in line.split()[1:]])
        elif line.startswith("ref "):
            parts = line.split()
            lines[parts[1]] = np.array([float(x) for x in parts[2:]])
    ref_err = check_reference(robot, lines)
    if ref_err > 1e-9:
        raise SystemExit(f"{name}: the harness's Pinocchio model differs from the tests' "
                         f"reference by {ref_err:.1e}")
    bad = {k: e for k, e in errs.items() if not e <= 1e-9}
    if bad:
        raise SystemExit(f"{name}: outputs differ from Pinocchio's: {bad}")
    return robot, times, errs, ref_err, cas_ops, built


def code_sizes(folder: Path, name: str) -> dict:
    """Bytes of machine code of symgen's dynamic models in ``name.o`` (``nm -S``): a
    function larger than the L1 instruction cache (``getconf LEVEL1_ICACHE_SIZE``) runs
    from L2."""
    out = subprocess.run(["nm", "-S", f"{name}.o"], cwd=folder, capture_output=True,
                         text=True).stdout
    sizes = {}
    for line in out.split("\n"):
        parts = line.split()
        if len(parts) == 4 and parts[3].startswith(name + "_") and not parts[3].endswith(
                "_batch") and any(k in parts[3] for k in ("idm", "ddm", "gravity")):
            sizes[parts[3][len(name) + 1:]] = int(parts[1], 16)
    return sizes


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("robots", nargs="*")
    ap.add_argument("--reps", type=int, default=21)
    ap.add_argument("--runs", type=int, default=3, help="runs of the executable (the least "
                    "median is kept)")
    ap.add_argument("--symgen", type=Path, default=None,
                    help="folder with <name>.c and <name>.h of the numeric robots to time")
    ap.add_argument("--no-casadi", action="store_true")
    ap.add_argument("--cflags", default="-O2", help="gcc flags of the generated C (symgen's "
                    "and CasADi's), space-separated; default -O2")
    ap.add_argument("--prototype", action="store_true",
                    help="time forward mode over symgen's optimized programs where symgen has "
                    "no derivative model (prototype_models)")
    args = ap.parse_args()
    paths = [Path(p) for p in args.robots] or [ROOT / "robots" / f"{r}.yaml"
                                               for r in ("rx90", "panda", "solo12")]
    casadi = not args.no_casadi
    if casadi:
        try:
            import casadi  # noqa: F401
        except ImportError:
            print("casadi is not installed (pip install casadi): left out")
            casadi = False
    for path in paths:
        robot, times, errs, ref_err, cas_ops, built = run(path, args.reps, args.runs,
                                                          args.symgen, casadi, args.prototype,
                                                          tuple(args.cflags.split()))
        ops = {b.program.name: b.ops for b in built}
        n = robot.dof
        base = "free flyer" if robot.floating else "fixed base"
        print(f"\n{robot.name} ({n} joints, {base}; generated C at gcc {args.cflags}); "
              f"Pinocchio's model = the tests' reference "
              f"to {ref_err:.1e}; outputs equal to Pinocchio's to "
              f"{max(errs.values()):.1e} before timing")
        for fam in ("idm", "ddm", "gravity"):
            rows = [t for t in times if t[0] == fam]
            if not rows:
                continue
            pin_d = next(t for f, lab, t in rows if "Derivatives" in lab)
            print(f"  {fam}: {'implementation':<52} {'ns/call':>9} {'/ Pinocchio der.':>17}")
            for _, label, t in rows:
                print(f"       {label:<52} {t:>9.1f} {t / pin_d:>17.2f}")
        for fn, count in cas_ops.items():
            print(f"  CasADi {fn}: {count} instructions")
        print("  machine code (nm -S): " + ", ".join(
            f"{fn} {size / 1024:.1f} KiB" for fn, size in code_sizes(OUT / robot.name,
                                                                      robot.name).items()))
        for key in ("idm", "ddm", "gravity", "idm_floating", "ddm_floating",
                    *SYMGEN_FIXED, *SYMGEN_FLOATING):
            if key in ops:
                print(f"  symgen {key}: {ops[key].mul} mul, {ops[key].add} add")


if __name__ == "__main__":
    main()
