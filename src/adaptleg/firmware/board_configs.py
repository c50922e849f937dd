"""The boards' configuration structs from a scenario's setup: the numbers the Python
controllers run with, as the boards hold them (float32).

One source for every user of a board's configuration: the host sends it, ``config_header``
writes it into the boards' C headers, the board-in-the-loop and the emulator run with it.
"""

from __future__ import annotations

import math

from adaptleg.control.knee_adaptive import KneeAdaptiveParams
from adaptleg.errors import ConfigurationError
from adaptleg.firmware import bindings as fw
from adaptleg.scenarios.hybrid_setup import HybridSetup
from adaptleg.simulation.sensors import counts_per_newton, zero_force_counts


def knee_board_config(setup: HybridSetup) -> fw.CKneeBoardConfig:
    """The board's configuration from the scenario's setup: the same numbers the Python
    controllers run with, as float32.

    Raises:
        ConfigurationError: The setup's knee law is not the thesis's (5.22)–(5.28), the one the
            board runs.
    """
    c = setup.controllers
    if not isinstance(c.knee, KneeAdaptiveParams):
        raise ConfigurationError(
            f"the knee board runs the thesis's knee law (controller = adaptive, pd, "
            f"computed-torque or ideal); this setup's knee law has {type(c.knee).__name__} gains "
            "(simulation only)"
        )
    chain = c.load_cell
    fast = setup.timing.controller_period_s
    trajectory = setup.trajectory
    motor = setup.plant.knee_motor
    step = 2.0 * math.pi / 2.0**c.encoder_bits
    half_turn = 2 ** (c.encoder_bits - 1)  # an absolute encoder's word, as a signed count

    return fw.CKneeBoardConfig(
        fw.knee_params(c.knee), fw.force_pi_params(c.force),
        fw.low_pass_params(c.force_filter, fast), fw.aivsde_params(c.estimator), fast,
        setup.knee_steps // setup.timing.controller_steps, step,
        -half_turn, half_turn - 1, -half_turn, half_turn - 1, int(chain.adc_levels) - 1,
        counts_per_newton(chain), zero_force_counts(chain), motor.command_sign,
        motor.peak_current_a, float(trajectory.offset_rad[0]), float(trajectory.amplitude_rad[0]),
        float(trajectory.omega_rad_per_s[0]), float(trajectory.phase_rad[0]),
        float(setup.x0[1]), fw.F3(*setup.states.knee.theta), setup.force_state.integral,
        setup.states.ankle_rate.k_r,
    )  # fmt: skip


def ankle_board_config(setup: HybridSetup) -> fw.CAnkleBoardConfig:
    """The ankle board's configuration from the scenario's setup, as float32."""
    c = setup.controllers
    fast = setup.timing.controller_period_s
    motor = setup.plant.ankle_motor
    half_turn = 2 ** (c.encoder_bits - 1)  # an absolute encoder's word, as a signed count
    return fw.CAnkleBoardConfig(
        fw.ankle_pid_params(c.ankle, fast), fast, 2.0 * math.pi / 2.0**c.encoder_bits,
        c.squat_slope, motor.command_sign, motor.peak_current_a,
        float(setup.ankle_state.integral[0]), -half_turn, half_turn - 1,
    )  # fmt: skip
