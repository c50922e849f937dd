"""Desired trajectories: every joint at once equals one joint at a time, to the bit."""

import numpy as np
import pytest

from adaptleg.compiled import kernel
from adaptleg.simulation.trajectory import desired_at, desired_into, sine_trajectory


@kernel(cache=False)
def _all_joints(trajectory, t, joints):
    qd, dqd, ddqd = np.empty(joints), np.empty(joints), np.empty(joints)
    desired_into(trajectory, t, qd, dqd, ddqd)
    return qd, dqd, ddqd


@pytest.mark.parametrize(
    "omega, phase",
    [
        ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0)),  # one angle: the sine and cosine shared
        ((1.0, 0.5, 1.0), (0.0, 0.0, 0.0)),  # the third equals the first, not its neighbour
        ((2.0, 2.0, 2.0), (0.0, 1.5707963267948966, 0.0)),  # same ω, other phase
    ],
)
def test_desired_into_equals_desired_at_of_each_joint(omega, phase):
    """The shared sine and cosine of equal angles change nothing; unequal angles get their own."""
    trajectory = sine_trajectory((1.0, -2.0, 3.0), (-20.0, 30.0, 10.0), omega, phase)
    for t in np.linspace(0.0, 20.0, 41):
        together = _all_joints(trajectory, t, 3)
        for joint in range(3):
            alone = desired_at(trajectory, joint, t)
            assert tuple(values[joint] for values in together) == alone


def test_the_compiled_fourier_series_is_its_closed_form_and_its_derivatives():
    """``desired_at``/``desired_into`` of a ``FourierTrajectory`` against its numpy closed form
    (``at``), whose velocity and acceleration are its derivatives (central differences)."""
    from adaptleg.simulation.trajectory import FourierTrajectory

    rng = np.random.default_rng(2)
    trajectory = FourierTrajectory(5.0, rng.normal(size=3), rng.normal(size=(3, 4)),
                                   rng.normal(size=(3, 4)))  # fmt: skip
    t = np.linspace(0.0, 7.0, 57)
    q, dq, ddq = trajectory.at(t)
    for k, time_s in enumerate(t):
        together = _all_joints(trajectory, time_s, 3)
        for joint in range(3):
            alone = desired_at(trajectory, joint, time_s)
            assert tuple(values[joint] for values in together) == alone
            np.testing.assert_allclose(alone, (q[k, joint], dq[k, joint], ddq[k, joint]),
                                       rtol=1e-12, atol=1e-12)  # fmt: skip
    h = 1e-5
    np.testing.assert_allclose(dq, (trajectory.at(t + h)[0] - trajectory.at(t - h)[0]) / (2 * h),
                               rtol=1e-6, atol=1e-6)  # fmt: skip
    np.testing.assert_allclose(ddq, (trajectory.at(t + h)[1] - trajectory.at(t - h)[1]) / (2 * h),
                               rtol=1e-6, atol=1e-5)  # fmt: skip
    np.testing.assert_allclose(q[0], trajectory.at([5.0])[0][0], atol=1e-12)  # periodic
