/* The parameter projection (3.74)-(3.76) with a projected Euler step. */
#ifndef AL_PROJECTION_H
#define AL_PROJECTION_H

#include "al_common.h"

/* out = theta + dt Proj(theta, y), scaled back onto the bound if the step left it;
 * theta_max = INFINITY: plain Euler. out must not alias theta. */
void al_projected_euler_step(float *out, const float *theta, const float *y, int n, float dt,
                             float theta_max, float epsilon);

#endif
