/* A UART's rings and error counts (al_uart.h). */
#include "al_uart.h"

#define AL_UART_RING_MASK (AL_UART_RING_BYTES - 1u)

int al_uart_put(al_uart_ring *ring, uint8_t byte) {
    const uint32_t head = ring->head;
    if (((head + 1u) & AL_UART_RING_MASK) == ring->tail) {
        return 0;
    }
    ring->bytes[head] = byte;
    ring->head = (head + 1u) & AL_UART_RING_MASK; /* after the byte: the consumer sees it whole */
    return 1;
}

int al_uart_put_all(al_uart_ring *ring, const uint8_t *bytes, uint32_t count) {
    const uint32_t head = ring->head;
    const uint32_t room = (ring->tail + AL_UART_RING_BYTES - head - 1u) & AL_UART_RING_MASK;
    if (count > room) {
        return 0;
    }
    for (uint32_t i = 0u; i < count; ++i) {
        ring->bytes[(head + i) & AL_UART_RING_MASK] = bytes[i];
    }
    ring->head = (head + count) & AL_UART_RING_MASK; /* after the bytes: seen whole */
    return 1;
}

int al_uart_get(al_uart_ring *ring, uint8_t *byte) {
    const uint32_t tail = ring->tail;
    if (tail == ring->head) {
        return 0;
    }
    *byte = ring->bytes[tail];
    ring->tail = (tail + 1u) & AL_UART_RING_MASK;
    return 1;
}

void al_uart_received(al_uart *uart, uint32_t data_word) {
    if (data_word & AL_UART_OVERRUN_ERROR) {
        uart->errors.overruns += 1u;
    }
    if (data_word & (AL_UART_FRAMING_ERROR | AL_UART_BREAK_ERROR)) {
        uart->errors.framing += 1u;
    } else if (data_word & AL_UART_PARITY_ERROR) {
        uart->errors.parity += 1u;
    } else if (!al_uart_put(&uart->rx, (uint8_t)(data_word & 0xFFu))) {
        uart->errors.overruns += 1u;
    }
}
