/*
 * The frequency uncertainty of a peak that railpeaks found in a Welch PSD
 * (rail_fit_peak_sd): how far the noise of the estimate moves the vertex
 * of its parabola, from the peak's own shape and the PSD's degrees of
 * freedom.  A peak 1 dB above its surroundings is nearly flat on top, and
 * the noise of the bins moves its vertex by several bins; one 10 dB high
 * is pinned to a fraction of a bin.
 *
 * The dB value of a bin of a Welch estimate with nu equivalent degrees of
 * freedom is 10 log10 of S chi^2_nu / nu, whose standard deviation is
 * sigma_y = (10 / ln 10) sqrt(psi_1(nu / 2)) dB (psi_1 the trigamma
 * function; sqrt(2 / nu) for many segments).  railpeaks' vertex of the
 * parabola through the bins k - 1, k, k + 1 lies at df (y_-1 - y_1) /
 * (2 (y_-1 - 2 y_0 + y_1)) from bin k; on a peak of curvature -a (dB per
 * Hz^2, y = y_0 - a x^2) the denominator is -2 a df^2 and, to first order,
 * the noise of y_-1 - y_1 (two bins apart: nearly independent) moves the
 * vertex by sqrt(2) sigma_y / (4 a df) Hz, one standard deviation (with
 * the bin's share below, within 0.8 to 1.5 times the scatter of a Monte
 * Carlo of the estimate for peaks of 3 to 12 dB: tests/fit/fit_peak_sd.py).
 *
 * The curvature comes from the prominence and the width railpeaks
 * measured, taking the peak's top for a resonance's, whose power is
 * Lorentzian, 1 / (1 + x^2 / g^2): its width W at d dB below the top gives
 * g^2 = (W / 2)^2 / (10^(d / 10) - 1) and a = (10 / ln 10) / g^2 (a
 * parabola's 4 d / W^2 for small d).  To that standard deviation is added,
 * in squares, a bin's df / sqrt(12), the error of a parabola that is not
 * the peak's shape; and it is at most W / 2: the peak lies within its
 * width.
 */
#include "fit.h"

#include <math.h>
#include <string.h>

/* psi_1(x), the trigamma function, for x > 0: the recurrence up to 6 and
 * the asymptotic series beyond (Abramowitz and Stegun 6.4.12, 6.4.6). */
static double
trigamma(double x)
{
	double s = 0, q;

	while (x < 6) {
		s += 1 / (x * x);
		x += 1;
	}
	q = 1 / (x * x);
	return s + 1 / x + q / 2 + q / x * (1.0 / 6 - q * (1.0 / 30 -
	    q / 42));
}

int
rail_fit_peak_sd(const rail_block *b, double df, double *sd, size_t n)
{
	long jl = rail_block_find_column(b, "level_db");
	long jh = rail_block_find_column(b, "width_height_db");
	long jw = rail_block_find_column(b, "width_hz");
	const char *interp = rail_block_get(b, "interpolation");
	double nu, sy;
	size_t i;

	if (jl < 0 || jh < 0 || jw < 0 || !(df > 0) || interp == NULL ||
	    strcmp(interp, "parabolic-db") != 0)
		return 0;
	if (rail_block_get_double(b, "dof", &nu) < 0) {
		rail_error_clear();
		return 0;
	}
	if (!(nu > 0) || !isfinite(nu))
		return 0;
	sy = 10 / M_LN10 * sqrt(trigamma(nu / 2));
	for (i = 0; i < n; i++) {
		double d = rail_block_column(b, (size_t)jl)[i] -
		    rail_block_column(b, (size_t)jh)[i];
		double w = rail_block_column(b, (size_t)jw)[i];
		double g2, a, s;

		sd[i] = df / sqrt(12.0);
		if (!(d > 0) || !(w > 0) || !isfinite(d) || !isfinite(w))
			continue;
		g2 = (w / 2) * (w / 2) / expm1(d / 10 * M_LN10);
		a = 10 / M_LN10 / g2;
		s = M_SQRT2 * sy / (4 * a * df);
		s = sqrt(s * s + df * df / 12);
		if (s < w / 2)
			sd[i] = s;
		else if (w / 2 > sd[i])
			sd[i] = w / 2;
	}
	return 1;
}
