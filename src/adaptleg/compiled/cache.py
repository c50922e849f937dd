"""numba's on-disk cache, checked against every source file a kernel can reach.

numba checks a cached function against its own source file only. Our loops inline kernels,
constants and NamedTuple classes of other modules (a plant's ``STATE_SIZE``, a law's step), and
after such a module changed numba loaded the loop compiled from the old one (docs/design.md,
"The compile cache"). ``KernelCache`` is numba's ``FunctionCache`` whose freshness stamp covers:

* the kernel's own file and every adaptleg module reachable from it through import statements,
  read from the source (``ast``), so that ``from module import CONSTANT`` counts: a constant
  carries no trace of its module at run time (for a kernel outside adaptleg, the modules beside
  its file count too: a user's laws importing each other);
* in the key of each compiled signature, the files (and their reachable modules) of the
  NamedTuple classes and the compiled functions in that signature: a law registered from a
  user's module, which a loop's overload dispatches on, is part of what the loop compiled.

A stamp is the SHA-256 of those files' contents, so a checkout that only touches modification
times does not recompile, and an edit anywhere a kernel reaches does. The sets are
over-approximations (an import inside a function counts too): at worst a kernel compiles again.
"""

from __future__ import annotations

import ast
import contextlib
import functools
import hashlib
import inspect
import os
import pickle
import sys
from pathlib import Path

from numba.core.caching import FunctionCache, IndexDataCacheFile

PACKAGE = "adaptleg"
PACKAGE_ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def _module_file(module: str, directory: Path | None) -> Path | None:
    """The source file of ``module``: an adaptleg module ("adaptleg.control.force_pi"), or, for
    a file outside the package, a module beside it in ``directory``; None for anything else."""
    parts = module.split(".")
    if parts[0] == PACKAGE:
        base = PACKAGE_ROOT.joinpath(*parts[1:])
    elif directory is not None:
        base = directory.joinpath(*parts)
    else:
        return None
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate.resolve()
    return None


def _package_of(path: Path) -> str | None:
    """The dotted package that ``path`` (a file inside adaptleg) belongs to, for relative
    imports; None outside the package."""
    try:
        relative = path.relative_to(PACKAGE_ROOT)
    except ValueError:
        return None
    return ".".join((PACKAGE, *relative.parent.parts))


@functools.cache
def _imports(path: Path, mtime_ns: int, size: int) -> tuple[Path, ...]:
    """The source files that ``path`` imports directly, read from its syntax tree: adaptleg's
    modules, and for a file outside adaptleg the modules beside it. Memoized on the file's
    stamp."""
    try:
        tree = ast.parse(path.read_bytes(), filename=str(path))
    except (OSError, SyntaxError, ValueError):
        return ()
    package = _package_of(path)
    beside = path.parent if package is None else None  # a user's file: its sibling modules
    modules: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            modules.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                if package is None:
                    continue
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            modules.add(base)
            modules.update(f"{base}.{alias.name}" for alias in node.names)
    # The modules named, not the packages above them: a package's __init__ runs on import, but
    # what a kernel uses of it comes through a name imported from it (then it is named here).
    found = (_module_file(module, beside) for module in modules)
    return tuple(sorted({file for file in found if file is not None}))


def _direct_imports(path: Path) -> tuple[Path, ...]:
    stat = path.stat()
    return _imports(path, stat.st_mtime_ns, stat.st_size)


def reachable_files(path: str | os.PathLike) -> tuple[Path, ...]:
    """``path`` and every source file reachable from it by imports (``_imports``), sorted."""
    start = Path(path).resolve()
    seen = {start}
    pending = [start]
    while pending:
        for found in _direct_imports(pending.pop()):
            if found not in seen:
                seen.add(found)
                pending.append(found)
    return tuple(sorted(seen))


