"""The host link: the framed binary protocol between the host and the boards (docs/protocol.md).

``frame``: COBS framing and CRC-16 of one frame; ``messages``: the table of every message (the
one source of the layouts: the firmware's C codec is generated from it); ``codec``: messages to
frames and back; ``stream``: frames out of a byte stream; ``transports``: byte streams over
pyserial URLs and python-can buses.
"""
