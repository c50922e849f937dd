"""The actuator parameter file and the linear-actuator model."""

import math
from importlib import resources

import numpy as np
import pytest

from adaptleg.errors import ParameterFileError
from adaptleg.simulation.actuator_parameters import (
    load_actuator_description,
    reflected_mass,
    screw_force_per_amp,
)
from adaptleg.simulation.linear_actuator import drive_current, friction_force, nut_acceleration

BUILTIN = resources.files("adaptleg.data").joinpath("thor_actuator.toml").read_text("utf-8")


@pytest.fixture(scope="module")
def actuator():
    return load_actuator_description()


def test_builtin_in_si(actuator):
    """Datasheet values converted to SI; the assumed ones listed."""
    assert actuator.motor.rotor_inertia_kg_m2 == pytest.approx(33.3e-7)
    assert actuator.motor.peak_current_a == 12.0 and actuator.motor.continuous_current_a == 6.0
    assert actuator.transmission.lead_m == pytest.approx(0.002)
    assert actuator.load_cell.capacity_n == pytest.approx(500 * 4.4482216152605)
    assert "ball_screw.lead_mm" in actuator.assumed
    assert "motor.rotor_inertia_g_cm2" not in actuator.assumed


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("command_sign = -1.0", "command_sign = 0.5", "drive.command_sign"),
        ("efficiency = 0.9", "efficiency = 1.2", "ball_screw.efficiency"),
        ("adc_bits = 12", "adc_bits = 12.5", "load_cell.adc_bits"),
        ("lead_mm = 2.0", "lead_mm = -2.0", "ball_screw.lead_mm"),
        ("[encoder]", "[encoder]\ncolour = 3", "encoder.colour"),
    ],
)
def test_bad_values_are_named(tmp_path, old, new, field):
    """A wrong value is one error naming the file and the field."""
    path = tmp_path / "actuator.toml"
    path.write_text(BUILTIN.replace(old, new, 1))
    with pytest.raises(ParameterFileError) as info:
        load_actuator_description(path)
    assert info.value.field == field and str(path) in str(info.value)


def test_screw_force_by_power_balance(actuator):
    """F·v = η·τ·ω with v = ω·lead/(2π): the force per amp is 2π·η·k_t/lead."""
    m, t = actuator.motor, actuator.transmission
    omega = 100.0
    torque = m.torque_constant_n_m_per_a * 1.0
    v = omega * t.lead_m / (2 * math.pi)
    assert screw_force_per_amp(m, t) * v == pytest.approx(t.efficiency * torque * omega)


def test_reflected_mass_by_kinetic_energy(actuator):
    """½·J·ω² = ½·m_r·v²: the rotor seen from the screw axis."""
    m, t = actuator.motor, actuator.transmission
    omega = 50.0
    v = omega * t.lead_m / (2 * math.pi)
    assert reflected_mass(m, t) * v**2 == pytest.approx(m.rotor_inertia_kg_m2 * omega**2)


@pytest.mark.parametrize("velocity", [-0.3, -1e-4, 1e-4, 0.02, 1.0])
def test_friction_opposes_motion(actuator, velocity):
    """Friction has the sign of the velocity (it opposes the nut's motion)."""
    assert np.sign(friction_force(velocity, actuator.transmission)) == np.sign(velocity)


def test_friction_magnitudes(actuator):
    """Far above the smoothing velocity: F_c·(1 − v_s²/2v²) + b·v; at v_s: F_c/√2; at rest: 0."""
    t = actuator.transmission
    v_s = t.smoothing_velocity_m_per_s
    v = 100 * v_s
    coulomb = t.coulomb_n * (1.0 - 0.5 * (v_s / v) ** 2)
    assert friction_force(v, t) == pytest.approx(coulomb + t.viscous_n_s_per_m * v, rel=1e-8)
    assert friction_force(v_s, t) == pytest.approx(
        t.coulomb_n / math.sqrt(2.0) + t.viscous_n_s_per_m * v_s
    )
    assert friction_force(0.0, t) == 0.0


