"""Batch runs: identical to single runs, on all cores; the batch file and its errors."""

import pyarrow.parquet as pq
import pytest

from adaptleg.cli import main
from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario
from adaptleg.studies.batch import read_batch_file, run_batch, summary_table

VARIANTS = [
    {"payload_kg": 0.0, "duration_s": 1.0},
    {"payload_kg": 4.0, "duration_s": 1.0},
    {"payload_kg": 8.0, "duration_s": 1.0, "gains.stiffness": [120.0, 40.0]},
]


def test_batch_equals_single_runs():
    """Each variant's metrics from the parallel batch equal a single run's, to the bit."""
    batch = run_batch("sagittal-tracking", VARIANTS, workers=2)
    for variant, metrics in zip(VARIANTS, batch):
        single = get_scenario("sagittal-tracking").run(variant).metrics_document()["metrics"]
        assert metrics == single


def test_batch_file_round_trip(tmp_path):
    """A CSV of TOML values: numbers, booleans and lists."""
    path = tmp_path / "b.csv"
    path.write_text('payload_kg,ideal,gains.stiffness\n5,false,"[120, 40]"\n')
    assert read_batch_file(path) == [
        {"payload_kg": 5, "ideal": False, "gains.stiffness": [120, 40]}
    ]


@pytest.mark.parametrize(
    ("text", "match"),
    [("payload_kg\n", "at least one row"), ("payload_kg,duration_s\n1\n", "line 2 has 1 cells")],
)
def test_bad_batch_files(tmp_path, text, match):
    """A header without rows, or a short row, is refused in one line."""
    path = tmp_path / "b.csv"
    path.write_text(text)
    with pytest.raises(ConfigurationError, match=match):
        read_batch_file(path)


def test_unknown_key_refused_before_anything_runs():
    """A bad key in any variant stops the batch before the first run."""
    with pytest.raises(ConfigurationError, match="unknown key 'payload'"):
        run_batch("sagittal-tracking", [{"duration_s": 1.0}, {"payload": 3.0}])


def test_cli_batch_writes_one_summary(tmp_path, capsys):
    """`adaptleg run NAME --batch FILE` writes one row per variant."""
    path = tmp_path / "b.csv"
    path.write_text("payload_kg,duration_s\n0,0.5\n3,0.5\n")
    out = tmp_path / "out"
    assert main(["run", "sagittal-tracking", "--batch", str(path), "--out", str(out)]) == 0
    table = pq.read_table(out / "summary.parquet")
    assert table.num_rows == 2 and "knee.max_abs_position_error" in table.column_names
    assert (out / "summary.csv").exists()


def test_summary_keeps_scalar_metrics_only():
    """theta_final (a list) is left out of the summary; the overrides come first."""
    table = summary_table([{"a": 1}], [{"x": {"value": 2.0}, "theta_final": {"value": [1, 2]}}])
    assert table.column_names == ["set:a", "x"]
