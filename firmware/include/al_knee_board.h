/* The knee board (thesis sec. 2.2.3, Fig. 5.9): every 1 ms tick it reads the encoders (its own
 * and the relayed ankle's) and the load cell through the HAL, estimates both joint rates with
 * the AIVSDE in counts, runs the knee's adaptive torque controller every tenth tick (100 Hz) --
 * its force, held, the set point of -- the low-pass-filtered, gain-scheduled PI force loop
 * (1 kHz), and commands the drive. */
#ifndef AL_KNEE_BOARD_H
#define AL_KNEE_BOARD_H

#include "al_aivsde.h"
#include "al_force_pi.h"
#include "al_knee_adaptive.h"
#include "al_low_pass.h"

typedef struct {
    al_knee_params knee;          /* its period: ticks_per_knee_period fast periods */
    al_force_pi_params force;     /* in load-cell counts */
    al_low_pass_params filter;    /* for the fast period */
    al_aivsde_params estimator;   /* in encoder counts */
    float fast_period_s;          /* the tick: 1 ms */
    uint32_t ticks_per_knee_period; /* 10: the knee law at 100 Hz */
    float rad_per_count;          /* 2 pi / 2^bits of the encoders */
    /* Readings a working sensor can give (the encoders' words, the ADC's range); any other is
     * a fault: the laws that read it hold. */
    int32_t knee_counts_min, knee_counts_max, ankle_counts_min, ankle_counts_max;
    uint32_t adc_max_counts;      /* 4095: the 12-bit ADC's top */
    float counts_per_newton, zero_force_counts; /* the load-cell chain's calibration */
    float command_sign;           /* the drive's sign: current = sign * command */
    float peak_current_a;         /* the drive's limit; the duty is |current| / peak */
    /* The knee's desired angle q_d = offset + amplitude sin(omega t + phase) [rad] (until the
     * host link sends trajectories). */
    float offset_rad, amplitude_rad, omega_rad_per_s, phase_rad;
    /* The start: the knee law's q2(0), theta(0); the PI integral and the estimators' k_r(0). */
    float q2_0, theta0[AL_KNEE_THETA_SIZE], force_integral0, k_r0;
} al_knee_board_config;

typedef struct {
    uint32_t version;
    al_knee_state knee;
    al_force_pi_state force;
    al_low_pass_state filter;
    al_aivsde_state ankle_rate, knee_rate;
    int32_t knee_counts, ankle_counts; /* the last encoder words (the ankle's relayed) */
    uint32_t adc;           /* the last load-cell reading [counts] */
    float measured_n;       /* the filtered load cell, calibrated [N] */
    float q1, q2, dq1, dq2; /* the last measurements [rad, rad/s] */
    float set_point_n;      /* the knee law's force, held between its samples */
    float current_a;        /* the drive's last current command, after the limit */
    uint32_t limited;       /* 1 when the limit cut it */
    uint32_t ticks;
} al_knee_board;

/* The start of a run: the joints' angles in counts give the estimators their x0. */
void al_knee_board_init(al_knee_board *board, const al_knee_board_config *config,
                        float ankle_counts, float knee_counts);
/* One 1 ms tick, through the HAL; ankle_counts: the ankle's encoder word as the host (or the
 * ankle board) last relayed it (sec. 2.2.3). */
void al_knee_board_tick(al_knee_board *board, const al_knee_board_config *config,
                        int32_t ankle_counts);
/* Entering damping (from any mode): the estimators start from the measured angles, the filter
 * from its next reading, the force loop from a zero integral and set point. */
void al_knee_board_enter_damping(al_knee_board *board, const al_knee_board_config *config,
                                 int32_t ankle_counts);
/* Idle and fault: read the sensors into the board's fields (counts, q1, q2, adc) for the
 * checks, nothing driven (current and the limit flag zero). */
void al_knee_board_read(al_knee_board *board, const al_knee_board_config *config,
                        int32_t ankle_counts);
/* One tick of damping mode: the force loop holds the torque -damping dq2 (no knee law). */
void al_knee_board_damp(al_knee_board *board, const al_knee_board_config *config,
                        int32_t ankle_counts, float damping_nm_s_per_rad);

#endif
