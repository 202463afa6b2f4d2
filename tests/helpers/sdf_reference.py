"""An independent reference for SDF imports: the model built in Pinocchio from the SDF
file the way Pinocchio's own SDF parser builds it (``pinocchio/parsers/sdf/model.hxx``,
Pinocchio 3.x: read here because the PyPI wheel of pin 4.1 is built without SDFormat,
``pin.WITH_SDFORMAT`` is False and ``buildModelsAndConstraintsFromSdf`` cannot run).

Nothing of symgen is used: the file is read with ``xml.etree`` (link poses in the model
frame, joint poses in the child link's frame, axes in the joint frame unless
``use_parent_model_frame`` / ``expressed_in="__model__"``, rpy as URDF's), and the model is
assembled from SE3 placements:

- the root link is fixed to the universe (no root joint);
- from each link, its joints in the file's order: a joint whose child has no parent yet
  (the first of the child's parents in the file's order) adds the child body with a joint
  of its type at ``pMj = (oMp)^-1 oMc cMj``, revolute about its unit axis, prismatic
  along it, ball as a spherical joint, fixed merged;
- a child with several parent joints gets one copy of its body per parent, each with the
  child's inertia divided by their number (Pinocchio's ``nParents``), the copies after the
  first on their own joints (a ball: a spherical joint) and welded to the first by a
  ``CONTACT_6D`` constraint at the child link's frame: Pinocchio's constraint models of
  the loops.

``loops=False`` builds the open tree instead (every link once, with its whole inertia, the
loop-closing joints left out): the reference for the equivalent tree. ``parallel``: pairs
of joints (a, b) whose axes an import reads as parallel (its note says which and by how
much): b's axis is then taken along a's at the file's configuration.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np


def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def pose(el) -> np.ndarray:
    T = np.eye(4)
    if el is None or not (el.text or "").strip():
        return T
    v = [float(x) for x in el.text.split()]
    T[:3, :3], T[:3, 3] = rpy(*v[3:6]), v[:3]
    return T


def inv(T):
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


class SdfReference:
    """The Pinocchio model of an SDF text (``text``: the file, or symgen's ``as_read`` of
    it for the same angles), its loop constraints, and the maps between its joints and the
    SDF's."""

    def __init__(self, text: str, root: str, loops: bool = True,
                 parallel: list[tuple[str, str]] = ()):
        import pinocchio as pin

        self.pin = pin
        top = ET.fromstring(text)
        version = tuple(int(x) for x in top.get("version").split("."))
        m = top.find("model")
        for el in m.iter("pose"):  # only the default frames are used by these files
            rel = el.get("relative_to") if version >= (1, 7) else el.get("frame")
            assert not rel, f"reference: pose relative to {rel!r} not handled"
        self.links = {}
        for el in m.findall("link"):
            inertial = el.find("inertial")
            c = pose(inertial.find("pose"))
            mass = float(inertial.find("mass").text)
            g = {k: float(inertial.find("inertia").find(k).text)
                 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
            Ic = np.array([[g["ixx"], g["ixy"], g["ixz"]], [g["ixy"], g["iyy"], g["iyz"]],
                           [g["ixz"], g["iyz"], g["izz"]]])
            self.links[el.get("name")] = dict(X=pose(el.find("pose")), mass=mass, c=c, Ic=Ic)
        self.joints = []
        for el in m.findall("joint"):
            ax = el.find("axis")
            a = np.array([0.0, 0.0, 1.0])
            if ax is not None and ax.find("xyz") is not None:
                a = np.array([float(x) for x in ax.find("xyz").text.split()])
                upm = ax.find("use_parent_model_frame")
                model_frame = (upm is not None and upm.text.strip() in ("1", "true")) or (
                    ax.find("xyz").get("expressed_in") == "__model__")
                child = self.links[el.find("child").text.strip()]
                cMj = pose(el.find("pose"))
                if model_frame:
                    a = (child["X"] @ cMj)[:3, :3].T @ a
            damping = 0.0
            if ax is not None and ax.find("dynamics") is not None and \
                    ax.find("dynamics").find("damping") is not None:
                damping = float(ax.find("dynamics").find("damping").text)
            self.joints.append(dict(name=el.get("name"), type=el.get("type"),
                                    parent=el.find("parent").text.strip(),
                                    child=el.find("child").text.strip(),
                                    cMj=pose(el.find("pose")), axis=a / np.linalg.norm(a),
                                    damping=damping))
        by_name = {j["name"]: j for j in self.joints}
        for a, b in parallel:  # joint b's axis read as parallel to joint a's (at q = 0)
            ja, jb = by_name[a], by_name[b]
            Ra = (self.links[ja["child"]]["X"] @ ja["cMj"])[:3, :3]
            Rb = (self.links[jb["child"]]["X"] @ jb["cMj"])[:3, :3]
            ua, ub = Ra @ ja["axis"], Rb @ jb["axis"]
            jb["axis"] = Rb.T @ (ua if ua @ ub > 0 else -ua)
        parents = {}
        for j in self.joints:
            parents.setdefault(j["child"], []).append(j)
        self.chain_joint = {c: js[0]["name"] for c, js in parents.items()}
        model = pin.Model()
        self.body_joint = {root: (0, np.eye(4))}  # link -> (joint id, link frame in it)
        self.joint_id, self.damping = {}, {}
        self.cuts = []  # (name, duplicate joint id, its link placement, original's)
        # depth first, as Pinocchio's parser recurses (its algorithms take each subtree's
        # joints contiguous)

        def visit(link):
            for j in [j for j in self.joints if j["parent"] == link]:
                child = j["child"]
                chain = self.chain_joint[child] == j["name"]
                if not chain and not loops:
                    continue
                nparents = len(parents[child]) if loops else 1
                L, P = self.links[child], self.links[link]
                pjid, pMl = self.body_joint[link]  # parent joint, parent link in it
                pMj = pMl @ inv(P["X"]) @ L["X"] @ j["cMj"]
                jMc = inv(j["cMj"])
                body = pin.Inertia(L["mass"] / nparents, L["c"][:3, 3],
                                L["c"][:3, :3] @ L["Ic"] @ L["c"][:3, :3].T / nparents)
                se3 = pin.SE3(pMj[:3, :3], pMj[:3, 3])
                if j["type"] == "fixed":
                    model.appendBodyToJoint(pjid, body, se3 * pin.SE3(jMc[:3, :3], jMc[:3, 3]))
                    jid, placement = pjid, pMj @ jMc
                else:
                    if j["type"] in ("revolute", "continuous"):
                        jm = pin.JointModelRevoluteUnaligned(j["axis"])
                    elif j["type"] == "prismatic":
                        jm = pin.JointModelPrismaticUnaligned(j["axis"])
                    elif j["type"] == "ball":
                        jm = pin.JointModelSpherical()
                    else:
                        raise NotImplementedError(j["type"])
                    jid = model.addJoint(pjid, jm, se3, j["name"])
                    model.appendBodyToJoint(jid, body, pin.SE3(jMc[:3, :3], jMc[:3, 3]))
                    self.joint_id[j["name"]] = jid
                    self.damping[j["name"]] = j["damping"]
                    placement = jMc
                if chain:
                    self.body_joint[child] = (jid, placement)
                    visit(child)
                else:
                    self.cuts.append((j["name"], jid, placement, child))

        visit(root)
        model.gravity.linear[:] = [0.0, 0.0, -9.81]
        self.model, self.data = model, model.createData()
        self.constraints = pin.StdVec_RigidConstraintModel()
        self.cdatas = pin.StdVec_RigidConstraintData()
        self.weld = []
        for name, jid, placement, child in self.cuts:
            cj, cpl = self.body_joint[child]
            p1 = pin.SE3(placement[:3, :3], placement[:3, 3])
            p2 = pin.SE3(cpl[:3, :3], cpl[:3, 3])
            cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_6D, model, jid, p1, cj, p2,
                                          pin.LOCAL)
            self.constraints.append(cm)
            self.cdatas.append(cm.createData())
            self.weld.append((name, jid, p1, cj, p2))
        if len(self.constraints):
            self.cdata = model.createData()
            pin.initConstraintDynamics(model, self.cdata, self.constraints, self.cdatas)

    # -- joints ---------------------------------------------------------------------------
    def q_index(self, name) -> int:
        return self.model.joints[self.joint_id[name]].idx_q

    def v_index(self, name) -> int:
        return self.model.joints[self.joint_id[name]].idx_v

    def link_pose(self, q, link: str) -> np.ndarray:
        """oM of an SDF link frame (in the root link's frame) at Pinocchio's q."""
        pin = self.pin
        d = self.model.createData()
        pin.forwardKinematics(self.model, d, q)
        jid, pl = self.body_joint[link]
        return d.oMi[jid].homogeneous @ pl

    def configuration(self, values: dict[str, float]) -> np.ndarray:
        """Pinocchio's q with the named 1-DOF joints at their values, the rest neutral."""
        q = self.pin.neutral(self.model)
        for name, v in values.items():
            q[self.q_index(name)] = v
        return q

    def close_balls(self, q) -> np.ndarray:
        """q with each loop's joint (a spherical joint, the loops' copies) set so that its
        copy's frame has the orientation of the original child link's (its centre is
        placed by the rest of the loop): the rotation from the copy's joint frame at
        neutral to the original's frame."""
        pin = self.pin
        q = np.array(q, dtype=float)
        d = self.model.createData()
        for _name, jid, p1, cj, p2 in self.weld:
            jm = self.model.joints[jid]
            if jm.nq != 4:
                continue
            pin.forwardKinematics(self.model, d, q)
            parent = self.model.parents[jid]
            o_j0 = d.oMi[parent] * self.model.jointPlacements[jid]
            target = d.oMi[cj] * p2 * p1.inverse()  # where the copy's joint frame must be
            R = o_j0.rotation.T @ target.rotation
            q[jm.idx_q:jm.idx_q + 4] = pin.Quaternion(R).coeffs()
        return q

    def constraint_residual(self, q) -> float:
        """The largest 6D weld error (log of the relative placement) of the loops."""
        pin = self.pin
        d = self.model.createData()
        pin.forwardKinematics(self.model, d, q)
        worst = 0.0
        for _name, jid, p1, cj, p2 in self.weld:
            M = (d.oMi[jid] * p1).inverse() * (d.oMi[cj] * p2)
            worst = max(worst, float(np.abs(pin.log6(M).vector).max()))
        return worst

    def constraint_jacobian(self, q) -> np.ndarray:
        pin = self.pin
        d = self.model.createData()
        pin.computeJointJacobians(self.model, d, q)
        return np.vstack([pin.getConstraintJacobian(self.model, d, cm, cm.createData())
                          for cm in self.constraints])

    def loop_velocity(self, q, v) -> np.ndarray:
        """v with the loops' copy joints' rates making the constraint velocities vanish
        (least squares)."""
        J = self.constraint_jacobian(q)
        cols = [c for _n, jid, *_ in self.weld for c in range(
            self.model.joints[jid].idx_v, self.model.joints[jid].idx_v
            + self.model.joints[jid].nv)]
        rest = [c for c in range(self.model.nv) if c not in cols]
        v = np.array(v, dtype=float)
        v[cols] = np.linalg.lstsq(J[:, cols], -J[:, rest] @ v[rest], rcond=1e-12)[0]
        return v

    def constraint_dynamics(self, q, v, tau, mu=1e-12, accuracy=1e-14, max_iter=500):
        pin = self.pin
        prox = pin.ProximalSettings(accuracy, mu, max_iter)
        a = np.array(pin.constraintDynamics(self.model, self.cdata, q, v, tau,
                                            self.constraints, self.cdatas, prox))
        return a, prox
