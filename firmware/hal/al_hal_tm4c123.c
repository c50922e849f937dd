/* The HAL of a real TM4C123GH6PM LaunchPad (EK-TM4C123GXL). BUILT, NOT RUN: there is no board
 * here, so every register write below is from the data sheet and untested on hardware. The pin
 * and peripheral choices are ASSUMED (the thesis does not give them; firmware/README.md lists
 * them):
 *
 *   clock     80 MHz from the 16 MHz crystal through the PLL (400 MHz / 5)
 *   tick      SysTick, 1 ms, polled (COUNTFLAG)
 *   encoders  SSI0 (PA2 clock, PA4 data): the knee's A19 on the knee board, the ankle's pitch on
 *             the ankle board; SSI1 (PD0 clock, PD2 data): the roll on the ankle board. A 16-bit
 *             frame at 1 MHz, the 15-bit position in bits 14..0 (assumed word format).
 *   load cell ADC0, AIN0 (PE3), sample sequencer 3, one conversion per tick
 *   drives    20 kHz PWM: M0PWM0 (PB6) for the knee's or ankle actuator 1, M0PWM1 (PB7) for
 *             ankle actuator 2; direction pins PA6 and PA7
 *   host link UART0 (PA0 RX, PA1 TX) through the LaunchPad's USB bridge, 921600 8N1, FIFOs on;
 *             interrupt-driven rings (al_uart.h) keep the wire busy between ticks (1 kHz
 *             telemetry needs about 65 kB/s of the 92 kB/s: docs/protocol.md)
 *   peer link UART1 (PB0 RX, PB1 TX) crossed to the other board's, 921600 8N1: the position
 *             relay board to board
 *   watchdog  WDT0 on the system clock, fed every tick: 5 ms without a tick raises an NMI (the
 *             fault handler: drives off, halt), 5 ms more resets the board
 * Every busy-wait is bounded: an SSI word or an ADC conversion that does not come gives a
 * reading no sensor gives (the programs' sensor checks then stop the run); a PLL that does not
 * lock leaves the drives off and halts, for the watchdog to reset.
 */
#include "al_hal.h"
#include "al_messages.h"

#define REG(address) (*(volatile uint32_t *)(address))

/* System control */
#define SYSCTL_RIS REG(0x400FE050u)
#define SYSCTL_RESC REG(0x400FE05Cu)
#define RESC_POR (1u << 1)
#define RESC_WDT0 (1u << 3)
#define SYSCTL_RCC REG(0x400FE060u)
#define SYSCTL_RCC2 REG(0x400FE070u)
#define SYSCTL_RCGCGPIO REG(0x400FE608u)
#define SYSCTL_RCGCUART REG(0x400FE618u)
#define SYSCTL_RCGCSSI REG(0x400FE61Cu)
#define SYSCTL_RCGCADC REG(0x400FE638u)
#define SYSCTL_RCGCWD REG(0x400FE600u)
/* Watchdog 0 */
#define WDT0_LOAD REG(0x40000000u)
#define WDT0_CTL REG(0x40000008u)
#define WDT0_ICR REG(0x4000000Cu)
#define WDT0_LOCK REG(0x40000C00u)
#define AL_WDT_UNLOCK 0x1ACCE551u
#define SYSCTL_RCGCPWM REG(0x400FE640u)

/* GPIO ports (APB) and their registers' offsets */
#define GPIO_A 0x40004000u
#define GPIO_B 0x40005000u
#define GPIO_D 0x40007000u
#define GPIO_E 0x40024000u
#define GPIO_DATA(port, pins) REG((port) + ((uint32_t)(pins) << 2))
#define GPIO_DIR(port) REG((port) + 0x400u)
#define GPIO_AFSEL(port) REG((port) + 0x420u)
#define GPIO_DEN(port) REG((port) + 0x51Cu)
#define GPIO_AMSEL(port) REG((port) + 0x528u)
#define GPIO_PCTL(port) REG((port) + 0x52Cu)

/* SysTick */
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)

