/*
 * Wave interference between two wheels L apart, §5.4 of the reference
 * paper.  The forms used are the full ones the paper defines, not its
 * approximations (Eq. 28, 30, 35): with the single-wheel dynamic stiffness
 * K_d = 1 / (-1/(mw w^2) + H(0) + 1/kc) of Eq. 27,
 *
 *     eta_i = H(-L) K_d                   (Eq. 32)
 *     eta_r = H(L) H(-L) K_d^2            (Eq. 36)
 *
 * and the denominator of Eq. 24-25, D^2 - H(L) H(-L) = D^2 (1 - eta_r)
 * with D = 1/K_d.  Interference frequencies are where Arg(eta_r) = 2 n pi
 * (Eq. 38), the phase unwrapped upwards from 1 Hz.
 */
#include "model.h"

#include <math.h>
#include <stdlib.h>

int
rail_eta(const rail_params *p, double f_hz, double speed, double L,
    double complex *eta_i, double complex *eta_r, double complex *denom)
{
	double complex k[4], res[4], h0, hp, hm, d;

	if (!(f_hz > 0))
		return rail_fail("%g Hz: the frequency must be positive", f_hz);
	if (!(L > 0) || !isfinite(L))
		return rail_fail("spacing %g m: must be positive", L);
	if (rail_residues(p, f_hz, speed, k, res) < 0)
		return -1;
	h0 = rail_receptance_at(k, res, 0);
	hp = rail_receptance_at(k, res, L);
	hm = rail_receptance_at(k, res, -L);
	d = rail_free_wheel_frf(p, f_hz) + h0 + 1 / p->kc;
	if (eta_i)
		*eta_i = hm / d;
	if (eta_r)
		*eta_r = hp * hm / (d * d);
	if (denom)
		*denom = d * d - hp * hm;
	return 0;
}

static int
eta_r_at(const rail_params *p, double f, double speed, double L,
    double complex *er)
{
	return rail_eta(p, f, speed, L, NULL, er, NULL);
}

/* Wrap an angle into (-pi, pi]. */
static double
wrap(double a)
{
	a = fmod(a, 2 * M_PI);
	if (a > M_PI)
		a -= 2 * M_PI;
	else if (a <= -M_PI)
		a += 2 * M_PI;
	return a;
}

/*
 * A root of Arg(eta_r) - 2 n pi in [fa, fb], where the unwrapped phase
 * minus 2 n pi goes from ga to gb (opposite signs, both within pi/4 of 0, so
 * that the principal Arg is continuous there): the Illinois variant of
 * regula falsi, which keeps the bracket and converges superlinearly.
 */
static int
refine(const rail_params *p, double speed, double L, double fa, double ga,
    double fb, double gb, double *root)
{
	double complex er;
	int side = 0, it;

	for (it = 0; it < 200; it++) {
		double fc = (fa * gb - fb * ga) / (gb - ga), gc;

		if (!(fc > fa && fc < fb))
			fc = 0.5 * (fa + fb);
		if (eta_r_at(p, fc, speed, L, &er) < 0)
			return -1;
		gc = carg(er);
		if (gc == 0 || fb - fa < 1e-9 * fb) {
			*root = fc;
			return 0;
		}
		if ((gc > 0) == (ga > 0)) {
			fa = fc;
			ga = gc;
			if (side == -1)
				gb *= 0.5;
			side = -1;
		} else {
			fb = fc;
			gb = gc;
			if (side == 1)
				ga *= 0.5;
			side = 1;
		}
		if (fabs(gc) < 1e-13) {
			*root = fc;
			return 0;
		}
	}
	*root = 0.5 * (fa + fb);
	return 0;
}

int
rail_eta_r_unwrapped(const rail_params *p, double speed, double L,
    const double *f_hz, size_t n, double *phase)
{
	double complex er;
	double f, h = 0.25, phi, prev;
	size_t i = 0;

	if (n == 0)
		return 0;
	for (i = 0; i < n; i++)
		if (!(f_hz[i] > 0) || (i > 0 && !(f_hz[i] > f_hz[i - 1])))
			return rail_fail("unwrapped phase: the frequencies must be "
			    "positive and ascending");
	f = f_hz[0] < 1 ? f_hz[0] : 1;
	if (eta_r_at(p, f, speed, L, &er) < 0)
		return -1;
	phi = prev = carg(er);
	if (!isfinite(phi))
		return rail_fail("the reflection is not finite at %g Hz", f);
	i = 0;
	while (i < n) {
		double fn = fmin(f + h, f_hz[i]), a, d;

		if (fn <= f) {
			/* f is the grid point itself (the first one, at 1 Hz). */
			phase[i++] = phi;
			continue;
		}
		if (eta_r_at(p, fn, speed, L, &er) < 0)
			return -1;
		a = carg(er);
		if (!isfinite(a))
			return rail_fail("the reflection is not finite at %g Hz",
			    fn);
		d = wrap(a - prev);
		if (fabs(d) > M_PI / 4 && h > 1e-6) {
			h *= 0.25;
			continue;
		}
		phi += d;
		prev = a;
		f = fn;
		if (fn == f_hz[i])
			phase[i++] = phi;
		if (fabs(d) < M_PI / 16 && h < 1)
			h *= 1.5;
	}
	return 0;
}

