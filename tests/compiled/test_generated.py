"""Generated wrappers are cached on disk: a second process loads what the first compiled."""

import os
import subprocess
import sys

import pytest

PROBE = """
import adaptleg
from adaptleg.compiled import flat_step  # noqa: F401
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
leg = adaptleg.SagittalLeg.thor()
knee = adaptleg.KneeAdaptiveController(make_knee_adaptive_params(leg.parameters.knee_actuator),
                                       -0.3, (0.9, -45.0, 1.9), 1e-2)
force = knee.step(0.0, -0.3, 0.0, 0.1, -0.2, 0.0, 0.0)
dispatchers = [m.flat for name, m in __import__("sys").modules.items()
               if name.startswith("adaptleg_generated_")]
print(force, sum(sum(d.stats.cache_hits.values()) for d in dispatchers), len(dispatchers))
"""


def _probe(cache_dir: str) -> tuple[float, int, int]:
    env = {**os.environ, "ADAPTLEG_CACHE_DIR": cache_dir}
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                         env=env, check=True).stdout.split()  # fmt: skip
    return float(out[0]), int(out[1]), int(out[2])


@pytest.mark.slow
def test_a_second_process_loads_the_wrapper_from_the_cache(tmp_path):
    first = _probe(str(tmp_path))
    second = _probe(str(tmp_path))
    assert first[2] == second[2] == 1  # the knee law's wrapper, as a module of its own
    assert first[1] == 0 and second[1] >= 1  # compiled, then loaded
    assert first[0] == second[0]


@pytest.mark.slow
def test_an_unwritable_cache_directory_falls_back_to_memory():
    force, hits, modules = _probe("/proc/adaptleg-cannot-write")
    assert modules == 0 and hits == 0 and force == force  # compiled in memory, and it runs
