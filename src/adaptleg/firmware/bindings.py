"""ctypes mirrors of the firmware's parameter and state structs, and one step call per law.

Each ``C*`` class has the fields of its C struct in the same order (``firmware/include``), and
names that struct in ``c_type``: tests/firmware/test_struct_layouts.py compiles the headers and
checks every size and offset against C's ``sizeof``/``offsetof``. The
``*_params`` functions convert the Python gains (float64) to them (float32, as the boards hold
them). ``c_step`` calls a C step on a struct state it updates in place.
"""

from __future__ import annotations

import ctypes
import math
from ctypes import POINTER, c_float, c_uint32

from adaptleg.firmware.host_library import host_library

F3 = c_float * 3
F2 = c_float * 2
F6 = c_float * 6


class CLowPassParams(ctypes.Structure):
    c_type = "al_low_pass_params"
    _fields_ = [("cutoff_hz", c_float), ("period_s", c_float), ("alpha", c_float)]


class CLowPassState(ctypes.Structure):
    c_type = "al_low_pass_state"
    _fields_ = [("version", c_uint32), ("value", c_float), ("output", c_float),
                ("primed", c_uint32), ("fault_count", c_uint32)]  # fmt: skip


class CAIVSDEParams(ctypes.Structure):
    c_type = "al_aivsde_params"
    _fields_ = [(name, c_float) for name in ("k1", "k2", "kb", "alpha_r", "mu")]


class CAIVSDEState(ctypes.Structure):
    c_type = "al_aivsde_state"
    _fields_ = [("version", c_uint32), ("x0", c_float), ("integral", c_float), ("k_r", c_float),
                ("estimate", c_float), ("fault_count", c_uint32)]  # fmt: skip


class CForcePIParams(ctypes.Structure):
    c_type = "al_force_pi_params"
    _fields_ = [
        (name, c_float) for name in ("kp", "ki", "kp_slope", "kp_max", "output_min", "output_max")
    ]


class CForcePIState(ctypes.Structure):
    c_type = "al_force_pi_state"
    _fields_ = [("version", c_uint32), ("integral", c_float), ("output", c_float),
                ("fault_count", c_uint32)]  # fmt: skip


class CActuatorGeometry(ctypes.Structure):
    c_type = "al_actuator_geometry"
    _fields_ = [(name, c_float) for name in ("x1", "y1", "x2", "y2")]


class CKneeParams(ctypes.Structure):
    c_type = "al_knee_params"
    _fields_ = [("omega_n", c_float), ("zeta", c_float), ("lambda_p", c_float),
                ("period_s", c_float), ("transition", F6), ("stiffness", c_float),
                ("damping", c_float), ("adaptation_gain", F3), ("theta_max", c_float),
                ("theta_epsilon", c_float), ("knee_actuator", CActuatorGeometry),
                ("use_knee_velocity_term", c_uint32), ("gravity_m_per_s2", c_float)]  # fmt: skip


class CKneeState(ctypes.Structure):
    c_type = "al_knee_state"
    _fields_ = [("version", c_uint32), ("reference_position", c_float),
                ("reference_velocity", c_float), ("theta", F3), ("adaptation_rate", F3),
                ("error", c_float), ("velocity_error", c_float), ("desired_torque", c_float),
                ("force", c_float), ("fault_count", c_uint32)]  # fmt: skip


def _declare(library: ctypes.CDLL) -> ctypes.CDLL:
    f = c_float
    steps = {
        "al_low_pass_step": [POINTER(CLowPassParams), POINTER(CLowPassState), f, f],
        "al_aivsde_step": [POINTER(CAIVSDEParams), POINTER(CAIVSDEState), f, f],
        "al_force_pi_step": [POINTER(CForcePIParams), POINTER(CForcePIState), f, f, f],
        "al_knee_step": [POINTER(CKneeParams), POINTER(CKneeState), f, f, f, f, POINTER(F2), f,
                         f, f, f],  # fmt: skip
        "al_moment_arm": [POINTER(CActuatorGeometry), f],
    }
    for name, arguments in steps.items():
        function = getattr(library, name)
        function.argtypes = arguments
        function.restype = c_float
    library.al_sincosf.argtypes = [f, POINTER(f), POINTER(f)]
    library.al_sincosf.restype = None
    return library


def library() -> ctypes.CDLL:
    """The host library with its step functions' signatures declared."""
    return _declare(host_library())


