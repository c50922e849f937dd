/* A fuzz target of both boards' programs (host build): the input is the byte stream of the host
 * link and the sensors' readings, tick by tick; the program must neither crash nor trip a
 * sanitizer, its drive must stay a duty in [0, 1], and an idle or faulted board must drive
 * nothing. Built by `make fuzz` with clang's libFuzzer (coverage-guided) and run for a bounded
 * time; `make sanitize` runs the same target on a fixed set of pseudo-random streams with gcc's
 * sanitizers, for a machine without clang. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "al_ankle_program.h"
#include "al_hal_host.h"
#include "al_knee_program.h"
#include "ankle_board_config.h"
#include "knee_board_config.h"

static al_knee_program knee;
static al_ankle_program ankle;

/* The stream: per tick, one control byte (how many link bytes follow, and which sensor fails),
 * the link bytes, then the ticks run. */
static void check_drives(void) {
    const float duties[3] = {al_hal_host.drive_duty, al_hal_host.ankle_duty[0],
                             al_hal_host.ankle_duty[1]};
    for (int i = 0; i < 3; ++i) {
        if (!(duties[i] >= 0.0f && duties[i] <= 1.0f)) {
            fprintf(stderr, "a drive's duty %g outside [0, 1]\n", (double)duties[i]);
            abort();
        }
    }
    const uint8_t k = al_knee_program_mode(&knee), a = al_ankle_program_mode(&ankle);
    const int knee_off = k == AL_MODE_IDLE || k == AL_MODE_FAULT;
    const int ankle_off = a == AL_MODE_IDLE || a == AL_MODE_FAULT;
    if ((knee_off && duties[0] != 0.0f) || (ankle_off && (duties[1] != 0.0f || duties[2] != 0.0f))) {
        fprintf(stderr, "an idle or faulted board drives (knee mode %u, ankle mode %u)\n", k, a);
        abort();
    }
}

static void sensors(uint8_t control) {
    al_hal_host.knee_encoder_counts = (control & 1u) ? (int32_t)0x7FFFFFFF : -200;
    al_hal_host.ankle_encoder_counts = (control & 2u) ? (int32_t)(-0x7FFFFFFF - 1) : 10;
    al_hal_host.roll_encoder_counts = 0;
    al_hal_host.load_cell_adc = (control & 4u) ? 0xFFFFFFFFu : 2300u;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    memset(&al_hal_host, 0, sizeof al_hal_host);
    /* the links' wire: ideal, or the modelled UART with its interrupt or polled */
    const uint32_t wire = (uint32_t)(size % 3u);
    for (uint32_t l = 0u; l < 4u; ++l) {
        al_hal_host_link_reset(l, wire ? 921600u : 0u, wire == 1u);
    }
    al_hal_host_select(0u);
    al_knee_program_init(&knee, &al_knee_board_configuration, &al_knee_safety_configuration);
    al_hal_host_select(1u);
    al_ankle_program_init(&ankle, &al_ankle_board_configuration, &al_ankle_safety_configuration);
    uint8_t drained[512];
    size_t at = 0u;
    for (int tick = 0; tick < 400 && at < size; ++tick) {
        const uint8_t control = data[at++];
        const size_t n = (size_t)(control >> 3);
        const size_t take = n < size - at ? n : size - at;
        const uint32_t link = (control & 0x80u) ? 1u : 0u;
        (void)al_hal_host_push(link, data + at, (uint32_t)take);
        at += take;
        sensors(control);
        for (uint32_t l = 0u; l < 4u; ++l) {
            al_hal_host_elapse(l, 1000u);
        }
        al_hal_host_select(0u);
        al_knee_program_tick(&knee);
        al_hal_host_select(1u);
        al_ankle_program_tick(&ankle);
        check_drives();
        for (uint32_t l = 0u; l < 4u; ++l) { /* what the boards sent: read, dropped */
            while (al_hal_host_pull(l, drained, (uint32_t)sizeof drained) > 0u) {
            }
        }
    }
    return 0;
}

#ifndef AL_LIBFUZZER
/* Without libFuzzer: a fixed set of pseudo-random streams (xorshift32), each run through. */
int main(void) {
    static uint8_t stream[4096];
    uint32_t state = 2463534242u;
    for (int run = 0; run < 300; ++run) {
        for (size_t i = 0u; i < sizeof stream; ++i) {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            stream[i] = (uint8_t)state;
        }
        (void)LLVMFuzzerTestOneInput(stream, sizeof stream);
    }
    printf("fuzz_link: 300 streams, no fault of the programs\n");
    return 0;
}
#endif
