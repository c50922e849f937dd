"""The one place that sets how every hot kernel is compiled.

``kernel`` is numba's ``njit`` with:

* ``cache=True``: compiled code is written beside the source, so a second process loads it
  instead of compiling again;
* ``error_model="numpy"``: a float division by zero gives ±inf or NaN, as in C and numpy, instead
  of a per-division check that raises ``ZeroDivisionError`` from deep inside a loop. Non-finite
  values are what the controllers already guard against (``control.nonfinite``), and dropping the
  check makes the closed loops 10–35 % faster (``benchmarks/README.md``).

No ``fastmath``: it would let LLVM reorder floating-point sums, and the loops are checked against
plain C versions to 12 digits.
"""

from __future__ import annotations

import numba
from numba import njit
from numba.extending import overload

from adaptleg.errors import AdaptLegError

COMPILE_OPTIONS = {"cache": True, "error_model": "numpy"}

# borrowed_arrays.py and direct_call.py use numba's internals (array structs, compiled entry
# points), which change between releases: only the releases they were tested with are accepted.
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


def kernel(function=None, **options):
    """Compile ``function`` with the project's options (``@kernel`` or ``@kernel(...)``)."""
    decorator = njit(**{**COMPILE_OPTIONS, **options})
    return decorator if function is None else decorator(function)


def compiled_overload(function):
    """``numba.extending.overload`` of ``function`` with the kernels' error model.

    An overload's implementation is compiled with its own options, numba's defaults unless told:
    a derivative inlined into the RK4 step's overload had its divisions checked again, and the
    sagittal plant's 200 000 steps took 0.113 s instead of 0.096 s.
    """
    return overload(function, jit_options={"error_model": COMPILE_OPTIONS["error_model"]})
