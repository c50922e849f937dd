/* The gain-scheduled PI force loop (4.1)-(4.2), (5.41)-(5.42), output-limited. */
#ifndef AL_FORCE_PI_H
#define AL_FORCE_PI_H

#include "al_common.h"

typedef struct {
    float kp, ki;       /* k_p [A/count], k_I [A/(count s)] */
    float kp_slope;     /* epsilon of (5.42) [A/count^2]; 0: plain PI */
    float kp_max;       /* the bound of k_p,m (INFINITY: none) */
    float output_min, output_max; /* [A] (+-INFINITY: unsaturated) */
} al_force_pi_params;

typedef struct {
    uint32_t version;
    float integral; /* of the error [count s] */
    float output;   /* the last command [A] */
    uint32_t fault_count;
} al_force_pi_state;

void al_force_pi_init(al_force_pi_state *state, float integral);
float al_force_pi_step(const al_force_pi_params *params, al_force_pi_state *state,
                       float measured, float desired, float dt);

#endif
