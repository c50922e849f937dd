"""Controller and estimator objects: values the caller owns, equal to the pure compiled steps."""

import math

import numpy as np
import pytest

from adaptleg import InvalidInputError, SagittalLeg
from adaptleg.control.ankle_pid import make_ankle_pid_params
from adaptleg.control.controllers import (
    AnklePIDController,
    ForceADPPIController,
    ForceMRACController,
    ForcePIController,
    KneeAdaptiveController,
    SagittalAdaptiveController,
)
from adaptleg.control.force_adppi import make_adppi_params
from adaptleg.control.force_mrac import make_mrac_params
from adaptleg.control.force_pi import make_force_pi_params
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
from adaptleg.control.sagittal_adaptive import make_sagittal_adaptive_params
from adaptleg.control.sagittal_variants import BASE_ENTRIES, base_parameter_map
from adaptleg.control.stepped import snapshot
from adaptleg.estimation.aivsde import make_aivsde_params
from adaptleg.estimation.estimators import AIVSDEEstimator, LowPassFilter
from adaptleg.estimation.filters import make_low_pass_params

STEPS = 1000
FAULTS = (400, 401)  # non-finite input at these steps: the hold path is compared too
LEG = SagittalLeg.thor()


def _sagittal_inputs(k):
    t = 1e-3 * k
    q = np.array([0.05 + 0.1 * math.sin(t), -0.3 + 0.2 * math.sin(2 * t)])
    dq = np.array([0.1 * math.cos(t), 0.4 * math.cos(2 * t)])
    amplitude = np.radians([-20.0, 30.0])
    return (q, dq, amplitude * math.sin(t), amplitude * math.cos(t), -amplitude * math.sin(t))


def _knee_inputs(k):
    t = 1e-2 * k
    return (0.01 * math.sin(t), -0.3 + 0.2 * math.sin(t), 0.01 * math.cos(t),
            0.2 * math.cos(t), np.array([0.01, 0.0]), -0.3 + 0.25 * math.sin(t),
            0.25 * math.cos(t), -0.25 * math.sin(t))  # fmt: skip


def _force_inputs(k):
    return (2200.0 + 20.0 * math.sin(0.01 * k) + (k % 7), 2210.0 + 10.0 * math.sin(0.003 * k))


def _ankle_inputs(k):
    return (np.array([0.02 * math.sin(0.01 * k), 0.01 * math.cos(0.02 * k)]), np.zeros(2))


def _with_fault(inputs):
    """The same inputs with the first measurement non-finite."""
    first = inputs[0]
    bad = np.full_like(first, np.nan) if isinstance(first, np.ndarray) else math.nan
    return (bad, *inputs[1:])


def _base_gains():
    p = LEG.parameters
    mapping = base_parameter_map(p.shin.length_m, p.gravity_m_per_s2)
    return make_sagittal_adaptive_params(p, adaptation_gain=np.full(6, 0.3), parameter_map=mapping)


SAGITTAL_GAINS = make_sagittal_adaptive_params(LEG.parameters)
KNEE_GAINS = make_knee_adaptive_params(LEG.parameters.knee_actuator)

# name: (gains, the object made with them, inputs of step k)
CASES = {
    "sagittal": (SAGITTAL_GAINS, lambda g: SagittalAdaptiveController(
        g, q0=[0.05, -0.3], theta0=0.5 * LEG.theta_star(), period_s=1e-3), _sagittal_inputs),
    "sagittal-base": (_base_gains(), lambda g: SagittalAdaptiveController(
        g, q0=[0.05, -0.3], theta0=0.5 * LEG.theta_star()[list(BASE_ENTRIES)], period_s=1e-3),
        _sagittal_inputs),
    "knee": (KNEE_GAINS, lambda g: KneeAdaptiveController(
        g, q0=-0.3, theta0=(0.9, -45.0, 1.9), period_s=1e-2), _knee_inputs),
    "pi": (make_force_pi_params(0.6, 0.5, kp_slope=1e-3, kp_max=1.0),
           lambda g: ForcePIController(g, period_s=1e-3), _force_inputs),
    "mrac": (make_mrac_params(-5.0, 5.0, 1e-4, 1e-4),
             lambda g: ForceMRACController(g, period_s=1e-3, x0=2200.0), _force_inputs),
    "adppi": (make_adppi_params(0.6, 0.5, a=-0.01, b=100.0),
              lambda g: ForceADPPIController(g, period_s=1e-3, x0=2200.0), _force_inputs),
    "ankle": (make_ankle_pid_params(20.0, 5.0, 0.5),
              lambda g: AnklePIDController(g, period_s=1e-3), _ankle_inputs),
    "aivsde": (make_aivsde_params(), lambda g: AIVSDEEstimator(g, r0=2200.0, period_s=1e-3),
               lambda k: (_force_inputs(k)[0],)),
    "low-pass": (make_low_pass_params(50.0), lambda g: LowPassFilter(g, period_s=1e-3),
                 lambda k: (_force_inputs(k)[0],)),
}  # fmt: skip


