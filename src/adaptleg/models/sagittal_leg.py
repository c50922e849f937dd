"""``SagittalLeg``: the public face of the sagittal 2-DOF leg model (chapter 3).

A thin, checked wrapper over the compiled kernels of ``sagittal_dynamics`` and ``regressor``:
arguments are converted to float arrays of shape (2,) and rejected, with a one-line
``InvalidInputError``, when their shape is wrong or a value is not finite. Hot loops (the simulator,
the controllers) call the kernels directly with ``leg.parameters``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptleg.errors import InvalidInputError
from adaptleg.models import regressor as _regressor
from adaptleg.models import sagittal_dynamics as _dyn
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.parameters import JointRange, LegDescription, SagittalParameters
from adaptleg.models.payload import thigh_with_hip_payload


def as_vector2(name: str, value) -> np.ndarray:
    """``value`` as a finite float array of shape (2,), or a one-line ``InvalidInputError``."""
    array = np.asarray(value, dtype=float)
    if array.shape != (2,):
        raise InvalidInputError(f"{name}: expected shape (2,), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidInputError(f"{name}: non-finite value in {array.tolist()}")
    return array


MAX_PAYLOAD_KG = 500.0  # far above any leg's rating: a larger value is a unit mistake


def _payload(payload_kg) -> float:
    """A payload [kg]: a real number from 0 to ``MAX_PAYLOAD_KG``, or a one-line error."""
    if isinstance(payload_kg, bool) or not isinstance(payload_kg, (int, float, np.floating)):
        raise InvalidInputError(
            f"payload_kg = {payload_kg!r}: expected a number of kilograms, "
            f"not a {type(payload_kg).__name__}"
        )
    value = float(payload_kg)
    if not 0.0 <= value <= MAX_PAYLOAD_KG:
        raise InvalidInputError(f"payload_kg = {value:g}: allowed 0 to {MAX_PAYLOAD_KG:g} kg")
    return value


class SagittalLeg:
    """The leg in the sagittal plane: shin and thigh, ankle and knee pitch, (3.9)–(3.28).

    Args:
        description: A validated leg description (``load_leg_description``).
        payload_kg: Point mass at the hip [kg] (folded into the thigh, see ``payload``).
    """

    def __init__(self, description: LegDescription, payload_kg: float = 0.0) -> None:
        if not isinstance(description, LegDescription):
            raise InvalidInputError(
                f"SagittalLeg: description is a {type(description).__name__}, expected a "
                "LegDescription (SagittalLeg.thor() or SagittalLeg.from_file(path))"
            )
        self._description = description
        self._payload_kg = _payload(payload_kg)
        sagittal = description.sagittal
        self._parameters = sagittal._replace(
            thigh=thigh_with_hip_payload(sagittal.thigh, self._payload_kg)
        )

    @classmethod
    def thor(cls, payload_kg: float = 0.0) -> SagittalLeg:
        """The THOR leg of the thesis (built-in ``thor_leg.toml``)."""
        return cls(load_leg_description(None), payload_kg)

    @classmethod
    def from_file(cls, path: str | Path, payload_kg: float = 0.0) -> SagittalLeg:
        """A leg from a TOML parameter file of the same shape as ``thor_leg.toml``."""
        if not isinstance(path, (str, Path)):
            raise InvalidInputError(
                f"SagittalLeg.from_file: path is a {type(path).__name__}, expected a file path "
                "(the built-in leg: SagittalLeg.thor())"
            )
        return cls(load_leg_description(path), payload_kg)

    def with_payload(self, payload_kg: float) -> SagittalLeg:
        """The same leg carrying ``payload_kg`` [kg] at the hip (replacing any payload)."""
        return SagittalLeg(self._description, payload_kg)

    @property
    def description(self) -> LegDescription:
        """The leg's parameter file, as loaded (no payload)."""
        return self._description

    @property
    def parameters(self) -> SagittalParameters:
        """Parameters for the compiled kernels, payload included."""
        return self._parameters

    @property
    def payload_kg(self) -> float:
        """Point mass at the hip [kg]."""
        return self._payload_kg

    @property
    def joint_range(self) -> JointRange:
        """Joint limits [rad]."""
        return self._description.joint_range

    def mass_matrix(self, q) -> np.ndarray:
        """D(q) (3.17)–(3.20) [kg·m²], shape (2, 2)."""
        return _dyn.mass_matrix(as_vector2("q", q), self._parameters)

    def coriolis_matrix(self, q, dq) -> np.ndarray:
        """C(q, q̇) by (3.11), (3.21)–(3.25) [kg·m²/s], shape (2, 2)."""
        return _dyn.coriolis_matrix(as_vector2("q", q), as_vector2("dq", dq), self._parameters)

    def gravity(self, q) -> np.ndarray:
        """G(q) (3.26)–(3.28) [N·m], shape (2,)."""
        return _dyn.gravity_vector(as_vector2("q", q), self._parameters)

    def input_matrix(self, q) -> np.ndarray:
        """B(q) (3.13) [m], shape (2, 2)."""
        return _dyn.input_matrix(as_vector2("q", q), self._parameters)

    def regressor(self, q, dq, qrv, dqrv) -> np.ndarray:
        """W(q, q̇, q_rv, q̇_rv) (3.54), shape (2, 10); W·θ* = D·q̇_rv + C·q_rv + G (3.38)."""
        return _regressor.regressor(
            as_vector2("q", q),
            as_vector2("dq", dq),
            as_vector2("qrv", qrv),
            as_vector2("dqrv", dqrv),
        )

    def theta_star(self) -> np.ndarray:
        """θ* (3.55) of this leg (payload included), erratum 1 applied, shape (10,)."""
        return _regressor.theta_star(self._parameters)

    def hip_position(self, q) -> np.ndarray:
        """Hip position in the world frame [m], shape (2,)."""
        return _dyn.hip_position(as_vector2("q", q), self._parameters)

    def hip_jacobian(self, q) -> np.ndarray:
        """J_H(q) (3.81) [m/rad], shape (2, 2)."""
        return _dyn.hip_jacobian(as_vector2("q", q), self._parameters)

    def forward_dynamics(self, q, dq, u, hip_force=None) -> np.ndarray:
        """q̈ from (3.14)–(3.16), with J_Hᵀ·F_d (3.81) when ``hip_force`` [N, world] is given."""
        force = np.zeros(2) if hip_force is None else as_vector2("hip_force", hip_force)
        return _dyn.forward_dynamics(
            as_vector2("q", q), as_vector2("dq", dq), as_vector2("u", u), force, self._parameters
        )

    def kinetic_energy(self, q, dq) -> float:
        """K (3.10) [J]."""
        return _dyn.kinetic_energy(as_vector2("q", q), as_vector2("dq", dq), self._parameters)

    def potential_energy(self, q) -> float:
        """V, zero at the ankle's height [J]."""
        return _dyn.potential_energy(as_vector2("q", q), self._parameters)

    def __repr__(self) -> str:
        return f"SagittalLeg({self._description.name!r}, payload_kg={self._payload_kg:g})"
