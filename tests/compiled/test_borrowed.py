"""Borrowed views: the same memory, the same types, and the same controller results."""

from typing import NamedTuple

import numpy as np
import pytest
from numba import njit, typeof, types

from adaptleg import SagittalLeg
from adaptleg.compiled import borrowed, spare_state
from adaptleg.control.knee_adaptive import (
    knee_adaptive_step,
    knee_initial_state,
    make_knee_adaptive_params,
)
from adaptleg.control.sagittal_adaptive import (
    make_sagittal_adaptive_params,
    sagittal_adaptive_step,
    sagittal_initial_state,
)
from adaptleg.control.sagittal_variants import BASE_ENTRIES, base_parameter_map


class Pair(NamedTuple):
    matrix: np.ndarray
    inner: tuple
    gain: float


@njit(cache=True)
def _write_through(pair):
    view = borrowed(pair)
    view.matrix[1, 0] = 7.0
    view.inner[0][2] = 5.0
    return view.gain, view.matrix.shape[0], view.matrix.shape[1], view.matrix[0, 1]


@njit(cache=True)
def _strided_sum(matrix):
    view = borrowed(matrix)
    total = 0.0
    for i in range(view.shape[0]):
        for j in range(view.shape[1]):
            total += view[i, j] * (i + 1) * (j + 2)
    return total


def test_a_view_writes_into_the_original_memory():
    """Writes through a borrowed NamedTuple (nested tuples too) land in the caller's arrays."""
    pair = Pair(np.arange(6.0).reshape(2, 3), (np.zeros(3),), 2.5)
    assert _write_through(pair) == (2.5, 2, 3, 1.0)
    assert pair.matrix[1, 0] == 7.0
    assert pair.inner[0][2] == 5.0


def test_a_view_keeps_strides():
    """A non-contiguous array is read with its own strides (a transposed slice)."""
    matrix = np.arange(20.0).reshape(4, 5)[::2, 1:4].T
    i, j = np.indices(matrix.shape)
    assert _strided_sum(matrix) == pytest.approx(np.sum(matrix * (i + 1) * (j + 2)))


def test_borrowed_keeps_the_type():
    """The numba type is unchanged, so a view can replace a state in a double-buffered loop."""

    @njit
    def same(value):
        return borrowed(value)

    state = knee_initial_state(0.1, (1.0, -40.0, 2.0))
    same(state)
    (signature,) = same.nopython_signatures
    assert signature.return_type == typeof(state)


def _sagittal_setups():
    leg = SagittalLeg.thor()
    p = leg.parameters
    full = make_sagittal_adaptive_params(p)
    base = make_sagittal_adaptive_params(
        p,
        adaptation_gain=np.full(6, 0.3),
        parameter_map=base_parameter_map(p.shin.length_m, p.gravity_m_per_s2),
    )
    return {
        "full": (full, leg.theta_star()),
        "reduced": (base, leg.theta_star()[list(BASE_ENTRIES)]),
    }


@njit(cache=True)
def _steps_through_views(params, state, spare, q, dq, qd, dqd, ddqd, n):
    """``n`` steps from compiled code on borrowed views (as the simulation loops run them)."""
    state, spare = borrowed(state), borrowed(spare)
    out = 0.0
    for _ in range(n):
        output, new = sagittal_adaptive_step(params, state, q, dq, qd, dqd, ddqd, 1e-3, spare)
        state, spare = new, state
        out = output[0] + output[1]
    return out, state.theta.copy()


@pytest.mark.parametrize("law", ["full", "reduced"])
def test_sagittal_steps_on_views_match_steps_from_python(law):
    """Regression: with the law's overload inlined, steps on views lost their reference writes.

    Each step from Python and the same steps in a compiled loop on borrowed views must agree.
    """
    params, theta_star = _sagittal_setups()[law]
    q, dq = np.array([0.05, -0.3]), np.array([0.2, -0.1])
    qd, dqd, ddqd = np.array([0.0, -0.2]), np.array([0.1, 0.0]), np.zeros(2)
    args = (q, dq, qd, dqd, ddqd)
    state = sagittal_initial_state(q, 0.5 * theta_star, theta_size=theta_star.size)
    compiled_out, compiled_theta = _steps_through_views(params, state, spare_state(state), *args, 5)
    state = sagittal_initial_state(q, 0.5 * theta_star, theta_size=theta_star.size)
    spare = spare_state(state)
    for _ in range(5):
        forces, new = sagittal_adaptive_step(params, state, *args, 1e-3, spare)
        state, spare = new, state
    assert compiled_out == forces[0] + forces[1]
    np.testing.assert_array_equal(compiled_theta, state.theta)
    assert not np.array_equal(state.theta, 0.5 * theta_star)  # the steps did adapt


@njit(cache=True)
def _knee_steps_through_views(params, state, spare, n):
    state, spare = borrowed(state), borrowed(spare)
    zero = np.zeros(2)
    force = 0.0
    for k in range(n):
        force, new = knee_adaptive_step(
            params, state, 0.0, -0.3 + 0.01 * k, 0.0, 0.1, zero, -0.2, 0.0, 0.0, 1e-2, spare
        )
        state, spare = new, state
    return force, state.reference_position, state.theta.copy()


def test_knee_steps_on_views_match_steps_from_python():
    """The knee law on borrowed views gives the steps from Python bit for bit."""
    leg = SagittalLeg.thor()
    params = make_knee_adaptive_params(leg.parameters.knee_actuator)
    state = knee_initial_state(-0.3, (0.9, -45.0, 1.9))
    compiled = _knee_steps_through_views(params, state, spare_state(state), 4)
    state = knee_initial_state(-0.3, (0.9, -45.0, 1.9))
    spare = spare_state(state)
    for k in range(4):
        force, new = knee_adaptive_step(
            params, state, 0.0, -0.3 + 0.01 * k, 0.0, 0.1, np.zeros(2), -0.2, 0.0, 0.0, 1e-2, spare
        )
        state, spare = new, state
    assert compiled[:2] == (force, state.reference_position)
    np.testing.assert_array_equal(compiled[2], state.theta)


def _holds_an_array(numba_type) -> bool:
    if isinstance(numba_type, types.Array):
        return True
    return isinstance(numba_type, types.BaseTuple) and any(
        _holds_an_array(t) for t in numba_type.types
    )


@pytest.mark.parametrize(
    ("scenario", "module", "loop"),
    [
        ("knee-sim", "knee_loop", "knee_loop"),
        ("sagittal-tracking", "sagittal_loop", "sagittal_loop"),
        ("squat", "hybrid_loop", "hybrid_loop"),
        ("stand-pi-sine", "force_loop", "force_loop"),
    ],
)
def test_no_loop_hands_a_view_back(scenario, module, loop):
    """The rule of borrowed views: the loops that borrow return no array (a view must not
    outlive the call that made it)."""
    import importlib

    from adaptleg.scenarios import get_scenario

    get_scenario(scenario).run({"duration_s": 0.6})
    found = importlib.import_module(f"adaptleg.simulation.{module}")
    # a template compiled per law (``LOOPS``, as sagittal_loop's): every law's loop
    kernels = found.LOOPS.kernels() if hasattr(found, "LOOPS") else [getattr(found, loop)]
    assert kernels and all(kernel.nopython_signatures for kernel in kernels)
    for kernel in kernels:
        for signature in kernel.nopython_signatures:
            assert not _holds_an_array(signature.return_type), signature
