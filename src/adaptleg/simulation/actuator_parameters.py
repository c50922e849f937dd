"""Parameters of the linear actuator and its sensors, loaded from ``thor_actuator.toml`` in SI.

The file follows the leg file's rules (``models.parameter_schema``): units in every key, every
field required, a wrong one is one error naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from adaptleg.errors import ParameterFileError
from adaptleg.models.parameter_schema import (
    BANDWIDTH_HZ,
    CALIBRATION_FORCE_N,
    COUNTS,
    CURRENT_A,
    FORCE_N,
    FREQUENCY_HZ,
    LEAD_MM,
    LOAD_CELL_CAPACITY_LB,
    MILLIVOLTS,
    PEAK_TIME_S,
    ROTOR_INERTIA_G_CM2,
    SMOOTHING_MM_PER_S,
    STIFFNESS_N_PER_MM,
    TORQUE_CONSTANT_MNM_PER_A,
    VISCOUS_N_S_PER_M,
    VOLTS,
    Check,
    Field,
    read_toml_document,
    reject_unknown,
    section,
)

BUILTIN_ACTUATOR = "thor_actuator.toml"
LB_TO_N = 4.4482216152605

FRACTION = Check(lambda v: 0.0 < v <= 1.0, "a number in (0, 1]")
SIGN = Check(lambda v: v in (1.0, -1.0), "1 or -1")
BITS = Check(lambda v: v == int(v) and 1 <= v <= 32, "a whole number of bits in [1, 32]")


class MotorDrive(NamedTuple):
    """BLDC motor and its current-mode servo drive [N·m/A, kg·m², A, A, Hz, -]."""

    torque_constant_n_m_per_a: float
    rotor_inertia_kg_m2: float
    peak_current_a: float
    continuous_current_a: float
    peak_time_s: float  # the drive's rating: how long it carries more than its continuous current
    current_bandwidth_hz: float
    command_sign: float
    # The PWM duty's resolution as a current step [A] (0: continuous); a lab effect, not in the
    # actuator file (``scenarios.lab_realism``).
    command_step_a: float = 0.0
    # Whether the drive enforces its peak time, folding its limit back to the continuous current
    # (``linear_actuator.drive_limit_a``); a lab effect: the ideal bench's drive never does.
    foldback: bool = False


class Transmission(NamedTuple):
    """Ball screw, friction on the nut, and the series compliance to the load cell (SI)."""

    lead_m: float
    efficiency: float
    coulomb_n: float
    viscous_n_s_per_m: float
    smoothing_velocity_m_per_s: float
    stiffness_n_per_m: float
    damping_n_s_per_m: float
    # The screw's loss as a friction that grows with its load, μ·|F| (0: the efficiency above
    # scales the motor's force instead); a lab effect (``scenarios.lab_realism``), not in the file.
    load_friction_fraction: float = 0.0


class LoadCellChain(NamedTuple):
    """Load cell → amplifier → conditioning → ADC, with noise, tone and software filter.

    Attributes:
        volts_per_newton: Amplifier output per newton [V/N] (from the calibration).
        amplifier_limit_v: The amplifier saturates at ±this [V].
        adc_reference_v: ADC input range 0..this [V]; the conditioning maps ±limit onto it.
        adc_levels: 2^bits.
        noise_v_rms, tone_v, tone_hz: White noise and interference at the amplifier output.
        pickup_v, pickup_hz: A second tone: the drive's PWM switching, sampled without an
            anti-aliasing filter (it aliases to |pickup_hz − n·sampling rate|).
        filter_cutoff_hz: Software single-pole low-pass on the counts (5.4.4).
        capacity_n: Rated capacity [N].
        analog_order, analog_cutoff_hz, oversampling, noise_bandwidth_hz: The conditioning
            before the ADC (``signal_conditioning``): none by default, as on the thesis's bench.
    """

    volts_per_newton: float
    amplifier_limit_v: float
    adc_reference_v: float
    adc_levels: float
    noise_v_rms: float
    tone_v: float
    tone_hz: float
    filter_cutoff_hz: float
    capacity_n: float
    # The drive's PWM switching picked up by the unshielded signal path [V] at its frequency [Hz];
    # a lab effect, not in the actuator file (``scenarios.lab_realism``).
    pickup_v: float = 0.0
    pickup_hz: float = 20_000.0
    # The conditioning before the ADC (``signal_conditioning``, docs/design.md D29): an analog
    # anti-aliasing filter of order 0 (none), 1 or 2 at its −3 dB cutoff, conversions averaged
    # per control period, and the band of the amplifier's broadband noise they meet.
    analog_order: int = 0
    analog_cutoff_hz: float = 200.0
    oversampling: int = 1
    noise_bandwidth_hz: float = 5000.0


@dataclass(frozen=True)
class ActuatorDescription:
    """The actuator file, validated and in SI."""

    name: str
    source: str
    motor: MotorDrive
    transmission: Transmission
    load_cell: LoadCellChain
    encoder_bits: int
    assumed: tuple[str, ...]


_TABLES = {
    "motor": (
        Field("torque_constant_mnm_per_a", 1e-3, TORQUE_CONSTANT_MNM_PER_A, "mN·m/A"),
        Field("rotor_inertia_g_cm2", 1e-7, ROTOR_INERTIA_G_CM2, "g·cm²"),
    ),
    "drive": (
        Field("peak_current_a", 1.0, CURRENT_A, "A"),
        Field("continuous_current_a", 1.0, CURRENT_A, "A"),
        Field("peak_time_s", 1.0, PEAK_TIME_S, "s"),
        Field("current_bandwidth_hz", 1.0, BANDWIDTH_HZ, "Hz"),
        Field("command_sign", 1.0, SIGN, "-"),
    ),
    "ball_screw": (Field("lead_mm", 1e-3, LEAD_MM, "mm"), Field("efficiency", 1.0, FRACTION, "-")),
    "friction": (
        Field("coulomb_n", 1.0, FORCE_N, "N"),
        Field("viscous_n_s_per_m", 1.0, VISCOUS_N_S_PER_M, "N·s/m"),
        Field("smoothing_velocity_mm_per_s", 1e-3, SMOOTHING_MM_PER_S, "mm/s"),
    ),
    "compliance": (
        Field("stiffness_n_per_mm", 1e3, STIFFNESS_N_PER_MM, "N/mm"),
        Field("damping_n_s_per_m", 1.0, VISCOUS_N_S_PER_M, "N·s/m"),
    ),
    "load_cell": (
        Field("capacity_lb", LB_TO_N, LOAD_CELL_CAPACITY_LB, "lb"),
        Field("calibration_counts", 1.0, COUNTS, "counts"),
        Field("calibration_force_n", 1.0, CALIBRATION_FORCE_N, "N"),
        Field("amplifier_limit_v", 1.0, VOLTS, "V"),
        Field("adc_reference_v", 1.0, VOLTS, "V"),
        Field("adc_bits", 1.0, BITS, "bits"),
        Field("noise_mv_rms", 1e-3, MILLIVOLTS, "mV"),
        Field("interference_mv", 1e-3, MILLIVOLTS, "mV"),
        Field("interference_hz", 1.0, FREQUENCY_HZ, "Hz"),
        Field("filter_cutoff_hz", 1.0, FREQUENCY_HZ, "Hz"),
    ),
    "encoder": (Field("bits", 1.0, BITS, "bits"),),
}


def _as_tuple(*values: float) -> tuple[float, ...]:
    return values


def _table(document: dict, source: str, name: str) -> tuple[float, ...]:
    """One table's values in SI, in the order of ``_TABLES[name]``."""
    if name not in document:
        fields = ", ".join(f.key for f in _TABLES[name])
        raise ParameterFileError(source, name, "missing", f"a table with {fields}")
    return section(document[name], source, name, _as_tuple, _TABLES[name])


