/* The ankle board's tick, in the order of adaptleg's composed hybrid loop. */
#include "al_ankle_board.h"

#include "al_hal.h"

void al_ankle_board_init(al_ankle_board *board, const al_ankle_board_config *c) {
    board->version = AL_STATE_VERSION;
    al_ankle_pid_init(&board->pid, c->pitch_integral0);
    board->pitch = board->roll = board->knee = board->desired_pitch = 0.0f;
    board->current_a[0] = board->current_a[1] = 0.0f;
    board->limited = 0u;
    board->ticks = 0u;
}

static float drive(const al_ankle_board_config *c, float command, int *side) {
    return al_saturate(c->command_sign * command, -c->peak_current_a, c->peak_current_a, side);
}

void al_ankle_board_tick(al_ankle_board *b, const al_ankle_board_config *c) {
    b->pitch = (float)al_hal_ankle_encoder_counts() * c->rad_per_count;
    b->roll = (float)al_hal_roll_encoder_counts() * c->rad_per_count;
    b->knee = (float)al_hal_relayed_knee_counts() * c->rad_per_count;
    b->desired_pitch = c->squat_slope * b->knee; /* (5.47) */
    const float q[2] = {b->pitch, b->roll}, qd[2] = {b->desired_pitch, 0.0f};
    al_ankle_pid_step(&c->pid, &b->pid, q, qd, c->fast_period_s);
    /* The PID's second current drives the thesis's actuator 1 (the -offset one). */
    int side_1 = 0, side_2 = 0;
    b->current_a[0] = drive(c, b->pid.currents[1], &side_1);
    b->current_a[1] = drive(c, b->pid.currents[0], &side_2);
    b->limited = (side_1 != 0) || (side_2 != 0);
    al_hal_set_ankle_drives(fabsf(b->current_a[0]) / c->peak_current_a, b->current_a[0] >= 0.0f,
                            fabsf(b->current_a[1]) / c->peak_current_a, b->current_a[1] >= 0.0f);
    b->ticks += 1u;
}
