/*
 * A campaign's median PSD and its 10-90 % band (plot_median.c).  Not
 * installed.
 */
#ifndef RAIL_PLOT_MEDIAN_H
#define RAIL_PLOT_MEDIAN_H

#include "plot_private.h"

#define HANDFUL 5	/* more records than this overlaid: the median */

struct mband {
	const double *f;
	size_t n;
	double *med, *q10, *q90;
};

/* The median and the 10 and 90 % quantiles (dB) of r[0..n)'s PSDs on the
 * first record's frequencies; 0, or -1 out of memory. */
int rail_plot_mband_make(const struct rec *const *r, size_t n, struct mband *m);
void rail_plot_mband_free(struct mband *m);

#endif
