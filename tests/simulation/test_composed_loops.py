"""Composed loops (plant, controller objects, scheduler, declared log) against the fused loops."""

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.errors import ConfigurationError, InvalidInputError
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.knee_plant import FixedShinKnee
from adaptleg.simulation.logger import Column, Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.sagittal_plant import SagittalLegPlant
from adaptleg.simulation.scheduler import Scheduler, Task

ONE_PUSH = {"pushes.starts_s": [0.1], "pushes.directions": ["-x"]}  # 0.1-0.35 s
JOINT_SPACE = {  # scenario: settings that keep the runs short but include what each does
    "knee-sim": {"duration_s": 0.4},
    "sagittal-tracking": {"duration_s": 0.4},
    "sagittal-regulation-push": {"duration_s": 0.6, **ONE_PUSH},
    "sagittal-tracking-push": {"duration_s": 0.6, **ONE_PUSH},
}


def _assert_same_run(fused, composed):
    assert list(fused.signals) == list(composed.signals) and fused.units == composed.units
    np.testing.assert_array_equal(fused.time_s, composed.time_s)
    for name, values in fused.signals.items():
        np.testing.assert_array_equal(values, composed.signals[name], err_msg=name)
    for key, metric in fused.metrics.items():
        assert repr(metric.value) == repr(composed.metrics[key].value), key


@pytest.mark.parametrize("ideal", [True, False], ids=["ideal", "1kHz"])
@pytest.mark.parametrize("name", list(JOINT_SPACE))
def test_composed_engine_reproduces_the_fused_loop_to_the_bit(name, ideal):
    """Every signal and metric of the composed run equals the fused loop's, bit for bit."""
    scenario = get_scenario(name)
    settings = {**JOINT_SPACE[name], "ideal": ideal}
    fused = scenario.run(settings)
    composed = scenario.run({**settings, "engine": "composed"})
    _assert_same_run(fused, composed)
    assert composed.config["engine"] == "composed"


FORCE_RIGS = ("stand-pi-step", "stand-pi-sine", "stand-mrac", "stand-adppi", "inverted-pi",
              "inverted-adppi")  # fmt: skip


@pytest.mark.parametrize("realism", ["ideal", "lab"])
@pytest.mark.parametrize("name", FORCE_RIGS)
def test_composed_force_rigs_reproduce_the_fused_loop_to_the_bit(name, realism):
    """Chapter 4's rigs from components (ForceRig, LoadCellADC, LowPassFilter, the force law):
    every signal and metric equal to the fused loop's, noise included, and with the lab's
    effects (play, clamp, pickup, PWM steps)."""
    scenario = get_scenario(name)
    settings = {"duration_s": 0.8, "metrics_start_s": 0.5, "realism": realism}
    _assert_same_run(scenario.run(settings), scenario.run({**settings, "engine": "composed"}))


HARDWARE = {  # 5.4: short, the push scenario with one push inside the run
    "squat": {"duration_s": 0.4},
    "knee-regulation": {"duration_s": 0.4},
    "knee-regulation-push": {"duration_s": 0.4, "pushes.starts_s": [0.1],
                             "pushes.directions": ["+x"], "pushes.duration_s": 0.2},
    "squat-session": {"duration_s": 0.4, "session.payloads_lb": [20.0, 70.0]},
}  # fmt: skip


@pytest.mark.parametrize("realism", ["ideal", "lab"])
@pytest.mark.parametrize("name", list(HARDWARE))
def test_composed_hardware_loops_reproduce_the_fused_loop_to_the_bit(name, realism):
    """Fig. 5.9's loops from components (encoders, AIVSDE, the knee controller at 100 Hz over
    the PI force loop at 1 kHz, the ankle PID, the drives): every signal and metric equal, in
    the ideal bench and the lab's."""
    scenario = get_scenario(name)
    settings = {**HARDWARE[name], "realism": realism}
    _assert_same_run(scenario.run(settings), scenario.run({**settings, "engine": "composed"}))


CONDITIONED = {"realism": "lab", "conditioning.analog_order": 2,
               "conditioning.analog_cutoff_hz": 700.0, "conditioning.oversampling": 8}


@pytest.mark.parametrize("name", ["stand-mrac", "inverted-adppi", "squat"])
def test_a_conditioned_load_cell_reads_alike_in_the_fused_and_composed_loops(name):
    """The analog filter and the oversampled conversions (``signal_conditioning``) in both
    loops: every signal and metric equal, the filter's state and every conversion's noise."""
    settings = {**(HARDWARE.get(name) or {"duration_s": 0.8, "metrics_start_s": 0.5}),
                **CONDITIONED}  # fmt: skip
    scenario = get_scenario(name)
    fused = scenario.run(settings)
    _assert_same_run(fused, scenario.run({**settings, "engine": "composed"}))
    plain = scenario.run({**settings, "conditioning.analog_order": 0,
                          "conditioning.oversampling": 1})  # fmt: skip
    counts = "current_knee_a" if name == "squat" else "measured_counts"
    assert not np.array_equal(fused.signals[counts], plain.signals[counts])  # it did condition


URDF = {  # legs from a URDF (the urdf extra): the n-joint law with strut forces
    "urdf-tracking": {"duration_s": 0.1, "plant.variation_percent": 30.0},
    "urdf-squat": {"duration_s": 0.1},
    "urdf-sagittal-tracking": {"duration_s": 0.1, "ideal": False},
}