def _make(case):
    gains, make, _ = CASES[case]
    return make(gains)


def _inputs(case, k):
    inputs = CASES[case][2](k)
    return _with_fault(inputs) if k in FAULTS else inputs


def _step(algorithm, inputs):
    """``algorithm.step`` with the inputs (in the compiled step's order) passed by name."""
    return algorithm.step(**dict(zip(algorithm.INPUTS, inputs, strict=True)))


def _from_the_object(case):
    algorithm = _make(case)
    return algorithm, [(_step(algorithm, _inputs(case, k)), algorithm.state) for k in range(STEPS)]


def _recomputed(algorithm, case):
    """The same steps through the pure step (numba's dispatcher) on buffers of its own, with
    the gains as given (prepared for the period as the object does), not the object's copy."""
    state = snapshot(algorithm._initial)
    spare = snapshot(state)
    gains = algorithm._prepared(CASES[case][0])
    rows = []
    for k in range(STEPS):
        args = (gains, state, *_inputs(case, k), algorithm.period_s, spare)
        output, new = algorithm.STEP(*args)
        state, spare = new, state
        rows.append((np.copy(output) if isinstance(output, np.ndarray) else output, snapshot(new)))
    return rows


def _assert_same_state(a, b):
    assert type(a) is type(b)
    for field, x, y in zip(type(a)._fields, a, b, strict=True):
        np.testing.assert_array_equal(x, y, err_msg=field)


@pytest.mark.parametrize("case", list(CASES))
def test_kept_outputs_and_states_equal_a_fresh_recomputation(case):
    """1,000 outputs and state snapshots kept from the object equal those of the pure step
    recomputed on independent buffers: no output or state is a view a later step changes."""
    algorithm, kept = _from_the_object(case)
    reference = _recomputed(algorithm, case)
    for (output, state), (expected_output, expected_state) in zip(kept, reference, strict=True):
        np.testing.assert_array_equal(output, expected_output)
        _assert_same_state(state, expected_state)
    assert [s.fault_count for _, s in kept][FAULTS[0] : FAULTS[1] + 2] == [1, 2, 0]
    outputs = [o for o, _ in kept]
    if isinstance(outputs[0], np.ndarray):
        assert len({id(o) for o in outputs}) == STEPS  # a new array every step
        assert not np.array_equal(outputs[-1], outputs[-2])


@pytest.mark.parametrize("case", list(CASES))
def test_a_field_read_in_place_is_the_snapshots(case):
    """``read(name)`` of every field, after steps with a fault among them, equals the field of
    the snapshot, and an array it returns is the caller's (a new one each time)."""
    algorithm = _make(case)
    for k in range(FAULTS[1] + 1):
        _step(algorithm, _inputs(case, k))
    state = algorithm.state
    for name in type(state)._fields:
        value = algorithm.read(name)
        np.testing.assert_array_equal(value, getattr(state, name), err_msg=name)
        assert type(value) is type(getattr(state, name)), name
        if isinstance(value, np.ndarray):
            assert value is not algorithm.read(name)
    assert algorithm.read("fault_count") == algorithm.fault_count == 2  # steps 400 and 401


