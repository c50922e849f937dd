"""The compiled steps allocate nothing per step (the 1 kHz requirement of the controllers)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.slow
def test_steps_allocate_nothing_in_a_compiled_loop():
    """1000 extra steps in a compiled loop make zero NRT allocations, for every controller."""
    probe = Path(__file__).with_name("allocation_probe.py")
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    result = subprocess.run(
        [sys.executable, str(probe)], capture_output=True, text=True, env=env, check=False
    )
    assert result.returncode == 0, result.stderr
    counts = dict(line.split() for line in result.stdout.strip().splitlines())
    assert set(counts) == {"sagittal", "knee", "adppi", "ankle_pid", "scalar_loops"}
    assert all(int(v) == 0 for v in counts.values()), counts
