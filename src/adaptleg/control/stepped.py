"""The base of the controller and estimator objects: one compiled step, its gains, state, buffers.

The compiled steps (``*_step``) are pure and double-buffered, which is what the simulator's 10 kHz
loops want and not what a caller holding results wants: an array a step returns is a buffer the
step after next overwrites (docs/design.md, section 4). A ``SteppedAlgorithm`` owns everything a
step needs — a private copy of the gains, the state, the spare state, the period — and its
subclasses' ``step`` methods return values the caller owns. It holds gains and state as flat
float64 vectors (``adaptleg.compiled.flatten``) and calls the compiled step through a wrapper
that rebuilds them as views inside compiled code (``adaptleg.compiled.flat_step``), so a step
from Python costs about what converting the measurements costs, not numba's dispatch.

Inputs given in another form than the compiled one (a list, an int, an int array) are converted
on a second try; what cannot be converted, or has the wrong shape, is one ``InvalidInputError``
naming the input and what it must be.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from adaptleg.compiled import FlatLayout, flat_step, flatten, spare_state, unflatten
from adaptleg.config import shown
from adaptleg.control import gain_checks
from adaptleg.errors import InvalidInputError

# A snapshot is what the spare buffer of a double-buffered loop is: the state with fresh arrays.
snapshot = spare_state


class SteppedAlgorithm:
    """One controller or estimator: gains, state and buffers of a compiled step.

    Subclasses set ``STEP`` (the compiled step), ``GAINS`` (its gains' class) and ``INPUTS``
    (the names of the measurements between the state and the period, in the step's order), and
    write a ``step`` method with those names that calls ``_advance``.
    """

    STEP: Any  # a class's, or an instance's for an object of any registered law
    GAINS: type
    INPUTS: ClassVar[tuple[str, ...]]

    def __init__(self, gains, make_state: Callable[[], Any], period_s: float,
                 example_inputs: tuple) -> None:  # fmt: skip
        """``make_state()`` builds the initial state (called once the gains are checked)."""
        self._check_gains_class(gains)
        # The rules make_*_params applied, again: gains may have changed since (``._replace``).
        gains = gain_checks.checked(gains, f"{type(self).__name__} gains.")
        self._period_s = gain_checks.positive("period_s", period_s)
        # The object's own copy (a caller's later edit can't reach it), prepared for the period.
        prepared = self._prepared(copy.deepcopy(gains))
        initial_state = make_state()
        self._initial = snapshot(initial_state)
        self._shapes = tuple(np.shape(v) if isinstance(v, np.ndarray) else None
                             for v in example_inputs)  # fmt: skip
        try:
            self._gains_layout = gains_layout = FlatLayout.of(prepared, "gains")
            self._layout = FlatLayout.of(initial_state, "state")
        except TypeError as error:
            raise InvalidInputError(f"{type(self).__name__}: {error}") from None
        self._leaves = self._layout.leaves()
        self._check_finite_state(initial_state)
        self._fault_offset = self._leaves["fault_count"].offset
        array_output = isinstance(self._probe(prepared, example_inputs), np.ndarray)
        self._gains_vector = flatten(prepared, gains_layout)
        self._gains = unflatten(self._gains_vector, gains_layout)
        self.reset()
        self._call = flat_step(self.STEP, gains_layout, self._layout, example_inputs,
                               array_output)  # fmt: skip

    def _check_finite_state(self, state) -> None:
        """One line naming the first field of the initial state that is not finite (a NaN there
        would be stepped on as a value: the fault counter sees only the inputs)."""
        vector = flatten(state, self._layout)
        if np.all(np.isfinite(vector)):
            return
        for name, leaf in self._leaves.items():
            value = leaf.read(vector)
            if not np.all(np.isfinite(value)):
                raise InvalidInputError(f"{type(self).__name__}: the initial state's {name} = "
                                        f"{shown(value)}: not finite (allowed: "
                                        "finite values)")  # fmt: skip
        raise InvalidInputError(f"{type(self).__name__}: the initial state is not finite "
                                "(allowed: finite values)")

    def _check_gains_class(self, gains) -> None:
        """One line when ``gains`` are not of the class the step takes (``GAINS``)."""
        if type(gains) is not self.GAINS:
            raise InvalidInputError(
                f"{type(self).__name__}: gains are a {type(gains).__name__}, expected a "
                f"{self.GAINS.__name__} (make one with its make_*_params)"
            )

    def _probe(self, gains, example_inputs: tuple):
        """The output of one step on copies of the initial state (to know its kind)."""
        state = snapshot(self._initial)
        output, _ = self.STEP(gains, state, *example_inputs, self._period_s, snapshot(state))
        return output

    def _prepared(self, gains):
        """The gains as the step runs them (a subclass may precompute for ``period_s``)."""
        return gains

    @property
    def gains(self):
        """A copy of the gains (the object keeps its own)."""
        return copy.deepcopy(self._gains)

    @property
    def period_s(self) -> float:
        """The step's period [s]."""
        return self._period_s

    @property
    def state(self):
        """A snapshot of the state after the last step (arrays are copies)."""
        return unflatten(self._state_vector, self._layout)

    def read(self, name: str, before: bool = False) -> Any:
        """One field of the state after the last step — or, ``before=True``, of the state that
        step started from — read in place (a number, or a new array): what a loop logs at every
        sample, without building the whole snapshot."""
        try:
            leaf = self._leaves[name]
        except KeyError:
            raise InvalidInputError(
                f"{type(self).__name__}.read({name!r}): not a field of its state "
                f"(allowed: {', '.join(self._leaves)})"
            ) from None
        # After a step the buffers are swapped: the spare holds the state it started from.
        return leaf.read(self._spare_vector if before else self._state_vector)

    @property
    def fault_count(self) -> int:
        """Consecutive steps with non-finite input (0 after a good one)."""
        return int(self._state_vector[self._fault_offset])

    def reset(self) -> None:
        """Back to the initial state."""
        self._state_vector = flatten(self._initial, self._layout)
        self._spare_vector = self._state_vector.copy()

    def _advance(self, inputs: tuple):
        """One compiled step on ``inputs``: its output (a new array for array outputs)."""
        state, spare = self._state_vector, self._spare_vector
        try:
            output = self._call(self._gains_vector, state, spare, *inputs, self._period_s)
        except (AttributeError, TypeError, ValueError):
            converted = self._converted(inputs)
            output = self._call(self._gains_vector, state, spare, *converted, self._period_s)
        self._state_vector, self._spare_vector = spare, state
        return output

    def _converted(self, inputs: tuple) -> tuple:
        """``inputs`` in the compiled form, or one line naming the first that cannot be."""
        if len(inputs) != len(self.INPUTS):
            raise InvalidInputError(
                f"{type(self).__name__}.step: expected {len(self.INPUTS)} inputs "
                f"({', '.join(self.INPUTS)}), got {len(inputs)}"
            )
        return tuple(
            self._converted_one(name, value, shape)
            for name, value, shape in zip(self.INPUTS, inputs, self._shapes, strict=True)
        )

    def _converted_one(self, name: str, value, shape):
        where = f"{type(self).__name__}.step: {name}"
        if value is None:  # numpy would make it NaN: a fault, not the mistake it is
            wanted = "a number" if shape is None else f"an array of shape {shape}"
            raise InvalidInputError(f"{where} = None: expected {wanted}")
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            wanted = "a number" if shape is None else f"an array of shape {shape}"
            raise InvalidInputError(f"{where} = {shown(value)}: expected "
                                    f"{wanted}") from None  # fmt: skip
        if shape is None:
            if array.shape != ():
                raise InvalidInputError(f"{where}: expected a number, got shape {array.shape}")
            return float(array)
        if array.shape != shape:
            raise InvalidInputError(f"{where}: expected shape {shape}, got {array.shape}")
        return np.ascontiguousarray(array)
