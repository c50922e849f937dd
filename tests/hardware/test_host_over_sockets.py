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
    telemetry lost is counted, damaged frames are counted by the boards and never executed. A
    link that loses 1 % completes; one that loses 10 % runs to the end but fails ("link lossy",
    past ``LOSSY_LINK_FRACTION``), its log kept. A lost ankle record's row holds the ankle's
    last: both joints' errors stay those of a clean link (a lost relay is one stale tick)."""
    from adaptleg.hardware.host import LOSSY_LINK_FRACTION

    result, report = run_host(inject=(f"{kind}_fraction={fraction}", "seed=3"))
    lost = metric(result, "link.lost_fraction")
    assert 0.5 * fraction < lost < 2 * fraction
    expected = "completed" if fraction < LOSSY_LINK_FRACTION else "link lossy"
    assert result.ended == expected, [fault_line(f) for f in result.faults]
    assert result.run.time_s[-1] > 1.99
    assert report[f"frames_{'dropped' if kind == 'drop' else 'corrupted'}"] > 0
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}
    missing = metric(result, "link.missing_samples")
    assert missing < 3 * fraction * 2001  # the knee_fast frames lost, about that fraction
    if kind == "corrupt":
        assert metric(result, "link.knee_crc_errors") + metric(result, "link.ankle_crc_errors") > 0
    assert metric(result, "knee.max_abs_position_error") < 0.2  # a lost relay: one stale tick
    assert metric(result, "ankle.max_abs_position_error") < 0.2


@pytest.mark.slow
def test_a_host_stall_damps_both_joints():
    """The host stops talking for 2 s (twenty of the boards' 100 ms heartbeat timeouts) in a
    real-time run: both boards lose its heartbeat and damp their joints, the log is whole up to
    there. (On a loaded machine the host can stall before the deliberate stall: the same fault,
    sooner; so the test asks for that fault and a whole log, not for the time it came.)"""
    stalled = []

    def progress(done: float) -> None:
        if done > 0.4 and not stalled:
            stalled.append(done)
            import time

            time.sleep(2.0)

    result, report = run_host(overrides=("duration_s=3",), pace="realtime", progress=progress)
    assert result.ended == "fault"
    assert {f["fault"] for f in result.faults} == {FAULTS["heartbeat_lost"]}
    assert report["drives_safe"] and set(report["modes"].values()) == {"damping"}
    assert metric(result, "link.missing_samples") == 0 and len(result.run.time_s) > 10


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


def _host_session(emulator, config) -> object:
    host = Host(emulator.streams["knee"], emulator.streams["ankle"], "squat", config)
    result = host.run(float(config["duration_s"]))
    emulator.close_links()
    emulator._streams = {}  # the next session opens its own
    return result


def test_every_session_starts_clean_after_one_that_failed():
    """A host that opened the knee's link, said hello and died (a mistyped ankle port, then a
    crash) leaves the emulator counts a session of its own: the next host's run completes as
    on a fresh emulator (it crawled at a tick a second: lock-step waited on the dead session's
    relays), on a leg back on its stand with its boards just powered up."""
    import serial

    from adaptleg.hardware.board_link import BoardLink

    config = get_scenario("squat").check(list(SHORT))
    emulator = EmulatorProcess(SHORT)
    try:
        knee = serial.serial_for_url(emulator.urls["knee"], timeout=0)
        BoardLink("knee", knee).send("hello")
        knee.write(b"\x05\x91\x01")  # and a frame cut short as the host died
        knee.close()
        result = _host_session(emulator, config)
        assert result.ended == "completed", [fault_line(f) for f in result.faults]
        assert_log_complete_up_to(result, 2.0)
        report = emulator.report()
    finally:
        emulator.kill()
    assert report["sessions"] >= 1 and report["drives_safe"]
    assert metric(result, "knee.max_abs_position_error") < 0.2  # the leg started on its stand


