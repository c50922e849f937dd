"""C functions that compiled loops call: one taken as an argument (a generated leg's kernels),
one bound by its symbol in a shared library (MuJoCo's ``mj_step``).

numba calls a ``WrapperAddressProtocol`` object through the address it reports, read when the
loop runs, so a loop is compiled (and cached) once and runs every leg's generated C kernels.
The arguments are ``double *`` passed as unsigned addresses (``array.ctypes.data``): the same
registers as pointers, and a type numba can cache. A library function is called by its symbol
(``library_function``): its library loaded into the process once, a loop that calls it is
cached like any other.
"""

from __future__ import annotations

import ctypes

import llvmlite.binding
import numba.experimental.function_type  # noqa: F401  (registers WrapperAddressProtocol's type)
from numba.core import types
from numba.core.types import WrapperAddressProtocol

from adaptleg.errors import AdaptLegError


def pointer_signature(count: int):
    """``void(uintp, …)``: a C function of ``count`` ``double *`` as numba sees it."""
    return types.void(*(types.uintp,) * count)


class NativeFunction(WrapperAddressProtocol):
    """The C function ``function`` (a ctypes function of ``count`` ``double *``), callable from
    compiled code with addresses; ``function`` is kept, and with it its library loaded."""

    def __init__(self, function, count: int) -> None:
        self._function = function
        self._signature = pointer_signature(count)
        address = ctypes.cast(function, ctypes.c_void_p).value
        if not address:
            raise AdaptLegError("a generated kernel has no address (the library did not load)")
        self._address = address

    def __wrapper_address__(self) -> int:
        return self._address

    def signature(self):
        return self._signature

    def __call__(self, *addresses: int) -> None:
        self._function(*addresses)


def library_function(library_path: str, symbol: str, count: int):
    """``symbol(void *, …)`` of the shared library at ``library_path``, ``count`` pointers
    passed as integers (their addresses: the same registers on every 64-bit ABI), as a function
    compiled code calls."""
    llvmlite.binding.load_library_permanently(library_path)
    return types.ExternalFunction(symbol, types.void(*(types.intp,) * count))
