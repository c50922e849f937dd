"""The linear actuator as a simulation plant: drive, motor, ball screw, friction, compliance.

    i = clip(command_sign·u, ±i_peak)        drive in current mode (instantaneous, or first order
                                              di/dt = (i_cmd − i)·2π·f_bw when f_bw > 0)
    F_screw = 2π·η·k_t/lead · i               motor torque through the ball screw
    m_r·s̈ = F_screw − F_friction(ṡ) − F       nut on the screw, m_r = J_rotor·(2π/lead)²
    F_friction = F_c·ṡ/√(ṡ² + v_s²) + b·ṡ      Coulomb (smoothed, for fixed-step RK4) + viscous
    F = k·δ + c·δ̇                             series compliance; δ = nut position − rod end
    F = k·(δ ∓ b/2) + c·δ̇ beyond ±b/2, else 0  the same with play b (backlash, a lab effect)

F is what the load cell measures and what pushes on the joint (τ = f_m(q)·F, (3.7)). The drive's
peak limit is enforced and every step that hits it is reported (``drive_current``).

The Coulomb term is smoothed with the algebraic sigmoid x/√(1 + x²) rather than tanh x: the same
shape (within 0.5 % of F_c beyond 10·v_s; v_s is itself an assumed value) at a quarter of the cost.
The squat's three actuators evaluate it 12 times per plant step, and with tanh it took a quarter
of the run (0.122 s against 0.092 s for the 70 lb squat).
"""

from __future__ import annotations

import math

from adaptleg.compiled import kernel


@kernel
def drive_current(command_a, motor):
    """(current command after the sign and the peak limit [A], True at the limit: cut by it, or
    a command that stopped there, as an anti-windup PI's does)."""
    current = motor.command_sign * command_a
    limit = motor.peak_current_a
    if current >= limit:
        return limit, True
    if current <= -limit:
        return -limit, True
    if motor.command_step_a > 0.0:  # the PWM duty's resolution (a lab effect)
        current = math.floor(current / motor.command_step_a + 0.5) * motor.command_step_a
    return current, False


@kernel
def friction_force(velocity_m_per_s, transmission):
    """F_c·v/√(v² + v_s²) + b·v [N]: always opposes the nut's motion."""
    v = velocity_m_per_s
    return coulomb_friction_force(v, transmission) + transmission.viscous_n_s_per_m * v


@kernel
def coulomb_friction_force(velocity_m_per_s, transmission):
    """F_c·v/√(v² + v_s²) [N], the smoothed Coulomb part of ``friction_force``."""
    v, v_s = velocity_m_per_s, transmission.smoothing_velocity_m_per_s
    return transmission.coulomb_n * v / math.sqrt(v * v + v_s * v_s)


@kernel
def coulomb_friction_slope(velocity_m_per_s, transmission):
    """∂/∂v of ``coulomb_friction_force``: F_c·v_s²/(v² + v_s²)^(3/2) [N·s/m]."""
    v, v_s = velocity_m_per_s, transmission.smoothing_velocity_m_per_s
    return transmission.coulomb_n * v_s * v_s / (v * v + v_s * v_s) ** 1.5


@kernel
def joint_friction_torque(velocity_rad_per_s, coulomb_n_m, smoothing_rad_per_s):
    """A joint's Coulomb friction, smoothed as the nut's: τ_c·q̇/√(q̇² + q̇_s²) [N·m]; with a small
    q̇_s it holds like stiction (a joint creeps at ≈ q̇_s·τ/τ_c below the break-away torque)."""
    v = velocity_rad_per_s
    return coulomb_n_m * v / math.sqrt(v * v + smoothing_rad_per_s * smoothing_rad_per_s)


@kernel
def compliance_force(stretch_m, stretch_rate_m_per_s, transmission):
    """F = k·δ + c·δ̇ [N], the force in the load cell."""
    return (
        transmission.stiffness_n_per_m * stretch_m
        + transmission.damping_n_s_per_m * stretch_rate_m_per_s
    )


@kernel
def compliance_force_with_play(stretch_m, stretch_rate_m_per_s, transmission, play_m):
    """F of a compliance with play ``play_m`` (backlash): no force while |δ| ≤ play/2, then the
    spring and its damper from the contact on; ``play_m = 0`` is ``compliance_force`` exactly."""
    if play_m <= 0.0:
        return compliance_force(stretch_m, stretch_rate_m_per_s, transmission)
    half = 0.5 * play_m
    if stretch_m > half:
        return compliance_force(stretch_m - half, stretch_rate_m_per_s, transmission)
    if stretch_m < -half:
        return compliance_force(stretch_m + half, stretch_rate_m_per_s, transmission)
    return 0.0


def stretch_holding(force_n: float, transmission, play_m: float = 0.0) -> float:
    """The stretch δ [m] at which the compliance holds ``force_n`` at rest: F/k, beyond half the
    play on the loaded side (none at zero force: the play is centred)."""
    offset = math.copysign(0.5 * play_m, force_n) if force_n else 0.0
    return force_n / transmission.stiffness_n_per_m + offset


@kernel
def nut_acceleration(current_a, nut_velocity, load_force, force_per_amp, mass_kg, transmission):
    """s̈ = (F_screw − F_friction − F) / m_r [m/s²]."""
    screw = force_per_amp * current_a
    return (screw - friction_force(nut_velocity, transmission) - load_force) / mass_kg
