"""The bundled parallel-robot tables (``robots/delta.yaml``, ``planar3rrr.yaml``,
``hexapod.yaml``) written from the physical descriptions of :mod:`helpers.parallel_reference`
in symgen's parallel-robot form ("form B"): a chain of massless passive virtual joints from
frame 0 to the platform frame P whose joint coordinates are the platform's operational
coordinates, the platform's body on P, and every leg a branch from the base whose cut frame
closes on a frame K_i fixed on P at the leg's attachment.

The legs' frames (parameters, offsets, bodies) are the reference's own equivalent-tree legs
(every leg laid out as its legs 1.. are: the last joint on the platform is the cut joint);
the virtual chain and P are laid out here; each K_i is placed where the leg's cut frame is at
the reference pose. ``python -m helpers.parallel_tables ../robots`` (from tests/) writes them;
``tests/test_parallel.py`` checks that the committed tables are these.

Virtual chains (x = the joint coordinates, offsets included):
- Delta: three prismatic joints along x0, y0, z0 (each Rz(pi/2) Rx(pi/2) from the previous
  one, so that the third frame has the axes of frame 0): x = (p_x, p_y, p_z);
- 3-RRR: prismatic along x0 and y0, revolute about z0: x = (p_x, p_y, phi);
- hexapod: prismatic along x0, y0, z0, then revolute about z, y, x: x = (p, psi, theta,
  phi) with R = Rz(psi) Ry(theta) Rx(phi) (the reference's rpy(phi, theta, psi)).
"""

from __future__ import annotations

import numpy as np

from .khalil import kk
from .loop_reference import clean, fmt, kk_of
from .parallel_reference import PI, ZERO, Delta, GoughStewart, Planar3RRR

XYZ = [dict(sigma=1, gamma=PI / 2, alpha=PI / 2)] * 3  # prismatic along x0, y0, z0
# the hexapod's actuators: a stroke of 0.25 m either way of the home length
LIMITS = {("hexapod", 1, 1): (-0.25, 0.25)}


def _virtual(kind: str) -> list[dict]:
    if kind == "delta":
        return list(XYZ)
    if kind == "rrr3":
        return XYZ[:2] + [dict(sigma=0, gamma=PI / 2, alpha=PI / 2)]
    return list(XYZ) + [dict(sigma=0), dict(sigma=0, alpha=-PI / 2),
                        dict(sigma=0, gamma=PI / 2, alpha=PI / 2)]


def _pose(rob, x):
    """Platform pose (4x4) of the reference's pose x, and the virtual joints' coordinates."""
    T = np.eye(4)
    if isinstance(rob, Delta):
        T[:3, 3] = x
        return T, list(x)
    if isinstance(rob, Planar3RRR):
        c, s = np.cos(x[2]), np.sin(x[2])
        T[:2, :2] = [[c, -s], [s, c]]
        T[:2, 3] = x[:2]
        return T, list(x)
    p, R = x
    T[:3, :3], T[:3, 3] = R, p
    psi = np.arctan2(R[1, 0], R[0, 0])
    theta = np.arcsin(-R[2, 0])
    phi = np.arctan2(R[2, 1], R[2, 2])
    return T, list(p) + [psi, theta, phi]


def _leg_specs(rob):
    """Per leg: the reference's frames of that leg up to the cut (leg 0, which carries the
    platform in the reference's tree, cut where legs 1.. are) and its cut frame's spec (leg
    0's as leg 1's: the same parameters after the last tree joint)."""
    n = len(rob.legs[1])
    return [([rob.spec(j) for j in leg[:n]], rob.spec(rob.cuts[max(i, 1)]))
            for i, leg in enumerate(rob.legs)]


