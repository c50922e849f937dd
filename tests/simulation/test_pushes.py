"""Hip pushes: the table, the force at a time, bad directions."""

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.simulation.pushes import hip_force_into, push_table


def test_push_force_is_on_only_during_the_push():
    """A +x push of 100 N for 0.25 s from t = 2 s; −y from t = 6 s."""
    table = push_table(100.0, 0.25, [2.0, 6.0], ["+x", "-y"])
    out = np.empty(2)
    hip_force_into(out, table, 1.999)
    np.testing.assert_array_equal(out, [0.0, 0.0])
    hip_force_into(out, table, 2.0)
    np.testing.assert_array_equal(out, [100.0, 0.0])
    hip_force_into(out, table, 2.2499)
    np.testing.assert_array_equal(out, [100.0, 0.0])
    hip_force_into(out, table, 2.25)
    np.testing.assert_array_equal(out, [0.0, 0.0])
    hip_force_into(out, table, 6.1)
    np.testing.assert_array_equal(out, [0.0, -100.0])


def test_bad_direction_and_mismatched_lists():
    """Directions are ±x/±y, one per start time."""
    with pytest.raises(ConfigurationError, match="allowed"):
        push_table(100.0, 0.25, [1.0], ["up"])
    with pytest.raises(ConfigurationError, match="directions"):
        push_table(100.0, 0.25, [1.0, 2.0], ["+x"])
