/* adaptleg firmware: what every controller and estimator step shares.
 *
 * C99, float32 throughout, static memory only. Every state is a struct with a version field;
 * a step updates its state in place. A step given a non-finite measurement, or a period that
 * cannot be one, holds its output, freezes its adaptation, integrators and filters, and counts
 * the fault (fault_count: consecutive faulty steps, 0 after a good one) -- the behaviour of the
 * Python steps of adaptleg.control (docs/design.md, section 4 and D10). */
#ifndef AL_COMMON_H
#define AL_COMMON_H

#include <math.h>
#include <stdint.h>

/* The layout of every state struct; a host checks it before reading a state (telemetry). */
#define AL_STATE_VERSION 1u

/* A period above this is no controller's (docs/design.md D10). */
#define AL_MAX_PERIOD_S 1.0f

static inline int al_valid_period(float dt) {
    return isfinite(dt) && dt > 0.0f && dt <= AL_MAX_PERIOD_S;
}

/* The clipped command; *side is -1 at the low limit, +1 at the high one, 0 inside. */
static inline float al_saturate(float command, float low, float high, int *side) {
    if (command > high) {
        *side = 1;
        return high;
    }
    if (command < low) {
        *side = -1;
        return low;
    }
    *side = 0;
    return command;
}

/* Conditional integration: no integration that drives a saturated output further out. */
static inline int al_integration_allowed(int side, float output_change) {
    return side == 0 || (float)side * output_change < 0.0f;
}

#endif
