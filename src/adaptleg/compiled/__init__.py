"""The compiled-code machinery: how the laws, plants and loops are compiled and called.

Everything numba-specific beyond ``@kernel`` lives here, so that ``control/``, ``estimation/``
and ``simulation/`` hold laws, plants, objects and loops only (README.md beside this file says
what each piece is for):

* ``kernel``, ``compiled_overload``: the compile options and error model of every kernel;
  ``compiled_entry``: a kernel's compiled code for fixed argument types, called without dispatch;
* ``KernelCache`` (``cache``): the on-disk cache, fresh while every file a kernel reaches is;
* ``borrowed``: non-owning array views for the loops (no reference counting);
* ``spare_state``, ``buffer_pair``, ``buffer_of``, ``store_into``: the double buffers of a state;
  ``copy_arrays_into``: a state's arrays copied into its spare (a law's hold on a fault);
* ``FlatLayout``, ``flatten``, ``unflatten``, ``flat_step``: gains and state as flat vectors, and
  the compiled wrapper through which a controller object steps its law; ``flat_function``: a
  law's other kernels run on those vectors;
* ``compiled_function``, ``cache_directory``: generated code cached like a kernel; ``specialized``:
  a loop template compiled for one law (a compile-time plug-in), ``Specializations`` one per law;
* ``NativeFunction``: a C function a loop takes as an argument; ``library_function``: one it
  calls by its symbol in a shared library;
* ``compile_notice``: one line on stderr when the first compilation starts.
"""

from adaptleg.compiled.borrowed import borrowed
from adaptleg.compiled.buffers import (
    buffer_of,
    buffer_pair,
    copy_arrays_into,
    spare_state,
    store_into,
)
from adaptleg.compiled.cache import KernelCache
from adaptleg.compiled.flat import FlatLayout, Leaf, flatten, unflatten
from adaptleg.compiled.flat_step import flat_function, flat_step
from adaptleg.compiled.generated import (
    ByName,
    Specializations,
    cache_directory,
    compiled_function,
    specialized,
)
from adaptleg.compiled.kernel import SUPPORTED_NUMBA, compiled_entry, compiled_overload, kernel
from adaptleg.compiled.native_function import NativeFunction, library_function
from adaptleg.compiled.notice import compile_notice

__all__ = [
    "SUPPORTED_NUMBA",
    "ByName",
    "Specializations",
    "FlatLayout",
    "KernelCache",
    "Leaf",
    "NativeFunction",
    "borrowed",
    "buffer_of",
    "buffer_pair",
    "cache_directory",
    "compile_notice",
    "compiled_entry",
    "compiled_function",
    "copy_arrays_into",
    "compiled_overload",
    "flat_function",
    "flat_step",
    "flatten",
    "kernel",
    "library_function",
    "spare_state",
    "specialized",
    "store_into",
    "unflatten",
]
