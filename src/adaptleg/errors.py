"""Exceptions of adaptleg: one root, subclasses that carry their context.

Every error a user can cause (a bad parameter file, an unknown key, a non-finite input) is an
``AdaptLegError`` whose message is one line that says what is wrong and what is allowed. The CLI
prints that line and exits with code 2 (4 for a ``HardwareError``: the input was fine, the
boards were not); nothing deep inside numpy reaches the user.
"""

from __future__ import annotations


class AdaptLegError(Exception):
    """Root of every error adaptleg raises on purpose."""


class ParameterFileError(AdaptLegError):
    """A parameter file that cannot be loaded: unreadable, not TOML, or a field is wrong.

    Attributes:
        path: The file, as given.
        field: Dotted name of the offending field (``"shin.mass_kg"``), or ``None`` for the file.
        problem: What is wrong.
        allowed: What would be accepted.
    """

    def __init__(self, path: str, field: str | None, problem: str, allowed: str = "") -> None:
        self.path = path
        self.field = field
        self.problem = problem
        self.allowed = allowed
        where = f"{path}: {field}" if field else str(path)
        message = f"{where}: {problem}"
        if allowed:
            message += f" (allowed: {allowed})"
        super().__init__(message)


class InvalidInputError(AdaptLegError):
    """An argument of a library call has the wrong shape or a non-finite value."""


class ConfigurationError(AdaptLegError):
    """A simulation or scenario configuration that cannot run: unknown scenario or key, a value
    of the wrong type, or controller periods that do not divide the plant step."""


class HardwareError(AdaptLegError):
    """A board that does not answer, answers wrongly, or reports a fault: not the user's input
    (the command line's exit code 4, as a hardware run that a fault ended)."""


class OutputError(AdaptLegError):
    """A file or run directory that could not be written (a full disk, a quota, a file-size
    limit): nothing of it is left behind."""

    def __init__(self, path, error: OSError) -> None:
        reason = error.strerror or str(error)
        super().__init__(f"{path}: cannot be written ({reason}); nothing of it was left")