def source_digest(path: str | os.PathLike) -> str:
    """SHA-256 of the contents of ``reachable_files(path)`` (each named relative to the
    package, or by its own path outside it). Memoized on the files' stamps: a file edited while
    a process runs is read again."""
    start = Path(path).resolve()
    known = _DIGESTS.get(start)
    if known is not None and all(_stamp(file) == stamp for file, stamp in known[0]):
        return known[1]
    digest = hashlib.sha256()
    stamps = []
    for file in reachable_files(start):
        try:
            name = str(file.relative_to(PACKAGE_ROOT))
        except ValueError:
            name = str(file)
        stamp = _stamp(file)
        stamps.append((file, stamp))
        digest.update(name.encode() + b"\0")
        digest.update(_content_hash(file, *stamp))
    _DIGESTS[start] = (tuple(stamps), digest.hexdigest())
    return _DIGESTS[start][1]


_DIGESTS: dict[Path, tuple[tuple[tuple[Path, tuple[int, int]], ...], str]] = {}


def _stamp(file: Path) -> tuple[int, int]:
    stat = file.stat()
    return stat.st_mtime_ns, stat.st_size


@functools.cache
def _content_hash(path: Path, mtime_ns: int, size: int) -> bytes:
    """SHA-256 of a file's bytes, memoized on its stamp (a file edited in a run is read again)."""
    return hashlib.sha256(path.read_bytes()).digest()


def _signature_files(types) -> set[str]:
    """The source files of the classes and compiled functions in a signature's types."""
    files: set[str] = set()
    pending = list(types)
    while pending:
        numba_type = pending.pop()
        cls = getattr(numba_type, "instance_class", None)
        if cls is not None:
            module = sys.modules.get(cls.__module__)
            if getattr(module, "__file__", None):
                files.add(module.__file__)  # type: ignore[union-attr]
        dispatcher = getattr(numba_type, "dispatcher", None)
        py_func = getattr(dispatcher, "py_func", None)
        if py_func is not None:
            with contextlib.suppress(TypeError):  # a built-in has no file
                files.add(inspect.getfile(py_func))
        pending.extend(getattr(numba_type, "types", ()) or ())
    return files


class _IndexFile(IndexDataCacheFile):
    """numba's index of a function's compiled overloads, safe against two processes and against
    types that moved.

    * Two processes (a test run's workers) that compile different overloads of one function at
      once: numba names an overload's data file by the first number free in the index it read,
      and saves the index before the data, so both took ``.2`` and one's index entry ended up
      naming the other's machine code, which a later call ran on the wrong argument types (a
      segmentation fault in CI). Here a data file is named by a digest of its overload's key,
      and written before the index names it: a lost index entry (the other writer's index
      saved last) costs a compile, never the wrong code.
    * The index pickles its overloads' signatures, and numba unpickles them before it compares
      the freshness stamp: a NamedTuple class renamed or removed (a law's state merged into
      another's) made every later call of a loop that had compiled for it raise AttributeError
      from inside numba. Such an index is read as empty (stale)."""

    def _load_index(self):
        try:
            return super()._load_index()
        except (AttributeError, ImportError, pickle.UnpicklingError, EOFError, TypeError):
            return {}

    def save(self, key, data):
        base = self._index_name.removesuffix(".nbi")
        name = f"{base}.{hashlib.sha256(pickle.dumps(key)).hexdigest()[:24]}.nbc"
        self._save_data(name, data)
        overloads = self._load_index()  # (as it is now: another process may have added to it)
        overloads[key] = name
        self._save_index(overloads)


class KernelCache(FunctionCache):
    """numba's cache of one function, fresh only while everything it reaches is unchanged."""

    def __init__(self, py_func) -> None:
        super().__init__(py_func)
        stamp = (self._impl.locator.get_source_stamp(), source_digest(inspect.getfile(py_func)))
        self._cache_file = _IndexFile(
            cache_path=self._cache_path, filename_base=self._impl.filename_base,
            source_stamp=stamp,
        )  # fmt: skip

    def save_overload(self, sig, data):
        """Save a compiled overload; a cache that cannot be written (a full disk, a quota, a
        read-only install) costs the next process a compile, and never this run its results."""
        with contextlib.suppress(OSError):
            super().save_overload(sig, data)

    def _index_key(self, sig, codegen):
        files = sorted(_signature_files(getattr(sig, "args", sig)))
        reached = "".join(source_digest(file) for file in files if os.path.exists(file))
        return (*super()._index_key(sig, codegen), hashlib.sha256(reached.encode()).hexdigest())
