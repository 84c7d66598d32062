/*
 * The track of the reference paper, §3: an infinite Timoshenko beam on a
 * continuous damped foundation under a harmonic load moving at V, seen in
 * the frame of the load (xi = x - V t, time factor e^{i omega t}).  The
 * receptance is the inverse Fourier integral of M(k)/N(k) (Eq. 6), done by
 * residues at the four roots of the quartic N(k) (Eq. 5 and 7).
 */
#include "model_private.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

/* The complex stiffnesses (damping as loss factors). */
struct track {
	double complex GAk, EI, s;
	double rhoA, rhoI;
};

static void
track_of(const rail_params *p, struct track *t)
{
	t->GAk = p->GA * p->kappa * (1 + I * p->eta_rail);
	t->EI = p->EI * (1 + I * p->eta_rail);
	t->s = p->s * (1 + I * p->eta_s);
	t->rhoA = p->rhoA;
	t->rhoI = p->rhoI;
}

/*
 * Eq. 5 as a polynomial: N = A(k) B(k) - (GA kappa)^2 k^2 with
 * A = GAk k^2 + s - rhoA (kV + w)^2 and B = M = GAk + EI k^2 - rhoI (kV + w)^2.
 */
void
rail_quartic(const rail_params *p, double f_hz, double speed,
    double complex c[5], double complex m[3])
{
	struct track t;
	double w = 2 * M_PI * f_hz, V = speed;
	double complex a2, a1, a0, b2, b1, b0;

	track_of(p, &t);
	a2 = t.GAk - t.rhoA * V * V;
	a1 = -2 * t.rhoA * V * w;
	a0 = t.s - t.rhoA * w * w;
	b2 = t.EI - t.rhoI * V * V;
	b1 = -2 * t.rhoI * V * w;
	b0 = t.GAk - t.rhoI * w * w;
	c[4] = a2 * b2;
	c[3] = a2 * b1 + a1 * b2;
	/* a2 b0 - GAk^2 expanded, so that a stiff shear (GA -> infinity, the
	 * Euler-Bernoulli limit) loses no digits to cancellation. */
	c[2] = -t.GAk * (t.rhoA * V * V + t.rhoI * w * w) +
	    t.rhoA * t.rhoI * V * V * w * w + a1 * b1 + a0 * b2;
	c[1] = a1 * b0 + a0 * b1;
	c[0] = a0 * b0;
	m[2] = b2;
	m[1] = b1;
	m[0] = b0;
}

/*
 * The lowest speed at which the undamped track has a real wavenumber for a
 * static load (omega = 0): there N(k) = 0 reads a e q^2 + (a GAk + s e -
 * GAk^2) q + s GAk = 0 in q = k^2 (the middle coefficient is s e - rhoA V^2
 * GAk), with a = GAk - rhoA V^2 and e = EI -
 * rhoI V^2, which first has a positive root when its discriminant vanishes
 * with a negative middle coefficient.  Above this speed, or above the
 * shear or rotary wave speeds, the poles change half planes.
 */
double
rail_critical_speed(const rail_params *p)
{
	double G = p->GA * p->kappa, vmax, lo, hi;
	int i;

	vmax = sqrt(G / p->rhoA);
	if (p->rhoI > 0 && sqrt(p->EI / p->rhoI) < vmax)
		vmax = sqrt(p->EI / p->rhoI);
	lo = 0;
	hi = vmax;
	for (i = 0; i < 200 && hi - lo > 1e-12 * vmax; i++) {
		double V = 0.5 * (lo + hi);
		double a = G - p->rhoA * V * V, e = p->EI - p->rhoI * V * V;
		double mid = -p->rhoA * V * V * G + p->s * e;
		double g = mid + 2 * sqrt(fmax(a * e * p->s * G, 0));

		if (g > 0)
			lo = V;
		else
			hi = V;
	}
	return lo;
}