def geometry(actuator) -> CActuatorGeometry:
    """An ``ActuatorGeometry`` [m] as the boards hold it."""
    return CActuatorGeometry(actuator.x1_m, actuator.y1_m, actuator.x2_m, actuator.y2_m)


def low_pass_params(params, period_s: float) -> CLowPassParams:
    """The filter for the board's period: α = 1 − exp(−2π·f_c·T) computed here (float64, then
    rounded), as the Python step computes it."""
    alpha = -math.expm1(-2.0 * math.pi * params.cutoff_hz * period_s)
    return CLowPassParams(params.cutoff_hz, period_s, alpha)


def aivsde_params(params) -> CAIVSDEParams:
    return CAIVSDEParams(params.k1, params.k2, params.kb, params.alpha_r, params.mu)


def force_pi_params(params) -> CForcePIParams:
    return CForcePIParams(params.kp, params.ki, params.kp_slope, params.kp_max,
                          params.output_min, params.output_max)  # fmt: skip


def knee_params(params) -> CKneeParams:
    """``KneeAdaptiveParams`` prepared for a period (``gains_for_period``) as the knee board's."""
    ref = params.reference
    if not ref.period_s > 0:
        raise ValueError("knee_params: the gains have no period (use gains_for_period first)")
    return CKneeParams(
        float(ref.omega_n_rad_per_s[0]), float(ref.zeta[0]), float(ref.lambda_p_per_s[0]),
        ref.period_s, F6(*ref.transition[0]), params.stiffness, params.damping,
        F3(*params.adaptation_gain), params.theta_max, params.theta_epsilon,
        geometry(params.knee_actuator), int(params.use_knee_velocity_term),
        params.gravity_m_per_s2,
    )  # fmt: skip


def knee_state(state) -> CKneeState:
    """A ``KneeAdaptiveState`` as the board's struct (version 1)."""
    return CKneeState(
        1, state.reference_position, state.reference_velocity, F3(*state.theta),
        F3(*state.adaptation_rate), state.error, state.velocity_error, state.desired_torque,
        state.force, state.fault_count,
    )  # fmt: skip


class CKneeBoardConfig(ctypes.Structure):
    c_type = "al_knee_board_config"
    _fields_ = [("knee", CKneeParams), ("force", CForcePIParams), ("filter", CLowPassParams),
                ("estimator", CAIVSDEParams), ("fast_period_s", c_float),
                ("ticks_per_knee_period", c_uint32), ("rad_per_count", c_float),
                ("knee_counts_min", ctypes.c_int32), ("knee_counts_max", ctypes.c_int32),
                ("ankle_counts_min", ctypes.c_int32), ("ankle_counts_max", ctypes.c_int32),
                ("adc_max_counts", c_uint32),
                ("counts_per_newton", c_float), ("zero_force_counts", c_float),
                ("command_sign", c_float), ("peak_current_a", c_float), ("offset_rad", c_float),
                ("amplitude_rad", c_float), ("omega_rad_per_s", c_float), ("phase_rad", c_float),
                ("q2_0", c_float), ("theta0", F3), ("force_integral0", c_float),
                ("k_r0", c_float)]  # fmt: skip


class CKneeBoard(ctypes.Structure):
    c_type = "al_knee_board"
    _fields_ = [("version", c_uint32), ("knee", CKneeState), ("force", CForcePIState),
                ("filter", CLowPassState), ("ankle_rate", CAIVSDEState),
                ("knee_rate", CAIVSDEState), ("knee_counts", ctypes.c_int32),
                ("ankle_counts", ctypes.c_int32), ("adc", c_uint32), ("measured_n", c_float),
                ("q1", c_float), ("q2", c_float), ("dq1", c_float),
                ("dq2", c_float), ("set_point_n", c_float), ("current_a", c_float),
                ("limited", c_uint32), ("ticks", c_uint32)]  # fmt: skip


class CHostPins(ctypes.Structure):
    """The host HAL's pins (``firmware/hal/al_hal_host.h``)."""

    c_type = "al_hal_host_pins"
    _fields_ = [("knee_encoder_counts", ctypes.c_int32), ("load_cell_adc", c_uint32),
                ("drive_duty", c_float), ("drive_forward", ctypes.c_int32),
                ("ankle_encoder_counts", ctypes.c_int32), ("roll_encoder_counts", ctypes.c_int32),
                ("ankle_duty", F2), ("ankle_forward", ctypes.c_int32 * 2),
                ("restart_cause", c_uint32)]  # fmt: skip


