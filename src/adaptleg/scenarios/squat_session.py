"""A session of squats, one trial per payload in turn (20 → 45 → 70 lb by default), as a lab runs
them: ``knee.theta0 = "carried"`` starts each trial's adaptation where the previous trial's
ended (the first from ``initial.theta``); ``cad`` and ``payload`` start each trial as a single
squat does (docs/design.md D23).

The run is the trials one after another: their signals end to end in time (each trial's from
the end of the last, with ``trial`` and ``payload_lb`` columns), each trial's metrics under
``trial_N.`` and the session's own: ``session.knee.max_abs_position_error_each`` [deg], one per
trial, and the divergence of the first trial that diverged (a session stops there).
"""

from __future__ import annotations

import numpy as np

from adaptleg.control.knee_variants import KNEE_CONTROLLERS
from adaptleg.errors import ConfigurationError
from adaptleg.scenarios.hybrid_experiments import SQUAT, run_hybrid
from adaptleg.scenarios.hybrid_setup import HYBRID_EFFECTS, hybrid_setup_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.simulation.run import Metric, Run

SESSION = {**SQUAT, "session.payloads_lb": [20.0, 45.0, 70.0], "knee.theta0": "carried"}
PROTOCOLS = ("carried", "cad", "payload")
MAX_TRIALS = 10


def _trial_configs(config: dict) -> list[dict]:
    """Each trial's squat configuration (for ``carried``, the first trial's start; the others'
    come from the trial before), every one checked before any runs."""
    payloads, protocol = config["session.payloads_lb"], config["knee.theta0"]
    if (not isinstance(payloads, list) or not 1 <= len(payloads) <= MAX_TRIALS
            or any(isinstance(p, bool) or not isinstance(p, (int, float)) for p in payloads)):
        raise ConfigurationError(f"session.payloads_lb = {payloads!r} (allowed: a list of 1 to "
                                 f"{MAX_TRIALS} payloads in lb, each 0 to 80)")  # fmt: skip
    if protocol not in PROTOCOLS:
        raise ConfigurationError(f"knee.theta0 = {protocol!r} (allowed in a session: "
                                 f"{', '.join(PROTOCOLS)})")  # fmt: skip
    single = "cad" if protocol == "carried" else protocol
    trials = [{**config, "payload_lb": float(lb), "knee.theta0": single} for lb in payloads]
    for trial in trials:
        hybrid_setup_from_config(trial)  # refuses a payload, a gain, … before anything runs
    return trials


def _run_session(config: dict) -> Run:
    runs: list[Run] = []
    for k, trial in enumerate(_trial_configs(config)):
        if k and config["knee.theta0"] == "carried":
            trial = {**trial, "initial.theta": list(runs[-1].metrics["theta_final"].value),
                     "knee.theta0_file": ""}  # (a file starts the first trial only)
        runs.append(run_hybrid("squat", trial))
        if runs[-1].metrics["run.diverged"].value:
            break
    return _session_run(config, runs)


def _session_run(config: dict, runs: list[Run]) -> Run:
    """The trials end to end as one ``Run`` (module docstring)."""
    period = float(runs[0].time_s[1] - runs[0].time_s[0])
    starts = np.cumsum([0.0] + [float(r.time_s[-1]) + period for r in runs[:-1]])
    time_s = np.concatenate([r.time_s + start for r, start in zip(runs, starts, strict=True)])
    signals = {name: np.concatenate([r.signals[name] for r in runs]) for name in runs[0].signals}
    signals["trial"] = np.concatenate([np.full(r.time_s.size, k + 1.0) for k, r in enumerate(runs)])
    signals["payload_lb"] = np.concatenate(
        [np.full(r.time_s.size, r.config["payload_lb"]) for r in runs])  # fmt: skip
    units = {**runs[0].units, "trial": "-", "payload_lb": "lb"}
    metrics = {f"trial_{k + 1}.{key}": metric
               for k, r in enumerate(runs) for key, metric in r.metrics.items()}  # fmt: skip
    errors = [float(r.metrics["knee.max_abs_position_error"].value) for r in runs]
    metrics["session.knee.max_abs_position_error_each"] = Metric(errors, "deg")
    diverged = next((k for k, r in enumerate(runs) if r.metrics["run.diverged"].value), None)
    last = runs[-1 if diverged is None else diverged].metrics
    metrics["run.diverged"] = last["run.diverged"]
    at_s = float(last["run.diverged_at_s"].value) + (0.0 if diverged is None else starts[diverged])
    metrics["run.diverged_at_s"] = Metric(at_s, "s")
    metrics["run.divergence"] = last["run.divergence"]
    return Run("squat-session", time_s, signals, units, config, metrics, runs[0].layout)


register(Scenario(
    "squat-session",
    "squats in turn, one per payload (20 → 45 → 70 lb), θ carried from trial to trial",
    "5.4.3, Figs 5.19-5.33", SESSION, _run_session, (), KNEE_CONTROLLERS,
    lab_effects=HYBRID_EFFECTS,
))  # fmt: skip