/* The critical speed depends on six parameters only; remember the last. */
static double
critical_speed_cached(const rail_params *p)
{
	static _Thread_local double key[6], v = -1;
	double k[6];

	k[0] = p->GA;
	k[1] = p->kappa;
	k[2] = p->rhoA;
	k[3] = p->rhoI;
	k[4] = p->EI;
	k[5] = p->s;
	if (v < 0 || memcmp(k, key, sizeof k) != 0) {
		v = rail_critical_speed(p);
		memcpy(key, k, sizeof k);
	}
	return v;
}

/* |z| within a factor sqrt 2 (the sum of the moduli of the parts), for
 * tolerances and for choosing the larger of two numbers: no hypot. */
static inline double
mag1(double complex z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}

/* The principal cube root, as cpow(u, 1/3) gives it, without the complex
 * logarithm and exponential. */
static double complex
cube_root(double complex u)
{
	double r = cbrt(cabs(u)), t = carg(u) / 3;

	return CMPLX(r * cos(t), r * sin(t));
}

static double complex
horner(const double complex *c, int deg, double complex k)
{
	double complex v = c[deg];
	int i;

	for (i = deg - 1; i >= 0; i--)
		v = v * k + c[i];
	return v;
}

static double complex
dhorner(const double complex *c, int deg, double complex k)
{
	double complex v = deg * c[deg];
	int i;

	for (i = deg - 1; i >= 1; i--)
		v = v * k + i * c[i];
	return v;
}

/* Newton steps on N, which sharpen the eigenvalues to a few ulps. */
static void
polish(const double complex *c, double complex *k)
{
	int it;

	for (it = 0; it < 4; it++) {
		double complex d = dhorner(c, 4, *k), step;

		if (d == 0)
			return;
		step = horner(c, 4, *k) / d;
		if (!isfinite(creal(step)) || !isfinite(cimag(step)))
			return;
		*k -= step;
		if (mag1(step) <= 1e-15 * mag1(*k))
			return;
	}
}

/* The roots of the monic cubic z^3 + b z^2 + c z + d, by Cardano. */
static void
cubic_roots(double complex b, double complex c, double complex d,
    double complex z[3])
{
	double complex P = c - b * b / 3;
	double complex Q = 2 * b * b * b / 27 - b * c / 3 + d;
	double complex sq = csqrt(Q * Q / 4 + P * P * P / 27), u, C;
	double complex w = -0.5 + I * sqrt(3) / 2;
	int i;

	u = -Q / 2 + sq;
	if (mag1(-Q / 2 - sq) > mag1(u))
		u = -Q / 2 - sq;
	C = cube_root(u);
	for (i = 0; i < 3; i++) {
		z[i] = C == 0 ? -b / 3 : C - P / (3 * C) - b / 3;
		C *= w;
	}
}

/*
 * Ferrari: with k = y - a3/4 the monic quartic becomes y^4 + p y^2 + q y
 * + r, which splits into y^2 -+ s y + p/2 + m +- q/(2s), s^2 = 2m, for a
 * root m of the resolvent cubic m^3 + p m^2 + (p^2/4 - r) m - q^2/8.
 * The result is only a starting point for Newton's method (see below).
 */
static void
ferrari(const double complex *c, double complex r[4])
{
	double complex a3 = c[3] / c[4], a2 = c[2] / c[4], a1 = c[1] / c[4];
	double complex a0 = c[0] / c[4], p, q, rr, m[3], mm, s, d1, d2;
	double complex sh = a3 / 4;
	int i;

	p = a2 - 3 * a3 * a3 / 8;
	q = a1 - a3 * a2 / 2 + a3 * a3 * a3 / 8;
	rr = a0 - a3 * a1 / 4 + a3 * a3 * a2 / 16 -
	    3 * a3 * a3 * a3 * a3 / 256;
	cubic_roots(p, p * p / 4 - rr, -q * q / 8, m);
	mm = m[0];
	for (i = 1; i < 3; i++)
		if (mag1(m[i]) > mag1(mm))
			mm = m[i];
	if (mag1(mm) == 0) {
		/* q = 0 and r = p^2/4: y^2 = -p/2 twice. */
		r[0] = r[1] = csqrt(-p / 2) - sh;
		r[2] = r[3] = -csqrt(-p / 2) - sh;
		return;
	}
	s = csqrt(2 * mm);
	d1 = csqrt(s * s - 4 * (p / 2 + mm + q / (2 * s)));
	d2 = csqrt(s * s - 4 * (p / 2 + mm - q / (2 * s)));
	r[0] = (s + d1) / 2 - sh;
	r[1] = (s - d1) / 2 - sh;
	r[2] = (-s + d2) / 2 - sh;
	r[3] = (-s - d2) / 2 - sh;
}

