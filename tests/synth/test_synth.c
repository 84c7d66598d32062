/* Unit tests of lib/synth/synth.c against closed forms. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "synth_private.h"
#include "unit.h"

static double complex
resp(const double c[4], double fs, double f)
{
	double complex z1 = cexp(-2 * I * M_PI * f / fs);

	return (c[0] + c[1] * z1 * z1) / (1 + c[2] * z1 + c[3] * z1 * z1);
}

/* Frequency between lo and hi where |H|^2 crosses 1/2 (bisection). */
static double
half_power(const double c[4], double fs, double lo, double hi)
{
	int i, up = cabs(resp(c, fs, lo)) < cabs(resp(c, fs, hi));

	for (i = 0; i < 200; i++) {
		double mid = (lo + hi) / 2;
		double g = cabs(resp(c, fs, mid));

		if ((g * g < 0.5) == up)
			lo = mid;
		else
			hi = mid;
	}
	return (lo + hi) / 2;
}

static rail_synth *
make(uint64_t seed)
{
	rail_synth *s = rail_synth_new(10000, 2, seed);

	rail_synth_add_tone(s, 440, 1, 0.3);
	rail_synth_add_resonance(s, 600, 15, 0.5);
	rail_synth_add_noise(s, 0.2, RAIL_NOISE_WHITE);
	rail_synth_add_noise(s, 0.2, RAIL_NOISE_PINK);
	rail_synth_add_hum(s, 0.1, 50, 5);
	rail_synth_add_dc(s, 0.05);
	rail_synth_set_passage(s, 0.5, 4.5, 1);
	return s;
}

int
main(void)
{
	double c[4], fs = 10000, f0 = 700, q = 12, lo, hi, sum, h[3], x;
	double *a, *b, S[3] = { 2e-3, 2e-3, 2e-3 }, F[3] = { 0, 2500, 5000 };
	size_t n = 100000, i, k, got;
	rail_synth *s1, *s2;
	rail_rng r1, r2;
	int same;

	/* The resonator: unit gain at f0, half power B = f0/q apart, noise
	 * gain (1 - beta)/2 (summed impulse response). */
	rail_synth_resonator(fs, f0, q, c);
	CHECK_CLOSE(cabs(resp(c, fs, f0)), 1, 1e-12, 0, "resonator gain 1 at f0");
	lo = half_power(c, fs, f0 / 2, f0);
	hi = half_power(c, fs, f0, f0 * 1.5);
	CHECK_CLOSE(hi - lo, f0 / q, 1e-9, 0, "half-power bandwidth f0/Q");
	h[0] = h[1] = 0;
	sum = 0;
	for (i = 0; i < 200000; i++) {
		double in = i == 0, y = c[0] * in + h[0];

		h[0] = -c[2] * y + h[1];
		h[1] = c[1] * in - c[3] * y;
		sum += y * y;
	}
	CHECK_CLOSE(sum, (1 - c[3]) / 2, 1e-9, 0,
	    "noise gain sum h^2 = (1 - beta)/2");

	/* Same seed, different block sizes: identical samples. */
	a = calloc(2 * n, sizeof *a);
	b = calloc(2 * n, sizeof *b);
	s1 = make(7);
	s2 = make(7);
	CHECK(rail_synth_generate(s1, a, n) == 0, "generate in one block");
	for (got = 0, k = 1; got < n; got += k, k = k * 3 + 1) {
		if (got + k > n)
			k = n - got;
		rail_synth_generate(s2, b + 2 * got, k);
	}
	CHECK(memcmp(a, b, 2 * n * sizeof *a) == 0,
	    "output independent of the block sizes");
	rail_synth_free(s2);
	s2 = make(8);
	rail_synth_generate(s2, b, n);
	for (same = 1, i = 0; i < 2 * n; i++)
		if (a[i] != b[i])
			same = 0;
	CHECK(!same, "another seed gives another signal");
	/* Channels carry independent noise but the same tone. */
	for (same = 1, i = 0; i < n; i++)
		if (a[2 * i] != a[2 * i + 1])
			same = 0;
	CHECK(!same, "channels have independent noise");
	rail_synth_free(s1);
	rail_synth_free(s2);

	/* Envelope: 0 outside, 1 inside, raised-cosine halfway values. */
	s1 = make(1);
	CHECK(rail_synth_envelope(s1, 0.4) == 0, "envelope 0 before T0");
	CHECK_CLOSE(rail_synth_envelope(s1, 1.0), 0.5, 1e-12, 0,
	    "envelope 1/2 halfway up the ramp");
	CHECK(rail_synth_envelope(s1, 2.5) == 1, "envelope 1 in the passage");
	CHECK_CLOSE(rail_synth_envelope(s1, 4.0), 0.5, 1e-12, 0,
	    "envelope 1/2 halfway down");
	CHECK(rail_synth_envelope(s1, 4.6) == 0, "envelope 0 after T1");
	rail_synth_free(s1);

	/* Flat PSD table: mean square = PSD times bandwidth (fs/2). */
	s1 = rail_synth_new(fs, 1, 3);
	CHECK(rail_synth_add_psd(s1, F, S, 3) == 0, "flat PSD table");
	rail_synth_generate(s1, a, n);
	for (sum = 0, i = 0; i < n; i++)
		sum += a[i] * a[i];
	CHECK_CLOSE(sum / (double)n, 2e-3 * 5000, 0.02, 0,
	    "PSD-shaped noise: mean square = S fs/2");
	rail_synth_free(s1);

	/* Tone: exact samples. */
	s1 = rail_synth_new(fs, 1, 3);
	rail_synth_add_tone(s1, 1250, 2, 0.5);
	rail_synth_generate(s1, a, 16);
	x = 2 * sin(2 * M_PI * 1250 * 3 / fs + 0.5);
	CHECK_CLOSE(a[3], x, 1e-12, 1e-12, "tone sample 3");
	rail_synth_free(s1);

	/* Refusals. */
	s1 = rail_synth_new(fs, 1, 3);
	CHECK(rail_synth_add_tone(s1, 6000, 1, 0) < 0, "tone above Nyquist refused");
	CHECK(rail_synth_add_resonance(s1, 100, 0.1, 1) < 0, "Q below 0.5 refused");
	F[1] = 0;
	CHECK(rail_synth_add_psd(s1, F, S, 3) < 0, "non-increasing PSD table refused");
	CHECK(rail_synth_set_passage(s1, 3, 2, 1) < 0, "passage T1 < T0 refused");
	CHECK(rail_synth_new(0, 1, 1) == NULL, "rate 0 refused");
	rail_synth_free(s1);

	/* RNG: deterministic, uniform mean 1/2, normal variance 1. */
	rail_rng_seed(&r1, 42);
	rail_rng_seed(&r2, 42);
	for (same = 1, i = 0; i < 1000; i++)
		if (rail_rng_uniform(&r1) != rail_rng_uniform(&r2))
			same = 0;
	CHECK(same, "rng deterministic");
	for (sum = 0, x = 0, i = 0; i < n; i++) {
		double g = rail_rng_normal(&r1);

		sum += g;
		x += g * g;
	}
	CHECK(fabs(sum / (double)n) < 5 / sqrt((double)n), "normal mean 0");
	CHECK_CLOSE(x / (double)n, 1, 5 * sqrt(2.0 / (double)n), 0,
	    "normal variance 1");
	free(a);
	free(b);
	return unit_done();
}
