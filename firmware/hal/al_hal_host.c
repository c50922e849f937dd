/* The HAL of the host build: a simulator writes the inputs before a tick and reads the
 * outputs after it (adaptleg.firmware, through ctypes). */
#include "al_hal.h"
#include "al_hal_host.h"


al_hal_host_pins al_hal_host = {0, 0u, 0.0f, 1, 0, 0, {0.0f, 0.0f}, {1, 1}};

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

/* The links: per board a pair of byte rings a simulator fills and drains (al_hal_host_push,
 * al_hal_host_pull); al_hal_host_select says whose a program's reads and writes are, so two
 * boards' programs run in one process, each on its own link. Links 0 and 1 are the boards'
 * host links, 2 and 3 their ends of the wire between them (AL_HOST_PEER_LINK + board). */
#define AL_HOST_RING 512u
#define AL_HOST_LINKS 4u
#define AL_HOST_PEER_LINK 2u

typedef struct {
    uint8_t bytes[AL_HOST_RING];
    uint32_t head, tail; /* head: next to write; tail: next to read; empty when equal */
} al_host_ring;

static al_host_ring to_board[AL_HOST_LINKS], from_board[AL_HOST_LINKS];
static uint32_t selected = 0u;

static int ring_put(al_host_ring *ring, uint8_t byte) {
    const uint32_t next = (ring->head + 1u) % AL_HOST_RING;
    if (next == ring->tail) {
        return 0; /* full */
    }
    ring->bytes[ring->head] = byte;
    ring->head = next;
    return 1;
}

static int ring_get(al_host_ring *ring, uint8_t *byte) {
    if (ring->tail == ring->head) {
        return 0;
    }
    *byte = ring->bytes[ring->tail];
    ring->tail = (ring->tail + 1u) % AL_HOST_RING;
    return 1;
}

int al_hal_read_byte(uint8_t *byte) { return ring_get(&to_board[selected], byte); }
int al_hal_write_byte(uint8_t byte) { return ring_put(&from_board[selected], byte); }

int al_hal_peer_read_byte(uint8_t *byte) {
    return ring_get(&to_board[AL_HOST_PEER_LINK + selected], byte);
}
int al_hal_peer_write_byte(uint8_t byte) {
    return ring_put(&from_board[AL_HOST_PEER_LINK + selected], byte);
}

void al_hal_host_select(uint32_t link) { selected = link % AL_HOST_PEER_LINK; }

uint32_t al_hal_host_push(uint32_t link, const uint8_t *bytes, uint32_t count) {
    uint32_t taken = 0u;
    while (taken < count && ring_put(&to_board[link % AL_HOST_LINKS], bytes[taken])) {
        ++taken;
    }
    return taken;
}

uint32_t al_hal_host_pull(uint32_t link, uint8_t *bytes, uint32_t capacity) {
    uint32_t given = 0u;
    while (given < capacity && ring_get(&from_board[link % AL_HOST_LINKS], &bytes[given])) {
        ++given;
    }
    return given;
}