def test_reading_a_field_the_state_does_not_have_is_one_line():
    with pytest.raises(InvalidInputError, match=r"read\('thetaa'\): not a field .*allowed: "):
        _make("knee").read("thetaa")


def test_four_sagittal_forces_kept_in_a_list_are_four_results():
    """The defect of the bare step: keeping forces gave [f3, f4, f3, f4]; the object's are four."""
    algorithm = _make("sagittal")
    forces = [algorithm.step(*_sagittal_inputs(k)) for k in range(4)]
    assert len({tuple(f) for f in forces}) == 4


@pytest.mark.parametrize("case", ["sagittal", "knee", "adppi"])
def test_reset_starts_again(case):
    """After reset() the same inputs give the same outputs as the first time."""
    algorithm = _make(case)
    first = [np.copy(_step(algorithm, _inputs(case, k))) for k in range(50)]
    algorithm.reset()
    again = [np.copy(_step(algorithm, _inputs(case, k))) for k in range(50)]
    np.testing.assert_array_equal(first, again)


def test_gains_and_snapshots_are_the_objects_own():
    """Editing the gains passed in, a snapshot or the gains read back changes nothing."""
    gains = make_knee_adaptive_params(LEG.parameters.knee_actuator)
    algorithm = KneeAdaptiveController(gains, q0=-0.3, theta0=(0.9, -45.0, 1.9), period_s=1e-2)
    twin = KneeAdaptiveController(gains, q0=-0.3, theta0=(0.9, -45.0, 1.9), period_s=1e-2)
    gains.adaptation_gain[:] = 1e3
    algorithm.gains.adaptation_gain[:] = 1e3
    algorithm.state.theta[:] = 0.0
    for k in range(20):
        assert _step(algorithm, _knee_inputs(k)) == _step(twin, _knee_inputs(k))


def test_inputs_in_other_forms_are_converted():
    """Lists and integers are accepted and give the float arrays' results."""
    a, b = _make("sagittal"), _make("sagittal")
    q, dq, qd, dqd, ddqd = _sagittal_inputs(3)
    np.testing.assert_array_equal(
        a.step(q.tolist(), dq.tolist(), qd, dqd, [0, 0]), b.step(q, dq, qd, dqd, np.zeros(2))
    )
    pi = _make("pi")
    assert pi.step(2210, 2200) == _make("pi").step(2210.0, 2200.0)


@pytest.mark.parametrize(
    ("inputs", "message"),
    [
        ((np.zeros(3), np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)),
         r"step: q: expected shape \(2,\), got \(3,\)"),
        ((np.zeros(2), "fast", np.zeros(2), np.zeros(2), np.zeros(2)),
         r"step: dq = 'fast': expected an array of shape \(2,\)"),
        ((np.zeros(2), np.zeros(2), np.zeros((2, 1)), np.zeros(2), np.zeros(2)),
         r"step: qd: expected shape \(2,\), got \(2, 1\)"),
    ],
)  # fmt: skip
def test_wrong_inputs_are_one_line_errors(inputs, message):
    """A wrong shape or a non-number names the input and what it must be; the state is kept."""
    algorithm = _make("sagittal")
    before = algorithm.state
    with pytest.raises(InvalidInputError, match=message) as info:
        algorithm.step(*inputs)
    assert "\n" not in str(info.value)
    _assert_same_state(algorithm.state, before)


def test_wrong_scalar_input_is_one_line_error():
    """A scalar input given an array or text is refused with its name."""
    with pytest.raises(InvalidInputError, match="ForcePIController.step: measured"):
        _make("pi").step(np.zeros(2), 2200.0)
    with pytest.raises(InvalidInputError, match="AIVSDEEstimator.step: r = 'x'"):
        _make("aivsde").step("x")


