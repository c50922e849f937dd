"""A knee law of one's own is one module, one registration and a preset: here a knee PD law
written in this file, τ = K_p·(q_d − q2) + K_d·(q̇_d − q̇2), F_A = τ / f_m(q2) (3.8). It runs in
knee-sim's fused and composed loops and in the hybrid loops of Fig. 5.9 (fused and composed)
with equal signals, and in ``adaptleg compare``; the boards, which run the thesis's law, refuse
it in one line."""

import math
from typing import NamedTuple

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.compiled import kernel
from adaptleg.control.joint_laws import KNEE_LAWS, ControllerSetup, JointLaw, required_columns
from adaptleg.control.knee_variants import KNEE_CONTROLLERS
from adaptleg.errors import ConfigurationError
from adaptleg.models.actuator_geometry import moment_arm
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.scenarios import get_scenario

KP_N_M_PER_RAD = 300.0
KD_N_M_S_PER_RAD = 30.0


class KneePDGains(NamedTuple):
    kp: float  # [N·m/rad]
    kd: float  # [N·m·s/rad]
    knee_actuator: ActuatorGeometry


class KneePDState(NamedTuple):
    torque: float  # τ of the last sample [N·m]
    force: float  # F_A [N]
    desired: np.ndarray  # q_d, q̇_d of the last sample: the logged reference
    fault_count: int


@kernel
def knee_pd_step(gains, state, q1, q2, dq1, dq2, knee_velocity, qd, dqd, ddqd, dt, spare):
    torque = gains.kp * (qd - q2) + gains.kd * (dqd - dq2)
    force = torque / moment_arm(q2, gains.knee_actuator)
    spare.desired[0], spare.desired[1] = qd, dqd
    return force, KneePDState(torque, force, spare.desired, 0)


@kernel
def knee_pd_logged_into(gains, used, state, out):
    out[0], out[1] = state.desired[0], state.desired[1]  # no reference model: q_d as q_r
    out[2] = state.torque
    out[3] = state.force - used.force  # a column of its own, from both states


@kernel
def knee_pd_reference_between(gains, used, qd, dqd, ddqd, elapsed):
    return qd, dqd  # the desired values of the last sample, held


def knee_pd_columns(joints, state):
    return required_columns(joints) + (("force_change_n", "N"),)


LAW = JointLaw(knee_pd_step, knee_pd_logged_into, knee_pd_columns, knee_pd_reference_between)


def knee_pd_preset(gains, theta0, q0, model, gravity_m_per_s2) -> ControllerSetup:
    pd = KneePDGains(KP_N_M_PER_RAD, KD_N_M_S_PER_RAD, gains.knee_actuator)
    return ControllerSetup(pd, KneePDState(0.0, 0.0, np.array([q0, 0.0]), 0))


@pytest.fixture(scope="module", autouse=True)
def registered():
    KNEE_LAWS.register(KneePDGains, LAW)
    KNEE_CONTROLLERS.register("knee-pd")(knee_pd_preset)
    yield
    KNEE_CONTROLLERS._entries.pop("knee-pd")
    KNEE_LAWS.unregister(KneePDGains)


def _both_engines(scenario: str, duration_s: float):
    config = {"controller": "knee-pd", "duration_s": duration_s}
    fused = get_scenario(scenario).run({**config, "engine": "compiled"})
    composed = get_scenario(scenario).run({**config, "engine": "composed"})
    assert list(fused.signals) == list(composed.signals)
    for name, values in fused.signals.items():
        np.testing.assert_array_equal(values, composed.signals[name], err_msg=name)
    assert fused.layout.theta == () and not fused.metrics["run.diverged"].value
    return fused.signals


def test_the_law_runs_in_the_knee_sim_loops_with_equal_signals():
    signals = _both_engines("knee-sim", 1.0)
    # it is the PD law that ran: τ = K_p·e + K_d·ė of the logged signals (q̇_d logged as q̇_r)
    expected = (KP_N_M_PER_RAD * (signals["qd_knee_rad"] - signals["q_knee_rad"])
                + KD_N_M_S_PER_RAD * (signals["dqr_knee_rad_per_s"]
                                      - signals["dq_knee_rad_per_s"]))  # fmt: skip
    np.testing.assert_allclose(signals["torque_knee_n_m"], expected, rtol=1e-12, atol=1e-9)
    # its own column, from the two states of a sample: the force's change over the last one
    # (samples at 10 kHz, rows at 1 kHz: in step with the change between rows)
    change, between_rows = signals["force_change_n"][1:], np.diff(signals["force_knee_n"])
    assert np.corrcoef(change, between_rows)[0, 1] > 0.99


def test_the_law_runs_in_the_hybrid_loops_with_equal_signals():
    signals = _both_engines("squat", 0.5)
    assert "force_change_n" in signals and "theta_1" not in signals
    # the force loop's set point is the law's force, held over the knee's 10 ms
    assert np.ptp(signals["desired_force_knee_n"]) > 0.0
    # between the knee's samples the logged reference is the law's: q_d of its last sample
    held = signals["qr_knee_rad"]
    assert np.count_nonzero(np.diff(held)) <= held.size // 10 + 1


def test_the_law_is_compared_with_the_thesis_law(tmp_path, capsys):
    code = main(["compare", "knee-sim", "--samples", "1", "--workers", "1",
                 "--controllers", "adaptive,knee-pd", "--set", "duration_s=0.5",
                 "--vary", "initial.q_rad=uniform(0.0, 0.1)",
                 "--out", str(tmp_path / "compare")])  # fmt: skip
    printed = capsys.readouterr().out
    assert code == 0 and "knee-pd" in printed and "adaptive" in printed


def test_the_knee_board_runs_only_the_thesis_law():
    from adaptleg.config import resolve_config
    from adaptleg.firmware.board_configs import knee_board_config
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config

    config = resolve_config(get_scenario("squat").defaults, ["controller=knee-pd"])
    with pytest.raises(ConfigurationError, match="the knee board runs the thesis's knee law"):
        knee_board_config(hybrid_setup_from_config(config))


def test_a_knee_law_without_its_reference_between_samples_is_refused():
    class OtherGains(NamedTuple):
        kp: float

    with pytest.raises(ValueError, match="reference between samples"):
        KNEE_LAWS.register(OtherGains, LAW._replace(reference_between=None))
    assert math.isfinite(KP_N_M_PER_RAD)
