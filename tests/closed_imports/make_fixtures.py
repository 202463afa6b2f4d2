"""Writes the URDF + loop-list fixtures of tests/test_closed_imports.py (run it to
regenerate them; the files are committed):

- ``palletizer_tree.urdf`` + ``palletizer_loops.yaml``: the palletizer of
  robots/palletizer.yaml (a six-axis arm whose upper arm is driven through a parallelogram)
  as a URDF of its equivalent tree (frames 1-9 at q = 0 as the link frames, links made of
  solid cylinders), and the loop list of its cut joint (rod-lever, revolute, 1.1 m along
  the rod's x axis, checked on the lever);
- ``rusr_tree.urdf`` + ``rusr_loops.yaml``: the spatial loop of tests/tables_loops/rsur.yaml
  (crank, ball joint, coupler, universal joint, rocker on a skew ground axis) cut at its
  ball joint instead: the tree is the crank and the rocker-universal-coupler chain, each
  link frame a Khalil-Kleinfinger frame of rsur.yaml at its closed configuration q = 0,
  the universal joint two revolute joints through a massless link, and the loop list says
  the spherical cut joint between the crank's end and the coupler, its frame given on both
  links, and ``actuated: [crank]``.

Only numpy and the reference helpers (tests/helpers/loop_reference.py) are used.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from helpers.khalil import kk  # noqa: E402
from helpers.loop_reference import LoopReference, cylinders  # noqa: E402


def rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """URDF's roll, pitch, yaw of R = Rz(y) Ry(p) Rx(r)."""
    p = float(np.arcsin(np.clip(-R[2, 0], -1, 1)))
    r = float(np.arctan2(R[2, 1], R[2, 2]))
    y = float(np.arctan2(R[1, 0], R[0, 0]))
    return r, p, y


def num(x: float) -> str:
    x = 0.0 if abs(x) < 1e-15 else float(x)
    return repr(x)


def origin(T: np.ndarray) -> str:
    r, p, y = rpy_of(T[:3, :3])
    return (f'<origin xyz="{num(T[0, 3])} {num(T[1, 3])} {num(T[2, 3])}" '
            f'rpy="{num(r)} {num(p)} {num(y)}"/>')


def inertial(p: dict | None) -> str:
    """URDF <inertial> from Khalil's parameters about the link frame's origin."""
    if p is None or p["M"] == 0:
        return ('<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" '
                'iyz="0" izz="0"/></inertial>')
    m = p["M"]
    c = np.array([p["MX"], p["MY"], p["MZ"]]) / m
    J = np.array([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                  [p["XZ"], p["YZ"], p["ZZ"]]])
    Ic = J - m * (c @ c * np.eye(3) - np.outer(c, c))
    return (f'<inertial><origin xyz="{num(c[0])} {num(c[1])} {num(c[2])}"/>'
            f'<mass value="{num(m)}"/><inertia ixx="{num(Ic[0, 0])}" ixy="{num(Ic[0, 1])}" '
            f'ixz="{num(Ic[0, 2])}" iyy="{num(Ic[1, 1])}" iyz="{num(Ic[1, 2])}" '
            f'izz="{num(Ic[2, 2])}"/></inertial>')


def urdf(name: str, links: list[tuple], comment: str) -> str:
    """links: (link, parent, joint, type, origin in the parent link's frame, inertia,
    extra joint text)."""
    out = ['<?xml version="1.0"?>', f"<!-- {comment} -->", f'<robot name="{name}">',
           '  <link name="ground"/>']
    for link, parent, joint, kind, T, p, extra in links:
        out.append(f'  <link name="{link}">{inertial(p)}</link>')
        axis = '<axis xyz="0 0 1"/>' if kind != "fixed" else ""
        out.append(f'  <joint name="{joint}" type="{kind}"><parent link="{parent}"/>'
                   f'<child link="{link}"/>{origin(T)}{axis}{extra}</joint>')
    out.append("</robot>")
    return "\n".join(out) + "\n"


