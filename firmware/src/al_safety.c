/* The safety layer's checks: consecutive counts, limits, the stuck encoder (al_safety.h). */
#include "al_safety.h"

#include <math.h>

void al_safety_init(al_safety_state *s, int32_t counts, float reference) {
    s->ticks_since_host = s->ticks_since_relay = 0u;
    s->bad_encoder = s->bad_sensor = s->at_limit = 0u;
    s->still_counts = counts;
    s->reference_at_still = reference;
}

int al_safety_count(uint32_t *count, int bad, const al_safety_config *c) {
    *count = bad ? *count + 1u : 0u;
    return *count >= c->fault_ticks;
}

int al_safety_encoder_stuck(al_safety_state *s, const al_safety_config *c, int32_t counts,
                            float reference) {
    if (counts != s->still_counts) {
        s->still_counts = counts;
        s->reference_at_still = reference;
        return 0;
    }
    return fabsf(reference - s->reference_at_still) >= c->stuck_motion_rad;
}

int al_safety_outside(const al_safety_config *c, float q) {
    return !(q >= c->joint_min_rad && q <= c->joint_max_rad); /* NaN: outside */
}
