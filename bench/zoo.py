"""The URDF zoo: every serial chain we could find in example-robot-data, imported, built
(every model, C and Python), compiled (strict C99, gcc and clang) and compared with
Pinocchio on the URDF itself.

    python bench/zoo.py [--only NAME,...] [--samples 20] [--markdown]

Pinocchio's reference is built from the URDF as symgen reads it (`symgen.formats.urdf.as_read`:
the angles an author rounded, 1.5708 for pi/2, read as the exact multiple); the column
"rounded" gives how far that moves the tool from the file's literal numbers (0 when no
angle was rounded). Errors: kinematics = tool pose and tool Jacobian (absolute), dynamics
= idm (URDF damping and friction), inertia, gravity, ddm, relative to each output's size,
for the generated Python and the generated C.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import re
import site
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

# name: (URDF below example-robot-data's robots/, base link or None for the root, tip link)
ZOO = {
    "ur3": ("ur_description/urdf/ur3_robot.urdf", None, "tool0"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", None, "tool0"),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", None, "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", None, "link_eef"),
    "z1": ("z1_description/urdf/z1.urdf", None, "gripperMover"),
    "kinova": ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector"),
    "so100": ("so_arm_description/urdf/so100.urdf", None, "jaw"),
    "so101": ("so_arm_description/urdf/so101.urdf", None, "gripper_frame_link"),
    "baxter_right": ("baxter_description/urdf/baxter.urdf", "right_arm_mount", "right_gripper"),
    "baxter_left": ("baxter_description/urdf/baxter.urdf", "left_arm_mount", "left_gripper"),
    "talos_left_arm": ("talos_data/robots/talos_left_arm.urdf", None, "arm_left_7_link"),
    "tiago_arm": ("tiago_description/robots/tiago.urdf", "torso_lift_link", "arm_tool_link"),
    "pr2_right_arm": ("pr2_description/urdf/pr2.urdf", "torso_lift_link",
                      "r_gripper_tool_frame"),
    "icub_left_leg": ("icub_description/robots/icub_reduced.urdf", None, "l_sole"),
    "icub_right_arm": ("icub_description/robots/icub_reduced.urdf", "chest", "r_hand_dh_frame"),
    "romeo_left_leg": ("romeo_description/urdf/romeo_small.urdf", None, "l_sole"),
    "g1_left_leg": ("g1_description/urdf/g1_29dof_rev_1_0.urdf", None, "left_ankle_roll_link"),
    "g1_right_arm": ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "torso_link",
                     "right_rubber_hand"),
    "allegro_index": ("allegro_hand_description/urdf/allegro_right_hand.urdf", None,
                      "link_3.0_tip"),
    "allegro_thumb": ("allegro_hand_description/urdf/allegro_right_hand.urdf", None,
                      "link_15.0_tip"),
    "solo12_fl": ("solo_description/robots/solo12.urdf", None, "FL_FOOT"),
    "anymal_lf": ("anymal_c_simple_description/urdf/anymal.urdf", None, "LF_FOOT"),
    "go1_fr": ("go1_description/urdf/go1.urdf", None, "FR_foot"),
    "b1z1_arm": ("b1_description/urdf/b1-z1.urdf", "link00", "gripperMover"),
    "double_pendulum": ("double_pendulum_description/urdf/double_pendulum.urdf", None,
                        "link2"),
    "twodofs": ("asr_twodof_description/urdf/TwoDofs.urdf", None, "Tip"),
    "finger_edu": ("finger_edu_description/robots/finger_edu.urdf", None, "finger_tip_link"),
}
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O1"]


def erd_root() -> Path:
    for base in site.getsitepackages():
        p = Path(base) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if p.is_dir():
            return p
    raise SystemExit("example-robot-data is not installed (pip install example-robot-data)")


def _load_generated(folder: Path, name: str):
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"zoo_{name}", folder / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class _C:
    """The generated C functions that take and return double arrays only."""

    def __init__(self, so: Path, name: str):
        self.lib, self.name = ctypes.CDLL(str(so)), name

    def __call__(self, fn: str, out_size: int, *inputs):
        f = getattr(self.lib, f"{self.name}_{fn}")
        dbl = ctypes.POINTER(ctypes.c_double)
        bufs = [np.ascontiguousarray(x, dtype=float) for x in inputs]
        out = np.zeros(out_size)
        f(*[b.ctypes.data_as(dbl) for b in bufs], out.ctypes.data_as(dbl))
        return out


def check(name: str, erd: Path, samples: int, work: Path) -> dict:
    import pinocchio as pin

    from symgen.codegen import build as codegen
    from symgen.description import table
    from symgen.formats import urdf
    from symgen.formats.urdf.chain import to_yaml

    rel, base, tip = ZOO[name]
    path = erd / rel
    row = {"robot": name, "urdf": rel.split("/")[-1]}
    t0 = time.perf_counter()
    data, warnings = urdf.import_chain(path, base, tip, name)
    text = to_yaml(data, warnings)
    robot = table.loads(text, f"{name}.yaml")
    row["import_s"] = time.perf_counter() - t0
    row["joints"] = robot.dof
    row["rounded_m"] = next((float(m.group(1)) for w in warnings for m in
                             [re.search(r"literal numbers by up to ([0-9.e+-]+) m", w)] if m),
                            0.0)
    t0 = time.perf_counter()
    jobs = os.cpu_count() or 1  # as symgen build does: printed in the build's workers
    built = codegen.build_models(robot, jobs=jobs, printing=(codegen.LANGUAGES, "double"))
    files = codegen.render(robot, built)
    row["build_s"] = time.perf_counter() - t0
    folder = work / name
    folder.mkdir(parents=True)
    for fname, body in files.items():
        (folder / fname).write_text(body)
    row["c"] = "ok"
    for cc in ("gcc", "clang"):
        proc = subprocess.run([cc, *CFLAGS, "-shared", "-fPIC", "-o", str(folder / f"{cc}.so"),
                               str(folder / f"{name}.c"), "-lm"], capture_output=True,
                              text=True)
        if proc.returncode:
            row["c"] = f"{cc} fails"
    py = _load_generated(folder, name)
    clib = _C(folder / "gcc.so", name) if row["c"] == "ok" else None
    # Pinocchio on the URDF as read, joints off the chain locked at 0
    ref_urdf = folder / "as_read.urdf"
    ref_urdf.write_text(urdf.as_read(path))
    # the full model with the joints off the chain held at their neutral position and still
    # (Pinocchio's buildReducedModel trips on URDFs that give a joint and a link one name):
    # the chain's torques, mass matrix block and gravity are those of the locked robot
    model = pin.buildModelFromUrdf(str(ref_urdf))
    chain = [f.label for f in robot.frames]
    jids = [model.getJointId(n) for n in chain]
    assert all(j < model.njoints for j in jids), "joint names"
    iv = [model.joints[j].idx_v for j in jids]
    pdata = model.createData()
    fid = model.getFrameId(tip, pin.FrameType.BODY) if model.existFrame(
        tip, pin.FrameType.BODY) else model.getFrameId(tip)
    bid = None
    if base:
        bid = model.getFrameId(base, pin.FrameType.BODY) if model.existFrame(
            base, pin.FrameType.BODY) else model.getFrameId(base)
    Z = np.array(robot.Z, dtype=float)
    RZ = np.kron(np.eye(2), Z[:3, :3])
    fv = np.array([float(f.inertia["FV"]) for f in robot.frames])
    fs = np.array([float(f.inertia["FS"]) for f in robot.frames])
    n = robot.dof
    rng = np.random.default_rng(0)
    kin = dyn = c_err = 0.0

    def config(q):
        out = pin.neutral(model)
        for j, v in zip(jids, q):
            k = model.joints[j].idx_q
            if model.joints[j].nq == 2:  # continuous: (cos, sin)
                out[k], out[k + 1] = np.cos(v), np.sin(v)
            else:
                out[k] = v
        return out

    def vel(x):
        out = np.zeros(model.nv)
        out[iv] = x
        return out

    def rel_err(a, b):
        return float(np.abs(np.asarray(a) - b).max() / max(1.0, np.abs(b).max()))

    for _ in range(samples):
        q = rng.uniform(-np.pi, np.pi, n)
        for k, f in enumerate(robot.frames):
            if f.sigma == 1:
                q[k] = rng.uniform(*(f.limits or (-0.1, 0.1)))
        qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)
        tau_in = rng.uniform(-5, 5, n)
        qp = config(q)
        pin.framesForwardKinematics(model, pdata, qp)
        B = pdata.oMf[bid].homogeneous if bid is not None else np.eye(4)
        T_ref = np.linalg.inv(B) @ pdata.oMf[fid].homogeneous
        pin.computeJointJacobians(model, pdata, qp)
        J_ref = np.kron(np.eye(2), B[:3, :3].T) @ pin.getFrameJacobian(
            model, pdata, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, iv]
        fric = fs * np.sign(qd) + fv * qd
        tau_ref = pin.rnea(model, pdata, qp, vel(qd), vel(qdd))[iv] + fric
        M = pin.crba(model, pdata, qp)
        M = (np.triu(M) + np.triu(M, 1).T)[np.ix_(iv, iv)]
        g_ref = pin.computeGeneralizedGravity(model, pdata, qp)[iv]
        h_ref = pin.rnea(model, pdata, qp, vel(qd), np.zeros(model.nv))[iv]
        qdd_ref = np.linalg.solve(M, tau_in - fric - h_ref)
        kin = max(kin, float(np.abs(py.dgm(q) - T_ref).max()),
                  float(np.abs(RZ @ np.reshape(py.jacobian_tool(q), (6, n)) - J_ref).max()))
        dyn = max(dyn, rel_err(py.idm(q, qd, qdd), tau_ref), rel_err(py.inertia(q), M),
                  rel_err(py.gravity(q), g_ref), rel_err(py.ddm(q, qd, tau_in), qdd_ref))
        if clib is not None:
            c_err = max(c_err, float(np.abs(clib("dgm", 16, q).reshape(4, 4) - T_ref).max()),
                        rel_err(clib("idm", n, q, qd, qdd), tau_ref),
                        rel_err(clib("inertia", n * n, q).reshape(n, n), M))
    row.update(kin=kin, dyn=dyn, c_err=c_err)
    row["green"] = row["c"] == "ok" and kin <= 1e-11 and dyn <= 1e-10 and c_err <= 1e-10
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default=None, help="comma-separated names")
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args(argv)
    names = args.only.split(",") if args.only else list(ZOO)
    erd = erd_root()
    rows = []
    with tempfile.TemporaryDirectory(prefix="symgen-zoo-") as tmp:
        for name in names:
            try:
                rows.append(check(name, erd, args.samples, Path(tmp)))
            except Exception as exc:  # a row per robot, whatever happens
                rows.append({"robot": name, "error": f"{type(exc).__name__}: {exc}"[:160]})
            r = rows[-1]
            print(f"{name}: " + (r["error"] if "error" in r else
                                 f"{r['joints']} joints, build {r['build_s']:.1f} s, "
                                 f"kin {r['kin']:.1e}, dyn {r['dyn']:.1e}, C {r['c']} "
                                 f"{r['c_err']:.1e}, rounded {r['rounded_m']:.1e} m"),
                  file=sys.stderr, flush=True)
    head = ("| robot | URDF | joints | build (s) | kinematics | dynamics | C (gcc, clang) "
            "| C error | rounded angles (m) |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['robot']} | | | | | | {r['error']} | | |")
            continue
        lines.append(f"| {r['robot']} | {r['urdf']} | {r['joints']} | {r['build_s']:.1f} | "
                     f"{r['kin']:.0e} | {r['dyn']:.0e} | {r['c']} | {r['c_err']:.0e} | "
                     f"{r['rounded_m']:.0e} |")
    print("\n".join(lines))
    bad = [r["robot"] for r in rows if not r.get("green")]
    print(f"\n{len(rows) - len(bad)} of {len(rows)} green" + (f"; not: {', '.join(bad)}"
                                                             if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
