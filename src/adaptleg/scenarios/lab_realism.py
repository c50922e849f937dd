"""The realism profile of a scenario: ``ideal`` (the thesis's clean bench) or ``lab``.

``realism = "lab"`` adds what the real bench had (``data/lab_realism.toml``, every value assumed
and reasoned there; docs/design.md D20): load-cell noise sampled without an anti-aliasing filter,
mains and PWM pickup, the drive's current-loop lag, PWM resolution and peak-current fold-back,
play and friction in the
knee, the ball screw's friction, the printed mounts' lighter damping, and the inverted leg's
clamp. ``lab.effects`` lists some of them (empty: all), one at a time for the
sensitivity table; ``lab.profile_file`` a lab's own profile. ``ideal`` changes nothing: every
effect is a field whose default is off.

The force rigs and the hybrid leg (the hardware experiments) take the profile; the chapter-3
simulations drive torques into ideal joints, where none of these effects has a place, and refuse
``lab`` with a one-line error.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

from adaptleg.errors import ConfigurationError, ParameterFileError
from adaptleg.models.parameter_schema import (
    NON_NEGATIVE,
    POSITIVE,
    Check,
    Field,
    read_toml_document,
    reject_unknown,
    section,
)
from adaptleg.simulation.actuator_parameters import ActuatorDescription

BUILTIN_PROFILE = "lab_realism.toml"
REALISMS = ("ideal", "lab")
REALISM_DEFAULTS = {"realism": "ideal", "lab.effects": [], "lab.profile_file": ""}

_RATIO = Check(lambda v: 0.0 <= v < 1.0, "a number in [0, 1)")
# effect → its table's fields (TOML key with its unit, scale to SI, check, unit)
_EFFECT_FIELDS = {
    "load_cell_noise": (Field("noise_mv_rms", 1e-3, NON_NEGATIVE, "mV"),),
    "mains_pickup": (
        Field("interference_mv", 1e-3, NON_NEGATIVE, "mV"),
        Field("interference_hz", 1.0, POSITIVE, "Hz"),
    ),
    "pwm_pickup": (
        Field("pickup_mv", 1e-3, NON_NEGATIVE, "mV"),
        Field("pickup_hz", 1.0, POSITIVE, "Hz"),
    ),
    "drive_bandwidth": (Field("current_bandwidth_hz", 1.0, POSITIVE, "Hz"),),
    "drive_foldback": (),  # a switch: the drive's ratings are the actuator file's
    "pwm_resolution": (Field("current_step_ma", 1e-3, NON_NEGATIVE, "mA"),),
    "knee_backlash": (Field("play_mm", 1e-3, NON_NEGATIVE, "mm"),),
    "knee_friction": (
        Field("coulomb_n_m", 1.0, NON_NEGATIVE, "N·m"),
        Field("smoothing_deg_per_s", math.pi / 180.0, POSITIVE, "deg/s"),
    ),
    "screw_friction": (Field("coulomb_n", 1.0, NON_NEGATIVE, "N"),),
    "mount_damping": (Field("damping_n_s_per_m", 1.0, NON_NEGATIVE, "N·s/m"),),
    "clamp_compliance": (
        Field("frequency_hz", 1.0, POSITIVE, "Hz"),
        Field("damping_ratio", 1.0, _RATIO, "-"),
        Field("inertia_kg_m2", 1.0, POSITIVE, "kg·m²"),
    ),
}
LAB_EFFECTS = tuple(_EFFECT_FIELDS)


class Realism(NamedTuple):
    """The effects a run has and their values (SI), per effect a tuple in its table's order."""

    effects: frozenset[str]
    values: dict[str, tuple[float, ...]]

    def has(self, effect: str) -> bool:
        """Whether ``effect`` is on."""
        return effect in self.effects

    def actuator(self, actuator: ActuatorDescription) -> ActuatorDescription:
        """``actuator`` with the sensor and drive effects that are on."""
        cell, motor = actuator.load_cell, actuator.motor
        if self.has("load_cell_noise"):
            cell = cell._replace(noise_v_rms=self.values["load_cell_noise"][0])
        if self.has("mains_pickup"):
            tone_v, tone_hz = self.values["mains_pickup"]
            cell = cell._replace(tone_v=tone_v, tone_hz=tone_hz)
        if self.has("pwm_pickup"):
            pickup_v, pickup_hz = self.values["pwm_pickup"]
            cell = cell._replace(pickup_v=pickup_v, pickup_hz=pickup_hz)
        if self.has("drive_bandwidth"):
            motor = motor._replace(current_bandwidth_hz=self.values["drive_bandwidth"][0])
        if self.has("pwm_resolution"):
            motor = motor._replace(command_step_a=self.values["pwm_resolution"][0])
        if self.has("drive_foldback"):
            motor = motor._replace(foldback=True)
        screw = actuator.transmission
        if self.has("screw_friction"):
            # the efficiency becomes a friction that follows the load (``load_friction_force``)
            screw = screw._replace(coulomb_n=self.values["screw_friction"][0], efficiency=1.0,
                                   load_friction_fraction=1.0 / screw.efficiency - 1.0)
        if self.has("mount_damping"):
            screw = screw._replace(damping_n_s_per_m=self.values["mount_damping"][0])
        return dataclasses.replace(actuator, load_cell=cell, motor=motor, transmission=screw)

    @property
    def knee_friction(self) -> tuple[float, float]:
        """(Coulomb torque [N·m], smoothing velocity [rad/s]) of the knee joint (0 when off)."""
        if not self.has("knee_friction"):
            return 0.0, 1e-3
        coulomb_n_m, smoothing_rad_per_s = self.values["knee_friction"]
        return coulomb_n_m, smoothing_rad_per_s

    @property
    def knee_play_m(self) -> float:
        """Play in the knee's load path along its actuator [m] (0 when off)."""
        return self.values["knee_backlash"][0] if self.has("knee_backlash") else 0.0

    def clamp(self) -> tuple[float, float, float]:
        """(stiffness [N·m/rad], damping [N·m·s/rad], inertia [kg·m²]) of the inverted leg's
        clamp; a stiffness of 0 (rigid) when off."""
        if not self.has("clamp_compliance"):
            return 0.0, 0.0, 1.0
        frequency_hz, ratio, inertia = self.values["clamp_compliance"]
        omega = 2.0 * math.pi * frequency_hz
        return inertia * omega**2, 2.0 * ratio * inertia * omega, inertia


