"""Calling a compiled step from Python without numba's per-call type dispatch.

A host loop that steps a controller from Python (a hardware host at 1 kHz, a notebook) calls the
same compiled ``*_step`` functions the simulator runs. Through numba's dispatcher each call first
works out the numba type of every argument, and for NamedTuple gains and states that is most of
the call: ≈ 6.7 µs of a knee-controller step, where the compiled code itself takes ≈ 0.1 µs.

``direct_step(step, *example_args)`` resolves the compiled code once, for the argument types of
the example, and returns a callable that goes straight to it. Arrays and numbers of the wrong
kind still raise ``TypeError`` (numba's unboxing checks them); a NamedTuple of another class
would be read field by field as if it were the expected one, so those arguments are checked by
class on every call (a few tens of nanoseconds each).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba.core.registry import CPUDispatcher

from adaptleg.errors import InvalidInputError


def _is_named_tuple(value: Any) -> bool:
    return isinstance(value, tuple) and hasattr(type(value), "_fields")


def direct_step(step: CPUDispatcher, *example_args: Any) -> Callable[..., Any]:
    """The compiled ``step`` for the argument types of ``example_args``, called directly.

    Args:
        step: A compiled (``@kernel``) step function, e.g. ``knee_adaptive_step``.
        example_args: Arguments of the types every later call will pass (compiled or loaded from
            the cache now, if not already).

    Returns:
        ``call(*args)``: the same results as ``step(*args)``. It raises ``InvalidInputError`` when
        a NamedTuple argument is not of the example's class, and numba's ``TypeError`` when an
        array or number is of the wrong kind.
    """
    if not isinstance(step, CPUDispatcher):
        raise InvalidInputError(f"direct_step: {step!r} is not a compiled step function")
    types = tuple(step.typeof_pyval(a) for a in example_args)
    step.compile(types)
    entry = step.overloads[types].entry_point
    checked = tuple((i, type(a)) for i, a in enumerate(example_args) if _is_named_tuple(a))
    count = len(example_args)
    name = step.__name__

    def call(*args):
        if len(args) != count:
            raise InvalidInputError(f"{name}: expected {count} arguments, got {len(args)}")
        for i, cls in checked:
            if type(args[i]) is not cls:
                raise InvalidInputError(
                    f"{name}: argument {i + 1} is a {type(args[i]).__name__}, "
                    f"expected {cls.__name__}"
                )
        return entry(*args)

    call.__doc__ = f"{name} for fixed argument types, without per-call type dispatch."
    return call
