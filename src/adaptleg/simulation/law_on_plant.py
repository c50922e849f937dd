"""A closed-loop template compiled for a law and a plant: the one plumbing of the loops that run
on either physics (``knee_loop``, ``sagittal_loop``).

A loop template names three functions it does not define: the law's step and logged values
(``control.joint_laws.JointLaw``) and the plant's step. ``LawOnPlantLoops`` compiles it for each
pair it meets, once (``compiled.Specializations``); the plant's step is given by the module
attribute that holds it (``compiled.ByName``): adaptleg's RK4 of its own equations, or MuJoCo's
``mj_step`` (``mujoco_plant``), which numba inlines into the loop like the law.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from adaptleg.compiled import ByName, Specializations
from adaptleg.control.joint_laws import JointLaw


class LawOnPlant(NamedTuple):
    """What a loop is compiled for: the law's step, logged values and (a knee law's) reference
    between samples, the plant's step."""

    step: Any
    logged_into: Any
    reference_between: Any
    plant_step: ByName


class LawOnPlantLoops:
    """``template`` compiled per law and plant: ``of(law, plant)``, with ``native_step`` for a
    plant of adaptleg's class ``native``, ``mujoco_step`` for MuJoCo's."""

    def __init__(self, template, native: type, native_step: ByName, mujoco_step: ByName,
                 reference_between: bool = False) -> None:  # fmt: skip
        """``reference_between``: the template calls the law's ``law_reference_between`` too."""
        names = {"law_step": "step", "law_logged_into": "logged_into", "plant_step": "plant_step"}
        if reference_between:
            names["law_reference_between"] = "reference_between"
        self.loops = Specializations(template, **names)
        self.native, self.native_step, self.mujoco_step = native, native_step, mujoco_step
        self.reference_between = reference_between

    def of(self, law: JointLaw, plant) -> Any:
        """The template compiled for ``law`` on ``plant`` (adaptleg's or MuJoCo's)."""
        step = self.native_step if isinstance(plant, self.native) else self.mujoco_step
        between = law.reference_between if self.reference_between else None
        return self.loops.of(LawOnPlant(law.step, law.logged_into, between, step))

    def kernels(self) -> list:
        """The loops compiled so far."""
        return self.loops.kernels()
