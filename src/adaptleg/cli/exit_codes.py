"""The command line's exit codes, and the one line a command ends with when a run diverged.

0 success; 2 an input refused before anything ran; 3 a run that diverged (its results are kept,
docs/design.md D11); 4 a hardware run ended by a board's fault, a lost, lossy or stalled link
(its log is kept), or boards that did not answer or answered wrongly (``errors.HardwareError``);
130 interrupted (128 + SIGINT, what a shell reports for Ctrl-C; 143 for SIGTERM, 129 for SIGHUP:
``cli.interrupts.exit_code``).
"""

from __future__ import annotations

import sys
from pathlib import Path

EXIT_USER_ERROR = 2
EXIT_DIVERGED = 3
EXIT_HARDWARE = 4
EXIT_INTERRUPTED = 130


def diverged_exit(diverged: list, what: str, path: Path) -> int:
    """0, or ``EXIT_DIVERGED`` with one line when any of the runs diverged."""
    count = sum(bool(d) for d in diverged)
    if not count:
        return 0
    print(f"adaptleg: error: {count} of {len(diverged)} {what} diverged (run.diverged in "
          f"{path}); the others are complete", file=sys.stderr)  # fmt: skip
    return EXIT_DIVERGED
