"""direct_step: the compiled step without per-call dispatch gives the dispatcher's results."""

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.control.direct_call import direct_step
from adaptleg.control.force_pi import force_pi_initial_state, force_pi_step, make_force_pi_params
from adaptleg.control.knee_adaptive import (
    knee_adaptive_step,
    knee_initial_state,
    make_knee_adaptive_params,
)
from adaptleg.control.state_buffers import spare_state
from adaptleg.errors import InvalidInputError


@pytest.fixture(scope="module")
def knee_args():
    leg = SagittalLeg.thor()
    params = make_knee_adaptive_params(leg.parameters.knee_actuator)
    state = knee_initial_state(-0.3, (0.9, -45.0, 1.9))
    return params, state, spare_state(state)


def test_same_results_as_the_dispatcher_over_a_run(knee_args):
    """Fifty knee steps through direct_step match fifty dispatcher calls to the bit."""
    params = knee_args[0]
    z = np.zeros(2)
    runs = []
    for use_direct in (False, True):
        state = knee_initial_state(-0.3, (0.9, -45.0, 1.9))
        spare = spare_state(state)
        args = (params, state, 0.0, -0.3, 0.0, 0.1, z, -0.2, 0.0, 0.0, 1e-2, spare)
        step = direct_step(knee_adaptive_step, *args) if use_direct else knee_adaptive_step
        forces = []
        for k in range(50):
            force, new = step(params, state, 0.0, -0.3 + 1e-3 * k, 0.0, 0.1, z, -0.2, 0.0, 0.0,
                              1e-2, spare)  # fmt: skip
            state, spare = new, state
            forces.append(force)
        runs.append((forces, state.theta.copy()))
    assert runs[0][0] == runs[1][0]
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def test_pi_step_direct():
    """The PI force loop through direct_step returns what the dispatcher returns."""
    params, state = make_force_pi_params(0.6, 0.5), force_pi_initial_state()
    step = direct_step(force_pi_step, params, state, 2210.0, 2200.0, 1e-3)
    assert step(params, state, 2210.0, 2200.0, 1e-3) == force_pi_step(
        params, state, 2210.0, 2200.0, 1e-3
    )


def test_gains_of_another_controller_are_refused(knee_args):
    """A NamedTuple of the wrong class is one clear error, not a silent misreading."""
    params, state, spare = knee_args
    z = np.zeros(2)
    args = (params, state, 0.0, -0.3, 0.0, 0.1, z, -0.2, 0.0, 0.0, 1e-2, spare)
    step = direct_step(knee_adaptive_step, *args)
    pi = make_force_pi_params(0.6, 0.5)
    with pytest.raises(InvalidInputError, match="argument 1 is a ForcePIParams"):
        step(pi, *args[1:])
    with pytest.raises(InvalidInputError, match="expected 12 arguments"):
        step(*args[:-1])


def test_array_arguments_of_another_kind_or_shape_are_refused(knee_args):
    """An array argument given as a list, or of another shape, dtype or layout, is one clear
    error naming it (numba's entry point itself would read an int array's bits as floats)."""
    params, state, spare = knee_args
    z = np.zeros(2)
    args = (params, state, 0.0, -0.3, 0.0, 0.1, z, -0.2, 0.0, 0.0, 1e-2, spare)
    step = direct_step(knee_adaptive_step, *args)
    with pytest.raises(InvalidInputError, match="argument 7 is a list, expected a contiguous"):
        step(params, state, 0.0, -0.3, 0.0, 0.1, [0.0, 0.0], -0.2, 0.0, 0.0, 1e-2, spare)
    for wrong in (np.zeros(3), np.zeros(2, int), np.zeros(4)[::2]):
        with pytest.raises(InvalidInputError, match="argument 7 is a .* array of shape"):
            step(params, state, 0.0, -0.3, 0.0, 0.1, wrong, -0.2, 0.0, 0.0, 1e-2, spare)


def test_one_call_per_kind_of_arguments(knee_args):
    """A second direct_step for the same step and argument types is the same callable."""
    z = np.zeros(2)
    args = (*knee_args[:2], 0.0, -0.3, 0.0, 0.1, z, -0.2, 0.0, 0.0, 1e-2, knee_args[2])
    assert direct_step(knee_adaptive_step, *args) is direct_step(knee_adaptive_step, *args)


def test_only_compiled_steps():
    """A plain Python function is refused."""
    with pytest.raises(InvalidInputError, match="not a compiled step"):
        direct_step(lambda x: x, 1.0)


def test_sagittal_step_rebuilt_around_the_spare():
    """A sagittal step through direct_step: the same forces and state values as the dispatcher,
    the new state's arrays are the spare's own, and the arguments given as the example are not
    touched by setting it up."""
    from adaptleg.control.sagittal_adaptive import (
        make_sagittal_adaptive_params,
        sagittal_adaptive_step,
        sagittal_initial_state,
    )

    leg = SagittalLeg.thor()
    q, z = np.array([0.05, -0.3]), np.zeros(2)
    params = make_sagittal_adaptive_params(leg.parameters)
    state = sagittal_initial_state(q, 0.5 * leg.theta_star())
    spare = spare_state(state)
    spare.theta[:] = 7.0  # a marker: setting up direct_step must not write into the spare
    step = direct_step(sagittal_adaptive_step, params, state, q, z, z, z, z, 1e-3, spare)
    assert np.all(spare.theta == 7.0)
    forces, new = step(params, state, q, z, z, z, z, 1e-3, spare)
    reference_forces, reference = sagittal_adaptive_step(
        params, state, q, z, z, z, z, 1e-3, spare_state(state)
    )
    assert new.theta is spare.theta and forces is spare.forces
    np.testing.assert_array_equal(forces, reference_forces)
    for field in type(new)._fields:
        np.testing.assert_array_equal(getattr(new, field), getattr(reference, field))


def test_sagittal_run_with_a_fault_matches_the_dispatcher():
    """Twenty sagittal steps with non-finite input at two of them: direct_step gives the
    dispatcher's forces and states (fault counts included) at every step."""
    from adaptleg.control.sagittal_adaptive import (
        make_sagittal_adaptive_params,
        sagittal_adaptive_step,
        sagittal_initial_state,
    )

    leg = SagittalLeg.thor()
    q0, z = np.array([0.05, -0.3]), np.zeros(2)
    params = make_sagittal_adaptive_params(leg.parameters)
    runs = []
    for use_direct in (False, True):
        state = sagittal_initial_state(q0, 0.5 * leg.theta_star())
        spare = spare_state(state)
        step = sagittal_adaptive_step
        if use_direct:
            step = direct_step(step, params, state, q0, z, z, z, z, 1e-3, spare)
        rows = []
        for k in range(20):
            q = np.array([np.nan, -0.3]) if k in (7, 8) else q0 + 1e-3 * k
            forces, new = step(params, state, q, z, z, z, z, 1e-3, spare)
            state, spare = new, state
            rows.append((forces.copy(), new.fault_count, new.theta.copy()))
        runs.append(rows)
    assert [r[1] for r in runs[1]] == [0] * 7 + [1, 2] + [0] * 11
    for plain, direct in zip(*runs, strict=True):
        np.testing.assert_array_equal(plain[0], direct[0])
        assert plain[1] == direct[1]
        np.testing.assert_array_equal(plain[2], direct[2])
