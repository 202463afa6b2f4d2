"""Writes the closed-structure test tables of issue 30 (tests/tables_loops/*.yaml).

Each mechanism is given by its design numbers (lengths, twists, pivots, masses); its
assembly at the reference configuration is solved here with the test helpers' own closure
solver (``helpers.loop_reference``, numpy only), and the solved joint angles become the
theta offsets so that every loop closes at q = 0. Run from the repository root:

    python tests/tables_loops/make_tables.py

The tables are committed; ``tests/test_loops_general.py`` checks again that each closes at
q = 0 (to 1e-12, with the same independent code) and that the Bennett tables satisfy the
Bennett closure relation in closed form.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from helpers.khalil import kk  # noqa: E402
from helpers.loop_reference import (  # noqa: E402
    LoopReference,
    NumFrame,
    cylinders,
    fmt,
    kk_of,
    wrap,
)

PI = np.pi


ZERO = dict(XX=0, XY=0, XZ=0, YY=0, YZ=0, ZZ=0, MX=0, MY=0, MZ=0, M=0)
# a massless link carried by a joint: no rotor inertia and no friction either (symgen makes
# a joint's missing IA, FS, FV symbolic, and the references have none)
ZERO_JOINT = {**ZERO, "IA": 0, "FS": 0, "FV": 0}


def inertia_text(p: dict) -> str:
    keys = [k for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FS",
                        "FV") if k in p]
    return "{" + ", ".join(f"{k}: {fmt(round(float(p[k]), 12) + 0.0)}" for k in keys) + "}"


# --- solving the assembly -----------------------------------------------------------------
def assemble(frames: list[NumFrame], seeds, actuated_offsets=()) -> list[NumFrame]:
    """The frames with each passive joint's theta offset moved to its solved value (every
    actuated joint at 0), from the first seed that closes the loops."""
    ref = LoopReference(frames)
    for seed in seeds:
        sol = ref.solve(np.zeros(len(ref.actuated)), seed)
        if sol.converged:  # polished from the angles wrapped to (-pi, pi]
            sol = ref.solve(np.zeros(len(ref.actuated)), wrap(sol.q[ref.passive]))
        if sol.converged and sol.residual < 1e-14:
            break
    else:
        raise RuntimeError("no assembly found")
    q = wrap(sol.q)
    out = []
    for f in frames:
        k = ref.joint_frames.index(f.j) if f.j in ref.joint_frames else None
        if k is not None and f.sigma == 0:
            g = list(f.geo)
            g[4] = float(wrap(g[4] + q[k]))
            f = NumFrame(f.j, f.ant, f.sigma, f.mu, tuple(g), f.closes, f.inertia)
        out.append(f)
    check = LoopReference(out)
    assert check.closure_error(np.zeros(check.n)) < 1e-14
    return out


def frame_line(f: NumFrame, comment: str = "", names: dict | None = None) -> str:
    names = names or {}
    g = dict(zip(("gamma", "b", "alpha", "d", "theta", "r"), f.geo))
    items = [f"j: {f.j}", f"ant: {f.ant}"]
    if f.sigma:
        items.append(f"sigma: {f.sigma}")
    if f.sigma != 2 and f.closes is None:
        items.append(f"mu: {f.mu}")
    for k in ("gamma", "b", "alpha", "d"):
        if g[k] != 0 or k in ("alpha", "d"):
            items.append(f"{k}: {names.get((f.j, k), fmt(g[k]))}")
    q = f"q{f.j}"
    if f.sigma == 2:
        items.append(f"theta: {names.get((f.j, 'theta'), fmt(g['theta']))}")
    elif f.sigma == 0:
        off = names.get((f.j, "theta"), fmt(g["theta"]))
        items.append(f"theta: {q}" + ("" if g["theta"] == 0 else
                                     (f" - {off[1:]}" if off.startswith("-") else f" + {off}")))
    if g["r"] != 0 or f.sigma == 1:
        items.append(f"r: {names.get((f.j, 'r'), fmt(g['r']))}")
    if f.closes is not None:
        items.append(f"closes: {f.closes}")
    line = "  - {" + ", ".join(items)
    if f.inertia is not None and f.closes is None:
        line += ",\n     inertia: " + inertia_text(f.inertia)
    line += "}"
    return line + (f"  # {comment}" if comment else "")


def write(path: Path, header: str, top: str, frames, comments=None, names=None) -> None:
    comments = comments or {}
    text = header.rstrip() + "\n" + top.rstrip() + "\nframes:\n"
    text += "\n".join(frame_line(f, comments.get(f.j, ""), names) for f in frames) + "\n"
    path.write_text(text)
    print("wrote", path)


# --- (a, b) Bennett linkage ---------------------------------------------------------------
A1, AL1, AL2 = 0.2, PI / 6, PI / 3
A2 = A1 * np.sin(AL2) / np.sin(AL1)  # Bennett: a1 / sin(alpha1) = a2 / sin(alpha2)
K_BENNETT = np.sin((AL2 + AL1) / 2) / np.sin((AL2 - AL1) / 2)  # 1 + sqrt(3)
RHO = 0.015  # link radius (m)


def bennett_frames(theta1: float, tilt: np.ndarray | None = None) -> list[NumFrame]:
    """Joints J1..J4 (DH loop Rz(t1) L1 Rz(t2) L2 Rz(t3) L3 Rz(t4) L4 = I, Li = Rx(alpha_i)
    Tx(a_i), alpha = (AL1, AL2, AL1, AL2), a = (A1, A2, A1, A2)). The tree: J1 (frame 1,
    actuated) and J2 (frame 2) from the ground, J4 (frame 3) on the ground at L4^-1 =
    Rz(pi) Rx(AL2) Tx(A2) Rz(pi); frame 4 fixed on link 3 at J3 (L3^-1); cut frame 5 at
    J3 on link 2 closes on frame 4. ``tilt``: the base's rotation (frames 1 and 3 placed
    by tilt @ their level placement)."""
    m1, m2 = 1.0, A2 / A1  # 1 kg per 0.2 m
    link1 = cylinders([((0, 0, 0), (A1, 0, 0), m1, RHO)])
    link2 = cylinders([((0, 0, 0), (A2, 0, 0), m2, RHO)])
    link3 = cylinders([((0, 0, 0), (-A1, 0, 0), m1, RHO)])
    f1 = (0.0, 0.0, 0.0, 0.0, theta1, 0.0)
    f3 = (PI, 0.0, AL2, A2, PI, 0.0)
    if tilt is not None:
        f1 = kk_of(tilt @ kk(*f1))
        f3 = kk_of(tilt @ kk(*f3))
    t2 = 2 * np.arctan2(K_BENNETT * np.cos(theta1 / 2), np.sin(theta1 / 2))
    return [NumFrame(1, 0, 0, 1, f1, inertia=link1),
            NumFrame(2, 1, 0, 0, (0, 0, AL1, A1, float(wrap(t2)), 0), inertia=link2),
            NumFrame(3, 0, 0, 0, f3[:4] + (float(wrap(f3[4] + t2)), f3[5]), inertia=link3),
            NumFrame(4, 3, 2, 0, (PI, 0, AL1, A1, PI, 0), inertia=ZERO),
            NumFrame(5, 2, 0, 0, (0, 0, AL2, A2, 0, 0), closes=4)]


BENNETT_HEADER = """\
# Bennett linkage (the overconstrained spatial 4R loop){tilted}: links of
# length a1 = 0.2 m and a2 = a1 sin(alpha2) / sin(alpha1) = 0.2 sqrt(3) m with twists
# alpha1 = pi/6 and alpha2 = pi/3, opposite links equal, no offsets along the axes
# (Bennett's conditions).
# Loop J1 -> J2 -> J3 -> J4: Rz(t1) L1 Rz(t2) L2 Rz(t3) L3 Rz(t4) L4 = I with
# Li = Rx(alpha_i) Tx(a_i) and (alpha, a) = (pi/6, a1), (pi/3, a2), (pi/6, a1), (pi/3, a2).
# Equivalent tree: J1 (frame 1, actuated) on the ground, J2 (frame 2) on link 1; J4 (frame
# 3) on the ground at L4^-1 = Rz(pi) Rx(alpha2) Tx(a2) Rz(pi) from J1; frame 4 fixed on
# link 3 at J3 (L3^-1); the cut frame 5 (J3, carried by link 2) closes on frame 4.
# Reference configuration (every q = 0): t1 = {theta1}, and by Bennett's relation
# tan(t1/2) tan(t2/2) = sin((alpha2 + alpha1)/2) / sin((alpha2 - alpha1)/2) = 1 + sqrt(3):
# t2 = 2 atan((1 + sqrt(3)) / tan(t1/2)){t2_text}; frame 3's angle is t2 as well.
# Links: solid aluminium-like cylinders of radius 15 mm along the common normals, 1 kg per
# 0.2 m. One degree of freedom (4 joints, 3 independent closure equations of the six).
{tilt_text}"""


def bennett(name: str, theta1: float, tilt=None, tilt_text: str = "") -> None:
    frames = bennett_frames(theta1, tilt)
    ref = LoopReference(frames)
    assert ref.closure_error(np.zeros(ref.n)) < 1e-14
    header = BENNETT_HEADER.format(tilted="" if tilt is None else " on a tilted base",
                                   theta1=fmt(theta1), tilt_text=tilt_text,
                                   t2_text=" = pi (the folded configuration)" if theta1 == 0
                                   else "")
    top = (f"name: {name}\ntitle: Bennett linkage{' (tilted base)' if tilt is not None else ''}"
           "\nsource: Bennett 1903; Khalil & Dombre, closed chains (equivalent tree and cut"
           " joint)\ngravity: [0, 0, -9.81]")
    names = {(2, "alpha"): "pi/6", (5, "alpha"): "pi/3", (4, "alpha"): "pi/6",
             (4, "gamma"): "pi", (4, "theta"): "pi", (2, "d"): "0.2", (4, "d"): "0.2",
             (5, "d"): "0.2*sqrt(3)"}
    if tilt is None:
        names.update({(3, "gamma"): "pi", (3, "alpha"): "pi/3", (3, "d"): "0.2*sqrt(3)"})
    comments = {1: "J1 on the ground (driven)", 2: "J2, link 1 -> link 2",
                3: "J4 on the ground, carries link 3", 4: "on link 3 at J3",
                5: "cut joint J3, on link 2"}
    write(HERE / f"{name}.yaml", header, top, frames, comments, names)


# --- (c) R-S-U-R -------------------------------------------------------------------------
def rsur() -> None:
    """Ground pivot A on z0 at the origin (the driven crank, 0.1 m); a ball joint S at the
    crank's end (three revolute joints with intersecting axes, zero-length links); the
    coupler S -> U (0.35 m); a universal joint U (two revolute joints, intersecting
    perpendicular axes); the rocker U -> D (0.2 m) turning about the ground axis through
    D = (0.15, 0.3, 0.15) along x0 (frame 7, fixed on the ground), the cut joint."""
    crank, coupler, rocker = 0.1, 0.35, 0.2
    crank_b = cylinders([((0, 0, 0), (crank, 0, 0), 0.6, 0.012)])
    coupler_b = cylinders([((0, 0, 0), (coupler, 0, 0), 1.2, 0.012)])
    # the rocker, carried by frame 6 (the U's second axis); its pivot D at (rocker, 0, 0)
    rocker_b = cylinders([((0, 0, 0), (rocker, 0, 0), 0.8, 0.012)])
    ground_d = (PI / 2, 0.15, PI / 2, 0.3, 0.0, 0.15)  # z7 along x0 through D
    frames = [
        NumFrame(1, 0, 0, 1, (0, 0, 0, 0, 0.0, 0), inertia=crank_b),
        NumFrame(2, 1, 0, 0, (0, 0, PI / 2, crank, 0.0, 0), inertia=ZERO_JOINT),
        NumFrame(3, 2, 0, 0, (0, 0, PI / 2, 0, 0.0, 0), inertia=ZERO_JOINT),
        NumFrame(4, 3, 0, 0, (0, 0, PI / 2, 0, 0.0, 0), inertia=coupler_b),
        NumFrame(5, 4, 0, 0, (0, 0, PI / 2, coupler, 0.0, 0), inertia=ZERO_JOINT),
        NumFrame(6, 5, 0, 0, (0, 0, PI / 2, 0, 0.0, 0), inertia=rocker_b),
        NumFrame(7, 0, 2, 0, ground_d, inertia=ZERO),
        NumFrame(8, 6, 0, 0, (0, 0, 0, rocker, 0, 0), closes=7),
    ]
    rng = np.random.default_rng(4)
    best = None
    for _ in range(400):  # the assembly whose passive Jacobian is best conditioned
        seed = rng.uniform(-PI, PI, 5)
        try:
            out = assemble(frames, [seed])
        except RuntimeError:
            continue
        ref = LoopReference(out)
        sv = ref.passive_singular_values(np.zeros(ref.n))
        if best is None or sv[-1] > best[0]:
            best = (sv[-1], out)
    frames = best[1]
    header = """\
