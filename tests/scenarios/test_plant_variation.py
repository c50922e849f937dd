"""plant.* keys change the simulated leg, never what the controller is told."""

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario

HEAVIER = {"plant.thigh_mass_scale": 1.3, "plant.thigh_com_dy_mm": 15.0}


@pytest.mark.parametrize(
    ("name", "theta", "signal"),
    [("sagittal-tracking", "theta_1", "q_knee_rad"), ("squat", "theta_2", "force_knee_n")],
)
def test_variation_moves_the_plant_not_the_initial_estimate(name, theta, signal):
    """θ(0) is the drawn leg's in both runs; the printed leg moves (or pushes) differently."""
    short = {"duration_s": 0.5}
    drawn = get_scenario(name).run(short)
    printed = get_scenario(name).run({**short, **HEAVIER})
    assert printed.signal(theta)[0] == drawn.signal(theta)[0]
    assert np.max(np.abs(printed.signal(signal) - drawn.signal(signal))) > 1e-3


def test_a_bad_scale_is_one_line():
    """A mass scale ≤ 0 is refused naming the link and the field."""
    with pytest.raises(ConfigurationError, match="thigh mass_scale"):
        get_scenario("squat").run({"duration_s": 0.1, "plant.thigh_mass_scale": 0.0})
