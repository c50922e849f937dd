/* The boards' safety layer (docs/design.md D14): what stops a run and what a stop leaves.
 *
 * Anchors: moteus's command timeout (no command for the timeout -> a damping mode, latched) and
 * libfranka's 1 kHz contract (a run stops after about 20 missed cycles). A fault stops the run
 * and is latched until the host clears it; the drives are then at zero current, or damping
 * after a lost heartbeat. */
#ifndef AL_SAFETY_H
#define AL_SAFETY_H

#include <stdint.h>

typedef struct {
    uint32_t heartbeat_timeout_ticks; /* no valid host frame for this long: damping (100 ms) */
    uint32_t relay_timeout_ticks;     /* no relayed position for this long while running */
    uint32_t fault_ticks;             /* N consecutive bad readings or ticks at the limit: stop */
    float joint_min_rad, joint_max_rad; /* the board's joint's range: outside it, stop */
    float stuck_motion_rad; /* the reference moved this far and the encoder did not: stuck */
    float damping_gain;     /* damping mode's gain: N m s/rad (knee), A s/rad (ankle) */
} al_safety_config;

typedef struct {
    uint32_t ticks_since_host, ticks_since_relay;
    uint32_t bad_encoder, bad_sensor, at_limit; /* consecutive ticks */
    int32_t still_counts;      /* the encoder's reading when it last changed */
    float reference_at_still;  /* the reference then */
} al_safety_state;

void al_safety_init(al_safety_state *s, int32_t counts, float reference);
/* A consecutive count: +1 when bad, else 0; 1 when it reached the configured N. */
int al_safety_count(uint32_t *count, int bad, const al_safety_config *c);
/* 1 when the reference has moved stuck_motion_rad since the reading last changed. */
int al_safety_encoder_stuck(al_safety_state *s, const al_safety_config *c, int32_t counts,
                            float reference);
int al_safety_outside(const al_safety_config *c, float q);

#endif