int
rail_predict(const rail_params *p, double speed, double spacing_m,
    double flo, double fhi, rail_prediction **out, size_t *n)
{
	rail_prediction *v = NULL;
	size_t nv = 0, cap = 0;
	double complex er;
	double f, h = 0.25, phi, prev, f0;

	*out = NULL;
	*n = 0;
	if (!(flo >= 0) || !(fhi > flo) || !isfinite(fhi))
		return rail_fail("band %g:%g Hz: need 0 <= LO < HI", flo, fhi);
	if (fhi > RAIL_PREDICT_MAX_HZ)
		return rail_fail("band %g:%g Hz: predictions go up to %g Hz",
		    flo, fhi, RAIL_PREDICT_MAX_HZ);
	if (fhi <= RAIL_PREDICT_MIN_HZ)
		return rail_fail("band %g:%g Hz: predictions start at %g Hz",
		    flo, fhi, RAIL_PREDICT_MIN_HZ);
	if (!(spacing_m > 0) || !isfinite(spacing_m))
		return rail_fail("spacing %g m: must be positive", spacing_m);
	/* The phase is unwrapped from 1 Hz (or below the band), where the
	 * reflection is a mere static interaction and its phase near 0. */
	f0 = flo > RAIL_PREDICT_MIN_HZ && flo < 1 ? flo : 1;
	if (f0 >= fhi)
		f0 = fmax(fhi / 2, RAIL_PREDICT_MIN_HZ);
	if (eta_r_at(p, f0, speed, spacing_m, &er) < 0)
		return -1;
	if (!isfinite(carg(er)))
		return rail_fail("the reflection is not finite at %g Hz", f0);
	f = f0;
	prev = carg(er);
	phi = prev;
	while (f < fhi) {
		double fn = fmin(f + h, fhi), a, d, lo, hi;
		long m, mlo, mhi;

		if (eta_r_at(p, fn, speed, spacing_m, &er) < 0)
			goto fail;
		a = carg(er);
		if (!isfinite(a)) {
			rail_fail("the reflection is not finite at %g Hz", fn);
			goto fail;
		}
		d = wrap(a - prev);
		/* Keep the phase step small, so that no cycle is skipped. */
		if (fabs(d) > M_PI / 4 && h > 1e-6) {
			h *= 0.25;
			continue;
		}
		lo = fmin(phi, phi + d);
		hi = fmax(phi, phi + d);
		/* Finite, and far inside long: the phase grows by < pi/4 a step. */
		if (!(fabs(lo) < 0x1p40 && fabs(hi) < 0x1p40)) {
			rail_fail("the phase of the reflection is out of range "
			    "at %g Hz", fn);
			goto fail;
		}
		mlo = (long)ceil(lo / (2 * M_PI));
		mhi = (long)floor(hi / (2 * M_PI));
		for (m = mlo; m <= mhi && fn >= flo; m++) {
			double ga = phi - 2 * M_PI * m, gb = phi + d - 2 * M_PI * m;
			double root;

			if (gb == 0)
				root = fn;
			else if (ga == 0)
				continue;	/* counted at the previous step */
			else if (refine(p, speed, spacing_m, f, ga, fn, gb,
			    &root) < 0)
				goto fail;
			if (root < flo || root > fhi)
				continue;
			if (nv == cap) {
				rail_prediction *t;

				cap = cap ? 2 * cap : 16;
				if ((t = rail_realloc(v, cap * sizeof *v)) == NULL)
					goto fail;
				v = t;
			}
			if (eta_r_at(p, root, speed, spacing_m, &er) < 0)
				goto fail;
			v[nv].kind = RAIL_PRED_INTERFERENCE;
			v[nv].order = (int)-m;
			v[nv].freq_hz = root;
			v[nv].spacing_m = spacing_m;
			v[nv].eta_r_mag = cabs(er);
			v[nv].amplification = cabs(er) < 1 ?
			    1 / (1 - cabs(er)) : INFINITY;
			nv++;
		}
		phi += d;
		prev = a;
		f = fn;
		if (fabs(d) < M_PI / 16 && h < 1)
			h *= 1.5;
	}
	*out = v;
	*n = nv;
	return 0;
fail:
	free(v);
	return -1;
}
