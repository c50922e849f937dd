"""The compile cache is fresh only while every file a kernel reaches is unchanged.

numba's own cache checks a kernel's file alone: after a change in a module the kernel inlines,
it loaded the old compiled code. Each test here runs a kernel in a fresh process, changes a file
*other than the kernel's*, runs again in another process and expects the new result; a run in
between without a change must load from the cache (so the tests cannot pass by not caching).
"""

import inspect
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import adaptleg
from adaptleg.compiled.cache import reachable_files, source_digest

PACKAGE = Path(adaptleg.__file__).resolve().parent


def _run(script: Path, cache: Path, path: Path) -> list[str]:
    """``script``'s printed words, run with its own numba cache and ``path`` first on the path."""
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "ADAPTLEG_CACHE_DIR": str(cache),
                   "PYTHONPATH": os.pathsep.join([str(path), os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, str(script)], env=environment, capture_output=True,
                            text=True, timeout=600, cwd=script.parent)  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout.split()


def _replace(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert text.count(old) == 1, f"{old!r} is not once in {path}"
    path.write_text(text.replace(old, new))


def test_a_loop_reaches_the_modules_it_inlines_and_not_the_command_line():
    """The knee loop compiled for the thesis's law (a module generated from the template)."""
    from adaptleg import SagittalLeg
    from adaptleg.control.joint_laws import KNEE_LAWS
    from adaptleg.control.knee_adaptive import make_knee_adaptive_params
    from adaptleg.simulation.knee_loop import LOOPS
    from adaptleg.simulation.knee_plant import FixedShinKnee

    leg = SagittalLeg.thor()
    gains = make_knee_adaptive_params(leg.parameters.knee_actuator)
    plant = FixedShinKnee(leg.description.knee_model, leg.parameters.knee_actuator, 9.81)
    loop = LOOPS.of(KNEE_LAWS.of(gains), plant)
    files = reachable_files(Path(inspect.getfile(loop.py_func)))
    reached = {p.relative_to(PACKAGE).as_posix() for p in files if p.is_relative_to(PACKAGE)}
    # the template, the plant it integrates, the law it steps, a constant of the law
    # (MAX_PERIOD_S), and the package whose names it imports (compiled/__init__.py re-exports
    # kernel)
    assert {"simulation/knee_loop.py", "simulation/knee_plant.py", "models/knee_model.py",
            "control/knee_adaptive.py", "control/nonfinite.py",
            "compiled/__init__.py"} <= reached  # fmt: skip
    # not the command line, nor the top-level package a Python import runs but no kernel uses
    assert not {"cli/commands.py", "hardware/host.py", "__init__.py"} & reached


def test_the_digest_follows_the_contents_of_a_reached_file(tmp_path):
    (tmp_path / "scale.py").write_text("SCALE = 2.0\n")
    (tmp_path / "law.py").write_text("from scale import SCALE\n")
    before = source_digest(tmp_path / "law.py")
    assert source_digest(tmp_path / "law.py") == before
    (tmp_path / "scale.py").write_text("SCALE = 5.0\n")
    assert source_digest(tmp_path / "law.py") != before


KERNEL_USER = """
from adaptleg.compiled import kernel
from scale import SCALE

@kernel
def scaled(x):
    return SCALE * x

print(scaled(3.0), sum(scaled.stats.cache_hits.values()))
"""


def test_a_constant_changed_in_another_file_compiles_the_kernel_again(tmp_path):
    """The kernel is in law.py, the constant in scale.py beside it."""
    (tmp_path / "scale.py").write_text("SCALE = 2.0\n")
    script = tmp_path / "law.py"
    script.write_text(KERNEL_USER)
    cache = tmp_path / "cache"
    assert _run(script, cache, tmp_path) == ["6.0", "0"]  # compiled
    assert _run(script, cache, tmp_path) == ["6.0", "1"]  # loaded
    (tmp_path / "scale.py").write_text("SCALE = 5.0\n")
    assert _run(script, cache, tmp_path) == ["15.0", "0"]  # compiled again
    assert _run(script, cache, tmp_path) == ["15.0", "1"]


def test_numba_alone_would_have_run_the_old_constant(tmp_path):
    """What the cache is for: the same files with numba's own cache give the stale 6.0."""
    (tmp_path / "scale.py").write_text("SCALE = 2.0\n")
    script = tmp_path / "law.py"
    script.write_text(KERNEL_USER.replace("from adaptleg.compiled import kernel",
                                          "from numba import njit as kernel").replace(
                                              "@kernel", "@kernel(cache=True)"))  # fmt: skip
    cache = tmp_path / "cache"
    assert _run(script, cache, tmp_path) == ["6.0", "0"]
    (tmp_path / "scale.py").write_text("SCALE = 5.0\n")
    assert _run(script, cache, tmp_path) == ["6.0", "1"]


KNEE_LOOP = """
import adaptleg
run = adaptleg.run("knee-sim", duration_s=0.2)
from adaptleg.simulation.knee_loop import LOOPS
[loop] = LOOPS.kernels()
print(repr(float(run.signals["theta_1"][-1])), sum(loop.stats.cache_hits.values()))
"""


@pytest.mark.slow
def test_a_copied_package_runs_a_constant_changed_in_a_module_its_loop_inlines(tmp_path):
    """adaptleg copied whole; the knee loop (simulation/knee_loop.py) inlines the knee law,
    which calls ``valid_period`` of control/nonfinite.py: a bound of 1 µs makes every 1 ms
    period a fault, so θ stays at θ(0)."""
    copy = tmp_path / "src"
    shutil.copytree(PACKAGE, copy / "adaptleg",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))  # fmt: skip
    script = tmp_path / "knee.py"
    script.write_text(KNEE_LOOP)
    cache = tmp_path / "cache"
    adapted, hits = _run(script, cache, copy)
    assert hits == "0"
    assert _run(script, cache, copy) == [adapted, "1"]
    _replace(copy / "adaptleg" / "control" / "nonfinite.py", "MAX_PERIOD_S = 1.0",
             "MAX_PERIOD_S = 1e-6")  # fmt: skip
    held, hits = _run(script, cache, copy)
    assert hits == "0" and held != adapted
    from adaptleg.scenarios import get_scenario

    assert float(held) == get_scenario("knee-sim").defaults["initial.theta"][0]


