"""The link's framing and messages: the Python codec against the C one (firmware), and fuzzing:
no byte stream crashes either reader, and no frame whose CRC fails is ever returned."""

import ctypes
import random
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adaptleg.firmware.host_library import firmware_directory, host_library
from adaptleg.firmware.message_codec import GENERATED_FILES
from adaptleg.link import codec, frame, protocol_tables
from adaptleg.link.messages import BY_CODE, MESSAGES
from adaptleg.link.stream import FrameReader


class CFrame(ctypes.Structure):
    _fields_ = [("type", ctypes.c_uint8), ("sequence", ctypes.c_uint16),
                ("payload", ctypes.c_uint8 * frame.MAX_PAYLOAD_BYTES),
                ("length", ctypes.c_uint32)]  # fmt: skip


class CFrameReader(ctypes.Structure):
    _fields_ = [("buffer", ctypes.c_uint8 * frame.MAX_WIRE_BYTES),
                *[(n, ctypes.c_uint32) for n in ("used", "overflowed", "frames", "crc_errors",
                                                 "other_errors")]]  # fmt: skip


@pytest.fixture(scope="module")
def lib():
    library = host_library()
    library.al_frame_reader_feed.argtypes = [ctypes.POINTER(CFrameReader), ctypes.c_uint8,
                                             ctypes.POINTER(CFrame)]  # fmt: skip
    library.al_crc16.restype = ctypes.c_uint16
    library.al_message_to_fields.restype = ctypes.c_int
    library.al_message_from_fields.restype = ctypes.c_uint32
    return library


def c_frames(lib, data: bytes):
    """The C reader's frames of ``data`` and its counts (crc, other)."""
    reader, out, got = CFrameReader(), CFrame(), []
    for byte in data:
        if lib.al_frame_reader_feed(ctypes.byref(reader), byte, ctypes.byref(out)):
            got.append((out.type, out.sequence, bytes(out.payload[: out.length])))
    return got, reader.crc_errors


def test_the_checked_in_c_codec_is_the_generators():
    for path, text in GENERATED_FILES.items():
        checked_in = (firmware_directory().parent / path).read_text()
        assert checked_in == text(), f"{path}: python -m adaptleg.firmware.message_codec"


def test_crc_check_value_and_cobs_round_trip(lib):
    assert frame.crc16(b"123456789") == 0x29B1
    buffer = (ctypes.c_uint8 * 9).from_buffer_copy(b"123456789")
    assert lib.al_crc16(buffer, 9) == 0x29B1
    rng = random.Random(1)
    for n in [0, 1, 253, 254, 255, 508, *[rng.randrange(600) for _ in range(200)]]:
        data = bytes(rng.choice([0, 0, 1, 255, rng.randrange(256)]) for _ in range(n))
        encoded = frame.cobs_encode(data)
        assert 0 not in encoded and frame.cobs_decode(encoded) == data
        c_in = (ctypes.c_uint8 * max(n, 1)).from_buffer_copy(data or b"\x00")
        c_out = (ctypes.c_uint8 * (n + n // 254 + 2))()
        written = lib.al_cobs_encode(c_in, n, c_out)
        assert bytes(c_out[:written]) == encoded


def _random_values(message, rng):
    limits = {"B": (0, 255), "H": (0, 65535), "I": (0, 2**32 - 1), "i": (-(2**31), 2**31 - 1)}
    values = {}
    for f in message.fields:
        if f.code == "f":
            values[f.name] = struct.unpack("<f", struct.pack("<f", rng.uniform(-1e6, 1e6)))[0]
        else:
            values[f.name] = rng.randint(*limits[f.code])
    return values


def test_every_message_packed_in_python_unpacks_in_c_and_back(lib):
    """Field by field, on 200 random values of each message: Python's layout is C's."""
    rng = random.Random(2)
    values_out = (ctypes.c_double * max(len(m.fields) for m in MESSAGES))()
    payload_out = (ctypes.c_uint8 * frame.MAX_PAYLOAD_BYTES)()
    for message in MESSAGES:
        if not message.fields:
            continue
        for _ in range(200):
            values = _random_values(message, rng)
            payload = codec.payload(message.name, **values)
            buffer = (ctypes.c_uint8 * len(payload)).from_buffer_copy(payload)
            n = lib.al_message_to_fields(message.code, buffer, len(payload), values_out)
            assert n == len(message.fields)
            assert [values_out[i] for i in range(n)] == [values[f.name] for f in message.fields]
            back = lib.al_message_from_fields(message.code, values_out, payload_out)
            assert bytes(payload_out[:back]) == payload
        short = (ctypes.c_uint8 * 1)()
        assert lib.al_message_to_fields(message.code, short, message.payload_bytes - 1,
                                        values_out) == -1  # fmt: skip


def _stream(rng):
    """Frames of random messages, some corrupted, some cut, with noise between."""
    out = bytearray()
    for sequence in range(60):
        message = rng.choice(MESSAGES)
        wire = bytearray(codec.encode(message.name, sequence, **_random_values(message, rng)))
        kind = rng.random()
        if kind < 0.15:
            wire[rng.randrange(len(wire) - 1)] ^= 1 << rng.randrange(8)  # a flipped bit
        elif kind < 0.25:
            del wire[rng.randrange(len(wire) - 1)]  # a lost byte
        elif kind < 0.3:
            wire = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200))) + b"\x00"
        out += wire
    return bytes(out)


def test_c_and_python_readers_give_the_same_frames_of_damaged_streams(lib):
    rng = random.Random(3)
    for _ in range(30):
        data = _stream(rng)
        python = FrameReader()
        got = python.feed_frames(data[: len(data) // 3]) + python.feed_frames(data[len(data) // 3:])
        c_got, c_crc = c_frames(lib, data)
        assert got == c_got
        assert python.errors.get("crc", 0) == c_crc
        for kind, sequence, payload in got:  # every frame returned passed its CRC
            body = frame.frame_body(kind, sequence, payload)
            assert frame.check_body(body) == (kind, sequence, payload)


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400), st.integers(0, 2**32 - 1))
def test_fuzz_no_stream_crashes_a_reader_or_passes_a_bad_crc(lib, noise, seed):
    """Random bytes, then valid frames with random bytes overwritten: both readers give the same
    frames, neither raises, and every frame they give is one that was sent unharmed (a damaged
    frame passes only by a CRC collision, 1 in 65,536)."""
    rng = random.Random(seed)
    sent = [codec.encode("set_gain", s, gain=1, value=float(s)) for s in range(5)]
    data = bytearray(bytes(noise) + b"".join(sent))
    for _ in range(rng.randrange(4)):
        data[rng.randrange(len(data))] = rng.randrange(256)
    python = FrameReader().feed_frames(bytes(data))
    got, _ = c_frames(lib, bytes(data))
    assert python == got
    unharmed = {(BY_CODE[0x04].code, s, codec.payload("set_gain", gain=1, value=float(s)))
                for s in range(5)}  # fmt: skip
    assert set(got) <= unharmed


def test_the_protocol_documents_tables_are_the_message_tables():
    """docs/protocol.md's Messages and Gains sections are those the message table writes."""
    document = protocol_tables.DOCUMENT.read_text()
    assert protocol_tables.rewritten(document) == document, (
        "docs/protocol.md is stale: python -m adaptleg.link.protocol_tables")
