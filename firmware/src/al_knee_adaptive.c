/* (5.22)-(5.28): adaptleg.control.knee_adaptive.knee_adaptive_step, in float32. */
#include "al_knee_adaptive.h"

#include "al_knee_regressor_expr.h" /* Y and v_K x P, generated from the knee model */
#include "al_projection.h"
#include "al_trig.h"

void al_knee_init(al_knee_state *state, float q2_0, const float theta0[AL_KNEE_THETA_SIZE],
                  float dq2_0) {
    state->version = AL_STATE_VERSION;
    state->reference_position = q2_0;
    state->reference_velocity = dq2_0;
    for (int i = 0; i < AL_KNEE_THETA_SIZE; ++i) {
        state->theta[i] = theta0[i];
        state->adaptation_rate[i] = 0.0f;
    }
    state->error = 0.0f;
    state->velocity_error = 0.0f;
    state->desired_torque = 0.0f;
    state->force = 0.0f;
    state->fault_count = 0u;
}

static float held(al_knee_state *state) {
    state->fault_count += 1u;
    return state->force;
}

float al_knee_step(const al_knee_params *p, al_knee_state *state, float q1, float q2, float dq1,
                   float dq2, const float knee_velocity[2], float qd, float dqd, float ddqd,
                   float dt) {
    /* A sum is non-finite when any term is (or overflows, itself a fault). */
    const float inputs = q1 + q2 + dq1 + dq2 + qd + dqd + ddqd + knee_velocity[0] + knee_velocity[1];
    if (!(isfinite(inputs) && al_valid_period(dt)) || dt != p->period_s) {
        return held(state);
    }
    const float wn = p->omega_n, zeta = p->zeta;
    const float r = wn * wn * qd + 2.0f * zeta * wn * dqd + ddqd; /* (5.10) */
    const float position = state->reference_position, velocity = state->reference_velocity;
    const float e = q2 - position;                              /* (5.13) */
    const float qrv = velocity - p->lambda_p * e;               /* (5.14) */
    const float acceleration = -wn * wn * position - 2.0f * zeta * wn * velocity + r;
    const float dqrv = acceleration - p->lambda_p * (dq2 - velocity); /* (5.29) */
    const float ev = dq2 - qrv;                                 /* (5.15) */
    const float *m = p->transition;                             /* (5.8), r held */
    const float next_position = m[0] * position + m[1] * velocity + m[4] * r;
    const float next_velocity = m[2] * position + m[3] * velocity + m[5] * r;
    const float phi = q1 + q2;
    float s, c;
    al_sincosf(phi, &s, &c);
    const float *theta = state->theta;
    float y[AL_KNEE_THETA_SIZE];
    al_knee_regressor_expr(c, s, dqrv, y);                      /* (5.24)-(5.25) */
    const float tau_d = theta[2] * dqrv - p->stiffness * e - p->damping * ev; /* (5.23) */
    float numerator = tau_d + theta[0] * y[0] + theta[1] * y[1];
    if (p->use_knee_velocity_term) {
        numerator += al_knee_coupling_expr(theta, c, s, dq1 + dq2, knee_velocity[0],
                                           knee_velocity[1], p->gravity_m_per_s2);
    }
    const float force = numerator / al_moment_arm(&p->knee_actuator, q2); /* (5.22) */
    float rate[AL_KNEE_THETA_SIZE], next_theta[AL_KNEE_THETA_SIZE];
    for (int i = 0; i < AL_KNEE_THETA_SIZE; ++i) {
        rate[i] = -p->adaptation_gain[i] * ev * y[i]; /* (5.26)-(5.28) */
    }
    al_projected_euler_step(next_theta, theta, rate, AL_KNEE_THETA_SIZE, dt, p->theta_max,
                            p->theta_epsilon);
    if (!isfinite(force + next_theta[0] + next_theta[1] + next_theta[2])) {
        return held(state); /* finite inputs that overflowed */
    }
    state->reference_position = next_position;
    state->reference_velocity = next_velocity;
    for (int i = 0; i < AL_KNEE_THETA_SIZE; ++i) {
        state->theta[i] = next_theta[i];
        state->adaptation_rate[i] = rate[i];
    }
    state->error = e;
    state->velocity_error = ev;
    state->desired_torque = tau_d;
    state->force = force;
    state->fault_count = 0u;
    return force;
}
