"""The runs a page's figures come from, each made once (``studies.printed_figures``)."""

from __future__ import annotations

from collections.abc import Callable

from adaptleg.errors import InvalidInputError
from adaptleg.scenarios.registry import get_scenario


def _scenario_metrics(scenario: str, overrides: list[str]) -> dict:
    return get_scenario(scenario).run(overrides).metrics


class Runs:
    """Each run's metrics and each comparison, each made once.

    A run is named as a marker names it, ``"squat payload_lb=70"``, or as a tuple of the
    scenario and its overrides (an override with a space in it: a path). ``run(scenario,
    overrides)`` makes a run's metrics (a scenario's run, unless given).
    """

    def __init__(self, run: Callable[[str, list[str]], dict] = _scenario_metrics) -> None:
        self._run = run
        self._metrics: dict[tuple[str, ...], dict] = {}
        self._comparisons: dict[tuple, dict] = {}
        self._computed: dict[str, dict[str, str]] = {}

    def metrics(self, run: str | tuple[str, ...]) -> dict:
        key = tuple(run.split()) if isinstance(run, str) else run
        if key not in self._metrics:
            self._metrics[key] = self._run(key[0], list(key[1:]))
        return self._metrics[key]

    def value(self, run: str | tuple[str, ...], metric: str):
        metrics = self.metrics(run)
        if metric not in metrics:
            raise InvalidInputError(f"{run}: no metric {metric!r} (it has: {', '.join(metrics)})")
        return metrics[metric].value

    def comparison(self, scenario: str, samples: int, seed: int, vary: dict | None = None,
                   fixed: dict | None = None, controllers: list[str] | None = None) -> dict:
        """``studies.controller_comparison``'s sweeps, one per controller, made once; ``vary``
        maps a key to a distribution as ``--vary`` writes it (``"uniform(0, 1)"``)."""
        from adaptleg.studies.controller_comparison import compare_controllers
        from adaptleg.studies.distributions import parse_distribution

        key = (scenario, samples, seed, *sorted((vary or {}).items()),
               *sorted((fixed or {}).items()), tuple(controllers or ()))  # fmt: skip
        if key not in self._comparisons:
            drawn = {k: parse_distribution(k, text) for k, text in (vary or {}).items()}
            self._comparisons[key] = compare_controllers(scenario, samples, seed, controllers,
                                                         drawn, fixed)  # fmt: skip
        return self._comparisons[key]

    def computed(self, name: str, compute: Callable[[], dict[str, str]]) -> dict[str, str]:
        """``compute()``'s printed figures, made once for every marker that names ``name``."""
        if name not in self._computed:
            self._computed[name] = compute()
        return self._computed[name]
