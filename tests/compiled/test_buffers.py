"""The two buffers of a double-buffered loop: swapped states and an indexed pair agree."""

import math

import numpy as np
import pytest
from numba import njit

from adaptleg import SagittalLeg
from adaptleg.compiled import buffer_of, buffer_pair, copy_arrays_into, spare_state, store_into
from adaptleg.control.sagittal_adaptive import (
    make_sagittal_adaptive_params,
    sagittal_adaptive_step,
    sagittal_initial_state,
    with_fault_count,
)

Q0 = np.radians([-4.0, -6.0])


def _state():
    leg = SagittalLeg.thor()
    params = make_sagittal_adaptive_params(leg.parameters, theta_max=30.0)
    return params, sagittal_initial_state(Q0, 0.5 * leg.theta_star())


def test_the_pair_holds_the_state_twice_in_separate_memory():
    _, state = _state()
    pair = buffer_pair(state)
    assert type(pair) is type(state)
    for name, value in zip(state._fields, state, strict=True):
        held = getattr(pair, name)
        assert held.shape == (2, *np.shape(value))  # a scalar field paired too
        np.testing.assert_array_equal(held[0], value)
        np.testing.assert_array_equal(held[1], value)
        if isinstance(value, np.ndarray):
            assert not np.shares_memory(held, value)
        else:
            assert type(held[0].item()) is type(value)


@njit(cache=True)
def _write_through(pair, index):
    buffer = buffer_of(pair, index)
    buffer.theta[0] = 123.0
    buffer.reference[1, 1] = -7.0
    return buffer.fault_count


def test_buffer_of_gives_views_of_one_row():
    _, state = _state()
    pair = buffer_pair(state._replace(fault_count=3))
    assert _write_through(pair, 1) == 3
    assert pair.theta[1, 0] == 123.0 and pair.reference[1, 1, 1] == -7.0
    np.testing.assert_array_equal(pair.theta[0], state.theta)  # the other buffer untouched
    np.testing.assert_array_equal(pair.reference[0], state.reference)


@njit(cache=True)
def _store_made_in_place(pair, index, faults):
    store_into(pair, index, with_fault_count(buffer_of(pair, index), faults))


@njit(cache=True)
def _store_the_other_buffer(pair, index):
    store_into(pair, index, buffer_of(pair, 1 - index))


def test_storing_writes_the_scalars_and_refuses_arrays_that_are_not_the_buffers_own():
    """A state made in buffer 0 is stored (its scalars written, the other buffer untouched); a
    state whose arrays are elsewhere (a step that did not write into its spare) is an error."""
    _, state = _state()
    pair = buffer_pair(state)
    _store_made_in_place(pair, 0, 4)
    assert pair.fault_count.tolist() == [4, 0]
    with pytest.raises(ValueError, match="not its spare's"):
        _store_the_other_buffer(pair, 1)


@njit(cache=True)
def _alternating(params, pair, n, dt):
    """n steps on a fixed q, taking turns between the pair's buffers as the sagittal loop does."""
    newest = 0
    q, dq = np.array([-0.05, -0.12]), np.array([0.3, -0.2])
    forces = np.zeros((n, 2))
    for k in range(n):
        t = k * dt
        qd = np.array([math.sin(t), 0.5 * math.sin(t)])
        dqd = np.array([math.cos(t), 0.5 * math.cos(t)])
        if k == n // 2:
            qd[0] = math.nan  # a fault: the step holds, and its fault count must be kept
        out, new = sagittal_adaptive_step(params, buffer_of(pair, newest), q, dq, qd, dqd, -qd,
                                          dt, buffer_of(pair, 1 - newest))  # fmt: skip
        store_into(pair, 1 - newest, new)
        forces[k] = out
        newest = 1 - newest
    return forces, newest


def test_taking_turns_in_a_pair_equals_swapping_two_states():
    params, state = _state()
    dt, n = 1e-3, 301  # odd: the newest state ends in buffer 1
    pair = buffer_pair(state)
    forces, newest = _alternating(params, pair, n, dt)
    current, spare = state, spare_state(state)
    q, dq = np.array([-0.05, -0.12]), np.array([0.3, -0.2])
    for k in range(n):
        t = k * dt
        qd = np.array([math.sin(t), 0.5 * math.sin(t)])
        dqd = np.array([math.cos(t), 0.5 * math.cos(t)])
        if k == n // 2:
            qd[0] = math.nan
        out, new = sagittal_adaptive_step(params, current, q, dq, qd, dqd, -qd, dt, spare)
        np.testing.assert_array_equal(forces[k], out)
        if k == n // 2:
            assert new.fault_count == 1
        current, spare = new, current
    assert newest == 1
    for name in state._fields:
        np.testing.assert_array_equal(getattr(pair, name)[newest], getattr(current, name))


def test_a_state_that_is_not_a_named_tuple_is_refused_in_one_line():
    with pytest.raises(TypeError, match="a law's state is a NamedTuple .* not a tuple"):
        buffer_pair((0.0,))


@njit(cache=True)
def _copy_compiled(state, spare):
    copy_arrays_into(state, spare)


@pytest.mark.parametrize("copy", [copy_arrays_into, _copy_compiled], ids=["python", "compiled"])
def test_copying_arrays_fills_every_array_of_the_spare_and_no_scalar(copy):
    """A law's hold on a fault: every array of the spare becomes the state's (in its own
    memory), its scalars stay its own."""
    _, state = _state()
    state = state._replace(fault_count=5)
    spare = spare_state(state)
    for value in spare:
        if isinstance(value, np.ndarray):
            value[...] = np.nan
    spare = spare._replace(fault_count=2)
    copy(state, spare)
    assert spare.fault_count == 2
    for name, value in zip(state._fields, state, strict=True):
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(getattr(spare, name), value)
            assert not np.shares_memory(getattr(spare, name), value)
