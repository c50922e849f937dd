/* The ankle board's tick, in the order of adaptleg's composed hybrid loop. */
#include "al_ankle_board.h"

#include "al_hal.h"

void al_ankle_board_init(al_ankle_board *board, const al_ankle_board_config *c) {
    board->version = AL_STATE_VERSION;
    al_ankle_pid_init(&board->pid, c->pitch_integral0);
    board->pitch_counts = board->roll_counts = board->knee_counts = 0;
    board->pitch = board->roll = board->knee = board->desired_pitch = 0.0f;
    board->held[0] = board->held[1] = 0.0f;
    board->damping = 0u;
    board->current_a[0] = board->current_a[1] = 0.0f;
    board->limited = 0u;
    board->ticks = 0u;
}

static float drive(const al_ankle_board_config *c, float command, int *side) {
    return al_saturate(c->command_sign * command, -c->peak_current_a, c->peak_current_a, side);
}

/* A word as an angle, or NaN when no working encoder gives it: the PID's fault path. */
static float angle(const al_ankle_board_config *c, int32_t counts) {
    return (counts >= c->counts_min && counts <= c->counts_max)
               ? (float)counts * c->rad_per_count
               : NAN;
}

static void sense(al_ankle_board *b, const al_ankle_board_config *c, int32_t knee_counts) {
    b->pitch_counts = al_hal_ankle_encoder_counts();
    b->roll_counts = al_hal_roll_encoder_counts();
    b->knee_counts = knee_counts;
    b->pitch = angle(c, b->pitch_counts);
    b->roll = angle(c, b->roll_counts);
    b->knee = angle(c, knee_counts);
}

void al_ankle_board_read(al_ankle_board *b, const al_ankle_board_config *c,
                         int32_t knee_counts) {
    sense(b, c, knee_counts);
    b->current_a[0] = b->current_a[1] = 0.0f;
    b->limited = 0u;
}

static void act(al_ankle_board *b, const al_ankle_board_config *c);

void al_ankle_board_tick(al_ankle_board *b, const al_ankle_board_config *c, int32_t knee_counts) {
    sense(b, c, knee_counts);
    b->desired_pitch = c->squat_slope * b->knee; /* (5.47) */
    const float q[2] = {b->pitch, b->roll}, qd[2] = {b->desired_pitch, 0.0f};
    al_ankle_pid_step(&c->pid, &b->pid, q, qd, c->fast_period_s);
    act(b, c);
}

void al_ankle_board_damp(al_ankle_board *b, const al_ankle_board_config *c, int32_t knee_counts,
                         float damping_a_s_per_rad) {
    sense(b, c, knee_counts);
    /* The PID with only its derivative, on the angles held at entry: i = -b dq, mixed (5.37). */
    al_ankle_pid_params damping = c->pid;
    for (int i = 0; i < 2; ++i) {
        damping.kp[i] = damping.ki[i] = 0.0f;
        damping.kd[i] = damping_a_s_per_rad;
    }
    if (!b->damping) {
        b->damping = 1u;
        b->held[0] = b->pitch;
        b->held[1] = b->roll;
        al_ankle_pid_init(&b->pid, 0.0f);
    }
    const float q[2] = {b->pitch, b->roll};
    al_ankle_pid_step(&damping, &b->pid, q, b->held, c->fast_period_s);
    act(b, c);
}

static void act(al_ankle_board *b, const al_ankle_board_config *c) {
    /* The PID's second current drives the thesis's actuator 1 (the -offset one). */
    int side_1 = 0, side_2 = 0;
    b->current_a[0] = drive(c, b->pid.currents[1], &side_1);
    b->current_a[1] = drive(c, b->pid.currents[0], &side_2);
    b->limited = (side_1 != 0) || (side_2 != 0);
    al_hal_set_ankle_drives(fabsf(b->current_a[0]) / c->peak_current_a, b->current_a[0] >= 0.0f,
                            fabsf(b->current_a[1]) / c->peak_current_a, b->current_a[1] >= 0.0f);
    b->ticks += 1u;
}
