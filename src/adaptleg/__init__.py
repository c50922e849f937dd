"""adaptleg: adaptive torque control of robot legs driven by linear ball-screw actuators.

The workflow, in the names this package hands out:

* the leg: ``SagittalLeg`` (its dynamics, regressor and actuator geometry; ``moment_arm``);
* controllers and estimators that own their state: ``SagittalAdaptiveController``,
  ``KneeAdaptiveController`` (and ``SagittalLawController``, ``KneeLawController`` of any
  registered law), ``ForcePIController``, ``ForceMRACController``,
  ``ForceADPPIController``, ``AnklePIDController``, ``AIVSDEEstimator``, ``LowPassFilter``;
* plants and the loop around them: ``Plant`` (state, held actuation, RK4) over a registered
  plant (``FixedShinKnee``, ``SagittalLegPlant``, ``ForceRig``, ``HybridPlant``),
  ``Scheduler`` and its ``Task`` (each at its own period), ``Logger`` of declared ``Column``;
* the thesis's simulations and experiments: ``scenario_names()`` lists them, ``run(name, ...)``
  runs one and returns a ``Run`` (signals, metrics, configuration; ``Run.save(directory)``);
  ``hybrid_setup(name, ...)`` gives the start of a 5.4 experiment to compose a loop from.

Importing is light: the leg, controllers, scenarios and runs are imported when first used.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from adaptleg.errors import AdaptLegError, ConfigurationError, InvalidInputError, ParameterFileError

if TYPE_CHECKING:  # what type checkers and editors see of the names imported on first use
    from adaptleg.control.controllers import (
        AnklePIDController,
        ForceADPPIController,
        ForceMRACController,
        ForcePIController,
        KneeAdaptiveController,
        KneeLawController,
        SagittalAdaptiveController,
        SagittalLawController,
    )
    from adaptleg.estimation.estimators import AIVSDEEstimator, LowPassFilter
    from adaptleg.models.actuator_geometry import moment_arm_at as moment_arm
    from adaptleg.models.parameter_file import load_leg_description
    from adaptleg.models.parameters import ActuatorGeometry, LegDescription, SagittalParameters
    from adaptleg.models.sagittal_leg import SagittalLeg
    from adaptleg.scenarios.hybrid_setup import HybridSetup
    from adaptleg.simulation.force_rig import ForceRig
    from adaptleg.simulation.hybrid_plant import HybridPlant
    from adaptleg.simulation.knee_plant import FixedShinKnee
    from adaptleg.simulation.logger import Column, Logger
    from adaptleg.simulation.plant import Plant
    from adaptleg.simulation.run import Run
    from adaptleg.simulation.sagittal_plant import SagittalLegPlant
    from adaptleg.simulation.scheduler import Scheduler, Task

__version__ = "0.1.0"

# Name → module (or "module:name" when it is called otherwise there), imported on first access:
# numba and the compiled steps load when used, so ``adaptleg --help`` and a Ctrl-C at start-up
# are immediate.
_LAZY = {
    "SagittalLeg": "adaptleg.models.sagittal_leg",
    "ActuatorGeometry": "adaptleg.models.parameters",
    "LegDescription": "adaptleg.models.parameters",
    "SagittalParameters": "adaptleg.models.parameters",
    "load_leg_description": "adaptleg.models.parameter_file",
    "moment_arm": "adaptleg.models.actuator_geometry:moment_arm_at",
    "SagittalAdaptiveController": "adaptleg.control.controllers",
    "KneeAdaptiveController": "adaptleg.control.controllers",
    "SagittalLawController": "adaptleg.control.controllers",
    "KneeLawController": "adaptleg.control.controllers",
    "ForcePIController": "adaptleg.control.controllers",
    "ForceMRACController": "adaptleg.control.controllers",
    "ForceADPPIController": "adaptleg.control.controllers",
    "AnklePIDController": "adaptleg.control.controllers",
    "AIVSDEEstimator": "adaptleg.estimation.estimators",
    "LowPassFilter": "adaptleg.estimation.estimators",
    "Run": "adaptleg.simulation.run",
    "HybridSetup": "adaptleg.scenarios.hybrid_setup",
    "Plant": "adaptleg.simulation.plant",
    "FixedShinKnee": "adaptleg.simulation.knee_plant",
    "SagittalLegPlant": "adaptleg.simulation.sagittal_plant",
    "ForceRig": "adaptleg.simulation.force_rig",
    "HybridPlant": "adaptleg.simulation.hybrid_plant",
    "Scheduler": "adaptleg.simulation.scheduler",
    "Task": "adaptleg.simulation.scheduler",
    "Logger": "adaptleg.simulation.logger",
    "Column": "adaptleg.simulation.logger",
}


def __dir__() -> list[str]:
    return sorted(__all__)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        module, _, attribute = _LAZY[name].partition(":")
        return getattr(importlib.import_module(module), attribute or name)
    raise AttributeError(f"module 'adaptleg' has no attribute {name!r}")


def scenario_names() -> list[str]:
    """The names of the thesis's scenarios, in the thesis's order (``adaptleg list``).

    (Not ``scenarios()``: that name is the package ``adaptleg.scenarios``, which importing it
    binds here.)"""
    from adaptleg.scenarios import scenario_names

    return scenario_names()


def run(scenario: str, settings: dict[str, Any] | None = None, /, **keys: Any) -> Run:
    """Run the scenario ``scenario`` and return its ``Run`` (nothing is written to disk).

    Args:
        scenario: A name of ``scenario_names()``.
        settings: Overrides of the scenario's defaults, by key (``adaptleg show NAME`` lists
            them), for keys that are not Python names (``{"gains.stiffness": [100, 40]}``).
        keys: Overrides whose keys are Python names (``payload_lb=45``).

    Raises:
        ConfigurationError: An unknown scenario or key, or a value of the wrong type (one line).
    """
    from adaptleg.scenarios import get_scenario

    return get_scenario(scenario).run({**(settings or {}), **keys})


def hybrid_setup(
    scenario: str = "knee-regulation", settings: dict[str, Any] | None = None, /, **keys: Any
) -> HybridSetup:
    """Fig. 5.9's leg as a 5.4 scenario starts it: the ``HybridPlant`` and its start in static
    equilibrium, every loop's gains, the controllers' initial states, the desired knee angle —
    what a loop of your own composes (docs/library.md, "Composing a closed loop").

    Args:
        scenario: ``knee-regulation``, ``knee-regulation-push`` or ``squat``.
        settings, keys: Overrides of its configuration, as for ``run``.

    Raises:
        ConfigurationError: Another scenario, an unknown key or a value it refuses (one line).
    """
    from adaptleg.config import resolve_config
    from adaptleg.scenarios import get_scenario
    from adaptleg.scenarios.hybrid_experiments import HYBRID_SCENARIOS
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config

    if scenario not in HYBRID_SCENARIOS:
        raise ConfigurationError(
            f"hybrid_setup: {scenario!r} is not a scenario of Fig. 5.9's leg "
            f"(allowed: {', '.join(HYBRID_SCENARIOS)})"
        )
    defaults = get_scenario(scenario).defaults
    return hybrid_setup_from_config(resolve_config(defaults, {**(settings or {}), **keys}))


__all__ = [
    "AIVSDEEstimator",
    "ActuatorGeometry",
    "AdaptLegError",
    "AnklePIDController",
    "Column",
    "ConfigurationError",
    "FixedShinKnee",
    "ForceRig",
    "HybridPlant",
    "HybridSetup",
    "Logger",
    "Plant",
    "SagittalLegPlant",
    "Scheduler",
    "Task",
    "ForceADPPIController",
    "ForceMRACController",
    "ForcePIController",
    "InvalidInputError",
    "KneeAdaptiveController",
    "KneeLawController",
    "LegDescription",
    "LowPassFilter",
    "ParameterFileError",
    "Run",
    "SagittalAdaptiveController",
    "SagittalLawController",
    "SagittalLeg",
    "SagittalParameters",
    "hybrid_setup",
    "load_leg_description",
    "moment_arm",
    "run",
    "scenario_names",
    "__version__",
]
