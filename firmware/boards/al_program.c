/* The boards' common program: modes, watchdog, the common messages (al_program.h). */
#include "al_program.h"

#include <math.h>

#include "al_hal.h"

void al_program_init(al_program *p, uint8_t board, uint16_t config_crc) {
    memset(p, 0, sizeof *p);
    p->board = board;
    p->mode = AL_MODE_IDLE;
    p->last_mode = AL_MODE_IDLE;
    p->config_crc = config_crc;
    al_link_init(&p->link, AL_LINK_HOST);
    al_link_init(&p->peer, AL_LINK_PEER);
    p->restart = al_hal_restart_cause();
    const al_msg_boot boot = {board, (uint16_t)AL_FIRMWARE_VERSION, p->restart};
    uint8_t payload[AL_MSG_BOOT_BYTES];
    al_link_send(&p->link, AL_MSG_BOOT, payload, al_msg_boot_pack(&boot, payload));
}

void al_program_ack(al_program *p, const al_frame *frame, uint8_t status) {
    p->acked_type = frame->type;
    p->acked_sequence = frame->sequence;
    p->acked_status = status;
    const al_msg_ack ack = {frame->type, frame->sequence, status};
    uint8_t payload[AL_MSG_ACK_BYTES];
    al_link_send(&p->link, AL_MSG_ACK, payload, al_msg_ack_pack(&ack, payload));
}

void al_program_trip(al_program *p, uint8_t fault, float value, uint8_t mode) {
    p->mode = mode;
    p->fault = fault;
    const al_msg_fault message = {fault, p->ticks, value, mode};
    uint8_t payload[AL_MSG_FAULT_BYTES];
    al_link_send(&p->link, AL_MSG_FAULT, payload, al_msg_fault_pack(&message, payload));
}

static void hello(al_program *p) {
    const al_msg_hello_reply reply = {p->board, (uint8_t)AL_PROTOCOL_VERSION,
                                      (uint16_t)AL_FIRMWARE_VERSION, p->config_crc, p->mode,
                                      p->fault, p->restart};
    uint8_t payload[AL_MSG_HELLO_REPLY_BYTES];
    al_link_send(&p->link, AL_MSG_HELLO_REPLY, payload, al_msg_hello_reply_pack(&reply, payload));
}

static uint8_t set_mode(al_program *p, const al_frame *frame) {
    al_msg_set_mode m;
    if (!al_msg_set_mode_unpack(frame->payload, frame->length, &m)) {
        return AL_STATUS_BAD_LENGTH;
    }
    if (m.mode != AL_MODE_IDLE && m.mode != AL_MODE_DAMPING) {
        return AL_STATUS_BAD_VALUE;
    }
    if (p->fault != AL_FAULT_NONE) {
        return AL_STATUS_NOT_NOW; /* latched: clear_fault first */
    }
    p->mode = m.mode;
    return AL_STATUS_OK;
}

/* The other board's joint angle, relayed by the host or sent by that board itself. */
static void take_relayed(al_program *p, uint8_t joint, int32_t counts, uint32_t tick,
                         uint8_t relayed_joint) {
    if (joint == relayed_joint) {
        p->relayed_counts = counts;
        p->relayed_tick = tick;
        p->relayed = 1u;
        p->safe.ticks_since_relay = 0u;
    }
}

static void relay(al_program *p, const al_frame *frame, uint8_t relayed_joint) {
    al_msg_relay m;
    if (al_msg_relay_unpack(frame->payload, frame->length, &m)) {
        take_relayed(p, m.joint, m.counts, m.tick, relayed_joint);
    }
}

static void peer_position(al_program *p, const al_frame *frame, uint8_t relayed_joint) {
    al_msg_position m;
    if (frame->type == AL_MSG_POSITION &&
        al_msg_position_unpack(frame->payload, frame->length, &m)) {
        take_relayed(p, m.joint, m.counts, m.tick, relayed_joint);
    }
}

/* 1 when the frame is the board program's to handle. */
static int common(al_program *p, const al_frame *frame, uint8_t relayed_joint) {
    const int empty = frame->length == 0u;
    switch (frame->type) {
    case AL_MSG_HELLO:
        hello(p);
        return 0;
    case AL_MSG_HEARTBEAT:
        return 0;
    case AL_MSG_RELAY:
        relay(p, frame, relayed_joint);
        return 0;
    case AL_MSG_SET_MODE:
        al_program_ack(p, frame, set_mode(p, frame));
        return 0;
    case AL_MSG_STOP:
        if (empty && p->mode == AL_MODE_RUNNING) {
            p->mode = AL_MODE_IDLE;
        }
        al_program_ack(p, frame, empty ? AL_STATUS_OK : AL_STATUS_BAD_LENGTH);
        return 0;
    case AL_MSG_CLEAR_FAULT:
        if (empty && (p->mode == AL_MODE_FAULT || p->mode == AL_MODE_DAMPING)) {
            p->mode = AL_MODE_IDLE;
            p->fault = AL_FAULT_NONE;
        }
        al_program_ack(p, frame, empty ? AL_STATUS_OK : AL_STATUS_BAD_LENGTH);
        return 0;
    case AL_MSG_START:
    case AL_MSG_SET_GAIN:
    case AL_MSG_SET_TRAJECTORY:
        return 1;
    default:
        al_program_ack(p, frame, AL_STATUS_UNKNOWN_TYPE);
        return 0;
    }
}