# Spatial R-S-U-R loop (a crank driving a rocker about a skew axis through a ball joint,
# a coupler and a universal joint). Ground pivot A along z0 at the origin: the crank
# (frame 1, driven, 0.1 m along x1). The ball joint S at the crank's end: three revolute
# joints with intersecting axes (frames 2, 3, 4: alpha = pi/2, d = 0, zero-length massless
# links), the coupler (0.35 m along x4, 1.2 kg) carried by frame 4. The universal joint U
# at the coupler's end: frames 5 and 6 (perpendicular intersecting axes), the rocker (0.2 m
# along x6, 0.8 kg) carried by frame 6. The rocker turns about the ground axis through
# D = (0.15, 0.3, 0.15) m along x0: frame 7, fixed on the ground, and the cut frame 8 (the
# rocker's pivot, carried by link 6, its axis parallel to z6) closes on it.
# 7 joints (the cut one included), one loop of 5 independent equations (revolute cut):
# one degree of freedom, 1 actuated joint, 5 passive joints. The theta offsets are the
# assembly at q1 = 0 with the best-conditioned passive Jacobian (solved numerically).
"""
    top = ("name: rsur\ntitle: Spatial R-S-U-R loop\nsource: Khalil & Dombre, closed chains"
           " (spherical and universal joints as revolute joints)\ngravity: [0, 0, -9.81]")
    names = {(k, "alpha"): "pi/2" for k in (2, 3, 4, 5, 6)}
    names.update({(7, "gamma"): "pi/2", (7, "alpha"): "pi/2"})
    comments = {1: "crank, driven", 2: "ball joint S (1)", 3: "S (2)", 4: "S (3), the coupler",
                5: "universal joint U (1)", 6: "U (2), the rocker", 7: "rocker pivot D, ground",
                8: "cut: the rocker's pivot"}
    write(HERE / "rsur.yaml", header, top, frames, comments, names)


# --- (d) Stephenson six-bar ----------------------------------------------------------------
def stephenson(order: str) -> None:
    """Ground (ternary) pivots O1 = (0, 0), O2 = (0.4, 0), O3 = (0.27, 0.07) m; the crank
    O1P1 (0.12 m, driven); the coupler, a ternary link P1 P2 P4 (P1P2 = 0.35, P1P4 = 0.3,
    P2P4 = 0.25 m, P4 above P1P2); the rocker O2P2 (0.3 m); the dyad P4 Q (0.35 m) and
    O3 Q (0.3 m). Loop 1: O1 P1 P2 O2 (cut at P2), loop 2: O1 P1 P4 Q O3 (cut at Q)."""
    c, cp, r_, d4, d3 = 0.12, 0.35, 0.3, 0.35, 0.3
    a, b = 0.3, 0.25  # P1P4, P2P4
    u = (a**2 - b**2 + cp**2) / (2 * cp)
    v = np.sqrt(a**2 - u**2)
    O3 = np.array([0.27, 0.07])
    crank_b = cylinders([((0, 0, 0), (c, 0, 0), 0.4, 0.01)])
    tern_b = cylinders([((0, 0, 0), (cp, 0, 0), 0.9, 0.01), ((0, 0, 0), (u, v, 0), 0.75, 0.01),
                        ((cp, 0, 0), (u, v, 0), 0.65, 0.01)])
    d4_b = cylinders([((0, 0, 0), (d4, 0, 0), 0.9, 0.01)])
    rock_b = cylinders([((0, 0, 0), (r_, 0, 0), 0.8, 0.01)])
    d3_b = cylinders([((0, 0, 0), (d3, 0, 0), 0.8, 0.01)])
    frames = [
        NumFrame(1, 0, 0, 1, (0, 0, 0, 0, 0.6, 0), inertia=crank_b),
        NumFrame(2, 1, 0, 0, (0, 0, 0, c, 0, 0), inertia=tern_b),
        NumFrame(3, 2, 0, 0, (float(np.arctan2(v, u)), 0, 0, float(np.hypot(u, v)), 0, 0),
                 inertia=d4_b),
        NumFrame(4, 0, 0, 0, (0, 0, 0, 0.4, 1.5, 0), inertia=rock_b),
        NumFrame(5, 0, 0, 0, (float(np.arctan2(O3[1], O3[0])), 0, 0,
                              float(np.hypot(*O3)), 2.5, 0), inertia=d3_b),
        NumFrame(6, 4, 2, 0, (0, 0, 0, r_, 0, 0), inertia=ZERO),
        NumFrame(7, 5, 2, 0, (0, 0, 0, d3, 0, 0), inertia=ZERO),
    ]
    cut_p2 = NumFrame(8, 2, 0, 0, (0, 0, 0, cp, 0, 0), closes=6)
    cut_q = NumFrame(9, 3, 0, 0, (0, 0, 0, d4, 0, 0), closes=7)
    # elbows: the rocker above the line O2 P1, the dyad's joint Q to the right; solved
    # once (cut P2 first) so that both orders have the same tree
    frames = assemble(frames + [cut_p2, cut_q], [np.array([0.1, -1.2, -0.6, 0.3])])[:7]
    frames[0] = NumFrame(1, 0, 0, 1, (0, 0, 0, 0, 0.6, 0), inertia=crank_b)
    cuts = [cut_p2, cut_q] if order == "p2_first" else [cut_q, cut_p2]
    frames += [NumFrame(8 + k, f.ant, 0, 0, f.geo, f.closes) for k, f in enumerate(cuts)]
    name = "stephenson_a" if order == "p2_first" else "stephenson_b"
    first = "P2 (loop O1 P1 P2 O2), then Q" if order == "p2_first" else \
        "Q (loop O1 P1 P4 Q O3), then P2"
    header = f"""\
