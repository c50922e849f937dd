"""Calling a compiled step from Python without numba's per-call type dispatch.

A host loop that steps a controller from Python (a hardware host at 1 kHz, a notebook) calls the
same compiled ``*_step`` functions the simulator runs. Through numba's dispatcher each call first
works out the numba type of every argument, and for NamedTuple gains and states that is most of
the call: ≈ 6.7 µs of a knee-controller step, where the compiled code itself takes ≈ 0.1 µs.

``direct_step(step, *example_args)`` resolves the compiled code once, for the argument types of
the example, and returns a callable that goes straight to it. A number of the wrong kind still
raises numba's ``TypeError``; arrays are checked here (see below); a NamedTuple of another class
would be read field by field as if it were the expected one, so those arguments are checked by
class on every call (a few tens of nanoseconds each).

The other half of a call is handing the new state back: numba wraps every array of it in a new
Python array object (4.5 µs of a sagittal step's 6.4). But by the double-buffer convention
(``adaptleg.control``) those arrays *are* the spare's, which Python already holds. So when a
probe call on copies of the example shows that — every array of the new state, and an array
output, is the spare's own — ``direct_step`` compiles a wrapper that returns only the scalars
and rebuilds the state around the spare's arrays in Python. The results have the values of
``step``'s; only the boxing is skipped. That wrapper is compiled when ``direct_step`` is
first called for its kind, and cached on disk like the kernels (``generated_code``; the
sagittal step inlined into it took 7 s to compile in every process before). It runs the step on
borrowed views of its arguments (``adaptleg.borrowed_arrays``), and when the new state's scalars
equal the spare's the spare itself is the new state. What is left of a sagittal call (≈ 1.7 µs)
is mostly numba unboxing its 27 arrays (≈ 1.3 µs for a compiled function that does nothing).

Array arguments given directly (measurements such as q, not the arrays inside gains and
states) are checked on every call to have the example's shape: numba's unboxing checks kind and
dtype but not shape, and a q of shape (3,) would silently be read as its first two entries. The
callable is made once per step and argument types, and shared by every later ``direct_step`` of
the same kind (so a second controller object does not compile its wrapper again).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import numpy as np
from numba.core.registry import CPUDispatcher

from adaptleg.borrowed_arrays import borrowed
from adaptleg.control.generated_code import compiled_function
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
        a NamedTuple argument is not of the example's class or an array argument differs from
        the example's in dtype, shape or layout, and numba's ``TypeError`` for a number of the
        wrong kind.
    """
    if not isinstance(step, CPUDispatcher):
        raise InvalidInputError(f"direct_step: {step!r} is not a compiled step function")
    types = tuple(step.typeof_pyval(a) for a in example_args)
    shapes = tuple(
        (i, (a.shape, a.dtype, a.strides if types[i].layout == "C" else None))
        for i, a in enumerate(example_args)
        if isinstance(a, np.ndarray)
    )
    key = (step, types, shapes)
    if key not in _CALLS:
        step.compile(types)
        entry = step.overloads[types].entry_point
        checked = tuple((i, type(a)) for i, a in enumerate(example_args) if _is_named_tuple(a))
        fast = _scalar_return(step, example_args, types, shapes)
        call = _generated_call(step.__name__, len(example_args), checked, shapes, entry, fast)
        call.__doc__ = f"{step.__name__} for fixed argument types, without per-call type dispatch."
        _CALLS[key] = call
    return _CALLS[key]


# (step, argument types, array shapes) -> its direct call: one generated wrapper per kind.
_CALLS: dict[tuple, Callable[..., Any]] = {}


def _class_error(name: str, args: tuple, checked: tuple) -> InvalidInputError:
    """The one-line error for the first NamedTuple argument of the wrong class."""
    i, cls = next((i, cls) for i, cls in checked if type(args[i]) is not cls)
    return InvalidInputError(
        f"{name}: argument {i + 1} is a {type(args[i]).__name__}, expected {cls.__name__}"
    )


