"""Double buffering of law states (the convention: ``adaptleg.control``).

A step writes its new state into a spare's arrays and never modifies the state it is given.
Two ways to hold the two buffers, for two kinds of caller:

* from Python, two states swapped after each step (``spare_state`` makes the second):
  ``out, new = step(..., spare); state, spare = new, state``;
* inside a compiled loop, both buffers in one value (``buffer_pair``) indexed by which one is
  newest: ``out, new = step(gains, buffer_of(pair, newest), ..., buffer_of(pair, 1 - newest));
  store_into(pair, 1 - newest, new); newest = 1 - newest``. numba carries a swapped NamedTuple
  of arrays through a loop as its fields, copied at every iteration (the sagittal state's 58);
  an integer index leaves nothing to copy.
"""

from __future__ import annotations

import numpy as np

from adaptleg.compiled.borrowed import same_data
from adaptleg.compiled.kernel import compiled_overload

NOT_THE_SPARES = (
    "a law's step returned a state whose arrays are not its spare's: write the new state into "
    "the spare's arrays (also to hold one: copy the state's), as every law does"
)


def spare_state(state):
    """A copy of ``state`` with fresh arrays: the second buffer of a double-buffered loop."""
    return type(state)(*(v.copy() if isinstance(v, np.ndarray) else v for v in state))


def buffer_pair(state):
    """Both buffers of a compiled loop in one value of ``state``'s type: every field gets a
    leading axis of 2 (an array field of shape s becomes (2, *s), a scalar field a (2,) array of
    its type); row 0 and row 1 hold ``state``'s values. ``buffer_of(pair, i)`` is buffer i.

    Raises:
        TypeError: ``state`` is not a NamedTuple (every law's state is one).
    """
    if not (isinstance(state, tuple) and hasattr(type(state), "_fields")):
        raise TypeError(
            f"a law's state is a NamedTuple of numbers and float arrays, not a "
            f"{type(state).__name__}"
        )
    return type(state)(*(np.stack([v, v]) if isinstance(v, np.ndarray) else np.array([v, v])
                         for v in state))  # fmt: skip


def buffer_of(pair, index):
    """Buffer ``index`` (0 or 1) of a ``buffer_pair``: its arrays are views of the pair's row,
    its scalars read from it (compiled form below)."""
    raise NotImplementedError("called from compiled code only")


def store_into(pair, index, new):
    """Make buffer ``index`` of ``pair`` hold the state ``new`` that a step made in it: its
    scalars are written; its arrays must be the buffer's own (the convention: a step writes into
    its spare), else ``ValueError`` (why not copy it in: docs/design.md, section 4)."""
    raise NotImplementedError("called from compiled code only")


def copy_arrays_into(state, spare):
    """Copy every array of ``state`` into ``spare``'s arrays, leaving its scalars alone: how a
    law holds on a fault (the spare, which the step returns, then holds the state it was
    given). One form for every law's state (compiled form below, generated from its fields)."""
    for value, into in zip(state, spare, strict=True):
        if isinstance(value, np.ndarray):
            into[...] = value


def _generated(name: str, arguments: str, body: list[str], state_class):
    namespace = {"state_class": state_class, "same_data": same_data,
                 "NOT_THE_SPARES": NOT_THE_SPARES}  # fmt: skip
    source = f"def {name}({arguments}):\n" + "".join(f"    {line}\n" for line in body)
    exec(source, namespace)  # noqa: S102  (from the state's field types)
    return namespace[name]


@compiled_overload(buffer_of)
def _buffer_of(pair, index):
    state_class = getattr(pair, "instance_class", None)
    if state_class is None:
        return None
    fields = ", ".join(f"pair[{i}][index]" for i in range(len(pair.types)))
    return _generated("impl", "pair, index", [f"return state_class({fields})"], state_class)


@compiled_overload(store_into)
def _store_into(pair, index, new):
    state_class = getattr(pair, "instance_class", None)
    if state_class is None:
        return None
    body = []
    for i, field_type in enumerate(pair.types):
        if field_type.ndim == 1:  # a scalar field, paired
            body.append(f"pair[{i}][index] = new[{i}]")
        else:  # by the convention the step returned the spare's own arrays
            body += [f"if not same_data(new[{i}], pair[{i}][index]):",
                     "    raise ValueError(NOT_THE_SPARES)"]  # fmt: skip
    return _generated("impl", "pair, index, new", body or ["pass"], state_class)


@compiled_overload(copy_arrays_into)
def _copy_arrays_into(state, spare):
    state_class = getattr(state, "instance_class", None)
    if state_class is None or getattr(spare, "instance_class", None) is not state_class:
        return None
    arrays = [i for i, field_type in enumerate(state.types) if getattr(field_type, "ndim", 0)]
    body = [f"spare[{i}][...] = state[{i}]" for i in arrays]
    return _generated("impl", "state, spare", body or ["pass"], state_class)
