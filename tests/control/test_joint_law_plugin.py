"""A joint-space law of one's own is one module, one registration and a preset: here a joint PD
law written in this file, τ = K_p·(q_d − q) + K_d·(q̇_d − q̇), u = τ / f_m(q) (3.13). It runs in
the fused and the composed sagittal loops with equal signals, and in ``adaptleg compare``."""

import math
from typing import NamedTuple

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.compiled import kernel
from adaptleg.control.joint_laws import (
    SAGITTAL_JOINTS,
    SAGITTAL_LAWS,
    ControllerSetup,
    JointLaw,
    law_columns,
    required_columns,
)
from adaptleg.control.sagittal_variants import SAGITTAL_CONTROLLERS
from adaptleg.models.actuator_geometry import moment_arm_of
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.scenarios import get_scenario

KP_N_M_PER_RAD = (400.0, 300.0)
KD_N_M_S_PER_RAD = (40.0, 30.0)


class JointPDGains(NamedTuple):
    kp: np.ndarray  # [N·m/rad], (ankle, knee)
    kd: np.ndarray  # [N·m·s/rad]
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry


class JointPDState(NamedTuple):
    torques: np.ndarray  # τ of the last sample [N·m]
    forces: np.ndarray  # u [N]
    desired: np.ndarray  # (2, 2): q_d, q̇_d of the last sample, the logged reference
    fault_count: int


@kernel
def joint_pd_step(gains, state, q, dq, qd, dqd, ddqd, dt, spare):
    for j in range(2):
        spare.torques[j] = gains.kp[j] * (qd[j] - q[j]) + gains.kd[j] * (dqd[j] - dq[j])
        spare.desired[j, 0], spare.desired[j, 1] = qd[j], dqd[j]
    arm_ankle = moment_arm_of(math.cos(q[0]), math.sin(q[0]), gains.ankle_actuator)
    arm_knee = moment_arm_of(math.cos(q[1]), math.sin(q[1]), gains.knee_actuator)
    spare.forces[0] = spare.torques[0] / arm_ankle
    spare.forces[1] = spare.torques[1] / arm_knee
    new = JointPDState(spare.torques, spare.forces, spare.desired, 0)
    return new.forces, new


@kernel
def joint_pd_logged_into(gains, used, state, out):
    for j in range(2):
        out[j] = state.desired[j, 0]  # a law without a reference model logs q_d as q_r
        out[2 + j] = state.desired[j, 1]
        out[4 + j] = state.torques[j]
    out[6] = state.torques[0] - used.torques[0]  # a column of its own, from both states


def joint_pd_columns(joints, state):
    return required_columns(joints) + (("torque_change_ankle_n_m", "N·m"),)


LAW = JointLaw(joint_pd_step, joint_pd_logged_into, joint_pd_columns)


def joint_pd_preset(config, nominal, plant, q0) -> ControllerSetup:
    gains = JointPDGains(np.array(KP_N_M_PER_RAD), np.array(KD_N_M_S_PER_RAD),
                         nominal.ankle_actuator, nominal.knee_actuator)  # fmt: skip
    desired = np.column_stack([q0, np.zeros(2)])
    return ControllerSetup(gains, JointPDState(np.zeros(2), np.zeros(2), desired, 0))


@pytest.fixture(scope="module", autouse=True)
def registered():
    SAGITTAL_LAWS.register(JointPDGains, LAW)
    SAGITTAL_CONTROLLERS.register("joint-pd")(joint_pd_preset)
    yield
    SAGITTAL_CONTROLLERS._entries.pop("joint-pd")
    SAGITTAL_LAWS.unregister(JointPDGains)


SHORT = {"controller": "joint-pd", "duration_s": 1.0}


