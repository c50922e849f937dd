"""Every figure the README and the docs print is the code's: the markers, their formats, the check
and the rewrite against stand-in runs, and (slow) the real pages against the real runs."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from adaptleg.errors import InvalidInputError
from adaptleg.scenarios.registry import get_scenario
from adaptleg.studies import printed_figures
from adaptleg.studies.figure_format import printed
from adaptleg.studies.printed_figures import FIGURES, PAGES, TABLES, Runs, markers

ROOT = Path(__file__).resolve().parents[2]


class _Metric:
    def __init__(self, value):
        self.value = value


def _stand_in(values: dict[str, dict]):
    """Runs whose metrics are ``values[run]`` (the run as the marker names it)."""
    return Runs(lambda scenario, overrides: {k: _Metric(v) for k, v in
                                             values[" ".join([scenario, *overrides])].items()})


def test_printed_formats_as_the_pages_do():
    assert printed(0.08113) == "0.0811"
    assert printed(1.8041, ".2f") == "1.80"
    assert printed(-1.02) == "−1.02"  # a minus sign, not a hyphen
    assert printed([1.86, 1.96, 1.87], "range:.3g") == "1.86–1.96"
    assert printed([0.5, 0.7], "max:.1f") == "0.7" and printed([0.5, 0.7], "min:.1f") == "0.5"
    assert printed([5.22, -79.7, 1.71]) == "5.22, −79.7, 1.71"
    assert printed(True) == "yes" and printed(False) == "no"
    assert printed(0.26, ".0%") == "26%"
    assert printed(math.nan) == "—"
    assert printed([1.0, -2.5, 3.25], "[1]:.2f") == "−2.50"  # one element of a list
    with pytest.raises(InvalidInputError, match="a reduction is max:, min:, range: or \\[i\\]:"):
        printed([1.0], "mean:.3g")


def test_a_stale_figure_is_named_and_the_rewrite_is_the_codes(tmp_path):
    page = ("A <!-- metric: squat payload_lb=70 | knee.max_abs_position_error | .2f -->1.75"
            "<!-- /metric -->° error, pushes of <!-- metric: knee-regulation-push | "
            "knee.peak_push_deflection_each | range:.2f -->1.9<!-- /metric -->°.\n")
    (tmp_path / "page.md").write_text(page, encoding="utf-8")
    runs = _stand_in({"squat payload_lb=70": {"knee.max_abs_position_error": 1.8041},
                      "knee-regulation-push": {"knee.peak_push_deflection_each": [1.86, 1.96]}})
    found = printed_figures.figures(tmp_path, ["page.md"], runs)
    assert [(f.printed, f.computed) for f in found] == [("1.75", "1.80"), ("1.9", "1.86–1.96")]
    assert printed_figures.write(tmp_path, ["page.md"], runs) == ["page.md"]
    text = (tmp_path / "page.md").read_text("utf-8")
    assert "-->1.80<!-- /metric -->° error" in text and "-->1.86–1.96<!--" in text
    assert all(f.printed == f.computed for f in printed_figures.figures(tmp_path, ["page.md"],
                                                                          runs))  # fmt: skip
    assert printed_figures.write(tmp_path, ["page.md"], runs) == []  # nothing left to change
    assert [p.name for p in tmp_path.iterdir()] == ["page.md"]  # no partial left behind


def test_a_table_marker_holds_its_table_on_lines_of_its_own(tmp_path, monkeypatch):
    monkeypatch.setitem(TABLES, "tiny", lambda runs: "| a |\n|---|\n| 1 |")
    (tmp_path / "page.md").write_text("x\n<!-- table: tiny -->\nold\n<!-- /table -->\ny\n")
    printed_figures.write(tmp_path, ["page.md"], _stand_in({}))
    assert (tmp_path / "page.md").read_text() == (
        "x\n<!-- table: tiny -->\n| a |\n|---|\n| 1 |\n<!-- /table -->\ny\n")


def test_a_figure_marker_prints_its_groups_figure_and_a_bad_one_is_one_line(tmp_path,
                                                                           monkeypatch):
    made = []
    monkeypatch.setitem(FIGURES, "example", lambda runs: runs.computed(
        "example", lambda: made.append(1) or {"final": "−3.99", "peak": "−4.6"}))
    (tmp_path / "page.md").write_text("at <!-- figure: example | final -->0<!-- /figure -->°, "
                                      "peak <!-- figure: example | peak -->0<!-- /figure -->°")
    printed_figures.write(tmp_path, ["page.md"], _stand_in({}))
    assert (tmp_path / "page.md").read_text() == (
        "at <!-- figure: example | final -->−3.99<!-- /figure -->°, "
        "peak <!-- figure: example | peak -->−4.6<!-- /figure -->°")
    assert made == [1]  # the group computed once for both of its figures
    for spec, says in [("nope | final", "no group 'nope'"), ("example | x", "example has final")]:
        with pytest.raises(InvalidInputError, match=says):
            printed_figures.named_figure(_stand_in({}), spec)


def test_a_run_named_by_a_tuple_keeps_an_override_with_a_space_whole():
    seen = []
    runs = Runs(lambda scenario, overrides: seen.append((scenario, overrides)) or
                {"x": _Metric(1.0)})  # fmt: skip
    assert runs.value(("urdf-tracking", "urdf_file=/a b/leg.urdf"), "x") == 1.0
    assert runs.value(("urdf-tracking", "urdf_file=/a b/leg.urdf"), "x") == 1.0  # made once
    assert seen == [("urdf-tracking", ["urdf_file=/a b/leg.urdf"])]


def test_a_comparison_is_made_once_for_every_table_that_reads_it():
    runs = Runs()
    first = runs.comparison("squat", 2, 1, vary={"payload_lb": "uniform(20, 30)"},
                            fixed={"duration_s": 0.2}, controllers=["pd"])  # fmt: skip
    again = runs.comparison("squat", 2, 1, vary={"payload_lb": "uniform(20, 30)"},
                            fixed={"duration_s": 0.2}, controllers=["pd"])  # fmt: skip
    assert again is first and list(first) == ["pd"]
    assert all(20 <= v["payload_lb"] <= 30 for v in first["pd"].variants)


def test_a_bad_marker_is_one_line(tmp_path):
    runs = _stand_in({"squat": {"knee.rms_position_error": 0.1}})
    for spec, says in [("squat", "expected 'RUN | METRIC"),
                       ("squat | knee.nope", "squat: no metric 'knee.nope'")]:  # fmt: skip
        with pytest.raises(InvalidInputError, match=says):
            printed_figures.metric_figure(runs, spec)
    (tmp_path / "page.md").write_text("<!-- table: nope -->\n<!-- /table -->")
    with pytest.raises(InvalidInputError, match="no such table"):
        printed_figures.figures(tmp_path, ["page.md"], runs)


def test_every_marker_of_the_pages_names_a_run_that_can_be_made_and_every_table_is_printed():
    """Without running them: each metric marker's scenario and overrides are valid, each table
    marker names a table, and every table is on a page."""
    used = set()
    for page in PAGES:
        found = markers((ROOT / page).read_text("utf-8"))
        assert found, page
        for kind, spec, _ in found:
            if kind == "table":
                assert spec in TABLES, spec
                used.add(spec)
                continue
            if kind == "figure":
                group, name = (part.strip() for part in spec.split("|"))
                assert group in FIGURES and name, spec
                used.add(group)
                continue
            run, metric, *how = (part.strip() for part in spec.split("|"))
            scenario, *overrides = run.split()
            get_scenario(scenario).check(overrides)  # raises on a bad override
            assert metric and len(how) <= 1, spec
    assert used == set(TABLES) | set(FIGURES)


@pytest.mark.slow
@pytest.mark.longest
def test_every_figure_the_pages_print_is_what_the_code_gives():
    stale = [f"{f.page}: {f.kind} {f.spec}: prints {f.printed.strip()!r}, the code gives "
             f"{f.computed.strip()!r}" for f in printed_figures.figures(ROOT)
             if f.printed != f.computed]  # fmt: skip
    assert not stale, "\n".join(stale) + "\n(python -m adaptleg.studies.printed_figures --write)"
