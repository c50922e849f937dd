"""The command line (``adaptleg``): parsing, printing, exit codes and Ctrl-C handling.

``main`` (``commands.py``) parses and dispatches; ``sweeps`` and ``hardware`` add their commands;
``exit_codes`` says what each exit status means; ``interrupts`` makes a Ctrl-C one clean stop.
"""

from adaptleg.cli.commands import main

__all__ = ["main"]