def _shape_error(name: str, args: tuple, shapes: tuple) -> InvalidInputError:
    """The one-line error for the first array argument unlike the example's."""
    for i, (shape, dtype, strides) in shapes:
        value = args[i]
        expected = f"a contiguous {dtype} array of shape {shape}"
        if not isinstance(value, np.ndarray):
            return InvalidInputError(
                f"{name}: argument {i + 1} is a {type(value).__name__}, expected {expected}"
            )
        layout_differs = strides is not None and value.strides != strides
        if value.shape != shape or value.dtype is not dtype or layout_differs:
            got = f"a {value.dtype} array of shape {value.shape}, strides {value.strides}"
            return InvalidInputError(f"{name}: argument {i + 1} is {got}, expected {expected}")
    raise AssertionError("no array argument differs from the example")  # pragma: no cover


def _generated_call(name: str, count: int, checked: tuple, shapes: tuple, entry, fast):
    """``call(*args)`` written out for this step: its checks in one expression, the state
    rebuilt inline (a loop over the checks and a separate rebuild function cost a sagittal
    call ≈ 0.2 µs of its 2.6).

    numba's entry point reads any array as the compiled kind (an int64 array's bits as floats,
    a strided or 2-D array as a contiguous vector), so the array arguments are checked here: the
    dtype in Python, shape and strides inside the compiled wrapper when there is one (a
    Python-side check of all four cost a sagittal call ≈ 2 µs on a slow machine).
    """
    namespace = {"entry": entry, "InvalidInputError": InvalidInputError, "name": name,
                 "checked": checked, "class_error": _class_error, "shapes": shapes,
                 "shape_error": _shape_error, "ndarray": np.ndarray}  # fmt: skip
    namespace.update({f"C{i}": cls for i, cls in checked})
    for i, (shape, dtype, strides) in shapes:
        namespace.update({f"S{i}": shape, f"D{i}": dtype, f"T{i}": strides})
    wrong_class = " or ".join(f"type(args[{i}]) is not C{i}" for i, _ in checked) or "False"
    if fast is None:
        unlike = [
            f"type(args[{i}]) is not ndarray or args[{i}].dtype is not D{i} "
            f"or args[{i}].shape != S{i}"
            + (f" or args[{i}].strides != T{i}" if strides is not None else "")
            for i, (_, _, strides) in shapes
        ]
        body = "        return entry(*args)\n"
    else:
        unlike = [f"args[{i}].dtype is not D{i}" for i, _ in shapes]  # the rest: compiled
        body = _rebuild_source(fast, namespace)
    wrong_array = " or ".join(unlike) or "False"
    source = (
        "def call(*args):\n"
        f"    if len(args) != {count}:\n"
        f"        raise InvalidInputError(f'{{name}}: expected {count} arguments, '\n"
        "                                f'got {len(args)}')\n"
        f"    if {wrong_class}:\n"
        "        raise class_error(name, args, checked)\n"
        "    try:\n"
        f"        if {wrong_array}:\n"
        "            raise shape_error(name, args, shapes)\n"
        f"{body}"
        "    except (AttributeError, ValueError):  # not an array; or shape, strides (compiled)\n"
        "        raise shape_error(name, args, shapes) from None\n"
    )
    exec(source, namespace)  # noqa: S102  (generated from field names, nothing from outside)
    return namespace["call"]


