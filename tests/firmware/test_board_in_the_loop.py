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