/* The host sent the last acked command again (it did not hear the ack). */
static int repeated(const al_program *p, const al_frame *frame) {
    return p->acked_type != 0u && frame->type == p->acked_type &&
           frame->sequence == p->acked_sequence;
}

int al_program_next(al_program *p, al_frame *frame, uint8_t relayed_joint) {
    while (al_link_receive(&p->peer, frame)) { /* the other board says only where it is */
        peer_position(p, frame, relayed_joint);
    }
    while (al_link_receive(&p->link, frame)) {
        p->safe.ticks_since_host = 0u;
        if (repeated(p, frame)) {
            al_program_ack(p, frame, p->acked_status);
        } else if (common(p, frame, relayed_joint)) {
            return 1;
        }
    }
    return 0;
}

void al_program_timing(al_program *p, int late) {
    p->late_ticks = late ? p->late_ticks + 1u : 0u;
    if (p->late_ticks >= AL_LATE_TICKS && p->mode != AL_MODE_FAULT) {
        al_program_trip(p, AL_FAULT_TICK_OVERRUN, (float)p->late_ticks, AL_MODE_FAULT);
    }
}

int al_program_entered(const al_program *p, uint8_t mode) {
    return p->mode == mode && p->last_mode != mode;
}

int al_program_watch(al_program *p, const al_safety_config *c) {
    p->safe.ticks_since_host += 1u;
    p->safe.ticks_since_relay += 1u;
    if (p->safe.ticks_since_host >= c->heartbeat_timeout_ticks) {
        al_program_trip(p, AL_FAULT_HEARTBEAT_LOST, (float)p->safe.ticks_since_host,
                        AL_MODE_DAMPING);
        return 1;
    }
    /* Relays missing while the host is silent too: the host is gone, not the other board, and
     * the heartbeat watchdog (damping) is the one to act, within the next half timeout. */
    const int host_alive = p->safe.ticks_since_host < c->relay_timeout_ticks / 2u;
    if (p->safe.ticks_since_relay >= c->relay_timeout_ticks && host_alive) {
        al_program_trip(p, AL_FAULT_RELAY_LOST, (float)p->safe.ticks_since_relay, AL_MODE_FAULT);
        return 1;
    }
    return 0;
}

uint16_t al_program_config_crc(const void *config, uint32_t config_bytes,
                               const al_safety_config *safety) {
    uint16_t crc = 0xFFFFu;
    crc = al_crc16_update(crc, (const uint8_t *)config, config_bytes);
    return al_crc16_update(crc, (const uint8_t *)safety, (uint32_t)sizeof *safety);
}

/* The declared range of a gain (al_messages.h, from the message table); 0: no such gain. */
static const al_gain_range *range_of(uint16_t gain) {
    for (uint32_t i = 0u; i < AL_GAIN_COUNT; ++i) {
        if (al_gain_ranges[i].gain == gain) {
            return &al_gain_ranges[i];
        }
    }
    return 0;
}

uint8_t al_program_set_gain(const al_frame *frame, float *(*gain)(void *board, uint16_t id),
                            int (*allowed)(const void *board, uint16_t id, float value),
                            void *board) {
    al_msg_set_gain m;
    if (!al_msg_set_gain_unpack(frame->payload, frame->length, &m)) {
        return AL_STATUS_BAD_LENGTH;
    }
    float *field = gain(board, m.gain);
    const al_gain_range *range = range_of(m.gain);
    if (field == 0 || range == 0 || !isfinite(m.value) || !(m.value >= range->minimum) ||
        !(m.value <= range->maximum) || !allowed(board, m.gain, m.value)) {
        return AL_STATUS_BAD_VALUE;
    }
    *field = m.value;
    return AL_STATUS_OK;
}

void al_program_send_position(al_program *p, uint8_t joint, int32_t counts, uint32_t tick) {
    const al_msg_position m = {joint, counts, tick};
    uint8_t payload[AL_MSG_POSITION_BYTES];
    const uint32_t n = al_msg_position_pack(&m, payload);
    al_link_send(&p->link, AL_MSG_POSITION, payload, n);
    al_link_send(&p->peer, AL_MSG_POSITION, payload, n);
}

void al_program_end_tick(al_program *p) { p->last_mode = p->mode; }
