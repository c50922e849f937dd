/* The knee's adaptive torque controller (5.22)-(5.28), phi = q1 + q2, at the knee board's
 * 100 Hz, with its reference model advanced by the transition computed once for that period. */
#ifndef AL_KNEE_ADAPTIVE_H
#define AL_KNEE_ADAPTIVE_H

#include "al_common.h"
#include "al_moment_arm.h"

#define AL_KNEE_THETA_SIZE 3

typedef struct {
    float omega_n, zeta, lambda_p;  /* reference model (5.8)-(5.15) */
    float period_s;                 /* the period the transition is for [s] */
    float transition[6];            /* Phi row-major (4), Gamma (2) over period_s */
    float stiffness, damping;       /* K_1 [N m/rad], K_2 [N m s/rad] */
    float adaptation_gain[AL_KNEE_THETA_SIZE]; /* Gamma of (5.26)-(5.28) */
    float theta_max, theta_epsilon; /* projection (3.75); INFINITY: none */
    al_actuator_geometry knee_actuator;
    uint32_t use_knee_velocity_term; /* the v_K x P term of (5.22) */
    float gravity_m_per_s2;
} al_knee_params;

typedef struct {
    uint32_t version;
    float reference_position, reference_velocity; /* q_r, dq_r [rad, rad/s] */
    float theta[AL_KNEE_THETA_SIZE];
    float adaptation_rate[AL_KNEE_THETA_SIZE];
    float error, velocity_error; /* e, e_v */
    float desired_torque;        /* tau_d [N m] */
    float force;                 /* F_A [N], the output */
    uint32_t fault_count;
} al_knee_state;

void al_knee_init(al_knee_state *state, float q2_0, const float theta0[AL_KNEE_THETA_SIZE],
                  float dq2_0);

/* One sample: ankle and knee angles [rad] and rates [rad/s], the knee's velocity v_K [m/s]
 * (only with the v_K x P term), the desired knee angle and its derivatives -> F_A [N].
 * A period other than params->period_s is a fault: the board runs at its configured rate. */
float al_knee_step(const al_knee_params *params, al_knee_state *state, float q1, float q2,
                   float dq1, float dq2, const float knee_velocity[2], float qd, float dqd,
                   float ddqd, float dt);

#endif
