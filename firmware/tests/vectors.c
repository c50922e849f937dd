/* The same recorded-input run on the host and on the emulated Cortex-M4: each law stepped on
 * inputs from a deterministic integer generator, every result printed as its float32 bits. The
 * two outputs must be identical (tests/firmware/test_qemu.py). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "al_aivsde.h"
#include "al_force_pi.h"
#include "al_knee_adaptive.h"
#include "al_low_pass.h"

static uint32_t seed = 20261215u;

static float uniform(float low, float high) { /* a 32-bit LCG: the same bits everywhere */
    seed = seed * 1664525u + 1013904223u;
    return low + (high - low) * ((float)(seed >> 8) / 16777216.0f);
}

static void show(float value) {
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    printf("%08lx\n", (unsigned long)bits);
}

int main(void) {
    const al_knee_params knee = {3.0f, 1.0f, 0.5f, 0.01f,
                                 {0.99955f, 0.0099f, -0.0891f, 0.9402f, 4.99e-5f, 0.0099f},
                                 974.0f, 57.3f, {71.6f, 1146.0f, 1.72f}, 45.0f, 0.1f,
                                 {0.0f, -0.048f, 0.30f, 0.05f}, 1u, 9.81f};
    const al_force_pi_params pi = {0.05f, 0.08f, 1e-3f, 0.1f, -12.0f, 12.0f};
    const al_low_pass_params filter = {50.0f, 0.001f, 0.2695973f};
    const al_aivsde_params estimator = {10.0f, 20.0f, 5.0f, 0.1f, 1.0f};
    const float theta0[3] = {-0.77f, -40.35f, 1.69f};
    al_knee_state k;
    al_force_pi_state f;
    al_low_pass_state l;
    al_aivsde_state a;
    al_knee_init(&k, -0.05f, theta0, 0.0f);
    al_force_pi_init(&f, 100.0f);
    al_low_pass_init(&l);
    al_aivsde_init(&a, 2000.0f, 0.1f);
    for (int i = 0; i < 2000; ++i) {
        /* Drawn one statement each: C leaves the order of a call's arguments open. */
        float v[2], in[7];
        v[0] = uniform(-1.0f, 1.0f);
        v[1] = uniform(-1.0f, 1.0f);
        const float low[7] = {-0.5f, -1.5f, -3.0f, -3.0f, -1.5f, -2.0f, -5.0f};
        const float high[7] = {0.5f, 0.5f, 3.0f, 3.0f, 0.5f, 2.0f, 5.0f};
        for (int j = 0; j < 7; ++j) {
            in[j] = uniform(low[j], high[j]);
        }
        show(al_knee_step(&knee, &k, in[0], in[1], in[2], in[3], v, in[4], in[5], in[6], 0.01f));
        show(k.theta[0]);
        show(k.theta[1]);
        show(k.theta[2]);
        const float raw = uniform(1500.0f, 2500.0f);
        const float counts = al_low_pass_step(&filter, &l, raw, 0.001f);
        show(counts);
        const float desired = uniform(1500.0f, 2500.0f);
        show(al_force_pi_step(&pi, &f, counts, desired, 0.001f));
        const float r = 2000.0f + uniform(-50.0f, 50.0f);
        show(al_aivsde_step(&estimator, &a, r, 0.001f));
    }
    return 0;
}