def test_the_law_runs_in_both_engines_with_equal_signals():
    scenario = get_scenario("sagittal-tracking")
    fused = scenario.run({**SHORT, "engine": "compiled"})
    composed = scenario.run({**SHORT, "engine": "composed"})
    assert list(fused.signals) == list(composed.signals)
    assert "torque_change_ankle_n_m" in fused.signals and fused.layout.theta == ()
    for name, values in fused.signals.items():
        np.testing.assert_array_equal(values, composed.signals[name], err_msg=name)
    # it is the PD law that ran: its torques are K_p·e + K_d·ė of the logged signals (q̇_d is
    # logged as q̇_r), and the loop measured at the samples it logged
    signals = fused.signals
    for j, joint in enumerate(("ankle", "knee")):
        expected = (KP_N_M_PER_RAD[j] * (signals[f"qd_{joint}_rad"] - signals[f"q_{joint}_rad"])
                    + KD_N_M_S_PER_RAD[j] * (signals[f"dqr_{joint}_rad_per_s"]
                                             - signals[f"dq_{joint}_rad_per_s"]))  # fmt: skip
        np.testing.assert_allclose(signals[f"torque_{joint}_n_m"], expected, rtol=1e-12,
                                   atol=1e-9)  # fmt: skip
    assert np.max(np.abs(signals["torque_knee_n_m"])) > 1.0
    assert not fused.metrics["run.diverged"].value


def test_the_law_is_compared_with_the_thesis_law(tmp_path, capsys):
    code = main(["compare", "sagittal-tracking", "--samples", "1", "--workers", "1",
                 "--controllers", "adaptive,joint-pd", "--set", "duration_s=0.5",
                 "--out", str(tmp_path / "compare")])  # fmt: skip
    printed = capsys.readouterr().out
    assert code == 0 and "joint-pd" in printed and "adaptive" in printed


def test_a_law_that_does_not_log_the_reference_first_is_refused():
    wrong = LAW._replace(logged_columns=lambda joints, state: (("x", "-"),))
    with pytest.raises(ValueError, match="logs qr_ankle_rad, qr_knee_rad, dqr_ankle_rad_per_s"):
        law_columns(wrong, SAGITTAL_JOINTS, None)


def test_a_gains_class_belongs_to_one_law():
    with pytest.raises(ValueError, match="JointPDGains already belongs to another sagittal law"):
        SAGITTAL_LAWS.register(JointPDGains, LAW)


def test_gains_a_preset_makes_are_held_to_their_rules():
    """A preset's gains pass its class's rule table before a loop runs them: finiteness for a
    class with none, and the table once one is registered."""
    from adaptleg.control import gain_checks
    from adaptleg.errors import InvalidInputError

    def nan_preset(config, nominal, plant, q0):
        setup = joint_pd_preset(config, nominal, plant, q0)
        return setup._replace(gains=setup.gains._replace(kp=np.array([math.nan, 1.0])))

    def negative_preset(config, nominal, plant, q0):
        setup = joint_pd_preset(config, nominal, plant, q0)
        return setup._replace(gains=setup.gains._replace(kp=np.array([-5.0, 1.0])))

    SAGITTAL_CONTROLLERS.register("joint-pd-nan")(nan_preset)
    SAGITTAL_CONTROLLERS.register("joint-pd-negative")(negative_preset)
    scenario = get_scenario("sagittal-tracking")
    try:
        with pytest.raises(InvalidInputError, match=r"controller 'joint-pd-nan' gains.kp = "):
            scenario.run({**SHORT, "controller": "joint-pd-nan"})
        scenario.run({**SHORT, "controller": "joint-pd-negative", "duration_s": 0.01})
        gain_checks.rules_for(JointPDGains, {"kp": gain_checks.Rule(gain_checks.positive, 2)})
        with pytest.raises(InvalidInputError, match=r"'joint-pd-negative' gains.kp\[0\] = -5.0"):
            scenario.run({**SHORT, "controller": "joint-pd-negative"})
    finally:
        gain_checks._RULES.pop(JointPDGains, None)
        SAGITTAL_CONTROLLERS._entries.pop("joint-pd-nan")
        SAGITTAL_CONTROLLERS._entries.pop("joint-pd-negative")
