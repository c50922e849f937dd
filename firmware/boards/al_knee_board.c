/* The knee board's tick: the order of adaptleg's composed hybrid loop (sense, knee law when due,
 * force loop and drive), so the board in a simulated loop reproduces the Python run. */
#include "al_knee_board.h"

#include "al_hal.h"
#include "al_trig.h"

void al_knee_board_init(al_knee_board *board, const al_knee_board_config *c,
                        float ankle_counts, float knee_counts) {
    board->version = AL_STATE_VERSION;
    al_knee_init(&board->knee, c->q2_0, c->theta0, 0.0f);
    al_force_pi_init(&board->force, c->force_integral0);
    al_low_pass_init(&board->filter);
    al_aivsde_init(&board->ankle_rate, ankle_counts, c->k_r0);
    al_aivsde_init(&board->knee_rate, knee_counts, c->k_r0);
    board->knee_counts = board->ankle_counts = 0;
    board->adc = 0u;
    board->measured_n = 0.0f;
    board->q1 = board->q2 = board->dq1 = board->dq2 = 0.0f;
    board->set_point_n = 0.0f;
    board->current_a = 0.0f;
    board->limited = 0u;
    board->ticks = 0u;
}

/* A reading as a number, or NaN when no working sensor gives it: the laws' fault path. */
static float reading(int32_t counts, int32_t low, int32_t high) {
    return (counts >= low && counts <= high) ? (float)counts : NAN;
}

/* The joints' words into the board (counts, q1, q2); the counts as numbers for the estimators
 * (NaN where no working encoder gives them). */
static void angles(al_knee_board *b, const al_knee_board_config *c, int32_t ankle_counts,
                   float *ankle, float *knee) {
    b->ankle_counts = ankle_counts;
    b->knee_counts = al_hal_knee_encoder_counts();
    *ankle = reading(ankle_counts, c->ankle_counts_min, c->ankle_counts_max);
    *knee = reading(b->knee_counts, c->knee_counts_min, c->knee_counts_max);
    b->q1 = *ankle * c->rad_per_count;
    b->q2 = *knee * c->rad_per_count;
}

static void sense(al_knee_board *b, const al_knee_board_config *c, int32_t ankle_counts) {
    float ankle, knee;
    angles(b, c, ankle_counts, &ankle, &knee);
    b->dq1 = al_aivsde_step(&c->estimator, &b->ankle_rate, ankle, c->fast_period_s) * c->rad_per_count;
    b->dq2 = al_aivsde_step(&c->estimator, &b->knee_rate, knee, c->fast_period_s) * c->rad_per_count;
}

void al_knee_board_read(al_knee_board *b, const al_knee_board_config *c, int32_t ankle_counts) {
    float ankle, knee;
    angles(b, c, ankle_counts, &ankle, &knee);
    b->adc = al_hal_load_cell_adc();
    b->current_a = 0.0f;
    b->limited = 0u;
}

void al_knee_board_enter_damping(al_knee_board *b, const al_knee_board_config *c,
                                 int32_t ankle_counts) {
    float ankle, knee;
    angles(b, c, ankle_counts, &ankle, &knee);
    /* an unreadable angle starts its estimator at 0 counts: its fault path holds it there */
    al_aivsde_init(&b->ankle_rate, isfinite(ankle) ? ankle : 0.0f, c->k_r0);
    al_aivsde_init(&b->knee_rate, isfinite(knee) ? knee : 0.0f, c->k_r0);
    al_low_pass_init(&b->filter); /* primed by its first good reading */
    al_force_pi_init(&b->force, 0.0f);
    b->set_point_n = 0.0f;
}

/* The trajectory's phase omega t + phi at the board's tick, in [0, 2 pi): the time in double
 * (exact to the tick for any run a uint32 count of ticks holds, 49 days) and wrapped before it
 * is rounded to float, so the reference is as exact in a run's tenth hour as in its first (in
 * float, (float)ticks * period stops counting single ticks after 4.6 h). */
static float trajectory_phase(const al_knee_board_config *c, uint32_t ticks) {
    const double t = (double)ticks * (double)c->fast_period_s;
    const double two_pi = 6.283185307179586;
    const double phase = fmod((double)c->omega_rad_per_s * t + (double)c->phase_rad, two_pi);
    return (float)(phase < 0.0 ? phase + two_pi : phase);
}

static void knee_law(al_knee_board *b, const al_knee_board_config *c) {
    float s, co;
    al_sincosf(trajectory_phase(c, b->ticks), &s, &co);
    const float a = c->amplitude_rad, w = c->omega_rad_per_s;
    static const float no_velocity[2] = {0.0f, 0.0f};
    b->set_point_n = al_knee_step(&c->knee, &b->knee, b->q1, b->q2, b->dq1, b->dq2, no_velocity,
                                  c->offset_rad + a * s, a * w * co, -a * w * w * s,
                                  c->knee.period_s);
}

static void act(al_knee_board *b, const al_knee_board_config *c) {
    const uint32_t adc = al_hal_load_cell_adc();
    b->adc = adc;
    const float counts = adc <= c->adc_max_counts ? (float)adc : NAN;
    /* A bad reading: the filter holds, and so does the force loop (NaN in, a fault counted). */
    const float filtered = al_low_pass_step(&c->filter, &b->filter, counts, c->fast_period_s);
    b->measured_n = (filtered - c->zero_force_counts) / c->counts_per_newton;
    const float measured = isfinite(counts) ? filtered : NAN;
    const float desired = c->zero_force_counts + c->counts_per_newton * b->set_point_n;
    const float command = al_force_pi_step(&c->force, &b->force, measured, desired, c->fast_period_s);
    int side = 0;
    b->current_a = al_saturate(c->command_sign * command, -c->peak_current_a, c->peak_current_a,
                               &side);
    /* at the limit, cut or not: with the PI's anti-windup its command stops at the limit */
    b->limited = side != 0 || fabsf(b->current_a) >= c->peak_current_a;
    al_hal_set_drive(fabsf(b->current_a) / c->peak_current_a, b->current_a >= 0.0f);
}

void al_knee_board_tick(al_knee_board *b, const al_knee_board_config *c, int32_t ankle_counts) {
    sense(b, c, ankle_counts);
    if (b->ticks % c->ticks_per_knee_period == 0u) {
        knee_law(b, c);
    }
    act(b, c);
    b->ticks += 1u;
}

void al_knee_board_damp(al_knee_board *b, const al_knee_board_config *c, int32_t ankle_counts,
                        float damping_nm_s_per_rad) {
    sense(b, c, ankle_counts);
    /* The force that gives the torque -b dq2 through the moment arm; held where unknown. */
    const float force = -damping_nm_s_per_rad * b->dq2 / al_moment_arm(&c->knee.knee_actuator, b->q2);
    if (isfinite(force)) {
        b->set_point_n = force;
    }
    act(b, c);
    b->ticks += 1u;
}
