"""A recorded hardware log replayed offline through the knee board's estimators and laws: with
the run's configuration it is what the board computed, to the bit; with other gains, other
commands from the same inputs."""

from __future__ import annotations

import re

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.errors import AdaptLegError
from adaptleg.hardware.host import Host
from adaptleg.hardware.replay import REPLAYED, read_hardware_log, replay
from adaptleg.scenarios import get_scenario
from emulator_process import EmulatorProcess

pytestmark = pytest.mark.slow  # an emulator process and a host run for the recorded log


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    overrides = ["duration_s=1"]
    config = get_scenario("squat").check(overrides)
    emulator = EmulatorProcess(overrides)
    try:
        result = Host(emulator.streams["knee"], emulator.streams["ankle"], "squat",
                      config).run(1.0)  # fmt: skip
    finally:
        emulator.kill()
    assert result.ended == "completed"
    return result.run.save(tmp_path_factory.mktemp("hardware") / "run", plots=False)


def test_the_replay_with_the_runs_configuration_is_what_the_board_computed(recorded):
    replayed = replay(recorded)
    _, _, signals = read_hardware_log(recorded)
    compared = [name for name, _, _ in REPLAYED if name in signals]
    assert len(compared) == 8  # all but the law's own q_r (the log rebuilds it per tick)
    for name in compared:
        np.testing.assert_array_equal(replayed.signal(name), signals[name], err_msg=name)


def test_other_gains_replay_to_other_commands_from_the_same_inputs(recorded):
    replayed = replay(recorded, ["knee.stiffness_n_m_per_deg=34.0"])
    _, _, signals = read_hardware_log(recorded)
    np.testing.assert_array_equal(replayed.signal("dq_knee_estimate_rad_per_s"),
                                  signals["dq_knee_estimate_rad_per_s"])  # the estimator's
    change = np.abs(replayed.signal("desired_force_knee_n") - signals["desired_force_knee_n"])
    assert change.max() > 1.0


def test_the_replay_command_writes_its_directory_and_reports_the_differences(recorded, tmp_path,
                                                                            capsys):  # fmt: skip
    assert main(["hardware", "replay", str(recorded), "--out", str(tmp_path / "again")]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^desired_force_knee_n +\| 0 N$", out, re.MULTILINE)
    assert (tmp_path / "again" / "signals.parquet").exists()


def test_a_simulated_run_is_refused_in_one_line(tmp_path):
    run = get_scenario("squat").run_config(get_scenario("squat").check(["duration_s=0.1"]))
    path = run.save(tmp_path / "sim", plots=False)
    with pytest.raises(AdaptLegError, match="not a hardware run's log"):
        replay(path)


def _damaged_copy(recorded, tmp_path, damage):
    """The recorded run directory with its signals table changed by ``damage(table)``."""
    import shutil

    import pyarrow.parquet as pq

    copy = tmp_path / "damaged"
    shutil.copytree(recorded, copy)
    table = pq.read_table(copy / "signals.parquet")
    pq.write_table(damage(table), copy / "signals.parquet")
    return copy


def _nan_in_row_5(table):
    import pyarrow as pa

    counts = table.column("knee_encoder_counts").to_numpy().astype(float)
    counts[5] = np.nan
    index = table.column_names.index("knee_encoder_counts")
    return table.set_column(index, "knee_encoder_counts", pa.array(counts))


@pytest.mark.parametrize("damage, says", [
    (lambda t: t.drop(["time_s"]), "no time_s"),
    (lambda t: t.slice(0, 0), "its log is empty"),
    (_nan_in_row_5, "knee_encoder_counts = nan in row 5"),
])  # fmt: skip
def test_a_damaged_log_is_refused_in_one_line(recorded, tmp_path, damage, says):
    """A log without its times, without rows (a link that closed before the first tick), or
    with counts no board read: one line, not a KeyError, an IndexError or a replay of nonsense."""
    with pytest.raises(AdaptLegError) as info:
        replay(_damaged_copy(recorded, tmp_path, damage))
    assert says in str(info.value) and "\n" not in str(info.value)
