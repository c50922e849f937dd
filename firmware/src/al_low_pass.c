/* y += alpha (x - y), alpha = 1 - exp(-2 pi f_c dt): adaptleg.estimation.filters.low_pass_step. */
#include "al_low_pass.h"

void al_low_pass_init(al_low_pass_state *state) {
    state->version = AL_STATE_VERSION;
    state->value = 0.0f;
    state->output = 0.0f;
    state->primed = 0u;
    state->fault_count = 0u;
}

float al_low_pass_step(const al_low_pass_params *params, al_low_pass_state *state, float x,
                       float dt) {
    if (!(isfinite(x) && al_valid_period(dt)) || dt != params->period_s) {
        state->fault_count += 1u;
        return state->output;
    }
    state->fault_count = 0u;
    if (!state->primed) {
        state->value = x;
        state->output = x;
        state->primed = 1u;
        return x;
    }
    state->value = x;
    state->output += params->alpha * (x - state->output);
    return state->output;
}
