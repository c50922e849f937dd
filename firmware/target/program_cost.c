/* How many instructions the knee board's whole program tick takes -- the link (COBS, CRC), the
 * modes, the laws, the safety checks, the telemetry -- on the emulated Cortex-M4, in its worst
 * case: the knee law's projection active every 100 Hz tick (its bound 10 % below |theta0|) and its
 * v_K term on, 1 kHz telemetry, both joints relayed every tick (hal/al_hal_qemu.c's scripted
 * host). The bytes go to a ring as on the TM4C123 and are taken from it inside the measured
 * time, as its UART's interrupt would take them.
 *
 * Run under QEMU with -icount shift=4 (16 ns per instruction): SysTick, on the 25 MHz processor
 * clock, counts one per 2.5 instructions. Printed: the run's first tick (the start: the board's
 * states set up, the ack), then the worst and the mean of the running ticks after it. */
#include <stdint.h>
#include <math.h>
#include <stdio.h>

#include "al_hal.h"
#include "al_knee_program.h"
#include "knee_board_config.h"

#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSTRUCTIONS_PER_COUNT_X2 5u /* 2.5 instructions a count, doubled to stay integer */

void al_hal_qemu_serve(void); /* the cost build's stand-in for the UART's interrupt */

static al_knee_program program;
static al_knee_board_config config;
static al_safety_config safety;

int main(void) {
    al_hal_init();
    config = al_knee_board_configuration;
    /* the bound below |theta0| by more than its epsilon: projected and shrunk every time */
    const float *theta0 = config.theta0;
    const float norm = sqrtf(theta0[0] * theta0[0] + theta0[1] * theta0[1] + theta0[2] * theta0[2]);
    config.knee.theta_max = 0.9f * norm;
    config.knee.use_knee_velocity_term = 1u;
    /* The emulated sensors hold still while the reference moves: the checks run every tick
     * (their cost counted) but must not stop the run at its 20th tick. */
    safety = al_knee_safety_configuration;
    safety.fault_ticks = 0xFFFFFFFFu;
    safety.stuck_motion_rad = INFINITY;
    al_knee_program_init(&program, &config, &safety);
    const uint32_t reload = SYST_RVR + 1u;
    uint32_t first = 0u, worst = 0u, run_ticks = 0u;
    uint64_t total = 0u;
    while (al_hal_running()) {
        al_knee_program_timing(&program, al_hal_wait_for_tick());
        const uint32_t start = SYST_CVR;
        al_knee_program_tick(&program);
        al_hal_qemu_serve();
        const uint32_t end = SYST_CVR;
        const uint32_t counts = (start + reload - end) % reload; /* it counts down */
        const uint32_t instructions = counts * INSTRUCTIONS_PER_COUNT_X2 / 2u;
        if (program.program.mode == AL_MODE_RUNNING && run_ticks++ == 0u) {
            first = instructions;
        } else if (program.program.mode == AL_MODE_RUNNING) {
            worst = instructions > worst ? instructions : worst;
            total += instructions;
        }
    }
    printf("running ticks: %lu\n", (unsigned long)run_ticks);
    printf("mode: %u\n", (unsigned)program.program.mode);
    printf("first tick: %lu\n", (unsigned long)first);
    printf("worst tick: %lu\n", (unsigned long)worst);
    printf("mean tick: %lu\n", (unsigned long)(run_ticks > 1u ? total / (run_ticks - 1u) : 0u));
    return 0;
}
