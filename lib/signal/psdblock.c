/*
 * The psd block of one channel (psdblock.h; rail-stream(5), the psd
 * table; railwelch(1) lists the metadata).
 */
#include "psdblock.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "colcheck.h"
#include "quantity.h"
#include "rail.h"


void
rail_psd_opts_init(rail_psd_opts *o)
{
	memset(o, 0, sizeof *o);
	o->channel = 1;
	o->unit = "1";
	o->scale = 1;
	o->confidence = 0.95;
}

/* The recording and its calibration. */
static int
put_source(rail_block *b, const rail_psd_opts *o, const char *window)
{
	char *real = strcmp(o->source, "-") != 0 ? realpath(o->source, NULL) :
	    NULL;
	int rc;

	/* The canonical path travels too, so that a later tool run from another
	 * folder stores into the record of this source (rail-store(5)). */
	rc = rail_block_set(b, "source", o->source) < 0 ||
	    (real != NULL && rail_block_set(b, "source_path", real) < 0);
	free(real);
	if (rc ||
	    rail_block_setf(b, "channel", "%d", o->channel) < 0 ||
	    rail_block_set_double(b, "fs_hz", o->fs_hz) < 0 ||
	    rail_block_setf(b, "n_samples", "%lld", o->n_samples) < 0 ||
	    rail_block_set_double(b, "start_s", o->start_s) < 0 ||
	    rail_block_set_double(b, "end_s", o->end_s) < 0 ||
	    rail_block_set(b, "unit", o->unit) < 0 ||
	    rail_block_set_double(b, "scale", o->scale) < 0 ||
	    rail_block_set(b, "window", window) < 0)
		return -1;
	return 0;
}

/* The Welch parameters and the statistics of the estimate. */
static int
put_welch(rail_block *b, const rail_psd_opts *o, const rail_welch_opts *wo,
    const rail_welch *w)
{
	if (rail_block_setf(b, "nperseg", "%zu", wo->nperseg) < 0 ||
	    rail_block_setf(b, "noverlap", "%zu", wo->noverlap) < 0 ||
	    rail_block_setf(b, "nfft", "%zu", wo->nfft) < 0 ||
	    rail_block_set(b, "detrend",
	    rail_detrend_names(NULL)[wo->detrend]) < 0 ||
	    rail_block_set(b, "scaling",
	    rail_scaling_names(NULL)[wo->scaling]) < 0 ||
	    rail_block_set(b, "average",
	    rail_average_names(NULL)[wo->average]) < 0 ||
	    rail_block_setf(b, "n_segments", "%zu",
	    rail_welch_nsegments(w)) < 0 ||
	    rail_block_set_double(b, "enbw_hz",
	    rail_welch_enbw(w, o->fs_hz)) < 0 ||
	    rail_block_set_double(b, "dof", rail_welch_dof(w)) < 0 ||
	    rail_block_set_double(b, "confidence", o->confidence) < 0)
		return -1;
	return 0;
}

/* What is known of the source beyond its samples, each when given. */
static int
put_optional(rail_block *b, const rail_psd_opts *o)
{
	const char *key[] = { "source_sha256", "passage", "channel_name",
		"channel_unit", "time_origin", "store" };
	const char *val[] = { o->source_sha256, o->passage, o->channel_name,
		o->channel_unit, o->time_origin, o->store };
	size_t i;

	for (i = 0; i < sizeof key / sizeof *key; i++)
		if (val[i] != NULL && rail_block_set(b, key[i], val[i]) < 0)
			return -1;
	return 0;
}

/* The columns; the psd's unit is the square of the samples', per Hz for a
 * density ("Hz-1" alone for samples without a unit). */
