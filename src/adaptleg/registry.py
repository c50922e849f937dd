"""Named registries: where a controller (or another choice a configuration names) is looked up.

A registry maps names to entries in registration order. Adding a choice is one registration
(``@REGISTRY.register("name")`` on its factory, in its own module if you like); looking up a
name that is not there is one line listing the names that are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from adaptleg.errors import ConfigurationError

T = TypeVar("T")


class Registry(Generic[T]):
    """Entries by name; ``kind`` says what they are in errors (``"sagittal controller"``)."""

    def __init__(self, kind: str, key: str = "controller") -> None:
        self.kind = kind
        self.key = key
        self._entries: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """A decorator that registers its argument under ``name`` (names are unique)."""

        def add(entry: T) -> T:
            if name in self._entries:
                raise ValueError(f"{self.kind} {name!r} registered twice")
            self._entries[name] = entry
            return entry

        return add

    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self._entries)

    def get(self, name: str) -> T:
        """The entry called ``name``, or a one-line error listing the registered names."""
        try:
            return self._entries[name]
        except KeyError:
            raise ConfigurationError(
                f"{self.key}={name!r}: not a {self.kind} (allowed: {', '.join(self._entries)})"
            ) from None
