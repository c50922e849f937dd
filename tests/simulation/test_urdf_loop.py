"""The URDF leg as a plant and its closed loop: the unforced leg keeps Pinocchio's energy, the
forced one follows Pinocchio's ABA integrated by scipy (rotor inertia and viscous friction
included), and the fused loop equals the loop composed from components to the bit."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("casadi")

from scipy.integrate import solve_ivp  # noqa: E402

from adaptleg.compiled import kernel  # noqa: E402
from adaptleg.config import resolve_config  # noqa: E402
from adaptleg.control.joint_laws import URDF_LAWS, JointLaw, required_columns  # noqa: E402
from adaptleg.control.strut_allocation import make_actuation_map  # noqa: E402
from adaptleg.errors import InvalidInputError  # noqa: E402
from adaptleg.scenarios import get_scenario  # noqa: E402
from adaptleg.scenarios.rates import timing_from_config  # noqa: E402
from adaptleg.scenarios.urdf_simulations import UrdfSetup  # noqa: E402
from adaptleg.simulation.composed_loops import simulate_urdf_composed  # noqa: E402
from adaptleg.simulation.plant import Plant  # noqa: E402
from adaptleg.simulation.trajectory import trajectory_from_config  # noqa: E402
from adaptleg.simulation.urdf_leg_plant import make_urdf_leg_plant  # noqa: E402
from adaptleg.simulation.urdf_loop import UrdfLoopSetup, simulate_urdf  # noqa: E402
from urdf_helpers import generated_leg, urdf_leg  # noqa: E402

DT = 1e-4


def _torque_driven_plant(name, *friction):
    """The leg with a rotary motor at every joint (no struts): the actuation is τ."""
    leg, generated = urdf_leg(name), generated_leg(name)
    actuation = make_actuation_map(generated, (), leg.joint_names)
    return make_urdf_leg_plant(generated, actuation, leg.inertial_parameters(), *friction)


def _energy(leg, x):
    pin, n = leg.pin, leg.n
    kinetic = pin.computeKineticEnergy(leg.model, leg.data, x[:n], x[n:])
    return kinetic + pin.computePotentialEnergy(leg.model, leg.data, x[:n])


@pytest.mark.parametrize("name", ["thor_sagittal", "thor_6dof"])
def test_the_unforced_leg_keeps_its_energy(name):
    leg = urdf_leg(name)
    dynamics = _torque_driven_plant(name)
    x0 = np.concatenate([np.linspace(0.3, -0.2, leg.n), np.linspace(-0.5, 0.5, leg.n)])
    plant = Plant(dynamics, x0, DT, leg.n)
    start = _energy(leg, x0)
    plant.advance(10_000)  # 1 s of falling, swinging leg
    assert abs(_energy(leg, plant.state) - start) < 1e-7 * max(1.0, abs(start))
    assert np.max(np.abs(plant.state - x0)) > 0.1  # it moved


def test_the_forced_leg_follows_pinocchios_aba_with_rotor_inertia_and_friction():
    name = "thor_6dof"
    leg = urdf_leg(name)
    n = leg.n
    rotor, viscous = np.linspace(0.01, 0.06, n), np.linspace(0.5, 2.0, n)
    tau = np.linspace(-3.0, 4.0, n)
    dynamics = _torque_driven_plant(name, rotor, viscous)
    x0 = np.concatenate([np.linspace(-0.2, 0.2, n), np.zeros(n)])
    plant = Plant(dynamics, x0, DT, n)
    plant.actuation = tau
    plant.advance(5_000)
    model = leg.model.copy()
    model.armature = rotor
    data = model.createData()

    def rhs(_t, x):
        q, v = x[:n], x[n:]
        return np.concatenate([v, leg.pin.aba(model, data, q, v, tau - viscous * v)])

    reference = solve_ivp(rhs, (0.0, 0.5), x0, rtol=1e-11, atol=1e-12).y[:, -1]
    assert np.allclose(plant.state, reference, rtol=0, atol=1e-8)


def test_a_plant_state_of_the_wrong_size_is_refused():
    name = "thor_sagittal"
    dynamics = _torque_driven_plant(name)
    with pytest.raises(InvalidInputError, match="x0: expected 4 finite values"):
        Plant(dynamics, np.zeros(6), DT, 2)


@pytest.mark.parametrize("scenario", ["urdf-tracking", "urdf-squat"])
def test_the_fused_loop_is_the_composed_loop_to_the_bit(scenario):
    config = resolve_config(get_scenario(scenario).defaults,
                            ["duration_s=0.05", "plant.variation_percent=30",
                             "plant.viscous_n_m_s_per_rad=[0.1,0.2,0.3,0.1,0.1,0.1]",
                             "law.friction_columns=coulomb"])  # fmt: skip
    setup = UrdfSetup(config, "thor_6dof.urdf")
    arguments = (UrdfLoopSetup(setup.loop_leg, setup.gains, setup.state,
                               np.radians(config["initial.q_deg"]), trajectory_from_config(config)),
                 timing_from_config(config))  # fmt: skip
    fused = simulate_urdf(*arguments)
    composed = simulate_urdf_composed(*arguments)
    assert fused.signals.keys() == composed.signals.keys()
    assert np.array_equal(fused.time_s, composed.time_s)
    for name, values in fused.signals.items():
        assert np.array_equal(values, composed.signals[name]), name
    assert np.ptp(fused.signal("theta_1")) > 0  # it adapted
    assert np.ptp(fused.signal("force_ankle_1_n")) > 0 and np.ptp(fused.signal("length_knee_m")) > 0


class UrdfPDGains(NamedTuple):
    kp: np.ndarray  # [N·m/rad] per joint
    kd: np.ndarray  # [N·m·s/rad]


class UrdfPDState(NamedTuple):
    torques: np.ndarray
    desired: np.ndarray  # (n, 2): q_d, q̇_d of the last sample, the logged reference
    fault_count: int


@kernel
def urdf_pd_step(gains, state, q, dq, qd, dqd, ddqd, dt, spare):
    for j in range(q.size):
        spare.torques[j] = gains.kp[j] * (qd[j] - q[j]) + gains.kd[j] * (dqd[j] - dq[j])
        spare.desired[j, 0], spare.desired[j, 1] = qd[j], dqd[j]
    new = UrdfPDState(spare.torques, spare.desired, 0)
    return new.torques, new


@kernel
def urdf_pd_logged_into(gains, used, state, out):
    n = state.torques.size
    for j in range(n):
        out[j], out[n + j], out[2 * n + j] = state.desired[j, 0], state.desired[j, 1], \
            state.torques[j]


def test_an_n_joint_law_of_ones_own_runs_fused_and_composed_to_the_bit():
    """A joint PD law written here, registered for the URDF loops (``URDF_LAWS``)."""
    URDF_LAWS.register(UrdfPDGains, JointLaw(urdf_pd_step, urdf_pd_logged_into,
                                             lambda joints, state: required_columns(joints)))
    try:
        config = resolve_config(get_scenario("urdf-tracking").defaults, ["duration_s=0.05"])
        setup = UrdfSetup(config, "thor_6dof.urdf")
        n = len(setup.joints)
        q0 = np.radians(config["initial.q_deg"])
        gains = UrdfPDGains(np.full(n, 200.0), np.full(n, 20.0))
        state = UrdfPDState(np.zeros(n), np.column_stack([q0, np.zeros(n)]), 0)
        arguments = (UrdfLoopSetup(setup.loop_leg, gains, state, q0,
                                   trajectory_from_config(config)), timing_from_config(config))
        fused, composed = simulate_urdf(*arguments), simulate_urdf_composed(*arguments)
    finally:
        URDF_LAWS.unregister(UrdfPDGains)
    assert fused.signals.keys() == composed.signals.keys() and fused.layout.theta == ()
    for name, values in fused.signals.items():
        assert np.array_equal(values, composed.signals[name]), name
    joint = setup.joints[1]
    expected = 200.0 * (fused.signal(f"qd_{joint}_rad") - fused.signal(f"q_{joint}_rad")) + 20.0 * (
        fused.signal(f"dqr_{joint}_rad_per_s") - fused.signal(f"dq_{joint}_rad_per_s"))
    np.testing.assert_allclose(fused.signal(f"torque_{joint}_n_m"), expected, atol=1e-9)
    assert np.ptp(fused.signal(f"torque_{joint}_n_m")) > 0
