"""`--live` on the boards' runs: `hardware run` serves its log's rows as they come, `emulate`
the leg's own state; a viewer on both changes nothing of the run."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pyarrow.parquet as pq
import pytest

from emulator_process import EmulatorProcess
from foxglove_viewer import Viewer

pytestmark = [pytest.mark.slow, pytest.mark.skipif(
    importlib.util.find_spec("foxglove") is None or importlib.util.find_spec("websockets") is None,
    reason="needs the foxglove extra and websockets")]  # fmt: skip
DURATION = "duration_s=1.5"


def _hardware_run(emulator: EmulatorProcess, out, live: bool) -> subprocess.Popen:
    command = [sys.executable, "-m", "adaptleg", "hardware", "run", "squat", "--knee",
               emulator.urls["knee"], "--ankle", emulator.urls["ankle"], "--out", str(out),
               "--set", DURATION, "--no-plots", *(["--live", "127.0.0.1:0"] if live else [])]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)  # fmt: skip


def _live_url(process: subprocess.Popen) -> str:
    assert process.stderr is not None
    for line in process.stderr:
        if line.startswith("live view: ws://"):
            return line.split()[2]
    raise AssertionError("no live view")


def test_a_viewer_of_the_host_and_of_the_emulator_sees_the_run_and_changes_nothing(tmp_path):
    # without a viewer
    emulator = EmulatorProcess((DURATION,))
    try:
        plain = _hardware_run(emulator, tmp_path / "plain", live=False)
        _, err = plain.communicate(timeout=300)
        assert plain.returncode == 0, err
        plain_report = emulator.report()
    finally:
        emulator.kill()
    # with one on the emulator's leg and one on the host's log
    emulator = EmulatorProcess((DURATION,), live=True)
    try:
        assert emulator.live_url is not None
        truth = Viewer(emulator.live_url, ["/joints", "/actuators"])
        assert truth.subscribed.wait(60)  # before the host starts the boards
        process = _hardware_run(emulator, tmp_path / "live", live=True)
        log = Viewer(_live_url(process), ["/joints", "/theta"])
        _, err = process.communicate(timeout=300)
        log.stop()
        assert process.returncode == 0, err
        report = emulator.report()
        truth.stop()
    finally:
        emulator.kill()
    assert report["drives_safe"]
    for viewer, topic in ((truth, "/joints"), (truth, "/actuators"), (log, "/theta")):
        stamps = [stamp for stamp, _ in viewer.messages[topic]]
        # 100 Hz of the leg's 1.5 s (the host's view from its subscription on)
        assert len(stamps) >= (140 if viewer is truth else 50), (topic, len(stamps))
        assert stamps == sorted(set(stamps)), topic
    assert set(truth.messages["/actuators"][0][1]) >= {"force_knee_n", "torque_knee_n_m"}
    live = pq.read_table(tmp_path / "live" / "signals.parquet")
    # In lock-step two runs are the same to the bit (D16), so the viewers changed nothing.
    late = [r["ticks_without_relays"] for r in (plain_report, report)]
    assert live.equals(pq.read_table(tmp_path / "plain" / "signals.parquet")), (
        f"the runs with and without viewers differ (ticks without their relays: {late})")
