/* COBS framing and CRC-16 of the host link (docs/protocol.md); static memory only. */
#include "al_frame.h"

#include "al_crc16_table.h"

uint16_t al_crc16(const uint8_t *data, uint32_t length) {
    return al_crc16_update(0xFFFFu, data, length);
}

uint16_t al_crc16_update(uint16_t crc, const uint8_t *data, uint32_t length) {
    for (uint32_t i = 0u; i < length; ++i) { /* a byte at a time, by table */
        crc = (uint16_t)(((uint32_t)crc << 8) ^ al_crc16_table[((uint32_t)crc >> 8) ^ data[i]]);
    }
    return crc;
}

uint32_t al_cobs_encode(const uint8_t *data, uint32_t length, uint8_t *out) {
    uint32_t code_at = 0u, written = 1u;
    uint8_t code = 1u;
    for (uint32_t i = 0u; i < length; ++i) {
        if (data[i] == 0u) {
            out[code_at] = code;
            code_at = written++;
            code = 1u;
            continue;
        }
        out[written++] = data[i];
        if (++code == 0xFFu) {
            out[code_at] = code;
            code_at = written++;
            code = 1u;
        }
    }
    out[code_at] = code;
    return written;
}

int32_t al_cobs_decode(const uint8_t *data, uint32_t length, uint8_t *out, uint32_t capacity) {
    uint32_t i = 0u, written = 0u;
    while (i < length) {
        const uint8_t code = data[i++];
        if (code == 0u || i + (uint32_t)code - 1u > length) {
            return -1;
        }
        for (uint32_t k = 1u; k < code; ++k) {
            if (data[i] == 0u || written >= capacity) {
                return -1;
            }
            out[written++] = data[i++];
        }
        if (code != 0xFFu && i < length) {
            if (written >= capacity) {
                return -1;
            }
            out[written++] = 0u;
        }
    }
    return (int32_t)written;
}

uint32_t al_frame_encode(uint8_t type, uint16_t sequence, const uint8_t *payload, uint32_t length,
                         uint8_t *out) {
    if (length > AL_MAX_PAYLOAD_BYTES) {
        return 0u;
    }
    uint8_t body[AL_MAX_BODY_BYTES];
    uint8_t *p = body;
    al_put_u8(&p, (uint8_t)AL_PROTOCOL_VERSION);
    al_put_u8(&p, type);
    al_put_u16(&p, sequence);
    memcpy(p, payload, length);
    p += length;
    al_put_u16(&p, al_crc16(body, AL_HEADER_BYTES + length));
    const uint32_t written = al_cobs_encode(body, AL_HEADER_BYTES + length + AL_CRC_BYTES, out);
    out[written] = 0u;
    return written + 1u;
}

void al_frame_reader_init(al_frame_reader *reader) { memset(reader, 0, sizeof *reader); }

static int end_of_frame(al_frame_reader *r, al_frame *frame) {
    const uint32_t used = r->used, overflowed = r->overflowed;
    r->used = 0u;
    r->overflowed = 0u;
    if (overflowed || used == 0u) {
        return 0; /* the end of an over-long frame, or a zero between frames */
    }
    uint8_t body[AL_MAX_BODY_BYTES];
    const int32_t length = al_cobs_decode(r->buffer, used, body, AL_MAX_BODY_BYTES);
    if (length < (int32_t)(AL_HEADER_BYTES + AL_CRC_BYTES)) {
        r->other_errors += 1u; /* not COBS, longer than a frame, or too short for one */
        return 0;
    }
    const uint32_t n = (uint32_t)length;
    const uint16_t crc = (uint16_t)(body[n - 2u] | (uint16_t)(body[n - 1u] << 8));
    if (al_crc16(body, n - AL_CRC_BYTES) != crc) {
        r->crc_errors += 1u; /* never executed */
        return 0;
    }
    if (body[0] != AL_PROTOCOL_VERSION) {
        r->other_errors += 1u;
        return 0;
    }
    frame->type = body[1];
    frame->sequence = (uint16_t)(body[2] | (uint16_t)(body[3] << 8));
    frame->length = n - AL_HEADER_BYTES - AL_CRC_BYTES;
    memcpy(frame->payload, body + AL_HEADER_BYTES, frame->length);
    r->frames += 1u;
    return 1;
}

int al_frame_reader_feed(al_frame_reader *r, uint8_t byte, al_frame *frame) {
    if (byte == 0u) {
        return end_of_frame(r, frame);
    }
    if (r->overflowed) {
        return 0;
    }
    if (r->used >= AL_MAX_WIRE_BYTES) {
        r->other_errors += 1u;
        r->used = 0u;
        r->overflowed = 1u;
        return 0;
    }
    r->buffer[r->used++] = byte;
    return 0;
}
