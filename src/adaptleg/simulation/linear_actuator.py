"""The linear actuator as a simulation plant: drive, motor, ball screw, friction, compliance.

    i = clip(command_sign·u, ±i_limit)       drive in current mode (instantaneous, or first order
                                              di/dt = (i_cmd − i)·2π·f_bw when f_bw > 0)
    F_screw = 2π·η·k_t/lead · i               motor torque through the ball screw
    m_r·s̈ = F_screw − F_friction(ṡ) − F       nut on the screw, m_r = J_rotor·(2π/lead)²
    F_friction = F_c·ṡ/√(ṡ² + v_s²) + b·ṡ      Coulomb (smoothed, for fixed-step RK4) + viscous
               (+ μ·|F|·ṡ/√(ṡ² + v_s²))       the screw's loss growing with its load (lab; η = 1)
    F = k·δ + c·δ̇                             series compliance; δ = nut position − rod end
    F = k·(δ ∓ b/2) + c·δ̇ beyond ±b/2, else 0  the same with play b (backlash, a lab effect)

F is what the load cell measures and what pushes on the joint (τ = f_m(q)·F, (3.7)). The drive's
limit is enforced and every step that hits it is reported (``drive_current``): its peak current,
folded back to its continuous current once its I²t counter has used up its peak time, when the
drive does that (a lab effect; docs/design.md D22).

The Coulomb term is smoothed with the algebraic sigmoid x/√(1 + x²) rather than tanh x: the same
shape (within 0.5 % of F_c beyond 10·v_s; v_s is itself an assumed value) at a quarter of the cost.
The squat's three actuators evaluate it 12 times per plant step, and with tanh it took a quarter
of the run (0.122 s against 0.092 s for the 70 lb squat).
"""

from __future__ import annotations

import math
from typing import Any

from adaptleg.compiled import kernel


@kernel
def drive_rated_heat_a2_s(motor):
    """The heat above the continuous current its rating allows: the peak held for the peak time,
    (I_p² − I_c²)·t_p [A²·s] (docs/design.md D22)."""
    return (motor.peak_current_a**2 - motor.continuous_current_a**2) * motor.peak_time_s


@kernel
def drive_limit_a(heat_a2_s, motor):
    """The drive's current limit [A]: its peak current, or, once its I²t counter has reached the
    rated heat (``drive_rated_heat_a2_s``), its continuous current — when it folds back
    (``motor.foldback``; docs/design.md D22)."""
    if motor.foldback and heat_a2_s >= drive_rated_heat_a2_s(motor):
        return motor.continuous_current_a
    return motor.peak_current_a


@kernel
def drive_folded_back(heat_a2_s, motor):
    """Whether the drive's limit is folded back to its continuous current (``drive_limit_a``)."""
    return drive_limit_a(heat_a2_s, motor) < motor.peak_current_a


@kernel
def drive_heat_a2_s(heat_a2_s, current_a, motor, dt_s):
    """The drive's I²t counter after ``dt_s`` at ``current_a``: max(0, H + (i² − I_c²)·dt)
    [A²·s]; it drains while the current is under the continuous one."""
    heat = heat_a2_s + (current_a * current_a - motor.continuous_current_a**2) * dt_s
    return heat if heat > 0.0 else 0.0


@kernel
def drive_current(command_a, motor, heat_a2_s):
    """(current command after the sign and the drive's limit [A], True at the limit: cut by it,
    or a command that stopped there, as an anti-windup PI's does); ``heat_a2_s``: the drive's
    I²t counter (``drive_heat_a2_s``), which sets the limit (``drive_limit_a``)."""
    current = motor.command_sign * command_a
    limit = drive_limit_a(heat_a2_s, motor)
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
def load_friction_force(velocity_m_per_s, load_force_n, transmission):
    """The ball screw's loss that grows with its load: μ·|F|·v/√(v² + v_s²) [N], against the
    nut's motion (μ = ``load_friction_fraction``). With it, a screw driving its load passes on
    1/(1 + μ) of the motor's force and one driven by its load 1 − μ of the load's: the driving
    and backdriving efficiencies of a ball screw, η and ≈ 2 − 1/η, from one μ = 1/η − 1."""
    v, v_s = velocity_m_per_s, transmission.smoothing_velocity_m_per_s
    sign = v / math.sqrt(v * v + v_s * v_s)
    return transmission.load_friction_fraction * abs(load_force_n) * sign


@kernel
def nut_acceleration(current_a, nut_velocity, load_force, force_per_amp, mass_kg, transmission):
    """s̈ = (F_screw − F_friction − F) / m_r [m/s²]; F_friction grows with the load F when the
    screw's loss is a friction (a lab effect), else it is the nut's own."""
    screw = force_per_amp * current_a
    friction = friction_force(nut_velocity, transmission)
    if transmission.load_friction_fraction > 0.0:
        friction += load_friction_force(nut_velocity, load_force, transmission)
    return (screw - friction - load_force) / mass_kg


class Drives:
    """Drives sampled by a loop written in Python (the composed loops, the boards' C code in the
    loop, the emulated leg): each one's I²t counter between samples, as the compiled loops carry
    it, so that their currents are the same to the bit.

    Args:
        motors: Each drive's ``MotorDrive``; period_s: the time between samples [s].
    """

    def __init__(self, motors, period_s: float) -> None:
        self.motors = tuple(motors)
        self.period_s = period_s
        self.heat_a2_s = [0.0] * len(self.motors)
        self.limited = False  # at the last sample: a drive's limit cut its current
        self.folded_back = False  # at the last sample: a drive's limit was its continuous one

    def currents(self, commands_a, from_board=()) -> Any:
        """Each drive's current for ``commands_a`` [A]: a controller's command (the drive's sign,
        then its limit: ``drive_current``), or, for the drives listed in ``from_board``, a
        board's current, which has its sign and peak already (the limit folded back can cut
        it)."""
        out = []
        self.limited = self.folded_back = False
        for k, (command, motor) in enumerate(zip(commands_a, self.motors, strict=True)):
            heat = self.heat_a2_s[k]
            self.folded_back |= drive_folded_back(heat, motor)
            if k not in from_board:
                current, hit = drive_current(command, motor, heat)
            else:
                limit = drive_limit_a(heat, motor)
                current, hit = max(-limit, min(limit, command)), abs(command) > limit
            self.limited |= bool(hit)
            self.heat_a2_s[k] = drive_heat_a2_s(heat, current, motor, self.period_s)
            out.append(float(current))
        return tuple(out)  # one per drive (the hybrid leg's three: a 3-tuple)