/* SSI0 and SSI1 */
#define SSI0 0x40008000u
#define SSI1 0x40009000u
#define SSI_CR0(ssi) REG((ssi) + 0x000u)
#define SSI_CR1(ssi) REG((ssi) + 0x004u)
#define SSI_DR(ssi) REG((ssi) + 0x008u)
#define SSI_SR(ssi) REG((ssi) + 0x00Cu)
#define SSI_CPSR(ssi) REG((ssi) + 0x010u)

/* ADC0, sample sequencer 3 */
#define ADC0_ACTSS REG(0x40038000u)
#define ADC0_RIS REG(0x40038004u)
#define ADC0_ISC REG(0x4003800Cu)
#define ADC0_EMUX REG(0x40038014u)
#define ADC0_PSSI REG(0x40038028u)
#define ADC0_SSMUX3 REG(0x400380A0u)
#define ADC0_SSCTL3 REG(0x400380A4u)
#define ADC0_SSFIFO3 REG(0x400380A8u)

/* PWM0, generator 0 */
#define PWM0_ENABLE REG(0x40028008u)
#define PWM0_0_CTL REG(0x40028040u)
#define PWM0_0_LOAD REG(0x40028050u)
#define PWM0_0_CMPA REG(0x40028058u)
#define PWM0_0_CMPB REG(0x4002805Cu)
#define PWM0_0_GENA REG(0x40028060u)
#define PWM0_0_GENB REG(0x40028064u)

/* UART0 (host) and UART1 (peer) */
#define UART0 0x4000C000u
#define UART1 0x4000D000u
#define UART_DR(uart) REG((uart) + 0x000u)
#define UART_FR(uart) REG((uart) + 0x018u)
#define UART_IBRD(uart) REG((uart) + 0x024u)
#define UART_FBRD(uart) REG((uart) + 0x028u)
#define UART_LCRH(uart) REG((uart) + 0x02Cu)
#define UART_CTL(uart) REG((uart) + 0x030u)
#define UART_IFLS(uart) REG((uart) + 0x034u)
#define UART_IM(uart) REG((uart) + 0x038u)
#define UART_ICR(uart) REG((uart) + 0x044u)
#define UART_FR_RXFE (1u << 4)
#define UART_FR_TXFF (1u << 5)
#define UART_INTERRUPTS ((1u << 4) | (1u << 5) | (1u << 6)) /* RX, TX, receive timeout */
/* NVIC: UART0 is interrupt 5, UART1 interrupt 6 */
#define NVIC_EN0 REG(0xE000E100u)
#define NVIC_UART_INTERRUPTS ((1u << 5) | (1u << 6))

#define AL_CPU_HZ 80000000u
#define AL_PWM_LOAD 1999u /* 80 MHz / 2 (PWM divider) / 20 kHz - 1 */
#define AL_ENCODER_MASK 0x7FFFu
/* Bounds of the busy-waits, in polls: an SSI word takes 16 us at 1 MHz and an ADC conversion
 * about 1 us (at most a few hundred polls); the PLL locks within 0.5 ms (TM4C123 data sheet,
 * T_READY); each bound is ten times that or more at 80 MHz. */
#define AL_SSI_POLLS 20000u
#define AL_ADC_POLLS 20000u
#define AL_PLL_POLLS 4000000u
#define AL_NO_ENCODER_WORD (-0x7FFFFFFF - 1) /* outside every encoder's range */
#define AL_NO_ADC_READING 0xFFFFFFFFu        /* above every ADC's range */
#define AL_WDT_LOAD (AL_CPU_HZ / 200u)       /* 5 ms */

static void clock_80_mhz(void) {
    SYSCTL_RCC2 |= 1u << 31;                                 /* USERCC2 */
    SYSCTL_RCC2 |= 1u << 11;                                 /* BYPASS2 while the PLL locks */
    SYSCTL_RCC = (SYSCTL_RCC & ~(0x1Fu << 6)) | (0x15u << 6); /* XTAL: 16 MHz */
    SYSCTL_RCC2 &= ~(0x7u << 4);                             /* OSCSRC2: main oscillator */
    SYSCTL_RCC2 &= ~(1u << 13);                              /* PWRDN2: PLL on */
    SYSCTL_RCC2 |= 1u << 30;                                 /* DIV400 */
    SYSCTL_RCC2 = (SYSCTL_RCC2 & ~(0x7Fu << 22)) | (4u << 22); /* SYSDIV2 + LSB: 400 / 5 */
    uint32_t polls = 0u;
    while (!(SYSCTL_RIS & (1u << 6))) {                      /* PLLLRIS: locked */
        if (++polls > AL_PLL_POLLS) {
            al_hal_drives_off(); /* no clock to run on: halt, the drives off */
            for (;;) {
            }
        }
    }
    SYSCTL_RCC2 &= ~(1u << 11);                              /* BYPASS2 off: run on the PLL */
}

