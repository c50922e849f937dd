"""Any leg from a URDF, through Pinocchio (PyPI ``pin``; the ``urdf`` extra): its joints, links
and inertias, its dynamics M(q), C(q, q̇), g(q), and Pinocchio's joint-torque regressor.

Only the joints named (or every actuated joint) stay free: the others are locked at zero, so a
humanoid's URDF gives one leg fixed at its pelvis. Pinocchio's model, not ours, is the reference
the generic regressor is tested against.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.models.parameter_schema import regular_file_problem

PARAMETERS_PER_BODY = 10  # m, m·c (3), the inertia about the joint frame's origin (6)
BODY_PARAMETER_NAMES = ("m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")


def pinocchio():
    """The ``pinocchio`` module, or a one-line error naming the install that provides it."""
    try:
        import pinocchio as pin  # pyright: ignore[reportMissingImports]
    except ImportError:
        raise AdaptLegError(
            "legs from a URDF need Pinocchio: pip install 'adaptleg[urdf]'") from None
    return pin


class UrdfLeg:
    """A leg of ``n`` joints (Pinocchio's fixed-base model of the URDF, the other joints locked)."""

    def __init__(self, model, name: str) -> None:
        pin = pinocchio()
        self.pin = pin
        self.model = model
        self.data = model.createData()
        self.name = name
        if model.nq != model.nv:
            raise AdaptLegError(f"{name}: joints with nq != nv (a free flyer or a continuous "
                                "joint) are not supported: lock or fix them")  # fmt: skip
        self.n = model.nv
        self.joint_names = tuple(model.names[1:])
        self.body_count = model.njoints - 1
        _check_physical(self)

    @classmethod
    def from_urdf(cls, path: str | Path, joints: list[str] | None = None,
                  name: str | None = None) -> UrdfLeg:
        """The URDF at ``path`` with only ``joints`` free (default: all its movable joints);
        ``name`` defaults to the file's stem."""
        pin = pinocchio()
        path = Path(path)
        if not path.exists():  # (the URDF parser would print its own lines first)
            raise AdaptLegError(f"{path}: no such URDF file")
        problem = regular_file_problem(path)  # (and block on a FIFO)
        if problem:
            raise AdaptLegError(f"{path}: {problem}")
        with _native_stderr() as printed:  # urdfdom prints its errors itself, on fd 2
            try:
                full = pin.buildModelFromUrdf(str(path))
            except (OSError, ValueError, RuntimeError) as exc:
                failure: Exception | None = exc
            else:
                failure = None
        said = [line.strip().removeprefix("Error:").strip()
                for line in printed.getvalue().splitlines() if line.startswith("Error:")]
        if failure is not None or said:  # urdfdom goes on past a bad inertial: a massless link
            reason = said[0] if said else str(failure)
            raise AdaptLegError(f"{path}: cannot read the URDF ({reason})") from None
        if joints is not None:
            unknown = [j for j in joints if not full.existJointName(j)]
            if unknown:
                raise AdaptLegError(f"{path}: no joint {', '.join(map(repr, unknown))} (joints: "
                                    f"{', '.join(full.names[1:])})")  # fmt: skip
            locked = [full.getJointId(j) for j in full.names[1:] if j not in joints]
            full = pin.buildReducedModel(full, locked, pin.neutral(full))
        return cls(full, name or path.stem)

    # --- dynamics, from Pinocchio ---
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) [kg·m², kg·m, kg] (symmetric; rotor armature included)."""
        upper = self.pin.crba(self.model, self.data, q)
        return np.triu(upper) + np.triu(upper, 1).T

    def coriolis_matrix(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """C(q, q̇) of the Christoffel symbols (Ṁ − 2C skew-symmetric)."""
        return self.pin.computeCoriolisMatrix(self.model, self.data, q, dq).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """g(q) [N·m or N]."""
        return self.pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def torque_regressor(self, q, dq, ddq) -> np.ndarray:
        """Pinocchio's R(q, q̇, q̈): R·π = M q̈ + C q̇ + g without armature; n × 10·bodies."""
        return self.pin.computeJointTorqueRegressor(self.model, self.data, q, dq, ddq).copy()

    def inertial_parameters(self) -> np.ndarray:
        """π: per body (joint order) [m, m·c, I about the joint frame's origin] (10 each)."""
        return np.concatenate([self.model.inertias[j].toDynamicParameters()
                               for j in range(1, self.model.njoints)])  # fmt: skip

    def parameter_names(self) -> list[str]:
        """``joint.parameter`` of each entry of π (the body a joint moves)."""
        return [f"{joint}.{p}" for joint in self.joint_names for p in BODY_PARAMETER_NAMES]

    def random_state(self, rng: np.random.Generator) -> np.ndarray:
        """A q within the joints' limits (finite ones; ±π otherwise)."""
        low = np.where(np.isfinite(self.model.lowerPositionLimit),
                       self.model.lowerPositionLimit, -np.pi)  # fmt: skip
        high = np.where(np.isfinite(self.model.upperPositionLimit),
                        self.model.upperPositionLimit, np.pi)  # fmt: skip
        return rng.uniform(low, high)


