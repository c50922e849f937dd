"""The sagittal leg in MuJoCo (``models.mjcf_leg``) against the thesis's equations, which MuJoCo
does not know: its mass matrix and bias forces against (3.18)–(3.28), its tendons' moment arms
against (3.8), a passive swing against the hand-derived model integrated finely, its energy."""

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from adaptleg.models.actuator_geometry import length_and_moment_arm
from adaptleg.models.sagittal_leg import SagittalLeg


def _mujoco():
    from adaptleg.models.mjcf_leg import import_mujoco  # chooses the renderer's OpenGL first

    if not os.environ.get("CI") and importlib.util.find_spec("mujoco") is None:
        pytest.skip("needs adaptleg[mujoco]")  # CI installs the dev extra, which has it
    return import_mujoco()


@pytest.fixture(scope="module", params=[0.0, 9.07, 31.75])  # no payload, 20 lb, 70 lb
def leg_and_model(request):
    from adaptleg.models.mjcf_leg import sagittal_model

    _mujoco()
    leg = SagittalLeg.thor(payload_kg=request.param)
    return leg, sagittal_model(leg.parameters, request.param)


def _hand_model_swing(leg, q0: np.ndarray, times: np.ndarray) -> np.ndarray:
    """q(t) of (3.9) without input, by scipy's DOP853 at a 1e-12 tolerance, from rest at q0."""
    zero = np.zeros(2)

    def field(_t, x):
        return np.concatenate([x[2:], leg.forward_dynamics(x[:2], x[2:], zero)])

    return solve_ivp(field, (0.0, times[-1]), np.concatenate([q0, zero]), method="DOP853",
                     t_eval=times, rtol=1e-12, atol=1e-12).y[:2].T  # fmt: skip


def _pinocchios_dynamics_checked(mujoco, model, leg, rng, states: int, tolerance: float,
                                 angle_rad: float):
    """Checks MuJoCo's mass matrix and bias forces against Pinocchio's (``UrdfLeg``) at random
    states, yielding each state's q and MuJoCo's data after its forward pass."""
    data = mujoco.MjData(model)
    for _ in range(states):
        q, dq = rng.uniform(-angle_rad, angle_rad, leg.n), rng.uniform(-2, 2, leg.n)
        data.qpos[:], data.qvel[:] = q, dq
        mujoco.mj_forward(model, data)
        mass = np.zeros((leg.n, leg.n))
        mujoco.mj_fullM(model, data, mass)
        np.testing.assert_allclose(mass, leg.mass_matrix(q), rtol=tolerance, atol=1e-12)
        bias = leg.coriolis_matrix(q, dq) @ dq + leg.gravity(q)
        np.testing.assert_allclose(data.qfrc_bias, bias, rtol=tolerance, atol=1e-10)
        yield q, data


