"""Borrowed array views: the 10 kHz loops' controller states without reference counting.

A simulation loop swaps two controller states every step (``state, spare = new, state``). Each
state is a NamedTuple holding numpy arrays, and numba counts references to every array it holds:
each swap and each new state costs atomic increments and decrements that its reference-count
pruning cannot remove across the loop's branches. Measured on the knee controller, those atomic
operations were half of the step (92 ns of which 49 ns were reference counting).

``borrowed(value)`` returns the same value with every array replaced by a view of the same
memory that owns nothing (no meminfo, no parent object), recursing into tuples and NamedTuples;
anything else is returned unchanged. Numba skips reference counting for such views, so the
steps run on them at the speed of plain C.

Rule of use: a borrowed view is valid only while the array it came from is alive, and must not
leave the compiled function that made it. The loops borrow their arguments on entry (the caller
keeps the originals alive for the call) and return only scalars.
"""

from __future__ import annotations

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


def _borrow_array(context, builder, array_type, value):
    source = context.make_array(array_type)(context, builder, value)
    view = context.make_array(array_type)(context, builder)
    view.meminfo = cgutils.get_null_value(view.meminfo.type)
    view.parent = cgutils.get_null_value(view.parent.type)
    view.nitems, view.itemsize, view.data = source.nitems, source.itemsize, source.data
    view.shape, view.strides = source.shape, source.strides
    return view._getvalue()


def _borrow(context, builder, value_type, value):
    if isinstance(value_type, types.Array):
        return _borrow_array(context, builder, value_type, value)
    if isinstance(value_type, types.BaseTuple):
        for i, field_type in enumerate(value_type.types):
            field = builder.extract_value(value, i)
            value = builder.insert_value(value, _borrow(context, builder, field_type, field), i)
        return value
    return value


@intrinsic
def borrowed(typingctx, value):
    """``value`` with every array in it (at any depth of tuples) a non-owning view."""

    def codegen(context, builder, signature, args):
        return _borrow(context, builder, value, args[0])

    return value(value), codegen


@intrinsic
def same_data(typingctx, a, b):
    """Whether arrays ``a`` and ``b`` start at the same address: read from the array structs
    (``a.ctypes.data`` builds a ctypes view whose reference counting cost a loop half its speed)."""
    if not (isinstance(a, types.Array) and isinstance(b, types.Array)):
        return None

    def codegen(context, builder, signature, args):
        left = context.make_array(a)(context, builder, args[0])
        right = context.make_array(b)(context, builder, args[1])
        return builder.icmp_unsigned("==", builder.ptrtoint(left.data, cgutils.intp_t),
                                     builder.ptrtoint(right.data, cgutils.intp_t))

    return types.boolean(a, b), codegen
