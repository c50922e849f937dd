/* The single-pole software low-pass filter of the knee force loop (5.4.4). */
#ifndef AL_LOW_PASS_H
#define AL_LOW_PASS_H

#include "al_common.h"

/* alpha = 1 - exp(-2 pi f_c T) for the board's period T, computed by the configuration (a
 * C library's expm1f differs between builds in its last bit); another period is a fault. */
typedef struct {
    float cutoff_hz;
    float period_s;
    float alpha;
} al_low_pass_params;

typedef struct {
    uint32_t version;
    float value;  /* the last input */
    float output; /* the last output */
    uint32_t primed; /* 0 until the first good sample */
    uint32_t fault_count;
} al_low_pass_state;

void al_low_pass_init(al_low_pass_state *state);
float al_low_pass_step(const al_low_pass_params *params, al_low_pass_state *state, float x,
                       float dt);

#endif
