/*
 * The statistics of a recording's channels (chanstat.c), for
 * recording.c.  Not installed.
 */
#ifndef RAIL_CHANSTAT_H
#define RAIL_CHANSTAT_H

#include <stddef.h>
#include <stdint.h>

#include "recording.h"

/*
 * The statistics of one channel: sums for the mean and spread, and the two
 * largest and two smallest distinct raw values with their counts (the
 * clipping rule of recording.h, rail_chanstat_get), and the first NaN/Inf.
 */
struct cstat {
	int64_t n;
	double shift, s1, s2;
	double hi1, hi2, lo1, lo2;
	int64_t nhi1, nhi2, nlo1, nlo2, fhi, flo;
	int64_t bad;
	int badnan;
};

/*
 * The statistics of one channel's block: sums of d = v k - shift and of
 * d^2 over the n raw samples v = in[i * stride], in four running sums each
 * (so that no add waits for the last) combined as (0 + 1) + (2 + 3), and
 * the largest and smallest v (NaN shows in the sums, not there).  The
 * caller adds the block's sums to the channel's, so the block lengths
 * matter to the last bit of the mean.
 */
struct bsums {
	double s1, s2, vmax, vmin;
};

void rail_chanstat_reset(struct cstat *st);
/* Interleaved input: also writes the calibrated out[i] = v k. */
void rail_chanstat_sums_strided(const double *in, size_t stride, size_t n,
    double k, double sh, double *out, struct bsums *bs);
/* Contiguous input, read only. */
void rail_chanstat_sums_contig(const double *restrict in, size_t n, double k,
    double sh, struct bsums *bs);
void rail_chanstat_extremes(struct cstat *st, const double *in,
    size_t stride, size_t n, int64_t pos, double tol);
/* The channel's statistics, calibrated by k (raw value v is v k). */
void rail_chanstat_get(const struct cstat *st, double k, int full_scale,
    rail_channel_stats *out);

#endif
