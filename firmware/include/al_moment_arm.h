/* The moment arm f_m(q) of a linear actuator about its joint, the closed form of (3.8). */
#ifndef AL_MOMENT_ARM_H
#define AL_MOMENT_ARM_H

#include "al_common.h"

/* The actuator's two pivots in the joint's frames [m] (ActuatorGeometry of adaptleg.models). */
typedef struct {
    float x1, y1, x2, y2;
} al_actuator_geometry;

/* Joint torque per unit actuator force [m] at joint angle q [rad]. */
float al_moment_arm(const al_actuator_geometry *geometry, float q);

#endif
