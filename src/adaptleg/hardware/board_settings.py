"""What a host can change on a board without a new firmware build: the gains of ``set_gain``
(``link.messages.GAINS``) and the knee's trajectory (``set_trajectory``), read from the
configuration structs the scenario gives, so that a host can bring a board to a scenario that
differs from its build only in those (other gains to tune or compare on the leg).

Each gain's field: the firmware's ``gain()`` of each board program says the same; a test sets
every gain on the boards' programs and checks their configuration CRC against these fields.
"""

from __future__ import annotations

import math

from adaptleg.errors import ConfigurationError
from adaptleg.link.messages import GAINS

# gain name → (struct: "config" or "safety", attribute path, index or None)
GAIN_FIELDS: dict[str, tuple[str, str, int | None]] = {
    "knee.stiffness": ("config", "knee.stiffness", None),
    "knee.damping": ("config", "knee.damping", None),
    "knee.lambda_p": ("config", "knee.lambda_p", None),
    "knee.adaptation_gain_1": ("config", "knee.adaptation_gain", 0),
    "knee.adaptation_gain_2": ("config", "knee.adaptation_gain", 1),
    "knee.adaptation_gain_3": ("config", "knee.adaptation_gain", 2),
    "force.kp": ("config", "force.kp", None),
    "force.ki": ("config", "force.ki", None),
    "knee_safety.damping_nm_s_per_rad": ("safety", "damping_gain", None),
    "knee_safety.joint_min_rad": ("safety", "joint_min_rad", None),
    "knee_safety.joint_max_rad": ("safety", "joint_max_rad", None),
    "ankle.kp_pitch": ("config", "pid.kp", 0),
    "ankle.ki_pitch": ("config", "pid.ki", 0),
    "ankle.kd_pitch": ("config", "pid.kd", 0),
    "ankle.squat_slope": ("config", "squat_slope", None),
    "ankle_safety.damping_a_s_per_rad": ("safety", "damping_gain", None),
    "ankle_safety.joint_min_rad": ("safety", "joint_min_rad", None),
    "ankle_safety.joint_max_rad": ("safety", "joint_max_rad", None),
}
TRAJECTORY_FIELDS = ("offset_rad", "amplitude_rad", "omega_rad_per_s", "phase_rad")


def _resolve(structs: dict, gain: str):
    which, path, index = GAIN_FIELDS[gain]
    *parents, leaf = path.split(".")
    node = structs[which]
    for part in parents:
        node = getattr(node, part)
    return node, leaf, index


def gain_value(config, safety, gain: str) -> float:
    """The value of ``gain`` in a board's configuration and safety structs."""
    node, leaf, index = _resolve({"config": config, "safety": safety}, gain)
    value = getattr(node, leaf)
    return float(value if index is None else value[index])


def set_gain_value(config, safety, gain: str, value: float) -> None:
    """Write ``value`` into ``gain``'s field (what the board does with ``set_gain``)."""
    node, leaf, index = _resolve({"config": config, "safety": safety}, gain)
    if index is None:
        setattr(node, leaf, value)
    else:
        getattr(node, leaf)[index] = value


def board_settings(board: str, config, safety) -> list[tuple[str, dict]]:
    """The messages that bring ``board`` to ``config`` and ``safety`` as far as they can:
    (message, fields) for every gain of the board, and the knee's trajectory. A joint's range
    is set as minimum −π, maximum, minimum: each bound is then accepted whatever range the board
    had (it refuses a minimum at or above its maximum).

    Raises:
        ConfigurationError: A gain outside the range the boards accept (``GAINS``).
    """
    messages = []
    for g in GAINS:
        if g.board != board:
            continue
        value = gain_value(config, safety, g.name)
        if not g.minimum <= value <= g.maximum:
            raise ConfigurationError(f"{g.name} = {value:g}: outside what the {board} board "
                                     f"accepts (allowed: {g.minimum:g} to {g.maximum:g} {g.unit})")
        if g.name == "force.kp" and value > config.force.kp_max:
            raise ConfigurationError(f"force.kp = {value:g}: above its schedule's bound "
                                     f"kp_max = {config.force.kp_max:g} (the knee board "
                                     "refuses it)")  # fmt: skip
        if g.name.endswith("joint_min_rad"):  # widened now, set once the maximum is
            messages.append(("set_gain", {"gain": g.gain_id, "value": -math.pi}))
            minimum = ("set_gain", {"gain": g.gain_id, "value": value})
            continue
        messages.append(("set_gain", {"gain": g.gain_id, "value": value}))
        if g.name.endswith("joint_max_rad"):
            messages.append(minimum)
    if board == "knee":
        messages.append(("set_trajectory", {f: float(getattr(config, f))
                                            for f in TRAJECTORY_FIELDS}))  # fmt: skip
    return messages
