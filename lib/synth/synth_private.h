/*
 * The synthesiser's parts that its tests check one by one: not installed,
 * not part of librail's interface (synth.h is).
 */
#ifndef RAIL_SYNTH_PRIVATE_H
#define RAIL_SYNTH_PRIVATE_H

#include <stdint.h>

#include "synth.h"

/* The envelope of rail_synth_set_passage at time t (1 without passage). */
double rail_synth_envelope(const rail_synth *s, double t);

/* The resonator's coefficients b0, b2 (b1 = 0), a1, a2 (a0 = 1). */
void rail_synth_resonator(double fs, double f, double q, double c[4]);

/* The generator's raw streams, for tests: uniform [0, 1) and N(0, 1). */
typedef struct {
	uint64_t s[4];
	int have;
	double spare;
} rail_rng;

void rail_rng_seed(rail_rng *r, uint64_t seed);
double rail_rng_uniform(rail_rng *r);
double rail_rng_normal(rail_rng *r);

#endif