def knee_board(library: ctypes.CDLL):
    """(init, tick, pins) of the knee board in the host build."""
    library.al_knee_board_init.argtypes = [POINTER(CKneeBoard), POINTER(CKneeBoardConfig), c_float,
                                           c_float]  # fmt: skip
    library.al_knee_board_init.restype = None
    library.al_knee_board_tick.argtypes = [POINTER(CKneeBoard), POINTER(CKneeBoardConfig),
                                           ctypes.c_int32]  # fmt: skip
    library.al_knee_board_tick.restype = None
    pins = CHostPins.in_dll(library, "al_hal_host")
    return library.al_knee_board_init, library.al_knee_board_tick, pins


class CAnklePIDParams(ctypes.Structure):
    c_type = "al_ankle_pid_params"
    _fields_ = [("kp", F2), ("ki", F2), ("kd", F2), ("period_s", c_float),
                ("derivative_alpha", c_float), ("current_min", c_float),
                ("current_max", c_float)]  # fmt: skip


class CAnklePIDState(ctypes.Structure):
    c_type = "al_ankle_pid_state"
    _fields_ = [("version", c_uint32), ("integral", F2), ("previous_error", F2),
                ("derivative", F2), ("currents", F2), ("primed", c_uint32),
                ("fault_count", c_uint32)]  # fmt: skip


def ankle_pid_params(params, period_s: float) -> CAnklePIDParams:
    """The PID for the board's period: the derivative filter's α = 1 − exp(−T/τ) computed here
    (float64, then rounded), as the Python step computes it."""
    tau = params.derivative_time_constant_s
    alpha = 1.0 if tau == 0.0 else -math.expm1(-period_s / tau)
    return CAnklePIDParams(F2(*params.kp), F2(*params.ki), F2(*params.kd), period_s, alpha,
                           params.current_min, params.current_max)  # fmt: skip


def ankle_pid_state(state) -> CAnklePIDState:
    return CAnklePIDState(1, F2(*state.integral), F2(*state.previous_error),
                          F2(*state.derivative), F2(*state.currents), int(state.primed),
                          state.fault_count)  # fmt: skip


def declare_ankle_pid(library: ctypes.CDLL):
    """``al_ankle_pid_step`` with its signature."""
    step = library.al_ankle_pid_step
    step.argtypes = [POINTER(CAnklePIDParams), POINTER(CAnklePIDState), POINTER(F2), POINTER(F2),
                     c_float]  # fmt: skip
    step.restype = None
    return step


class CAnkleBoardConfig(ctypes.Structure):
    c_type = "al_ankle_board_config"
    _fields_ = [("pid", CAnklePIDParams), ("fast_period_s", c_float), ("rad_per_count", c_float),
                ("squat_slope", c_float), ("command_sign", c_float), ("peak_current_a", c_float),
                ("pitch_integral0", c_float), ("counts_min", ctypes.c_int32),
                ("counts_max", ctypes.c_int32)]  # fmt: skip


class CAnkleBoard(ctypes.Structure):
    c_type = "al_ankle_board"
    _fields_ = [("version", c_uint32), ("pid", CAnklePIDState),
                ("pitch_counts", ctypes.c_int32), ("roll_counts", ctypes.c_int32),
                ("knee_counts", ctypes.c_int32), ("pitch", c_float),
                ("roll", c_float), ("knee", c_float), ("held", F2), ("damping", c_uint32),
                ("desired_pitch", c_float),
                ("current_a", F2), ("limited", c_uint32), ("ticks", c_uint32)]  # fmt: skip


def ankle_board(library: ctypes.CDLL):
    """(init, tick) of the ankle board in the host build."""
    library.al_ankle_board_init.argtypes = [POINTER(CAnkleBoard), POINTER(CAnkleBoardConfig)]
    library.al_ankle_board_init.restype = None
    library.al_ankle_board_tick.argtypes = [POINTER(CAnkleBoard), POINTER(CAnkleBoardConfig),
                                            ctypes.c_int32]  # fmt: skip
    library.al_ankle_board_tick.restype = None
    return library.al_ankle_board_init, library.al_ankle_board_tick
