/* The hardware the board code uses, and nothing else: it never touches a register itself.
 *
 * Implementations: hal/al_hal_host.c (a simulator sets the inputs and reads the outputs between
 * ticks; the host build called from Python), hal/al_hal_qemu.c (the emulated Cortex-M4) and
 * hal/al_hal_tm4c123.c (SSI encoder, ADC, PWM, GPIO, UART; its pin and peripheral assumptions
 * in firmware/README.md). The other joint's angle is not here: it arrives over the link. */
#ifndef AL_HAL_H
#define AL_HAL_H

#include <stdint.h>

#include "al_uart.h"

/* --- both boards --- */
/* Clocks, pins and peripherals set up; the 1 ms tick started. */
void al_hal_init(void);
/* Returns at the next 1 ms tick (the tick source of the boards' loops): 1 when that tick had
 * come already (the last tick's work outran its period), 0 when it was waited for. */
int al_hal_wait_for_tick(void);
/* Why the board started (AL_RESTART_*: power-up, its watchdog, a reset), as read at
 * al_hal_init. */
uint8_t al_hal_restart_cause(void);
/* 0 once the run is to end (a stop from the host; never on a board left running). */
int al_hal_running(void);
/* Every drive at zero current, safe to call from a fault handler (register writes only, no
 * stack beyond its own frame): what a fault, the watchdog's warning or a failed start-up ends
 * in. */
void al_hal_drives_off(void);
/* A named figure for the host (telemetry; the emulated board prints it). */
void al_hal_report(const char *name, float value);
/* The host link's byte stream (on the LaunchPad: UART0 through its USB bridge; assumed).
 * Neither blocks: read gives 1 and the byte when one has arrived, 0 otherwise; write gives 1
 * when all count bytes were taken, 0 when the transmit buffer has no room for all of them (then
 * none is: a frame goes whole or not at all).
 * Behind them a HAL keeps the wire busy between calls (on the TM4C123: rings its UART's
 * interrupt serves, al_uart.h), so a link carries its baud rate. */
int al_hal_read_byte(uint8_t *byte);
int al_hal_write(const uint8_t *bytes, uint32_t count);
/* The wire between the two boards (on the LaunchPads: UART1, PB0 RX and PB1 TX, crossed;
 * assumed), for the position relay board to board; the same contract as the host link's. */
int al_hal_peer_read_byte(uint8_t *byte);
int al_hal_peer_write(const uint8_t *bytes, uint32_t count);
/* The errors the host link's (peer 0) or the peer link's (1) UART has counted since power-up
 * (al_uart.h); zeros where the link has no UART. */
void al_hal_link_errors(int peer, al_uart_errors *errors);

/* --- the knee board --- */
/* The joint's absolute encoder (the Gurley A19's 15-bit SSI word) [counts]. */
int32_t al_hal_knee_encoder_counts(void);
/* The knee load cell through the 12-bit ADC [counts]. */
uint32_t al_hal_load_cell_adc(void);
/* The AZBDC12A8's command: PWM duty in [0, 1] (|current| / peak), and the direction pin. */
void al_hal_set_drive(float duty, int forward);

/* --- the ankle board --- */
/* The ankle's pitch and roll encoders [counts]. */
int32_t al_hal_ankle_encoder_counts(void);
int32_t al_hal_roll_encoder_counts(void);
/* The two ankle drives' commands: PWM duty and direction of actuators 1 and 2. */
void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2);

#endif