@pytest.mark.slow
def test_a_flood_neither_grows_the_emulator_nor_leaves_it_deaf():
    """20 MB sent to the knee's port by a host gone wrong: the emulator reads it at a bounded
    rate and loses what its boards cannot take (counted); the next host's hello is answered and
    its run completes, and the emulator's peak memory is within 20 MB of one whose first
    session sent a few bytes instead (both then run the second on a new leg)."""
    import os
    import socket

    config = get_scenario("squat").check(list(SHORT))
    reports = {}
    for flooded in (False, True):
        emulator = EmulatorProcess(SHORT)
        try:
            host, port = emulator.urls["knee"].removeprefix("socket://").split(":")
            with socket.create_connection((host, int(port))) as first:
                first.sendall(os.urandom(1 << 20) * 20 if flooded else b"\x00\x05\x00")
            result = _host_session(emulator, config)
            reports[flooded] = emulator.report()
        finally:
            emulator.kill()
        assert result.ended == "completed", [fault_line(f) for f in result.faults]
    assert reports[True]["overrun_bytes"] > 10_000_000
    assert reports[True]["max_resident_kb"] - reports[False]["max_resident_kb"] < 20_000


def test_a_host_whose_boards_make_no_progress_ends_the_run_stalled(monkeypatch):
    """The progress check: ticks too few for the window (here any number: the window asks for
    more than a board can give) end the run "stalled", the boards stopped, the log kept."""
    import adaptleg.hardware.host as host_module

    monkeypatch.setattr(host_module, "EMULATED_PROGRESS_WINDOW_S", 0.2)
    monkeypatch.setattr(host_module, "EMULATED_MIN_TICKS_PER_WINDOW", 10**9)
    result, report = run_host()
    assert result.emulated and result.ended == "stalled"
    assert metric(result, "hardware.ended") == "stalled" and len(result.run.time_s) > 0
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}


@pytest.mark.parametrize("overrides, says", [
    (("payload_lb=45",), "the emulator's leg carries 9.072 kg, this run's 20.41 kg"),
    # (the knee's play: a lab effect that leaves the boards' start as it is, unlike the screw's
    # friction, whose holding current the board's configuration would refuse first)
    (("realism=lab", 'lab.effects=["knee_backlash"]'), "the emulator's leg is not this run's"),
    # (its load cell's reading: an anti-aliasing filter the emulated leg's chain has not)
    (("conditioning.analog_order=1",), "the emulator's leg is not this run's"),
])  # fmt: skip
def test_a_run_of_another_leg_than_the_emulators_is_refused_in_one_line(overrides, says):
    """The emulator says what leg it emulates (its payload and a CRC of its plant and start):
    a host whose run has another (45 lb against the emulator's 20, the lab's effects against
    an ideal leg) is refused before it configures a board, instead of logging a leg it is not
    running."""
    config = get_scenario("squat").check([*SHORT, *overrides])
    emulator = EmulatorProcess(SHORT)
    try:
        with pytest.raises(HostError, match=says) as refused:
            Host(emulator.streams["knee"], emulator.streams["ankle"], "squat", config).connect()
    finally:
        emulator.kill()
    assert "\n" not in str(refused.value)


def test_a_new_host_takes_a_board_over_from_one_that_hangs_on_to_it():
    """A host that hung with the knee's link open (its socket never closed, or a flood still
    draining from it): the next host's connection takes the board over, as a serial port is
    its last opener's, and its run completes (it waited for an accept that never came)."""
    import socket

    config = get_scenario("squat").check(list(SHORT))
    emulator = EmulatorProcess(SHORT)
    host, port = emulator.urls["knee"].removeprefix("socket://").split(":")
    hung = socket.create_connection((host, int(port)))
    try:
        hung.sendall(b"\x00\x05")  # and a frame it never finished
        result = _host_session(emulator, config)
        report = emulator.report()
    finally:
        hung.close()
        emulator.kill()
    assert result.ended == "completed", [fault_line(f) for f in result.faults]
    assert_log_complete_up_to(result, 2.0)
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}