IDEAL = Realism(frozenset(), {})


def load_lab_profile(path: str | None = None) -> dict[str, tuple[float, ...]]:
    """The values of a lab profile file in SI (``None``: the built-in one), per effect.

    Raises:
        ParameterFileError: The file is unreadable, not TOML, or a field is wrong or missing.
    """
    document, source = read_toml_document(path, BUILTIN_PROFILE)
    reject_unknown(document, {"name", *LAB_EFFECTS}, source, prefix="")
    values = {}
    for effect, fields in _EFFECT_FIELDS.items():
        if effect not in document:
            keys = ", ".join(f.key for f in fields)
            raise ParameterFileError(source, effect, "missing", f"a table with {keys}")
        values[effect] = section(document[effect], source, effect, lambda *v: v, fields)
    return values


def realism_from_config(config: dict, supported: tuple[str, ...] = LAB_EFFECTS) -> Realism:
    """The realism a resolved configuration asks for; ``supported`` are the effects the
    scenario's plant has (an empty tuple: it runs ``ideal`` only).

    Raises:
        ConfigurationError: An unknown realism or effect, effects listed with ``ideal``, or
            ``lab`` where the scenario has no place for it.
    """
    # (a configuration built by hand, without these keys, is the ideal bench)
    realism, listed = config.get("realism", "ideal"), config.get("lab.effects", [])
    if realism not in REALISMS:
        raise ConfigurationError(f"realism = {realism!r} (allowed: {', '.join(REALISMS)})")
    if not isinstance(listed, list) or any(e not in LAB_EFFECTS for e in listed):
        raise ConfigurationError(f"lab.effects = {listed!r} (allowed: a list of "
                                 f"{', '.join(LAB_EFFECTS)}; empty: all)")  # fmt: skip
    if realism == "ideal":
        if listed:
            raise ConfigurationError(f"lab.effects = {listed!r} with realism = 'ideal' "
                                     "(allowed: an empty list, or realism = 'lab')")  # fmt: skip
        if config.get("lab.profile_file"):  # it would be read by nothing
            raise ConfigurationError(f"lab.profile_file = {config['lab.profile_file']!r} with "
                                     "realism = 'ideal' (allowed: '', or realism = 'lab')")
        return IDEAL
    if not supported:
        raise ConfigurationError("realism = 'lab': this scenario drives ideal joints with "
                                 "torques and has no sensors or drives to make real (allowed: "
                                 "'ideal'; 'lab' runs the force and hybrid scenarios)")  # fmt: skip
    unsupported = [e for e in listed if e not in supported]
    if unsupported:
        raise ConfigurationError(f"lab.effects: {', '.join(unsupported)} has no place in this "
                                 f"scenario (allowed: {', '.join(supported)})")  # fmt: skip
    values = load_lab_profile(config.get("lab.profile_file") or None)
    return Realism(frozenset(listed or supported), values)
