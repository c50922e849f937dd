/* C unit tests of the firmware steps: properties that fail if a step is wrong. (Their values
 * against the Python steps: tests/firmware/ of the Python package, on 10,000+ inputs.) */
#include <stdio.h>

#include "al_aivsde.h"
#include "al_force_pi.h"
#include "al_hal.h"
#include "al_knee_adaptive.h"
#include "al_low_pass.h"
#include "al_projection.h"
#include "al_hal_host.h"
#include "knee_board_config.h"

static int failures = 0;

#define CHECK(condition)                                                      \
    do {                                                                      \
        if (!(condition)) {                                                   \
            fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #condition); \
            ++failures;                                                       \
        }                                                                     \
    } while (0)

static al_knee_params knee_params(void) {
    al_knee_params p = {3.0f, 1.0f, 0.5f, 0.01f, {0.9996f, 0.0099f, -0.0891f, 0.9402f, 4.9e-5f, 0.0099f},
                        974.0f, 57.3f, {71.6f, 1146.0f, 1.72f}, INFINITY, 0.1f,
                        {0.0f, -0.048f, 0.30f, 0.05f}, 0u, 9.81f};
    return p;
}

static void test_knee_fault_holds_everything(void) {
    const al_knee_params p = knee_params();
    const float theta0[3] = {-0.77f, -40.35f, 1.69f}, v[2] = {0.0f, 0.0f};
    al_knee_state s;
    al_knee_init(&s, -0.05f, theta0, 0.0f);
    const float good = al_knee_step(&p, &s, 0.0f, -0.05f, 0.0f, 0.1f, v, -0.07f, 0.0f, 0.0f, 0.01f);
    const al_knee_state before = s;
    const float bad_inputs[4] = {NAN, INFINITY, -INFINITY, 1e38f};
    for (int i = 0; i < 4; ++i) {
        const float out = al_knee_step(&p, &s, 0.0f, bad_inputs[i], bad_inputs[i], 0.1f, v,
                                       -0.07f, 0.0f, 0.0f, 0.01f);
        CHECK(out == good);
        CHECK(s.fault_count == (uint32_t)(i + 1));
        for (int k = 0; k < 3; ++k) {
            CHECK(s.theta[k] == before.theta[k]);
        }
        CHECK(s.reference_position == before.reference_position);
    }
    const float bad_periods[5] = {NAN, 0.0f, -0.01f, 2.0f, 0.001f};
    for (int i = 0; i < 5; ++i) {
        CHECK(al_knee_step(&p, &s, 0.0f, -0.05f, 0.0f, 0.1f, v, -0.07f, 0.0f, 0.0f,
                           bad_periods[i]) == good);
    }
    CHECK(s.fault_count == 9u);
    al_knee_step(&p, &s, 0.0f, -0.05f, 0.0f, 0.1f, v, -0.07f, 0.0f, 0.0f, 0.01f);
    CHECK(s.fault_count == 0u && s.version == AL_STATE_VERSION);
}

static void test_projection_keeps_theta_in_the_bound(void) {
    const float theta[2] = {3.0f, 4.0f}, outward[2] = {300.0f, 400.0f};
    float out[2];
    al_projected_euler_step(out, theta, outward, 2, 1.0f, 5.0f, 0.1f);
    CHECK(out[0] * out[0] + out[1] * out[1] <= 25.0f * 1.1f * (1.0f + 1e-6f));
    al_projected_euler_step(out, theta, outward, 2, 0.01f, INFINITY, 0.1f);
    CHECK(out[0] == 3.0f + 0.01f * 300.0f && out[1] == 4.0f + 0.01f * 400.0f);
}

static void test_pi_saturates_without_winding_up(void) {
    const al_force_pi_params p = {0.2f, 0.4f, 0.0f, INFINITY, -12.0f, 12.0f};
    al_force_pi_state s;
    al_force_pi_init(&s, 0.0f);
    for (int k = 0; k < 1000; ++k) {
        CHECK(al_force_pi_step(&p, &s, 2300.0f, 2000.0f, 0.001f) == 12.0f);
    }
    CHECK(0.4f * s.integral < 12.0f); /* the integral stopped where the output saturated */
    CHECK(al_force_pi_step(&p, &s, NAN, 2000.0f, 0.001f) == 12.0f && s.fault_count == 1u);
}

