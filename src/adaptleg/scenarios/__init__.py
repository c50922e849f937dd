"""Named scenarios: every simulation and experiment of the thesis (importing registers them).

``adaptleg.scenarios()`` lists them. Importing this package binds it as the attribute
``adaptleg.scenarios``, where the function of that name stood, so the package itself is made
callable with the same result (a module whose class adds ``__call__``).
"""

import sys
import types

# Registration order is the thesis's chapter order (3, 4, 5, 6), so the imports stay unsorted.
# isort: off
from adaptleg.scenarios import sagittal_simulations, force_experiments  # noqa: F401
from adaptleg.scenarios import knee_sim, hybrid_experiments  # noqa: F401
from adaptleg.scenarios import urdf_simulations  # noqa: F401  (chapter 6's future work)
# isort: on

from adaptleg.scenarios.registry import get_scenario, scenario_names


class _CallablePackage(types.ModuleType):
    def __call__(self) -> list[str]:
        """The names of the thesis's scenarios, in the thesis's order."""
        return scenario_names()


sys.modules[__name__].__class__ = _CallablePackage

__all__ = ["get_scenario", "scenario_names"]
