"""Messages to frames and back, by the table of ``messages``."""

from __future__ import annotations

import struct
from typing import NamedTuple

from adaptleg.link import frame
from adaptleg.link.messages import BY_CODE, BY_NAME, Message


class Decoded(NamedTuple):
    """A frame that passed its CRC: the message's name, the sender's sequence, its fields."""

    name: str
    sequence: int
    values: dict[str, float | int]


def _layout(message: Message) -> struct.Struct:
    return struct.Struct("<" + "".join(f.code for f in message.fields))


_LAYOUTS = {m.code: _layout(m) for m in BY_CODE.values()}


def payload(name: str, /, **values: float | int) -> bytes:
    """The payload of message ``name`` with its fields ``values`` (every one, no other)."""
    message = BY_NAME[name]
    wanted = [f.name for f in message.fields]
    if sorted(values) != sorted(wanted):
        raise ValueError(f"{name}: fields {wanted}, given {sorted(values)}")
    return _LAYOUTS[message.code].pack(*(values[n] for n in wanted))


def encode(name: str, sequence: int, /, **values: float | int) -> bytes:
    """The wire bytes of message ``name``: one COBS frame with its delimiter."""
    return frame.encode_frame(BY_NAME[name].code, sequence, payload(name, **values))


def decode_message(kind: int, sequence: int, data: bytes) -> Decoded | str:
    """The message of a frame that passed its CRC, or why there is none: ``unknown_type``,
    ``bad_length``."""
    message = BY_CODE.get(kind)
    if message is None:
        return "unknown_type"
    layout = _LAYOUTS[kind]
    if len(data) != layout.size:
        return "bad_length"
    fields = layout.unpack(data)
    return Decoded(message.name, sequence, {f.name: v for f, v in zip(message.fields, fields)})
