/* What both boards' programs share: the mode, the latched fault, the host link and its
 * watchdog, the relayed position, and the handling of the messages every board answers
 * (docs/protocol.md). The board's own messages (start, set_gain, set_trajectory) go to its
 * program through al_program_handle's result. */
#ifndef AL_PROGRAM_H
#define AL_PROGRAM_H

#include "al_link.h"
#include "al_messages.h"
#include "al_safety.h"

/* A tick late now and then (a burst of frames) is made up by the next; this many in a row mean
 * the program's work does not fit its period. */
#define AL_LATE_TICKS 3u

typedef struct {
    uint8_t board;     /* AL_BOARD_* */
    uint8_t mode;      /* AL_MODE_* */
    uint8_t fault;     /* AL_FAULT_*: the last; latched while mode is fault or damping after it */
    uint8_t fast_telemetry;
    uint8_t last_mode; /* the mode at the end of the last tick: a board enters a mode once */
    uint8_t restart;   /* AL_RESTART_*: why the board started (boot, hello_reply) */
    uint16_t config_crc;
    al_link link;
    al_link peer;           /* the other board, for the position relay board to board */
    al_safety_state safe;
    int32_t relayed_counts; /* the other board's joint, as last relayed */
    uint32_t relayed_tick;  /* the other board's tick of that reading */
    uint32_t relayed;       /* 1 once a relay has arrived this run */
    uint32_t ticks;         /* since power-up */
    uint32_t late_ticks;    /* consecutive ticks that began after their period had come */
    /* The last acked command: a host that missed its ack sends the same frame again, and gets
     * the same ack without the command running twice (at most once, however often sent). */
    uint16_t acked_sequence;
    uint8_t acked_type; /* 0: none since power-up */
    uint8_t acked_status;
} al_program;

/* Power-up: idle, drives off; the boot message queued. */
void al_program_init(al_program *p, uint8_t board, uint16_t config_crc);
/* The next host frame the program must act on itself (start, set_gain, set_trajectory): 1 and
 * the frame, after the common ones were answered; 0 when there is none. Feeds the watchdog. */
int al_program_next(al_program *p, al_frame *frame, uint8_t relayed_joint);
/* Answer a command (and remember the answer, for a repeat of the same frame). */
void al_program_ack(al_program *p, const al_frame *frame, uint8_t status);
/* Enter a safe mode with a fault: reported once, latched. */
void al_program_trip(al_program *p, uint8_t fault, float value, uint8_t mode);
/* Before a tick: whether it began late (al_hal_wait_for_tick). AL_LATE_TICKS in a row and the
 * program cannot keep its rate: fault tick_overrun, drives off. */
void al_program_timing(al_program *p, int late);
/* 1 in the first tick of mode ``mode`` (the board's program then prepares it). */
int al_program_entered(const al_program *p, uint8_t mode);
/* The watchdogs of a running board: 1 when one tripped (the program is then in its safe mode). */
int al_program_watch(al_program *p, const al_safety_config *c);
/* The board's joint angle to the host and to the other board. */
void al_program_send_position(al_program *p, uint8_t joint, int32_t counts, uint32_t tick);
/* The end of a tick: the mode it ends in is the one a next tick's entry compares with. */
void al_program_end_tick(al_program *p);
/* CRC-16 of a board's configuration and safety structs, as one byte string (hello_reply). */
uint16_t al_program_config_crc(const void *config, uint32_t config_bytes,
                               const al_safety_config *safety);
/* set_gain: write the value into the field gain(board, id) names (0: no such gain) when it is
 * finite, within the gain's declared range (al_gain_ranges) and allowed(board, id, value) by
 * the board's relations between its gains; else bad_value and nothing written. */
uint8_t al_program_set_gain(const al_frame *frame, float *(*gain)(void *board, uint16_t id),
                            int (*allowed)(const void *board, uint16_t id, float value),
                            void *board);

#endif
