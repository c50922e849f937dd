"""Legs from URDF (Pinocchio): THOR's 2-DOF sagittal leg, a 6-joint THOR-like leg and Talos's
left leg from example-robot-data. The generic Slotine–Li regressor against Pinocchio's M, C and g;
the base parameters (6 for THOR's sagittal leg, as the hand derivation has); the hand-derived
model against the URDF's; the struts' lengths and moment arms against (3.8) and against finite
differences."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest

pytest.importorskip("pinocchio")

from adaptleg.errors import AdaptLegError  # noqa: E402
from adaptleg.models import sagittal_dynamics as sd  # noqa: E402
from adaptleg.models.actuator_geometry import length_and_moment_arm  # noqa: E402
from adaptleg.models.base_parameters import base_parameters, stacked_regressor  # noqa: E402
from adaptleg.models.regressor import regressor, theta_star  # noqa: E402
from adaptleg.models.sagittal_leg import SagittalLeg  # noqa: E402
from adaptleg.models.slotine_li_regressor import (  # noqa: E402
    extended_regressor,
    slotine_li_regressor,
)
from adaptleg.models.strut_actuators import StrutKinematics, load_struts  # noqa: E402
from adaptleg.models.urdf_leg import UrdfLeg, example_robot_data_urdf  # noqa: E402

LEGS = resources.files("adaptleg.data").joinpath("legs")
TALOS_LEFT_LEG = [f"leg_left_{i}_joint" for i in range(1, 7)]


def thor_sagittal() -> UrdfLeg:
    return UrdfLeg.from_urdf(str(LEGS / "thor_sagittal.urdf"))


def thor_6dof() -> UrdfLeg:
    return UrdfLeg.from_urdf(str(LEGS / "thor_6dof.urdf"))


def talos_left_leg() -> UrdfLeg:
    return UrdfLeg.from_urdf(example_robot_data_urdf("talos_data/robots/talos_reduced.urdf"),
                             TALOS_LEFT_LEG, name="talos_left_leg")  # fmt: skip


LEG_MAKERS = {"thor_sagittal": thor_sagittal, "thor_6dof": thor_6dof, "talos_left_leg":
              talos_left_leg}  # fmt: skip
BASE_COUNTS = {"thor_sagittal": 6, "thor_6dof": 38, "talos_left_leg": 36}


def random_states(leg: UrdfLeg, count: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield (leg.random_state(rng), *rng.normal(scale=2.0, size=(3, leg.n)))


@pytest.fixture(scope="module", params=list(LEG_MAKERS))
def leg(request) -> UrdfLeg:
    return LEG_MAKERS[request.param]()


def test_the_legs_load_with_their_joints(leg):
    assert leg.n == {"thor_sagittal": 2}.get(leg.name, 6)
    assert len(leg.inertial_parameters()) == 10 * leg.body_count


def test_the_regressor_gives_pinocchios_m_c_and_g(leg):
    """Y(q, q̇, q̇_r, q̈_r)·π = M q̈_r + C q̇_r + g, C Pinocchio's Christoffel matrix."""
    pi = leg.inertial_parameters()
    for q, dq, dqr, ddqr in random_states(leg, 40, seed=1):
        expected = (leg.mass_matrix(q) @ ddqr + leg.coriolis_matrix(q, dq) @ dqr
                    + leg.gravity(q))  # fmt: skip
        got = slotine_li_regressor(leg, q, dq, dqr, ddqr) @ pi
        assert np.allclose(got, expected, rtol=0, atol=1e-10 * (1 + np.abs(expected).max()))


