/* The knee board's program (al_knee_program.h). */
#include "al_knee_program.h"

#include "al_hal.h"

uint8_t al_knee_program_mode(const al_knee_program *k) {
    return k->program.mode;
}

uint32_t al_knee_program_bytes(void) { return (uint32_t)sizeof(al_knee_program); }

uint16_t al_knee_program_config_crc(const al_knee_program *k) {
    return al_program_config_crc(&k->config, (uint32_t)sizeof k->config, &k->safety);
}

void al_knee_program_init(al_knee_program *k, const al_knee_board_config *config,
                          const al_safety_config *safety) {
    memset(k, 0, sizeof *k);
    k->version = AL_STATE_VERSION;
    k->config = *config;
    k->safety = *safety;
    al_program_init(&k->program, (uint8_t)AL_BOARD_KNEE, al_knee_program_config_crc(k));
    al_hal_set_drive(0.0f, 1);
}

static float *gain(void *board, uint16_t id) {
    al_knee_program *k = board;
    al_knee_board_config *c = &k->config;
    switch (id) {
    case AL_GAIN_KNEE_STIFFNESS: return &c->knee.stiffness;
    case AL_GAIN_KNEE_DAMPING: return &c->knee.damping;
    case AL_GAIN_KNEE_LAMBDA_P: return &c->knee.lambda_p;
    case AL_GAIN_KNEE_ADAPTATION_GAIN_1: return &c->knee.adaptation_gain[0];
    case AL_GAIN_KNEE_ADAPTATION_GAIN_2: return &c->knee.adaptation_gain[1];
    case AL_GAIN_KNEE_ADAPTATION_GAIN_3: return &c->knee.adaptation_gain[2];
    case AL_GAIN_FORCE_KP: return &c->force.kp;
    case AL_GAIN_FORCE_KI: return &c->force.ki;
    case AL_GAIN_KNEE_SAFETY_DAMPING_NM_S_PER_RAD: return &k->safety.damping_gain;
    case AL_GAIN_KNEE_SAFETY_JOINT_MIN_RAD: return &k->safety.joint_min_rad;
    case AL_GAIN_KNEE_SAFETY_JOINT_MAX_RAD: return &k->safety.joint_max_rad;
    default: return 0;
    }
}

/* What one gain must keep with the others: k_p within its schedule's bound (4.2), a joint
 * range that is one (min < max). */
static int allowed(const void *board, uint16_t id, float value) {
    const al_knee_program *k = board;
    switch (id) {
    case AL_GAIN_FORCE_KP: return value <= k->config.force.kp_max;
    case AL_GAIN_KNEE_SAFETY_JOINT_MIN_RAD: return value < k->safety.joint_max_rad;
    case AL_GAIN_KNEE_SAFETY_JOINT_MAX_RAD: return value > k->safety.joint_min_rad;
    default: return 1;
    }
}

static uint8_t set_trajectory(al_knee_program *k, const al_frame *frame) {
    al_msg_set_trajectory m;
    if (!al_msg_set_trajectory_unpack(frame->payload, frame->length, &m)) {
        return AL_STATUS_BAD_LENGTH;
    }
    if (!isfinite(m.offset_rad + m.amplitude_rad + m.omega_rad_per_s + m.phase_rad)) {
        return AL_STATUS_BAD_VALUE;
    }
    k->config.offset_rad = m.offset_rad;
    k->config.amplitude_rad = m.amplitude_rad;
    k->config.omega_rad_per_s = m.omega_rad_per_s;
    k->config.phase_rad = m.phase_rad;
    return AL_STATUS_OK;
}

static uint8_t start(al_knee_program *k, const al_frame *frame) {
    al_msg_start m;
    if (!al_msg_start_unpack(frame->payload, frame->length, &m)) {
        return AL_STATUS_BAD_LENGTH;
    }
    al_program *p = &k->program;
    if (p->mode != AL_MODE_IDLE || !p->relayed) {
        return AL_STATUS_NOT_NOW; /* a run starts from idle, with the ankle's angle known */
    }
    if (al_safety_outside(&k->safety, k->board.q2)) {
        return AL_STATUS_NOT_NOW; /* and the knee in its range (the last idle tick's reading) */
    }
    p->fast_telemetry = m.fast_telemetry != 0u;
    al_knee_board_init(&k->board, &k->config, (float)p->relayed_counts,
                       (float)al_hal_knee_encoder_counts());
    al_safety_init(&p->safe, al_hal_knee_encoder_counts(), k->config.q2_0);
    p->mode = AL_MODE_RUNNING;
    return AL_STATUS_OK;
}

static void handle(al_knee_program *k) {
    al_program *p = &k->program;
    al_frame frame;
    while (al_program_next(p, &frame, (uint8_t)AL_JOINT_ANKLE_PITCH)) {
        const int idle = p->mode == AL_MODE_IDLE;
        uint8_t status = AL_STATUS_NOT_NOW;
        if (frame.type == AL_MSG_START) {
            status = start(k, &frame);
        } else if (idle && frame.type == AL_MSG_SET_GAIN) {
            status = al_program_set_gain(&frame, gain, allowed, k);
        } else if (idle && frame.type == AL_MSG_SET_TRAJECTORY) {
            status = set_trajectory(k, &frame);
        }
        if (status == AL_STATUS_OK && frame.type != AL_MSG_START) { /* the configuration changed */
            p->config_crc = al_knee_program_config_crc(k);
        }
        al_program_ack(p, &frame, status);
    }
}

