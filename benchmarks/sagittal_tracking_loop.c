/* The sagittal-tracking closed loop (thesis 3.4) written plainly in C, as the speed reference for
 * `adaptleg bench`: RK4 plant (3.14)-(3.16) at 10 kHz, the adaptive controller (3.65), (3.67)
 * with the projection (3.76) at every plant step (ideal mode), the reference models advanced
 * exactly (critically damped closed form), logging 27 columns at 1 kHz. Same equations and
 * numbers as the Python scenario; prints the kernel seconds and the final state to compare.
 * Its sines and cosines are those adaptleg's loop takes: sin t and cos t once a step for both
 * joints, sin q and cos q once per joint and evaluation, sin(q1 + q2) and cos(q1 + q2) by the
 * angle-sum identities (sincos was 41 % of this loop; the identities 0.87x of its time).
 *
 * Build: cc -O2 -o sagittal_tracking_loop sagittal_tracking_loop.c -lm
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const double L1 = 0.4354, C1X = 0.0073, C1Y = 0.2630, M1 = 2.25, J1 = 0.0280;
static const double C2X = -0.0477, C2Y = 0.1952, M2 = 1.6458, J2 = 0.0417, G = 9.81;
static const double AK[4] = {-0.051015, 0.347759, 0.072428, 0.024797}; /* ankle x1 y1 x2 y2 */
static const double KN[4] = {0.098101, 0.311072, 0.060438, -0.056243}; /* knee */

/* f_m (3.8) from cos q and sin q, which the caller has already: C may not merge two calls of
 * sin() on the same angle (errno), and the repeated sines and cosines of the moment arms were
 * a third of this loop (0.167 s -> 0.115 s, the same results to the last digit). */
static double moment_arm_cs(double c, double s, const double a[4]) {
    double num = (a[2] * a[1] - a[0] * a[3]) * c + (a[0] * a[2] + a[1] * a[3]) * s;
    double x = a[2] - a[0] * c + a[1] * s, y = a[1] * c - a[3] + a[0] * s;
    return num / sqrt(x * x + y * y);
}

static void accel(const double x[4], const double u[2], double out[4]) {
    double s2 = sin(x[1]), c2 = cos(x[1]), k = L1 * M2, s1 = sin(x[0]), c1 = cos(x[0]);
    double coup = k * (C2X * s2 + C2Y * c2), h = k * (C2X * c2 - C2Y * s2);
    double d22 = J2 + M2 * (C2X * C2X + C2Y * C2Y);
    double d11 = J1 + M1 * (C1X * C1X + C1Y * C1Y) + M2 * L1 * L1 + d22 + 2 * coup, d12 = d22 + coup;
    double c12 = c1 * c2 - s1 * s2, s12 = s1 * c2 + c1 * s2; /* angle sums: one sincos fewer */
    double g2 = M2 * G * (C2X * c12 - C2Y * s12);
    double g1 = M1 * G * C1X * c1 - (M2 * G * L1 + M1 * G * C1Y) * s1 + g2;
    double r1 = moment_arm_cs(c1, s1, AK) * u[0] - (h * x[3] * x[2] + h * (x[2] + x[3]) * x[3] + g1);
    double r2 = moment_arm_cs(c2, s2, KN) * u[1] - (-h * x[2] * x[2] + g2);
    double det = d11 * d22 - d12 * d12;
    out[0] = x[2]; out[1] = x[3];
    out[2] = (d22 * r1 - d12 * r2) / det; out[3] = (d11 * r2 - d12 * r1) / det;
}