# Stephenson six-bar linkage (planar, two loops, one degree of freedom): the ground is a
# ternary link with pivots O1 = (0, 0), O2 = (0.4, 0), O3 = (0.27, 0.07) m; the crank O1P1
# (0.12 m, frame 1, driven); the coupler, a ternary link P1 P2 P4 (frame 2: P1P2 = 0.35 m
# along x2, P4 at 0.3 m from P1 and 0.25 m from P2; frame 3 is the joint P4); the rocker
# O2P2 (0.3 m, frame 4); the dyad P4Q (0.35 m, frame 3) and O3Q (0.3 m, frame 5). Frames 6
# and 7 are fixed on the rocker at P2 and on O3Q at Q. Two cut joints: P2 (carried by the
# coupler, closes on 6) and Q (carried by P4Q, closes on 7), listed
# {first}.
# Loop O1 P1 P2 O2 determines q2 and q4; the loop O1 P1 P4 Q O3 then q3 and q5 (it holds
# q2 as well: the loops are coupled). Reference configuration: the crank at 0.6 rad from
# x0 (theta offset of frame 1), the others solved numerically (rocker and dyad elbows up).
# Every loop closes at q = 0.
"""
    top = (f"name: {name}\ntitle: Stephenson six-bar linkage, cut frames {first}\n"
           "source: Khalil & Dombre, closed chains (two loops)\ngravity: [0, -9.81, 0]")
    comments = {1: "O1, crank (driven)", 2: "P1, coupler (ternary)", 3: "P4, link P4Q",
                4: "O2, rocker", 5: "O3, link O3Q", 6: "on the rocker at P2",
                7: "on O3Q at Q"}
    for f in frames[7:]:
        comments[f.j] = "cut P2, on the coupler" if f.closes == 6 else "cut Q, on P4Q"
    write(HERE / f"{name}.yaml", header, top, frames, comments)


if __name__ == "__main__":
    bennett("bennett_level", 0.0)
    tilt = kk(0.5, 0, 0.35, 0, 0.8, 0)
    bennett("bennett_tilted", 0.0, tilt,
            "# Tilted base: the linkage as above, its frames 1 and 3 placed by\n"
            "# Rz(0.5) Rx(0.35) Rz(0.8) times their level placement (the KK parameters of the\n"
            "# products, computed). Gravity stays along -z0.\n"
            )
    rsur()
    stephenson("p2_first")
    stephenson("q_first")
