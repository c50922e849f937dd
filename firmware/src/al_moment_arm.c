/* (3.8): f_m(q) = l_A . dl_A/dq / |l_A| -- its expression generated from the symbolic model
 * (generated/al_moment_arm_expr.h, adaptleg.firmware.generated_expressions). */
#include "al_moment_arm.h"

#include "al_moment_arm_expr.h"
#include "al_trig.h"

float al_moment_arm(const al_actuator_geometry *g, float q) {
    float s, c;
    al_sincosf(q, &s, &c);
    return al_moment_arm_expr(g->x1, g->y1, g->x2, g->y2, s, c);
}
