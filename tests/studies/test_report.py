"""``adaptleg report``: what it gathers (``studies.report``), its page (``studies.report_html``),
and (slow) the page of a real run opened in a headless Chromium, as a person would."""

from __future__ import annotations

import base64
import os
import re
import shutil
from importlib import resources

import pytest

from adaptleg.cli import main
from adaptleg.config import parse_toml
from adaptleg.scenarios.registry import get_scenario
from adaptleg.simulation.run import Metric
from adaptleg.studies import report as report_module
from adaptleg.studies.report import Report, Section, Verdict, lab_profile, planned_sections
from adaptleg.studies.report_html import report_html

PNG = base64.b64decode(  # a 1x1 PNG
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==")


def test_the_lab_profile_is_every_table_of_its_file_with_its_reasoning_and_values():
    text = resources.files("adaptleg.data").joinpath("lab_realism.toml").read_text("utf-8")
    parsed = {k: v for k, v in parse_toml(text).items() if isinstance(v, dict)}
    profile = lab_profile()
    assert [name for name, _, _ in profile] == list(parsed)
    for name, reasoning, values in profile:
        assert reasoning, name  # every value's reasoning stands beside it
        assert {k: parse_toml(f"x = {v}")["x"] for k, v in values} == parsed[name], name


def test_a_section_is_planned_under_lab_only_where_its_plant_has_a_lab_effect():
    planned = planned_sections(("ideal", "lab"))
    ideal = [n for n, r in planned if r == "ideal"]
    lab = [n for n, r in planned if r == "lab"]
    assert ideal and set(lab) < set(ideal)
    assert all(get_scenario(n).lab_effects for n in lab)
    assert all(not get_scenario(n).lab_effects for n in set(ideal) - set(lab))


def test_a_quick_run_is_short_but_past_its_first_push():
    push = get_scenario("knee-regulation-push")
    (duration,) = report_module._overrides(push, "ideal", quick=True)
    first = min(push.defaults["pushes.starts_s"])
    assert duration.startswith("duration_s=") and float(duration.split("=")[1]) > first
    assert report_module._overrides(get_scenario("squat"), "lab", quick=False) == ["realism=lab"]


def _report(**changes) -> Report:
    metrics = {"knee.max_abs_position_error": Metric(2.5, "deg", "within ±2° (Fig. 5.20)"),
               "run.diverged": Metric(False, "")}
    section = Section("squat", "lab", "a squat", "5.4.3", ("realism=lab",), metrics,
                      (Verdict("knee.max_abs_position_error", 2.0, "deg", 2.5, False),), False,
                      {"position_tracking.png": PNG}, 1.0)  # fmt: skip
    fields = dict(sections=(section,), lab_profile=[("play", "a gear's backlash", [("mm", "0.1")])],
                  assumed_leg_keys=("joint_range.knee_min_deg",), design_notes="## 5. E\n\n* E1",
                  sensitivity="| a | b |\n|---|---|\n| 1 | 2 |", cross_check=None,
                  pictures={"the squat": PNG}, notes=("quick",), versions={"python": "3"},
                  machine="a machine", quick=True, wall_time_s=3.0)  # fmt: skip
    return Report(**{**fields, **changes})


def test_the_page_is_self_contained_and_has_each_part():
    page = report_html(_report())
    assert not re.search(r"<script|<link|src=\"http|href=\"http", page)  # nothing to load
    assert 'id="squat-lab"' in page and 'href="#squat-lab"' in page
    assert 'class="fail">misses it' in page and "within ±2° (Fig. 5.20)" in page
    for image in re.findall(r'src="data:image/png;base64,([^"]+)"', page):
        assert base64.b64decode(image) == PNG
    assert page.count("<img") == 2 and "a gear&#x27;s backlash" in page
    assert all(f'id="{part}"' in page for part in ("summary", "assumptions", "sensitivity",
                                                    "mujoco", "design"))  # fmt: skip
    assert 'id="sensitivity"' not in report_html(_report(sensitivity=None))


@pytest.mark.parametrize("argv, says", [
    (["report", "--realism", "lab,moon"], "allowed a comma-separated list of ideal, lab"),
    (["report", "--realism", ""], "allowed a comma-separated list of ideal, lab"),
])  # fmt: skip
def test_a_bad_realism_is_one_line(argv, says, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2 and says in capsys.readouterr().err


def test_a_report_into_an_existing_directory_is_refused_before_it_runs(tmp_path, capsys):
    (tmp_path / "taken").mkdir()
    assert main(["report", "--quick", "--out", str(tmp_path / "taken")]) == 2
    assert "exists already" in capsys.readouterr().err
    assert list((tmp_path / "taken").iterdir()) == []


def _chrome():
    """A headless Chromium through Debian's chromium-driver (skipped where it is not, but not
    in CI, which installs it)."""
    driver_path = shutil.which("chromedriver")
    if driver_path is None:
        if os.environ.get("CI"):
            pytest.fail("chromedriver is missing (.ci/run installs chromium and chromium-driver)")
        pytest.skip("no chromedriver (apt-get install chromium chromium-driver)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,2000",
                     "--disable-dev-shm-usage"):  # fmt: skip
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(driver_path), options=options)


@pytest.mark.slow
def test_a_quick_report_opens_in_a_real_browser_with_every_image_and_section(tmp_path, capsys):
    assert main(["report", "--quick", "--realism", "ideal,lab", "--out",
                 str(tmp_path / "report")]) == 0  # fmt: skip
    assert "report:" in capsys.readouterr().out
    page = tmp_path / "report" / "report.html"
    browser = _chrome()
    try:
        browser.get(page.as_uri())
        images = browser.execute_script(
            "return Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.alt])")
        ids = set(browser.execute_script(
            "return Array.from(document.querySelectorAll('section')).map(s => s.id)"))
        errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert browser.save_screenshot(str(tmp_path / "report.png"))
    finally:
        browser.quit()
    assert len(images) > 40 and all(done and width > 0 for done, width, _ in images), images
    assert not errors, errors
    assert ids == {f"{name}-{realism}" for name, realism in planned_sections(("ideal", "lab"))}
    assert (tmp_path / "report.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
