/* The ankle board's program: the common program around the ankle board's tick, its checks,
 * messages and telemetry (docs/protocol.md). */
#ifndef AL_ANKLE_PROGRAM_H
#define AL_ANKLE_PROGRAM_H

#include "al_ankle_board.h"
#include "al_program.h"

typedef struct {
    uint32_t version;
    al_program program;
    al_ankle_board_config config; /* a copy: set_gain changes it */
    al_safety_config safety;
    al_ankle_board board;
} al_ankle_program;

void al_ankle_program_init(al_ankle_program *a, const al_ankle_board_config *config,
                           const al_safety_config *safety);
void al_ankle_program_tick(al_ankle_program *a);
/* Before a tick: 1 when it began late (al_hal_wait_for_tick; al_program_timing). */
void al_ankle_program_timing(al_ankle_program *a, int late);
uint16_t al_ankle_program_config_crc(const al_ankle_program *a);

/* The program's mode (AL_MODE_*), as its telemetry reports it: for an emulator's stand,
 * which lets the leg go in the tick the knee's run starts. */
uint8_t al_ankle_program_mode(const al_ankle_program *a);

/* sizeof(al_ankle_program), for a host that allocates one (the emulator). */
uint32_t al_ankle_program_bytes(void);

#endif
