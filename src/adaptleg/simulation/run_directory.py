"""Output directories written atomically: a run's, a batch's, a sweep's, a comparison's.

Everything is written into a hidden temporary directory beside the target, which is renamed into
place only when complete; on any error it is removed, so a half-written directory never exists.
What a run directory holds is ``Run.save``'s.

A command claims its output directory *before* the work (``claimed_directory``): the name is
created, empty, at once — with ``mkdir``, which fails for the second of two processes asking for
the same name, so two runs started in the same second or with the same ``--out`` never race —
and a place that cannot be written (a path through a regular file, a read-only directory) is
refused before anything runs. The finished directory is then renamed onto the empty claim; if the
work fails or is interrupted, the claim is removed.

A process killed outright (SIGKILL, a power cut) can clean nothing up, so what it leaves says
whose it was: beside a claim, a hidden marker ``.NAME.claim-PID`` names it, and a partial is
``.NAME.partial-PID-…`` (``adaptleg.partial_output``). The next command that claims or writes a
directory beside them removes those of processes that no longer run (an empty claim, its
marker, its partials).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from adaptleg.errors import ConfigurationError, OutputError
from adaptleg.partial_output import clean_after_killed, hidden_name, partial_tag

DEFAULT_ROOT = Path("runs")
_RANDOM_SUFFIX = 8  # what tempfile.mkdtemp appends to a prefix

# Directories this process claimed and has not filled yet: atomic_directory may replace them.
_CLAIMED: set[Path] = set()


def default_run_directory(scenario: str, root: Path = DEFAULT_ROOT) -> Path:
    """``runs/<scenario>-<YYYYmmdd-HHMMSS>``, with a suffix if that exists already (a name
    only: ``claimed_directory(None, scenario)`` claims one without a race)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    candidate = root / f"{scenario}-{stamp}"
    n = 1
    while candidate.exists():
        n += 1
        candidate = root / f"{scenario}-{stamp}-{n}"
    return candidate


def _claim(target: Path) -> bool:
    """Create ``target`` empty; False when it exists already; a one-line error when it cannot
    be created."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        target.mkdir()
    except FileExistsError:
        if target.parent.is_dir():
            return False
        reason = f"{target.parent} is a file"
        raise ConfigurationError(f"{target}: cannot create it ({reason})") from None
    except NotADirectoryError:
        reason = "a part of the path is a file"
        raise ConfigurationError(f"{target}: cannot create it ({reason})") from None
    except OSError as exc:
        raise ConfigurationError(f"{target}: cannot create it ({exc.strerror})") from None
    return True


@contextmanager
def claimed_directory(directory: str | Path | None, default_name: str = "run") -> Iterator[Path]:
    """Claim ``directory`` (or a new ``runs/<default_name>-<time>[-n]``) now, for the block.

    Yields the claimed path; the block writes it with ``atomic_directory`` (``Run.save`` and the
    other writers do). If the block fails or is interrupted, the claim is removed again.

    Raises:
        ConfigurationError: ``directory`` exists already, or cannot be created (one line).
    """
    if directory is not None:  # "a/b/.." is "a": no "b" made on the way to it
        directory = Path(os.path.normpath(directory))
    created = _missing_ancestors(directory if directory is not None else DEFAULT_ROOT / "x")
    clean_after_killed(directory.parent if directory is not None else DEFAULT_ROOT)
    if directory is None:
        target = default_run_directory(default_name)
        while not _claim(target):  # another process took the name since: the next suffix
            target = default_run_directory(default_name)
    else:
        target = Path(directory)
        if not _claim(target):
            raise ConfigurationError(f"{target}: exists already (choose another --out)")
    key = target.resolve()
    _CLAIMED.add(key)
    marker = target.parent / hidden_name(target.name, f"claim-{os.getpid()}")
    try:
        marker.write_text(target.name, encoding="utf-8")
        yield target
    finally:
        _CLAIMED.discard(key)
        marker.unlink(missing_ok=True)  # first: the parents it would keep are removed too
        # the claim, if the block failed or wrote nothing (a written directory is not empty)
        _remove_if_empty(target, created)


def _missing_ancestors(target: Path) -> list[Path]:
    """The parents of ``target`` that do not exist yet, nearest first."""
    return [parent for parent in target.parents if not parent.exists()]


def _remove_if_empty(target: Path, created: list[Path]) -> None:
    """Remove the claim and the parents it created, as long as they are empty."""
    for directory in (target, *created):
        try:
            directory.rmdir()
        except OSError:
            return  # written (complete), or not empty: not ours to remove


@contextmanager
def atomic_directory(directory: str | Path) -> Iterator[Path]:
    """Yield a hidden temporary directory beside ``directory``; rename it into place on success,
    remove it on any error, so ``directory`` is either complete or absent (or, when claimed by
    ``claimed_directory``, complete or still the empty claim).

    Raises:
        ConfigurationError: ``directory`` exists already and is not this process's claim, or
            cannot be created (nothing is written).
    """
    target = Path(os.path.normpath(directory))
    claimed = target.resolve() in _CLAIMED
    if not claimed:
        clean_after_killed(target.parent)
        if target.exists():
            raise ConfigurationError(f"{target}: exists already (choose another --out)")
        if not _claim(target):
            raise ConfigurationError(f"{target}: exists already (choose another --out)")
        target.rmdir()  # checked writable; the rename below creates it
    prefix = hidden_name(target.name, partial_tag(), reserve=_RANDOM_SUFFIX)
    partial = Path(tempfile.mkdtemp(prefix=prefix, dir=target.parent))
    try:
        yield partial
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(partial, 0o777 & ~mask)  # mkdtemp makes it private; a run directory is not
        _rename_into_place(partial, target, claimed)
    except OSError as error:  # a full disk, a quota, a file-size limit: one line, no partial
        shutil.rmtree(partial, ignore_errors=True)
        raise OutputError(target, error) from None
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    if claimed:
        _CLAIMED.discard(target.resolve())


def _rename_into_place(partial: Path, target: Path, claimed: bool) -> None:
    """Rename ``partial`` to ``target``: onto the empty claim, or to a name that must be free
    (a directory that appeared meanwhile is an error, never replaced)."""
    try:
        if not claimed and target.exists():
            raise FileExistsError
        os.rename(partial, target)  # onto an empty directory: replaced (POSIX rename)
    except OSError:
        raise ConfigurationError(
            f"{target}: exists already and is not empty (written by another process?)"
        ) from None
