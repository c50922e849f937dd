"""Invalid gains are refused at construction with one line naming the gain."""

import math

import numpy as np
import pytest

from adaptleg import InvalidInputError, SagittalLeg
from adaptleg.control.ankle_pid import make_ankle_pid_params
from adaptleg.control.force_pi import make_force_pi_params
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
from adaptleg.control.sagittal_adaptive import make_sagittal_adaptive_params, sagittal_initial_state


@pytest.mark.parametrize(
    ("build", "name"),
    [
        (lambda p: make_sagittal_adaptive_params(p, stiffness=(-1.0, 50.0)), "stiffness"),
        (lambda p: make_sagittal_adaptive_params(p, adaptation_gain=[0.1] * 9), "adaptation_gain"),
        (lambda p: make_sagittal_adaptive_params(p, zeta=math.nan), "zeta"),
        (lambda p: make_sagittal_adaptive_params(p, theta_max=0.0), "theta_max"),
        (lambda p: make_knee_adaptive_params(p.knee_actuator, damping=0.0), "damping"),
        (lambda p: make_force_pi_params(0.2, -0.4), "ki"),
        (lambda p: make_force_pi_params(0.2, 0.4, output_limits=(1.0, -1.0)), "output_limits"),
        (lambda p: make_force_pi_params(0.2, 0.4, kp_max=0.1), "kp_max"),
        (lambda p: make_ankle_pid_params(1.0, 1.0, math.inf), "kd"),
    ],
)
def test_bad_gain_rejected(build, name):
    """Each invalid gain raises InvalidInputError naming it, in one line."""
    with pytest.raises(InvalidInputError) as info:
        build(SagittalLeg.thor().parameters)
    assert name in str(info.value) and "\n" not in str(info.value)


def test_bad_initial_theta_rejected():
    """θ(0) must have 10 finite entries (or the mapped law's n), q(0) and q̇(0) two each."""
    with pytest.raises(InvalidInputError, match="theta0"):
        sagittal_initial_state([0.0, 0.0], [math.nan] * 10)
    with pytest.raises(InvalidInputError, match="theta0: expected 10 finite values"):
        sagittal_initial_state([0.0, 0.0], [1.0, 2.0, 3.0])
    with pytest.raises(InvalidInputError, match="theta0: expected 6 finite values"):
        sagittal_initial_state([0.0, 0.0], np.ones(10), theta_size=6)
    with pytest.raises(InvalidInputError, match="q0: expected 2 finite values"):
        sagittal_initial_state([0.0, 0.0, 0.0], np.ones(10))
    with pytest.raises(InvalidInputError, match="dq0: expected 2 finite values"):
        sagittal_initial_state([0.0, 0.0], np.ones(10), dq0=[0.0, math.inf])
    assert sagittal_initial_state([0.0, 0.0], np.ones(6), theta_size=6).theta.size == 6
