"""One frame of the link: header, payload and CRC-16, COBS-encoded, ended by a zero byte.

    wire  = COBS(body) 0x00
    body  = version u8 | type u8 | sequence u16 | payload | CRC-16 u16   (little-endian)

The CRC is CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, no reflection, no final xor)
over everything before it; COBS (Cheshire & Baker, 1999) removes every zero byte from the body so
that the zero can end a frame: a receiver that joins a stream in the middle, or loses bytes, is in
step again at the next zero.
"""

from __future__ import annotations

PROTOCOL_VERSION = 1
HEADER_BYTES = 4
CRC_BYTES = 2
MAX_PAYLOAD_BYTES = 64
MAX_BODY_BYTES = HEADER_BYTES + MAX_PAYLOAD_BYTES + CRC_BYTES
# COBS adds one byte per 254 and one at the start; the delimiter ends it.
MAX_WIRE_BYTES = MAX_BODY_BYTES + MAX_BODY_BYTES // 254 + 2


def _crc_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
        table.append(crc & 0xFFFF)
    return tuple(table)


CRC_TABLE = _crc_table()  # byte by byte; firmware/generated/al_crc16_table.h is this table


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE of ``data`` (check value: ``crc16(b"123456789") == 0x29B1``)."""
    crc = 0xFFFF
    for byte in data:
        crc = ((crc << 8) & 0xFFFF) ^ CRC_TABLE[(crc >> 8) ^ byte]
    return crc


def cobs_encode(data: bytes) -> bytes:
    """``data`` without zero bytes: each run up to a zero (or 254 bytes) led by its length + 1."""
    out = bytearray()
    block = bytearray()
    for byte in data:
        if byte == 0:
            out.append(len(block) + 1)
            out += block
            block.clear()
            continue
        block.append(byte)
        if len(block) == 254:
            out.append(255)
            out += block
            block.clear()
    out.append(len(block) + 1)
    out += block
    return bytes(out)


def cobs_decode(data: bytes) -> bytes | None:
    """The bytes ``cobs_encode`` was given, or None when ``data`` is not a COBS encoding."""
    out = bytearray()
    i = 0
    while i < len(data):
        code = data[i]
        if code == 0:
            return None
        block = data[i + 1 : i + code]
        if 0 in block or len(block) != code - 1:
            return None
        out += block
        i += code
        if code != 255 and i < len(data):
            out.append(0)
    return bytes(out)


def frame_body(kind: int, sequence: int, payload: bytes) -> bytes:
    """The body of a frame: header, payload, CRC."""
    if len(payload) > MAX_PAYLOAD_BYTES:
        raise ValueError(f"payload of {len(payload)} bytes: at most {MAX_PAYLOAD_BYTES}")
    head = bytes((PROTOCOL_VERSION, kind & 0xFF, sequence & 0xFF, (sequence >> 8) & 0xFF))
    crc = crc16(head + payload)
    return head + payload + bytes((crc & 0xFF, crc >> 8))


def encode_frame(kind: int, sequence: int, payload: bytes) -> bytes:
    """The bytes on the wire: COBS(body) and the delimiter."""
    return cobs_encode(frame_body(kind, sequence, payload)) + b"\x00"


def check_body(body: bytes) -> tuple[int, int, bytes] | str:
    """(type, sequence, payload) of a decoded body, or why it is not a frame: ``"short"``,
    ``"crc"`` (its CRC fails: never executed) or ``"version"``."""
    if len(body) < HEADER_BYTES + CRC_BYTES or len(body) > MAX_BODY_BYTES:
        return "short" if len(body) < HEADER_BYTES + CRC_BYTES else "long"
    if crc16(body[:-2]) != body[-2] | (body[-1] << 8):
        return "crc"
    if body[0] != PROTOCOL_VERSION:
        return "version"
    return body[1], body[2] | (body[3] << 8), bytes(body[HEADER_BYTES:-CRC_BYTES])
