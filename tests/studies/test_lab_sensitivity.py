"""The sensitivity table: one effect at a time, blanks where a scenario has no place for one."""

import math

import pytest

from adaptleg.cli import main
from adaptleg.scenarios import get_scenario
from adaptleg.studies.lab_sensitivity import Observation, markdown_table, sensitivity_table

SHORT = Observation("stand PI error", "stand-pi-sine", ("duration_s=1.0",), "force.rms_error", "N")


def test_each_column_is_the_scenario_run_with_that_realism():
    rows = sensitivity_table([SHORT], columns=("ideal", "lab", "pwm_pickup", "knee_backlash"))
    (observation, values), = rows
    scenario = get_scenario("stand-pi-sine")
    expected = {
        "ideal": {"duration_s": 1.0},
        "lab": {"duration_s": 1.0, "realism": "lab"},
        "pwm_pickup": {"duration_s": 1.0, "realism": "lab", "lab.effects": ["pwm_pickup"]},
    }
    for column, settings in expected.items():
        assert values[column] == scenario.run(settings).metrics["force.rms_error"].value
    assert math.isnan(values["knee_backlash"])  # the stand has no knee
    table = markdown_table(rows)
    lines = table.splitlines()
    assert lines[0].startswith("| observation | scenario | unit | ideal | lab | pwm_pickup")
    assert lines[2].endswith("|  |")  # the blank for the effect without a place


@pytest.mark.slow
def test_the_cli_writes_the_whole_table(tmp_path, capsys):
    out = tmp_path / "table.md"
    assert main(["lab-sensitivity", "--out", str(out)]) == 0
    text = out.read_text("utf-8")
    assert "MRAC oscillates on the stand" in text and text.count("\n") >= 16
    assert not list(tmp_path.glob("*.partial"))


def test_the_cli_refuses_an_out_in_a_missing_directory(tmp_path, capsys):
    assert main(["lab-sensitivity", "--out", str(tmp_path / "no" / "t.md")]) == 2
    assert "does not exist" in capsys.readouterr().err
