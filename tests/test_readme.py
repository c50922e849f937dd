"""The README's Python examples run as written."""

import math
import re
from importlib import resources
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run(tmp_path, monkeypatch, capsys):
    """Every ```python block of the README executes (with my_leg.toml a copy of THOR's file)."""
    builtin = resources.files("adaptleg.data").joinpath("thor_leg.toml").read_text("utf-8")
    (tmp_path / "my_leg.toml").write_text(builtin, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", README.read_text("utf-8"), flags=re.S)
    assert blocks
    for block in blocks:
        if "hybrid_setup" not in block:  # that one has a test of its own, below
            exec(compile(block, str(README), "exec"), {})
    assert "lcm2y*m2" in capsys.readouterr().out


def test_readme_error_example_is_real(tmp_path, monkeypatch, capsys):
    """The README's example error is what adaptleg prints for that mistake."""
    from adaptleg.cli import main

    builtin = resources.files("adaptleg.data").joinpath("thor_leg.toml").read_text("utf-8")
    (tmp_path / "my_leg.toml").write_text(
        builtin.replace("knee_max_deg = 30.0", "knee_max_deg = 70.0")
    )
    monkeypatch.chdir(tmp_path)
    assert main(["model", "--leg", "my_leg.toml"]) == 2
    printed = capsys.readouterr().err.strip()
    assert printed in README.read_text("utf-8")


@pytest.mark.slow
def test_readme_composed_knee_over_force_loop_ends_where_the_scenario_does():
    """The README's knee adaptive controller over the PI force loop, composed in Python, brings
    the knee to the −4° of knee-regulation and ends within 0.05° of the scenario's run."""
    import adaptleg

    blocks = re.findall(r"```python\n(.*?)```", README.read_text("utf-8"), flags=re.S)
    (block,) = [b for b in blocks if "hybrid_setup" in b]
    assert len([line for line in block.splitlines() if line.strip() and not
                line.startswith("import")]) <= 15  # fmt: skip
    namespace: dict = {}
    exec(compile(block, str(README), "exec"), namespace)
    composed_deg = math.degrees(namespace["table"][-1, 1])
    scenario = adaptleg.run("knee-regulation", duration_s=5.0)
    scenario_deg = math.degrees(scenario.signals["q_knee_rad"][-1])
    assert abs(composed_deg - -4.0) < 0.05
    assert abs(composed_deg - scenario_deg) < 0.05