static void test_low_pass_primes_and_converges(void) {
    const al_low_pass_params p = {50.0f, 0.001f, 0.2695973f}; /* 1 - exp(-2 pi 50 0.001) */
    al_low_pass_state s;
    al_low_pass_init(&s);
    CHECK(al_low_pass_step(&p, &s, 10.0f, 0.001f) == 10.0f);
    float y = 0.0f;
    for (int k = 0; k < 2000; ++k) {
        y = al_low_pass_step(&p, &s, 20.0f, 0.001f);
    }
    CHECK(fabsf(y - 20.0f) < 1e-3f);
    CHECK(al_low_pass_step(&p, &s, INFINITY, 0.001f) == y && s.fault_count == 1u);
}

static void test_aivsde_estimates_a_ramp_rate(void) {
    const al_aivsde_params p = {10.0f, 20.0f, 5.0f, 0.1f, 1.0f};
    al_aivsde_state s;
    al_aivsde_init(&s, 0.0f, 0.1f);
    float estimate = 0.0f;
    for (int k = 1; k <= 5000; ++k) {
        estimate = al_aivsde_step(&p, &s, 3.0f * 0.001f * (float)k, 0.001f); /* r = 3 t */
    }
    CHECK(fabsf(estimate - 3.0f) < 0.05f);
}


static void test_generated_knee_board_holds_still_at_its_start(void) {
    /* The squat's configuration, the leg held at its start: the board's command stays bounded
     * and its laws fault-free. */
    al_knee_board board;
    const al_knee_board_config *c = &al_knee_board_configuration;
    const float counts = c->q2_0 / c->rad_per_count;
    al_knee_board_init(&board, c, 0.0f, counts);
    al_hal_host.knee_encoder_counts = (int32_t)(counts - 0.5f);
        al_hal_host.load_cell_adc = 2048u;
    for (int k = 0; k < 100; ++k) {
        al_knee_board_tick(&board, c, 0);
    }
    CHECK(board.ticks == 100u && board.knee.fault_count == 0u && board.force.fault_count == 0u);
    CHECK(al_hal_host.drive_duty >= 0.0f && al_hal_host.drive_duty <= 1.0f);
    CHECK(board.version == AL_STATE_VERSION);
    /* An ADC count no 12-bit converter gives, and a corrupt encoder word: the laws hold. */
    const float held = board.current_a;
    al_hal_host.load_cell_adc = 70000u;
    al_knee_board_tick(&board, c, 0);
    CHECK(board.force.fault_count == 1u && board.filter.fault_count == 1u);
    CHECK(board.current_a == held);
    al_hal_host.load_cell_adc = 2048u;
    al_hal_host.knee_encoder_counts = 1 << 20;
    for (int k = 0; k < 10; ++k) {
        al_knee_board_tick(&board, c, 0);
    }
    CHECK(board.knee_rate.fault_count == 10u && board.knee.fault_count == 1u);
}


static void test_host_link_bytes_pass_in_order_and_never_block(void) {
    const uint8_t sent[3] = {0x00u, 0x7Eu, 0xFFu};
    CHECK(al_hal_host_push(0u, sent, 3u) == 3u);
    uint8_t byte = 0u;
    for (int i = 0; i < 3; ++i) {
        CHECK(al_hal_read_byte(&byte) == 1 && byte == sent[i]);
    }
    CHECK(al_hal_read_byte(&byte) == 0); /* nothing more: returns at once */
    uint8_t frame[100];
    for (uint32_t i = 0u; i < 100u; ++i) {
        frame[i] = (uint8_t)i;
    }
    int taken = 0;
    for (int i = 0; i < 6; ++i) {
        taken += al_hal_write(frame, 100u);
    }
    CHECK(taken == 5); /* the ring holds 511: the sixth frame is refused whole, not blocked on */
    uint8_t back[600];
    CHECK(al_hal_host_pull(0u, back, 600u) == 500u && back[0] == 0u && back[499] == 99u);
}

