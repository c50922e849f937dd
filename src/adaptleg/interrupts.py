"""Ctrl-C for the command line: one clean interrupt, never inside an import.

A KeyboardInterrupt raised while Python imports a compiled extension (scipy's, numba's) does not
always arrive as one: it was seen to become ``ImportError: initialization failed``, or to kill
the process by SIGINT after the command had reported the interrupt. So a Ctrl-C that lands
inside an import is held, and delivered (by a short SIGALRM timer) as soon as no import is on the
stack. After the first interrupt SIGINT is ignored, so a second Ctrl-C cannot cut short the
clean-up the first one started (workers stopped, a claimed directory removed).
"""

from __future__ import annotations

import signal
from types import FrameType

_RETRY_S = 0.02
_pending = False


def _inside_import(frame: FrameType | None) -> bool:
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _interrupt(frame: FrameType | None) -> None:
    global _pending
    if _inside_import(frame):
        _pending = True
        signal.setitimer(signal.ITIMER_REAL, _RETRY_S)
        return
    _pending = False
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    _interrupt(frame)


def _on_alarm(signum: int, frame: FrameType | None) -> None:
    if _pending:
        _interrupt(frame)


def install() -> tuple:
    """Install the handlers; returns the previous ones for ``restore``."""
    return signal.signal(signal.SIGINT, _on_sigint), signal.signal(signal.SIGALRM, _on_alarm)


def restore(previous: tuple) -> None:
    """Put the previous handlers back, unless an interrupt happened (then SIGINT stays ignored
    until the process exits)."""
    global _pending
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    _pending = False
    if signal.getsignal(signal.SIGINT) is _on_sigint:
        signal.signal(signal.SIGINT, previous[0])
    signal.signal(signal.SIGALRM, previous[1])
