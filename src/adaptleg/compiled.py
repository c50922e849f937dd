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

from numba import njit

COMPILE_OPTIONS = {"cache": True, "error_model": "numpy"}


def kernel(function=None, **options):
    """Compile ``function`` with the project's options (``@kernel`` or ``@kernel(...)``)."""
    decorator = njit(**{**COMPILE_OPTIONS, **options})
    return decorator if function is None else decorator(function)
