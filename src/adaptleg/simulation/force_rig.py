"""The force-control setups of 4.4 as plants: the test stand and the inverted leg.

* Test stand (4.4.1): the actuator's rod end is fixed to a stiff mount; the load-cell force is the
  compliance's k·s + c·ṡ (a preload is an initial nut offset).
* Inverted leg (4.4.2): shin clamped, the leg upside down, the knee actuator driving the hanging
  thigh, an open-loop stable pendulum: J·q̈ = f_m(q)·F + (gravity torque with g reversed) − d·q̇,
  the compliance stretched by the nut's travel less the actuator's length change since q0.

State x = [s, ṡ, q, q̇, i] (nut position, its rate, knee angle, rate, drive current); actuation
u = [the current command, signed and limited] [A].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.actuator_geometry import actuator_length, moment_arm
from adaptleg.models.knee_model import knee_gravity_torque
from adaptleg.models.parameters import ActuatorGeometry, KneeModelParameters
from adaptleg.simulation.actuator_parameters import MotorDrive, Transmission
from adaptleg.simulation.linear_actuator import compliance_force, nut_acceleration
from adaptleg.simulation.rk4 import register_plant


class ForceRig(NamedTuple):
    """A setup: the actuator, and what its rod end is attached to.

    Attributes:
        fixed_output: True for the test stand, False for the inverted leg.
        motor, transmission: Actuator parameters; force_per_amp [N/A], mass_kg: reflected m_r.
        thigh: ``KneeModelParameters`` of the hanging thigh (payload included).
        gravity_m_per_s2: Gravity in the leg's frame (negative: the leg is upside down).
        geometry: Knee ``ActuatorGeometry``; joint_damping_n_m_s: viscous knee damping.
        rod_length_0_m: ‖l_A(q0)‖, the length at which the compliance is relaxed.
    """

    fixed_output: bool
    motor: MotorDrive
    transmission: Transmission
    force_per_amp: float
    mass_kg: float
    thigh: KneeModelParameters
    gravity_m_per_s2: float
    geometry: ActuatorGeometry
    joint_damping_n_m_s: float
    rod_length_0_m: float

    STATE_SIZE = 5


@kernel
def load_force(x, rig):
    """The load-cell force F [N] of plant state x."""
    if rig.fixed_output:
        return compliance_force(x[0], x[1], rig.transmission)
    stretch = x[0] - (actuator_length(x[2], rig.geometry) - rig.rod_length_0_m)
    rate = x[1] - moment_arm(x[2], rig.geometry) * x[3]
    return compliance_force(stretch, rate, rig.transmission)


@kernel(inline="always")
def rig_derivative(rig, x, u, t):
    """ẋ of the setup for a held current command u[0] [A] (already signed and limited)."""
    current_command = u[0]
    bandwidth = rig.motor.current_bandwidth_hz
    current = x[4] if bandwidth > 0.0 else current_command
    force = load_force(x, rig)
    nut = nut_acceleration(current, x[1], force, rig.force_per_amp, rig.mass_kg, rig.transmission)
    dq, ddq, di = 0.0, 0.0, 0.0
    if not rig.fixed_output:
        torque = moment_arm(x[2], rig.geometry) * force
        torque += knee_gravity_torque(x[2], rig.thigh, rig.gravity_m_per_s2)
        dq = x[3]
        ddq = (torque - rig.joint_damping_n_m_s * x[3]) / rig.thigh.inertia_kg_m2
    if bandwidth > 0.0:
        di = (current_command - x[4]) * 2.0 * np.pi * bandwidth
    return (x[1], nut, dq, ddq, di)


register_plant(ForceRig, rig_derivative)
