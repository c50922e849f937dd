"""A printed leg that differs from its drawing: the variation acts on the dynamics as it should."""

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.models.leg_variation import LinkVariation, vary_leg
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.sagittal_dynamics import gravity_vector, mass_matrix

Q = np.array([0.2, -0.7])


@pytest.fixture(scope="module")
def drawn():
    return load_leg_description()


def test_no_variation_is_the_drawn_leg(drawn):
    """Without a variation the description is returned unchanged."""
    assert vary_leg(drawn) is drawn


@pytest.mark.parametrize("scale", [0.7, 1.3])
def test_scaling_every_mass_and_inertia_scales_d_and_g(drawn, scale):
    """D and G are linear in masses and inertias: scaling all of them by s scales both by s."""
    v = LinkVariation(mass_scale=scale, inertia_scale=scale)
    varied = vary_leg(drawn, v, v).sagittal
    np.testing.assert_allclose(
        mass_matrix(Q, varied), scale * mass_matrix(Q, drawn.sagittal), rtol=1e-12
    )
    np.testing.assert_allclose(
        gravity_vector(Q, varied), scale * gravity_vector(Q, drawn.sagittal), rtol=1e-12
    )


def test_com_offset_changes_gravity_linearly(drawn):
    """G is linear in the centre of mass: +d and −d change it by opposite amounts, 2d by twice."""
    base = gravity_vector(Q, drawn.sagittal)

    def change(dx, dy):
        thigh = LinkVariation(com_dx_m=dx, com_dy_m=dy)
        return gravity_vector(Q, vary_leg(drawn, thigh=thigh).sagittal) - base

    np.testing.assert_allclose(change(0.01, -0.015), -change(-0.01, 0.015), atol=1e-12)
    np.testing.assert_allclose(change(0.02, -0.03), 2 * change(0.01, -0.015), atol=1e-12)
    assert np.all(np.abs(change(0.01, -0.015)) > 1e-3)


def test_shin_variation_leaves_the_thigh(drawn):
    """Varying the shin changes the shin only (and nothing of the geometry)."""
    varied = vary_leg(drawn, shin=LinkVariation(mass_scale=1.2, com_dy_m=0.01)).sagittal
    assert varied.thigh == drawn.sagittal.thigh
    assert varied.knee_actuator == drawn.sagittal.knee_actuator
    assert varied.shin.mass_kg == pytest.approx(1.2 * drawn.sagittal.shin.mass_kg)


@pytest.mark.parametrize(
    "variation", [LinkVariation(mass_scale=0.0), LinkVariation(inertia_scale=-1.0),
                  LinkVariation(com_dx_m=float("nan"))],
)  # fmt: skip
def test_bad_variation_is_refused(drawn, variation):
    """A scale ≤ 0 or a non-finite value is one clear error naming the field."""
    with pytest.raises(ConfigurationError, match="thigh"):
        vary_leg(drawn, thigh=variation)
