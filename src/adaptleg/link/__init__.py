"""The host link: the framed binary protocol between the host and the boards (docs/protocol.md).

``frame``: COBS framing and CRC-16 of one frame; ``messages``: the table of every message (the
one source of the layouts: the firmware's C codec is generated from it); ``codec``: messages to
frames and back; ``stream``: frames out of a byte stream; ``can_stream``: the byte stream over CAN
frames; ``protocol_tables``: docs/protocol.md's tables, written from the message table. The
transports (pyserial URLs, python-can buses) are ``adaptleg.hardware.transports``.
"""
