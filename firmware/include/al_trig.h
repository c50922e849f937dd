/* sin and cos of our own, so that every build of the firmware computes the same bits.
 *
 * The C libraries' sinf/cosf differ in their last bit (glibc on a host, newlib on the board), and
 * the knee law feeds them into its adaptation, so a host run and a board run drifted apart from
 * the eighth step on. These are the same IEEE float operations everywhere (with
 * -ffp-contract=off): Cody-Waite reduction by pi/2 in three parts, then minimax polynomials on
 * [-pi/4, pi/4] (Cephes' single-precision coefficients), within about 2 ulp for |x| < 1e4 rad. */
#ifndef AL_TRIG_H
#define AL_TRIG_H

void al_sincosf(float x, float *sine, float *cosine);

#endif
