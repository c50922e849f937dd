"""Output written whole or not at all: its hidden partial, and what a killed process left.

Whatever the project writes (a run directory, a table, a model file, a video) is first written
under a hidden name beside its target, ``.NAME.partial-PID-…``, and renamed into place when
complete; on an error it is removed. A process killed outright (SIGKILL, a power cut) can clean
nothing up, so its partials name it: the next writer in that directory removes those of
processes that no longer run (``clean_after_killed``). Hidden names are cut to fit a file
name's 255 bytes, so any name that can be created can be written.

``new_file(path, option)`` is the form for one file; ``simulation.run_directory`` the one for
directories (with their claims).
"""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from adaptleg.errors import AdaptLegError, OutputError

NAME_MAX_BYTES = 255  # a file name's limit on Linux's and macOS's file systems


def hidden_name(name: str, tag: str, reserve: int = 0) -> str:
    """``.NAME.TAG``, NAME cut (at a character) so that it and ``reserve`` more bytes fit."""
    budget = NAME_MAX_BYTES - len(f"..{tag}".encode()) - reserve
    stem = name.encode()[:budget].decode("utf-8", errors="ignore")
    return f".{stem}.{tag}"


def partial_tag() -> str:
    """The tag of this process's partials: ``partial-PID-``."""
    return f"partial-{os.getpid()}-"


def running(pid: int) -> bool:
    """Whether process ``pid`` runs (another user's counts as running)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_after_killed(parent: Path) -> None:
    """Remove what processes killed outright left in ``parent``: their partials (files or
    directories), and their directory claims while empty (``.NAME.claim-PID`` markers)."""
    if not parent.is_dir():
        return
    for entry in parent.glob(".*.partial-*"):
        pid = entry.name.rpartition(".partial-")[2].partition("-")[0]
        if pid.isdigit() and not running(int(pid)):
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)
    for marker in parent.glob(".*.claim-*"):
        pid = marker.name.rpartition(".claim-")[2]
        if not pid.isdigit() or running(int(pid)):
            continue
        with contextlib.suppress(OSError):  # written after all, or gone: no empty claim
            (parent / marker.read_text(encoding="utf-8")).rmdir()  # only while empty
        marker.unlink(missing_ok=True)


@contextlib.contextmanager
def new_file(path: str | Path, option: str) -> Iterator[Path]:
    """Yield the hidden partial of ``path`` (its suffix kept, for writers that read it) to
    write; rename it to ``path`` when the block ends, remove it on any error.

    Raises:
        AdaptLegError: ``path`` exists, or its directory does not (one line naming ``option``),
            before anything is written.
    """
    path = Path(path)
    if path.exists() or path.is_symlink():
        raise AdaptLegError(f"{option} {path}: exists (name a new file)")
    if not path.parent.is_dir():
        raise AdaptLegError(f"{option} {path}: its directory does not exist")
    clean_after_killed(path.parent)
    partial = path.with_name(hidden_name(path.stem, f"{partial_tag()}0{path.suffix}"))
    try:
        yield partial
        if path.exists():
            raise AdaptLegError(f"{option} {path}: appeared while it was written (not replaced)")
        os.replace(partial, path)
    except OSError as error:  # a full disk, a quota, a file-size limit: one line, no partial
        partial.unlink(missing_ok=True)
        raise OutputError(path, error) from None
    except BaseException:
        partial.unlink(missing_ok=True)
        raise
