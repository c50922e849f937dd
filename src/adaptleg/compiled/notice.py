"""One line on stderr when numba starts compiling a cached kernel: the first run's long silence
explained ("compiling kernels, first run only"). Later runs load the kernels from the cache and
say nothing; a function numba does not cache (compiled in memory) is not announced."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

MESSAGE = (
    "adaptleg: compiling kernels (first run only, up to a few minutes; cached afterwards — "
    "`adaptleg warmup` compiles them all ahead)"
)


@contextmanager
def compile_notice(stream: TextIO | None = None) -> Iterator[None]:
    """Within the block, announce the first compilation of a cached kernel on ``stream``."""
    from numba.core import event

    class FirstCompile(event.Listener):
        said = False

        def on_start(self, ev) -> None:
            dispatcher = (ev.data or {}).get("dispatcher")
            cached = type(getattr(dispatcher, "_cache", None)).__name__ != "NullCache"
            if not self.said and cached and os.getpid() == parent:
                self.said = True
                print(MESSAGE, file=stream or sys.stderr, flush=True)

        def on_end(self, ev) -> None:
            pass

    parent = os.getpid()  # forked workers stay quiet: the parent speaks for them
    with event.install_listener("numba:compile", FirstCompile()):
        yield
