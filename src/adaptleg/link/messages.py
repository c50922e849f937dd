"""Every message of the link: its type code, who sends it, its fields (docs/protocol.md).

This table is the one source of the layouts: the Python codec (``codec``) packs with it, and the
firmware's C codec (``firmware/generated/al_messages.h``) is generated from it (``python -m
adaptleg.firmware.message_codec``); a test packs in one and unpacks in the other. Fields are
little-endian, without padding, in the order listed.
"""

from __future__ import annotations

import math
from typing import NamedTuple

# struct's codes, their C types and sizes.
C_TYPES = {"B": "uint8_t", "H": "uint16_t", "I": "uint32_t", "i": "int32_t", "f": "float"}
SIZES = {"B": 1, "H": 2, "I": 4, "i": 4, "f": 4}

BOARDS = {"knee": 1, "ankle": 2}
JOINTS = {"ankle_pitch": 1, "knee": 2, "ankle_roll": 3}
FIRMWARE_VERSION = 1


class Field(NamedTuple):
    name: str
    code: str  # struct's format character
    unit: str
    meaning: str


class Message(NamedTuple):
    name: str
    code: int
    sender: str  # "host" or "board"
    fields: tuple[Field, ...]
    meaning: str

    @property
    def payload_bytes(self) -> int:
        return sum(SIZES[f.code] for f in self.fields)


def _f(name: str, code: str, unit: str = "-", meaning: str = "") -> Field:
    return Field(name, code, unit, meaning)


# The board's modes: what it does with its drives.
MODES = {
    "idle": 0,  # drives at zero current; the state after power-up and after stop
    "running": 1,  # the controllers drive the joint
    "damping": 2,  # drives damp the joint's motion, i = -b·q̇ (latched: heartbeat lost, or asked)
    "fault": 3,  # stopped by a fault: drives at zero current, latched until clear_fault
}

# Why a board stopped (fault messages, the slow telemetry's last fault).
FAULTS = {
    "none": 0,
    "heartbeat_lost": 1,  # no valid frame from the host for the timeout: damping, latched
    "encoder": 2,  # N consecutive invalid encoder words
    "load_cell": 3,  # N consecutive ADC readings at a rail or invalid
    "current_limit": 4,  # the drive's current at its limit for N consecutive ticks
    "joint_limit": 5,  # a joint outside its range
    "encoder_stuck": 6,  # the reference moved, the encoder's reading did not
    "relay_lost": 7,  # no relayed position from the other board for the timeout while running
    "tick_overrun": 8,  # the program's tick outran its 1 ms period N times in a row
}

# Why a board last started (boot, hello_reply): the TM4C123's reset cause register (RESC).
RESTARTS = {
    "power_up": 0,  # power-on (or nothing else recorded)
    "watchdog": 1,  # its watchdog: a tick stalled for 10 ms (firmware/README.md)
    "reset": 2,  # the reset pin, a brown-out, or software
}

# The status of an ack.
STATUS = {
    "ok": 0,
    "unknown_type": 1,  # no such message (for this board)
    "bad_length": 2,  # the payload's size is not the message's
    "not_now": 3,  # not allowed in the board's mode (e.g. set_gain while running)
    "bad_value": 4,  # a gain id that does not exist, a value that is not finite
}

_STATE = (_f("mode", "B", "-", "MODES"), _f("fault", "B", "-", "FAULTS: the last"))
LINK_COUNTS = (  # what each board's slow telemetry says of its links
    _f("crc_errors", "H", "-", "frames dropped for a failed CRC (wraps)"),
    _f("lost_frames", "H", "-", "host frames missed: gaps in their sequence numbers (wraps)"),
    *(_f(f"{link}uart_{kind}", "H", "-", f"{what} (wraps)")
      for link, whose in (("", "the host link's"), ("peer_", "the peer link's"))
      for kind, what in (("overruns", f"receptions {whose} UART lost: its FIFO or ring full"),
                         ("framing_errors", f"bytes {whose} UART dropped: no stop bit, a break"),
                         ("parity_errors", f"bytes {whose} UART dropped: parity failed"))),
)

