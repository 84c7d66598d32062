/*
 * Where the model's rail PSD peaks near a frequency, and where railpeaks
 * would see that peak in a Welch PSD: the predictions railfit pairs and
 * fits (fit.c), for the model of model.h.
 */
#include "peakloc.h"
#include "window.h"

#include <math.h>
#include <stdlib.h>

/*
 * A measured interference peak is a maximum of the rail's response, the
 * wheel forces times the receptance, and the slope of the receptance puts
 * that maximum 0.2 to 0.5 % below the root of the phase condition: at
 * s = 100 MN/m2, where the predictions move by about 1.5 % for a factor e
 * in s, enough to bias s by tens of percent.  So what is paired and fitted
 * is the maximum of the model's rail PSD near each root: ln S(f), S the
 * rail acceleration PSD at the half vehicle's first contact point under
 * uncorrelated irregularity (rail_model_rail_accel_psd, what railsynth
 * --model synthesises).
 */
static int
ln_psd(const rail_params *p, double V, double f, double *u)
{
	double S;

	if (rail_model_rail_accel_psd(p, V, &f, 1, &S) < 0)
		return -1;
	if (!(S > 0) || !isfinite(S))
		return rail_fail("%g Hz: the model's rail PSD is %g", f, S);
	*u = log(S);
	return 0;
}

#define GOLD 1.6180339887498949		/* (1 + sqrt 5) / 2 */
#define CGOLD 0.3819660112501051	/* (3 - sqrt 5) / 2 */
#define PEAK_H 5e-5			/* relative step of the differences */

/*
 * The maximum of ln S within [lo, hi] nearest the seed: a bracket a < b < c
 * with u(b) >= u(a), u(c), walked uphill from the seed by steps growing by
 * the golden ratio, then Brent's parabolic interpolation with golden-
 * section steps as a safeguard (R. P. Brent, Algorithms for Minimization
 * without Derivatives, Prentice-Hall 1973, ch. 5), to 1e-6 of the
 * frequency.  1 and *fm, 0 when the walk reaches lo or hi (the PSD has no
 * maximum there), -1 on error.
 */
int
rail_peakloc_max(const rail_params *p, double V, double seed, double lo,
    double hi, double *fm)
{
	double a, b, c, ua = 0, ub = 0, uc = 0, x, w, v, fx, fw, fv, d = 0, e = 0;
	int it;

	if (!(seed > lo && seed < hi))
		return 0;
	b = seed;
	a = fmax(lo, b - 1e-3 * b);
	c = fmin(hi, b + 1e-3 * b);
	if (ln_psd(p, V, a, &ua) < 0 || ln_psd(p, V, b, &ub) < 0 ||
	    ln_psd(p, V, c, &uc) < 0)
		return -1;
	while (!(ub >= ua && ub >= uc)) {
		if (ua >= uc) {
			if (a <= lo)
				return 0;
			c = b;
			uc = ub;
			b = a;
			ub = ua;
			a = fmax(lo, b - GOLD * (c - b));
			if (ln_psd(p, V, a, &ua) < 0)
				return -1;
		} else {
			if (c >= hi)
				return 0;
			a = b;
			ua = ub;
			b = c;
			ub = uc;
			c = fmin(hi, b + GOLD * (b - a));
			if (ln_psd(p, V, c, &uc) < 0)
				return -1;
		}
	}
	/* Brent's localmin of -u on [a, c] from x = b: x the best point so
	 * far, w the second best, v the previous w. */
	x = w = v = b;
	fx = fw = fv = -ub;
	for (it = 0; it < 100; it++) {
		double m = 0.5 * (a + c), tol = 1e-6 * x, t2 = 2 * tol;
		double q, r, pp, u, fu = 0;

		if (fabs(x - m) <= t2 - 0.5 * (c - a))
			break;
		if (fabs(e) > tol) {
			/* The parabola through (x, w, v). */
			r = (x - w) * (fx - fv);
			q = (x - v) * (fx - fw);
			pp = (x - v) * q - (x - w) * r;
			q = 2 * (q - r);
			if (q > 0)
				pp = -pp;
			else
				q = -q;
			r = e;
			e = d;
			if (fabs(pp) < fabs(0.5 * q * r) && pp > q * (a - x) &&
			    pp < q * (c - x)) {
				d = pp / q;
				u = x + d;
				if (u - a < t2 || c - u < t2)
					d = x < m ? tol : -tol;
			} else {
				e = (x < m ? c : a) - x;
				d = CGOLD * e;
			}
		} else {
			e = (x < m ? c : a) - x;
			d = CGOLD * e;
		}
		u = x + (fabs(d) >= tol ? d : d > 0 ? tol : -tol);
		if (ln_psd(p, V, u, &fu) < 0)
			return -1;
		fu = -fu;
		if (fu <= fx) {
			if (u < x)
				c = x;
			else
				a = x;
			v = w;
			fv = fw;
			w = x;
			fw = fx;
			x = u;
			fx = fu;
		} else {
			if (u < x)
				a = u;
			else
				c = u;
			if (fu <= fw || w == x) {
				v = w;
				fv = fw;
				w = u;
				fw = fu;
			} else if (fu <= fv || v == x || v == w) {
				v = u;
				fv = fu;
			}
		}
	}
	*fm = x;
	return 1;
}