def test_current_limit_is_enforced_and_reported(actuator):
    """The drive's ±12 A peak cuts larger commands and says so; the sign is applied first."""
    m = actuator.motor
    assert drive_current(5.0, m, 0.0) == (-5.0, False)  # command_sign = −1
    assert drive_current(20.0, m, 0.0) == (-12.0, True)
    assert drive_current(-30.0, m, 0.0) == (12.0, True)


def test_nut_balance(actuator):
    """At rest with F_screw equal to the load the nut does not accelerate."""
    m, t = actuator.motor, actuator.transmission
    fpa, mass = screw_force_per_amp(m, t), reflected_mass(m, t)
    assert nut_acceleration(2.0, 0.0, 2.0 * fpa, fpa, mass, t) == pytest.approx(0.0, abs=1e-9)
    assert nut_acceleration(2.0, 0.0, 0.0, fpa, mass, t) == pytest.approx(2.0 * fpa / mass)


def test_drive_bandwidth_is_first_order(actuator):
    """With a drive bandwidth f, di/dt = (i_cmd − i)·2π·f; at 0 Hz the current follows at once."""
    from adaptleg.scenarios.force_experiments import build_force_rig
    from adaptleg.simulation.force_rig import rig_derivative

    config = {"actuator_file": "", "leg_file": "", "payload_kg": 0.0, "joint_damping_n_m_s": 0.0}
    _, rig, _ = build_force_rig(config, inverted=False, command_sign=-1.0)
    slow = rig._replace(motor=rig.motor._replace(current_bandwidth_hz=200.0))
    x, command = (0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0), (3.0,)  # i = 1 A, a rigid clamp
    lagging = rig_derivative(slow, x, command, 0.0)
    assert lagging[4] == pytest.approx((3.0 - 1.0) * 2 * math.pi * 200.0)
    # The nut feels the lagging current (1 A), not the command (3 A).
    assert lagging[1] == pytest.approx(rig.force_per_amp * 1.0 / rig.mass_kg)
    instant = rig_derivative(rig, x, command, 0.0)
    assert instant[1] == pytest.approx(rig.force_per_amp * 3.0 / rig.mass_kg)


def test_a_load_friction_gives_the_ball_screws_two_efficiencies(actuator):
    """The lab's screw loss μ·|F|·sign(v), μ = 1/η − 1: at steady speed a nut driving a load F
    needs F·(1 + μ) from the motor (efficiency 1/(1 + μ) = η), a load backdriving it passes
    on F·(1 − μ) (≈ 2 − 1/η); it always opposes the motion, and 0 leaves the nut as it was."""
    from adaptleg.simulation.linear_actuator import load_friction_force, nut_acceleration

    eta = actuator.transmission.efficiency
    t = actuator.transmission._replace(coulomb_n=0.0, viscous_n_s_per_m=0.0, efficiency=1.0,
                                       load_friction_fraction=1.0 / eta - 1.0)  # fmt: skip
    v = 1000.0 * t.smoothing_velocity_m_per_s  # the smoothed sign within 1e-6 of 1
    load = 700.0
    driving = load + load_friction_force(v, load, t)  # motor force for no acceleration
    assert load / driving == pytest.approx(eta, rel=1e-5)
    backdriven = load + load_friction_force(-v, load, t)  # the load pushing the nut back
    assert backdriven / load == pytest.approx(2.0 - 1.0 / eta, rel=1e-5)
    for velocity in (-0.1, -1e-4, 0.0, 1e-4, 0.1):
        for f in (-700.0, 0.0, 300.0):
            assert load_friction_force(velocity, f, t) * velocity >= 0.0
    ideal = actuator.transmission
    assert ideal.load_friction_fraction == 0.0
    assert nut_acceleration(2.0, 0.01, 300.0, 1e3, 30.0, ideal) == (
        (1e3 * 2.0 - friction_force(0.01, ideal) - 300.0) / 30.0)
