/* (5.38)-(5.40): adaptleg.estimation.aivsde.aivsde_step. */
#include "al_aivsde.h"

void al_aivsde_init(al_aivsde_state *state, float r0, float k_r0) {
    state->version = AL_STATE_VERSION;
    state->x0 = r0;
    state->integral = 0.0f;
    state->k_r = k_r0;
    state->estimate = 0.0f;
    state->fault_count = 0u;
}

float al_aivsde_step(const al_aivsde_params *params, al_aivsde_state *state, float r, float dt) {
    if (!(isfinite(r) && al_valid_period(dt))) {
        state->fault_count += 1u;
        return state->estimate;
    }
    const float error = r - state->x0;
    const float sigma = params->k2 * error + params->k1 * state->integral; /* (5.39) */
    const float sign = sigma > 0.0f ? 1.0f : (sigma < 0.0f ? -1.0f : 0.0f);
    const float x1 = state->k_r * sign + params->kb * sigma
                     - params->k1 / params->k2 * state->x0; /* (5.38) */
    const float x0 = state->x0 + x1 * dt, integral = state->integral + error * dt;
    if (!isfinite(x1 + x0 + integral)) { /* a finite input that overflowed: a fault too */
        state->fault_count += 1u;
        return state->estimate;
    }
    if (fabsf(sigma) >= params->mu) {
        state->k_r += params->alpha_r * dt; /* (5.40) */
    }
    state->x0 = x0;
    state->integral = integral;
    state->estimate = x1;
    state->fault_count = 0u;
    return x1;
}
