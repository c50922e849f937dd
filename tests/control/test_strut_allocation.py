"""Strut forces and joint torques of a URDF leg, both ways (3.13): the generated struts' lengths
and moment arms are Pinocchio's frames', the forces a controller commands give back its torques
at the same q, and a sidecar whose struts cannot give every driven joint's torque is refused."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("casadi")

from adaptleg.control.strut_allocation import (  # noqa: E402
    actuation_from_torques,
    actuator_names,
    make_actuation_map,
    torques_from_actuation_into,
)
from adaptleg.errors import ConfigurationError  # noqa: E402
from adaptleg.models.leg_codegen import GeneratedLeg  # noqa: E402
from adaptleg.models.strut_actuators import StrutKinematics, load_struts  # noqa: E402
from urdf_helpers import LEGS, random_joint_states, urdf_leg  # noqa: E402


@pytest.mark.parametrize("name", ["thor_sagittal", "thor_6dof"])
def test_forces_and_torques_round_trip_through_the_generated_struts(name):
    leg = urdf_leg(name)
    struts = load_struts(str(LEGS / f"{name}_actuators.toml"))
    generated = GeneratedLeg(leg, struts)
    kinematics = StrutKinematics(leg, struts)
    actuation = make_actuation_map(generated, struts, leg.joint_names)
    back = np.zeros(leg.n)
    for q, tau, *_ in random_joint_states(leg, 20, seed=9):
        lengths, arms = generated.strut_lengths_and_arms(q)
        expected_lengths, expected_arms = kinematics.lengths_and_moment_arms(q)
        assert np.allclose(lengths, expected_lengths, rtol=0, atol=1e-14)
        assert np.allclose(arms, expected_arms, rtol=0, atol=1e-14)
        u = actuation_from_torques(actuation, q, 30.0 * tau)
        m = len(struts)
        driven = actuation.driven
        # the forces give the driven joints' torques through Aᵀ (Pinocchio's A)
        assert np.allclose(expected_arms[:, driven].T @ u[:m], 30.0 * tau[driven], atol=1e-9)
        torques_from_actuation_into(actuation, q, u, back)
        assert np.allclose(back, 30.0 * tau, rtol=0, atol=1e-9)
    names = actuator_names(struts, leg.joint_names)
    assert names[: len(struts)] == [s.name for s in struts] and len(names) == leg.n


def test_struts_that_do_not_cover_their_joints_are_refused(tmp_path):
    leg = urdf_leg("thor_6dof")
    struts = load_struts(str(LEGS / "thor_6dof_actuators.toml"))[:2]  # knee and one ankle strut
    generated = GeneratedLeg(leg, struts)
    with pytest.raises(ConfigurationError, match="2 struts drive 3 joints") as refused:
        make_actuation_map(generated, struts, leg.joint_names)
    assert "\n" not in str(refused.value)
