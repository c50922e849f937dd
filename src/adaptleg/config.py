"""Scenario configurations: flat dotted keys, ``--set KEY=VALUE`` overrides, TOML views.

A scenario declares its defaults as a flat mapping (``"gains.stiffness": [150.0, 50.0]``); an
override's value is read as a TOML value (``duration_s=10``, ``gains.stiffness=[100, 40]``,
``pushes.directions=["+x"]``; a bare word is a string). Its type must match the default's: a
number for a number (an integer is accepted for a float, a whole number for an integer; a seed is
≥ 0), a boolean for a boolean, a list of the same kind of entries for a list. ``adaptleg show``
prints the resolved mapping as nested TOML.
"""

from __future__ import annotations

import difflib
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from adaptleg.errors import AdaptLegError, ConfigurationError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib  # pyright: ignore[reportMissingImports]


def parse_toml(text: str) -> dict:
    """A TOML document: ``tomllib.loads``, where one nested too deeply for its recursive parser
    is a ``TOMLDecodeError`` like any other invalid TOML, not a ``RecursionError``; a leading
    byte-order mark, which editors on Windows write and tomllib calls an "Invalid statement",
    is no content and is skipped. Every TOML the project reads goes through here."""
    try:
        return tomllib.loads(text.removeprefix("\ufeff"))
    except RecursionError:
        raise tomllib.TOMLDecodeError("arrays or tables nested too deeply") from None


def read_command_file(path: Path, format_name: str, what: str, writer: str) -> dict:
    """The TOML document of a file one of adaptleg's commands wrote: its ``format`` must be
    ``format_name`` (``what`` it holds, the ``writer`` command, for the error).

    Raises:
        AdaptLegError: unreadable, not TOML, or of another format (one line).
    """
    try:
        document = parse_toml(path.read_text("utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise AdaptLegError(f"{path}: cannot read the {what} ({error})") from None
    if document.get("format") != format_name:
        raise AdaptLegError(f"{path}: format = {document.get('format')!r} (allowed: "
                            f"{format_name!r}, a file of {writer})")  # fmt: skip
    return document


def parse_value(text: str) -> Any:
    """A TOML value, or the text itself when it is not one (a bare string)."""
    try:
        return parse_toml(f"value = {text}")["value"]
    except tomllib.TOMLDecodeError:
        return text


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a list"
    return type(value).__name__


TOML_INT_MAX = 2**63 - 1  # TOML's integers are 64-bit signed
SHOWN_CHARACTERS = 60  # of a value echoed in an error: its line stays one a person reads


def shown(value: Any) -> str:
    """A value as a user typed it, for an error's line: numpy values and tuples as plain numbers
    and lists (``-1.0``, not ``np.float64(-1.0)``), a masked one as ``masked``, a long one cut
    (with its length)."""
    if value is np.ma.masked:
        return "masked"
    if isinstance(value, (tuple, np.ndarray, np.generic)):
        value = np.asarray(value).tolist()
    text = repr(value)
    if len(text) <= SHOWN_CHARACTERS:
        return text
    return f"{text[:SHOWN_CHARACTERS - 20]}… ({len(text)} characters)"


def _coerce(key: str, value: Any, default: Any) -> Any:
    if isinstance(value, (tuple, np.ndarray, np.generic)):  # from Python: numpy and tuples too
        value = np.asarray(value).tolist()
    expected = _kind(default)
    if _kind(value) != expected:
        raise ConfigurationError(
            f"{key}: got {shown(value)}, expected {expected} like {shown(default)}"
        )
    if isinstance(default, float) and not isinstance(value, bool):
        value = float(value)
        if not math.isfinite(value):
            raise ConfigurationError(f"{key}: got {shown(value)}, expected a finite number")
    if isinstance(default, int) and not isinstance(default, bool):
        # An integer setting (a seed, a switch): 3.0 is 3, 1.5 is an error.
        if not (isinstance(value, int) or (math.isfinite(value) and float(value).is_integer())):
            raise ConfigurationError(
                f"{key}: got {shown(value)}, expected an integer like {shown(default)}"
            )
        value = int(value)
        if key.split(".")[-1] == "seed" and value < 0:
            raise ConfigurationError(f"{key}: got {shown(value)}, expected an integer >= 0")
        if abs(value) > TOML_INT_MAX:  # its config.toml would not be TOML
            raise ConfigurationError(f"{key}: got {shown(value)}, expected an integer of at "
                                     f"most {TOML_INT_MAX} (TOML's 64 bits)")
    if isinstance(default, list) and default and isinstance(value, list):
        item_kind = _kind(default[0])
        for item in value:
            if _kind(item) != item_kind:
                raise ConfigurationError(f"{key}: entry {item!r} is not {item_kind}")
        if isinstance(default[0], float):
            value = [float(v) for v in value]
    return value


def unknown_key_message(key: str, defaults: dict[str, Any]) -> str:
    """One line for a key the configuration does not have: the near ones, or every key."""
    near = difflib.get_close_matches(key, list(defaults), n=3, cutoff=0.6)
    if near:
        return f"unknown key {key!r} (did you mean {' or '.join(repr(k) for k in near)}?)"
    return f"unknown key {key!r} (valid keys: {', '.join(defaults)})"


def resolve_config(
    defaults: dict[str, Any], overrides: list[str] | dict[str, Any]
) -> dict[str, Any]:
    """Defaults with the overrides applied and type-checked.

    Args:
        overrides: ``["KEY=VALUE", ...]`` (as typed on the command line) or a mapping.

    Raises:
        ConfigurationError: A malformed override, an unknown key (the valid keys are listed), or
            a value of the wrong type.
    """
    pairs: dict[str, Any] = {}
    if isinstance(overrides, dict):
        pairs = dict(overrides)
    else:
        for item in overrides:
            key, sep, text = item.partition("=")
            if not sep or not key.strip():
                hint = ""
                if isinstance(defaults.get(item.strip()), bool):
                    hint = f" (e.g. {item.strip()}=true" + (
                        "; or the flag --ideal)" if item.strip() == "ideal" else ")"
                    )
                raise ConfigurationError(f"--set {item!r}: expected KEY=VALUE{hint}")
            pairs[key.strip()] = parse_value(text.strip())
    resolved = dict(defaults)
    for key, value in pairs.items():
        if key not in defaults:
            raise ConfigurationError(unknown_key_message(key, defaults))
        resolved[key] = _coerce(key, value, defaults[key])
    return resolved


def nest(flat: dict[str, Any]) -> dict[str, Any]:
    """``{"a.b": 1}`` → ``{"a": {"b": 1}}`` (top-level keys first, as TOML requires)."""
    nested: dict[str, Any] = {}
    for key, value in sorted(flat.items(), key=lambda kv: ("." in kv[0], kv[0])):
        node = nested
        *parents, leaf = key.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return nested


def flatten(nested: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` → ``{"a.b": 1}``: the inverse of ``nest`` (a saved config.toml read
    back)."""
    flat: dict[str, Any] = {}
    for key, value in nested.items():
        if isinstance(value, dict):
            flat.update(flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def config_toml(flat: dict[str, Any]) -> str:
    """The configuration as TOML text (what ``adaptleg show`` prints and runs save)."""
    return tomli_w.dumps(nest(flat))
