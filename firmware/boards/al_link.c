/* The board's end of a link; static memory only, never blocks. */
#include "al_link.h"

#include "al_hal.h"

void al_link_init(al_link *link, uint32_t channel) {
    memset(link, 0, sizeof *link);
    link->channel = channel;
    al_frame_reader_init(&link->reader);
}

static int read_byte(const al_link *link, uint8_t *byte) {
    return link->channel == AL_LINK_PEER ? al_hal_peer_read_byte(byte) : al_hal_read_byte(byte);
}

static int write_frame(const al_link *link, const uint8_t *wire, uint32_t count) {
    return link->channel == AL_LINK_PEER ? al_hal_peer_write(wire, count)
                                         : al_hal_write(wire, count);
}

int al_link_receive(al_link *link, al_frame *frame) {
    uint8_t byte;
    while (read_byte(link, &byte)) {
        if (al_frame_reader_feed(&link->reader, byte, frame)) {
            /* frames skipped since the last new one; half the sequence space or more behind
             * is an earlier frame sent again (the at-most-once commands are): no loss */
            const uint16_t ahead = (uint16_t)(frame->sequence - link->expected_host_sequence);
            if (link->host_frames == 0u || ahead < 0x8000u) {
                link->lost_frames += link->host_frames > 0u ? ahead : 0u;
                link->expected_host_sequence = (uint16_t)(frame->sequence + 1u);
            }
            link->host_frames += 1u;
            return 1;
        }
    }
    return 0;
}

int al_link_send(al_link *link, uint8_t type, const uint8_t *payload, uint32_t length) {
    uint8_t wire[AL_MAX_WIRE_BYTES];
    const uint32_t n = al_frame_encode(type, link->next_sequence, payload, length, wire);
    /* A frame dropped still takes its number: the host sees the gap in the sequence. */
    link->next_sequence = (uint16_t)(link->next_sequence + 1u);
    if (n == 0u || !write_frame(link, wire, n)) {
        link->tx_dropped += 1u;
        return 0;
    }
    return 1;
}