def test_the_base_parameters_reproduce_the_full_regressor_on_fresh_states(leg):
    def draw(rng):
        q = leg.random_state(rng)
        return slotine_li_regressor(leg, q, *rng.normal(size=(3, leg.n)))

    base = base_parameters(stacked_regressor(draw, 200, seed=2))
    assert base.count == BASE_COUNTS[leg.name]
    pi = leg.inertial_parameters()
    pi_b = base.of(pi)
    for q, dq, dqr, ddqr in random_states(leg, 20, seed=3):  # states the QR never saw
        full = slotine_li_regressor(leg, q, dq, dqr, ddqr)
        assert np.allclose(base.regressor(full) @ pi_b, full @ pi, rtol=0, atol=1e-10)


def test_rotor_inertia_and_friction_columns_add_what_the_model_adds(leg):
    """With an armature set on Pinocchio's model (its M then includes it) and friction added
    to the reference, the extended regressor's extra parameters give the difference."""
    rng = np.random.default_rng(4)
    armature, viscous, coulomb = rng.uniform(0.01, 0.1, size=(3, leg.n))
    saved = leg.model.armature.copy()
    leg.model.armature = armature
    try:
        extra = np.column_stack([armature, viscous, coulomb]).ravel()
        pi = np.concatenate([leg.inertial_parameters(), extra])
        for q, dq, dqr, ddqr in random_states(leg, 10, seed=5):
            expected = (leg.mass_matrix(q) @ ddqr + leg.coriolis_matrix(q, dq) @ dqr
                        + leg.gravity(q) + viscous * dqr + coulomb * np.sign(dqr))  # fmt: skip
            got = extended_regressor(leg, q, dq, dqr, ddqr) @ pi
            assert np.allclose(got, expected, rtol=0, atol=1e-10)
    finally:
        leg.model.armature = saved


def test_thors_urdf_is_the_hand_derived_sagittal_model():
    """D, C·q̇ and G of (3.17)–(3.28) are Pinocchio's for the URDF written from the same
    numbers, and W·θ* of (3.54)–(3.55) is the generic Y·π (so the hand-derived C is the
    Christoffel one too)."""
    leg, p = thor_sagittal(), SagittalLeg.thor().parameters
    pi = leg.inertial_parameters()
    for q, dq, qrv, dqrv in random_states(leg, 50, seed=6):
        assert np.allclose(leg.mass_matrix(q), sd.mass_matrix(q, p), atol=1e-12)
        assert np.allclose(leg.coriolis_matrix(q, dq), sd.coriolis_matrix(q, dq, p), atol=1e-12)
        assert np.allclose(leg.gravity(q), sd.gravity_vector(q, p), atol=1e-12)
        generic = slotine_li_regressor(leg, q, dq, qrv, dqrv) @ pi
        assert np.allclose(regressor(q, dq, qrv, dqrv) @ theta_star(p), generic, atol=1e-9)


def test_thors_struts_are_the_moment_arms_of_3_8():
    leg, p = thor_sagittal(), SagittalLeg.thor().parameters
    struts = StrutKinematics(leg, load_struts(str(LEGS / "thor_sagittal_actuators.toml")))
    for q1, q2 in np.random.default_rng(7).uniform(-0.7, 0.5, size=(50, 2)):
        lengths, arms = struts.lengths_and_moment_arms(np.array([q1, q2]))
        knee = length_and_moment_arm(q2, p.knee_actuator)
        ankle = length_and_moment_arm(q1, p.ankle_actuator)
        assert np.allclose(lengths, [knee[0], ankle[0]], atol=1e-12)
        assert np.allclose(arms, [[0.0, knee[1]], [ankle[1], 0.0]], atol=1e-12)


