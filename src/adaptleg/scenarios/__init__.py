"""Named scenarios: every simulation and experiment of the thesis (importing registers them).

``scenario_names()`` lists them (also ``adaptleg.scenario_names()``), ``get_scenario(name)``
gives one; ``registry.SCENARIOS`` is their ``adaptleg.registry.Registry``.
"""

# Registration order is the thesis's chapter order (3, 4, 5, 6), so the imports stay unsorted.
# isort: off
from adaptleg.scenarios import sagittal_simulations, force_experiments  # noqa: F401
from adaptleg.scenarios import knee_sim, hybrid_experiments, squat_session  # noqa: F401
from adaptleg.scenarios import urdf_simulations  # noqa: F401  (chapter 6's future work)
# isort: on

from adaptleg.scenarios.registry import get_scenario, scenario_names

__all__ = ["get_scenario", "scenario_names"]
