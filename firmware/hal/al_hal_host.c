/* The HAL of the host build: a simulator writes the inputs before a tick and reads the
 * outputs after it (adaptleg.firmware, through ctypes). */
#include "al_hal.h"

typedef struct {
    int32_t knee_encoder_counts;
    int32_t relayed_ankle_counts;
    uint32_t load_cell_adc;
    float drive_duty;
    int32_t drive_forward;
    int32_t ankle_encoder_counts;
    int32_t roll_encoder_counts;
    int32_t relayed_knee_counts;
    float ankle_duty[2];
    int32_t ankle_forward[2];
} al_hal_host_pins;

al_hal_host_pins al_hal_host = {0, 0, 0u, 0.0f, 1, 0, 0, 0, {0.0f, 0.0f}, {1, 1}};

int32_t al_hal_knee_encoder_counts(void) { return al_hal_host.knee_encoder_counts; }
int32_t al_hal_relayed_ankle_counts(void) { return al_hal_host.relayed_ankle_counts; }
uint32_t al_hal_load_cell_adc(void) { return al_hal_host.load_cell_adc; }

void al_hal_set_drive(float duty, int forward) {
    al_hal_host.drive_duty = duty;
    al_hal_host.drive_forward = forward;
}

int32_t al_hal_ankle_encoder_counts(void) { return al_hal_host.ankle_encoder_counts; }
int32_t al_hal_roll_encoder_counts(void) { return al_hal_host.roll_encoder_counts; }
int32_t al_hal_relayed_knee_counts(void) { return al_hal_host.relayed_knee_counts; }

void al_hal_set_ankle_drives(float duty_1, int forward_1, float duty_2, int forward_2) {
    al_hal_host.ankle_duty[0] = duty_1;
    al_hal_host.ankle_forward[0] = forward_1;
    al_hal_host.ankle_duty[1] = duty_2;
    al_hal_host.ankle_forward[1] = forward_2;
}
