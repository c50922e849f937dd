"""Output directories written atomically: a run's, a batch's, a sweep's, a comparison's.

Everything is written into a hidden temporary directory beside the target, which is renamed into
place only when complete; on any error it is removed, so a half-written directory never exists.
What a run directory holds is ``Run.save``'s.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from adaptleg.errors import ConfigurationError

DEFAULT_ROOT = Path("runs")


def default_run_directory(scenario: str, root: Path = DEFAULT_ROOT) -> Path:
    """``runs/<scenario>-<YYYYmmdd-HHMMSS>``, with a suffix if that exists already."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    candidate = root / f"{scenario}-{stamp}"
    n = 1
    while candidate.exists():
        n += 1
        candidate = root / f"{scenario}-{stamp}-{n}"
    return candidate


@contextmanager
def atomic_directory(directory: str | Path):
    """Yield a hidden temporary directory beside ``directory``; rename it into place on success,
    remove it on any error, so ``directory`` is either complete or absent.

    Raises:
        ConfigurationError: ``directory`` exists already (nothing is written).
    """
    target = Path(directory)
    if target.exists():
        raise ConfigurationError(f"{target}: exists already (choose another --out)")
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=target.parent))
    try:
        yield partial
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(partial, 0o777 & ~mask)  # mkdtemp makes it private; a run directory is not
        os.rename(partial, target)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
