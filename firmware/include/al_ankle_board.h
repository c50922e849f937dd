/* The ankle board (thesis sec. 2.2.3): every 1 ms tick it reads the ankle's pitch and roll
 * encoders and the knee angle relayed by the host, sets the pitch's desired angle by the squat
 * law q_1,d = slope q_2 (5.47) (roll: 0), runs the PID (5.36) with the mixing (5.37) and commands
 * the two ankle drives. */
#ifndef AL_ANKLE_BOARD_H
#define AL_ANKLE_BOARD_H

#include "al_ankle_pid.h"

typedef struct {
    al_ankle_pid_params pid;
    float fast_period_s;   /* the tick: 1 ms */
    float rad_per_count;   /* of the encoders */
    float squat_slope;     /* (5.47); 0 holds the ankle at q_1,d = 0 */
    float command_sign;    /* the drives' sign: current = sign * command */
    float peak_current_a;  /* the drives' limit; the duty is |current| / peak */
    float pitch_integral0; /* the start: the integral that holds the leg */
    int32_t counts_min, counts_max; /* an encoder word outside these: no reading (NaN) */
} al_ankle_board_config;

typedef struct {
    uint32_t version;
    al_ankle_pid_state pid;
    int32_t pitch_counts, roll_counts, knee_counts; /* the last words (the knee's relayed) */
    float pitch, roll, knee; /* the last readings [rad] */
    float held[2];           /* damping mode: the angles at its start [rad] */
    uint32_t damping;        /* 1 once damping mode has started */
    float desired_pitch;     /* q_1,d [rad] */
    float current_a[2];      /* actuators 1 and 2, after the limit [A] */
    uint32_t limited;        /* 1 when the limit cut either */
    uint32_t ticks;
} al_ankle_board;

void al_ankle_board_init(al_ankle_board *board, const al_ankle_board_config *config);
/* One 1 ms tick; knee_counts: the knee's encoder word as last relayed (sec. 2.2.3). */
void al_ankle_board_tick(al_ankle_board *board, const al_ankle_board_config *config,
                         int32_t knee_counts);
/* Idle and fault: read the encoders into the board's fields for the checks, nothing driven. */
void al_ankle_board_read(al_ankle_board *board, const al_ankle_board_config *config,
                         int32_t knee_counts);
/* One tick of damping mode: both actuators damp the ankle's motion, i = -damping dq; its first
 * tick after ``damping`` was cleared holds the angles it reads and starts the PID from zero. */
void al_ankle_board_damp(al_ankle_board *board, const al_ankle_board_config *config,
                         int32_t knee_counts, float damping_a_s_per_rad);

#endif
