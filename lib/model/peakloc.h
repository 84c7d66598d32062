/*
 * Where the model's rail PSD peaks near an interference frequency, and
 * where railpeaks would see that peak in a Welch PSD (peakloc.c): what
 * railfit pairs and fits.  Not installed; fit.c is its user.
 */
#ifndef RAIL_PEAKLOC_H
#define RAIL_PEAKLOC_H

#include <stddef.h>

#include "model.h"

#define RAIL_PEAKLOC_NLOC 7	/* points of the local curve at a maximum */

/* The maximum of ln S (rail_model_rail_accel_psd at speed V) within
 * [lo, hi] nearest the seed, by Brent's method in a bracket walked uphill:
 * 1 and *fm (to 1e-6 of it), 0 when there is none inside, -1 on error. */
int rail_peakloc_max(const rail_params *p, double V, double seed, double lo,
    double hi, double *fm);
/*
 * *m polished by Newton steps on d ln S / df, and dm[j] = dm / d ln(names[j])
 * for the active ones (0 for the others), by the implicit function theorem;
 * with delta > 0, loc[j] = ln S - ln S(m) at m + (j - NLOC / 2) delta.  1,
 * 0 when the curvature at *m is not a maximum's, -1 on error.
 */
int rail_peakloc_polish(const rail_params *p, double V,
    const char *const *names, const int *active, size_t np, double delta,
    double *m, double *dm, double *loc);
/*
 * What railpeaks' parabola on the dB values of bins k df finds near the
 * maximum m of a Welch PSD whose kernel has standard deviation kernel_sd
 * (Hz), the PSD's local curve being u (as loc above, step delta); m when
 * the curve does not reach the bins it needs.
 */
double rail_peakloc_measured(const double *u, double delta, double df,
    double kernel_sd, double m);
/* The standard deviation (Hz) of the spectral window |W(f)|^2 of n-long
 * segments of the named window at fs; 0, or -1 with a message. */
int rail_peakloc_kernel_sd(const char *window, size_t n, double fs,
    double *sd);

#endif
