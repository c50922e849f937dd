/* The adaptive integral variable-structure derivative estimator (5.38)-(5.40). */
#ifndef AL_AIVSDE_H
#define AL_AIVSDE_H

#include "al_common.h"

typedef struct {
    float k1, k2, kb; /* > 0 */
    float alpha_r, mu; /* >= 0 */
} al_aivsde_params;

typedef struct {
    uint32_t version;
    float x0;       /* the tracked signal */
    float integral; /* of (r - x0) */
    float k_r;      /* the adaptive switching gain */
    float estimate; /* the last estimate of dr/dt */
    uint32_t fault_count;
} al_aivsde_state;

void al_aivsde_init(al_aivsde_state *state, float r0, float k_r0);
float al_aivsde_step(const al_aivsde_params *params, al_aivsde_state *state, float r, float dt);

#endif
