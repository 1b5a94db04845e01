/* unit_noise.c - noise estimated from measured values alone. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "noise.h"
#include "tap.h"

#define NF 40

#define RNG_SEED 2012
#include "rng.h"

/* A resonance of 5 Hz with damping ratio zeta, as a transmissibility. */
static double
resonance(double f, double zeta)
{
	double r = f / 5.0, re = 1.0 - r * r, im = 2.0 * zeta * r;

	return sqrt((1.0 + im * im) / (re * re + im * im));
}

int
main(void)
{
	double f[NF], y[NF], sum = 0.0, lo = HUGE_VAL, hi = 0.0, c;
	double sigma[CH_COUNT * NF], cc[CH_COUNT];
	table *t;
	int k, s, ch;

	for (k = 0; k < NF; k++)
		f[k] = 0.5 + 0.5 * k;
	/* 3 % relative noise on a resonant curve, 40 draws */
	for (s = 0; s < 40; s++) {
		for (k = 0; k < NF; k++)
			y[k] = resonance(f[k], 0.2) * (1.0 + 0.03 * gauss());
		c = noise_relative(f, y, NF);
		sum += c;
		lo = fmin(lo, c);
		hi = fmax(hi, c);
	}
	tap_ok(fabs(sum / 40 / 0.03 - 1.0) < 0.15, "3 %% noise on a resonance: "
	    "mean estimate %.4f", sum / 40);
	tap_ok(lo > 0.015 && hi < 0.05, "... every estimate within "
	    "[1.5 %%, 5 %%]: %.4f to %.4f", lo, hi);
	/* the curve alone: little noise is seen where there is none */
	for (k = 0; k < NF; k++)
		y[k] = resonance(f[k], 0.2);
	c = noise_relative(f, y, NF);
	tap_ok(c < 0.006, "a noise-free resonance reads below 0.6 %% (%.5f)",
	    c);
	/* a missing value is skipped; too few values give no estimate */
	for (k = 0; k < NF; k++)
		y[k] = k % 2 ? NAN : 2.0 * (1.0 + 0.03 * gauss());
	c = noise_relative(f, y, NF);
	tap_ok(isfinite(c) && c > 0.0, "missing values skipped (%.4f)", c);
	tap_ok(isnan(noise_relative(f, y, 5)), "too few values: no estimate");

	/* noise_sigma: sd columns are used as they are, others estimated */
	t = table_alloc(NF);
	for (k = 0; k < NF; k++)
		t->freq[k] = f[k];
	table_add_column(t, CH_STHT_Z, 1);
	table_add_column(t, CH_APMS_Z, 0);
	for (k = 0; k < NF; k++) {
		t->val[CH_STHT_Z][k] = resonance(f[k], 0.3);
		t->sd[CH_STHT_Z][k] = 0.01 * (k + 1);
		t->val[CH_APMS_Z][k] = 50.0 * resonance(f[k], 0.4) *
		    (1.0 + 0.05 * gauss());
	}
	tap_ok(noise_sigma(t, sigma, cc) == 0, "noise_sigma: every channel "
	    "has a noise");
	tap_close(sigma[CH_STHT_Z * NF + 7], 0.08, 1e-15,
	    "... the sd column as it is");
	tap_ok(isnan(cc[CH_STHT_Z]), "... and no estimate for it");
	ch = CH_APMS_Z;
	tap_ok(cc[ch] > 0.03 && cc[ch] < 0.08 && fabs(sigma[ch * NF + 3] /
	    (cc[ch] * t->val[ch][3]) - 1.0) < 1e-12, "... else relative to "
	    "the value: c %.4f", cc[ch]);
	tap_ok(isnan(sigma[CH_STHT_X * NF]), "... NAN where nothing was "
	    "measured");
	/* N-W1: a measured value whose sd is missing is not weighed 0 */
	t->sd[CH_STHT_Z][4] = NAN;
	tap_ok(noise_sigma(t, sigma, cc) == 0 &&
	    isfinite(sigma[CH_STHT_Z * NF + 4]) &&
	    sigma[CH_STHT_Z * NF + 4] > 0.0 &&
	    sigma[CH_STHT_Z * NF + 7] == t->sd[CH_STHT_Z][7] &&
	    isnan(cc[CH_STHT_Z]), "N-W1: a value with a missing sd in an sd "
	    "column gets the estimated noise (%g), the others their sd",
	    sigma[CH_STHT_Z * NF + 4]);
	table_free(t);
	return tap_done();
}
