"""The host against the firmware emulator in its own process, over real TCP byte streams
(pyserial ``socket://``): the squat end to end, and each fault of the fault-injection list —
the fault reported, the drives safe at the end, the log kept up to the fault."""

from __future__ import annotations

import pytest

from adaptleg.hardware.host import Host, HostError, fault_line
from adaptleg.link.messages import FAULTS
from adaptleg.scenarios import get_scenario
from emulator_process import EmulatorProcess

SHORT = ("duration_s=2",)


def run_host(overrides=SHORT, inject=(), pace="lockstep", progress=None):
    """(the host's HardwareRun, the emulator's end report)."""
    config = get_scenario("squat").check(list(overrides))
    emulator = EmulatorProcess(overrides, inject, pace)
    try:
        host = Host(emulator.streams["knee"], emulator.streams["ankle"], "squat", config)
        result = host.run(float(config["duration_s"]), progress)
        return result, emulator.report()
    finally:
        emulator.kill()


def metric(result, key):
    return result.run.metrics[key].value


def assert_log_complete_up_to(result, seconds: float) -> None:
    """Every knee tick up to the end of the log has its row, and the log reaches ``seconds``."""
    assert metric(result, "link.missing_samples") == 0
    assert result.run.time_s[-1] >= seconds


@pytest.mark.slow
def test_the_20_lb_squat_over_sockets_is_the_simulated_one_within_a_tenth_of_a_degree():
    result, report = run_host(overrides=())
    simulated = get_scenario("squat").run()
    knee = metric(result, "knee.max_abs_position_error")
    assert result.ended == "completed" and result.faults == []
    assert len(result.run.time_s) == 20001
    assert abs(knee - simulated.metrics["knee.max_abs_position_error"].value) <= 0.1
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}


def test_a_short_squat_completes_and_leaves_both_boards_idle():
    result, report = run_host()
    assert result.ended == "completed", [fault_line(f) for f in result.faults]
    assert len(result.run.time_s) == 2001
    assert_log_complete_up_to(result, 2.0)
    assert metric(result, "knee.max_abs_position_error") < 0.2
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}


@pytest.mark.slow
@pytest.mark.parametrize("fraction", [0.01, 0.10])
@pytest.mark.parametrize("kind", ["drop", "corrupt"])
def test_a_lossy_link_loses_frames_but_not_the_run(kind, fraction):
    """Lost or damaged frames each way: commands are sent again until acked (and run once),
    telemetry lost is counted, damaged frames are counted by the boards and never executed."""
    result, report = run_host(inject=(f"{kind}_fraction={fraction}", "seed=3"))
    assert result.ended == "completed", [fault_line(f) for f in result.faults]
    assert report[f"frames_{'dropped' if kind == 'drop' else 'corrupted'}"] > 0
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}
    missing = metric(result, "link.missing_samples")
    assert missing < 3 * fraction * 2001  # the knee_fast frames lost, about that fraction
    if kind == "corrupt":
        assert metric(result, "link.knee_crc_errors") + metric(result, "link.ankle_crc_errors") > 0
    assert metric(result, "knee.max_abs_position_error") < 0.2  # a lost relay: one stale tick


@pytest.mark.slow
def test_a_host_stall_of_half_a_second_damps_both_joints():
    stalled = []

    def progress(done: float) -> None:
        if done > 0.4 and not stalled:
            stalled.append(done)
            import time

            time.sleep(0.5)

    result, report = run_host(overrides=("duration_s=3",), pace="realtime", progress=progress)
    assert result.ended == "fault"
    assert {f["fault"] for f in result.faults} == {FAULTS["heartbeat_lost"]}
    assert report["drives_safe"] and set(report["modes"].values()) == {"damping"}
    assert_log_complete_up_to(result, 1.0)


@pytest.mark.slow
@pytest.mark.parametrize(("inject", "board", "fault"), [
    ("stuck_knee_encoder_at_s=1.0", "knee", "encoder_stuck"),
    ("saturated_load_cell_at_s=1.0", "knee", "load_cell"),
])  # fmt: skip
def test_a_failed_sensor_stops_the_run_with_its_fault(inject, board, fault):
    result, report = run_host(inject=(inject,))
    assert result.ended == "fault"
    assert [(f["board"], f["fault"]) for f in result.faults] == [(board, FAULTS[fault])]
    assert "stopped at tick" in fault_line(result.faults[0])
    assert report["drives_safe"] and report["modes"]["ankle"] == "idle"
    assert report["modes"][board] == "fault"
    assert_log_complete_up_to(result, 1.0)


@pytest.mark.slow
def test_a_link_cut_mid_run_ends_the_run_and_the_watchdogs_damp_the_joints():
    result, report = run_host(inject=("cut_at_s=1.0",))
    assert result.ended == "link lost"
    assert report["drives_safe"] and set(report["modes"].values()) == {"damping"}
    assert_log_complete_up_to(result, 0.95)
    assert result.run.time_s[-1] <= 1.0


@pytest.mark.slow
def test_a_knee_board_reset_mid_run_is_reported_and_stops_the_other_board():
    result, report = run_host(inject=("knee_board_reset_at_s=1.0",))
    assert result.ended == "fault"
    assert [f["board"] for f in result.faults] == ["knee"]
    assert "restarted during the run (reset)" in fault_line(result.faults[0])
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}
    assert_log_complete_up_to(result, 0.95)


@pytest.mark.slow
def test_the_host_sets_other_gains_on_the_boards_and_runs_them():
    """Boards built for the squat, a host asked for other gains: it sends them (set_gain), and
    the run is the one of boards built with those gains."""
    tuned = ("duration_s=1", "knee.stiffness_n_m_per_deg=25",
             "ankle.kp=[180.0, 150.0]")
    config = get_scenario("squat").check(list(tuned))
    emulator = EmulatorProcess(("duration_s=1",))
    try:
        set_by_host = Host(emulator.streams["knee"], emulator.streams["ankle"], "squat",
                           config).run(1.0)  # fmt: skip
    finally:
        emulator.kill()
    built_with, _ = run_host(overrides=tuned)
    assert set_by_host.ended == built_with.ended == "completed"
    for name in ("q_knee_rad", "desired_force_knee_n", "current_ankle_1_a", "theta_2"):
        assert (set_by_host.run.signal(name) == built_with.run.signal(name)).all(), name


@pytest.mark.slow
def test_a_board_built_for_another_start_is_refused_in_one_line():
    config = get_scenario("squat").check(["duration_s=1", "initial.q2_deg=-5"])
    emulator = EmulatorProcess(("duration_s=1",))
    try:
        with pytest.raises(HostError, match="beyond what the host can set") as refused:
            Host(emulator.streams["knee"], emulator.streams["ankle"], "squat", config).connect()
    finally:
        emulator.kill()
    assert "\n" not in str(refused.value)
