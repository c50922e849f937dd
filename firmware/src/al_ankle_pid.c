/* (5.36)-(5.37) with conditional-integration anti-windup: adaptleg.control.ankle_pid. */
#include "al_ankle_pid.h"

void al_ankle_pid_init(al_ankle_pid_state *state, float pitch_integral) {
    state->version = AL_STATE_VERSION;
    for (int i = 0; i < 2; ++i) {
        state->integral[i] = 0.0f;
        state->previous_error[i] = 0.0f;
        state->derivative[i] = 0.0f;
        state->currents[i] = 0.0f;
    }
    state->integral[0] = pitch_integral;
    state->primed = 0u;
    state->fault_count = 0u;
}

/* (5.37): i1 = -(u_p + u_r), i2 = -(u_p - u_r). */
static void mix(float u_pitch, float u_roll, float *c1, float *c2) {
    *c1 = -(u_pitch + u_roll);
    *c2 = -(u_pitch - u_roll);
}

static void currents(const al_ankle_pid_params *p, const float e[2], const float integral[2],
                     const float derivative[2], float out[2], int side[2]) {
    const float u_pitch = p->kp[0] * e[0] + p->ki[0] * integral[0] + p->kd[0] * derivative[0];
    const float u_roll = p->kp[1] * e[1] + p->ki[1] * integral[1] + p->kd[1] * derivative[1];
    float c1, c2;
    mix(u_pitch, u_roll, &c1, &c2);
    out[0] = al_saturate(c1, p->current_min, p->current_max, &side[0]);
    out[1] = al_saturate(c2, p->current_min, p->current_max, &side[1]);
}

void al_ankle_pid_step(const al_ankle_pid_params *p, al_ankle_pid_state *s, const float q[2],
                       const float qd[2], float dt) {
    const int finite = isfinite(q[0]) && isfinite(q[1]) && isfinite(qd[0]) && isfinite(qd[1]);
    if (!(finite && al_valid_period(dt)) || dt != p->period_s) {
        s->fault_count += 1u;
        return;
    }
    float e[2], integral[2], derivative[2], out[2];
    int side[2];
    for (int i = 0; i < 2; ++i) {
        e[i] = q[i] - qd[i];
        const float raw = s->primed ? (e[i] - s->previous_error[i]) / dt : 0.0f;
        derivative[i] = s->derivative[i] + p->derivative_alpha * (raw - s->derivative[i]);
        integral[i] = s->integral[i] + e[i] * dt;
    }
    currents(p, e, integral, derivative, out, side);
    float step1, step2;
    mix(p->ki[0] * e[0] * dt, p->ki[1] * e[1] * dt, &step1, &step2);
    if (!(al_integration_allowed(side[0], step1) && al_integration_allowed(side[1], step2))) {
        integral[0] = s->integral[0];
        integral[1] = s->integral[1];
        currents(p, e, integral, derivative, out, side);
    }
    for (int i = 0; i < 2; ++i) {
        s->integral[i] = integral[i];
        s->previous_error[i] = e[i];
        s->derivative[i] = derivative[i];
        s->currents[i] = out[i];
    }
    s->primed = 1u;
    s->fault_count = 0u;
}
