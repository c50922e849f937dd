"""Run directories: contents readable by standard tools, atomic, never half-written."""

import json
import sys

import numpy as np
import pandas as pd
import pytest

from adaptleg.cli import main
from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@pytest.fixture(scope="module")
def short_run():
    return get_scenario("sagittal-regulation-push").run({"duration_s": 3.0})


def test_contents(short_run, tmp_path):
    """metrics.json, signals.parquet, config.toml and the four figures."""
    path = short_run.save(tmp_path / "r")
    names = sorted(p.name for p in path.iterdir())
    assert names == sorted(
        ["metrics.json", "signals.parquet", "config.toml", "position_tracking.png",
         "tracking_errors.png", "adaptive_parameters.png", "forces_torques.png"]
    )  # fmt: skip
    document = json.loads((path / "metrics.json").read_text())
    assert document["scenario"] == "sagittal-regulation-push"
    entry = document["metrics"]["knee.max_abs_position_error"]
    assert set(entry) == {"value", "unit", "thesis"} and entry["unit"] == "deg"


def test_signals_read_back_with_pandas(short_run, tmp_path):
    """pandas reads the signals exactly; units are in the file's metadata."""
    path = short_run.save(tmp_path / "r", plots=False)
    frame = pd.read_parquet(path / "signals.parquet")
    np.testing.assert_array_equal(frame["time_s"], short_run.time_s)
    np.testing.assert_array_equal(frame["q_knee_rad"], short_run.signal("q_knee_rad"))
    import pyarrow.parquet as pq

    units = json.loads(pq.read_schema(path / "signals.parquet").metadata[b"units"])
    assert units["torque_ankle_n_m"] == "N·m"


def test_config_round_trips(short_run, tmp_path):
    """config.toml holds the resolved configuration, key for key."""
    path = short_run.save(tmp_path / "r", plots=False)
    nested = tomllib.loads((path / "config.toml").read_text())
    assert nested["duration_s"] == 3.0
    assert nested["gains"]["stiffness"] == short_run.config["gains.stiffness"]
    assert nested["pushes"]["directions"] == ["+x", "-x", "+y", "-y"]


def test_existing_directory_is_refused(short_run, tmp_path):
    """An existing target is not touched."""
    target = tmp_path / "r"
    target.mkdir()
    (target / "keep.txt").write_text("mine")
    with pytest.raises(ConfigurationError, match="exists"):
        short_run.save(target)
    assert [p.name for p in target.iterdir()] == ["keep.txt"]


def test_failure_leaves_nothing_behind(short_run, tmp_path, monkeypatch):
    """A failure while writing (here: in the figures) leaves no directory, partial or final."""
    import adaptleg.analysis.figures as figures

    def broken(run, directory):
        raise RuntimeError("disk full")

    monkeypatch.setattr(figures, "write_figures", broken)
    with pytest.raises(RuntimeError):
        short_run.save(tmp_path / "r")
    assert list(tmp_path.iterdir()) == []


def test_a_log_larger_than_memory_is_one_line(monkeypatch):
    """empty_log refuses a log this machine cannot hold, saying what to change."""
    import adaptleg.simulation.run as run_module

    monkeypatch.setattr(run_module, "_physical_memory_bytes", lambda: 1e6)
    assert run_module.empty_log(1000, 10).shape == (1000, 10)  # 80 kB: fits
    with pytest.raises(ConfigurationError, match="shorter duration_s") as info:
        run_module.empty_log(100_000, 10)  # 8 MB
    assert "\n" not in str(info.value)


def test_an_endless_run_exits_2_and_writes_nothing(tmp_path, capsys):
    """duration_s = 1e9 s: the CLI says the log cannot fit and leaves no directory."""
    out = tmp_path / "run"
    assert main(["run", "knee-sim", "--set", "duration_s=1e9", "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "GiB" in lines[0]
    assert not out.exists()