def build(rob) -> dict:
    """The form-B table of a reference robot, as a list of frame dicts (numbers)."""
    kind = rob.name
    virt = _virtual(kind)
    T_P, xcoord = _pose(rob, rob.x_ref)
    frames = []

    def add(**kw):
        kw["j"] = len(frames) + 1
        frames.append(kw)
        return kw["j"]

    # the virtual chain: its joint coordinates at the reference are x_ref
    ant = 0
    T = np.eye(4)
    for k, v in enumerate(virt):
        g, a = v.get("gamma", 0.0), v.get("alpha", 0.0)
        off = xcoord[k]
        j = add(ant=ant, sigma=v["sigma"], mu=0, gamma=g, alpha=a, d=0.0,
                theta=off if v["sigma"] == 0 else 0.0, r=off if v["sigma"] == 1 else 0.0,
                offset=off, inertia=dict(ZERO, FS=0.0, FV=0.0), label=f"virtual x{k + 1}")
        T = T @ kk(g, 0, a, 0, off if v["sigma"] == 0 else 0, off if v["sigma"] == 1 else 0)
        ant = j
    P_in_last = np.linalg.inv(T) @ T_P
    plat = rob.spec(rob.platform).inertia
    P = add(ant=ant, sigma=2, geo=kk_of(P_in_last), inertia=dict(plat), label="platform P")
    # the legs (their frames after the K frames), laid out at the reference pose
    legs = _leg_specs(rob)
    K = [add(ant=P, sigma=2, geo=None, inertia=dict(ZERO), label=f"K_{i} on P")
         for i in range(len(legs))]
    leg_frames, cut_specs = [], []
    T0 = {0: np.eye(4)}
    for specs, cut in legs:
        ids = {}
        prev = 0
        for s in specs:
            kw = dict(ant=prev, sigma=s.sigma, mu=s.mu, gamma=s.gamma, b=s.b, alpha=s.alpha,
                      d=s.d, theta=s.theta, r=s.r, offset=s.theta if s.sigma == 0 else s.r,
                      inertia=dict(s.inertia, FS=0.0, FV=0.0), label=s.label,
                      limits=LIMITS.get((kind, s.sigma, s.mu)))
            j = add(**kw)
            ids[s.j] = j
            T0[j] = T0[prev] @ kk(s.gamma, s.b, s.alpha, s.d, s.theta, s.r)
            prev = j
        leg_frames.append(ids)
        cut_specs.append((prev, cut))
    cuts = []
    for i, (carrier, cut) in enumerate(cut_specs):
        Tc = T0[carrier] @ kk(cut.gamma, cut.b, cut.alpha, cut.d, 0.0, 0.0)
        frames[K[i] - 1]["geo"] = kk_of(np.linalg.inv(T_P) @ Tc)
        cuts.append(dict(ant=carrier, sigma=0, gamma=cut.gamma, b=cut.b, alpha=cut.alpha,
                         d=cut.d, closes=K[i], label=f"cut: leg {i} on K_{i}"))
    for c in cuts:
        add(**c)
    coords = list(range(1, len(virt) + 1))
    return {"name": {"delta": "delta", "rrr3": "planar3rrr", "hexapod": "hexapod"}[kind],
            "frames": frames, "platform": P, "coordinates": coords}


def _body(inertia: dict, joint: bool) -> str:
    keys = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")
    keys += ("IA", "FS", "FV") if joint else ()
    return "{" + ", ".join(f"{k}: {fmt(round(float(inertia.get(k, 0.0)), 12) + 0.0)}"
                           for k in keys) + "}"


def text(rob, header: str) -> str:
    tab = build(rob)
    lines = [header.rstrip(), "gravity: [0, 0, -9.81]",
             f"parallel: {{platform: {tab['platform']}, coordinates: "
             f"[{', '.join(str(c) for c in tab['coordinates'])}]}}", "frames:"]

    def plus(v):
        v = clean(v)
        return "" if v == 0 else (f" - {fmt(-v)}" if v < 0 else f" + {fmt(v)}")

    for f in tab["frames"]:
        items = [f"j: {f['j']}", f"ant: {f['ant']}"]
        if f["sigma"]:
            items.append(f"sigma: {f['sigma']}")
        if "closes" in f:
            for k in ("gamma", "b"):
                if f[k]:
                    items.append(f"{k}: {fmt(clean(f[k]))}")
            items += [f"alpha: {fmt(clean(f['alpha']))}", f"d: {fmt(clean(f['d']))}",
                      f"theta: q{f['j']}", f"closes: {f['closes']}"]
        elif f["sigma"] == 2:
            g, b, a, d, th, r = f["geo"]
            for k, v in (("gamma", g), ("b", b), ("alpha", a), ("d", d), ("theta", th),
                         ("r", r)):
                if v != 0 or k in ("alpha", "d"):
                    items.append(f"{k}: {fmt(clean(v))}")
            items.append("inertia: " + _body(f["inertia"], False))
        else:
            items.append(f"mu: {f['mu']}")
            for k in ("gamma", "b"):
                if f.get(k):
                    items.append(f"{k}: {fmt(clean(f[k]))}")
            items += [f"alpha: {fmt(clean(f['alpha']))}", f"d: {fmt(clean(f['d']))}"]
            if f["sigma"] == 0:
                items.append(f"theta: q{f['j']}{plus(f['theta'])}")
                if f.get("r"):
                    items.append(f"r: {fmt(clean(f['r']))}")
            else:
                items.append(f"r: q{f['j']}{plus(f['r'])}")
            if f.get("limits"):
                items.append(f"limits: [{fmt(f['limits'][0])}, {fmt(f['limits'][1])}]")
            items.append("inertia: " + _body(f["inertia"], True))
        lines.append("  - {" + ", ".join(items) + "}  # " + f["label"])
    return "\n".join(lines) + "\n"