def load_actuator_description(path: str | Path | None = None) -> ActuatorDescription:
    """Load an actuator file; ``None`` loads the built-in THOR actuator.

    Raises:
        ParameterFileError: The file is unreadable, not TOML, or a field is wrong.
    """
    document, source = read_toml_document(path, BUILTIN_ACTUATOR)
    reject_unknown(document, {"name", "assumed", *_TABLES}, source, prefix="")
    name = document.get("name")
    if not isinstance(name, str) or not name.strip():
        raise ParameterFileError(source, "name", f"got {name!r}", "a non-empty string")
    known = {f"{t}.{f.key}" for t, fields in _TABLES.items() for f in fields}
    assumed = document.get("assumed", None)
    if not isinstance(assumed, list) or any(a not in known for a in assumed):
        raise ParameterFileError(source, "assumed", f"got {assumed!r}", "a list of field names")
    motor, drive, screw, friction, compliance, cell, encoder = (
        _table(document, source, t) for t in _TABLES
    )
    if drive[1] > drive[0]:  # a drive cannot hold more than its peak
        raise ParameterFileError(source, "drive.continuous_current_a",
                                 f"got {drive[1]:g}, above peak_current_a = {drive[0]:g}",
                                 "at most the peak current")  # fmt: skip
    counts, force, limit, reference, bits = cell[1], cell[2], cell[3], cell[4], cell[5]
    levels = 2.0**bits
    # counts per newton = levels/reference · (reference / (2·limit)) · volts_per_newton
    volts_per_newton = counts / force * 2.0 * limit / levels
    return ActuatorDescription(
        name=name.strip(),
        source=source,
        motor=MotorDrive(motor[0], motor[1], drive[0], drive[1], drive[2], drive[3], drive[4]),
        transmission=Transmission(*screw, *friction, *compliance),
        load_cell=LoadCellChain(
            volts_per_newton, limit, reference, levels, cell[6], cell[7], cell[8], cell[9], cell[0]
        ),
        encoder_bits=int(encoder[0]),
        assumed=tuple(assumed),
    )


def screw_force_per_amp(motor: MotorDrive, transmission: Transmission) -> float:
    """Ball-screw force per ampere, 2π·η·k_t / lead [N/A]."""
    return (
        2.0
        * math.pi
        * transmission.efficiency
        * motor.torque_constant_n_m_per_a
        / transmission.lead_m
    )


def reflected_mass(motor: MotorDrive, transmission: Transmission) -> float:
    """Rotor inertia reflected to the screw axis, J·(2π/lead)² [kg]."""
    return motor.rotor_inertia_kg_m2 * (2.0 * math.pi / transmission.lead_m) ** 2
