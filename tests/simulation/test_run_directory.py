"""Run directories: contents readable by standard tools, atomic, never half-written."""

import json
import os
import sys

import numpy as np
import pandas as pd
import pytest

from adaptleg.cli import main
from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.run_directory import claimed_directory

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
    """duration_s = 1e5 s (10⁹ plant steps, the most a run takes) logged at every step: the CLI
    says the log cannot fit and leaves no directory."""
    out = tmp_path / "run"
    assert main(["run", "knee-sim", "--set", "duration_s=1e5", "--set", "log_rate_hz=10000",
                 "--out", str(out)]) == 2  # fmt: skip
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "GiB" in lines[0]
    assert not out.exists()


def _a_finished_pid() -> int:
    """The PID of a process that has exited (a killed run's, for the clean-up to find)."""
    import subprocess

    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def test_what_a_killed_run_left_is_cleaned_by_the_next_and_a_live_claim_is_not(tmp_path):
    """SIGKILL leaves an empty claim, its marker and a partial, each naming the dead PID: the
    next run with that --out removes them and writes there; a running process's claim stays."""
    dead = _a_finished_pid()
    out = tmp_path / "run"
    out.mkdir()
    (tmp_path / f".run.claim-{dead}").write_text("run")
    (tmp_path / f".run.partial-{dead}-abcdefgh").mkdir()
    (tmp_path / f".run.partial-{dead}-abcdefgh" / "signals.parquet").write_bytes(b"half")
    live = tmp_path / "live"
    live.mkdir()
    (tmp_path / f".live.claim-{os.getpid()}").write_text("live")  # this process: running
    assert main(["run", "knee-sim", "--set", "duration_s=0.2", "--no-plots",
                 "--out", str(out)]) == 0  # fmt: skip
    assert (out / "metrics.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["run", "live", f".live.claim-{os.getpid()}"])
    with pytest.raises(ConfigurationError, match="exists already"), claimed_directory(live):
        pass


def test_a_run_killed_outright_is_recognized_by_its_claim_marker(tmp_path):
    """A real ``adaptleg run`` killed by SIGKILL mid-run leaves its claim and marker (no
    clean-up is possible); the next run with the same --out takes the name over."""
    import signal
    import subprocess
    import time

    out = tmp_path / "run"
    process = subprocess.Popen([sys.executable, "-m", "adaptleg", "run", "squat", "--set",
                                "duration_s=600", "--no-plots", "--out", str(out)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    marker = tmp_path / f".run.claim-{process.pid}"
    deadline = time.monotonic() + 120
    while not marker.exists() and time.monotonic() < deadline:  # the claim is made
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert marker.exists() and out.is_dir() and not any(out.iterdir())
    assert main(["run", "knee-sim", "--set", "duration_s=0.2", "--no-plots",
                 "--out", str(out)]) == 0  # fmt: skip
    assert (out / "metrics.json").exists() and not marker.exists()


def test_a_long_name_that_can_be_claimed_can_be_written(tmp_path):
    """A 250-byte --out name: the hidden partial's name is cut to fit 255 bytes."""
    out = tmp_path / ("é" * 125)  # 250 bytes of UTF-8
    assert main(["run", "knee-sim", "--set", "duration_s=0.2", "--no-plots",
                 "--out", str(out)]) == 0  # fmt: skip
    assert (out / "metrics.json").exists()
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


def test_lab_sensitivity_refuses_an_existing_out_before_running(tmp_path, capsys):
    """``lab-sensitivity --out`` an existing file or a directory: one line, exit 2, before its
    minutes of runs (it overwrote the file, or ran everything and then raised)."""
    existing = tmp_path / "table.md"
    existing.write_text("mine")
    for out in (existing, tmp_path):
        assert main(["lab-sensitivity", "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "exists (name a new file)" in err[0]
    assert existing.read_text() == "mine"


def test_a_file_partial_of_a_killed_process_is_removed_by_the_next_writer(tmp_path):
    """A single file's partial names its process too: the next file written beside it removes
    it once that process has gone."""
    from adaptleg.partial_output import new_file

    stale = tmp_path / f".leg.partial-{_a_finished_pid()}-0.xml"
    stale.write_text("half")
    with new_file(tmp_path / "model.xml", "--mjcf") as partial:
        partial.write_text("<mujoco/>")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.xml"]


def test_an_out_through_dot_dot_makes_no_directory_on_the_way(tmp_path, capsys):
    """``--out a/b/..`` is ``a``: written there when new, refused when it exists, and ``a/b``
    is never made (it was left behind)."""
    out = tmp_path / "a" / "b" / ".."
    argv = ["run", "knee-sim", "--set", "duration_s=0.1", "--no-plots", "--out", str(out)]
    assert main(argv) == 0
    assert (tmp_path / "a" / "metrics.json").exists() and not (tmp_path / "a" / "b").exists()
    capsys.readouterr()
    assert main(argv) == 2
    assert "exists already" in capsys.readouterr().err
    assert not (tmp_path / "a" / "b").exists()


def _limited_to(size_bytes: int):
    """A child's files limited to ``size_bytes`` (a full disk, as a process meets it: its write
    fails; SIGXFSZ ignored so that it fails with EFBIG instead of killing the process)."""
    import resource
    import signal

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size_bytes, size_bytes))

    return limit


@pytest.mark.parametrize("what, limit_bytes", [("run", 100_000), ("mjcf", 1_000)])
def test_a_full_disk_is_one_line_the_metrics_printed_and_nothing_left(tmp_path, what,
                                                                      limit_bytes):
    """A write that fails for want of space (here a file-size limit: the 5 s run's signals are
    0.6 MB, the MJCF 8 kB) ends in one line naming the path, after a run's metrics are printed;
    no partial, no claimed directory is left; the kernels' cache, which cannot be written
    either, costs nothing but a compile."""
    import subprocess

    if what == "run":
        argv = ["run", "knee-sim", "--set", "duration_s=5", "--no-plots", "--out",
                str(tmp_path / "out")]  # fmt: skip
        get_scenario("knee-sim").run({"duration_s": 0.01})  # its kernels cached: no compile
    else:
        if not os.environ.get("CI"):
            pytest.importorskip("mujoco")
        argv = ["model", "--mjcf", str(tmp_path / "leg.xml")]
    process = subprocess.run([sys.executable, "-m", "adaptleg", *argv], capture_output=True,
                             text=True, preexec_fn=_limited_to(limit_bytes))  # fmt: skip
    assert process.returncode == 2, process.stderr
    lines = [line for line in process.stderr.strip().splitlines() if "compiling" not in line]
    assert len(lines) == 1 and "cannot be written" in lines[0] and "nothing of it" in lines[0]
    if what == "run":
        assert "knee.max_abs_position_error" in process.stdout  # the results were printed
    assert sorted(p.name for p in tmp_path.iterdir()) == []
