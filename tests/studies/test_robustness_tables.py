"""The robustness page's table cells (``studies.robustness_tables``) on sweeps made by hand."""

from __future__ import annotations

from adaptleg.studies import robustness_tables
from adaptleg.studies.sweep import Sweep


def _sweep(errors: list[float | None], payloads: list[float], passed: list[bool | None]) -> Sweep:
    return Sweep("squat", len(errors), 1, {}, {}, [{"payload_lb": p} for p in payloads],
                 [{"knee.max_abs_position_error": e} for e in errors], {}, passed,
                 (("knee.max_abs_position_error", 2.0),))  # fmt: skip


def test_success_counts_the_judged_draws():
    sweep = _sweep([0.1, 3.0, 0.2, 0.3], [20, 80, 30, 40], [True, False, True, None])
    assert robustness_tables._success(sweep) == "66.7 %"


def test_median_and_worst_to_two_digits_a_diverged_draw_is_the_worst():
    assert robustness_tables._median_worst(_sweep([0.1234, 7.58, 0.5], [0] * 3, [True] * 3),
                                           "knee.max_abs_position_error") == "0.5 / 7.6"
    diverged = _sweep([0.1, None, 0.3], [0] * 3, [True, False, True])
    assert robustness_tables._median_worst(diverged, "knee.max_abs_position_error") == "0.2 / inf"


def test_the_failed_draws_payloads_median_and_range():
    sweep = _sweep([3.0, 0.1, 4.0, 5.0], [1.2, 40.0, 2.4, 79.6], [False, True, False, False])
    assert robustness_tables._failed_payloads(sweep) == "2 (1–80)"
    assert robustness_tables._failed_payloads(_sweep([0.1], [20.0], [True])) == "—"