def palletizer() -> None:
    ref = LoopReference.from_table(HERE.parent.parent / "robots" / "palletizer.yaml")
    g = {f.j: f.geo for f in ref.frames}
    x = [1.0, 0, 0]
    bodies = {  # solid cylinders along the links, each (A, B, mass, radius) in its frame
        1: [([0, 0, -0.3], [0, 0, 0], 20.0, 0.15)],
        2: [([0, 0, 0], [0.3, 0, 0], 3.0, 0.04)],
        3: [([0, 0, 0], [1.1, 0, 0], 4.0, 0.03)],
        4: [([0, 0, 0], [1.1, 0, 0], 12.0, 0.07)],
        5: [([0, 0, 0], [0.2, 0, 0], 6.0, 0.06), ([0.2, 0, 0], [0.2, -1.2, 0], 8.0, 0.05)],
        7: [([0, 0, 0], [0, 0, 0.1], 1.5, 0.04)],
        8: [([0, 0, 0], [0, 0.1, 0], 1.0, 0.035)],
        9: [([0, 0, 0], [0, 0, 0.08], 0.5, 0.03)],
    }
    names = {1: "turret", 2: "crank", 3: "rod", 4: "lower_arm", 5: "upper_arm", 6: "lever",
             7: "wrist1", 8: "wrist2", 9: "flange"}
    effort = '<limit effort="{e}" velocity="2.0" lower="{lo}" upper="{hi}"/>'
    links = []
    for j in range(1, 10):
        f = ref.by_j[j]
        parent = "ground" if f.ant == 0 else names[f.ant]
        T = kk(*g[j])
        p = cylinders(bodies[j]) if j in bodies else None
        if f.sigma == 2:
            links.append((names[j], parent, f"{names[j]}_fixed", "fixed", T, p, ""))
            continue
        lim = {2: (-0.7, 0.7), 4: (-0.7, 0.7)}.get(j, (-3.0, 3.0))
        e = 0 if f.mu == 0 else 100  # the motors' effort limits; 0: none (passive)
        links.append((names[j], parent, f"j{j}", "revolute", T, p,
                      effort.format(e=e, lo=lim[0], hi=lim[1])))
    del x
    (HERE / "palletizer_tree.urdf").write_text(urdf(
        "palletizer_tree", links, "the palletizer's equivalent tree (robots/palletizer.yaml,"
        " frames 1-9 at q = 0), written by tests/closed_imports/make_fixtures.py; the "
        "rod-lever joint that closes its parallelogram is in palletizer_loops.yaml"))
    cut = kk(*g[10])  # the cut frame in the rod's frame, its joint at 0
    (HERE / "palletizer_loops.yaml").write_text(
        "# The joint that closes the palletizer's parallelogram (palletizer_tree.urdf): the\n"
        "# rod-lever joint, 1.1 m along the rod, on the lever's frame when every joint is 0.\n"
        "loops:\n"
        "  - joint: rod_lever\n"
        "    type: revolute\n"
        "    parent: rod\n"
        "    child: lever\n"
        f"    origin: {{xyz: [{num(cut[0, 3])}, {num(cut[1, 3])}, {num(cut[2, 3])}]}}\n"
        "    child_origin: {xyz: [0, 0, 0]}\n"
        "    axis: [0, 0, 1]\n")


def rusr() -> None:
    ref = LoopReference.from_table(HERE.parent / "tables_loops" / "rsur.yaml")
    T = ref.transforms(np.zeros(ref.n))
    inert = ref.inertia
    inv = np.linalg.inv

    def moved(p: dict, A: np.ndarray, B: np.ndarray) -> dict:
        """Khalil's parameters of a body given in frame A (world pose), in frame B."""
        m = p["M"]
        M = inv(B) @ A
        R, t = M[:3, :3], M[:3, 3]
        c_a = np.array([p["MX"], p["MY"], p["MZ"]]) / m
        J = np.array([[p["XX"], p["XY"], p["XZ"]], [p["XY"], p["YY"], p["YZ"]],
                      [p["XZ"], p["YZ"], p["ZZ"]]])
        Ic = J - m * (c_a @ c_a * np.eye(3) - np.outer(c_a, c_a))
        c = R @ c_a + t
        Jb = R @ Ic @ R.T + m * (c @ c * np.eye(3) - np.outer(c, c))
        return dict(XX=Jb[0, 0], XY=Jb[0, 1], XZ=Jb[0, 2], YY=Jb[1, 1], YZ=Jb[1, 2],
                    ZZ=Jb[2, 2], MX=m * c[0], MY=m * c[1], MZ=m * c[2], M=m)

    links = [
        ("crank", "ground", "crank", "continuous", T[1], inert[1], ""),
        ("rocker", "ground", "rocker", "continuous", T[7], moved(inert[6], T[6], T[7]), ""),
        ("u_mid", "rocker", "u2", "continuous", inv(T[7]) @ T[6], None, ""),
        ("coupler", "u_mid", "u1", "continuous", inv(T[6]) @ T[5],
         moved(inert[4], T[4], T[5]), ""),
    ]
    (HERE / "rusr_tree.urdf").write_text(urdf(
        "rusr_tree", links, "the spatial R-S-U-R loop of tests/tables_loops/rsur.yaml at "
        "its closed configuration q = 0, cut at its ball joint (rusr_loops.yaml); written "
        "by tests/closed_imports/make_fixtures.py"))
    a = inv(T[1]) @ T[4]
    b = inv(T[5]) @ T[4]
    ra, rb = rpy_of(a[:3, :3]), rpy_of(b[:3, :3])

    def v(xs):
        return "[" + ", ".join(num(x) for x in xs) + "]"

    (HERE / "rusr_loops.yaml").write_text(
        "# The ball joint of the R-S-U-R loop (rusr_tree.urdf): between the crank's end and\n"
        "# the coupler, its frame given on both (they coincide when every joint is 0).\n"
        "loops:\n"
        "  - joint: ball\n"
        "    type: spherical\n"
        "    parent: crank\n"
        "    child: coupler\n"
        f"    origin: {{xyz: {v(a[:3, 3])}, rpy: {v(ra)}}}\n"
        f"    child_origin: {{xyz: {v(b[:3, 3])}, rpy: {v(rb)}}}\n"
        "actuated: [crank]\n")


if __name__ == "__main__":
    palletizer()
    rusr()
