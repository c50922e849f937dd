/* The HAL of the emulated board (QEMU mps2-an386): SysTick polled for the 1 ms tick (the core's
 * 25 MHz clock), constant sensor readings at the squat's start, a run of AL_QEMU_TICKS ticks,
 * reports printed by semihosting. It exercises the boards' programs -- start-up, configuration,
 * the tick loop -- on the Cortex-M4F; the physics run is the host build's (adaptleg.firmware). */
#include <stdio.h>

#include "al_hal.h"

#define AL_QEMU_CPU_HZ 25000000u
#define AL_QEMU_TICKS 1000u
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_COUNTFLAG (1u << 16)

static uint32_t ticks = 0u;

void al_hal_init(void) {
    SYST_RVR = AL_QEMU_CPU_HZ / 1000u - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enabled, processor clock, polled */
}

void al_hal_wait_for_tick(void) {
    while (!(SYST_CSR & SYST_COUNTFLAG)) {
    }
    ticks += 1u;
}

int al_hal_running(void) { return ticks < AL_QEMU_TICKS; }

void al_hal_report(const char *name, float value) {
    printf("%s: %.6g\n", name, (double)value);
}

/* The squat's start: the knee at -1.8 deg... the encoders' counts of a leg held still. */
int32_t al_hal_knee_encoder_counts(void) { return -164; }
int32_t al_hal_relayed_ankle_counts(void) { return 0; }
uint32_t al_hal_load_cell_adc(void) { return 2070u; }
void al_hal_set_drive(float duty, int forward) {
    (void)duty;
    (void)forward;
}
int32_t al_hal_ankle_encoder_counts(void) { return 0; }
int32_t al_hal_roll_encoder_counts(void) { return 0; }
int32_t al_hal_relayed_knee_counts(void) { return -164; }
void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2) {
    (void)duty_1;
    (void)forward_1;
    (void)duty_2;
    (void)forward_2;
}

/* No host on the emulated board yet: nothing arrives; what is sent goes to semihosting. */
int al_hal_read_byte(uint8_t *byte) {
    (void)byte;
    return 0;
}

int al_hal_write_byte(uint8_t byte) {
    return putchar(byte) != EOF;
}
