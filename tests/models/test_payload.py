"""A point-mass payload at the hip folded into the thigh."""

import numpy as np
import pytest
from hypothesis import given

from adaptleg import InvalidInputError, SagittalLeg
from adaptleg.models.chain_functions import chain_parameter_vector, numeric_chain
from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.parameters import LinkParameters
from adaptleg.models.payload import KG_PER_LB, thigh_with_hip_payload

from conftest import finite, joint_angles


@given(payload=finite(0.0, 40.0))
def test_mass_moments_about_the_knee_are_conserved(thor, payload):
    """Mass, first moment and inertia about the knee are those of thigh + point mass at (0, L2)."""
    t = thor.parameters.thigh
    c = thigh_with_hip_payload(t, payload)
    assert c.mass_kg == pytest.approx(t.mass_kg + payload)
    assert c.mass_kg * c.com_x_m == pytest.approx(t.mass_kg * t.com_x_m)
    assert c.mass_kg * c.com_y_m == pytest.approx(t.mass_kg * t.com_y_m + payload * t.length_m)
    about_knee = c.inertia_kg_m2 + c.mass_kg * (c.com_x_m**2 + c.com_y_m**2)
    expected = t.inertia_kg_m2 + t.mass_kg * (t.com_x_m**2 + t.com_y_m**2) + payload * t.length_m**2
    assert about_knee == pytest.approx(expected)


@given(q=joint_angles)
def test_payload_leg_equals_three_body_chain(q):
    """D and G with a 15 kg payload equal the first block of a 3-link chain whose third link is
    a point mass at the hip (derived independently by the symbolic model)."""
    payload = 15.0
    leg = SagittalLeg.thor(payload)
    base = SagittalLeg.thor().parameters
    point = LinkParameters(0.1, 0.0, 0.0, payload, 0.0)
    params = chain_parameter_vector([base.shin, base.thigh, point], base.gravity_m_per_s2)
    chain = numeric_chain(3)
    q3 = np.array([q[0], q[1], 0.3])
    np.testing.assert_allclose(
        chain.mass_matrix(q3, params)[:2, :2], leg.mass_matrix(q), rtol=1e-12
    )
    np.testing.assert_allclose(
        chain.gravity(q3, params)[:2], leg.gravity(q), rtol=1e-12, atol=1e-12
    )


def test_twenty_pounds_reproduce_the_knee_simulation_parameters(thor):
    """docs/design.md E10: the 5.3 knee model is the thigh with ≈20 lb at the hip."""
    model = knee_model_of_thigh(thigh_with_hip_payload(thor.parameters.thigh, 20 * KG_PER_LB))
    thesis = thor.description.knee_model
    assert model.mass_kg == pytest.approx(thesis.mass_kg, rel=0.01)
    assert model.com_y_m == pytest.approx(thesis.com_y_m, abs=5e-4)
    assert model.inertia_kg_m2 == pytest.approx(thesis.inertia_kg_m2, rel=0.03)


def test_zero_payload_is_identity(thor):
    """No payload leaves the thigh unchanged."""
    assert thigh_with_hip_payload(thor.parameters.thigh, 0.0) == thor.parameters.thigh


@pytest.mark.parametrize("payload", [-1.0, float("nan")])
def test_bad_payload_rejected(payload):
    """A negative or non-finite payload is refused."""
    with pytest.raises(InvalidInputError, match="payload_kg"):
        SagittalLeg.thor(payload)
