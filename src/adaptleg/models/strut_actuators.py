"""Ball-screw struts of a URDF leg, from a sidecar TOML: each strut between a pivot on one link
and a pivot on another, its length L(q) and its moment arms ∂L/∂q — (3.8) generalized to any
joint and any pair of links, through Pinocchio's kinematics:

    L(q) = ‖p_a(q) − p_b(q)‖,    ∂L/∂q = (p_a − p_b)ᵀ·(J_a − J_b) / L,

with p the pivots in the world and J their translation Jacobians. The force f along a strut
gives the joint torques τ = (∂L/∂q)ᵀ·f (the strut pushes the pivots apart for f > 0). For two
struts driving a joint pair (the ankle of Appendix B), the rows of their ∂L/∂q are that
mechanism's Jacobian.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from adaptleg.config import parse_toml, tomllib
from adaptleg.errors import AdaptLegError
from adaptleg.models.parameter_schema import LEAD_MM, PIVOT_MM, STROKE_MM, regular_file_problem

MIN_PIVOT_DISTANCE_M = 1e-3  # closer, a strut's ∂L/∂q = d·J/L divides by next to nothing

FIELDS = {"name": str, "joints": list, "link_a": str, "point_a_mm": list, "link_b": str,
          "point_b_mm": list, "lead_mm": float, "stroke_mm": list}  # fmt: skip


class Strut(NamedTuple):
    name: str
    joints: tuple[str, ...]  # the joints it drives (its moment arms elsewhere are zero)
    link_a: str
    point_a_m: np.ndarray
    link_b: str
    point_b_m: np.ndarray
    lead_m: float  # screw travel per motor turn
    stroke_m: tuple[float, float]  # the pivot-to-pivot length's range


def load_struts(path: str | Path) -> tuple[Strut, ...]:
    """The struts of a sidecar file, each field checked (one line per mistake)."""
    path = Path(path)
    problem = regular_file_problem(path)  # a FIFO would block, a device never end
    if problem:
        raise AdaptLegError(f"{path}: {problem}")
    try:
        document = parse_toml(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise AdaptLegError(f"{path}: cannot read the actuator file ({exc})") from None
    entries = document.get("actuator")
    if not isinstance(entries, list) or not entries:
        raise AdaptLegError(f"{path}: expected [[actuator]] tables (name, {', '.join(FIELDS)})")
    return tuple(_strut(path, k, entry) for k, entry in enumerate(entries))


def _strut(path: Path, k: int, entry: dict) -> Strut:
    where = f"{path}: actuator {k + 1} ({entry.get('name', '?')})"
    missing = [f for f in FIELDS if f not in entry]
    unknown = [f for f in entry if f not in FIELDS]
    if missing or unknown:
        raise AdaptLegError(f"{where}: missing {missing or 'nothing'}, unknown {unknown or 'none'}"
                            f"; fields: {', '.join(FIELDS)}")  # fmt: skip
    points = [np.asarray(entry[f], dtype=float) for f in ("point_a_mm", "point_b_mm")]
    if any(p.shape != (3,) or not np.all([PIVOT_MM.test(v) for v in p]) for p in points):
        raise AdaptLegError(f"{where}: point_a_mm and point_b_mm are [x, y, z] in millimetres, "
                            f"each {PIVOT_MM.allowed}")  # fmt: skip
    stroke = entry["stroke_mm"]
    if len(stroke) != 2 or not (all(STROKE_MM.test(v) for v in stroke) and stroke[0] < stroke[1]):
        raise AdaptLegError(f"{where}: stroke_mm = {stroke}: [shortest, longest], shortest < "
                            f"longest, each {STROKE_MM.allowed}")  # fmt: skip
    if not LEAD_MM.test(float(entry["lead_mm"])):
        raise AdaptLegError(f"{where}: lead_mm = {entry['lead_mm']} (allowed: {LEAD_MM.allowed})")
    return Strut(entry["name"], tuple(entry["joints"]), entry["link_a"], points[0] / 1e3,
                 entry["link_b"], points[1] / 1e3, float(entry["lead_mm"]) / 1e3,
                 (stroke[0] / 1e3, stroke[1] / 1e3))  # fmt: skip


def driven_joints(struts: tuple[Strut, ...], joint_names: Sequence[str]) -> list[int]:
    """The indices of the joints ``struts`` drive, ascending (each once)."""
    return sorted({joint_names.index(j) for s in struts for j in s.joints})


class StrutKinematics:
    """The struts on a ``UrdfLeg``: a Pinocchio frame at each pivot."""

    def __init__(self, leg, struts: tuple[Strut, ...]) -> None:
        pin, model = leg.pin, leg.model
        self.leg, self.struts = leg, struts
        self._frames: list[tuple[int, int]] = []
        for strut in struts:
            unknown = [j for j in strut.joints if j not in leg.joint_names]
            if unknown:
                raise AdaptLegError(f"actuator {strut.name}: no free joint {unknown} in "
                                    f"{leg.name} (joints: {', '.join(leg.joint_names)})")
            ids = []
            for end, (link, point) in enumerate(((strut.link_a, strut.point_a_m),
                                                 (strut.link_b, strut.point_b_m))):  # fmt: skip
                if not model.existBodyName(link):
                    raise AdaptLegError(f"actuator {strut.name}: no link {link!r} in {leg.name}")
                body = model.frames[model.getBodyId(link)]
                placement = body.placement * pin.SE3(np.eye(3), point)
                frame = pin.Frame(f"{strut.name}_pivot_{'ab'[end]}", body.parentJoint,
                                  model.getBodyId(link), placement, pin.FrameType.OP_FRAME)
                ids.append(model.addFrame(frame))
            self._frames.append((ids[0], ids[1]))
        leg.data = model.createData()  # with the new frames
        self._check_geometry()

    def _check_geometry(self) -> None:
        """Each strut over its first joint's range (``moment_arm_ranges``): its pivots never
        closer than a millimetre (coinciding, ∂L/∂q = d·J/L divides by nothing) and its moment
        arm never 0 (the strut would hold nothing there: a singular allocation)."""
        for strut, (shortest, _, low, high) in zip(self.struts, self.moment_arm_ranges(),
                                                   strict=True):  # fmt: skip
            where = f"actuator {strut.name} over {strut.joints[0]}'s range"
            if shortest < MIN_PIVOT_DISTANCE_M:
                raise AdaptLegError(f"{where}: its pivots come {1e3 * shortest:.3g} mm apart "
                                    "(allowed: pivots at least 1 mm apart at every angle)")
            if low <= 0.0 <= high:
                raise AdaptLegError(f"{where}: its moment arm reaches 0 (from {1e3 * low:.3g} "
                                    f"to {1e3 * high:.3g} mm; allowed: one sign over the range)")

    def lengths_and_moment_arms(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(L [m] per strut, ∂L/∂q [m/rad], shape (struts, n)) at q."""
        pin, model, data = self.leg.pin, self.leg.model, self.leg.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        lengths = np.empty(len(self.struts))
        arms = np.zeros((len(self.struts), self.leg.n))
        for k, (a, b) in enumerate(self._frames):
            d = data.oMf[a].translation - data.oMf[b].translation
            jac = [pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3]
                   for f in (a, b)]  # fmt: skip
            lengths[k] = np.linalg.norm(d)
            # (coinciding pivots have no direction: no moment arm, refused by _check_geometry)
            arms[k] = d @ (jac[0] - jac[1]) / lengths[k] if lengths[k] > 0.0 else np.nan
        return lengths, arms

    def moment_arm_ranges(self, samples: int = 201) -> list[tuple[float, float, float, float]]:
        """Per strut over its joints' range (the others at zero): (L min, L max, ∂L/∂q min,
        max) [m], ∂L/∂q of its first joint."""
        model = self.leg.model
        out = []
        for k, strut in enumerate(self.struts):
            j = self.leg.joint_names.index(strut.joints[0])
            grid = np.linspace(model.lowerPositionLimit[j], model.upperPositionLimit[j], samples)
            values = []
            for angle in grid:
                q = np.zeros(self.leg.n)
                q[j] = angle
                lengths, arms = self.lengths_and_moment_arms(q)
                values.append((lengths[k], arms[k, j]))
            lengths_k, arms_k = np.array(values).T
            out.append((lengths_k.min(), lengths_k.max(), arms_k.min(), arms_k.max()))
        return out
