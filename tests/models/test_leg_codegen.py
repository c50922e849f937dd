"""A leg's kernels generated to C (CasADi) and compiled: the Slotine–Li regressor is Pinocchio's
on every leg to 1e-12, M and h are Pinocchio's CRBA and C·q̇ + g, both callable from a numba
loop (a loop compiled once serves every leg), cached by the model's hash."""

from __future__ import annotations

import ctypes
import shutil
import subprocess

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


def _float_sources(tmp_path):
    from test_urdf_legs import LEGS

    from adaptleg.models.leg_codegen import write_leg_sources
    from adaptleg.models.strut_actuators import load_struts

    struts = load_struts(str(LEGS / "thor_6dof_actuators.toml"))
    directory = tmp_path / "float"
    directory.mkdir()
    write_leg_sources(thor_6dof(), struts, directory, "float")
    return directory, struts


@pytest.mark.skipif(shutil.which("arm-none-eabi-gcc") is None, reason="no Cortex-M toolchain")
def test_the_float_sources_build_for_the_cortex_m4f_with_no_double(tmp_path):
    """The firmware's flags, and -Wdouble-promotion as an error: not one double operation."""
    directory, _ = _float_sources(tmp_path)
    flags = ["-std=c99", "-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard",
             "-O2", "-Wall", "-Wdouble-promotion", "-Werror", "-c"]  # fmt: skip
    result = subprocess.run(["arm-none-eabi-gcc", *flags, "adaptleg_leg.c", "wrapper.c"],
                            cwd=directory, capture_output=True, text=True)  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    assert (directory / "adaptleg_leg.o").stat().st_size > 0


@pytest.mark.slow
def test_the_float_kernels_agree_with_the_double_ones(tmp_path):
    """The same generated code in float on the host: Y, M, h and ∂L/∂q within float's
    precision of the double build's (relative to each output's scale)."""
    directory, struts = _float_sources(tmp_path)
    result = subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-Wdouble-promotion", "-Werror",
                             "-o", "libfloat.so", "adaptleg_leg.c", "wrapper.c", "-lm"],
                            cwd=directory, capture_output=True, text=True)  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    library = ctypes.CDLL(str(directory / "libfloat.so"))
    leg = thor_6dof()
    generated = GeneratedLeg(leg, struts)
    pi = leg.inertial_parameters()

    def call(name, *arrays):
        getattr(library, name)(*(a.ctypes.data_as(ctypes.c_void_p) for a in arrays))

    for q, dq, dqr, ddqr in random_states(leg, 10, seed=14):
        inputs = [v.astype(np.float32) for v in (q, dq, dqr, ddqr)]
        y = np.zeros(leg.n * generated.columns, dtype=np.float32)
        call("adaptleg_regressor", *inputs, y)
        expected = generated.slotine_li(q, dq, dqr, ddqr)
        got = y.reshape(generated.columns, leg.n).T
        assert np.max(np.abs(got - expected)) <= 1e-5 * max(1.0, np.max(np.abs(expected)))
        mass, bias = np.zeros(leg.n**2, dtype=np.float32), np.zeros(leg.n, dtype=np.float32)
        call("adaptleg_mass_and_bias", inputs[0], inputs[1], pi.astype(np.float32), mass, bias)
        expected_mass, expected_bias = generated.dynamics(q, dq, pi)
        assert np.allclose(mass.reshape(leg.n, leg.n).T, expected_mass, rtol=0, atol=1e-5)
        scale = max(1.0, np.max(np.abs(expected_bias)))
        assert np.allclose(bias, expected_bias, rtol=0, atol=1e-5 * scale)
        lengths = np.zeros(len(struts), dtype=np.float32)
        arms = np.zeros(len(struts) * leg.n, dtype=np.float32)
        call("adaptleg_struts", inputs[0], lengths, arms)
        expected_lengths, expected_arms = generated.strut_lengths_and_arms(q)
        assert np.allclose(lengths, expected_lengths, rtol=0, atol=1e-6)
        assert np.allclose(arms.reshape(leg.n, len(struts)).T, expected_arms, rtol=0, atol=1e-6)