HEADERS = {
    "delta": """\
# Clavel Delta robot, symgen's parallel form (README "Parallel robots"). Three legs at 0,
# 120, 240 degrees, each R-U-U: an actuated revolute joint on the base (radius 0.2 m, axis
# tangent to the base circle), an upper arm of 0.3 m, a universal joint at the elbow, a
# forearm of 0.8 m (the parallelogram modelled as one bar), a universal joint on the
# platform (radius 0.05 m); the universal joints' axes keep the platform parallel to the base.
# Frames 1-3: massless virtual prismatic joints along x0, y0, z0 whose coordinates are the
# platform centre's position (x = (px, py, pz), frame 0's axes); frame 4: the platform P
# (0.5 kg disc); frames 5-7: K_i on P at the legs' platform joints; frames 8-19: the legs
# (upper arm 0.4 kg with 5e-3 kg m^2 of rotor inertia, forearm 0.2 kg, the universal
# joints' zero-length links massless); frames 20-22: each leg's last revolute axis, the cut
# joint, closing on K_i. Every q = 0: arms horizontal, p = (0, 0, -0.6614).
# Written from tests/helpers/parallel_reference.py's Delta by tests/helpers/parallel_tables.py.
name: delta
title: Clavel Delta robot (three R-U-U legs, translational platform)
source: Clavel 1988; geometry and masses of tests/helpers/parallel_reference.py
""",
    "rrr3": """\
# Planar 3-RRR parallel robot (a horizontal stage: gravity along -z0, normal to the plane),
# symgen's parallel form (README "Parallel robots"). Three legs from base joints on a circle
# of 0.3 m at 90, 210, 330 degrees, each an actuated revolute joint, a proximal link of
# 0.2 m (0.5 kg, 2e-3 kg m^2 of rotor inertia), a passive elbow, a distal link of 0.2 m
# (0.3 kg) and a revolute joint on the platform (radius 0.06 m, 0.4 kg). Frames 1-3:
# massless virtual joints, prismatic along x0 and y0 and revolute about z0: x = (px, py,
# phi); frame 4: the platform P; frames 5-7: K_i on P at the platform joints; frames 8-13:
# the legs; frames 14-16: the platform joints (the cut joints) closing on K_i. Every q = 0:
# the platform centred, phi = 0, every elbow on the same side.
# Written from tests/helpers/parallel_reference.py's Planar3RRR by
# tests/helpers/parallel_tables.py.
name: planar3rrr
title: Planar 3-RRR parallel robot
source: Gosselin and Angeles 1990; geometry and masses of tests/helpers/parallel_reference.py
""",
    "hexapod": """\
# 6-UPS Gough-Stewart platform, symgen's parallel form (README "Parallel robots"). Six legs,
# each a universal joint on the base (radius 0.6 m at -12, 12, 108, 132, 228, 252 degrees),
# an actuated prismatic joint along the leg (a stroke of +-0.25 m about its home length,
# 0.84 m) and a spherical joint on the platform (radius 0.35 m at -48, 48, 72, 168, 192, 288
# degrees). Frames 1-6: massless virtual joints, prismatic along x0, y0, z0 then revolute
# about z, y, x: x = (px, py, pz, psi, theta, phi), the platform centre and
# R = Rz(psi) Ry(theta) Rx(phi); frame 7: the platform P (15 kg disc); frames 8-13: K_i on P
# at the spherical joints; frames 14-43: the legs (cylinder 2 kg on the universal joint's
# second link, rod 1 kg on the prismatic joint, the zero-length links massless), the
# spherical joint's first two axes in the leg; frames 44-49: its third
# axis, the cut joint, closing on K_i. Every q = 0: p = (0, 0, 0.75), R = I.
# Written from tests/helpers/parallel_reference.py's GoughStewart by
# tests/helpers/parallel_tables.py.
name: hexapod
title: 6-UPS Gough-Stewart platform
source: Gough 1956, Stewart 1965; geometry and masses of tests/helpers/parallel_reference.py
""",
}


def tables() -> dict[str, str]:
    """Table name -> the text of its bundled table."""
    out = {}
    for cls in (Delta, Planar3RRR, GoughStewart):
        rob = cls()
        out[build(rob)["name"]] = text(rob, HEADERS[rob.name])
    return out


if __name__ == "__main__":
    import sys

    for name, body in tables().items():
        if len(sys.argv) > 1:
            with open(f"{sys.argv[1]}/{name}.yaml", "w") as fh:
                fh.write(body)
        else:
            print(body)