/* After every tick but a fault's: the checks (al_safety.h). Every mode checks its sensors —
 * the encoders' words, the load cell's rails — and the current at its limit; damping and
 * running, which drive the joint, its range too (an idle board's leg hangs where it falls, and
 * start refuses a joint outside its range); running adds the stuck encoder, which needs a
 * moving reference. A fault in any mode latches, the drive at zero current. */
static void check(al_knee_program *k) {
    al_program *p = &k->program;
    const al_knee_board *b = &k->board;
    const al_knee_board_config *c = &k->config;
    const al_safety_config *s = &k->safety;
    const int encoder_bad = !isfinite(b->q2) || !isfinite(b->q1);
    const int adc_bad = b->adc == 0u || b->adc >= c->adc_max_counts; /* a rail or beyond */
    if (al_safety_count(&p->safe.bad_encoder, encoder_bad, s)) {
        al_program_trip(p, AL_FAULT_ENCODER, (float)b->knee_counts, AL_MODE_FAULT);
    } else if (al_safety_count(&p->safe.bad_sensor, adc_bad, s)) {
        al_program_trip(p, AL_FAULT_LOAD_CELL, (float)b->adc, AL_MODE_FAULT);
    } else if (al_safety_count(&p->safe.at_limit, b->limited != 0u, s)) {
        al_program_trip(p, AL_FAULT_CURRENT_LIMIT, b->current_a, AL_MODE_FAULT);
    } else if (p->mode != AL_MODE_IDLE && !encoder_bad && al_safety_outside(s, b->q2)) {
        al_program_trip(p, AL_FAULT_JOINT_LIMIT, b->q2, AL_MODE_FAULT);
    } else if (p->mode == AL_MODE_RUNNING &&
               al_safety_encoder_stuck(&p->safe, s, b->knee_counts,
                                       b->knee.reference_position)) {
        al_program_trip(p, AL_FAULT_ENCODER_STUCK, b->q2, AL_MODE_FAULT);
    }
}

static void telemetry(al_knee_program *k) {
    al_program *p = &k->program;
    const al_knee_board *b = &k->board;
    uint8_t payload[AL_MAX_PAYLOAD_BYTES];
    const int moving = p->mode == AL_MODE_RUNNING || p->mode == AL_MODE_DAMPING;
    const uint32_t sample = b->ticks > 0u ? b->ticks - 1u : 0u; /* the tick just run */
    const int tenth = (moving ? sample : p->ticks) % 10u == 0u; /* after the knee law's tick */
    /* The joint's angle every tick, in every mode: the host relays it (a run starts only
     * once each board knows the other's angle). */
    al_program_send_position(p, (uint8_t)AL_JOINT_KNEE,
                             moving ? b->knee_counts : al_hal_knee_encoder_counts(), sample);
    /* The knee law's sample before the tick's fast record, so that a host has that tick's θ
     * when it makes the tick's row. */
    if (tenth) {
        al_uart_errors host, peer;
        al_hal_link_errors(0, &host);
        al_hal_link_errors(1, &peer);
        const al_knee_state *s = &b->knee;
        const al_msg_knee_slow m = {sample, s->reference_position, s->reference_velocity,
                                    s->theta[0], s->theta[1], s->theta[2], s->error,
                                    s->desired_torque, (uint16_t)s->fault_count,
                                    (uint16_t)b->force.fault_count,
                                    (uint16_t)p->link.reader.crc_errors,
                                    (uint16_t)p->link.lost_frames,
                                    (uint16_t)host.overruns, (uint16_t)host.framing, (uint16_t)host.parity,
                                    (uint16_t)peer.overruns, (uint16_t)peer.framing, (uint16_t)peer.parity,
                                    p->mode, p->fault};
        al_link_send(&p->link, AL_MSG_KNEE_SLOW, payload, al_msg_knee_slow_pack(&m, payload));
    }
    if (moving && (p->fast_telemetry || tenth)) {
        const al_msg_knee_fast m = {sample, b->knee_counts, b->ankle_counts, p->relayed_tick,
                                    b->dq1, b->dq2,
                                    (uint16_t)(b->adc > 0xFFFFu ? 0xFFFFu : b->adc),
                                    b->measured_n, b->set_point_n, b->current_a,
                                    (uint8_t)b->limited};
        al_link_send(&p->link, AL_MSG_KNEE_FAST, payload, al_msg_knee_fast_pack(&m, payload));
    }
}

void al_knee_program_timing(al_knee_program *k, int late) {
    al_program_timing(&k->program, late);
}

void al_knee_program_tick(al_knee_program *k) {
    al_program *p = &k->program;
    handle(k);
    if (p->mode == AL_MODE_RUNNING) {
        (void)al_program_watch(p, &k->safety); /* a trip: the safe mode's work from this tick */
    }
    if (al_program_entered(p, AL_MODE_DAMPING)) {
        al_knee_board_enter_damping(&k->board, &k->config, p->relayed_counts);
    }
    if (p->mode == AL_MODE_RUNNING) {
        al_knee_board_tick(&k->board, &k->config, p->relayed_counts);
    } else if (p->mode == AL_MODE_DAMPING) {
        al_knee_board_damp(&k->board, &k->config, p->relayed_counts, k->safety.damping_gain);
    } else {
        al_knee_board_read(&k->board, &k->config, p->relayed_counts);
    }
    if (p->mode != AL_MODE_FAULT) {
        check(k);
    }
    if (p->mode == AL_MODE_IDLE || p->mode == AL_MODE_FAULT) {
        al_hal_set_drive(0.0f, 1); /* the safe state: zero current */
    }
    telemetry(k);
    al_program_end_tick(p);
    p->ticks += 1u;
}
