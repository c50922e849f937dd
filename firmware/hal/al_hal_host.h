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
} al_hal_host_pins;

extern al_hal_host_pins al_hal_host;

/* The simulator's side of link 0 or 1: bytes to the board (how many it took), from it (how
 * many); which link the board's HAL calls use until the next select. */
uint32_t al_hal_host_push(uint32_t link, const uint8_t *bytes, uint32_t count);
uint32_t al_hal_host_pull(uint32_t link, uint8_t *bytes, uint32_t capacity);
void al_hal_host_select(uint32_t link);

#endif
