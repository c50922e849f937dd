#include "al_trig.h"

#include <math.h>

/* pi/2 = PIO2_1 + PIO2_2 + PIO2_3, the first two with few enough bits that j * PIO2_k is exact. */
#define AL_PIO2_1 1.5703125f
#define AL_PIO2_2 4.837512969970703125e-4f
#define AL_PIO2_3 7.54978995489188216e-8f
#define AL_2_OVER_PI 0.636619772367581343f

static float sin_poly(float y, float z) {
    return y + y * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
}

static float cos_poly(float z) {
    return 1.0f - 0.5f * z
           + z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
}

/* Beyond this |2x/pi| the quadrant does not fit an int (converting it would be undefined), and
 * a float's spacing there exceeds a period anyway: no sine, NaN (a fault where it is used). */
#define AL_MAX_QUADRANTS 1.0e9f

void al_sincosf(float x, float *sine, float *cosine) {
    const float scaled = x * AL_2_OVER_PI;
    if (!(fabsf(scaled) < AL_MAX_QUADRANTS)) { /* NaN too */
        *sine = *cosine = NAN;
        return;
    }
    const int j = (int)(scaled + (scaled >= 0.0f ? 0.5f : -0.5f)); /* the nearest quadrant */
    const float fj = (float)j;
    const float y = ((x - fj * AL_PIO2_1) - fj * AL_PIO2_2) - fj * AL_PIO2_3;
    const float z = y * y;
    const float s = sin_poly(y, z), c = cos_poly(z);
    switch (j & 3) {
    case 0:
        *sine = s;
        *cosine = c;
        break;
    case 1:
        *sine = c;
        *cosine = -s;
        break;
    case 2:
        *sine = -s;
        *cosine = -c;
        break;
    default:
        *sine = -c;
        *cosine = s;
        break;
    }
}
