"""How every hot kernel is compiled: ``kernel`` and ``compiled_overload``.

``kernel`` is numba's ``njit`` with:

* a cache on disk (``cache.KernelCache``): a second process loads the compiled code instead of
  compiling again, and the cache is fresh only while every source file the kernel reaches is
  unchanged (numba's own cache checks the kernel's file alone);
* ``error_model="numpy"``: a float division by zero gives ±inf or NaN, as in C and numpy, instead
  of a per-division check that raises ``ZeroDivisionError`` from deep inside a loop. Non-finite
  values are what the controllers already guard against (``control.nonfinite``), and the check
  costs the closed loops 10–35 % (``benchmarks/README.md``).

No ``fastmath``: it would let LLVM reorder floating-point sums, and the loops are checked against
plain C versions to 12 digits.
"""

from __future__ import annotations

from typing import Any

import numba
from numba import njit
from numba.extending import overload

from adaptleg.compiled.cache import KernelCache
from adaptleg.errors import AdaptLegError

ERROR_MODEL = "numpy"

# This package uses numba's internals (array structs in ``borrowed``, the cache classes in
# ``cache``, the function-address protocol in ``native_function``), which change between
# releases: only the releases it was tested with are accepted.
SUPPORTED_NUMBA = ((0, 68), (0, 69))  # [lowest, highest) as (major, minor)


def check_numba_version(version: str) -> None:
    """Refuse a numba outside ``SUPPORTED_NUMBA`` with one line that says what to install.

    Raises:
        AdaptLegError: The version is outside the supported range.
    """
    (low_major, low_minor), (high_major, high_minor) = SUPPORTED_NUMBA
    wanted = f"numba>={low_major}.{low_minor},<{high_major}.{high_minor}"
    try:
        major, minor = (int(part) for part in version.split(".")[:2])
    except ValueError:
        major, minor = -1, -1
    if not (low_major, low_minor) <= (major, minor) < (high_major, high_minor):
        raise AdaptLegError(
            f"numba {version} is installed; adaptleg needs {wanted} (it uses numba internals): "
            f"pip install '{wanted}'"
        )


check_numba_version(numba.__version__)


def kernel(function=None, *, cache: bool = True, **options) -> Any:
    """Compile ``function`` with the project's options (``@kernel`` or ``@kernel(...)``);
    ``options`` are numba's (``inline="always"``), ``cache=False`` keeps it in memory."""

    settings: dict[str, Any] = {"error_model": ERROR_MODEL, **options}

    def compile_(function):
        dispatcher = njit(**settings)(function)
        if cache:
            dispatcher._cache = KernelCache(dispatcher.py_func)  # pyright: ignore[reportAttributeAccessIssue]
        return dispatcher

    return compile_ if function is None else compile_(function)


def compiled_overload(function):
    """``numba.extending.overload`` of ``function`` with the kernels' error model (an
    overload's implementation is compiled with its own options, numba's defaults unless told)."""
    return overload(function, jit_options={"error_model": ERROR_MODEL})


def compiled_entry(dispatcher, *example_args):
    """The code ``dispatcher`` compiled for the types of ``example_args``, to call from Python
    without numba's per-call dispatch (typing a NamedTuple argument costs more than most steps
    it calls: benchmarks/README.md).

    The caller passes arguments of exactly those types at every call: nothing is checked (an
    array of another dtype would be read as the compiled one). For arguments a caller owns and
    holds fixed — a plant's parameters, its own state vector — not for a user's inputs.
    """
    signature = tuple(numba.typeof(value) for value in example_args)
    dispatcher.compile(signature)
    return dispatcher.overloads[signature].entry_point

