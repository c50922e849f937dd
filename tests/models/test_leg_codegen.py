"""A leg's kernels generated to C (CasADi) and compiled: the Slotine–Li regressor is Pinocchio's
on every leg to 1e-12, M and h are Pinocchio's CRBA and C·q̇ + g, both callable from a numba
loop (a loop compiled once serves every leg), cached by the model's hash."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("casadi")

import numba  # noqa: E402
from test_urdf_legs import LEG_MAKERS, random_states, thor_6dof  # noqa: E402

from adaptleg.models.leg_codegen import (  # noqa: E402
    GeneratedLeg,
    generated_leg_library,
    model_key,
)
from adaptleg.models.slotine_li_regressor import slotine_li_regressor  # noqa: E402


@pytest.fixture(autouse=True)
def cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("ADAPTLEG_CACHE", str(tmp_path_factory.getbasetemp() / "cache"))


@pytest.mark.parametrize("name", list(LEG_MAKERS))
def test_the_generated_regressor_is_pinocchios(name):
    leg = LEG_MAKERS[name]()
    generated = GeneratedLeg(leg)
    for q, dq, dqr, ddqr in random_states(leg, 30, seed=11):
        expected = slotine_li_regressor(leg, q, dq, dqr, ddqr)
        assert np.allclose(generated.slotine_li(q, dq, dqr, ddqr), expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", list(LEG_MAKERS))
def test_the_generated_mass_matrix_and_bias_are_pinocchios(name):
    """M against Pinocchio's CRBA, h against its Christoffel C(q, q̇)·q̇ + g(q), for the leg's
    π and for another π (the kernel takes π as an input: one build for every variation)."""
    leg = LEG_MAKERS[name]()
    generated = GeneratedLeg(leg)
    drawn = leg.inertial_parameters()
    for q, dq, *_ in random_states(leg, 20, seed=13):
        mass, bias = generated.dynamics(q, dq, drawn)
        assert np.allclose(mass, leg.mass_matrix(q), rtol=0, atol=1e-12)
        expected = leg.coriolis_matrix(q, dq) @ dq + leg.gravity(q)
        assert np.allclose(bias, expected, rtol=0, atol=1e-11)
        # linear in π: twice the parameters, twice M and h
        mass2, bias2 = generated.dynamics(q, dq, 2.0 * drawn)
        assert np.allclose(mass2, 2.0 * mass, rtol=0, atol=1e-12)
        assert np.allclose(bias2, 2.0 * bias, rtol=0, atol=1e-11)


@numba.njit(cache=False)
def _regressors_in_a_loop(function, states, out):
    for k in range(states.shape[0]):
        s = states[k]
        function(s[0].ctypes.data, s[1].ctypes.data, s[2].ctypes.data, s[3].ctypes.data,
                 out[k].ctypes.data)  # fmt: skip


def test_a_compiled_loop_calls_the_generated_c_with_no_python_per_step():
    leg = thor_6dof()
    generated = GeneratedLeg(leg)
    states = np.random.default_rng(12).normal(size=(25, 4, leg.n))
    out = np.zeros((25, leg.n * 10 * leg.body_count))
    _regressors_in_a_loop(generated.regressor, states, out)
    for k, s in enumerate(states):
        from_loop = out[k].reshape(10 * leg.body_count, leg.n).T
        assert np.allclose(from_loop, slotine_li_regressor(leg, *s), rtol=0, atol=1e-12)


def test_the_library_is_built_once_per_model_and_the_key_follows_the_model():
    leg = thor_6dof()
    first = generated_leg_library(leg)
    built_at = first.stat().st_mtime_ns
    assert generated_leg_library(thor_6dof()) == first
    assert first.stat().st_mtime_ns == built_at
    other = LEG_MAKERS["thor_sagittal"]()
    assert model_key(other) != model_key(leg)
