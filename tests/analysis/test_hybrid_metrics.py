"""The hybrid runs' metrics (``analysis.hybrid_metrics``) on runs of every length."""

import numpy as np
import pytest

import adaptleg
from adaptleg.analysis.hybrid_metrics import OSCILLATION_CUTOFF_HZ


@pytest.mark.parametrize("duration_s", [0.001, 0.005, 0.3])
def test_a_run_shorter_than_the_cutoffs_period_has_no_oscillation_metric(duration_s):
    """Above 2 Hz there is nothing to measure in a run shorter than 0.5 s (and the filter run
    both ways needs more samples than 5 ms has: it raised): the metrics come without it, every
    other one finite."""
    run = adaptleg.run("squat", duration_s=duration_s)
    assert duration_s < 1.0 / OSCILLATION_CUTOFF_HZ
    assert not any(k.startswith(("knee.position_oscillation", "knee.velocity_oscillation"))
                   for k in run.metrics)  # fmt: skip
    for key in ("knee.max_abs_position_error", "ankle.max_abs_position_error", "force.rms_error"):
        assert np.isfinite(run.metrics[key].value), key


def test_a_run_of_a_cutoffs_period_has_it():
    run = adaptleg.run("squat", duration_s=0.5)
    assert np.isfinite(run.metrics["knee.position_oscillation_p2p"].value)


def test_the_adapted_parameters_peak_and_move_as_their_signals_do():
    """θ's final value, peak magnitude and largest move from θ(0) (a fraction of |θ(0)|), each
    against the logged θ signals; a knee pushed off its set point moves θ, a still one less."""
    run = adaptleg.run("knee-regulation-push", duration_s=8.0)
    theta = np.column_stack([run.signals[name] for name in run.layout.theta])
    metrics = {k: np.asarray(run.metrics[k].value)
               for k in ("theta_final", "theta_peak_abs", "theta_largest_change")}
    np.testing.assert_array_equal(metrics["theta_final"], theta[-1])
    np.testing.assert_array_equal(metrics["theta_peak_abs"], np.abs(theta).max(axis=0))
    moved = np.abs(theta - theta[0]).max(axis=0) / np.abs(theta[0])
    np.testing.assert_allclose(metrics["theta_largest_change"], moved, rtol=1e-15)
    assert np.all(metrics["theta_peak_abs"] >= np.abs(theta[0]))
    still = adaptleg.run("knee-regulation", duration_s=8.0).metrics["theta_largest_change"].value
    assert still[2] < metrics["theta_largest_change"][2]  # the pushes move θ3
