"""Build and load the firmware's host library (``firmware/``: ``make host``).

The library is built into ``firmware/build/host`` by the firmware's own Makefile (the flags a lab's
build uses: ``-std=c99 -Wall -Wextra -Werror -Wdouble-promotion -Wconversion``) and loaded once per
process. The firmware's sources are part of the repository, not of the installed package: set
``ADAPTLEG_FIRMWARE_DIR`` to use another checkout.
"""

from __future__ import annotations

import ctypes
import fcntl
import functools
import os
import shutil
import subprocess
from pathlib import Path

from adaptleg.errors import AdaptLegError


def firmware_directory() -> Path:
    """The ``firmware/`` directory (``ADAPTLEG_FIRMWARE_DIR``, or the repository's)."""
    given = os.environ.get("ADAPTLEG_FIRMWARE_DIR")
    directory = Path(given) if given else Path(__file__).resolve().parents[3] / "firmware"
    if not (directory / "Makefile").is_file():
        raise AdaptLegError(
            f"{directory}: no firmware sources here (set ADAPTLEG_FIRMWARE_DIR to a checkout's "
            "firmware/ directory)"
        )
    return directory


def make(*targets: str) -> str:
    """``make -s TARGETS`` in the firmware directory, one build at a time across processes (test
    workers); its standard output (the size report of ``target``)."""
    directory = firmware_directory()
    if shutil.which("make") is None or shutil.which(os.environ.get("CC", "cc")) is None:
        raise AdaptLegError(
            "building the firmware needs make and a C compiler (Debian: build-essential)"
        )
    (directory / "build").mkdir(exist_ok=True)
    with open(directory / "build" / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        result = subprocess.run(["make", "-s", "-C", str(directory), *targets],
                                capture_output=True, text=True)  # fmt: skip
    if result.returncode != 0:
        last = (result.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise AdaptLegError(f"the firmware's build ({' '.join(targets)}) failed: {last}")
    return result.stdout


@functools.cache
def host_library() -> ctypes.CDLL:
    """The built and loaded host library (built by ``make host`` when out of date)."""
    make("host")
    return ctypes.CDLL(str(firmware_directory() / "build" / "host" / "libadaptleg_fw.so"))
