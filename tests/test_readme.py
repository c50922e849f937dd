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
                   ("getting-started", "tutorials/simulate-thor", "tutorials/your-own-leg",
                    "tutorials/compare-controllers", "tutorials/sweep-variations",
                    "tutorials/real-leg", "leg-file", "library", "experiments", "robustness",
                    "physics", "data-out", "hardware", "design", "protocol", "speed", "layout"))]


def _blocks() -> list[tuple[Path, str]]:
    return [(page, block) for page in PAGES
            for block in re.findall(r"```python\n(.*?)```", page.read_text("utf-8"), flags=re.S)]


def test_the_readme_is_a_newcomers_page():
    """At most 10 KB, and every page it sends the reader to exists."""
    text = README.read_text("utf-8")
    assert len(text.encode()) <= 10_000
    for page in PAGES[1:]:
        link = page.relative_to(ROOT).as_posix()
        assert f"({link})" in text and page.is_file(), link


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


# Pages whose ```bash blocks run as printed (from a scratch directory beside the checkout's src/):
# the tutorials and the leg file's. The other pages' commands are full-size runs; their command
# lines are parsed (below), not run.
RUNNABLE_SHELL_PAGES = ("getting-started", "tutorials/simulate-thor", "tutorials/your-own-leg",
                        "tutorials/compare-controllers", "tutorials/sweep-variations",
                        "tutorials/real-leg", "leg-file", "data-out")


def _shell_blocks(page: Path) -> list[str]:
    return re.findall(r"```(?:bash|text)\n(.*?)```", page.read_text("utf-8"), flags=re.S)


@pytest.mark.slow
@pytest.mark.parametrize("name", RUNNABLE_SHELL_PAGES)
def test_a_tutorials_shell_blocks_run_as_printed(name, tmp_path):
    import os
    import subprocess
    import sys

    page = ROOT / "docs" / f"{name}.md"
    blocks = re.findall(r"```bash\n(.*?)```", page.read_text("utf-8"), flags=re.S)
    assert blocks, page
    (tmp_path / "src").symlink_to(ROOT / "src")  # the checkout's paths, as the page names them
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for block in blocks:
        if "pip install" in block or "pytest" in block:
            continue  # the install and the tests themselves: what .ci/run runs
        done = subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=tmp_path, env=env,
                              capture_output=True, text=True, check=False,
                              timeout=900)  # fmt: skip
        assert done.returncode == 0, f"{page.name}:\n{block}\n{done.stderr[-2000:]}"


def _command_lines(page: Path) -> list[str]:
    """Every ``adaptleg ...`` command of a page's shell blocks, continuation lines joined, up to
    a redirection, a pipe, ``&`` or a comment."""
    lines = []
    for block in _shell_blocks(page):
        for line in block.replace("\\\n", " ").splitlines():
            command = re.split(r"\s(?:>|\||&|#)", line.strip() + " ")[0].strip()
            for prefix in (".venv/bin/adaptleg ", "adaptleg "):
                if command.startswith(prefix):
                    lines.append(command[len(prefix):])
    return lines


def test_every_command_line_the_pages_print_is_one_adaptleg_accepts():
    """Each page's ``adaptleg`` commands parse with adaptleg's own parser (an option renamed or
    removed fails here), and name a scenario that exists where they name one."""
    import shlex

    from adaptleg.cli.commands import build_parser
    from adaptleg.scenarios.registry import get_scenario

    parser = build_parser()
    checked = 0
    for page in PAGES:
        for line in _command_lines(page):
            argv = shlex.split(line)
            try:
                args = parser.parse_args(argv)
            except SystemExit:
                pytest.fail(f"{page.name}: adaptleg {line}")
            name = getattr(args, "name", None)
            if name and args.command in ("run", "sweep", "compare", "emulate", "show"):
                get_scenario(name)
            checked += 1
    assert checked >= 30
