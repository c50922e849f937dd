/* (3.8): f_m(q) = ((x2 y1 - x1 y2) cos q + (x1 x2 + y1 y2) sin q) / |l_A(q)|:
 * adaptleg.models.actuator_geometry.length_and_moment_arm. */
#include "al_moment_arm.h"

#include "al_trig.h"

float al_moment_arm(const al_actuator_geometry *g, float q) {
    float s, c;
    al_sincosf(q, &s, &c);
    const float numerator = (g->x2 * g->y1 - g->x1 * g->y2) * c + (g->x1 * g->x2 + g->y1 * g->y2) * s;
    const float dx = g->x2 - g->x1 * c + g->y1 * s;
    const float dy = g->y1 * c - g->y2 + g->x1 * s;
    return numerator / sqrtf(dx * dx + dy * dy);
}
