/* The ankle board's program (al_ankle_program.h). */
#include "al_ankle_program.h"

#include "al_hal.h"

uint8_t al_ankle_program_mode(const al_ankle_program *a) {
    return a->program.mode;
}

uint32_t al_ankle_program_bytes(void) { return (uint32_t)sizeof(al_ankle_program); }

uint16_t al_ankle_program_config_crc(const al_ankle_program *a) {
    return al_program_config_crc(&a->config, (uint32_t)sizeof a->config, &a->safety);
}

static void drives_off(void) { al_hal_set_ankle_drives(0.0f, 1, 0.0f, 1); }

void al_ankle_program_init(al_ankle_program *a, const al_ankle_board_config *config,
                           const al_safety_config *safety) {
    memset(a, 0, sizeof *a);
    a->version = AL_STATE_VERSION;
    a->config = *config;
    a->safety = *safety;
    al_program_init(&a->program, (uint8_t)AL_BOARD_ANKLE, al_ankle_program_config_crc(a));
    drives_off();
}

static float *gain(void *board, uint16_t id) {
    al_ankle_program *a = board;
    al_ankle_board_config *c = &a->config;
    switch (id) {
    case AL_GAIN_ANKLE_KP_PITCH: return &c->pid.kp[0];
    case AL_GAIN_ANKLE_KI_PITCH: return &c->pid.ki[0];
    case AL_GAIN_ANKLE_KD_PITCH: return &c->pid.kd[0];
    case AL_GAIN_ANKLE_SQUAT_SLOPE: return &c->squat_slope;
    case AL_GAIN_ANKLE_SAFETY_DAMPING_A_S_PER_RAD: return &a->safety.damping_gain;
    case AL_GAIN_ANKLE_SAFETY_JOINT_MIN_RAD: return &a->safety.joint_min_rad;
    case AL_GAIN_ANKLE_SAFETY_JOINT_MAX_RAD: return &a->safety.joint_max_rad;
    default: return 0;
    }
}

/* What one gain must keep with the others: a joint range that is one (min < max). */
static int allowed(const void *board, uint16_t id, float value) {
    const al_ankle_program *a = board;
    switch (id) {
    case AL_GAIN_ANKLE_SAFETY_JOINT_MIN_RAD: return value < a->safety.joint_max_rad;
    case AL_GAIN_ANKLE_SAFETY_JOINT_MAX_RAD: return value > a->safety.joint_min_rad;
    default: return 1;
    }
}

static uint8_t start(al_ankle_program *a, const al_frame *frame) {
    al_msg_start m;
    if (!al_msg_start_unpack(frame->payload, frame->length, &m)) {
        return AL_STATUS_BAD_LENGTH;
    }
    al_program *p = &a->program;
    if (p->mode != AL_MODE_IDLE || !p->relayed) {
        return AL_STATUS_NOT_NOW; /* a run starts from idle, with the knee's angle known */
    }
    if (al_safety_outside(&a->safety, a->board.pitch)) {
        return AL_STATUS_NOT_NOW; /* and the pitch in its range (the last idle tick's reading) */
    }
    p->fast_telemetry = m.fast_telemetry != 0u;
    al_ankle_board_init(&a->board, &a->config);
    al_safety_init(&p->safe, al_hal_ankle_encoder_counts(),
                   a->config.squat_slope * (float)p->relayed_counts * a->config.rad_per_count);
    p->mode = AL_MODE_RUNNING;
    return AL_STATUS_OK;
}

static void handle(al_ankle_program *a) {
    al_program *p = &a->program;
    al_frame frame;
    while (al_program_next(p, &frame, (uint8_t)AL_JOINT_KNEE)) {
        uint8_t status = AL_STATUS_NOT_NOW;
        if (frame.type == AL_MSG_START) {
            status = start(a, &frame);
        } else if (frame.type == AL_MSG_SET_GAIN && p->mode == AL_MODE_IDLE) {
            status = al_program_set_gain(&frame, gain, allowed, a);
        } else if (frame.type == AL_MSG_SET_TRAJECTORY) {
            status = AL_STATUS_UNKNOWN_TYPE; /* the ankle follows the knee (5.47) */
        }
        if (status == AL_STATUS_OK && frame.type != AL_MSG_START) { /* the configuration changed */
            p->config_crc = al_ankle_program_config_crc(a);
        }
        al_program_ack(p, &frame, status);
    }
}

/* After every tick but a fault's: the checks (al_safety.h), as the knee board's — in every
 * mode the encoders' words and the current at its limit; damping and running the pitch's
 * range too; running the stuck encoder. A fault in any mode latches, the drives at zero
 * current. */