/*
 * The maximum m near x (to 1e-6 of it) polished, and dm/dx_j, from the
 * implicit function theorem on g = d ln S / df = 0: dm/dx_j = -(dg/dx_j) /
 * (dg/df), g and dg/df by central differences of step PEAK_H m, dg/dx_j
 * by a forward difference in x_j.  Two Newton steps on g take m from
 * Brent's 1e-6 to the rounding of the differences.  1, 0 when the
 * curvature there is not that of a maximum, or -1 on error.
 */
int
rail_peakloc_polish(const rail_params *p, double V, const char *const *names,
    const int *active, size_t np, double delta, double *m, double *dm,
    double *loc)
{
	rail_params q = *p;
	double f = *m, h = 0, u0 = 0, up = 0, un = 0, g = 0, gf = -1, e = 1e-5;
	size_t j;
	int it;

	for (it = 0; it < 2; it++) {
		h = PEAK_H * f;
		if (ln_psd(p, V, f - h, &un) < 0 || ln_psd(p, V, f, &u0) < 0 ||
		    ln_psd(p, V, f + h, &up) < 0)
			return -1;
		g = (up - un) / (2 * h);
		gf = (up - 2 * u0 + un) / (h * h);
		if (!(gf < 0))
			return 0;
		if (it == 0 && fabs(g / gf) < 1e-3 * f)
			f -= g / gf;
	}
	for (j = 0; j < np; j++) {
		double *v = rail_params_field(&q, names[j]), v0 = *v, gj;

		dm[j] = 0;
		if (!active[j])
			continue;
		*v = v0 * exp(e);
		if (ln_psd(&q, V, f - h, &un) < 0 ||
		    ln_psd(&q, V, f + h, &up) < 0)
			return -1;
		*v = v0;
		gj = (up - un) / (2 * h);
		dm[j] = -(gj - g) / e / gf;
	}
	/* The last Newton step, at the derivatives' point. */
	*m = fabs(g / gf) < 1e-3 * f ? f - g / gf : f;
	/* The curve around it, for the estimate of a measured peak. */
	for (j = 0; delta > 0 && j < RAIL_PEAKLOC_NLOC; j++) {
		double t = ((double)j - RAIL_PEAKLOC_NLOC / 2) * delta;

		if (ln_psd(p, V, *m + t, &loc[j]) < 0)
			return -1;
	}
	for (j = 0; delta > 0 && j < RAIL_PEAKLOC_NLOC; j++)
		if (j != RAIL_PEAKLOC_NLOC / 2)
			loc[j] -= loc[RAIL_PEAKLOC_NLOC / 2];
	if (delta > 0)
		loc[RAIL_PEAKLOC_NLOC / 2] = 0;
	return 1;
}

