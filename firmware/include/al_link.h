/* The board's end of a link: frames in from the HAL's byte stream, frames out to it whole or
 * not at all (the HAL's transmit ring is the queue), sequence numbers, and the counts the
 * telemetry reports (docs/protocol.md). */
#ifndef AL_LINK_H
#define AL_LINK_H

#include "al_frame.h"

/* Which of the HAL's byte streams a link reads and writes. */
#define AL_LINK_HOST 0u
#define AL_LINK_PEER 1u

typedef struct {
    uint32_t channel;            /* AL_LINK_HOST or AL_LINK_PEER */
    al_frame_reader reader;
    uint16_t next_sequence;      /* of the board's next frame */
    uint16_t expected_host_sequence;
    uint32_t host_frames;        /* good frames from the host */
    uint32_t lost_frames;        /* gaps in the host's sequence numbers */
    uint32_t tx_dropped;         /* frames the HAL had no room for */
} al_link;

void al_link_init(al_link *link, uint32_t channel);
/* The next frame from the host whose CRC passed, from the bytes the HAL has (1), or 0. */
int al_link_receive(al_link *link, al_frame *frame);
/* Send a frame of the board's: to the HAL whole, or (no room for all of it) dropped and
 * counted, its sequence number spent either way, so the host sees a gap. */
int al_link_send(al_link *link, uint8_t type, const uint8_t *payload, uint32_t length);

#endif
