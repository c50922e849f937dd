/* The HAL of the host build: a simulator writes the inputs before a tick and reads the
 * outputs after it (adaptleg.firmware, through ctypes). */
#include "al_hal.h"
#include "al_hal_host.h"

#include <string.h>


al_hal_host_pins al_hal_host = {0, 0u, 0.0f, 1, 0, 0, {0.0f, 0.0f}, {1, 1}, 0u};

uint8_t al_hal_restart_cause(void) { return (uint8_t)al_hal_host.restart_cause; }

int32_t al_hal_knee_encoder_counts(void) { return al_hal_host.knee_encoder_counts; }
uint32_t al_hal_load_cell_adc(void) { return al_hal_host.load_cell_adc; }

void al_hal_set_drive(float duty, int forward) {
    al_hal_host.drive_duty = duty;
    al_hal_host.drive_forward = forward;
}

void al_hal_drives_off(void) {
    al_hal_host.drive_duty = al_hal_host.ankle_duty[0] = al_hal_host.ankle_duty[1] = 0.0f;
}

int32_t al_hal_ankle_encoder_counts(void) { return al_hal_host.ankle_encoder_counts; }
int32_t al_hal_roll_encoder_counts(void) { return al_hal_host.roll_encoder_counts; }

void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2) {
    al_hal_host.ankle_duty[0] = duty_1;
    al_hal_host.ankle_forward[0] = forward_1;
    al_hal_host.ankle_duty[1] = duty_2;
    al_hal_host.ankle_forward[1] = forward_2;
}

/* The links: links 0 and 1 are the boards' host links, 2 and 3 their ends of the wire between
 * them (AL_HOST_PEER_LINK + board); al_hal_host_select says whose a program's reads and writes
 * are, so two boards' programs run in one process. Each link has a UART's software side
 * (al_uart.h), as on the TM4C123, and behind it one of two wires:
 *   ideal     (after power-up) bytes pass at once: the simulator's pushes are in the receive
 *             ring, the transmit ring is what it pulls;
 *   modelled  the TM4C123's UART (al_hal_host_link_reset with a baud rate): 16-byte FIFOs, one
 *             byte each way per 10 bit periods of the time the simulator lets pass
 *             (al_hal_host_elapse), the interrupt at the FIFOs' half levels (UARTIFLS's reset
 *             value) and after 32 bit periods without a byte, a full receive FIFO an overrun.
 *             Without the interrupt the UART is served only when the program reads or writes,
 *             as a polled HAL's is. */
#define AL_HOST_LINKS 4u
#define AL_HOST_PEER_LINK 2u
#define AL_FIFO_BYTES 16u
#define AL_FIFO_TRIGGER 8u     /* half full (receive), half empty (transmit) */
#define AL_RX_TIMEOUT_BYTES 4u /* 32 bit periods, in byte periods of 10 bits, rounded up */
#define AL_WIRE_BYTES 8192u    /* bytes on their way: the far end's buffers */
#define AL_MICROSECONDS 1000000u

typedef struct {
    uint32_t words[AL_FIFO_BYTES];
    uint32_t first, count;
} al_host_fifo;

typedef struct {
    uint8_t bytes[AL_WIRE_BYTES];
    uint32_t first, count;
} al_host_wire;

typedef struct {
    al_uart uart;            /* the software side, as the TM4C123's HAL has it */
    uint32_t baud;           /* 0: the ideal wire */
    int interrupts;          /* the modelled UART's interrupt enabled */
    al_host_fifo tx_fifo, rx_fifo;
    al_host_wire incoming;   /* sent by the far end, not yet on the line */
    al_host_wire outgoing;   /* off the line, for the simulator to pull */
    uint32_t overrun;        /* a byte was lost: the next received word says so */
    uint32_t quiet_bytes;    /* byte periods since a byte arrived */
    uint64_t bit_credit;     /* microseconds x baud not yet a whole byte period */
} al_host_link;

static al_host_link links[AL_HOST_LINKS];
static uint32_t selected = 0u;

static int fifo_push(al_host_fifo *f, uint32_t word) {
    if (f->count == AL_FIFO_BYTES) {
        return 0;
    }
    f->words[(f->first + f->count) % AL_FIFO_BYTES] = word;
    f->count += 1u;
    return 1;
}

static uint32_t fifo_pop(al_host_fifo *f) {
    const uint32_t word = f->words[f->first];
    f->first = (f->first + 1u) % AL_FIFO_BYTES;
    f->count -= 1u;
    return word;
}

static int wire_put(al_host_wire *w, uint8_t byte) {
    if (w->count == AL_WIRE_BYTES) {
        return 0;
    }
    w->bytes[(w->first + w->count) % AL_WIRE_BYTES] = byte;
    w->count += 1u;
    return 1;
}

static uint8_t wire_take(al_host_wire *w) {
    const uint8_t byte = w->bytes[w->first];
    w->first = (w->first + 1u) % AL_WIRE_BYTES;
    w->count -= 1u;
    return byte;
}