static void ssi_init(uint32_t ssi) {
    SSI_CR1(ssi) = 0u;              /* disabled, master */
    SSI_CPSR(ssi) = 2u;             /* 80 MHz / 2 */
    SSI_CR0(ssi) = (39u << 8)       /* SCR: 80 / (2 * 40) = 1 MHz */
                   | (1u << 7)      /* SPH: data on the second edge (SSI encoders) */
                   | (1u << 6)      /* SPO: clock idles high */
                   | 0xFu;          /* 16-bit frames, Freescale SPI format */
    SSI_CR1(ssi) = 1u << 1;         /* SSE: enabled */
}

static void pins_init(void) {
    SYSCTL_RCGCGPIO |= (1u << 0) | (1u << 1) | (1u << 3) | (1u << 4); /* A, B, D, E */
    SYSCTL_RCGCSSI |= (1u << 0) | (1u << 1);
    SYSCTL_RCGCADC |= 1u << 0;
    SYSCTL_RCGCPWM |= 1u << 0;
    SYSCTL_RCGCUART |= (1u << 0) | (1u << 1);
    for (volatile int wait = 0; wait < 16; ++wait) { /* the clocks' gates settle */
    }
    /* PA0, PA1 UART0; PA2, PA4 SSI0; PA6, PA7 direction outputs */
    GPIO_AFSEL(GPIO_A) |= 0x17u;
    GPIO_PCTL(GPIO_A) = (GPIO_PCTL(GPIO_A) & ~0x000F0FFFu) | 0x00020211u;
    GPIO_DIR(GPIO_A) |= 0xC0u;
    GPIO_DEN(GPIO_A) |= 0xD7u;
    /* PB0, PB1: UART1; PB6, PB7: M0PWM0, M0PWM1 */
    GPIO_AFSEL(GPIO_B) |= 0xC3u;
    GPIO_PCTL(GPIO_B) = (GPIO_PCTL(GPIO_B) & ~0xFF0000FFu) | 0x44000011u;
    GPIO_DEN(GPIO_B) |= 0xC3u;
    /* PD0, PD2: SSI1 clock and data */
    GPIO_AFSEL(GPIO_D) |= 0x05u;
    GPIO_PCTL(GPIO_D) = (GPIO_PCTL(GPIO_D) & ~0x00000F0Fu) | 0x00000202u;
    GPIO_DEN(GPIO_D) |= 0x05u;
    /* PE3: AIN0, analog */
    GPIO_AFSEL(GPIO_E) |= 0x08u;
    GPIO_DEN(GPIO_E) &= ~0x08u;
    GPIO_AMSEL(GPIO_E) |= 0x08u;
}

static void adc_init(void) {
    ADC0_ACTSS &= ~(1u << 3);                   /* sequencer 3 off while configured */
    ADC0_EMUX &= ~0xF000u;                      /* started by software */
    ADC0_SSMUX3 = 0u;                           /* AIN0 */
    ADC0_SSCTL3 = (1u << 2) | (1u << 1);        /* IE0, END0 */
    ADC0_ACTSS |= 1u << 3;
}

static void pwm_init(void) {
    SYSCTL_RCC |= (1u << 20);                   /* USEPWMDIV, /2 (PWMDIV = 0) */
    SYSCTL_RCC &= ~(0x7u << 17);
    PWM0_0_CTL = 0u;                            /* count down */
    PWM0_0_GENA = 0x8Cu;                        /* high at LOAD, low at CMPA down */
    PWM0_0_GENB = 0x80Cu;                       /* high at LOAD, low at CMPB down */
    PWM0_0_LOAD = AL_PWM_LOAD;
    PWM0_0_CMPA = AL_PWM_LOAD - 1u;             /* a duty of zero */
    PWM0_0_CMPB = AL_PWM_LOAD - 1u;
    PWM0_0_CTL = 1u;
    PWM0_ENABLE |= 0x3u;
}

