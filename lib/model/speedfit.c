/*
 * How a peak's frequency follows the train speed over a campaign: the
 * exponent p of f ~ V^p, fitted by least squares to ln f = c + p ln V over
 * one peak per record, and the verdict railmatch --summary draws from it.
 *
 * A mechanism of the track or the vehicle (a resonance, an unexplained
 * tone) stays at its frequency: p is 0, or rather the small drift that the
 * model's own interference frequencies show over the same speeds (their
 * convection, the kV in (kV + omega) of Eq. 4, is the model's Doppler
 * shift), which the caller passes as [plo, phi].  A pattern on the rail or
 * the wheel (corrugation, a polygonal wheel) stays at its wavelength
 * lambda = V/f: p is 1.  The exponent's 95 % interval is t(0.975, n - 2)
 * times its standard error, which comes from the residual scatter, but
 * never from less than one bin of frequency resolution (df / sqrt(12) as
 * the standard deviation of ln f, the quantisation of the grid), so that
 * three peaks on an exact line do not pretend an exact slope.
 */
#include "match.h"

#include <math.h>

/* Student's t, 97.5 % quantile, 1 to 30 degrees of freedom. */
static const double t975[30] = {
	12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
	2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093,
	2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045,
	2.042,
};

double
rail_t975(size_t dof)
{
	if (dof == 0)
		return INFINITY;
	if (dof <= 30)
		return t975[dof - 1];
	/* Cornish-Fisher's first terms beyond the table. */
	return 1.959964 + 2.37 / (double)dof;
}

void
rail_speed_slope(const double *V, const double *f, const double *df,
    size_t n, rail_speed_fit *fit)
{
	double mx = 0, my = 0, sxx = 0, sxy = 0, ssr = 0, floor2 = 0, s2;
	double vmin = INFINITY, vmax = -INFINITY;
	size_t i;

	fit->n = n;
	fit->slope = fit->halfwidth = NAN;
	for (i = 0; i < n; i++) {
		vmin = fmin(vmin, V[i]);
		vmax = fmax(vmax, V[i]);
	}
	fit->vmin = n ? vmin : NAN;
	fit->vmax = n ? vmax : NAN;
	if (n < RAIL_SPEED_MIN_RECORDS || !(vmin > 0) ||
	    !(vmax >= RAIL_SPEED_MIN_RATIO * vmin))
		return;
	for (i = 0; i < n; i++) {
		mx += log(V[i]);
		my += log(f[i]);
	}
	mx /= (double)n;
	my /= (double)n;
	for (i = 0; i < n; i++) {
		double x = log(V[i]) - mx, y = log(f[i]) - my;
		double q = df != NULL && df[i] > 0 ? df[i] / f[i] : 0;

		sxx += x * x;
		sxy += x * y;
		floor2 = fmax(floor2, q * q / 12);
	}
	fit->slope = sxy / sxx;
	for (i = 0; i < n; i++) {
		double r = log(f[i]) - my - fit->slope * (log(V[i]) - mx);

		ssr += r * r;
	}
	s2 = fmax(ssr / (double)(n - 2), floor2);
	fit->halfwidth = rail_t975(n - 2) * sqrt(s2 / sxx);
}

int
rail_speed_verdict(const rail_speed_fit *fit, double plo, double phi)
{
	double lo, hi;
	int freq, wave;

	if (isnan(fit->slope))
		return RAIL_SPEED_CANNOT_TELL;
	lo = fit->slope - fit->halfwidth;
	hi = fit->slope + fit->halfwidth;
	freq = lo <= phi && plo <= hi;
	wave = lo <= 1 && 1 <= hi;
	if (freq && wave)
		return RAIL_SPEED_CANNOT_TELL;
	if (freq)
		return RAIL_SPEED_FIXED_FREQUENCY;
	if (wave)
		return RAIL_SPEED_FIXED_WAVELENGTH;
	return RAIL_SPEED_NEITHER;
}