def _rebuild_source(fast, namespace: dict) -> str:
    """Lines that call the scalar-returning wrapper and rebuild (output, new state).

    When every scalar field came back equal to the spare's, the new state *is* the spare (same
    arrays, same values; NamedTuples are immutable), so the spare itself is returned: a new
    NamedTuple costs ≈ 0.25 µs, a sagittal step's usual case (``fault_count`` 0) needs none.
    """
    wrapper_entry, spare_index, (cls, arrays, scalars, output_field) = fast
    namespace.update({"wrapper_entry": wrapper_entry, "cls": cls, "new_tuple": tuple.__new__})
    fields = cls._fields  # by index: cheaper than the fields' descriptors
    returned = {f: f"returned[{1 + i}]" for i, f in enumerate(scalars)}
    parts = ", ".join(f"spare[{i}]" if f in arrays else returned[f] for i, f in enumerate(fields))
    unchanged = " and ".join(f"{returned[f]} == spare[{fields.index(f)}]" for f in scalars)
    output = f"spare[{fields.index(output_field)}]" if output_field else "returned[0]"
    lines = ["returned = wrapper_entry(*args)", f"spare = args[{spare_index}]"]
    if unchanged:
        lines += [f"if {unchanged}:", f"    return {output}, spare"]
    lines.append(f"return {output}, new_tuple(cls, ({parts},))")
    return "".join(f"        {line}\n" for line in lines)


def _scalar_return(step: CPUDispatcher, example_args: tuple, types: tuple, shapes: tuple):
    """(wrapper entry, spare's index, state layout) when the new state's arrays are the spare's.

    The probe runs on deep copies, so the caller's arguments are not touched. None when the
    step does not return ``(output, state)`` with that property (then the plain entry is used).
    """
    probe = copy.deepcopy(example_args)
    result = step(*probe)
    if not (isinstance(result, tuple) and len(result) == 2 and _is_named_tuple(result[1])):
        return None
    output, new = result
    cls = type(new)
    arrays = [f for f in cls._fields if isinstance(getattr(new, f), np.ndarray)]
    scalars = [f for f in cls._fields if f not in arrays]
    if not arrays or any(
        not isinstance(getattr(new, f), (bool, int, float, np.number)) for f in scalars
    ):
        return None
    spares = [
        i for i, a in enumerate(probe)
        if type(a) is cls and all(getattr(new, f) is getattr(a, f) for f in arrays)
    ]  # fmt: skip
    if len(spares) != 1:
        return None
    output_field = None
    if isinstance(output, np.ndarray):
        output_field = next((f for f in arrays if getattr(new, f) is output), None)
        if output_field is None:
            return None
    elif not isinstance(output, (bool, int, float, np.number)):
        return None
    wrapper = _compile_wrapper(step, len(example_args), scalars, output_field is None, shapes)
    wrapper.compile(tuple(types))
    wrapper_entry = wrapper.overloads[tuple(types)].entry_point
    return wrapper_entry, spares[0], (cls, arrays, scalars, output_field)


def _compile_wrapper(step, count: int, scalars: list[str], scalar_output: bool, shapes: tuple):
    """A compiled ``(output or 0.0, *scalar fields of the new state)`` of ``step(*args)``; it
    raises ``ValueError`` when an array argument's shape or strides differ from the example's."""
    names = ", ".join(f"a{i}" for i in range(count))
    returned = ["output" if scalar_output else "0.0", *(f"new.{f}" for f in scalars)]
    views = ", ".join(f"views[{i}]" for i in range(count))
    unlike = [
        f"a{i}.shape != S{i}" + (f" or a{i}.strides != T{i}" if strides is not None else "")
        for i, (_, _, strides) in shapes
    ]
    # The step runs on borrowed views (no reference counting); only scalars leave the wrapper.
    source = (
        f"def wrapper({names}):\n"
        f"    if {' or '.join(unlike) or 'False'}:\n"
        "        raise ValueError('an array argument of another shape or layout')\n"
        f"    views = borrowed(({names},))\n"
        f"    output, new = step({views})\n"
        f"    return ({', '.join(returned)},)\n"
    )
    namespace = {"step": step, "borrowed": borrowed}
    for i, (shape, _, strides) in shapes:
        namespace[f"S{i}"] = shape
        if strides is not None:
            namespace[f"T{i}"] = strides
    return compiled_function(source, namespace, "wrapper")