def _states(leg, n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    r = leg.joint_range
    q = np.column_stack([rng.uniform(r.ankle_min_rad, r.ankle_max_rad, n),
                         rng.uniform(r.knee_min_rad, r.knee_max_rad, n)])  # fmt: skip
    return q, rng.uniform(-3.0, 3.0, (n, 2))


def test_mass_matrix_and_bias_forces_are_the_thesis_equations(leg_and_model):
    mujoco = _mujoco()
    leg, model = leg_and_model
    data = mujoco.MjData(model)
    for q, dq in zip(*_states(leg, 50), strict=True):
        data.qpos[:], data.qvel[:] = q, dq
        mujoco.mj_forward(model, data)
        mass = np.zeros((2, 2))
        mujoco.mj_fullM(model, data, mass)
        np.testing.assert_allclose(mass, leg.mass_matrix(q), rtol=1e-12, atol=1e-12)
        bias = leg.coriolis_matrix(q, dq) @ dq + leg.gravity(q)  # C(q, dq)·dq + G(q)
        np.testing.assert_allclose(data.qfrc_bias, bias, rtol=1e-11, atol=1e-11)


def test_the_struts_moment_arms_and_lengths_are_3_8_over_the_joint_range(leg_and_model):
    """MuJoCo's moment arm of each tendon actuator (∂ length / ∂q, its own computation)."""
    from adaptleg.models.mjcf_leg import actuator_moments

    mujoco = _mujoco()
    leg, model = leg_and_model
    data = mujoco.MjData(model)
    r, p = leg.joint_range, leg.parameters
    for q1, q2 in zip(np.linspace(r.ankle_min_rad, r.ankle_max_rad, 41),
                      np.linspace(r.knee_min_rad, r.knee_max_rad, 41), strict=True):  # fmt: skip
        data.qpos[:] = q1, q2
        mujoco.mj_forward(model, data)
        (ankle_length, ankle_arm), (knee_length, knee_arm) = (
            length_and_moment_arm(q1, p.ankle_actuator), length_and_moment_arm(q2, p.knee_actuator))
        np.testing.assert_allclose(actuator_moments(model, data)[:2],
                                   [[ankle_arm, 0.0], [0.0, knee_arm]], rtol=0, atol=1e-9)
        np.testing.assert_allclose(data.ten_length, [ankle_length, knee_length], rtol=0,
                                   atol=1e-12)  # fmt: skip


def test_an_actuator_force_gives_the_thesis_joint_torque(leg_and_model):
    """ctrl = u [N] on the struts: MuJoCo's actuator torque is B(q)·u (3.13)."""
    mujoco = _mujoco()
    leg, model = leg_and_model
    data = mujoco.MjData(model)
    for q, dq in zip(*_states(leg, 20, seed=2), strict=True):
        data.qpos[:], data.qvel[:], data.ctrl[:] = q, dq, (400.0, -900.0, 0.0, 0.0)
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.qfrc_actuator, leg.input_matrix(q) @ [400.0, -900.0],
                                   rtol=1e-12, atol=1e-9)  # fmt: skip


def test_a_push_at_the_hip_gives_the_hip_jacobians_torque(leg_and_model):
    """ctrl = F [N] on the push actuators: MuJoCo's torque is J_H(q)ᵀ·F (3.81)."""
    from adaptleg.models import sagittal_dynamics as dyn

    mujoco = _mujoco()
    leg, model = leg_and_model
    data = mujoco.MjData(model)
    for q, _ in zip(*_states(leg, 20, seed=3), strict=True):
        data.qpos[:], data.ctrl[:] = q, (0.0, 0.0, 100.0, -60.0)
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.qfrc_actuator,
                                   dyn.hip_jacobian(q, leg.parameters).T @ [100.0, -60.0],
                                   rtol=1e-12, atol=1e-9)  # fmt: skip


def test_a_passive_swing_follows_the_hand_derived_model_to_a_microradian(leg_and_model):
    """2 s of the leg swinging under gravity alone: MuJoCo (RK4 at 0.1 ms) and (3.9) integrated
    by scipy's DOP853 at a 1e-12 tolerance agree within 1e-9 rad; and MuJoCo's own energy stays
    within 1e-6 of its start. The leg hangs from the ankle (turned half a turn), so that it
    swings: upright it falls, and a fall grows any difference, down to rounding's, e-fold
    every quarter second (6e-6 rad after 2 s with 70 lb at the hip)."""
    mujoco = _mujoco()
    leg, model = leg_and_model
    model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data = mujoco.MjData(model)
    q0 = np.array([np.pi - 0.4, 0.6])
    data.qpos[:] = q0
    steps = round(2.0 / model.opt.timestep)
    mujoco.mj_forward(model, data)
    energy0 = data.energy.sum()
    trajectory, drift = np.empty((steps, 2)), 0.0
    for k in range(steps):
        mujoco.mj_step(model, data)
        trajectory[k] = data.qpos
        drift = max(drift, abs(data.energy.sum() - energy0))
    reference = _hand_model_swing(leg, q0, model.opt.timestep * np.arange(1, steps + 1))
    assert np.max(np.abs(trajectory - reference)) < 1e-9  # measured: at most 6e-11 rad
    assert np.ptp(trajectory[:, 1]) > 0.5  # it swung
    assert drift < 1e-6 * max(1.0, abs(energy0))