def test_wrong_construction_is_one_line_errors():
    """Gains of another law, non-finite gains, a bad period or a θ(0) of the wrong size."""
    knee = make_knee_adaptive_params(LEG.parameters.knee_actuator)
    sagittal = make_sagittal_adaptive_params(LEG.parameters)
    cases = [
        (lambda: ForcePIController(knee, period_s=1e-3), "gains are a KneeAdaptiveParams"),
        (lambda: ForcePIController(make_force_pi_params(0.6, 0.5)._replace(kp=math.nan), 1e-3),
         "ForcePIController gains.kp = nan: must be a finite number >= 0"),
        (lambda: ForcePIController(make_force_pi_params(0.6, 0.5)._replace(ki=math.inf), 1e-3),
         "gains.ki = inf: must be a finite number >= 0"),
        (lambda: SagittalAdaptiveController(
            sagittal._replace(stiffness=np.array([150.0, math.nan])), [0, 0],
            LEG.theta_star(), 1e-3), "gains.stiffness"),
        (lambda: ForcePIController(make_force_pi_params(0.6, 0.5), period_s=0.0), "period_s"),
        (lambda: SagittalAdaptiveController(sagittal, [0, 0], [1.0, 2.0, 3.0], 1e-3),
         "theta0: expected 10 finite values"),
        (lambda: SagittalAdaptiveController(_base_gains(), [0, 0], LEG.theta_star(), 1e-3),
         "theta0: expected 6 finite values"),
        (lambda: SagittalAdaptiveController(sagittal, [0, 0, 0], LEG.theta_star(), 1e-3),
         "q0: expected 2 finite values"),
        (lambda: SagittalAdaptiveController(knee, [0, 0], LEG.theta_star(), 1e-3),
         "gains are a KneeAdaptiveParams, expected a SagittalAdaptiveParams"),
    ]  # fmt: skip
    for build, message in cases:
        with pytest.raises(InvalidInputError, match=message) as info:
            build()
        assert "\n" not in str(info.value)


def test_unbounded_bounds_are_allowed():
    """Infinity is a valid bound (kp_max, output limits of the unsaturated thesis law)."""
    gains = make_force_pi_params(0.6, 0.5, output_limits=None)
    assert math.isinf(gains.kp_max) and math.isinf(gains.output_max)
    assert math.isfinite(ForcePIController(gains, period_s=1e-3).step(2210.0, 2200.0))


def test_arrays_of_another_kind_give_the_float_arrays_results():
    """An int64 array (numba's entry would read its bits as floats), a strided view and a
    float32 array are converted: the same forces as contiguous float64 inputs."""
    q, dq, qd, dqd, ddqd = _sagittal_inputs(3)
    expected = _make("sagittal").step(q, dq, qd, dqd, ddqd)
    strided = np.repeat(qd, 2)[::2]
    for others in [(np.array([0, 0]),), (np.zeros(4)[::2],)]:
        a, b = _make("sagittal"), _make("sagittal")
        np.testing.assert_array_equal(
            a.step(q, dq, strided, dqd, *others), b.step(q, dq, qd, dqd, np.zeros(2))
        )
    np.testing.assert_allclose(
        _make("sagittal").step(q.astype(np.float32), dq, qd, dqd, ddqd), expected, rtol=1e-6
    )


@pytest.mark.parametrize("case", list(CASES))
def test_flat_vectors_hold_gains_and_state_exactly(case):
    """Flattening and rebuilding every law's gains and initial state gives them back."""
    from adaptleg.compiled import FlatLayout, flatten, unflatten

    algorithm = _make(case)
    for value in (algorithm._prepared(CASES[case][0]), algorithm._initial):
        layout = FlatLayout.of(value)
        _assert_same_tree(unflatten(flatten(value, layout), layout), value)


def _assert_same_tree(a, b):
    """Equal classes, field kinds and values, recursing into nested NamedTuples."""
    assert type(a) is type(b)
    if isinstance(a, tuple):
        for x, y in zip(a, b, strict=True):
            _assert_same_tree(x, y)
    elif isinstance(a, np.ndarray):
        assert a.shape == b.shape
        np.testing.assert_array_equal(a, b)
    else:
        assert a == b


def test_gains_that_cannot_be_held_are_one_line_errors():
    """A field of a kind the flat vectors cannot hold (text here) names the field."""
    gains = make_force_pi_params(0.6, 0.5)._replace(kp_slope="steep")
    with pytest.raises(InvalidInputError, match=r"gains.kp_slope = .steep.: must be a finite"):
        ForcePIController(gains, period_s=1e-3)
