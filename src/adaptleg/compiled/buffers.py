"""Double buffering of controller states whose fields are arrays (see ``adaptleg.control``)."""

from __future__ import annotations

import numpy as np

from adaptleg.compiled.kernel import compiled_overload


def spare_state(state):
    """A copy of ``state`` with fresh arrays: the second buffer of a double-buffered loop.

    A step writes its new state into the spare's arrays and never modifies ``state``; swap the
    two after each step (``state, spare = new_state, state``).
    """
    return type(state)(*(v.copy() if isinstance(v, np.ndarray) else v for v in state))


def buffer_pair(state):
    """Both buffers of a double-buffered compiled loop in one value of ``state``'s type: every
    array field gets a leading axis of 2 (row 0 holds ``state``'s values, row 1 a copy), the
    other fields are kept. ``buffer_of(pair, i)`` is buffer i, made of views.

    Why not two states swapped after each step: numba keeps a swapped NamedTuple of arrays in
    registers and stack slots, all its fields copied at every iteration of the loop (the
    sagittal state has 58), even in iterations without a step. Indexing the pair by an integer
    leaves nothing to copy.
    """
    return type(state)(*(np.stack([v, v]) if isinstance(v, np.ndarray) else v for v in state))


def buffer_of(pair, index):
    """Buffer ``index`` (0 or 1) of a ``buffer_pair``, as views (compiled form below)."""
    raise NotImplementedError("called from compiled code only")


@compiled_overload(buffer_of)
def _buffer_of(pair, index):
    state_class = getattr(pair, "instance_class", None)
    if state_class is None:
        return None
    fields = [
        f"pair[{i}][index]" if hasattr(field_type, "ndim") else f"pair[{i}]"
        for i, field_type in enumerate(pair.types)
    ]
    namespace = {"state_class": state_class}
    source = f"def impl(pair, index):\n    return state_class({', '.join(fields)})\n"
    exec(source, namespace)  # noqa: S102  (from the state's field types)
    return namespace["impl"]