def test_the_written_mjcf_is_the_same_model_and_is_written_whole(tmp_path):
    from adaptleg.models.mjcf_leg import sagittal_model, sagittal_spec, write_mjcf

    mujoco = _mujoco()
    leg = SagittalLeg.thor(payload_kg=9.07)
    path = write_mjcf(sagittal_spec(leg.parameters, payload_kg=9.07), tmp_path / "leg.xml")
    loaded, built = mujoco.MjModel.from_xml_path(str(path)), sagittal_model(leg.parameters, 9.07)
    masses = []
    for model in (loaded, built):
        data = mujoco.MjData(model)
        data.qpos[:] = 0.2, -0.7
        mujoco.mj_forward(model, data)
        masses.append(np.zeros((2, 2)))
        mujoco.mj_fullM(model, data, masses[-1])
    np.testing.assert_allclose(masses[0], masses[1], rtol=1e-7)  # MJCF prints 9 digits
    assert [loaded.actuator(i).name for i in range(loaded.nu)] == [
        "ankle_strut", "knee_strut", "hip_push_x", "hip_push_y"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["leg.xml"]  # no partial file left


def test_adaptleg_model_writes_the_mjcf_and_refuses_a_path_in_one_line(tmp_path, capsys):
    from adaptleg.cli import main

    mujoco = _mujoco()
    path = tmp_path / "thor_20lb.xml"
    assert main(["model", "--payload-kg", "9.07", "--mjcf", str(path)]) == 0
    assert f"MuJoCo model (MJCF): {path}" in capsys.readouterr().out
    model = mujoco.MjModel.from_xml_path(str(path))
    assert (model.nq, model.nu, model.ntendon) == (2, 4, 2) and model.geom("payload")
    for refused in (path, tmp_path / "no_such_directory" / "leg.xml"):
        assert main(["model", "--mjcf", str(refused)]) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and len(captured.err.strip().splitlines()) == 1
        assert str(refused) in captured.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thor_20lb.xml"]


def test_the_fixed_shin_knee_moves_as_5_7():
    """5.3's knee on MuJoCo (its J about the knee made a centroidal inertia): the acceleration
    of (5.7) with v_K = 0 for any angle and strut force."""
    from adaptleg.models.knee_model import fixed_knee_angular_acceleration
    from adaptleg.models.mjcf_leg import fixed_shin_knee_spec
    from adaptleg.models.parameter_file import load_leg_description

    mujoco = _mujoco()
    leg = load_leg_description()
    geometry, g = leg.sagittal.knee_actuator, leg.sagittal.gravity_m_per_s2
    model = fixed_shin_knee_spec(leg.knee_model, geometry, g, leg.sagittal.shin.length_m).compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(4)
    for phi, force in zip(rng.uniform(-1.5, 0.5, 30), rng.uniform(-800, 800, 30), strict=True):
        data.qpos[:], data.ctrl[:] = phi, force
        mujoco.mj_forward(model, data)
        expected = fixed_knee_angular_acceleration(phi, phi, force, leg.knee_model, geometry, g)
        assert data.qacc[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)


LEGS = Path(__file__).resolve().parents[2] / "src" / "adaptleg" / "data" / "legs"


@pytest.mark.parametrize("name", ["thor_sagittal", "thor_6dof"])
def test_a_urdf_legs_struts_have_the_sidecars_moment_arms_and_its_mass_matrix(name):
    """MuJoCo reading the URDF itself against Pinocchio's model of it (two codes, one file):
    the mass matrix and bias forces, and each strut's length and ∂L/∂q (the sidecar's, through
    Pinocchio's frame Jacobians) to 1e-9 over random joint angles."""
    pytest.importorskip("pinocchio")
    from adaptleg.models.mjcf_leg import actuator_moments, urdf_spec
    from adaptleg.models.strut_actuators import StrutKinematics, load_struts
    from adaptleg.models.urdf_leg import UrdfLeg

    mujoco = _mujoco()
    struts = load_struts(LEGS / f"{name}_actuators.toml")
    leg = UrdfLeg.from_urdf(LEGS / f"{name}.urdf")
    kinematics = StrutKinematics(leg, struts)
    model = urdf_spec(LEGS / f"{name}.urdf", struts).compile()
    assert [model.joint(i).name for i in range(model.njnt)] == list(leg.joint_names)
    rng = np.random.default_rng(5)
    for q, data in _pinocchios_dynamics_checked(mujoco, model, leg, rng, 20, 1e-10, 0.6):
        lengths, arms = kinematics.lengths_and_moment_arms(q)
        np.testing.assert_allclose(data.ten_length, lengths, rtol=0, atol=1e-12)
        np.testing.assert_allclose(actuator_moments(model, data), arms, rtol=0, atol=1e-9)


def test_the_2_dof_urdf_leg_on_mujoco_follows_the_hand_derived_model():
    """THOR's sagittal URDF, read by MuJoCo, swinging under gravity alone for 2 s, against
    (3.9) integrated by DOP853 (the hand-derived model of the TOML leg): within 1e-6 rad."""
    from adaptleg.models.mjcf_leg import urdf_spec

    mujoco = _mujoco()
    model = urdf_spec(LEGS / "thor_sagittal.urdf").compile()
    data = mujoco.MjData(model)
    leg = SagittalLeg.thor()
    q0 = np.array([np.pi - 0.4, 0.6])  # hanging from the ankle: it swings (why: above)
    data.qpos[:] = q0
    steps = round(2.0 / model.opt.timestep)
    trajectory = np.empty((steps, 2))
    for k in range(steps):
        mujoco.mj_step(model, data)
        trajectory[k] = data.qpos
    reference = _hand_model_swing(leg, q0, model.opt.timestep * np.arange(1, steps + 1))
    assert np.max(np.abs(trajectory - reference)) < 1e-6
    assert np.ptp(trajectory[:, 1]) > 0.5


def test_a_urdf_legs_root_stands_on_a_level_sole_under_its_ankle():
    """thor_6dof.urdf's root link (its foot, whose frame the URDF turns y-up into z-up): the
    sole is level in the world, centred ahead of the ankle by half its length less the heel,
    its underside on the ground plane, the root on a free joint that starts where the URDF
    puts it (and the leg's joints after it); a foot's mass has it, the leg's are the URDF's."""
    from adaptleg.models.mjcf_leg import Foot, urdf_spec

    mujoco = _mujoco()
    foot = Foot(0.24, 0.12, 0.08, 0.08, 0.02, 1.0, 1.0)
    fixed = urdf_spec(LEGS / "thor_6dof.urdf").compile()
    model = urdf_spec(LEGS / "thor_6dof.urdf", foot=foot).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sole, ground = model.geom("sole").id, model.geom("ground").id
    np.testing.assert_allclose(data.geom_xmat[sole].reshape(3, 3), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(data.geom_xpos[sole], [0.04, 0.0, -0.07], atol=1e-12)
    assert data.geom_xpos[ground][2] == pytest.approx(-0.08, abs=1e-12)
    np.testing.assert_allclose(model.geom_size[sole], [0.12, 0.06, 0.01])
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE and model.nq == fixed.nq + 7
    np.testing.assert_allclose(model.qpos0[3:7], [np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0])
    assert model.body("foot").mass[0] == pytest.approx(1.0)
    np.testing.assert_allclose(model.body_mass[2:], fixed.body_mass[1:], rtol=1e-12)


def test_talos_left_leg_read_by_mujoco_is_pinocchios():
    """Talos's URDF (example-robot-data), the left leg's six joints free and the rest welded:
    MuJoCo's mass matrix and bias forces against Pinocchio's reduced model."""
    pytest.importorskip("pinocchio")
    from test_urdf_legs import TALOS_LEFT_LEG, talos_left_leg

    from adaptleg.models.mjcf_leg import urdf_spec
    from adaptleg.models.urdf_leg import example_robot_data_urdf

    mujoco = _mujoco()
    leg = talos_left_leg()
    model = urdf_spec(example_robot_data_urdf("talos_data/robots/talos_reduced.urdf"),
                      joints=TALOS_LEFT_LEG).compile()  # fmt: skip
    assert [model.joint(i).name for i in range(model.njnt)] == list(leg.joint_names)
    rng = np.random.default_rng(6)
    for _ in _pinocchios_dynamics_checked(mujoco, model, leg, rng, 10, 1e-9, 0.5):
        pass


def test_adaptleg_model_writes_a_urdf_legs_mjcf_with_its_struts(tmp_path, capsys):
    pytest.importorskip("pinocchio")
    from adaptleg.cli import main

    mujoco = _mujoco()
    path = tmp_path / "thor_6dof.xml"
    assert main(["model", "--urdf", str(LEGS / "thor_6dof.urdf"), "--actuators",
                 str(LEGS / "thor_6dof_actuators.toml"), "--mjcf", str(path)]) == 0  # fmt: skip
    assert f"MuJoCo model (MJCF): {path}" in capsys.readouterr().out
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.ntendon == model.nu > 0 and model.nq == 6


def _hybrid_model(leg):
    """The hybrid leg's model with springs at rest at a 0.3 m rod."""
    return _hybrid_model_spec(leg).compile()


def test_the_hybrid_legs_struts_are_3_8_and_appendix_b_with_their_nuts():
    """Each of the three tendons is L(q) + D − s: the knee's (3.8) and the ankle's (B.1)–(B.4)
    at any pitch, roll and knee angle and nut position; its moment on the joints is the knee's
    f_m and the ankle's (B.8) pitch and roll arms, and −1 on its own nut."""
    from adaptleg.models.ankle_3d import ankle_actuator_terms
    from adaptleg.models.mjcf_leg import NUT_STOP_M

    mujoco = _mujoco()
    leg = SagittalLeg.thor()
    p, offsets = leg.parameters, leg.description.ankle_lateral
    model = _hybrid_model(leg)
    data = mujoco.MjData(model)
    assert [model.joint(i).name for i in range(model.njnt)] == [
        "ankle_pitch", "ankle_roll", "knee_pitch", "knee_nut", "ankle_1_nut", "ankle_2_nut"]
    rng = np.random.default_rng(3)
    for _ in range(40):
        q = rng.uniform([-0.6, -0.3, -1.6, -0.02, -0.02, -0.02], [0.6, 0.3, 0.1, 0.02, 0.02, 0.02])
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        moments = np.zeros((model.ntendon, model.nv))
        mujoco.mju_sparse2dense(moments, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr,
                                model.ten_J_colind)  # fmt: skip
        knee_length, knee_arm = length_and_moment_arm(q[2], p.knee_actuator)
        expected_lengths = [knee_length]
        expected = np.zeros((3, 6))
        expected[0, 2] = knee_arm
        for i in range(2):
            length, pitch, roll = ankle_actuator_terms(i, q[0], q[1], p.ankle_actuator, offsets)
            expected_lengths.append(length)
            expected[1 + i, :2] = pitch, roll
        expected[:, 3:] = -np.eye(3)
        np.testing.assert_allclose(data.ten_length - NUT_STOP_M + q[3:], expected_lengths,
                                   rtol=0, atol=1e-12)  # fmt: skip
        np.testing.assert_allclose(moments, expected, rtol=0, atol=1e-12)


def test_the_hybrid_leg_at_rest_on_its_springs_carries_the_equilibriums_forces():
    """Nuts placed where the springs carry the forces that hold the leg at q(0) against gravity
    (as the hybrid plant's start does), screws pushing each nut with its spring's force: MuJoCo
    finds no acceleration of the joints or the nuts."""
    from adaptleg.models.actuator_geometry import actuator_length, moment_arm
    from adaptleg.models.ankle_3d import ankle_actuator_lengths
    from adaptleg.models.mjcf_leg import NutOnSpring, hybrid_spec
    from adaptleg.models.sagittal_dynamics import gravity_vector

    mujoco = _mujoco()
    leg = SagittalLeg.thor(payload_kg=9.07)
    p, offsets = leg.parameters, leg.description.ankle_lateral
    q0 = np.array([0.05, -0.4])
    g = gravity_vector(q0, p)
    forces = (g[1] / moment_arm(q0[1], p.knee_actuator),
              *(g[0] / (2.0 * moment_arm(q0[0], p.ankle_actuator)),) * 2)
    rests = (actuator_length(q0[1], p.knee_actuator),
             *ankle_actuator_lengths(q0[0], 0.0, p.ankle_actuator, offsets))
    k = 1e6
    struts = tuple(NutOnSpring(float(r), k, 1e4, 33.0, 3e3) for r in rests)
    model = hybrid_spec(p, offsets, 9.07, 0.5, struts).compile()  # type: ignore[arg-type]
    data = mujoco.MjData(model)
    data.qpos[:] = [q0[0], 0.0, q0[1], *(f / k for f in forces)]
    data.ctrl[2:] = forces
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.qacc, 0.0, atol=1e-9)
    assert abs(forces[0]) > 10.0  # the springs do carry the leg


def test_a_model_for_stepping_moves_as_the_drawn_one_to_the_bit():
    """``for_stepping`` drops what only drawing needs and MuJoCo's spring and damper stages
    where there is nothing for them: 1,000 steps of the sagittal leg equal the drawn model's
    bit for bit; a model with damping (the hybrid leg's nuts) keeps those stages."""
    from adaptleg.models.mjcf_leg import for_stepping, sagittal_spec

    mujoco = _mujoco()
    leg = SagittalLeg.thor(payload_kg=9.07)
    drawn = sagittal_spec(leg.parameters, payload_kg=9.07).compile()
    stepped = for_stepping(sagittal_spec(leg.parameters, payload_kg=9.07)).compile()
    assert stepped.ngeom == 0 and drawn.ngeom > 0
    off = int(mujoco.mjtDisableBit.mjDSBL_SPRING | mujoco.mjtDisableBit.mjDSBL_DAMPER)
    assert stepped.opt.disableflags & off == off
    states = []
    for model in (drawn, stepped):
        data = mujoco.MjData(model)
        data.qpos[:], data.ctrl[:] = [0.05, -0.3], [40.0, -300.0, 5.0, 0.0]
        mujoco.mj_step(model, data, nstep=1000)
        states.append(np.concatenate([data.qpos, data.qvel]))
    assert np.array_equal(states[0], states[1]) and np.ptp(states[0]) > 0.01
    hybrid = _hybrid_model_spec(SagittalLeg.thor())
    assert for_stepping(hybrid).compile().opt.disableflags & off == 0


def _hybrid_model_spec(leg):
    from adaptleg.models.mjcf_leg import NutOnSpring, hybrid_spec

    strut = NutOnSpring(0.3, 1e6, 1e4, 33.0, 3e3)
    return hybrid_spec(leg.parameters, leg.description.ankle_lateral, 0.0, 0.5,
                       (strut, strut, strut))  # fmt: skip
