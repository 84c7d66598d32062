/*
 * Quantiles as numpy.percentile computes them by default (linear
 * interpolation between order statistics, Hyndman and Fan's definition 7),
 * for the campaign pictures of railreport and railplot.  Not installed.
 */
#ifndef RAIL_QUANTILE_H
#define RAIL_QUANTILE_H

#include <stddef.h>

/* qsort order of doubles, ascending (no nan expected). */
int rail_dbl_cmp(const void *a, const void *b);

/* The q-quantile (0 <= q <= 1) of sorted v[0..n); nan when n is 0. */
double rail_quantile(const double *v, size_t n, double q);

#endif
