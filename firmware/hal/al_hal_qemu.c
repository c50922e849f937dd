/* The HAL of the emulated board (QEMU mps2-an386): SysTick polled for the 1 ms tick (the core's
 * 25 MHz clock), constant sensor readings at the squat's start, a run of AL_QEMU_TICKS ticks,
 * reports printed by semihosting. A scripted host on the link says hello, relays both joints'
 * angles every tick, and starts the run at tick 2; the board's frames go to semihosting's
 * output. It exercises the boards' programs -- start-up, configuration, the link, the modes, the
 * tick loop -- on the Cortex-M4F; the physics run is the host build's (adaptleg.firmware). */
#include <stdio.h>

#include "al_hal.h"
#include "al_messages.h"

#define AL_QEMU_CPU_HZ 25000000u
#ifdef AL_QEMU_TICK_COST
#define AL_QEMU_FAST_TELEMETRY 1u /* the worst case: a fast record every tick */
#else
#define AL_QEMU_FAST_TELEMETRY 0u
#endif
#define AL_QEMU_TICKS 1000u
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_COUNTFLAG (1u << 16)

static uint32_t ticks = 0u;
static void script(void); /* the scripted host (below) */

void al_hal_init(void) {
    SYST_RVR = AL_QEMU_CPU_HZ / 1000u - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enabled, processor clock, polled */
}

int al_hal_wait_for_tick(void) {
    /* COUNTFLAG clears when read: set at the first read, the tick came before the wait */
    const int late = (SYST_CSR & SYST_COUNTFLAG) != 0u;
    while (!late && !(SYST_CSR & SYST_COUNTFLAG)) {
    }
    ticks += 1u;
    script(); /* the host's frames of this tick, before the board's work (not its cost) */
#ifdef AL_QEMU_FAULT_TICK
    if (ticks == AL_QEMU_FAULT_TICK) { /* a forced fault: an undefined instruction */
        __asm volatile(".inst.w 0xf7f0a000"); /* udf.w: a usage fault, escalated to hard */
    }
#endif
    return late;
}

uint8_t al_hal_restart_cause(void) { return (uint8_t)AL_RESTART_POWER_UP; }

int al_hal_running(void) { return ticks < AL_QEMU_TICKS; }

static int reported = 0;

void al_hal_report(const char *name, float value) {
    if (!reported) {
        reported = 1;
        printf("\n--- report ---\n");
    }
    printf("%s: %.6g\n", name, (double)value);
}

/* The squat's start: the knee at -1.8 deg... the encoders' counts of a leg held still. */
int32_t al_hal_knee_encoder_counts(void) { return -164; }
uint32_t al_hal_load_cell_adc(void) { return 2070u; }
/* The emulated PWM: the duties last commanded (a fault's report prints them). */
static volatile float duties[3] = {0.0f, 0.0f, 0.0f};
static volatile float duty_when_cut = 0.0f; /* the largest duty al_hal_drives_off found */

static void command(int drive, float duty) {
    duties[drive] = duty;
}

void al_hal_set_drive(float duty, int forward) {
    (void)forward;
    command(0, duty);
}
int32_t al_hal_ankle_encoder_counts(void) { return 0; }
int32_t al_hal_roll_encoder_counts(void) { return 0; }
void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2) {
    (void)forward_1;
    (void)forward_2;
    command(1, duty_1);
    command(2, duty_2);
}

void al_hal_drives_off(void) {
    for (int i = 0; i < 3; ++i) {
        duty_when_cut = duties[i] > duty_when_cut ? duties[i] : duty_when_cut;
        duties[i] = 0.0f;
    }
}

/* After a fault (target/startup.c): the tick, the duty the handler cut, the duty left. */
void al_hal_qemu_fault_report(void);
void al_hal_qemu_fault_report(void) {
    printf("\n--- report ---\nfault tick: %u\nduty when cut: %.6g\nduty after: %.6g\n",
           (unsigned)ticks, (double)duty_when_cut, (double)(duties[0] + duties[1] + duties[2]));
}

/* The scripted host: this tick's frames (hello at tick 1, start at tick 2, relays always). */
static uint8_t inbox[4u * AL_MAX_WIRE_BYTES];
static uint32_t inbox_used = 0u, inbox_read = 0u;
static uint16_t host_sequence = 0u;

static void host_says(uint8_t type, const uint8_t *payload, uint32_t length) {
    inbox_used += al_frame_encode(type, host_sequence++, payload, length, inbox + inbox_used);
}

static void script(void) {
    inbox_used = inbox_read = 0u;
    uint8_t payload[AL_MAX_PAYLOAD_BYTES] = {0};
    if (ticks == 1u) {
        host_says((uint8_t)AL_MSG_HELLO, payload, 0u);
    }
    const al_msg_relay knee = {(uint8_t)AL_JOINT_KNEE, -164, ticks};
    host_says((uint8_t)AL_MSG_RELAY, payload, al_msg_relay_pack(&knee, payload));
    const al_msg_relay ankle = {(uint8_t)AL_JOINT_ANKLE_PITCH, 0, ticks};
    host_says((uint8_t)AL_MSG_RELAY, payload, al_msg_relay_pack(&ankle, payload));
    if (ticks == 2u) {
        const al_msg_start start = {AL_QEMU_FAST_TELEMETRY};
        host_says((uint8_t)AL_MSG_START, payload, al_msg_start_pack(&start, payload));
    }
}

int al_hal_read_byte(uint8_t *byte) {
    if (inbox_read == inbox_used) {
        return 0;
    }
    *byte = inbox[inbox_read++];
    return 1;
}

#ifdef AL_QEMU_TICK_COST
/* The cost build (target/program_cost.c): the bytes into a ring as on the TM4C123, taken by
 * al_hal_qemu_serve as its UART's interrupt takes them. */
static al_uart link_uart;
static volatile uint8_t taken;

int al_hal_write(const uint8_t *bytes, uint32_t count) {
    return al_uart_put_all(&link_uart.tx, bytes, count);
}

void al_hal_qemu_serve(void);
void al_hal_qemu_serve(void) {
    uint8_t byte;
    while (al_uart_get(&link_uart.tx, &byte)) {
        taken = byte;
    }
}
#else
int al_hal_write(const uint8_t *bytes, uint32_t count) {
    for (uint32_t i = 0u; i < count; ++i) {
        (void)putchar(bytes[i]);
    }
    return 1;
}
#endif

/* One board alone on the emulated machine: no wire to another, so nothing arrives and what is
 * sent is taken (and goes nowhere), as on an unconnected UART. */
int al_hal_peer_read_byte(uint8_t *byte) {
    (void)byte;
    return 0;
}

int al_hal_peer_write(const uint8_t *bytes, uint32_t count) {
#ifdef AL_QEMU_TICK_COST
    return al_hal_write(bytes, count); /* the same ring's cost */
#else
    (void)bytes;
    (void)count;
    return 1;
#endif
}

/* No UART behind the emulated links: nothing to count. */
void al_hal_link_errors(int peer, al_uart_errors *errors) {
    (void)peer;
    errors->overruns = errors->framing = errors->parity = 0u;
}
