"""Force laws by name: a new one is one registration, run by the force rigs' compiled loop."""


import os
import subprocess
import sys
from pathlib import Path

import pytest

from adaptleg.control.force_laws import _BY_GAINS, FORCE_CONTROLLERS, register_force_law
from adaptleg.errors import ConfigurationError


@pytest.mark.slow
def test_a_registered_force_law_runs_and_logs_what_it_declares(tmp_path):
    """A proportional law of the user's: one registration; the rig's compiled loop runs it and
    logs its two declared values. In a process with a compile cache of its own: a cached kernel's
    index records the classes it was compiled for, and another process that cannot import a
    test module's class could not load that kernel from the shared cache any more."""
    probe = Path(__file__).with_name("custom_force_law_probe.py")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    result = subprocess.run([sys.executable, str(probe)], env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stdout.split() == ["ok"]


def test_the_built_in_laws_and_one_line_for_an_unknown_one():
    """PI, MRAC and ADP-PI are registered; a gains class belongs to one law; unknown names fail."""
    assert FORCE_CONTROLLERS.names() == ("PI", "MRAC", "ADP-PI")
    pi = FORCE_CONTROLLERS.get("PI")
    with pytest.raises(ValueError, match="already belongs"):
        register_force_law("PI again", next(c for c, law in _BY_GAINS.items() if law is pi), pi)
    with pytest.raises(ConfigurationError, match=r"not a force controller \(allowed: PI, MRAC"):
        FORCE_CONTROLLERS.get("LQR")