/* Polished roots that are distinct, are roots, and sum as Vieta says. */
static int
roots_good(const double complex *c, const double complex r[4])
{
	double big = 0, sum_err, ac[5];
	int i, j;

	for (i = 0; i < 5; i++)
		ac[i] = mag1(c[i]);
	for (i = 0; i < 4; i++) {
		double complex n = horner(c, 4, r[i]);
		double a = mag1(r[i]), scale;

		if (!isfinite(creal(r[i])) || !isfinite(cimag(r[i])))
			return 0;
		scale = ac[0] + ac[1] * a + ac[2] * a * a +
		    ac[3] * a * a * a + ac[4] * a * a * a * a;
		if (mag1(n) > 1e-11 * scale)
			return 0;
		if (a > big)
			big = a;
	}
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++)
			if (mag1(r[i] - r[j]) <= 1e-6 * big)
				return 0;
	sum_err = mag1(r[0] + r[1] + r[2] + r[3] + c[3] / c[4]);
	return sum_err <= 1e-9 * big;
}

/*
 * Roots of the quartic: closed form when it is biquadratic (V = 0), else
 * Ferrari's formula, each polished by Newton on N.  Should the polished
 * roots fail the checks (a near-double root, cancellation), the
 * eigenvalues of the companion matrix (LAPACK zgeev) are used instead.
 */
int
rail_quartic_roots(const double complex c[5], double complex r[4])
{
	lapack_complex_double a[16], wv[4], vl[1], vr[1];
	int i;

	if (c[4] == 0)
		return rail_fail("degenerate quartic (speed at a wave speed "
		    "of the rail)");
	if (c[3] == 0 && c[1] == 0) {
		double complex d = csqrt(c[2] * c[2] - 4 * c[4] * c[0]);
		double complex q1, q2, t;

		/* The stable pair of quadratic roots. */
		t = creal(conj(c[2]) * d) >= 0 ? -0.5 * (c[2] + d) :
		    -0.5 * (c[2] - d);
		q1 = t / c[4];
		q2 = c[0] / t;
		r[0] = csqrt(q1);
		r[1] = -r[0];
		r[2] = csqrt(q2);
		r[3] = -r[2];
	} else
		ferrari(c, r);
	for (i = 0; i < 4; i++)
		polish(c, &r[i]);
	if (roots_good(c, r))
		return 0;
	memset(a, 0, sizeof a);
	/* Column-major companion matrix of the monic quartic. */
	for (i = 0; i < 4; i++)
		a[3 * 4 + i] = -c[i] / c[4];
	for (i = 0; i < 3; i++)
		a[i * 4 + i + 1] = 1;
	if (LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'N', 4, a, 4, wv, vl, 1, vr,
	    1) != 0)
		return rail_fail("zgeev failed on the quartic N(k)");
	for (i = 0; i < 4; i++) {
		r[i] = wv[i];
		polish(c, &r[i]);
	}
	return 0;
}