def shipped_leg(name: str) -> Path:
    """A file of the legs adaptleg ships (``adaptleg/data/legs``), by name: ``thor_6dof.urdf``."""
    from importlib import resources

    return Path(str(resources.files("adaptleg.data").joinpath("legs").joinpath(name)))


def example_robot_data_urdf(relative: str) -> Path:
    """A URDF of the ``example-robot-data`` package (its robots directory), loaded by path, not
    copied here: e.g. ``talos_data/robots/talos_reduced.urdf``."""
    import sysconfig

    roots = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    for root in roots:
        path = Path(root) / "cmeel.prefix" / "share" / "example-robot-data" / "robots" / relative
        if path.exists():
            return path
    raise AdaptLegError(f"example-robot-data's {relative} not found: pip install "
                        "'adaptleg[urdf]' (it ships example-robot-data)")  # fmt: skip


def _check_physical(leg: UrdfLeg) -> None:
    """One line for a leg no rigid body could be: no movable joint; a body's mass negative or
    not finite; its inertia about its centre of mass not positive semi-definite or breaking the
    triangle inequality (each principal moment at most the sum of the other two); a joint whose
    limits are not a range (lower above upper); or a joint that moves no mass at
    all (a zero axis, or only massless links beyond it: M(q) singular)."""
    if leg.n == 0:
        raise AdaptLegError(f"{leg.name}: no movable joint (allowed: revolute or prismatic ones)")
    limits = zip(leg.joint_names, leg.model.lowerPositionLimit, leg.model.upperPositionLimit)
    for joint, lower, upper in limits:
        if lower > upper:  # (not numbers: urdfdom refuses them, its reason is ours)
            raise AdaptLegError(f"{leg.name}: joint {joint!r} has limits lower = {lower:g}, "
                                f"upper = {upper:g} (allowed: lower <= upper)")  # fmt: skip
    for j, joint in enumerate(leg.joint_names, start=1):
        body = leg.model.inertias[j]
        where = f"{leg.name}: the body of joint {joint!r}"
        mass, inertia = float(body.mass), np.asarray(body.inertia, dtype=float)
        if not (np.isfinite(mass) and mass >= 0.0) or not np.all(np.isfinite(inertia)):
            raise AdaptLegError(f"{where}: mass {mass:g} kg, inertia {inertia.tolist()} "
                                "(allowed: finite, mass >= 0)")  # fmt: skip
        moments = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
        scale = max(float(np.max(np.abs(moments))), 1e-12)
        if moments[0] < -1e-9 * scale or moments[2] > moments[0] + moments[1] + 1e-9 * scale:
            raise AdaptLegError(f"{where}: principal moments {np.round(moments, 9).tolist()} "
                                "kg·m² (allowed: >= 0, each at most the sum of the other two)")
    mass_matrix = leg.mass_matrix(leg.pin.neutral(leg.model))
    smallest = np.linalg.eigvalsh(mass_matrix)[0]
    if not smallest > 1e-12 * max(1.0, float(np.max(np.abs(mass_matrix)))):
        raise AdaptLegError(f"{leg.name}: a joint moves no mass (M(q) singular at q = 0: a zero "
                            "axis, or only massless links beyond a joint)")


@contextlib.contextmanager
def _native_stderr() -> Iterator[io.StringIO]:
    """What compiled code writes to file descriptor 2 inside the block, captured (and given
    to the caller) instead of printed: a bad URDF is then one line, ours, naming urdfdom's
    reason."""
    printed = io.StringIO()
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with tempfile.TemporaryFile() as capture:
            os.dup2(capture.fileno(), 2)
            try:
                yield printed
            finally:
                os.dup2(saved, 2)
                capture.seek(0)
                printed.write(capture.read().decode("utf-8", errors="replace"))
    finally:
        os.close(saved)