/*
 * What railpeaks makes of the model's PSD near a maximum m (Hz) at a
 * record's speed: the peak of a Welch estimate is that of its
 * expectation, the PSD smoothed by the segments' spectral window |W|^2,
 * here to second order by the three-point rule (S(f - h) + 4 S(f) +
 * S(f + h)) / 6 with h = sqrt(3) sigma, which has the kernel's variance
 * sigma^2; and railpeaks locates it by the parabola through the dB values
 * of the highest bin k df and its neighbours.  Both pull the estimate
 * below the maximum (by about 0.4 Hz at 680 Hz for the Hann window of
 * 2048 samples at 10 kHz, where s moves 42 Hz per unit of ln s), a bias of
 * 1 to 3 % in s if it were not modelled.  ln S comes from the local curve
 * of the nodes (loc_u), interpolated to the speed; the Jacobian keeps the
 * maximum's (the estimate's bias changes far more slowly than the
 * maximum moves).  m itself when the record does not say how its peaks
 * were measured.
 */
static double
loc_u(const double *u, double delta, double t)
{
	/* The barycentric weights of RAIL_PEAKLOC_NLOC equispaced points: (-1)^j C(6, j). */
	static const double bw[RAIL_PEAKLOC_NLOC] = { 1, -6, 15, -20, 15, -6, 1 };
	double num = 0, den = 0, x = t / delta + RAIL_PEAKLOC_NLOC / 2;
	size_t j;

	for (j = 0; j < RAIL_PEAKLOC_NLOC; j++) {
		double d = x - (double)j;

		if (d == 0)
			return u[j];
		num += bw[j] / d * u[j];
		den += bw[j] / d;
	}
	return num / den;
}

static double
smoothed(const double *u, double delta, double t, double h)
{
	if (h == 0)
		return loc_u(u, delta, t);
	return log((exp(loc_u(u, delta, t - h)) + 4 * exp(loc_u(u, delta, t)) +
	    exp(loc_u(u, delta, t + h))) / 6);
}

double
rail_peakloc_measured(const double *u, double delta, double df,
    double kernel_sd, double m)
{
	double h = sqrt(3.0) * kernel_sd, y[3], d;
	long k;
	size_t j;
	int shift;

	if (!(df > 0) || !(delta > 0) ||
	    2.5 * df + h > (RAIL_PEAKLOC_NLOC / 2) * delta)
		return m;
	k = lround(m / df);
	for (shift = 0;; shift++) {
		for (j = 0; j < 3; j++)
			y[j] = smoothed(u, delta,
			    (double)(k - 1 + (long)j) * df - m, h);
		if (y[1] >= y[0] && y[1] >= y[2])
			break;
		if (shift == 1)
			return m;
		k += y[2] > y[0] ? 1 : -1;
	}
	d = y[0] - 2 * y[1] + y[2];
	if (!(d < 0))
		return m;
	return ((double)k + 0.5 * (y[0] - y[2]) / d) * df;
}

int
rail_peakloc_kernel_sd(const char *window, size_t n, double fs, double *sd)
{
	double d2 = 0, w2 = 0, *w;
	size_t i;

	*sd = 0;
	if ((w = rail_calloc(n, sizeof *w)) == NULL)
		return -1;
	if (rail_window_fill(window, n, w) < 0) {
		free(w);
		return -1;
	}
	/* sigma^2 = int theta^2 |W|^2 / int |W|^2 (theta in rad/sample) is,
	 * by Parseval, the energy of the window's derivative over its own;
	 * the periodic first difference stands for the derivative, as
	 * |1 - e^{-i theta}|^2 = theta^2 (1 + O(theta^2)) and the kernel lies
	 * at theta ~ 2 pi / n.  Hann: sigma = fs / (sqrt 3 n).  A boxcar's
	 * kernel has no finite variance; its 0 leaves the PSD unsmoothed. */
	for (i = 0; i < n; i++) {
		double dw = w[(i + 1) % n] - w[i];

		d2 += dw * dw;
		w2 += w[i] * w[i];
	}
	free(w);
	if (w2 > 0)
		*sd = fs / (2 * M_PI) * sqrt(d2 / w2);
	return 0;
}