static void check(al_ankle_program *a) {
    al_program *p = &a->program;
    const al_ankle_board *b = &a->board;
    const al_safety_config *s = &a->safety;
    const int encoder_bad = !isfinite(b->pitch) || !isfinite(b->roll) || !isfinite(b->knee);
    if (al_safety_count(&p->safe.bad_encoder, encoder_bad, s)) {
        al_program_trip(p, AL_FAULT_ENCODER, (float)b->pitch_counts, AL_MODE_FAULT);
    } else if (al_safety_count(&p->safe.at_limit, b->limited != 0u, s)) {
        al_program_trip(p, AL_FAULT_CURRENT_LIMIT, b->current_a[0], AL_MODE_FAULT);
    } else if (p->mode != AL_MODE_IDLE && !encoder_bad && al_safety_outside(s, b->pitch)) {
        al_program_trip(p, AL_FAULT_JOINT_LIMIT, b->pitch, AL_MODE_FAULT);
    } else if (p->mode == AL_MODE_RUNNING &&
               al_safety_encoder_stuck(&p->safe, s, b->pitch_counts, b->desired_pitch)) {
        al_program_trip(p, AL_FAULT_ENCODER_STUCK, b->pitch, AL_MODE_FAULT);
    }
}

static void telemetry(al_ankle_program *a) {
    al_program *p = &a->program;
    const al_ankle_board *b = &a->board;
    uint8_t payload[AL_MAX_PAYLOAD_BYTES];
    const int moving = p->mode == AL_MODE_RUNNING || p->mode == AL_MODE_DAMPING;
    const uint32_t sample = b->ticks > 0u ? b->ticks - 1u : 0u;
    const int tenth = (moving ? sample : p->ticks) % 10u == 0u;
    al_program_send_position(p, (uint8_t)AL_JOINT_ANKLE_PITCH,
                             moving ? b->pitch_counts : al_hal_ankle_encoder_counts(), sample);
    if (moving && (p->fast_telemetry || tenth)) {
        const al_msg_ankle_fast m = {sample, b->pitch_counts, b->roll_counts, b->knee_counts,
                                     b->desired_pitch, b->current_a[0], b->current_a[1],
                                     (uint8_t)b->limited};
        al_link_send(&p->link, AL_MSG_ANKLE_FAST, payload, al_msg_ankle_fast_pack(&m, payload));
    }
    if (tenth) {
        al_uart_errors host, peer;
        al_hal_link_errors(0, &host);
        al_hal_link_errors(1, &peer);
        const al_msg_ankle_slow m = {sample, b->pid.integral[0], b->pid.integral[1],
                                     (uint16_t)b->pid.fault_count,
                                     (uint16_t)p->link.reader.crc_errors,
                                     (uint16_t)p->link.lost_frames,
                                     (uint16_t)host.overruns, (uint16_t)host.framing, (uint16_t)host.parity,
                                     (uint16_t)peer.overruns, (uint16_t)peer.framing, (uint16_t)peer.parity,
                                     p->mode, p->fault};
        al_link_send(&p->link, AL_MSG_ANKLE_SLOW, payload, al_msg_ankle_slow_pack(&m, payload));
    }
}

void al_ankle_program_timing(al_ankle_program *a, int late) {
    al_program_timing(&a->program, late);
}

void al_ankle_program_tick(al_ankle_program *a) {
    al_program *p = &a->program;
    handle(a);
    if (p->mode == AL_MODE_RUNNING) {
        (void)al_program_watch(p, &a->safety); /* a trip: the safe mode's work from this tick */
    }
    if (al_program_entered(p, AL_MODE_DAMPING)) {
        a->board.damping = 0u; /* its first damping tick holds the angles it reads */
    }
    if (p->mode == AL_MODE_RUNNING) {
        al_ankle_board_tick(&a->board, &a->config, p->relayed_counts);
    } else if (p->mode == AL_MODE_DAMPING) {
        al_ankle_board_damp(&a->board, &a->config, p->relayed_counts, a->safety.damping_gain);
    } else {
        al_ankle_board_read(&a->board, &a->config, p->relayed_counts);
    }
    if (p->mode != AL_MODE_FAULT) {
        check(a);
    }
    if (p->mode == AL_MODE_IDLE || p->mode == AL_MODE_FAULT) {
        drives_off();
    }
    telemetry(a);
    al_program_end_tick(p);
    p->ticks += 1u;
}
