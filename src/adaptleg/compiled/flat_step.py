"""A compiled step on flat gains and state vectors: what a controller object calls each sample.

``flat_step(step, gains, state, inputs, array_output)`` generates and compiles, once per law
and layout, ``call(G, S, S2, *inputs, period_s) -> output`` that rebuilds the gains from ``G``,
the state from ``S`` and the spare from ``S2`` as views (``adaptleg.compiled.flat``), runs
``step(gains, state, *inputs, period_s, spare)`` (the one signature of every law), writes the
new state into ``S2`` and returns the output — a fresh array when the step returns one. The
caller then swaps ``S`` and ``S2``.

Only the three vectors and the measurements are converted at the boundary, so a sagittal step
costs about what unboxing 8 arrays costs instead of 27, and nothing is boxed on the way back but
the output. The compiled wrapper is generated code, written as a module under the cache
directory and cached by numba like every kernel (``adaptleg.compiled.generated``): the first process
compiles it (≈ 10 s for the sagittal law, whose step it inlines), later ones load it.

Array inputs are checked: the dtype in Python (numba's entry point would read an int64 array's
bits as floats), the shape and strides in the compiled wrapper (it raises ``ValueError``). A
Python list or a string is numba's ``TypeError``. The caller converts and retries, or reports.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numba import typeof

from adaptleg.compiled.borrowed import borrowed
from adaptleg.compiled.flat import FlatLayout, Leaf
from adaptleg.compiled.generated import compiled_function

_FLOAT64 = np.dtype(np.float64)


def flat_step(
    step, gains_layout: FlatLayout, state_layout: FlatLayout, example_inputs: tuple,
    array_output: bool,
) -> Callable[..., Any]:  # fmt: skip
    """``call(G, S, S2, *inputs, period_s)`` for ``step`` and these layouts (memoized)."""
    input_types = tuple(typeof(v) for v in example_inputs)
    shapes = tuple(np.shape(v) if isinstance(v, np.ndarray) else None for v in example_inputs)
    key = (step, gains_layout, state_layout, input_types, shapes, array_output)
    if key not in _CALLS:
        _CALLS[key] = _compiled(step, gains_layout, state_layout, input_types, shapes,
                                array_output)  # fmt: skip
    return _CALLS[key]


# One compiled wrapper per law, layout and input kinds, shared by every object of that kind.
_CALLS: dict[tuple, Callable[..., Any]] = {}


def flat_function(function, layouts: tuple[FlatLayout, ...], example_arguments: tuple):
    """``call(V1, …, Vk, *arguments)`` that runs ``function(value1, …, valuek, *arguments)``
    with each value rebuilt from its flat vector by its layout, in compiled code (memoized): how
    an object runs a law's other kernels (what it logs, its reference between samples) on the
    vectors it holds, without building a NamedTuple in Python. ``function`` must not keep the
    views it is given."""
    argument_types = tuple(typeof(v) for v in example_arguments)
    key = (function, layouts, argument_types)
    if key not in _CALLS:
        _CALLS[key] = _compiled_function_of(function, layouts, argument_types)
    return _CALLS[key]


def _compiled_function_of(function, layouts, argument_types):
    namespace: dict[str, Any] = {"function": function, "borrowed": borrowed}
    vectors = [f"V{i}" for i in range(len(layouts))]
    names = [f"a{i}" for i in range(len(argument_types))]
    lines = [f"def flat({', '.join(vectors + names)}):",
             f"    {', '.join(vectors)}, = borrowed(({', '.join(vectors)},))"]  # fmt: skip
    lines += [f"    v{i} = {_rebuilt(layout, f'V{i}', namespace)}"
              for i, layout in enumerate(layouts)]  # fmt: skip
    values = [f"v{i}" for i in range(len(layouts))]
    lines.append(f"    return function({', '.join(values + names)})")
    compiled: Any = compiled_function("\n".join(lines) + "\n", namespace, "flat")
    vector = typeof(np.zeros(1))
    signature = (*(vector,) * len(layouts), *argument_types)
    compiled.compile(signature)
    return compiled.overloads[signature].entry_point


def _compiled(step, gains_layout, state_layout, input_types, shapes, array_output):
    namespace: dict[str, Any] = {"step": step, "borrowed": borrowed}
    names = [f"a{i}" for i in range(len(input_types))]
    arrays = [(i, shape) for i, shape in enumerate(shapes) if shape is not None]
    unlike = [f"a{i}.shape != SH{i} or a{i}.strides != ST{i}" for i, _ in arrays]
    for i, shape in arrays:
        namespace[f"SH{i}"] = shape
        namespace[f"ST{i}"] = tuple(8 * int(np.prod(shape[k + 1 :], dtype=int))
                                    for k in range(len(shape)))  # fmt: skip
    lines = [
        f"def flat(G, S, S2, {', '.join(names + ['period_s'])}):",
        f"    if {' or '.join(unlike) or 'False'}:",
        "        raise ValueError('an array input of another shape or layout')",
        # Views of borrowed vectors: no reference counting for the 30-odd views (see
        # adaptleg.compiled.borrowed); only the output, a copy, leaves the function.
        "    G, S, S2 = borrowed((G, S, S2))",
        f"    gains = {_rebuilt(gains_layout, 'G', namespace)}",
        f"    state = {_rebuilt(state_layout, 'S', namespace)}",
        f"    spare = {_rebuilt(state_layout, 'S2', namespace)}",
        f"    output, new = step(gains, state, {', '.join([*names, 'period_s'])}, spare)",
    ]
    lines += [f"    {line}" for line in _stored(state_layout, "new", "spare", "S2")]
    lines.append("    return output.copy()" if array_output else "    return output")
    compiled: Any = compiled_function("\n".join(lines) + "\n", namespace, "flat")
    vector = typeof(np.zeros(1))
    signature = (vector, vector, vector, *input_types, typeof(0.0))
    compiled.compile(signature)
    dimensions = [(i, len(shape)) for i, shape in arrays]
    return _checked_call(compiled.overloads[signature].entry_point, len(names), dimensions)


def _rebuilt(layout: FlatLayout, vector: str, namespace: dict) -> str:
    """The expression that builds ``layout``'s NamedTuple as views of ``vector``."""
    # A name from the class's module and name: stable across processes (the generated module is
    # cached by its text), distinct for two classes of one name in two modules.
    where = f"{layout.cls.__module__}.{layout.cls.__qualname__}"
    cls_name = "C_" + "".join(ch if ch.isalnum() else "_" for ch in where)
    namespace[cls_name] = layout.cls
    parts = []
    for entry in layout.fields:
        if isinstance(entry, tuple):
            parts.append(_rebuilt(entry[1], vector, namespace))
            continue
        at = entry.offset
        if entry.kind is None:
            view = f"{vector}[{at}:{at + entry.size}]"
            parts.append(view if len(entry.shape) == 1 else f"{view}.reshape({entry.shape})")
        elif entry.kind is bool:
            parts.append(f"({vector}[{at}] != 0.0)")
        elif entry.kind is int:
            parts.append(f"int({vector}[{at}])")
        else:
            parts.append(f"{vector}[{at}]")
    return f"{cls_name}({', '.join(parts)})"


