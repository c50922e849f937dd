"""The chapter-3 scenarios on adaptleg's plant and on MuJoCo's (``physics = "mujoco"``): the same
controllers in the same compiled loop, two physics (docs/physics.md's table of them is checked with
every printed figure, in test_printed_figures)."""

import importlib.util
import os

import numpy as np
import pytest

import adaptleg

JOINT_SIGNALS = ("q_ankle_rad", "q_knee_rad", "dq_ankle_rad_per_s", "dq_knee_rad_per_s")


@pytest.fixture(autouse=True)
def _needs_mujoco():
    if not os.environ.get("CI") and importlib.util.find_spec("mujoco") is None:
        pytest.skip("needs adaptleg[mujoco]")


def _both(scenario: str, duration_s: float) -> tuple[dict, dict, np.ndarray]:
    runs = {plant: adaptleg.run(scenario, duration_s=duration_s, physics=plant)
            for plant in ("adaptleg", "mujoco")}  # fmt: skip
    return runs["adaptleg"].signals, runs["mujoco"].signals, runs["adaptleg"].time_s


@pytest.mark.parametrize("scenario, signals", [
    ("sagittal-tracking", JOINT_SIGNALS),
    ("knee-sim", ("q_knee_rad", "dq_knee_rad_per_s")),
])  # fmt: skip
def test_the_same_run_on_mujoco_follows_adaptlegs_plant(scenario, signals):
    """3 s of tracking: every joint signal within 1e-9 of the other plant's, and the law's
    force too: the two physics agree to their RK4s' rounding."""
    ours, theirs, _ = _both(scenario, 3.0)
    for name in signals:
        np.testing.assert_allclose(theirs[name], ours[name], rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(theirs["force_knee_n"], ours["force_knee_n"], rtol=1e-9,
                               atol=1e-6)  # fmt: skip
    assert np.ptp(ours["q_knee_rad"]) > 0.05  # it moved


@pytest.mark.parametrize("scenario", ["urdf-tracking", "urdf-sagittal-tracking"])
def test_a_urdf_leg_on_mujoco_follows_adaptlegs_plant_with_its_payload_rotors_and_friction(
        scenario):
    """MuJoCo reading the URDF (the true π: a printing variation and a payload; each joint's
    rotor inertia as armature, its viscous friction as damping) against adaptleg's generated
    dynamics of it: 2 s within 1e-9 rad at every joint."""
    pytest.importorskip("pinocchio")
    n = 6 if scenario == "urdf-tracking" else 2
    plant = {"plant.rotor_inertia_kg_m2": [0.01 * (k + 1) for k in range(n)],
             "plant.viscous_n_m_s_per_rad": [0.1 * (k + 2) for k in range(n)],
             "payload_kg": 5.0, "plant.variation_percent": 10.0}  # fmt: skip
    runs = {physics: adaptleg.run(scenario, duration_s=2.0, physics=physics, **plant)
            for physics in ("adaptleg", "mujoco")}  # fmt: skip
    ours, theirs = runs["adaptleg"].signals, runs["mujoco"].signals
    angles = [name for name in ours if name.startswith("q_") and name.endswith("_rad")]
    assert len(angles) == n
    for name in angles:
        np.testing.assert_allclose(theirs[name], ours[name], rtol=0, atol=1e-9, err_msg=name)


def _sagittal_urdf_setups(**plant):
    from adaptleg.scenarios import get_scenario
    from adaptleg.scenarios.urdf_simulations import UrdfSetup

    definition = get_scenario("urdf-sagittal-tracking")
    return {physics: UrdfSetup(definition.check({"physics": physics, **plant}),
                               "thor_sagittal.urdf") for physics in ("adaptleg", "mujoco")}


def test_coulomb_friction_on_mujoco_is_adaptlegs_while_its_sign_holds_through_a_step():
    """τ_c·sign q̇: MuJoCo's applied at a step's start and held, adaptleg's evaluated at every
    RK4 stage. A step whose velocities keep their signs is the same step on both (to their
    RK4s' rounding); a step from rest is not (MuJoCo's holds no friction, adaptleg's stages
    meet it): the one place the two part."""
    pytest.importorskip("pinocchio")
    from adaptleg.simulation.mujoco_plant import mujoco_urdf_step
    from adaptleg.simulation.urdf_leg_plant import urdf_rk4_step

    setups = _sagittal_urdf_setups(**{"plant.coulomb_n_m": [0.5, 0.8]})
    ours, theirs = (setups[p].loop_leg.plant for p in ("adaptleg", "mujoco"))
    data = setups["mujoco"].mujoco_leg.data
    forces = np.array([150.0, -80.0])  # the struts' [N]
    for velocity, apart in (([0.8, -0.6], False), ([0.0, 0.0], True)):
        x = np.array([-0.1, -0.4, *velocity])
        data.qpos[:], data.qvel[:] = x[:2], x[2:]
        ours_x, theirs_x = x.copy(), x.copy()
        urdf_rk4_step(ours, ours_x, forces, 1e-4)
        mujoco_urdf_step(theirs, theirs_x, forces, 1e-4)
        difference = np.max(np.abs(theirs_x - ours_x))
        assert (difference > 1e-9) if apart else (difference < 1e-11), (velocity, difference)


def test_with_coulomb_friction_the_urdf_legs_on_both_plants_stay_within_1e_4_rad():
    """0.5 N·m of Coulomb friction at each joint over 4 s of tracking: apart by the steps
    where a velocity changes sign, by less than 1e-4 rad (0.006°)."""
    pytest.importorskip("pinocchio")
    plant = {"plant.coulomb_n_m": [0.5, 0.5], "plant.viscous_n_m_s_per_rad": [0.1, 0.1]}
    runs = {physics: adaptleg.run("urdf-sagittal-tracking", duration_s=4.0, physics=physics,
                                  **plant) for physics in ("adaptleg", "mujoco")}  # fmt: skip
    for joint in ("ankle_pitch", "knee_pitch"):
        name = f"q_{joint}_rad"
        apart = np.abs(runs["mujoco"].signals[name] - runs["adaptleg"].signals[name])
        assert 1e-9 < apart.max() < 1e-4, joint


def test_a_push_is_where_the_plants_part_and_only_by_how_they_hold_it():
    """The regulation's push at 2 s: identical before it; from the step it starts in, apart by
    the way each plant holds a force (MuJoCo's controls through the step, adaptleg's RK4 at
    each stage: half a step of 100 N at each end), by at most 1e-4 rad (0.006°, of a 27°
    deflection) through the push and the recovery."""
    ours, theirs, time_s = _both("sagittal-regulation-push", 3.0)
    start = np.searchsorted(time_s, 2.0) - 1  # the sample before the push's step
    for name in JOINT_SIGNALS[:2]:
        assert np.max(np.abs(theirs[name][:start] - ours[name][:start])) < 1e-12, name
        assert 1e-9 < np.max(np.abs(theirs[name] - ours[name])) < 1e-4, name
    assert np.ptp(ours["q_knee_rad"]) > 0.1  # it was pushed


def test_plant_mujoco_is_refused_on_the_composed_engine_and_a_bad_plant_named():
    from adaptleg.errors import ConfigurationError

    with pytest.raises(ConfigurationError, match="engine = compiled"):
        adaptleg.run("sagittal-tracking", duration_s=0.1, physics="mujoco", engine="composed")
    with pytest.raises(ConfigurationError, match="allowed: adaptleg, mujoco"):
        adaptleg.run("sagittal-tracking", duration_s=0.1, physics="bullet")


def test_adaptleg_run_physics_mujoco_writes_a_run_directory(tmp_path, capsys):
    from adaptleg.cli import main

    out = tmp_path / "knee"
    assert main(["run", "knee-sim", "--physics", "mujoco", "--set", "duration_s=0.5",
                 "--no-plots", "--out", str(out)]) == 0  # fmt: skip
    assert 'physics = "mujoco"' in (out / "config.toml").read_text()
    capsys.readouterr()  # what the run printed (and a compile notice, if it compiled)
    assert main(["run", "stand-mrac", "--physics", "mujoco", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "adaptleg's plant only" in err[0]
    assert not (tmp_path / "s").exists()


def _squats(duration_s: float, **overrides) -> tuple[dict, dict, np.ndarray]:
    runs = {plant: adaptleg.run("squat", duration_s=duration_s, physics=plant, **overrides)
            for plant in ("adaptleg", "mujoco")}  # fmt: skip
    return runs["adaptleg"].signals, runs["mujoco"].signals, runs["adaptleg"].time_s


def test_the_squat_on_mujoco_is_the_hybrid_plant_without_the_screws_coulomb_friction(tmp_path):
    """Fig. 5.9's loops on both plants with the nuts' Coulomb friction at zero: the leg, its
    springs, nuts and the 3-D ankle agree to their RK4s' rounding over 2 s of the squat — the
    roll stays at zero on both (the two ankle actuators pull alike)."""
    from importlib.resources import files

    shipped = files("adaptleg.data").joinpath("thor_actuator.toml").read_text("utf-8")
    assert "\ncoulomb_n = 20.0" in shipped
    frictionless = tmp_path / "actuator.toml"
    frictionless.write_text(shipped.replace("\ncoulomb_n = 20.0", "\ncoulomb_n = 0.0"), "utf-8")
    ours, theirs, _ = _squats(2.0, actuator_file=str(frictionless))
    for name in JOINT_SIGNALS:
        np.testing.assert_allclose(theirs[name], ours[name], rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_allclose(theirs["force_knee_n"], ours["force_knee_n"], rtol=0, atol=1e-6)
    assert np.all(ours["q_roll_rad"] == 0.0) and np.all(theirs["q_roll_rad"] == 0.0)
    assert np.ptp(ours["q_knee_rad"]) > 0.05  # it squatted


def test_with_the_screws_friction_the_squats_part_below_an_encoder_count():
    """The shipped actuator's 20 N of nut friction: MuJoCo's linearized at each step's start,
    adaptleg's evaluated at every RK4 stage. Until the knee's encoder first reads a different
    count the leg agrees to 1e-5 rad; after, a count read apart moves the controllers apart, but
    the angles stay within one count (2π/4096 rad) over 3 s."""
    ours, theirs, _ = _squats(3.0)
    differs = np.flatnonzero(ours["qm_knee_rad"] != theirs["qm_knee_rad"])
    first = differs[0] if differs.size else len(ours["qm_knee_rad"])
    count = 2.0 * np.pi / 4096
    for name in JOINT_SIGNALS[:2]:
        apart = np.abs(theirs[name] - ours[name])
        assert apart[:first].max() < 1e-5, name
        assert apart.max() < count, name
    assert np.abs(theirs["q_knee_rad"] - ours["q_knee_rad"]).max() > 1e-9  # they do part


def test_lab_effects_mujoco_has_no_model_of_are_refused_in_one_line():
    from adaptleg.errors import ConfigurationError

    with pytest.raises(ConfigurationError, match="knee_backlash has no MuJoCo model"):
        adaptleg.run("squat", duration_s=0.1, physics="mujoco", realism="lab")
    with pytest.raises(ConfigurationError, match="screw_friction has no MuJoCo model here "
                                                 r"\(its loss grows with the screw's load\)"):
        adaptleg.run("squat", duration_s=0.1, physics="mujoco", realism="lab",
                     **{"lab.effects": ["screw_friction"]})
    adaptleg.run("squat", duration_s=0.1, physics="mujoco", realism="lab",
                 **{"lab.effects": ["mount_damping", "pwm_resolution"]})  # what it has, it runs


def test_a_foot_standing_on_the_ground_stays_where_the_fixed_foot_is():
    """The 70 lb squat on MuJoCo with the foot on the ground (contact) instead of bolted down:
    the foot neither slides nor tips (it sinks by the contact's compliance, a millimetre), and
    the joints follow the fixed foot's run within 5e-3 rad (0.3°): the difference is the
    contact's give."""
    from adaptleg.scenarios import get_scenario
    from adaptleg.scenarios.foot import foot_from_config
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
    from adaptleg.simulation.hybrid_loop import simulate_hybrid
    from adaptleg.simulation.mujoco_plant import hybrid_mujoco_leg

    runs, feet = {}, {}
    for mode in ("fixed", "ground"):
        config = get_scenario("squat").check(["duration_s=3", "physics=mujoco", "payload_lb=70",
                                              f"foot.mode={mode}"])  # fmt: skip
        setup = hybrid_setup_from_config(config)
        leg = hybrid_mujoco_leg(setup.plant, setup.x0, setup.timing.plant_dt_s,
                                foot=foot_from_config(config, "mujoco"))  # fmt: skip
        runs[mode] = simulate_hybrid(setup.loop._replace(physics=leg.plant), setup.timing, 1)
        feet[mode] = leg.data.qpos[:7].copy()
    x, _, z, w, _, qy, _ = feet["ground"]
    assert abs(x) < 1e-3 and -3e-3 < z < 0.0  # it sank a little, slid less than a millimetre
    assert 2.0 * abs(np.arcsin(qy)) < np.radians(0.5) and w > 0.999  # it did not tip
    ours, theirs = runs["fixed"].signals, runs["ground"].signals
    for name in JOINT_SIGNALS[:2]:
        assert np.max(np.abs(theirs[name] - ours[name])) < 5e-3, name
    assert np.ptp(ours["q_knee_rad"]) > 0.3  # it squatted


def _urdf_squat_standing(foot_mode: str, duration_s: float):
    """urdf-squat on MuJoCo with its foot bolted down or standing: (run, MuJoCo leg)."""
    from adaptleg.scenarios import get_scenario
    from adaptleg.scenarios.rates import timing_from_config
    from adaptleg.scenarios.urdf_simulations import UrdfSetup
    from adaptleg.simulation.trajectory import trajectory_from_config
    from adaptleg.simulation.urdf_loop import UrdfLoopSetup, simulate_urdf

    config = get_scenario("urdf-squat").check([f"duration_s={duration_s}", "physics=mujoco",
                                               f"foot.mode={foot_mode}"])  # fmt: skip
    setup = UrdfSetup(config, "thor_6dof.urdf")
    loop = UrdfLoopSetup(setup.loop_leg, setup.gains, setup.state,
                         np.radians(config["initial.q_deg"]), trajectory_from_config(config))
    return simulate_urdf(loop, timing_from_config(config)), setup.mujoco_leg


def test_the_6_joint_leg_standing_on_the_ground_squats_as_on_its_fixed_foot():
    """The 6-joint leg's squat (20 lb on the pelvis, the hip kept above the ankle) to the
    squat's deepest point at 5 s, on its root link (the foot) standing on the ground: the foot
    stays (it sinks by the contact's give, under a millimetre, slides and tilts by less than
    0.2 mm and 0.2°) and every joint follows the bolted foot's run within 1e-3 rad."""
    pytest.importorskip("pinocchio")
    fixed, _ = _urdf_squat_standing("fixed", 6.0)
    standing, leg = _urdf_squat_standing("ground", 6.0)
    start, end = leg.model.qpos0[:7], leg.data.qpos[:7]
    assert np.hypot(*(end[:2] - start[:2])) < 2e-4 and 0.0 < start[2] - end[2] < 1e-3
    assert 2.0 * np.degrees(np.arccos(min(1.0, abs(end[3:] @ start[3:])))) < 0.2
    angles = [name for name in fixed.signals if name.startswith("q_") and name.endswith("_rad")]
    assert len(angles) == 6
    for name in angles:
        assert np.max(np.abs(standing.signals[name] - fixed.signals[name])) < 1e-3, name
    assert np.ptp(fixed.signals["q_knee_pitch_rad"]) > 0.8  # it squatted 50°


def test_a_leg_whose_centre_of_mass_leaves_its_sole_falls_and_its_foot_metrics_say_so():
    """urdf-tracking's sinusoids (20° at the ankle, 15° of hip yaw) carry the centre of mass
    past the sole's edge: bolted down the leg tracks within a degree, standing it tips over,
    and the run's foot metrics show the foot turned over and gone from where it stood."""
    pytest.importorskip("pinocchio")
    runs = {mode: adaptleg.run("urdf-tracking", duration_s=5.0, physics="mujoco",
                               **{"foot.mode": mode}) for mode in ("fixed", "ground")}  # fmt: skip
    assert runs["fixed"].metrics["tracking.max_abs_position_error"].value < 1.0
    assert "foot.tilt_at_end" not in runs["fixed"].metrics
    fallen = runs["ground"].metrics
    assert fallen["foot.tilt_at_end"].value > 45.0
    assert fallen["foot.slide_at_end"].value > 100.0
    assert fallen["tracking.max_abs_position_error"].value > 10.0


@pytest.mark.parametrize("scenario, overrides, says", [
    ("urdf-squat", {"foot.mode": "ground"}, 'needs physics = "mujoco"'),
    ("urdf-squat", {"foot.mode": "ground", "physics": "mujoco", "foot.mass_kg": -1.0},
     "foot.mass_kg = -1.0"),
    ("squat", {"foot.mode": "ground"}, 'needs physics = "mujoco"'),
    ("squat", {"foot.mode": "sand", "physics": "mujoco"}, "allowed: fixed, ground"),
    ("squat", {"foot.mode": "ground", "physics": "mujoco", "foot.length_m": 0.0},
     "foot.length_m = 0.0"),
    ("squat", {"foot.mode": "ground", "physics": "mujoco", "foot.friction": float("nan")},
     "foot.friction: got nan"),
])  # fmt: skip
def test_a_foot_that_cannot_stand_is_refused_in_one_line(scenario, overrides, says):
    from adaptleg.errors import ConfigurationError

    if scenario.startswith("urdf"):
        pytest.importorskip("pinocchio")
    with pytest.raises(ConfigurationError, match=says):
        adaptleg.run(scenario, duration_s=0.1, **overrides)
