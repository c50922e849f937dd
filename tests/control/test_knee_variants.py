"""Controller variants of the knee law."""

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.control.knee_variants import knee_controller_setup, knee_theta_star
from adaptleg.errors import ConfigurationError
from adaptleg.models.payload import KG_PER_LB
from adaptleg.scenarios import get_scenario


def test_true_theta_of_the_cad_thigh_is_the_squat_start():
    """θ* (5.19)–(5.21) of the drawn thigh with 20 lb is the squat's θ(0) (to its 2 decimals)."""
    leg = SagittalLeg.thor().with_payload(20 * KG_PER_LB)
    theta = knee_theta_star(leg.parameters.thigh, leg.parameters.gravity_m_per_s2)
    np.testing.assert_allclose(theta, get_scenario("squat").defaults["initial.theta"], atol=6e-3)


@pytest.mark.parametrize("name", ["pd", "computed-torque", "ideal"])
def test_fixed_variants_do_not_adapt(name):
    """pd, computed-torque and ideal keep θ fixed (Γ = 0); pd's θ is zero."""
    thigh = SagittalLeg.thor().parameters.thigh
    gamma, theta0 = knee_controller_setup(name, (1.25, 20.0, 0.03), (-0.8, -40.0, 1.7), thigh, 9.81)
    assert not np.any(gamma)
    assert (not np.any(theta0)) == (name == "pd")


def test_reduced_laws_are_refused_for_the_knee():
    """The sagittal-only variants are one line saying what the knee law allows."""
    with pytest.raises(ConfigurationError, match=r"not a knee controller .*allowed: adaptive, pd"):
        get_scenario("squat").run({"controller": "adaptive-base", "duration_s": 0.1})