def _stored(layout: FlatLayout, value: str, spare: str, vector: str) -> list[str]:
    """Statements that write ``value`` (of ``layout``) into ``vector`` (``spare``'s memory)."""
    lines = []
    for entry in layout.fields:
        if isinstance(entry, tuple):
            lines += _stored(entry[1], f"{value}.{entry[0]}", f"{spare}.{entry[0]}", vector)
            continue
        lines += _stored_leaf(entry, f"{value}.{entry.name}", f"{spare}.{entry.name}", vector)
    return lines


def _stored_leaf(leaf: Leaf, field: str, spare_field: str, vector: str) -> list[str]:
    at, end = leaf.offset, leaf.offset + leaf.size
    if leaf.kind is None:
        # By the double-buffer convention the step returns the spare's own arrays, which are
        # the vector's memory already; a law may also return another array (the old state's,
        # to hold a value), which is copied. (Copying a block onto itself would not be free:
        # numba's slice assignment copies overlapping memory through a temporary.)
        target = f"{vector}[{at}:{end}]"
        if len(leaf.shape) > 1:
            target += f".reshape({leaf.shape})"
        return [f"if {field}.ctypes.data != {spare_field}.ctypes.data:",
                f"    {target}[...] = {field}"]  # fmt: skip
    if leaf.kind is bool:
        return [f"{vector}[{at}] = 1.0 if {field} else 0.0"]
    return [f"{vector}[{at}] = {field}"]


def _checked_call(entry, count: int, array_inputs: list[tuple[int, int]]) -> Callable[..., Any]:
    """The entry point behind a dtype and dimension check of the array inputs (numba's entry
    reads a (2, 1) array as a vector, an int64 array's bits as floats): ``TypeError`` when
    unlike. Written out with named parameters: a call through ``*args`` costs more. Without
    array inputs there is nothing to check: the entry point itself."""
    if not array_inputs:
        return entry
    names = ", ".join(["G", "S", "S2", *(f"a{i}" for i in range(count)), "period_s"])
    checks = " or ".join(f"a{i}.dtype is not F or a{i}.ndim != {n}"
                         for i, n in array_inputs) or "False"  # fmt: skip
    source = (
        f"def call({names}):\n"
        f"    if {checks}:\n"
        "        raise TypeError('an array input of another dtype or dimension')\n"
        f"    return entry({names})\n"
    )
    namespace: dict[str, Any] = {"entry": entry, "F": _FLOAT64}
    exec(source, namespace)  # noqa: S102  (generated from indices only)
    return namespace["call"]