static void uart_init(uint32_t uart) {
    UART_CTL(uart) = 0u;
    UART_IBRD(uart) = 5u;                       /* 80e6 / (16 * 921600) = 5.425 */
    UART_FBRD(uart) = 27u;                      /* round(0.425 * 64): 0.03 % fast */
    UART_LCRH(uart) = (0x3u << 5) | (1u << 4);  /* 8 bits, FIFOs */
    UART_IFLS(uart) = 0x12u;                    /* interrupts at half full / half empty */
    UART_IM(uart) = UART_INTERRUPTS;
    UART_CTL(uart) = (1u << 9) | (1u << 8) | 1u; /* RXE, TXE, UARTEN */
}

/* The links' software sides: rings the UARTs' interrupt serves (al_uart.h). */
static al_uart host_uart, peer_uart;

static uint32_t interrupts_off(void) {
    uint32_t primask;
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask) : : "memory");
    return primask;
}

static void interrupts_restore(uint32_t primask) {
    __asm volatile("msr primask, %0" : : "r"(primask) : "memory");
}

/* The receive FIFO into the ring (each word with its error flags), the transmit FIFO filled
 * from the ring; then the interrupt's causes cleared. */
static void uart_serve(uint32_t uart, al_uart *u) {
    while (!(UART_FR(uart) & UART_FR_RXFE)) {
        al_uart_received(u, UART_DR(uart));
    }
    uint8_t byte;
    while (!(UART_FR(uart) & UART_FR_TXFF) && al_uart_get(&u->tx, &byte)) {
        UART_DR(uart) = byte;
    }
    UART_ICR(uart) = UART_INTERRUPTS;
}

/* The interrupts (vectors in target/startup.c): a FIFO at its half level, or bytes left in the
 * receive FIFO for 32 bit periods. */
void al_hal_uart0_interrupt(void);
void al_hal_uart1_interrupt(void);
void al_hal_uart0_interrupt(void) { uart_serve(UART0, &host_uart); }
void al_hal_uart1_interrupt(void) { uart_serve(UART1, &peer_uart); }

static int uart_write(uint32_t uart, al_uart *u, const uint8_t *bytes, uint32_t count) {
    const int taken = al_uart_put_all(&u->tx, bytes, count);
    /* The kick: an idle transmitter has no interrupt to come, so the program fills the FIFO;
     * with the interrupt masked, for the interrupt takes from the same ring. */
    const uint32_t primask = interrupts_off();
    uart_serve(uart, u);
    interrupts_restore(primask);
    return taken;
}

static void watchdog_init(void) {
    SYSCTL_RCGCWD |= 1u << 0;
    for (volatile int wait = 0; wait < 16; ++wait) { /* the clock's gate settles */
    }
    WDT0_LOCK = AL_WDT_UNLOCK;
    WDT0_LOAD = AL_WDT_LOAD;
    WDT0_CTL = (1u << 2) | (1u << 1) | 1u; /* INTTYPE: NMI; RESEN; INTEN (starts it) */
    WDT0_LOCK = 0u;                        /* locked again */
}

static uint8_t restart_cause = 0u;

/* The reset cause register, then cleared: the next reset's cause is its own. */
static void read_restart_cause(void) {
    const uint32_t resc = SYSCTL_RESC;
    restart_cause = (uint8_t)((resc & RESC_WDT0)  ? AL_RESTART_WATCHDOG
                              : (resc & RESC_POR) ? AL_RESTART_POWER_UP
                                                  : AL_RESTART_RESET);
    SYSCTL_RESC = 0u;
}

uint8_t al_hal_restart_cause(void) { return restart_cause; }