static void test_uart_counts_its_errors_and_keeps_only_good_bytes(void) {
    static al_uart uart; /* zeroed: as after power-up */
    al_uart_received(&uart, 0x41u);
    al_uart_received(&uart, 0x42u | AL_UART_FRAMING_ERROR);
    al_uart_received(&uart, 0x43u | AL_UART_PARITY_ERROR);
    al_uart_received(&uart, 0x00u | AL_UART_BREAK_ERROR | AL_UART_FRAMING_ERROR);
    al_uart_received(&uart, 0x44u | AL_UART_OVERRUN_ERROR); /* lost before it; itself good */
    CHECK(uart.errors.framing == 2u && uart.errors.parity == 1u && uart.errors.overruns == 1u);
    uint8_t byte = 0u;
    CHECK(al_uart_get(&uart.rx, &byte) == 1 && byte == 0x41u);
    CHECK(al_uart_get(&uart.rx, &byte) == 1 && byte == 0x44u);
    CHECK(al_uart_get(&uart.rx, &byte) == 0);
    for (uint32_t i = 0u; i < AL_UART_RING_BYTES; ++i) { /* one more than the ring holds */
        al_uart_received(&uart, i & 0xFFu);
    }
    CHECK(uart.errors.overruns == 2u); /* the byte with no room */
}

static void test_modelled_uart_carries_its_baud_rate_and_overruns_when_polled(void) {
    /* 921,600 baud 8N1: 92.16 bytes a millisecond each way. 200 bytes from the host to a
     * board that reads after 1 ms and 3 ms: with the interrupt all arrive; polled, the 16-byte
     * FIFO keeps 16 each time and the rest is lost. */
    uint8_t bytes[200], byte = 0u;
    for (uint32_t i = 0u; i < 200u; ++i) {
        bytes[i] = (uint8_t)i;
    }
    for (int interrupts = 1; interrupts >= 0; --interrupts) {
        al_hal_host_link_reset(0u, 921600u, interrupts);
        al_hal_host_select(0u);
        CHECK(al_hal_host_push(0u, bytes, 200u) == 200u);
        al_hal_host_elapse(0u, 1000u);
        uint32_t read = 0u;
        while (al_hal_read_byte(&byte)) {
            CHECK(byte == (uint8_t)read);
            ++read;
        }
        al_hal_host_elapse(0u, 2000u);
        uint32_t later = 0u;
        while (al_hal_read_byte(&byte)) {
            ++later;
        }
        al_uart_errors errors;
        al_hal_link_errors(0, &errors);
        if (interrupts) { /* 92 in the first ms, bar the last 4 the receive timeout holds back */
            CHECK(read >= 80u && read <= 92u && read + later == 200u && errors.overruns == 0u);
        } else {
            /* two losses; the data register flags one with the next byte received, so the
             * second is counted when a byte comes after it */
            CHECK(read == 16u && later == 16u && errors.overruns == 1u);
        }
        /* the other way: 300 bytes written at once leave at the baud rate, in order */
        uint8_t frame[300];
        for (uint32_t i = 0u; i < 300u; ++i) {
            frame[i] = (uint8_t)i;
        }
        CHECK(al_hal_write(frame, 300u) == 1);
        uint8_t out[400];
        al_hal_host_elapse(0u, 1000u);
        const uint32_t first_ms = al_hal_host_pull(0u, out, 400u);
        al_hal_host_elapse(0u, 3000u);
        const uint32_t rest = al_hal_host_pull(0u, out + first_ms, 400u - first_ms);
        if (interrupts) {
            CHECK(first_ms == 92u && first_ms + rest == 300u && out[299] == (uint8_t)299);
        } else { /* polled: the FIFO the write filled, and nothing after */
            CHECK(first_ms == 16u && rest == 0u);
        }
        al_hal_host_link_reset(0u, 0u, 1);
    }
}

int main(void) {
    void (*const tests[])(void) = {
        test_host_link_bytes_pass_in_order_and_never_block,
        test_uart_counts_its_errors_and_keeps_only_good_bytes,
        test_modelled_uart_carries_its_baud_rate_and_overruns_when_polled,
        test_generated_knee_board_holds_still_at_its_start,
        test_knee_fault_holds_everything,
        test_projection_keeps_theta_in_the_bound,
        test_pi_saturates_without_winding_up,
        test_low_pass_primes_and_converges,
        test_aivsde_estimates_a_ramp_rate,
    };
    const int count = (int)(sizeof tests / sizeof tests[0]);
    for (int i = 0; i < count; ++i) {
        tests[i]();
    }
    if (failures) {
        fprintf(stderr, "%d checks failed\n", failures);
        return 1;
    }
    printf("%d tests passed\n", count);
    return 0;
}