/* What the TM4C123 HAL's interrupt handler does: the receive FIFO into the ring, the transmit
 * FIFO filled from the ring. */
static void serve(al_host_link *l) {
    while (l->rx_fifo.count > 0u) {
        al_uart_received(&l->uart, fifo_pop(&l->rx_fifo));
    }
    uint8_t byte;
    while (l->tx_fifo.count < AL_FIFO_BYTES && al_uart_get(&l->uart.tx, &byte)) {
        (void)fifo_push(&l->tx_fifo, byte);
    }
}

/* One byte period of the modelled line, both ways. */
static void byte_period(al_host_link *l) {
    int interrupt = 0;
    if (l->tx_fifo.count > 0u) {
        (void)wire_put(&l->outgoing, (uint8_t)fifo_pop(&l->tx_fifo));
        interrupt |= l->tx_fifo.count == AL_FIFO_TRIGGER; /* came down through the level */
    }
    if (l->incoming.count > 0u) {
        const uint8_t byte = wire_take(&l->incoming);
        l->quiet_bytes = 0u;
        if (fifo_push(&l->rx_fifo, byte | (l->overrun ? AL_UART_OVERRUN_ERROR : 0u))) {
            l->overrun = 0u;
            interrupt |= l->rx_fifo.count == AL_FIFO_TRIGGER;
        } else {
            l->overrun = 1u; /* the FIFO full: this byte is lost */
        }
    } else if (l->rx_fifo.count > 0u && ++l->quiet_bytes == AL_RX_TIMEOUT_BYTES) {
        interrupt = 1; /* the receive timeout */
    }
    if (interrupt && l->interrupts) {
        serve(l);
    }
}

static al_host_link *program_link(uint32_t offset) {
    return &links[offset + selected];
}

static int read_byte(al_host_link *l, uint8_t *byte) {
    if (l->baud != 0u && !l->interrupts) {
        serve(l); /* polled: the FIFO read when the program reads */
    }
    return al_uart_get(&l->uart.rx, byte);
}

int al_hal_read_byte(uint8_t *byte) { return read_byte(program_link(0u), byte); }

static int write_bytes(al_host_link *l, const uint8_t *bytes, uint32_t count) {
    const int taken = al_uart_put_all(&l->uart.tx, bytes, count);
    if (l->baud != 0u) {
        serve(l); /* the kick: the transmit FIFO filled at once, as the TM4C123 HAL does */
    }
    return taken;
}

int al_hal_write(const uint8_t *bytes, uint32_t count) {
    return write_bytes(program_link(0u), bytes, count);
}

int al_hal_peer_read_byte(uint8_t *byte) {
    return read_byte(program_link(AL_HOST_PEER_LINK), byte);
}

int al_hal_peer_write(const uint8_t *bytes, uint32_t count) {
    return write_bytes(program_link(AL_HOST_PEER_LINK), bytes, count);
}

void al_hal_link_errors(int peer, al_uart_errors *errors) {
    *errors = program_link(peer ? AL_HOST_PEER_LINK : 0u)->uart.errors;
}

void al_hal_host_select(uint32_t link) { selected = link % AL_HOST_PEER_LINK; }

void al_hal_host_link_reset(uint32_t link, uint32_t baud, int interrupts) {
    al_host_link *l = &links[link % AL_HOST_LINKS];
    memset(l, 0, sizeof *l);
    l->baud = baud;
    l->interrupts = interrupts;
}

uint32_t al_hal_host_push(uint32_t link, const uint8_t *bytes, uint32_t count) {
    al_host_link *l = &links[link % AL_HOST_LINKS];
    uint32_t taken = 0u;
    while (taken < count && (l->baud != 0u ? wire_put(&l->incoming, bytes[taken])
                                           : al_uart_put(&l->uart.rx, bytes[taken]))) {
        ++taken;
    }
    return taken;
}

uint32_t al_hal_host_pull(uint32_t link, uint8_t *bytes, uint32_t capacity) {
    al_host_link *l = &links[link % AL_HOST_LINKS];
    uint32_t given = 0u;
    if (l->baud != 0u) {
        for (; given < capacity && l->outgoing.count > 0u; ++given) {
            bytes[given] = wire_take(&l->outgoing);
        }
        return given;
    }
    while (given < capacity && al_uart_get(&l->uart.tx, &bytes[given])) {
        ++given;
    }
    return given;
}

void al_hal_host_elapse(uint32_t link, uint32_t microseconds) {
    al_host_link *l = &links[link % AL_HOST_LINKS];
    if (l->baud == 0u) {
        return;
    }
    l->bit_credit += (uint64_t)microseconds * l->baud;
    const uint64_t per_byte = 10u * (uint64_t)AL_MICROSECONDS; /* 8N1: 10 bits a byte */
    for (; l->bit_credit >= per_byte; l->bit_credit -= per_byte) {
        byte_period(l);
    }
}