def test_the_6_joint_legs_struts_moment_arms_are_the_derivatives_of_their_lengths():
    """∂L/∂q (Pinocchio's frame Jacobians) against central differences of L, and the ankle
    pair's 2 × 2 Jacobian (Appendix B) nonsingular over the ankle's range."""
    leg = thor_6dof()
    struts = StrutKinematics(leg, load_struts(str(LEGS / "thor_6dof_actuators.toml")))
    h = 1e-6
    for q, *_ in random_states(leg, 20, seed=8):
        _, arms = struts.lengths_and_moment_arms(q)
        numeric = np.empty_like(arms)
        for j in range(leg.n):
            step = np.zeros(leg.n)
            step[j] = h
            numeric[:, j] = (struts.lengths_and_moment_arms(q + step)[0]
                             - struts.lengths_and_moment_arms(q - step)[0]) / (2 * h)  # fmt: skip
        assert np.allclose(arms, numeric, atol=1e-8)
        ankle = arms[1:, :2]  # ankle_1 and ankle_2 on ankle roll and pitch
        assert abs(np.linalg.det(ankle)) > 1e-4
        assert np.allclose(arms[0, [0, 1, 3, 4, 5]], 0.0, atol=1e-12)  # the knee strut's


def test_a_bad_actuator_file_is_refused_in_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[actuator]]\nname = "knee"\njoints = ["knee_pitch"]\n')
    with pytest.raises(AdaptLegError, match="missing") as refused:
        load_struts(bad)
    assert "\n" not in str(refused.value)
    wrong_link = (LEGS / "thor_sagittal_actuators.toml").read_text().replace(
        'link_b = "shin"', 'link_b = "tibia"')
    path = tmp_path / "wrong.toml"
    path.write_text(wrong_link)
    with pytest.raises(AdaptLegError, match="no link 'tibia'"):
        StrutKinematics(thor_sagittal(), load_struts(path))


def test_an_unknown_joint_is_refused_with_the_joints_listed():
    with pytest.raises(AdaptLegError, match="no joint 'left_knee'.*leg_left_4_joint"):
        UrdfLeg.from_urdf(example_robot_data_urdf("talos_data/robots/talos_reduced.urdf"),
                          ["left_knee"])  # fmt: skip


def test_adaptleg_model_urdf_prints_joints_struts_and_base_parameters(capsys):
    from adaptleg.cli import main

    urdf, struts = str(LEGS / "thor_6dof.urdf"), str(LEGS / "thor_6dof_actuators.toml")
    assert main(["model", "--urdf", urdf, "--actuators", struts]) == 0
    out = capsys.readouterr().out
    assert "thor_6dof: 6 joints" in out and "base parameters: 38 of 60" in out
    assert "strut ankle_2" in out and "on ankle_pitch, ankle_roll" in out
    assert main(["model", "--urdf", urdf, "--joints", "hip_pitch,knee_pitch"]) == 0
    assert "2 joints" in capsys.readouterr().out


def test_adaptleg_model_refuses_a_missing_urdf_in_one_line(tmp_path, capsys):
    from adaptleg.cli import main

    assert main(["model", "--urdf", str(tmp_path / "none.urdf")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such URDF file" in err[0]


def test_adaptleg_model_emits_the_generated_c_whole_or_not_at_all(tmp_path, capsys):
    pytest.importorskip("casadi")
    from adaptleg.cli import main

    urdf, struts = str(LEGS / "thor_6dof.urdf"), str(LEGS / "thor_6dof_actuators.toml")
    out = tmp_path / "leg_c"
    assert main(["model", "--urdf", urdf, "--actuators", struts, "--emit-c", str(out),
                 "--float32"]) == 0  # fmt: skip
    assert sorted(p.name for p in out.iterdir()) == ["adaptleg_leg.c", "adaptleg_leg.h",
                                                     "wrapper.c"]  # fmt: skip
    assert "#define sin(x) sinf(x)" in (out / "adaptleg_leg.c").read_text()
    assert "generated C (float)" in capsys.readouterr().out
    assert main(["model", "--urdf", urdf, "--emit-c", str(out)]) == 2  # exists: refused
    assert "exists" in capsys.readouterr().err
    assert main(["model", "--emit-c", str(tmp_path / "x")]) == 2  # without --urdf
    assert sorted(p.name for p in tmp_path.iterdir()) == ["leg_c"]  # nothing half-written