MESSAGES: tuple[Message, ...] = (
    Message("hello", 0x01, "host", (), "who are you: the board answers hello_reply"),
    Message("start", 0x02, "host", (_f("fast_telemetry", "B", "-", "1: telemetry at 1 kHz"),),
            "start the run from the joints' present angles (from idle)"),  # fmt: skip
    Message("stop", 0x03, "host", (), "end the run: drives to zero current, idle"),
    Message("set_gain", 0x04, "host",
            (_f("gain", "H", "-", "GAINS"), _f("value", "f", "GAINS", "the new value")),
            "set one gain or limit (idle only)"),  # fmt: skip
    Message("set_trajectory", 0x05, "host",
            (_f("offset_rad", "f", "rad"), _f("amplitude_rad", "f", "rad"),
             _f("omega_rad_per_s", "f", "rad/s"), _f("phase_rad", "f", "rad")),
            "the knee's desired angle offset + amplitude·sin(omega·t + phase), idle only"),
    # fmt: skip
    Message("set_mode", 0x06, "host", (_f("mode", "B", "-", "idle or damping"),),
            "drives off (idle) or damping, at any time"),  # fmt: skip
    Message("heartbeat", 0x07, "host", (),
            "nothing else to say (any valid frame feeds the watchdog)"),  # fmt: skip
    Message("clear_fault", 0x08, "host", (), "leave fault or latched damping for idle"),
    Message("relay", 0x09, "host",
            (_f("joint", "B", "-", "JOINTS"), _f("counts", "i", "counts", "the encoder's word"),
             _f("tick", "I", "ticks", "the source board's tick")),
            "the other board's joint angle (sec. 2.2.3)"),  # fmt: skip
    Message("emulation", 0x0A, "host", (),
            "what leg do you emulate: the emulator answers emulation_reply, a board (which "
            "emulates none) acks unknown_type"),  # fmt: skip
    Message("hello_reply", 0x81, "board",
            (_f("board", "B", "-", "BOARDS"), _f("protocol", "B", "-", "PROTOCOL_VERSION"),
             _f("firmware", "H", "-", "FIRMWARE_VERSION"),
             _f("config_crc", "H", "-", "CRC-16 of the board's configuration struct"), *_STATE,
             _f("restart", "B", "-", "RESTARTS: why it last started")),
            "the answer to hello"),  # fmt: skip
    Message("ack", 0x82, "board",
            (_f("type", "B", "-", "the message acked"), _f("sequence", "H", "-", "its sequence"),
             _f("status", "B", "-", "STATUS")),
            "the answer to every host message but relay and heartbeat"),  # fmt: skip
    Message("boot", 0x83, "board", (_f("board", "B", "-", "BOARDS"), _f("firmware", "H"),
                                    _f("restart", "B", "-", "RESTARTS: why it started")),
            "sent once after power-up or reset: a reset mid-run is seen"),  # fmt: skip
    Message("emulation_reply", 0x84, "board",
            (_f("payload_kg", "f", "kg", "the emulated leg's payload"),
             _f("leg_crc", "H", "-", "CRC-16 of the emulated leg's plant")),
            "the emulator's answer to emulation (never a board's)"),  # fmt: skip
    Message("position", 0x89, "board",
            (_f("joint", "B", "-", "JOINTS"), _f("counts", "i", "counts"),
             _f("tick", "I", "ticks")),
            "the board's joint angle, every tick in every mode (the host relays it)"),  # fmt: skip
    Message("fault", 0x90, "board",
            (_f("fault", "B", "-", "FAULTS"), _f("tick", "I", "ticks"),
             _f("value", "f", "-", "the reading or figure that tripped it"),
             _f("mode", "B", "-", "the safe mode entered")),
            "a fault: sent when it happens"),  # fmt: skip
    Message("knee_fast", 0x91, "board",
            (_f("tick", "I", "ticks"), _f("knee_counts", "i", "counts"),
             _f("ankle_counts", "i", "counts", "relayed, as used"),
             _f("ankle_tick", "I", "ticks", "the ankle board's tick of that angle"),
             _f("dq_ankle", "f", "rad/s", "AIVSDE"), _f("dq_knee", "f", "rad/s", "AIVSDE"),
             _f("adc", "H", "counts", "the load cell's ADC"),
             _f("force_n", "f", "N", "filtered, calibrated"),
             _f("set_point_n", "f", "N", "the knee law's force"),
             _f("current_a", "f", "A", "commanded, after the limit"),
             _f("limited", "B", "-", "1: the limit cut it")),
            "the knee board's 1 kHz signals (every tick, or every 10th)"),  # fmt: skip
    Message("knee_slow", 0x92, "board",
            (_f("tick", "I", "ticks"), _f("reference_rad", "f", "rad",
                                                 "q_r of the next sample (the law advanced it)"),
             _f("reference_rad_per_s", "f", "rad/s"), _f("theta_1", "f", "N·m"),
             _f("theta_2", "f", "N·m"), _f("theta_3", "f", "kg·m²"),
             _f("error_rad", "f", "rad", "e (5.13)"), _f("torque_nm", "f", "N·m", "tau_d (5.23)"),
             _f("knee_faults", "H", "-", "the knee law's consecutive faults"),
             _f("force_faults", "H", "-", "the force loop's"), *LINK_COUNTS, *_STATE),
            "the knee law's 100 Hz signals, before that tick's knee_fast"),  # fmt: skip
    Message("ankle_fast", 0x93, "board",
            (_f("tick", "I", "ticks"), _f("pitch_counts", "i", "counts"),
             _f("roll_counts", "i", "counts"), _f("knee_counts", "i", "counts", "relayed"),
             _f("desired_pitch_rad", "f", "rad", "(5.47)"), _f("current_1_a", "f", "A"),
             _f("current_2_a", "f", "A"), _f("limited", "B", "-")),
            "the ankle board's 1 kHz signals"),  # fmt: skip
    Message("ankle_slow", 0x94, "board",
            (_f("tick", "I", "ticks"), _f("integral_pitch", "f", "rad·s"),
             _f("integral_roll", "f", "rad·s"), _f("pid_faults", "H", "-"), *LINK_COUNTS, *_STATE),
            "the ankle board's 100 Hz signals"),  # fmt: skip
)

