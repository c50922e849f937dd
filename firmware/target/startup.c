/* Reset for the Cortex-M4F: FPU on before any floating-point instruction, .data copied and .bss
 * zeroed, semihosting opened when built for the emulated board (AL_SEMIHOSTING), then main. */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t _stack_top, _data_load, _data_start, _data_end, _bss_start, _bss_end;
extern int main(void);
#ifdef AL_SEMIHOSTING
extern void initialise_monitor_handles(void);
void al_hal_qemu_fault_report(void) __attribute__((weak));
#endif

void al_reset_handler(void);
void al_fault_handler(void);
/* The HAL's (al_hal.h); weak: the images without a HAL (vectors, tick costs) have no drives. */
extern void al_hal_drives_off(void) __attribute__((weak));

/* With -nostartfiles newlib still calls these. */
void _init(void) {}
void _fini(void) {}

/* The TM4C123's UART0 and UART1 interrupts, the HAL's where it has them (al_hal_tm4c123.c);
 * elsewhere never enabled, and an interrupt that should not come is a fault. */
void al_hal_uart0_interrupt(void) __attribute__((weak, alias("al_fault_handler")));
void al_hal_uart1_interrupt(void) __attribute__((weak, alias("al_fault_handler")));

/* The initial stack pointer, the 15 exception handlers (reset first), then the interrupts up
 * to the last one used (UART1, interrupt 6). */
typedef struct {
    uint32_t *stack_top;
    void (*handlers[15])(void);
    void (*interrupts[7])(void);
} al_vector_table;

__attribute__((section(".vectors"), used)) static const al_vector_table vectors = {
    &_stack_top,
    {al_reset_handler, al_fault_handler, al_fault_handler, al_fault_handler, al_fault_handler,
     al_fault_handler, 0, 0, 0, 0, al_fault_handler, al_fault_handler, 0, al_fault_handler,
     al_fault_handler},
    {al_fault_handler, al_fault_handler, al_fault_handler, al_fault_handler, al_fault_handler,
     al_hal_uart0_interrupt, al_hal_uart1_interrupt},
};

void al_reset_handler(void) {
    volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20; /* CP10, CP11: full access to the FPU */
    __asm volatile("dsb\n\tisb");
    const uint32_t *from = &_data_load;
    for (uint32_t *to = &_data_start; to < &_data_end;) {
        *to++ = *from++;
    }
    for (uint32_t *to = &_bss_start; to < &_bss_end;) {
        *to++ = 0u;
    }
#ifdef AL_SEMIHOSTING
    initialise_monitor_handles();
    exit(main());
#else
    (void)main(); /* a board's main never returns; if it did, wait for a reset */
    for (;;) {
    }
#endif
}

/* NMI (the watchdog's first timeout), hard, memory, bus and usage faults: the drives off
 * first, then halt until the watchdog's second timeout resets the board. */
void al_fault_handler(void) {
    if (al_hal_drives_off) {
        al_hal_drives_off();
    }
#ifdef AL_SEMIHOSTING
    if (al_hal_qemu_fault_report) {
        al_hal_qemu_fault_report();
    }
    exit(99); /* a hard fault ends the emulated run with a code the test sees */
#else
    for (;;) {
    }
#endif
}
