/* One frame of the host link (docs/protocol.md): header, payload and CRC-16, COBS-encoded, ended
 * by a zero byte. The twin of adaptleg.link.frame and adaptleg.link.stream; a test feeds both the
 * same streams and requires the same frames. */
#ifndef AL_FRAME_H
#define AL_FRAME_H

#include <stdint.h>
#include <string.h>

#define AL_PROTOCOL_VERSION 1u
#define AL_HEADER_BYTES 4u
#define AL_CRC_BYTES 2u
#define AL_MAX_PAYLOAD_BYTES 64u
#define AL_MAX_BODY_BYTES (AL_HEADER_BYTES + AL_MAX_PAYLOAD_BYTES + AL_CRC_BYTES)
#define AL_MAX_WIRE_BYTES (AL_MAX_BODY_BYTES + AL_MAX_BODY_BYTES / 254u + 2u)

typedef struct {
    uint8_t type;
    uint16_t sequence;
    uint8_t payload[AL_MAX_PAYLOAD_BYTES];
    uint32_t length; /* of the payload */
} al_frame;

/* The receiver: bytes in one at a time; counts of what it dropped. */
typedef struct {
    uint8_t buffer[AL_MAX_WIRE_BYTES];
    uint32_t used;
    uint32_t overflowed;  /* 1 until the next zero after an over-long frame */
    uint32_t frames;      /* good frames */
    uint32_t crc_errors;  /* dropped: CRC failed */
    uint32_t other_errors; /* dropped: not COBS, too short or long, another protocol version */
} al_frame_reader;

/* CRC-16/CCITT-FALSE (0x1021, initial 0xFFFF); of "123456789": 0x29B1. */
uint16_t al_crc16(const uint8_t *data, uint32_t length);
/* The CRC continued over more bytes: al_crc16(ab) = al_crc16_update(al_crc16(a), b). */
uint16_t al_crc16_update(uint16_t crc, const uint8_t *data, uint32_t length);
/* COBS: out gets length + length / 254 + 1 bytes at most, none of them zero; returns the count. */
uint32_t al_cobs_encode(const uint8_t *data, uint32_t length, uint8_t *out);
/* The bytes al_cobs_encode was given (at most capacity), or -1 when data is not a COBS
 * encoding or does not fit. */
int32_t al_cobs_decode(const uint8_t *data, uint32_t length, uint8_t *out, uint32_t capacity);

/* The wire bytes of a frame (delimiter included) into out (AL_MAX_WIRE_BYTES); 0 when the
 * payload is too long. */
uint32_t al_frame_encode(uint8_t type, uint16_t sequence, const uint8_t *payload, uint32_t length,
                         uint8_t *out);

void al_frame_reader_init(al_frame_reader *reader);
/* 1 when byte completed a frame whose CRC passed (then *frame holds it), 0 otherwise. */
int al_frame_reader_feed(al_frame_reader *reader, uint8_t byte, al_frame *frame);

/* Little-endian fields, whatever the core's byte order. */
static inline void al_put_u8(uint8_t **p, uint8_t v) { *(*p)++ = v; }
static inline void al_put_u16(uint8_t **p, uint16_t v) {
    *(*p)++ = (uint8_t)(v & 0xFFu);
    *(*p)++ = (uint8_t)(v >> 8);
}
static inline void al_put_u32(uint8_t **p, uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        *(*p)++ = (uint8_t)((v >> (8 * i)) & 0xFFu);
    }
}
static inline void al_put_i32(uint8_t **p, int32_t v) { al_put_u32(p, (uint32_t)v); }
static inline void al_put_f32(uint8_t **p, float v) {
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    al_put_u32(p, bits);
}
static inline uint8_t al_get_u8(const uint8_t **p) { return *(*p)++; }
static inline uint16_t al_get_u16(const uint8_t **p) {
    const uint16_t low = *(*p)++;
    return (uint16_t)(low | (uint16_t)(*(*p)++ << 8));
}
static inline uint32_t al_get_u32(const uint8_t **p) {
    uint32_t v = 0u;
    for (int i = 0; i < 4; ++i) {
        v |= (uint32_t)(*(*p)++) << (8 * i);
    }
    return v;
}
static inline int32_t al_get_i32(const uint8_t **p) { return (int32_t)al_get_u32(p); }
static inline float al_get_f32(const uint8_t **p) {
    const uint32_t bits = al_get_u32(p);
    float v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

#endif
