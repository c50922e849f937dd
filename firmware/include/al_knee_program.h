/* The knee board's program: the common program (modes, link, watchdog) around the knee board's
 * tick, its safety checks, its messages and its telemetry (docs/protocol.md). */
#ifndef AL_KNEE_PROGRAM_H
#define AL_KNEE_PROGRAM_H

#include "al_knee_board.h"
#include "al_program.h"

typedef struct {
    uint32_t version;
    al_program program;
    al_knee_board_config config;   /* a copy: set_gain and set_trajectory change it */
    al_safety_config safety;
    al_knee_board board;
} al_knee_program;

void al_knee_program_init(al_knee_program *k, const al_knee_board_config *config,
                          const al_safety_config *safety);
/* One 1 ms tick: the link, the mode's work, the checks, the telemetry. */
void al_knee_program_tick(al_knee_program *k);
/* Before a tick: 1 when it began late (al_hal_wait_for_tick; al_program_timing). */
void al_knee_program_timing(al_knee_program *k, int late);
/* CRC-16 of the configuration and safety structs (hello_reply's config_crc). */
uint16_t al_knee_program_config_crc(const al_knee_program *k);

/* The program's mode (AL_MODE_*), as its telemetry reports it: for an emulator's stand,
 * which lets the leg go in the tick the knee's run starts. */
uint8_t al_knee_program_mode(const al_knee_program *k);

/* sizeof(al_knee_program), for a host that allocates one (the emulator). */
uint32_t al_knee_program_bytes(void);

#endif