@pytest.mark.parametrize("name", list(URDF))
def test_composed_urdf_loops_reproduce_the_fused_loop_to_the_bit(name):
    """The URDF plant, the n-joint controller object and the strut allocation under the
    scheduler: every signal and metric equal to the fused loop's."""
    pytest.importorskip("pinocchio")
    pytest.importorskip("casadi")
    scenario = get_scenario(name)
    settings = URDF[name]
    _assert_same_run(scenario.run(settings), scenario.run({**settings, "engine": "composed"}))


def test_every_scenario_has_both_engines():
    """The equivalence tests above cover every registered scenario."""
    from adaptleg.scenarios import scenario_names

    covered = set(JOINT_SPACE) | set(FORCE_RIGS) | set(HARDWARE) | set(URDF)
    assert covered == set(scenario_names())
    assert all(get_scenario(n).defaults["engine"] == "compiled" for n in covered)


@pytest.mark.parametrize("controller", ["adaptive-base", "computed-torque"])
def test_composed_engine_runs_the_variants_alike(controller):
    """A reduced law (θ logged as P·θ_p) and a fixed model give the fused loop's signals too."""
    scenario = get_scenario("sagittal-tracking")
    settings = {"duration_s": 0.3, "ideal": False, "controller": controller}
    _assert_same_run(scenario.run(settings), scenario.run({**settings, "engine": "composed"}))


def test_unknown_engine_is_one_line():
    """engine takes compiled or composed."""
    allowed = r"engine = 'fast' \(allowed: compiled, composed\)"
    with pytest.raises(ConfigurationError, match=allowed):
        get_scenario("knee-sim").run({"engine": "fast", "duration_s": 0.1})


def _leg_plant(dt_s=1e-3):
    leg = SagittalLeg.thor()
    return Plant(SagittalLegPlant(leg.parameters, np.zeros((0, 4))), np.zeros(4), dt_s, 2)


def test_tasks_run_in_order_at_their_periods_and_hold_their_outputs():
    """A 10 ms task and a 2 ms task over a 1 ms plant: run at multiples of their periods, in the
    order given, before the log's row; the actuation holds between runs (zero-order hold)."""
    plant = _leg_plant()
    calls = []
    slow = Task(0.01, lambda t: calls.append(("slow", round(t, 9))))

    def fast(t):
        calls.append(("fast", round(t, 9)))
        plant.actuation = (t, -t)

    log = Logger([Column("held_n", "N", lambda: plant.actuation[0])], period_s=0.001)
    table = Scheduler(plant, [slow, Task(0.002, fast)], log).run(0.02)
    assert calls[:3] == [("slow", 0.0), ("fast", 0.0), ("fast", 0.002)]
    assert [t for what, t in calls if what == "slow"] == [0.0, 0.01, 0.02]
    assert len(table) == 21 and plant.steps == 20
    held = dict(zip(np.round(table[:, 0], 9), table[:, 1], strict=True))
    assert held[0.003] == pytest.approx(0.002) and held[0.004] == pytest.approx(0.004)


def test_a_period_that_does_not_divide_is_refused():
    """3.5 plant steps, or a period <= 0, is one line naming the period."""
    plant = _leg_plant()
    for period, message in ((0.0035, "not a whole number of plant steps"), (0.0, "> 0")):
        with pytest.raises(ConfigurationError, match=message):
            Scheduler(plant, [Task(period, lambda t: None)])
    with pytest.raises(ConfigurationError, match="log period_s"):
        Scheduler(plant, [], Logger([], period_s=0.0015))


def test_a_duration_that_is_not_whole_steps_is_refused():
    """A run of 2.5 plant steps, or of none or less, is one line; the plant has not moved."""
    plant = _leg_plant()
    scheduler = Scheduler(plant, [Task(plant.dt_s, lambda t: None)])
    for duration, message in ((2.5 * plant.dt_s, "not a whole number"), (0.0, "> 0"),
                              (-plant.dt_s, "> 0")):  # fmt: skip
        with pytest.raises(ConfigurationError, match=f"duration_s.*{message}"):
            scheduler.run(duration)
    assert plant.steps == 0


def test_plants_refuse_what_they_cannot_integrate():
    """A state of the wrong size, an unregistered dynamics, a wrong actuation size."""
    leg = SagittalLeg.thor().parameters
    with pytest.raises(InvalidInputError, match="x0: expected 4 finite values"):
        Plant(SagittalLegPlant(leg, np.zeros((0, 4))), np.zeros(2), 1e-3, 2)
    with pytest.raises(InvalidInputError, match="not a registered plant"):
        Plant(leg, np.zeros(4), 1e-3, 2)
    plant = Plant(FixedShinKnee(None, None, 9.81), [0.0, 0.0], 1e-3, 1)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="actuation: expected 1 values, got 2"):
        plant.actuation = (1.0, 2.0)


def test_log_columns_are_declared_once():
    """Two columns of one name, or one called time_s, are refused."""
    for names in (["a", "a"], ["time_s"]):
        with pytest.raises(ConfigurationError, match="unique"):
            Logger([Column(n, "-", lambda: 0.0) for n in names], period_s=1e-3)
