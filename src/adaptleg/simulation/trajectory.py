"""Desired joint trajectories q_d(t), with q̇_d and q̈_d, of two kinds every loop reads alike
(``desired_at``, ``desired_into``: compiled, by the trajectory's class):

* ``SineTrajectory``: offset + A·sin(ω·t + φ) per joint. The thesis's trajectories are all of
  this form: −20°·sin t and 30°·sin t (3.4), 20°·cos(0.5·t) (5.3, φ = π/2), constant set
  points (A = 0), and the squat −25°·(1 − cos(2π·t/10)).
* ``FourierTrajectory``: a finite Fourier series per joint (Swevers, Ganseman, Tükel, De
  Schutter and Van Brussel, "Optimal robot excitation and identification", IEEE Trans. Robot.
  Autom. 13(5), 1997, eq. (5)), what ``adaptleg excite`` designs to identify a leg:

      q_i(t) = q_i,0 + Σ_l [ a_i,l/(ω_f·l)·sin(ω_f·l·t) − b_i,l/(ω_f·l)·cos(ω_f·l·t) ],
      ω_f = 2π/T.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import compiled_overload, kernel


class SineTrajectory(NamedTuple):
    """Per-joint arrays [rad, rad, rad/s, rad]."""

    offset_rad: np.ndarray
    amplitude_rad: np.ndarray
    omega_rad_per_s: np.ndarray
    phase_rad: np.ndarray


class FourierTrajectory(NamedTuple):
    """Per joint: its centre [rad] and the series' coefficients a, b [rad/s], each of shape
    (joints, harmonics), over the period [s]."""

    period_s: float
    offsets_rad: np.ndarray
    sine: np.ndarray
    cosine: np.ndarray

    @property
    def harmonics(self) -> int:
        return self.sine.shape[1]

    def at(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈), each (len(t), joints), at the times ``t_s`` (numpy, for a design)."""
        w = 2.0 * math.pi / self.period_s
        ls = np.arange(1, self.harmonics + 1)
        phase = np.outer(np.asarray(t_s, float), w * ls)  # (samples, harmonics)
        sin, cos = np.sin(phase), np.cos(phase)
        q = self.offsets_rad + (sin / (w * ls)) @ self.sine.T - (cos / (w * ls)) @ self.cosine.T
        dq = cos @ self.sine.T + sin @ self.cosine.T
        ddq = -(sin * (w * ls)) @ self.sine.T + (cos * (w * ls)) @ self.cosine.T
        return q, dq, ddq


def sine_trajectory(offset_deg, amplitude_deg, omega_rad_per_s, phase_rad) -> SineTrajectory:
    """Build from degrees (the scenarios' unit); each argument has one entry per joint."""
    arrays = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (offset_deg, amplitude_deg)]
    return SineTrajectory(
        np.radians(arrays[0]),
        np.radians(arrays[1]),
        np.atleast_1d(np.asarray(omega_rad_per_s, dtype=float)),
        np.atleast_1d(np.asarray(phase_rad, dtype=float)),
    )


def trajectory_point(trajectory, joint, t):
    """(q_d, q̇_d, q̈_d) of one joint of either kind (compiled only: ``desired_at``)."""
    raise NotImplementedError("called from compiled code only")


def trajectory_into(trajectory, t, qd, dqd, ddqd):
    """Every joint's (q_d, q̇_d, q̈_d) of either kind (compiled only: ``desired_into``)."""
    raise NotImplementedError("called from compiled code only")


@kernel
def desired_at(trajectory, joint, t):
    """(q_d, q̇_d, q̈_d) of one joint at time t [rad, rad/s, rad/s²]."""
    return trajectory_point(trajectory, joint, t)


@kernel(inline="always")
def desired_into(trajectory, t, qd, dqd, ddqd):
    """``desired_at`` of every joint into ``qd``, ``dqd``, ``ddqd`` (shape (joints,))."""
    trajectory_into(trajectory, t, qd, dqd, ddqd)


def _kind(trajectory) -> type | None:
    return getattr(trajectory, "instance_class", None)


@compiled_overload(trajectory_point)
def _trajectory_point(trajectory, joint, t):
    if _kind(trajectory) is SineTrajectory:
        return lambda trajectory, joint, t: _sine_at(trajectory, joint, t)
    if _kind(trajectory) is FourierTrajectory:
        return lambda trajectory, joint, t: _fourier_at(trajectory, joint, t)
    return None


@compiled_overload(trajectory_into)
def _trajectory_into(trajectory, t, qd, dqd, ddqd):
    if _kind(trajectory) is SineTrajectory:
        return lambda trajectory, t, qd, dqd, ddqd: _sine_into(trajectory, t, qd, dqd, ddqd)
    if _kind(trajectory) is FourierTrajectory:
        def impl(trajectory, t, qd, dqd, ddqd):
            for joint in range(qd.size):
                qd[joint], dqd[joint], ddqd[joint] = _fourier_at(trajectory, joint, t)

        return impl
    return None


@kernel(inline="always")
def _sine_at(trajectory, joint, t):
    angle = trajectory.omega_rad_per_s[joint] * t + trajectory.phase_rad[joint]
    return _sine_of(trajectory, joint, math.sin(angle), math.cos(angle))


@kernel(inline="always")
def _sine_into(trajectory, t, qd, dqd, ddqd):
    """Each joint's sine; a joint whose angle ω·t + φ equals the previous joint's reuses its
    sine and cosine (the thesis's sagittal trajectories share ω and φ): sagittal-tracking 0.97×
    with it, and the result the same to the bit."""
    previous, s, c = math.nan, 0.0, 0.0
    for joint in range(qd.size):
        angle = trajectory.omega_rad_per_s[joint] * t + trajectory.phase_rad[joint]
        if angle != previous:
            s, c, previous = math.sin(angle), math.cos(angle), angle
        qd[joint], dqd[joint], ddqd[joint] = _sine_of(trajectory, joint, s, c)


@kernel(inline="always")
def _sine_of(trajectory, joint, sin_angle, cos_angle):
    """(q_d, q̇_d, q̈_d) of one joint from the sine and cosine of its angle ω·t + φ."""
    a = trajectory.amplitude_rad[joint]
    w = trajectory.omega_rad_per_s[joint]
    return (
        trajectory.offset_rad[joint] + a * sin_angle,
        a * w * cos_angle,
        -a * w * w * sin_angle,
    )


@kernel(inline="always")
def _fourier_at(trajectory, joint, t):
    """(q_d, q̇_d, q̈_d) of one joint of the series (Swevers et al. 1997, eq. (5))."""
    w = 2.0 * math.pi / trajectory.period_s
    q, dq, ddq = trajectory.offsets_rad[joint], 0.0, 0.0
    for harmonic in range(trajectory.sine.shape[1]):
        wl = w * (harmonic + 1)
        s, c = math.sin(wl * t), math.cos(wl * t)
        a, b = trajectory.sine[joint, harmonic], trajectory.cosine[joint, harmonic]
        q += (a * s - b * c) / wl
        dq += a * c + b * s
        ddq += wl * (b * c - a * s)
    return q, dq, ddq


def trajectory_from_config(config: dict) -> SineTrajectory:
    """The ``trajectory.*`` keys of a scenario configuration (a number or one per joint)."""
    return sine_trajectory(
        config["trajectory.offset_deg"],
        config["trajectory.amplitude_deg"],
        config["trajectory.omega_rad_per_s"],
        config["trajectory.phase_rad"],
    )
