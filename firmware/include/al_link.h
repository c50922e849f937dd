/* The board's end of the host link: frames in from the HAL's byte stream, frames out through a
 * transmit queue of its own (a frame goes whole or not at all), sequence numbers, and the counts
 * the telemetry reports (docs/protocol.md). */
#ifndef AL_LINK_H
#define AL_LINK_H

#include "al_frame.h"

#define AL_LINK_TX_BYTES 1024u

/* Which of the HAL's byte streams a link reads and writes. */
#define AL_LINK_HOST 0u
#define AL_LINK_PEER 1u

typedef struct {
    uint32_t channel;            /* AL_LINK_HOST or AL_LINK_PEER */
    al_frame_reader reader;
    uint8_t tx[AL_LINK_TX_BYTES];
    uint32_t tx_head, tx_tail;   /* a ring: empty when equal */
    uint16_t next_sequence;      /* of the board's next frame */
    uint16_t expected_host_sequence;
    uint32_t host_frames;        /* good frames from the host */
    uint32_t lost_frames;        /* gaps in the host's sequence numbers */
    uint32_t tx_dropped;         /* frames that did not fit the queue */
} al_link;

void al_link_init(al_link *link, uint32_t channel);
/* The next frame from the host whose CRC passed, from the bytes the HAL has (1), or 0. */
int al_link_receive(al_link *link, al_frame *frame);
/* Queue a frame of the board's; 0 when the queue has no room for all of it (dropped, counted,
 * its sequence number spent: the host sees the gap). */
int al_link_send(al_link *link, uint8_t type, const uint8_t *payload, uint32_t length);
/* Hand the queued bytes to the HAL until it takes no more. */
void al_link_flush(al_link *link);

#endif
