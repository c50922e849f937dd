"""The compile options every kernel shares, and the numba versions they are tested with."""

import pytest


def test_numba_outside_the_tested_range_is_one_clear_line():
    """The installed numba passes; another minor release, or garbage, names the range to install."""
    import numba

    from adaptleg.compiled.kernel import check_numba_version
    from adaptleg.errors import AdaptLegError

    check_numba_version(numba.__version__)
    for version in ("0.67.0", "0.69.0rc1", "1.0", "dev"):
        with pytest.raises(AdaptLegError, match=r"adaptleg needs numba>=0\.68,<0\.69") as info:
            check_numba_version(version)
        assert "\n" not in str(info.value) and version in str(info.value)


def test_a_compiled_entry_computes_what_the_dispatcher_does():
    """The RK4 of a plant through its resolved entry point and through numba's dispatch: the
    same state to the bit after 50 steps."""
    import numpy as np

    import adaptleg
    from adaptleg.compiled import compiled_entry
    from adaptleg.simulation.rk4 import rk4_advance

    leg = adaptleg.load_leg_description()
    knee = adaptleg.FixedShinKnee(leg.knee_model, leg.sagittal.knee_actuator, 9.81)
    by_entry, by_dispatch = np.array([0.05, 0.0]), np.array([0.05, 0.0])
    entry = compiled_entry(rk4_advance, knee, by_entry, (120.0,), 0, 1e-4, 50)
    entry(knee, by_entry, (120.0,), 0, 1e-4, 50)
    rk4_advance(knee, by_dispatch, (120.0,), 0, 1e-4, 50)
    assert by_entry[0] != 0.05 and np.array_equal(by_entry, by_dispatch)
