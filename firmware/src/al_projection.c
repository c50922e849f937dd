/* adaptleg.control.projection.projected_euler_step_into, in float32. */
#include "al_projection.h"

static float dot(const float *a, const float *b, int n) {
    float total = 0.0f;
    for (int i = 0; i < n; ++i) {
        total += a[i] * b[i];
    }
    return total;
}

void al_projected_euler_step(float *out, const float *theta, const float *y, int n, float dt,
                             float theta_max, float epsilon) {
    if (!isfinite(theta_max)) {
        for (int i = 0; i < n; ++i) {
            out[i] = theta[i] + dt * y[i];
        }
        return;
    }
    const float theta_sq = dot(theta, theta, n);
    const float outward = dot(theta, y, n);
    const float bound_sq = theta_max * theta_max;
    const float f = (theta_sq - bound_sq) / (epsilon * bound_sq); /* (3.75) */
    const float scale = (f < 0.0f || outward <= 0.0f) ? 0.0f : outward / theta_sq * f; /* (3.76) */
    float norm_sq = 0.0f;
    for (int i = 0; i < n; ++i) {
        out[i] = theta[i] + dt * (y[i] - scale * theta[i]);
        norm_sq += out[i] * out[i];
    }
    const float limit_sq = bound_sq * (1.0f + epsilon);
    if (norm_sq > limit_sq) {
        const float shrink = sqrtf(limit_sq / norm_sq);
        for (int i = 0; i < n; ++i) {
            out[i] *= shrink;
        }
    }
}