static int
put_columns(rail_block *b, const rail_psd_opts *o, const rail_welch_opts *wo,
    const double *freq, const double *psd, const double *lo,
    const double *hi, size_t nb)
{
	char u2[128], pu[160];
	int one;

	if (rail_unit_square(o->unit, u2, sizeof u2) < 0)
		return -1;
	one = strcmp(u2, "1") == 0;
	if (wo->scaling == RAIL_SCALING_DENSITY)
		snprintf(pu, sizeof pu, "%s%sHz-1", one ? "" : u2,
		    one ? "" : " ");
	else
		snprintf(pu, sizeof pu, "%s", u2);
	if (rail_block_add_column(b, "freq_hz", "Hz") < 0 ||
	    rail_block_add_column(b, "psd", pu) < 0 ||
	    rail_block_add_column(b, "psd_lo", pu) < 0 ||
	    rail_block_add_column(b, "psd_hi", pu) < 0 ||
	    rail_block_set_column(b, 0, freq, nb) < 0 ||
	    rail_block_set_column(b, 1, psd, nb) < 0 ||
	    rail_block_set_column(b, 2, lo, nb) < 0 ||
	    rail_block_set_column(b, 3, hi, nb) < 0)
		return -1;
	return 0;
}

rail_block *
rail_psd_block(const char *record, const rail_psd_opts *o,
    const rail_welch_opts *wo, const rail_welch *w, const double *freq,
    const double *psd, const double *lo, const double *hi, size_t nb)
{
	rail_block *b;

	if (o->source == NULL || wo->window_name == NULL) {
		rail_fail("psd block: no %s", o->source == NULL ? "source" :
		    "window name");
		return NULL;
	}
	if ((unsigned)wo->detrend > RAIL_DETREND_LINEAR ||
	    (unsigned)wo->scaling > RAIL_SCALING_SPECTRUM ||
	    (unsigned)wo->average > RAIL_AVERAGE_MEDIAN) {
		rail_fail("psd block: unknown detrend, scaling or average");
		return NULL;
	}
	if ((b = rail_block_new("psd", record)) == NULL)
		return NULL;
	if (put_source(b, o, wo->window_name) < 0 ||
	    put_welch(b, o, wo, w) < 0 || put_optional(b, o) < 0 ||
	    put_columns(b, o, wo, freq, psd, lo, hi, nb) < 0) {
		rail_block_free(b);
		return NULL;
	}
	return b;
}

/* A bound is nan, or finite on its side of the psd (lo at least 0). */
static int
bound_ok(double v, double p, int upper)
{
	if (isnan(v))
		return 1;
	if (!isfinite(v))
		return 0;
	return upper ? v >= p : v >= 0 && v <= p;
}

int
rail_psd_check(const rail_block *b)
{
	const double *f = rail_block_column_or_null(b, "freq_hz"),
	    *p = rail_block_column_or_null(b, "psd"),
	    *lo = rail_block_column_or_null(b, "psd_lo"),
	    *hi = rail_block_column_or_null(b, "psd_hi");
	size_t i, n = rail_block_nrows(b);

	if (f == NULL || p == NULL)
		return rail_fail("table %s: no %s column", rail_block_table(b),
		    f == NULL ? "freq_hz" : "psd");
	/* A zero PSD is legal (-inf dB); nan is refused rather than
	 * treated as a gap. */
	for (i = 0; i < n; i++) {
		if (!isfinite(f[i]) || f[i] < 0)
			return rail_fail("freq_hz is %g at row %zu", f[i], i + 1);
		if (i > 0 && !(f[i] > f[i - 1]))
			return rail_fail("freq_hz does not increase at row %zu "
			    "(%.17g Hz after %.17g Hz)", i + 1, f[i], f[i - 1]);
		if (!(p[i] >= 0) || isinf(p[i]))
			return rail_fail("psd at %.17g Hz is %g (row %zu)", f[i],
			    p[i], i + 1);
		if (lo != NULL && !bound_ok(lo[i], p[i], 0))
			return rail_fail("psd_lo is %g at row %zu: not a lower "
			    "bound from 0 to the psd (%g)", lo[i], i + 1, p[i]);
		if (hi != NULL && !bound_ok(hi[i], p[i], 1))
			return rail_fail("psd_hi is %g at row %zu: not a finite "
			    "upper bound at or above the psd (%g)", hi[i], i + 1,
			    p[i]);
	}
	return 0;
}
