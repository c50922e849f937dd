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
} al_ankle_board_config;

typedef struct {
    uint32_t version;
    al_ankle_pid_state pid;
    float pitch, roll, knee; /* the last readings [rad] */
    float desired_pitch;     /* q_1,d [rad] */
    float current_a[2];      /* actuators 1 and 2, after the limit [A] */
    uint32_t limited;        /* 1 when the limit cut either */
    uint32_t ticks;
} al_ankle_board;

void al_ankle_board_init(al_ankle_board *board, const al_ankle_board_config *config);
void al_ankle_board_tick(al_ankle_board *board, const al_ankle_board_config *config);

#endif