BY_NAME = {m.name: m for m in MESSAGES}
# code → name, for reports
MODE_NAMES = {code: name for name, code in MODES.items()}
FAULT_NAMES = {code: name for name, code in FAULTS.items()}
STATUS_NAMES = {code: name for name, code in STATUS.items()}
RESTART_NAMES = {code: name for name, code in RESTARTS.items()}
BY_CODE = {m.code: m for m in MESSAGES}


class Gain(NamedTuple):
    """A gain ``set_gain`` sets: the board refuses (``bad_value``) a value outside
    [minimum, maximum]."""

    name: str
    gain_id: int
    board: str
    unit: str
    minimum: float = 0.0  # gains: K, Γ, λ_p, k_p, k_i, k_d ≥ 0 (a negative one inverts its loop)
    maximum: float = math.inf


# A joint's bounds lie within a turn about its zero: the absolute encoder's range (±π).
_JOINT = {"minimum": -math.pi, "maximum": math.pi}
# The squat law q_1,d = slope·q2 (5.47) keeps the hip over the ankle: |slope| < 1 for any leg.
_SLOPE = {"minimum": -1.0, "maximum": 1.0}

# What set_gain can set: id → the board's configuration field it writes (the name says which).
GAINS: tuple[Gain, ...] = (
    Gain("knee.stiffness", 1, "knee", "N·m/rad"), Gain("knee.damping", 2, "knee", "N·m·s/rad"),
    Gain("knee.lambda_p", 3, "knee", "1/s"), Gain("knee.adaptation_gain_1", 4, "knee", "-"),
    Gain("knee.adaptation_gain_2", 5, "knee", "-"), Gain("knee.adaptation_gain_3", 6, "knee", "-"),
    Gain("force.kp", 7, "knee", "-"), Gain("force.ki", 8, "knee", "1/s"),
    Gain("knee_safety.damping_nm_s_per_rad", 16, "knee", "N·m·s/rad"),
    Gain("knee_safety.joint_min_rad", 17, "knee", "rad", **_JOINT),
    Gain("knee_safety.joint_max_rad", 18, "knee", "rad", **_JOINT),
    Gain("ankle.kp_pitch", 32, "ankle", "A/rad"), Gain("ankle.ki_pitch", 33, "ankle", "A/(rad·s)"),
    Gain("ankle.kd_pitch", 34, "ankle", "A·s/rad"),
    Gain("ankle.squat_slope", 35, "ankle", "-", **_SLOPE),
    Gain("ankle_safety.damping_a_s_per_rad", 48, "ankle", "A·s/rad"),
    Gain("ankle_safety.joint_min_rad", 49, "ankle", "rad", **_JOINT),
    Gain("ankle_safety.joint_max_rad", 50, "ankle", "rad", **_JOINT),
)  # fmt: skip
