"""Whether a link's ten numeric inertial parameters describe a physical body (the inertia
about the centre of mass positive semidefinite, with principal moments obeying the triangle
inequalities)."""

from __future__ import annotations

from .checker import Checker
from .yamlnodes import Located

# Tolerance of the checks, times max(1, largest inertia entry or first moment): rounding of
# the parallel-axis transfer of published numbers, not a physical margin.
TOLERANCE = 1e-9


def inertia_defect(Ic, scale: float = 1.0) -> tuple[str, list[float]] | None:
    """What makes a 3x3 inertia about the centre of mass unphysical, with its principal
    moments (ascending): ``"not positive semidefinite"`` (a negative moment: some rotation
    would have negative kinetic energy), ``"triangle"`` (the largest moment exceeds the sum
    of the other two: no distribution of mass has it, though the kinetic energy stays
    positive), or None. ``scale`` sets the tolerance (TOLERANCE times it)."""
    import numpy as np

    lam = np.linalg.eigvalsh(np.asarray(Ic, dtype=float))
    tol = TOLERANCE * scale
    if lam[0] < -tol:
        return "not positive semidefinite", [float(x) for x in lam]
    if lam[2] > lam[0] + lam[1] + tol:
        return "triangle", [float(x) for x in lam]
    return None


def describe_defect(kind: str, lam) -> str:
    """The sentence of a defect found by :func:`inertia_defect`."""
    text = ", ".join(f"{x:.6g}" for x in lam)
    if kind == "triangle":
        return (f"inertia about the centre of mass violates the triangle inequality: principal "
                f"moments {text} (kg m^2), the largest exceeds the sum of the other two")
    return (f"inertia about the centre of mass is not positive semidefinite: principal "
            f"moments {text} (kg m^2)")


def body_defect(inertia: dict) -> tuple[str, list[float]] | None:
    """:func:`inertia_defect` of a body given by Khalil's ten numeric parameters (inertia
    about O_j, first moments MS, mass; a mapping of numbers), with check_physical's
    tolerance; None for a massless body."""
    import numpy as np

    v = {k: float(inertia[k]) for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ",
                                        "M")}
    J = np.array([[v["XX"], v["XY"], v["XZ"]], [v["XY"], v["YY"], v["YZ"]],
                  [v["XZ"], v["YZ"], v["ZZ"]]])
    ms = np.array([v["MX"], v["MY"], v["MZ"]])
    if v["M"] == 0:
        return None
    scale = max(1.0, float(np.abs(J).max()), float(np.abs(ms).max()))
    return inertia_defect(J - (ms @ ms * np.eye(3) - np.outer(ms, ms)) / v["M"], scale)


def check_physical(ck: Checker, node: Located, fld: str, inertia: dict,
                   lenient: bool = False) -> None:
    """A link that exists: its inertia about the centre of mass, I_c = J_O - (|MS|^2 I -
    MS MS^T)/M from the table's J_O (about O_j) and first moments MS, must be positive
    semidefinite with principal moments obeying the triangle inequalities (each at most
    the sum of the other two), and a massless link can have neither inertia nor first
    moments. Checked when every one of the ten parameters is a number. ``lenient`` (the
    frame key ``inertia_check: warn``, written by import-urdf for a vendor's numbers): the
    triangle inequality is a warning, not an error; positive semidefiniteness stays
    required (the mass matrix depends on it)."""
    import numpy as np

    keys = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")
    if not all(inertia[k].is_number for k in keys):
        return
    v = {k: float(inertia[k]) for k in keys}
    J = np.array([[v["XX"], v["XY"], v["XZ"]], [v["XY"], v["YY"], v["YZ"]],
                  [v["XZ"], v["YZ"], v["ZZ"]]])
    ms = np.array([v["MX"], v["MY"], v["MZ"]])
    if v["M"] == 0:
        # published tables give only what a model uses (PUMA 560 link 1: ZZ1 alone): not a
        # physical body, but a valid model; said, not refused
        if np.abs(J).max() > 0 or np.abs(ms).max() > 0:
            ck.warn(node, fld, "warning: mass 0 with inertia or first moments is not a "
                    "physical body (fine when only the parameters the model uses are known)")
        return
    defect = body_defect(v)
    if defect is None:
        return
    kind, lam = defect
    if kind == "triangle" and lenient:
        ck.warn(node, fld, f"warning: {describe_defect(kind, lam)}; kept as given "
                "(inertia_check: warn)")
    elif kind == "triangle":
        ck.error(node, fld, describe_defect(kind, lam))
    else:
        ck.error(node, fld, f"{describe_defect(kind, lam)}; the table gives it about O_j, "
                 "with the first moments MS = M S_j")
