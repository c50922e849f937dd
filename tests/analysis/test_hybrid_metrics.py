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
