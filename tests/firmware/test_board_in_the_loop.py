"""The knee board's C code in the simulated loop of Fig. 5.9, and its generated configuration."""

import pytest

import adaptleg
from adaptleg.analysis.tracking_metrics import joint_tracking_metrics
from adaptleg.firmware.config_header import GENERATED, board_header, knee_board_header
from adaptleg.firmware.host_library import firmware_directory
from adaptleg.scenarios import get_scenario


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_the_checked_in_configuration_headers_are_the_generators(board):
    """firmware/generated/*_board_config.h hold the numbers the simulator runs with."""
    checked_in = (firmware_directory().parent / GENERATED[board]).read_text()
    assert checked_in == board_header(board, "squat"), (
        f"regenerate: python -m adaptleg.firmware.config_header {board} squat > "
        f"{GENERATED[board]}"
    )


def test_the_header_changes_with_the_scenario():
    assert knee_board_header("squat", ["payload_lb=70"]) != knee_board_header("squat")
    assert "payload_lb=70" in knee_board_header("squat", ["payload_lb=70"])


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scenario", "overrides"),
    [("squat", {"payload_lb": 20.0}), ("squat", {"payload_lb": 70.0}), ("knee-regulation", {})],
    ids=["squat 20 lb", "squat 70 lb", "knee-regulation"],
)
def test_c_knee_board_in_the_loop_tracks_as_the_python_controllers(scenario, overrides):
    """Knee max |q − q_r| with the board's C code within 0.05° of the Python controllers' run."""
    from adaptleg.firmware.board_in_the_loop import run_with_c_boards

    config = get_scenario(scenario).check(overrides)
    with_c = run_with_c_boards(scenario, config)
    python = adaptleg.run(scenario, overrides)
    c_error = joint_tracking_metrics(with_c, "knee")["knee.max_abs_position_error"].value
    python_error = python.metrics["knee.max_abs_position_error"].value
    assert abs(c_error - python_error) <= 0.05, (c_error, python_error)


def test_the_knee_boards_force_loop_stops_integrating_at_the_drives_limit():
    """Anti-windup on the board: with the load cell stuck far from the set point (which the knee
    law moves on), the PI's command sits at the drive's peak current, on one side then the
    other, and its integral never moves further into the limit it sits at (with the PI
    unsaturated, the drive clipping after it, the integral wound on for as long as it lasted)."""
    import ctypes

    from adaptleg.firmware import bindings as fw
    from adaptleg.firmware.board_configs import knee_board_config
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config

    setup = hybrid_setup_from_config(get_scenario("squat").check([]))
    config = knee_board_config(setup)
    peak = setup.plant.knee_motor.peak_current_a
    assert (config.force.output_min, config.force.output_max) == (-peak, peak)
    init, tick, pins = fw.knee_board(fw.library())
    board = fw.CKneeBoard()
    init(ctypes.byref(board), ctypes.byref(config), setup.states.ankle_rate.x0,
         setup.states.knee_rate.x0)  # fmt: skip
    pins.knee_encoder_counts = round(setup.states.knee_rate.x0)
    pins.load_cell_adc = 0  # far from any set point: the loop asks for all the current
    integral, sides, limited = board.force.integral, set(), 0
    for _ in range(3000):
        tick(ctypes.byref(board), ctypes.byref(config), round(setup.states.ankle_rate.x0))
        if board.limited:
            assert abs(board.current_a) == peak
            side = 1.0 if board.force.output > 0.0 else -1.0  # the limit it sits at
            assert side * (board.force.integral - integral) <= 0.0  # never further into it
            sides, limited = sides | {side}, limited + 1
        integral = board.force.integral
    assert sides == {-1.0, 1.0} and limited > 2900  # at the limits all but the crossing