void al_hal_init(void) {
    read_restart_cause();
    clock_80_mhz();
    pins_init();
    ssi_init(SSI0);
    ssi_init(SSI1);
    adc_init();
    pwm_init();
    uart_init(UART0);
    uart_init(UART1);
    NVIC_EN0 = NVIC_UART_INTERRUPTS;
    SYST_RVR = AL_CPU_HZ / 1000u - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enabled, processor clock, polled */
    watchdog_init();
}

int al_hal_wait_for_tick(void) {
    /* COUNTFLAG clears when read: set at the first read, the tick came before the wait */
    const int late = (SYST_CSR & (1u << 16)) != 0u;
    while (!late && !(SYST_CSR & (1u << 16))) {
    }
    WDT0_ICR = 0u; /* fed: the count starts again from its load */
    return late;
}

int al_hal_running(void) { return 1; }

void al_hal_report(const char *name, float value) {
    (void)name; /* telemetry goes over the host link (issue 16) */
    (void)value;
}

int al_hal_read_byte(uint8_t *byte) { return al_uart_get(&host_uart.rx, byte); }
int al_hal_write(const uint8_t *bytes, uint32_t count) {
    return uart_write(UART0, &host_uart, bytes, count);
}
int al_hal_peer_read_byte(uint8_t *byte) { return al_uart_get(&peer_uart.rx, byte); }
int al_hal_peer_write(const uint8_t *bytes, uint32_t count) {
    return uart_write(UART1, &peer_uart, bytes, count);
}

void al_hal_link_errors(int peer, al_uart_errors *errors) {
    *errors = peer ? peer_uart.errors : host_uart.errors;
}

static int32_t encoder_counts(uint32_t ssi) {
    SSI_DR(ssi) = 0u; /* the clock burst that shifts one word out of the encoder */
    uint32_t polls = 0u;
    while (!(SSI_SR(ssi) & (1u << 2))) { /* RNE */
        if (++polls > AL_SSI_POLLS) {
            return AL_NO_ENCODER_WORD;
        }
    }
    const int32_t word = (int32_t)(SSI_DR(ssi) & AL_ENCODER_MASK);
    return word >= 0x4000 ? word - 0x8000 : word; /* a signed count about the zero */
}

static uint32_t duty_compare(float duty) {
    const float clipped = duty < 0.0f ? 0.0f : (duty > 1.0f ? 1.0f : duty);
    const uint32_t high = (uint32_t)(clipped * (float)(AL_PWM_LOAD - 1u));
    return AL_PWM_LOAD - 1u - high;
}

int32_t al_hal_knee_encoder_counts(void) { return encoder_counts(SSI0); }
int32_t al_hal_ankle_encoder_counts(void) { return encoder_counts(SSI0); }
int32_t al_hal_roll_encoder_counts(void) { return encoder_counts(SSI1); }

uint32_t al_hal_load_cell_adc(void) {
    ADC0_PSSI = 1u << 3;
    uint32_t polls = 0u;
    while (!(ADC0_RIS & (1u << 3))) {
        if (++polls > AL_ADC_POLLS) {
            return AL_NO_ADC_READING;
        }
    }
    const uint32_t counts = ADC0_SSFIFO3 & 0xFFFu;
    ADC0_ISC = 1u << 3;
    return counts;
}

void al_hal_set_drive(float duty, int forward) {
    PWM0_0_CMPA = duty_compare(duty);
    GPIO_DATA(GPIO_A, 0x40u) = forward ? 0x40u : 0u;
}

void al_hal_drives_off(void) {
    PWM0_ENABLE &= ~0x3u;                /* M0PWM0, M0PWM1 held low: zero duty */
    PWM0_0_CMPA = AL_PWM_LOAD - 1u;
    PWM0_0_CMPB = AL_PWM_LOAD - 1u;
    GPIO_DATA(GPIO_A, 0xC0u) = 0u;       /* the direction pins low */
}

void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2) {
    PWM0_0_CMPA = duty_compare(duty_1);
    PWM0_0_CMPB = duty_compare(duty_2);
    GPIO_DATA(GPIO_A, 0x40u) = forward_1 ? 0x40u : 0u;
    GPIO_DATA(GPIO_A, 0x80u) = forward_2 ? 0x80u : 0u;
}
