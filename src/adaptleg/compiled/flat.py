"""A controller's gains and state as flat float64 vectors: the fast path of the objects.

From Python, most of a compiled step's time is numba turning its arguments into native values:
every array inside the gains and state NamedTuples is unboxed on every call (a sagittal step has
27 of them), and every array of the new state is boxed again. A controller object does not need
NamedTuples at its boundary: it holds its gains and its two state buffers as three flat float64
vectors, and a wrapper compiled for the law rebuilds the NamedTuples *inside* compiled code as
views of those vectors (no copy, no allocation), runs the pure step, and writes the new state
into the spare vector. Only the measurements and the three vectors cross into compiled code.

``FlatLayout.of(value)`` says where each field of a NamedTuple lies in its vector (recursing
into nested NamedTuples); ``flatten`` and ``unflatten`` convert, ``unflatten`` giving fresh
arrays. Fields must be floats, ints, bools or float64 arrays (what every law of the thesis uses);
for anything else ``of`` raises ``TypeError`` naming the field. Ints are held as
float64, exact below 2**53 (a fault count). See docs/design.md, section 4.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

_SCALARS = (float, int, bool)


@dataclass(frozen=True)
class Leaf:
    """One field: a scalar of ``kind`` at ``offset``, or an array of ``shape`` from there, taking
    ``size`` entries (``Leaf.of`` computes it, once)."""

    name: str
    offset: int
    kind: type | None  # float, int or bool for a scalar; None for an array
    shape: tuple[int, ...]
    size: int

    @classmethod
    def of(cls, name: str, offset: int, kind: type | None, shape: tuple[int, ...] = ()) -> Leaf:
        size = 1 if kind is not None else int(np.prod(shape, dtype=int))
        return cls(name, offset, kind, shape, size)

    def read(self, vector: np.ndarray) -> Any:
        """The field's value in ``vector``: a Python scalar of its kind, or a new array."""
        if self.kind is None:
            values = vector[self.offset : self.offset + self.size].copy()
            return values if len(self.shape) == 1 else values.reshape(self.shape)
        if self.kind is bool:
            return bool(vector[self.offset] != 0.0)
        return self.kind(vector[self.offset])


@dataclass(frozen=True)
class FlatLayout:
    """Where the fields of one NamedTuple class lie in a float64 vector."""

    cls: type
    fields: tuple[Leaf | tuple[str, FlatLayout], ...]
    offset: int
    size: int

    @classmethod
    def of(cls, value: Any, path: str = "value", offset: int = 0) -> FlatLayout:
        """The layout of ``value`` (a NamedTuple); ``TypeError`` names a field that cannot be
        flattened (``path`` is how the message calls ``value``)."""
        fields: list[Leaf | tuple[str, FlatLayout]] = []
        at = offset
        for name, field in zip(type(value)._fields, value, strict=True):
            entry = _entry(name, field, f"{path}.{name}", at)
            fields.append(entry)
            at += entry.size if isinstance(entry, Leaf) else entry[1].size
        return cls(type(value), tuple(fields), offset, at - offset)

    def leaf(self, name: str) -> Leaf:
        """The top-level scalar or array field ``name`` (``KeyError`` if there is none)."""
        for entry in self.fields:
            if isinstance(entry, Leaf) and entry.name == name:
                return entry
        raise KeyError(name)

    def leaves(self) -> dict[str, Leaf]:
        """The top-level scalar and array fields by name."""
        return {f.name: f for f in self.fields if isinstance(f, Leaf)}


def _entry(name: str, field: Any, path: str, at: int) -> Leaf | tuple[str, FlatLayout]:
    if type(field) in _SCALARS:
        return Leaf.of(name, at, type(field))
    if isinstance(field, np.floating):
        return Leaf.of(name, at, float)
    if isinstance(field, np.ndarray) and field.dtype == np.float64:
        return Leaf.of(name, at, None, field.shape)
    if isinstance(field, tuple) and hasattr(type(field), "_fields"):
        return (name, FlatLayout.of(field, path, at))
    raise TypeError(
        f"{path} is a {type(field).__name__}: a controller object holds floats, ints, bools, "
        "float64 arrays and NamedTuples of them"
    )


def flatten(value: Any, layout: FlatLayout) -> np.ndarray:
    """``value``'s fields as a new vector (``layout`` from ``FlatLayout.of(value)``, offset 0)."""
    vector = np.zeros(layout.offset + layout.size)
    write(vector, value, layout)
    return vector


def write(vector: np.ndarray, value: Any, layout: FlatLayout) -> None:
    """``value``'s fields written into ``vector`` at ``layout``'s offsets."""
    for entry, field in zip(layout.fields, value, strict=True):
        if isinstance(entry, Leaf):
            vector[entry.offset : entry.offset + entry.size] = np.ravel(field)
        else:
            write(vector, field, entry[1])


def unflatten(vector: np.ndarray, layout: FlatLayout) -> Any:
    """The NamedTuple ``layout`` describes, read from ``vector`` (arrays are copies)."""
    return layout.cls(*(unflatten(vector, entry[1]) if isinstance(entry, tuple)
                        else entry.read(vector) for entry in layout.fields))  # fmt: skip
