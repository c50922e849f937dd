"""Controller variants of the knee law."""

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
from adaptleg.control.knee_variants import knee_controller_setup, knee_theta_star
from adaptleg.errors import ConfigurationError
from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.payload import KG_PER_LB
from adaptleg.scenarios import get_scenario


def test_true_theta_of_the_cad_thigh_is_the_squat_start():
    """θ* (5.19)–(5.21) of the drawn thigh with 20 lb is the squat's θ(0) (to its 2 decimals)."""
    leg = SagittalLeg.thor().with_payload(20 * KG_PER_LB)
    theta = knee_theta_star(knee_model_of_thigh(leg.parameters.thigh),
                            leg.parameters.gravity_m_per_s2)
    np.testing.assert_allclose(theta, get_scenario("squat").defaults["initial.theta"], atol=6e-3)


@pytest.mark.parametrize("name", ["pd", "computed-torque", "ideal"])
def test_fixed_variants_do_not_adapt(name):
    """pd, computed-torque and ideal keep θ fixed (Γ = 0); pd's θ is zero."""
    p = SagittalLeg.thor().parameters
    gains = make_knee_adaptive_params(p.knee_actuator, adaptation_gain=(1.25, 20.0, 0.03))
    setup = knee_controller_setup(name, gains, (-0.8, -40.0, 1.7), -0.1,
                                  knee_model_of_thigh(p.thigh), 9.81)  # fmt: skip
    assert not np.any(setup.gains.adaptation_gain)
    assert (not np.any(setup.state.theta)) == (name == "pd")
    assert setup.state.reference_position == -0.1


def test_reduced_laws_are_refused_for_the_knee():
    """The sagittal-only variants are one line saying what the knee law allows."""
    with pytest.raises(ConfigurationError, match=r"not a knee controller .*allowed: adaptive, pd"):
        get_scenario("squat").run({"controller": "adaptive-base", "duration_s": 0.1})
