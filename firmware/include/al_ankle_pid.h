/* The ankle's pitch and roll PID (5.36) with the two-actuator mixing (5.37). */
#ifndef AL_ANKLE_PID_H
#define AL_ANKLE_PID_H

#include "al_common.h"

typedef struct {
    float kp[2], ki[2], kd[2]; /* (pitch, roll) [A/rad, A/(rad s), A s/rad] */
    float period_s;            /* the board's period; another is a fault */
    float derivative_alpha;    /* 1 - exp(-T/tau) of the derivative filter (1: none) */
    float current_min, current_max; /* [A] */
} al_ankle_pid_params;

typedef struct {
    uint32_t version;
    float integral[2], previous_error[2], derivative[2];
    float currents[2]; /* the two actuators' commands [A], the output */
    uint32_t primed;   /* 0 until the first good sample (no derivative yet) */
    uint32_t fault_count;
} al_ankle_pid_state;

void al_ankle_pid_init(al_ankle_pid_state *state, float pitch_integral);
/* One sample: measured and desired (pitch, roll) [rad] -> state->currents [A]. */
void al_ankle_pid_step(const al_ankle_pid_params *params, al_ankle_pid_state *state,
                       const float q[2], const float qd[2], float dt);

#endif
