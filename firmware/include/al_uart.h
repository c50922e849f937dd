/* A UART's software side, the same on every HAL that has a UART: two byte rings between the
 * program and the UART's 16-byte FIFOs, which its interrupt fills and drains, and the errors the
 * UART flags on the bytes it receives. The program puts and gets bytes at any time and never
 * waits; the interrupt keeps the wire busy between ticks, so a link carries the baud rate's
 * bytes (921,600 baud 8N1: 92 bytes per 1 ms tick), not one FIFO per tick. */
#ifndef AL_UART_H
#define AL_UART_H

#include <stdint.h>

#define AL_UART_RING_BYTES 512u /* a power of two: 5 ms of the wire at 921,600 baud */

/* Received data as a PL011-type UART's data register gives it (the TM4C123's UARTDR): the
 * byte in bits 7..0, then its error flags. */
#define AL_UART_FRAMING_ERROR (1u << 8) /* no stop bit: the byte is garbage */
#define AL_UART_PARITY_ERROR (1u << 9)
#define AL_UART_BREAK_ERROR (1u << 10)  /* the line held low for a frame */
#define AL_UART_OVERRUN_ERROR (1u << 11) /* the FIFO was full: bytes before this one were lost */

/* One producer and one consumer each: head is written only by the producer, tail only by the
 * consumer, so the program and the interrupt share a ring without a lock. */
typedef struct {
    uint8_t bytes[AL_UART_RING_BYTES];
    volatile uint32_t head; /* the next byte's slot */
    volatile uint32_t tail; /* the oldest byte's; empty when equal to head */
} al_uart_ring;

/* Counts since power-up (they wrap). */
typedef struct {
    uint32_t overruns; /* receptions lost: the FIFO was full (one or more bytes), or a byte
                        * found the receive ring full */
    uint32_t framing;  /* bytes dropped for a framing error or a break */
    uint32_t parity;   /* bytes dropped for a parity error */
} al_uart_errors;

typedef struct {
    al_uart_ring rx; /* the interrupt puts, the program gets */
    al_uart_ring tx; /* the program puts, the interrupt (or the program's kick) gets */
    al_uart_errors errors;
} al_uart;

/* 1 when the byte was put, 0 when the ring is full. */
int al_uart_put(al_uart_ring *ring, uint8_t byte);
/* 1 when all count bytes were put, 0 (and none put) when the ring has no room for them all. */
int al_uart_put_all(al_uart_ring *ring, const uint8_t *bytes, uint32_t count);
/* 1 and the oldest byte, or 0 when the ring is empty. */
int al_uart_get(al_uart_ring *ring, uint8_t *byte);
/* The interrupt's side of one received data word: a byte without error into the receive ring
 * (an overrun flag counted, the byte kept); a byte with a framing, break or parity error
 * counted and dropped; a full ring counted as an overrun. */
void al_uart_received(al_uart *uart, uint32_t data_word);

#endif
