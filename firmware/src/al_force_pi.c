/* (4.1)-(4.2), (5.41)-(5.42) with conditional-integration anti-windup:
 * adaptleg.control.force_pi.force_pi_step. */
#include "al_force_pi.h"

void al_force_pi_init(al_force_pi_state *state, float integral) {
    state->version = AL_STATE_VERSION;
    state->integral = integral;
    state->output = 0.0f;
    state->fault_count = 0u;
}

float al_force_pi_step(const al_force_pi_params *params, al_force_pi_state *state,
                       float measured, float desired, float dt) {
    if (!(isfinite(measured - desired) && al_valid_period(dt))) {
        state->fault_count += 1u;
        return state->output;
    }
    const float error = measured - desired; /* (4.1) */
    const float kp = fminf(params->kp + params->kp_slope * fabsf(error), params->kp_max); /* (5.42) */
    float integral = state->integral + error * dt;
    int side = 0;
    float output = al_saturate(kp * error + params->ki * integral, params->output_min,
                               params->output_max, &side);
    if (!al_integration_allowed(side, params->ki * error)) {
        integral = state->integral;
        output = al_saturate(kp * error + params->ki * integral, params->output_min,
                             params->output_max, &side);
    }
    if (!isfinite(output)) { /* finite inputs that overflowed */
        state->fault_count += 1u;
        return state->output;
    }
    state->integral = integral;
    state->output = output;
    state->fault_count = 0u;
    return output;
}