int
rail_poles_coef(const rail_params *p, double f_hz, double speed,
    double complex k[4], double complex c[5], double complex m[3])
{
	double complex r[4], up[4], lo[4];
	double vcr, big = 0;
	int i, nu = 0, nl = 0;

	if (!isfinite(f_hz) || f_hz < 0)
		return rail_fail("frequency %g Hz: must be a finite number >= 0",
		    f_hz);
	if (!isfinite(speed))
		return rail_fail("speed: not a finite number");
	vcr = critical_speed_cached(p);
	if (fabs(speed) >= vcr)
		return rail_fail("speed %g m/s is at or beyond the critical "
		    "speed of the track (%.6g m/s)", speed, vcr);
	rail_quartic(p, f_hz, speed, c, m);
	if (rail_quartic_roots(c, r) < 0)
		return -1;
	for (i = 0; i < 4; i++)
		if (mag1(r[i]) > big)
			big = mag1(r[i]);
	for (i = 0; i < 4; i++) {
		if (!isfinite(creal(r[i])) || !isfinite(cimag(r[i])))
			return rail_fail("%g Hz: the roots of N(k) are not finite",
			    f_hz);
		if (fabs(cimag(r[i])) <= 1e-10 * big)
			return rail_fail("%g Hz, %g m/s: a pole of N(k) lies on "
			    "the real axis (k = %g); the track needs damping "
			    "(eta_s, eta_rail > 0)", f_hz, speed, creal(r[i]));
		if (cimag(r[i]) > 0)
			up[nu++ & 3] = r[i];
		else
			lo[nl++ & 3] = r[i];
	}
	if (nu != 2 || nl != 2)
		return rail_fail("%g Hz, %g m/s: %d poles above and %d below the "
		    "real axis; at or beyond the critical speed", f_hz, speed,
		    nu, nl);
	/* Im k1,k2 > 0 > Im k3,k4; k2, k4 the larger |Re|. */
	if (fabs(creal(up[0])) <= fabs(creal(up[1]))) {
		k[0] = up[0];
		k[1] = up[1];
	} else {
		k[0] = up[1];
		k[1] = up[0];
	}
	if (fabs(creal(lo[0])) <= fabs(creal(lo[1]))) {
		k[2] = lo[0];
		k[3] = lo[1];
	} else {
		k[2] = lo[1];
		k[3] = lo[0];
	}
	return 0;
}

int
rail_poles(const rail_params *p, double f_hz, double speed,
    double complex k[4])
{
	double complex c[5], m[3];

	return rail_poles_coef(p, f_hz, speed, k, c, m);
}

int
rail_residues(const rail_params *p, double f_hz, double speed,
    double complex k[4], double complex res[4])
{
	double complex c[5], m[3];
	int i;

	if (rail_poles_coef(p, f_hz, speed, k, c, m) < 0)
		return -1;
	/* M(k_n) / N'(k_n): the amplitude of each wave, before the +-i. */
	for (i = 0; i < 4; i++)
		res[i] = horner(m, 2, k[i]) / dhorner(c, 4, k[i]);
	return 0;
}

/* r e^{-i k xi}: the exponential written out as cexp computes it for
 * finite arguments (exp of the real part, sine and cosine of the
 * imaginary), without its special cases; 1 at xi = 0. */
static inline double complex
wave(double complex r, double complex k, double xi)
{
	double e, cs, sn;

	if (xi == 0)
		return r;
	e = exp(xi * cimag(k));
	cs = e * cos(xi * creal(k));
	sn = -e * sin(xi * creal(k));
	return CMPLX(creal(r) * cs - cimag(r) * sn,
	    creal(r) * sn + cimag(r) * cs);
}

double complex
rail_receptance_at(const double complex k[4], const double complex res[4],
    double xi)
{
	double complex s;

	/* Eq. 7: the lower poles for xi >= 0, the upper ones for xi < 0. */
	if (xi >= 0) {
		s = wave(res[2], k[2], xi) + wave(res[3], k[3], xi);
		return CMPLX(cimag(s), -creal(s));	/* -i s */
	}
	s = wave(res[0], k[0], xi) + wave(res[1], k[1], xi);
	return CMPLX(-cimag(s), creal(s));	/* i s */
}

int
rail_receptance(const rail_params *p, double f_hz, double speed,
    const double *xi, size_t n, double complex *H)
{
	double complex k[4], res[4];
	size_t j;

	if (rail_residues(p, f_hz, speed, k, res) < 0)
		return -1;
	for (j = 0; j < n; j++) {
		if (!isfinite(xi[j]))
			return rail_fail("xi: not a finite distance");
		H[j] = rail_receptance_at(k, res, xi[j]);
	}
	return 0;
}

double
rail_decay_db_m(double complex k)
{
	/* |e^{-i k xi}| falls by |Im k| nepers per metre: 20 log10(e) dB. */
	return 20 / log(10) * fabs(cimag(k));
}
