/* How many instructions the knee board's ticks take, measured on the emulated Cortex-M4.
 *
 * Run under QEMU with -icount shift=0 (virtual time = 1 ns per instruction); SysTick, on the
 * processor clock (25 MHz on mps2-an386), then counts one per 40 instructions. Each tick runs
 * REPEATS times between two SysTick readings, so the figure per tick has a resolution of
 * 40 / REPEATS instructions. Printed: instructions per 1 kHz tick (the load cell's filter, two
 * AIVSDE estimators, the PI force loop) and per 100 Hz tick (that, and the knee law). */
#include <stdint.h>
#include <stdio.h>

#include "al_aivsde.h"
#include "al_force_pi.h"
#include "al_knee_adaptive.h"
#include "al_low_pass.h"

#define REPEATS 1000
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSTRUCTIONS_PER_COUNT 40u /* 1 ns per instruction, a 25 MHz SysTick clock */

static const al_knee_params knee = {3.0f, 1.0f, 0.5f, 0.01f,
                                    {0.99955f, 0.0099f, -0.0891f, 0.9402f, 4.99e-5f, 0.0099f},
                                    974.0f, 57.3f, {71.6f, 1146.0f, 1.72f}, INFINITY, 0.1f,
                                    {0.0f, -0.048f, 0.30f, 0.05f}, 0u, 9.81f};
static const al_force_pi_params pi = {0.05f, 0.08f, 1e-3f, 0.1f, -12.0f, 12.0f};
static const al_low_pass_params filter = {50.0f, 0.001f, 0.2695973f};
static const al_aivsde_params estimator = {10.0f, 20.0f, 5.0f, 0.1f, 1.0f};

static al_knee_state k;
static al_force_pi_state f;
static al_low_pass_state l;
static al_aivsde_state ankle_rate, knee_rate;
static volatile float sink; /* keeps the results alive */
static volatile float input = 2001.0f;

static void fast_tick(void) {
    const float counts = al_low_pass_step(&filter, &l, input, 0.001f);
    const float dq1 = al_aivsde_step(&estimator, &ankle_rate, input, 0.001f);
    const float dq2 = al_aivsde_step(&estimator, &knee_rate, input + 1.0f, 0.001f);
    sink = al_force_pi_step(&pi, &f, counts, 2000.0f, 0.001f) + dq1 + dq2;
}

static void slow_tick(void) {
    static const float v[2] = {0.0f, 0.0f};
    fast_tick();
    sink = al_knee_step(&knee, &k, 0.01f, -0.05f - 1e-6f * input, 0.02f, 0.1f, v, -0.07f, 0.0f,
                        0.0f, 0.01f);
}

/* The calibration: exactly 4,000 instructions (and the call's few). */
static void four_thousand_nops(void) {
    __asm volatile(".rept 4000\n\tnop\n\t.endr");
}

static uint32_t instructions_per_call(void (*tick)(void)) {
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enabled, processor clock, no interrupt */
    const uint32_t start = SYST_CVR;
    for (int i = 0; i < REPEATS; ++i) {
        tick();
    }
    const uint32_t end = SYST_CVR;
    SYST_CSR = 0u;
    const uint32_t counts = (start - end) & 0x00FFFFFFu; /* it counts down */
    return counts * INSTRUCTIONS_PER_COUNT / REPEATS;
}

int main(void) {
    const float theta0[3] = {-0.77f, -40.35f, 1.69f};
    al_knee_init(&k, -0.05f, theta0, 0.0f);
    al_force_pi_init(&f, 100.0f);
    al_low_pass_init(&l);
    al_aivsde_init(&ankle_rate, 2000.0f, 0.1f);
    al_aivsde_init(&knee_rate, 2000.0f, 0.1f);
    const uint32_t calibration = instructions_per_call(four_thousand_nops);
    const uint32_t loop = instructions_per_call(fast_tick);
    const uint32_t both = instructions_per_call(slow_tick);
    printf("calibration, 4000 nops and a call: %lu\n", (unsigned long)calibration);
    printf("instructions per 1 kHz tick: %lu\n", (unsigned long)loop);
    printf("instructions per 100 Hz tick (with the 1 kHz one): %lu\n", (unsigned long)both);
    return 0;
}