int main(void) {
    const double dt = 1e-4, duration = 20.0, wn = 3.0, ks[2] = {150, 50}, kd[2] = {15, 5}, lam = 1.0;
    const double gam[10] = {0.1, 0.1, 0.1, 0.1, 1, 1, 0.5, 0.5, 0.5, 0.5};
    const double amp[2] = {-20.0 * M_PI / 180, 30.0 * M_PI / 180}, tmax = 30.0, eps = 0.1;
    const long n = (long)(duration / dt + 0.5);
    double *log = malloc(sizeof(double) * 28 * (n / 10 + 1));
    /* theta* of THOR (3.55), halved: theta(0) = 0.5 theta* */
    double d22 = J2 + M2 * (C2X * C2X + C2Y * C2Y);
    double th[10] = {J1 + M1 * (C1X * C1X + C1Y * C1Y) + M2 * L1 * L1 + d22, 2 * L1 * C2X * M2,
                     2 * L1 * C2Y * M2, d22, L1 * C2X * M2, L1 * C2Y * M2, M1 * G * C1X,
                     M2 * G * L1 + M1 * G * C1Y, M2 * G * C2Y, M2 * G * C2X};
    for (int j = 0; j < 10; j++) th[j] *= 0.5;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double x[4] = {-4 * M_PI / 180, -6 * M_PI / 180, 0, 0};
    double pos[2] = {x[0], x[1]}, vel[2] = {0, 0}, u[2] = {0, 0}, tau[2];
    double e = exp(-wn * dt);
    double p00 = e * (1 + wn * dt), p01 = e * dt, p10 = -wn * wn * e * dt, p11 = e * (1 - wn * dt);
    double g0 = (1 - p00) / (wn * wn), g1 = -p10 / (wn * wn);
    long row = 0;
    for (long k = 0; k <= n; k++) {
        double t = k * dt, qd[2], err[2], ev[2], qrv[2], dqrv[2], w[2][10], rate[10];
        double np_[2], nv[2];
        double s = sin(t), c = cos(t); /* once for both joints (adaptleg's loop shares them too) */
        for (int i = 0; i < 2; i++) {
            qd[i] = amp[i] * s;
            double r = wn * wn * qd[i] + 2 * wn * amp[i] * c - amp[i] * s;
            err[i] = x[i] - pos[i];
            qrv[i] = vel[i] - lam * err[i];
            ev[i] = x[2 + i] - qrv[i];
            dqrv[i] = -wn * wn * pos[i] - 2 * wn * vel[i] + r - lam * (x[2 + i] - vel[i]);
            np_[i] = p00 * pos[i] + p01 * vel[i] + g0 * r;
            nv[i] = p10 * pos[i] + p11 * vel[i] + g1 * r;
        }
        double s2 = sin(x[1]), c2 = cos(x[1]), s1 = sin(x[0]), c1 = cos(x[0]);
        double s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2, half = dqrv[0] + 0.5 * dqrv[1];
        double mix = qrv[0] * x[3] + qrv[1] * (x[2] + x[3]);
        double row0[10] = {dqrv[0], s2 * half, c2 * half, dqrv[1], c2 * mix, -s2 * mix, c1, -s1, -s12, c12};
        double row1[10] = {0, 0.5 * dqrv[0] * s2, 0.5 * dqrv[0] * c2, dqrv[0] + dqrv[1],
                           -x[2] * qrv[0] * c2, x[2] * qrv[0] * s2, 0, 0, -s12, c12};
        for (int j = 0; j < 10; j++) { w[0][j] = row0[j]; w[1][j] = row1[j]; }
        for (int i = 0; i < 2; i++) {
            tau[i] = -ks[i] * err[i] - kd[i] * ev[i];
            for (int j = 0; j < 10; j++) tau[i] += w[i][j] * th[j];
        }
        u[0] = tau[0] / moment_arm_cs(c1, s1, AK);
        u[1] = tau[1] / moment_arm_cs(c2, s2, KN);
        double tt = 0, ty = 0;
        for (int j = 0; j < 10; j++) {
            rate[j] = -gam[j] * (w[0][j] * ev[0] + w[1][j] * ev[1]);
            tt += th[j] * th[j]; ty += th[j] * rate[j];
        }
        double f = (tt - tmax * tmax) / (eps * tmax * tmax);
        double scale = (f >= 0 && ty > 0) ? ty / tt * f : 0.0;
        double nn = 0;
        for (int j = 0; j < 10; j++) { th[j] += dt * (rate[j] - th[j] * scale); nn += th[j] * th[j]; }
        double lim = tmax * tmax * (1 + eps);
        if (nn > lim) for (int j = 0; j < 10; j++) th[j] *= sqrt(lim / nn);
        if (k % 10 == 0) {
            double *l = log + 28 * row++;
            l[0] = t;
            for (int i = 0; i < 2; i++) {
                l[1 + i] = x[i]; l[3 + i] = x[2 + i]; l[5 + i] = pos[i]; l[7 + i] = vel[i];
                l[9 + i] = qd[i]; l[11 + i] = u[i]; l[13 + i] = tau[i];
            }
            l[15] = 0; l[16] = 0;
            for (int j = 0; j < 10; j++) l[17 + j] = th[j];
        }
        for (int i = 0; i < 2; i++) { pos[i] = np_[i]; vel[i] = nv[i]; }
        if (k < n) {
            double a[4], b[4], c[4], d[4], y[4];
            accel(x, u, a);
            for (int i = 0; i < 4; i++) y[i] = x[i] + 0.5 * dt * a[i];
            accel(y, u, b);
            for (int i = 0; i < 4; i++) y[i] = x[i] + 0.5 * dt * b[i];
            accel(y, u, c);
            for (int i = 0; i < 4; i++) y[i] = x[i] + dt * c[i];
            accel(y, u, d);
            for (int i = 0; i < 4; i++) x[i] += dt / 6 * (a[i] + 2 * b[i] + 2 * c[i] + d[i]);
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double seconds = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    printf("%.9f %.12f %.12f %ld\n", seconds, x[0], th[7], row);
    free(log);
    return 0;
}
