"""The user pages' Python examples run as written (the README and the docs it points to), and
their example error is the one adaptleg prints."""

import math
import re
from importlib import resources
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
# The pages a user reads: the README (at most 10 KB, the newcomer's) and the docs it points to.
PAGES = [README, *(ROOT / "docs" / f"{name}.md" for name in
                   ("library", "experiments", "robustness", "hardware", "speed", "layout"))]


def _blocks() -> list[tuple[Path, str]]:
    return [(page, block) for page in PAGES
            for block in re.findall(r"```python\n(.*?)```", page.read_text("utf-8"), flags=re.S)]


def test_the_readme_is_a_newcomers_page():
    """At most 10 KB, and every page it sends the reader to exists."""
    text = README.read_text("utf-8")
    assert len(text.encode()) <= 10_000
    for page in PAGES[1:]:
        assert f"(docs/{page.name})" in text and page.is_file(), page.name


def test_readme_python_blocks_run(tmp_path, monkeypatch, capsys):
    """Every ```python block of the pages executes (with my_leg.toml a copy of THOR's file)."""
    builtin = resources.files("adaptleg.data").joinpath("thor_leg.toml").read_text("utf-8")
    (tmp_path / "my_leg.toml").write_text(builtin, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    blocks = _blocks()
    assert len(blocks) >= 5
    for page, block in blocks:
        if "hybrid_setup" not in block:  # that one has a test of its own, below
            exec(compile(block, str(page), "exec"), {})
    assert "lcm2y*m2" in capsys.readouterr().out


def test_readme_error_example_is_real(tmp_path, monkeypatch, capsys):
    """The pages' example error is what adaptleg prints for that mistake."""
    from adaptleg.cli import main

    builtin = resources.files("adaptleg.data").joinpath("thor_leg.toml").read_text("utf-8")
    (tmp_path / "my_leg.toml").write_text(
        builtin.replace("knee_max_deg = 30.0", "knee_max_deg = 70.0")
    )
    monkeypatch.chdir(tmp_path)
    assert main(["model", "--leg", "my_leg.toml"]) == 2
    printed = capsys.readouterr().err.strip()
    assert printed in (ROOT / "docs" / "experiments.md").read_text("utf-8")


@pytest.mark.slow
def test_readme_composed_knee_over_force_loop_ends_where_the_scenario_does():
    """The library page's knee adaptive controller over the PI force loop, composed in Python,
    brings the knee to the −4° of knee-regulation and ends within 0.05° of the scenario's run."""
    import adaptleg

    (block,) = [b for _, b in _blocks() if "hybrid_setup" in b]
    assert len([line for line in block.splitlines() if line.strip() and not
                line.startswith("import")]) <= 17  # fmt: skip
    namespace: dict = {}
    exec(compile(block, "docs/library.md", "exec"), namespace)
    composed_deg = math.degrees(namespace["table"][-1, 1])
    scenario = adaptleg.run("knee-regulation", duration_s=5.0)
    scenario_deg = math.degrees(scenario.signals["q_knee_rad"][-1])
    assert abs(composed_deg - -4.0) < 0.05
    assert abs(composed_deg - scenario_deg) < 0.05
