/*
 * The Welch accumulator, windows and chi-square quantiles against closed
 * forms, quadrature and Monte-Carlo: feeding in any block size gives the
 * same bits; a sine on a bin has the power A^2/2; the EDOF of boxcar and
 * hann have closed forms; the confidence interval covers the true PSD of
 * white noise at the stated rate (binomial tolerance).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rail.h"
#include "unit.h"
#include "welch.h"
#include "window.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double
uniform(void)
{
	/* xorshift64*: plenty for noise fixtures. */
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return ((rng * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static double
gauss(void)
{
	double u = uniform(), v = uniform();

	return sqrt(-2 * log(u + 1e-300)) * cos(2 * M_PI * v);
}

static rail_welch *
mk(size_t nperseg, size_t noverlap, size_t nfft, const char *win,
    rail_detrend d, rail_scaling s, rail_average a, double **w)
{
	rail_welch_opts o;
	rail_welch *r;

	*w = malloc(nperseg * sizeof **w);
	if (rail_window_fill(win, nperseg, *w) < 0)
		return NULL;
	rail_welch_opts_init(&o);
	o.nperseg = nperseg;
	o.noverlap = noverlap;
	o.nfft = nfft;
	o.window = *w;
	o.detrend = d;
	o.scaling = s;
	o.average = a;
	r = rail_welch_new(&o);
	return r;
}

static int
cmpd(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

static void
test_gamma(void)
{
	double x, p, nu, q;
	int i, j;
	static const double nus[] = { 0.3, 1, 2, 3.5, 10, 89.15, 1000 };
	static const double ps[] = { 1e-8, 0.025, 0.3, 0.5, 0.9, 0.975 };

	for (x = 0.01; x < 40; x *= 1.7) {
		CHECK_CLOSE(rail_gamma_p(1, x), -expm1(-x), 1e-13, 1e-300,
		    "P(1, %g) = 1 - exp(-x)", x);
		CHECK_CLOSE(rail_gamma_p(0.5, x), erf(sqrt(x)), 1e-13, 1e-300,
		    "P(1/2, %g) = erf(sqrt(x))", x);
	}
	for (p = 0.001; p < 1; p += 0.1)
		CHECK_CLOSE(rail_chi2_quantile(p, 2), -2 * log1p(-p), 1e-12, 0,
		    "chi2(2) quantile %g is -2 ln(1-p)", p);
	for (i = 0; i < (int)(sizeof nus / sizeof nus[0]); i++)
		for (j = 0; j < (int)(sizeof ps / sizeof ps[0]); j++) {
			nu = nus[i];
			q = rail_chi2_quantile(ps[j], nu);
			CHECK_CLOSE(rail_gamma_p(nu / 2, q / 2), ps[j], 1e-11, 0,
			    "P(nu/2, q/2) = p at nu %g, p %g", nu, ps[j]);
		}
	CHECK(rail_chi2_quantile(0, 3) == 0 && isinf(rail_chi2_quantile(1, 3))
	    && isnan(rail_chi2_quantile(0.5, -1)), "quantile edge cases");
}

static void
test_windows(void)
{
	double w[1024], sum, q, th;
	size_t n = 1000, i;
	int k, kq;

	rail_window_fill("hann", n, w);
	for (i = 0, sum = 0; i < n; i++)
		sum = fmax(sum, fabs(w[i] - (0.5 - 0.5 * cos(2 * M_PI *
		    (double)i / (double)n))));
	CHECK(sum < 1e-15, "periodic hann is 0.5 - 0.5 cos(2 pi i / n)");
	CHECK(rail_window_fill("kaiser", 8, w) < 0, "kaiser needs a beta");
	CHECK(rail_window_fill("nosuch", 8, w) < 0 &&
	    strstr(rail_error(), "unknown window") != NULL, "unknown window");
	rail_window_fill("tukey:0", 16, w);
	for (i = 0, sum = 0; i < 16; i++)
		sum += w[i];
	CHECK(sum == 16, "tukey:0 is a boxcar");
	/* I0 against (1/pi) int_0^pi exp(x cos t) dt by the trapezoid rule,
	 * exact to round-off for a smooth periodic integrand. */
	for (q = 0.5; q < 60; q *= 2) {
		kq = 4000;
		for (k = 0, sum = 0; k <= kq; k++) {
			th = M_PI * k / kq;
			sum += (k == 0 || k == kq ? 0.5 : 1) *
			    exp(q * cos(th) - q);
		}
		sum = sum / kq;
		CHECK_CLOSE(rail_bessel_i0(q) * exp(-q), sum, 1e-13, 0,
		    "I0(%g) against quadrature", q);
	}
}

static void
test_feeding(void)
{
	enum { N = 10007 };
	static double x[N];
	double *w, f1[300], p1[300], f2[300], p2[300];
	rail_welch *a, *b;
	size_t i, at, step;
	int same = 1;

	for (i = 0; i < N; i++)
		x[i] = gauss() + 0.01 * (double)i;
	a = mk(257, 100, 300 * 2 - 2, "hamming", RAIL_DETREND_LINEAR,
	    RAIL_SCALING_DENSITY, RAIL_AVERAGE_MEDIAN, &w);
	free(w);
	b = mk(257, 100, 300 * 2 - 2, "hamming", RAIL_DETREND_LINEAR,
	    RAIL_SCALING_DENSITY, RAIL_AVERAGE_MEDIAN, &w);
	free(w);
	rail_welch_feed(a, x, N);
	for (at = 0, step = 1; at < N; at += step, step = step * 3 % 997 + 1)
		rail_welch_feed(b, x + at, step < N - at ? step : N - at);
	CHECK(rail_welch_nsegments(a) == (N - 100) / 157,
	    "segments: (N - noverlap) / step = %zu", rail_welch_nsegments(a));
	rail_welch_result(a, 3.0, f1, p1);
	rail_welch_result(b, 3.0, f2, p2);
	for (i = 0; i < rail_welch_nbins(a); i++)
		same &= p1[i] == p2[i] && f1[i] == f2[i];
	CHECK(same, "block sizes do not change a bit of the result");
	rail_welch_free(a);
	rail_welch_free(b);

	/* Without a copy: rooms asked for of every size, some larger than
	 * the buffer, filled in part. */
	a = mk(257, 100, 300 * 2 - 2, "hann", RAIL_DETREND_CONSTANT,
	    RAIL_SCALING_DENSITY, RAIL_AVERAGE_MEAN, &w);
	free(w);
	b = mk(257, 100, 300 * 2 - 2, "hann", RAIL_DETREND_CONSTANT,
	    RAIL_SCALING_DENSITY, RAIL_AVERAGE_MEAN, &w);
	free(w);
	rail_welch_feed(a, x, N);
	for (at = 0, step = 1, same = 1; at < N; at += step,
	    step = step * 7 % 1999 + 1) {
		size_t want = step % 3 == 0 ? 40000 : step, n;
		double *to = rail_welch_space(b, want);

		n = step < N - at ? step : N - at;
		same &= to != NULL;
		if (to == NULL)
			break;
		memcpy(to, x + at, n * sizeof *x);
		same &= rail_welch_commit(b, n) == 0;
	}
	CHECK(same && rail_welch_nsegments(a) == rail_welch_nsegments(b),
	    "rail_welch_space/commit take every block (%zu segments)",
	    rail_welch_nsegments(b));
	rail_welch_result(a, 3.0, f1, p1);
	rail_welch_result(b, 3.0, f2, p2);
	for (i = 0, same = 1; i < rail_welch_nbins(a); i++)
		same &= p1[i] == p2[i] && f1[i] == f2[i];
	CHECK(same, "space/commit give the bits of rail_welch_feed");
	rail_welch_free(a);
	rail_welch_free(b);
}

static void
test_sine(void)
{
	enum { N = 8192, M = 512 };
	static double x[N];
	double *w, f[M / 2 + 1], p[M / 2 + 1], A = 3.0, fs = 1000, tot;
	rail_welch *r;
	size_t i;

	/* Bin 64 exactly: a boxcar periodogram puts all power A^2/2 there. */
	for (i = 0; i < N; i++)
		x[i] = A * sin(2 * M_PI * 64.0 * (double)i / M) + 0.5;
	r = mk(M, 0, M, "boxcar", RAIL_DETREND_CONSTANT, RAIL_SCALING_SPECTRUM,
	    RAIL_AVERAGE_MEAN, &w);
	rail_welch_feed(r, x, N);
	rail_welch_result(r, fs, f, p);
	CHECK_CLOSE(p[64], A * A / 2, 1e-12, 0, "sine power A^2/2 in its bin");
	CHECK_CLOSE(f[64], 64 * fs / M, 1e-15, 0, "bin frequency k fs / nfft");
	CHECK(p[0] < 1e-20, "constant detrend removes the offset (%g)", p[0]);
	CHECK_CLOSE(rail_welch_enbw(r, fs), fs / M, 1e-14, 0,
	    "boxcar ENBW is fs / nperseg");
	CHECK_CLOSE(rail_welch_dof(r), 2.0 * N / M, 1e-14, 0,
	    "boxcar without overlap: 2K degrees of freedom");
	rail_welch_free(r);
	free(w);
	/* Density: Parseval, the sum of psd * df is the variance (boxcar). */
	r = mk(M, 0, M, "boxcar", RAIL_DETREND_CONSTANT, RAIL_SCALING_DENSITY,
	    RAIL_AVERAGE_MEAN, &w);
	rail_welch_feed(r, x, N);
	rail_welch_result(r, fs, f, p);
	for (i = 0, tot = 0; i <= M / 2; i++)
		tot += p[i] * fs / M;
	CHECK_CLOSE(tot, A * A / 2, 1e-12, 0, "Parseval for the density");
	rail_welch_free(r);
	free(w);
	/* Hann at 50 %: rho(1) = 1/6 exactly for the periodic window. */
	r = mk(M, M / 2, M, "hann", RAIL_DETREND_CONSTANT, RAIL_SCALING_DENSITY,
	    RAIL_AVERAGE_MEAN, &w);
	rail_welch_feed(r, x, N);
	{
		double K = (double)rail_welch_nsegments(r);

		CHECK_CLOSE(rail_welch_dof(r), 2 * K / (1 + 2 * (1 - 1 / K) /
		    36.0), 1e-13, 0, "hann 50 %% EDOF from rho = 1/6");
	}
	rail_welch_free(r);
	free(w);
}

static void
test_median(void)
{
	enum { N = 4000, M = 64 };
	static double x[N], keep[200][M / 2 + 1], col[200];
	double *w, f[M / 2 + 1], p[M / 2 + 1], m, bias;
	rail_welch *r, *one;
	size_t i, k, s, ns, bad = 0;

	for (i = 0; i < N; i++)
		x[i] = gauss();
	r = mk(M, 20, M, "blackman", RAIL_DETREND_NONE, RAIL_SCALING_SPECTRUM,
	    RAIL_AVERAGE_MEDIAN, &w);
	free(w);
	rail_welch_feed(r, x, N);
	rail_welch_result(r, 1, f, p);
	ns = rail_welch_nsegments(r);
	/* Reference: one-segment estimates, sorted, middle, bias. */
	for (s = 0; s < ns; s++) {
		one = mk(M, 0, M, "blackman", RAIL_DETREND_NONE,
		    RAIL_SCALING_SPECTRUM, RAIL_AVERAGE_MEAN, &w);
		free(w);
		rail_welch_feed(one, x + s * (M - 20), M);
		rail_welch_result(one, 1, f, keep[s]);
		rail_welch_free(one);
	}
	/* Allen et al.: 1 - 1/2 + 1/3 - ... to the odd n (scipy uses n - 1
	 * for even n). */
	for (bias = 0, i = 1; i <= (ns % 2 ? ns : ns - 1); i++)
		bias += (i % 2 ? 1.0 : -1.0) / (double)i;
	CHECK_CLOSE(rail_median_bias(ns), bias, 1e-12, 0,
	    "median bias of %zu is the alternating harmonic sum", ns);
	for (k = 0; k <= M / 2; k++) {
		for (s = 0; s < ns; s++)
			col[s] = keep[s][k];
		qsort(col, ns, sizeof col[0], cmpd);
		m = ns % 2 ? col[ns / 2] : (col[ns / 2 - 1] + col[ns / 2]) / 2;
		m /= rail_median_bias(ns);
		if (fabs(m - p[k]) > 1e-13 * m)
			bad++;
	}
	CHECK(bad == 0, "median of segments by sorting (%zu bins off)", bad);
	rail_welch_free(r);
}

/*
 * Coverage: white noise of variance 1 at fs = 1 has the one-sided density
 * 2.  Bins far apart are independent trials; with n trials the count of
 * covers is binomial(n, P), and we allow 3.5 standard deviations.
 */
static void
coverage(const char *win, size_t M, size_t nov, rail_average avg,
    double P, int reps)
{
	enum { N = 16384 };
	static double x[N];
	double *w, f[1025], p[1025], lo[1025], hi[1025], n = 0, hit = 0, sd;
	rail_welch *r;
	size_t i, k;
	int rep;

	for (rep = 0; rep < reps; rep++) {
		for (i = 0; i < N; i++)
			x[i] = gauss();
		r = mk(M, nov, M, win, RAIL_DETREND_CONSTANT,
		    RAIL_SCALING_DENSITY, avg, &w);
		rail_welch_feed(r, x, N);
		rail_welch_result(r, 1, f, p);
		rail_welch_interval(r, P, p, lo, hi);
		for (k = M / 16; k < M / 2 - 2; k += M / 16) {
			n++;
			hit += lo[k] <= 2 && 2 <= hi[k];
		}
		rail_welch_free(r);
		free(w);
	}
	sd = sqrt(P * (1 - P) / n);
	CHECK(fabs(hit / n - P) <= 3.5 * sd, "%s nperseg %zu noverlap %zu %s: "
	    "coverage %.4f of %g trials, stated %.2f (+- %.4f)", win, M, nov,
	    avg == RAIL_AVERAGE_MEAN ? "mean" : "median", hit / n, n, P,
	    3.5 * sd);
}

int
main(void)
{
	test_gamma();
	test_windows();
	test_feeding();
	test_sine();
	test_median();
	coverage("hann", 256, 128, RAIL_AVERAGE_MEAN, 0.95, 200);
	coverage("hann", 256, 192, RAIL_AVERAGE_MEAN, 0.95, 200);
	coverage("boxcar", 128, 0, RAIL_AVERAGE_MEAN, 0.9, 200);
	coverage("blackmanharris", 512, 384, RAIL_AVERAGE_MEAN, 0.95, 200);
	coverage("hann", 256, 128, RAIL_AVERAGE_MEDIAN, 0.95, 200);
	return unit_done();
}
