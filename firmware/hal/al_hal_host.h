/* The host build's HAL (al_hal_host.c): the pins a simulator writes before a tick and reads after
 * it, and the link's two byte rings. Mirrored by adaptleg.firmware.bindings.CHalPins. */
#ifndef AL_HAL_HOST_H
#define AL_HAL_HOST_H

#include <stdint.h>

typedef struct {
    int32_t knee_encoder_counts;
    uint32_t load_cell_adc;
    float drive_duty;
    int32_t drive_forward;
    int32_t ankle_encoder_counts;
    int32_t roll_encoder_counts;
    float ankle_duty[2];
    int32_t ankle_forward[2];
    uint32_t restart_cause; /* AL_RESTART_*: what the next program's start reads */
} al_hal_host_pins;

extern al_hal_host_pins al_hal_host;

/* The simulator's side of a link (0, 1: the boards' host links; 2, 3: their ends of the wire
 * between them): bytes to the board (how many it took), from it (how many); which board's links
 * the HAL calls use until the next select. */
uint32_t al_hal_host_push(uint32_t link, const uint8_t *bytes, uint32_t count);
uint32_t al_hal_host_pull(uint32_t link, uint8_t *bytes, uint32_t capacity);
void al_hal_host_select(uint32_t link);
/* A link as after power-up, its bytes and error counts gone: an ideal wire (baud 0) or the
 * TM4C123's UART at baud [bit/s], with its interrupt or polled (interrupts 0). */
void al_hal_host_link_reset(uint32_t link, uint32_t baud, int interrupts);
/* Time passes on a modelled link's line [us] (nothing happens on an ideal one). */
void al_hal_host_elapse(uint32_t link, uint32_t microseconds);

#endif