SHAPES = """
from typing import NamedTuple

class Point(NamedTuple):
    x: float
"""
KERNELS = """
from adaptleg.compiled import kernel

@kernel
def first(p):
    return 2.0 * p[0]
"""
CALLER = """
import kernels, shapes
print(kernels.first(shapes.Point(3.0)), sum(kernels.first.stats.cache_hits.values()))
"""


def test_a_named_tuple_class_renamed_compiles_again_instead_of_failing_in_numba(tmp_path):
    """The cache's index names its signatures' classes; after ``Point`` became ``Vector`` (a
    law's state class renamed or merged) numba raised AttributeError reading it. It is a stale
    index: the kernel compiles again."""
    (tmp_path / "shapes.py").write_text(SHAPES)
    (tmp_path / "kernels.py").write_text(KERNELS)
    script = tmp_path / "caller.py"
    script.write_text(CALLER)
    cache = tmp_path / "cache"
    assert _run(script, cache, tmp_path) == ["6.0", "0"]
    assert _run(script, cache, tmp_path) == ["6.0", "1"]
    _replace(tmp_path / "shapes.py", "class Point", "class Vector")
    _replace(script, "shapes.Point(3.0)", "shapes.Vector(3.0)")
    assert _run(script, cache, tmp_path) == ["6.0", "0"]  # compiled again, not an error
    assert _run(script, cache, tmp_path) == ["6.0", "1"]


FORCE_RIG = """
import user_law
from adaptleg.simulation.force_loop import force_loop
user_law.main()
print(sum(force_loop.stats.cache_hits.values()))
"""


@pytest.mark.slow
def test_a_law_registered_from_a_users_module_is_part_of_the_loop_compiled_for_it(tmp_path):
    """The force loop dispatches on the gains' class to a law in the user's module, which the
    loop's module does not import: the class's file is in the key of the loop's entry. (A law
    defined in ``__main__`` is not cached by numba at all.)"""
    probe = Path(__file__).parents[1] / "control" / "custom_force_law_probe.py"
    law = tmp_path / "user_law.py"
    law.write_text(probe.read_text().replace('if __name__ == "__main__":', "if False:"))
    script = tmp_path / "rig.py"
    script.write_text(FORCE_RIG)
    cache = tmp_path / "cache"
    assert _run(script, cache, tmp_path) == ["ok", "0"]
    assert _run(script, cache, tmp_path) == ["ok", "1"]
    # the logged value and the probe's check of it: a stale loop would log 2 u and fail
    _replace(law, "return (state[0], 2.0 * state[0])", "return (state[0], 3.0 * state[0])")
    _replace(law, '2.0 * run.signals["output_a"]', '3.0 * run.signals["output_a"]')
    assert _run(script, cache, tmp_path) == ["ok", "0"]




@pytest.mark.parametrize("ours", [True, False], ids=["ours", "numba's"])
def test_two_processes_saving_overloads_at_once_never_swap_their_code(tmp_path, ours):
    """numba names an overload's data file by the first number free in the index it read and
    saves the index before the data: two test workers compiling two overloads of one kernel
    at once both took ``.1``, and the index named one overload's file holding the other's code
    (run on the wrong types: a segmentation fault in CI). Ours names a file by its overload's
    key and writes it before the index: a race costs at most a compile, never the wrong code.
    The race here: the second process saves its overload entirely, from the index as it read
    it before the first saved, between the first's index and data writes."""
    from numba.core.caching import IndexDataCacheFile

    from adaptleg.compiled.cache import _IndexFile

    kind = _IndexFile if ours else IndexDataCacheFile

    def index_file():
        return kind(str(tmp_path), "kernel-1.py311", ("stamp", "digest"))

    first, second = index_file(), index_file()
    stale = second._load_index()
    second._load_index = lambda: dict(stale)
    write = first._save_data

    def first_writes_its_code(name, data):
        second.save(("int64",), "code for int64")
        write(name, data)

    first._save_data = first_writes_its_code
    first.save(("float64",), "code for float64")
    reader = index_file()
    loaded = [reader.load(key) for key in (("float64",), ("int64",))]
    if ours:
        assert loaded in (["code for float64", "code for int64"], [None, "code for int64"])
    else:
        assert loaded == [None, "code for float64"]  # the int64 overload runs float64's code
