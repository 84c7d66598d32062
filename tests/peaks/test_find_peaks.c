/*
 * The find_peaks definitions, case by case: the situations exercised by
 * scipy's own tests (scipy/signal/tests/test_peak_finding.py), re-expressed
 * with expected values worked out by hand from the definitions.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "peaks.h"
#include "../unit.h"

#define N(a) (sizeof(a) / sizeof((a)[0]))

static int
same(const size_t *a, const size_t *b, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (a[i] != b[i])
			return 0;
	return 1;
}

static void
maxima(void)
{
	size_t *m, *l, *r, n, i;
	double lin[50], simple[50];

	/* An empty and a monotonic curve have no maxima. */
	CHECK(rail_local_maxima(NULL, 0, &m, &l, &r, &n) == 0 && n == 0,
	    "no maxima in an empty curve");
	free(m); free(l); free(r);
	for (i = 0; i < 50; i++)
		lin[i] = (double)i * 100 / 49;
	rail_local_maxima(lin, 50, &m, NULL, NULL, &n);
	CHECK(n == 0, "no maxima on a ramp");
	free(m);

	/* Every third sample raised by 1 on a ramp: maxima at 2, 5, ... 47. */
	for (i = 0; i < 50; i++)
		simple[i] = -10 + 20.0 * (double)i / 49 + (i % 3 == 2 ? 1 : 0);
	rail_local_maxima(simple, 50, &m, &l, &r, &n);
	{
		int ok = n == 16;

		for (i = 0; ok && i < n; i++)
			ok = m[i] == 2 + 3 * i && l[i] == m[i] && r[i] == m[i];
		CHECK(ok, "single-sample maxima: edges equal the peak");
	}
	free(m); free(l); free(r);

	/* Plateaus: the middle (rounded down) and both edges. */
	{
		const double x[] = { -1.3, 0, 1, 0, 2, 2, 0, 3, 3, 3, 2.99, 4, 4,
		    4, 4, -10, -5, -5, -5, -5, -5, -10 };
		const size_t em[] = { 2, 4, 8, 12, 18 }, el[] = { 2, 4, 7, 11, 16 },
		    er[] = { 2, 5, 9, 14, 20 };

		rail_local_maxima(x, N(x), &m, &l, &r, &n);
		CHECK(n == 5 && same(m, em, 5), "plateau midpoints");
		CHECK(n == 5 && same(l, el, 5), "plateau left edges");
		CHECK(n == 5 && same(r, er, 5), "plateau right edges");
		free(m); free(l); free(r);
	}

	/* Maxima touching either end of the curve do not count. */
	{
		const double a[] = { 1, 0, 2 }, b[] = { 3, 3, 0, 4, 4 },
		    c[] = { 5, 5, 5, 0, 6, 6, 6 };

		rail_local_maxima(a, N(a), &m, NULL, NULL, &n);
		CHECK(n == 0, "edges: 1 0 2");
		free(m);
		rail_local_maxima(b, N(b), &m, NULL, NULL, &n);
		CHECK(n == 0, "edges: plateaus at both ends");
		free(m);
		rail_local_maxima(c, N(c), &m, NULL, NULL, &n);
		CHECK(n == 0, "edges: longer plateaus at both ends");
		free(m);
	}

	/* Plateaus of 1, 2, 3, 4, 8, 20 and 111 samples between zeros. */
	{
		const size_t sizes[] = { 1, 2, 3, 4, 8, 20, 111 };
		const size_t expect[] = { 1, 3, 7, 11, 18, 33, 100 };
		double x[400];
		size_t k = 0, j, p;
		int ok;

		x[k++] = 0;
		for (p = 0; p < N(sizes); p++) {
			for (j = 0; j < sizes[p]; j++)
				x[k++] = (double)sizes[p];
			x[k++] = 0;
		}
		rail_local_maxima(x, k, &m, &l, &r, &n);
		ok = n == N(sizes) && same(m, expect, n);
		for (p = 0; ok && p < n; p++)
			ok = l[p] == m[p] - (sizes[p] - 1) / 2 &&
			    r[p] == m[p] + sizes[p] / 2;
		CHECK(ok, "plateau sizes 1 to 111: middles and edges");
		free(m); free(l); free(r);
	}

	/* nan never takes part in a maximum. */
	{
		const double x[] = { 0, 1, NAN, 1, 0, 2, 0 };

		rail_local_maxima(x, N(x), &m, NULL, NULL, &n);
		CHECK(n == 1 && m[0] == 5, "nan neighbours are not maxima");
		free(m);
	}
}

static void
prominences(void)
{
	double prom[8];
	size_t lb[8], rb[8];

	/* A rising baseline: each base is the lowest point before the curve
	 * climbs above the peak. */
	{
		const double x[] = { -1, 1.2, 1.2, 1, 3.2, 1.3, 2.88, 2.1 };
		const size_t pk[] = { 1, 2, 4, 6 };
		const size_t el[] = { 0, 0, 0, 5 }, er[] = { 3, 3, 5, 7 };
		int ok = 1;
		size_t i;

		rail_peak_prominences(x, N(x), pk, 4, 0, prom, lb, rb);
		for (i = 0; i < 4; i++) {
			double hi = x[el[i]] > x[er[i]] ? x[el[i]] : x[er[i]];

			ok = ok && prom[i] == x[pk[i]] - hi;
		}
		CHECK(ok && same(lb, el, 4) && same(rb, er, 4),
		    "prominences and bases on a rising baseline");
	}
	/* Equal peaks share the bases: the search runs past equal heights. */
	{
		const double x[] = { 0, 2, 1, 2, 1, 2, 0 };
		const size_t pk[] = { 1, 3, 5 }, z[] = { 0, 0, 0 },
		    six[] = { 6, 6, 6 };

		rail_peak_prominences(x, N(x), pk, 3, 0, prom, lb, rb);
		CHECK(prom[0] == 2 && prom[1] == 2 && prom[2] == 2 &&
		    same(lb, z, 3) && same(rb, six, 3),
		    "equal peaks: same prominence and the same outer bases");
	}
	{
		const double x[] = { 0, 1, 0, 1, 0, 1, 0 };
		const size_t pk[] = { 1, 3, 5 }, el[] = { 0, 2, 4 },
		    er[] = { 2, 4, 6 };

		rail_peak_prominences(x, N(x), pk, 3, 0, prom, lb, rb);
		CHECK(prom[0] == 1 && prom[1] == 1 && prom[2] == 1 &&
		    same(lb, el, 3) && same(rb, er, 3),
		    "equal peaks separated by equal valleys: nearest bases");
	}
	/* A plateau peak and a lower one. */
	{
		const double x[] = { -9, 9, 0, 3, 1, 0 };
		const size_t pk[] = { 1, 3 };

		rail_peak_prominences(x, N(x) - 1, pk, 2, 0, prom, lb, rb);
		CHECK(prom[0] == 9 && prom[1] == 2 && lb[0] == 0 && rb[0] == 2 &&
		    lb[1] == 2 && rb[1] == 4, "two peaks of different height");
	}
	/* The window: ceil(wlen), half of it rounded down either side. */
	{
		const double x[] = { 0, 1, 2, 3, 1, 0, -1 };
		const size_t pk[] = { 3 };
		const double wl[] = { 0, 8, 7, 6, 5, 3.2, 3, 1.1 };
		const int shrink[] = { 0, 0, 0, 0, 1, 1, 2, 2 };
		size_t i;

		for (i = 0; i < N(wl); i++) {
			rail_peak_prominences(x, N(x), pk, 1, wl[i], prom, lb, rb);
			CHECK(prom[0] == 3 - shrink[i] &&
			    lb[0] == (size_t)shrink[i] &&
			    rb[0] == (size_t)(6 - shrink[i]),
			    "wlen %g: prominence %g, bases %zu %zu", wl[i],
			    prom[0], lb[0], rb[0]);
		}
		CHECK(rail_peak_prominences(x, N(x), pk, 1, 1, prom, lb, rb) < 0,
		    "wlen 1 is refused");
		CHECK(rail_peak_prominences(x, N(x), (const size_t[]){ 7 }, 1, 0,
		    prom, lb, rb) < 0, "a peak outside the curve is refused");
	}
	/* A zero prominence: a window narrower than the plateau. */
	{
		const double x[] = { 0, 1, 1, 1, 0 };
		const size_t pk[] = { 2 };

		rail_peak_prominences(x, N(x), pk, 1, 2, prom, lb, rb);
		CHECK(prom[0] == 0 && lb[0] == 2 && rb[0] == 2,
		    "window inside a plateau: prominence 0, bases at the peak");
	}
}

static void
widths(void)
{
	double w, h, l, r, prom[1];
	size_t lb[1], rb[1];

	/* A triangle of prominence 2 on a sloping side. */
	{
		const double x[] = { 1, 0, 1, 2, 1, 0, -1 };
		const double rel[] = { 0, 0.25, 0.5, 0.75, 1, 2, 3 };
		const double ew[] = { 0, 1, 2, 3, 4, 5, 5 };
		const double el[] = { 3, 2.5, 2, 1.5, 1, 1, 1 };
		const double er[] = { 3, 3.5, 4, 4.5, 5, 6, 6 };
		const size_t pk[] = { 3 };
		size_t i;

		rail_peak_prominences(x, N(x), pk, 1, 0, prom, lb, rb);
		CHECK(prom[0] == 2, "triangle prominence 2");
		for (i = 0; i < N(rel); i++) {
			rail_peak_widths(x, N(x), pk, 1, rel[i], prom, lb, rb, &w,
			    &h, &l, &r);
			CHECK(fabs(w - ew[i]) < 1e-12 && fabs(l - el[i]) < 1e-12 &&
			    fabs(r - er[i]) < 1e-12 &&
			    fabs(h - (2 - rel[i] * 2)) < 1e-12,
			    "rel_height %g: width %g from %g to %g", rel[i], w, l,
			    r);
		}
		CHECK(rail_peak_widths(x, N(x), pk, 1, -1, prom, lb, rb, &w, &h,
		    &l, &r) < 0, "a negative rel_height is refused");
	}
	/* Linear interpolation between the samples: 0, 100, 50. */
	{
		const double x[] = { 0, 100, 50 };
		const size_t pk[] = { 1 };

		rail_peak_prominences(x, 3, pk, 1, 0, prom, lb, rb);
		rail_peak_widths(x, 3, pk, 1, 0.5, prom, lb, rb, &w, &h, &l, &r);
		CHECK(w == 0.75 && h == 75 && l == 0.75 && r == 1.5,
		    "interpolated crossings 0.75 and 1.5");
	}
	/* A sample exactly at the evaluation height is the crossing. */
	{
		const double x[] = { 0, 1, 2, 1, 3, 3, 3, 1, 2, 1, 0 };
		const size_t pk[] = { 5 };

		rail_peak_prominences(x, N(x), pk, 1, 0, prom, lb, rb);
		rail_peak_widths(x, N(x), pk, 1, 0, prom, lb, rb, &w, &h, &l, &r);
		CHECK(w == 0 && h == 3 && l == 5 && r == 5,
		    "rel_height 0: zero width at the peak");
		rail_peak_widths(x, N(x), pk, 1, 2.0 / 3, prom, lb, rb, &w, &h,
		    &l, &r);
		CHECK(fabs(w - 4) < 1e-12 && fabs(h - 1) < 1e-12 && l == 3 &&
		    r == 7, "equal sample counts as the crossing: 3 to 7");
	}
	/* Bases that do not surround the peak are refused. */
	{
		const double x[] = { 0, 1, 0 };
		const size_t pk[] = { 1 }, l0[] = { 2 }, r0[] = { 0 };
		const double p1[] = { 1 };

		CHECK(rail_peak_widths(x, 3, pk, 1, 0.5, p1, l0, r0, &w, &h, &l,
		    &r) < 0, "swapped bases are refused");
	}
}

static void
find(void)
{
	rail_find_opts o;
	rail_peak *pk;
	size_t n, i;

	rail_find_opts_init(&o);
	/* A constant curve has no peaks. */
	{
		double x[10];

		for (i = 0; i < 10; i++)
			x[i] = 1;
		CHECK(rail_find_peaks(x, 10, &o, &pk, &n) == 0 && n == 0,
		    "constant: no peaks");
		free(pk);
	}
	/* Distance: peaks every 3 samples of rising height. */
	{
		double x[21] = { 0 };
		size_t k;
		int ok;

		for (k = 0; k < 7; k++)
			x[1 + 3 * k] += 1 + (double)k / 6;
		o.distance = 3;
		rail_find_peaks(x, 21, &o, &pk, &n);
		ok = n == 7;
		for (k = 0; ok && k < n; k++)
			ok = pk[k].index == 1 + 3 * k;
		CHECK(ok, "distance 3 keeps peaks 3 apart");
		free(pk);
		o.distance = 3.0001;
		rail_find_peaks(x, 21, &o, &pk, &n);
		ok = n >= 2;
		for (k = 0; ok && k < n; k++)
			ok = (pk[k].index - 1) % 3 == 0 &&
			    (k == 0 || pk[k].index - pk[k - 1].index == 6);
		CHECK(ok, "distance 3.0001 removes every second peak (%zu left)",
		    n);
		free(pk);
	}
	/* The higher peak wins, whatever its position. */
	{
		const double x[] = { -2, 1, -1, 0, -3 };

		o.distance = 10;
		rail_find_peaks(x, N(x), &o, &pk, &n);
		CHECK(n == 1 && pk[0].index == 1, "distance: the higher stays");
		free(pk);
		o.distance = 0;
	}
	/* Equal heights: the later one is visited first and stays. */
	{
		const double x[] = { 0, 1, 0, 1, 0 };

		o.distance = 5;
		rail_find_peaks(x, N(x), &o, &pk, &n);
		CHECK(n == 1 && pk[0].index == 3, "distance tie: later peak");
		free(pk);
		o.distance = 0;
	}
	/* The prominence threshold on a ramp with raised odd samples. */
	{
		double x[100], p;
		size_t k, m = 0, ok = 1;

		for (k = 0; k < 100; k++)
			x[k] = 10.0 * (double)k / 99;
		for (k = 1; k < 99; k += 2)
			x[k] += 1 + 9.0 * (double)(k / 2) / 48;
		o.min_prominence = 3;
		rail_find_peaks(x, 100, &o, &pk, &n);
		for (k = 1; k < 99; k += 2) {
			p = x[k] - x[k + 1];
			if (p >= 3) {
				ok = ok && m < n && pk[m].index == k &&
				    pk[m].prominence == p &&
				    pk[m].left_base == 0 &&
				    pk[m].right_base == k + 1;
				m++;
			}
		}
		CHECK(ok && m == n && n > 0,
		    "prominence >= 3 selects exactly (%zu peaks)", n);
		free(pk);
		o.min_prominence = -INFINITY;
	}
	/* Widths at rel_height 0.75 as find_peaks reports them. */
	{
		const double x[] = { 1, 0, 1, 2, 1, 0, -1, 4, 0 };

		o.rel_height = 0.75;
		rail_find_peaks(x, N(x), &o, &pk, &n);
		CHECK(n == 2 && pk[1].index == 7 &&
		    fabs(pk[1].width - 1.35) < 1e-12 &&
		    fabs(pk[1].width_height - 1) < 1e-12 &&
		    fabs(pk[1].left_ip - 6.4) < 1e-12 &&
		    fabs(pk[1].right_ip - 7.75) < 1e-12,
		    "width 1.35 from 6.4 to 7.75");
		free(pk);
		o.rel_height = 0.5;
	}
	/* A window smaller than the plateau (scipy gh-9110). */
	{
		const double x[] = { 0, 1, 1, 1, 0 };

		o.wlen = 2;
		rail_find_peaks(x, N(x), &o, &pk, &n);
		CHECK(n == 1 && pk[0].index == 2 && pk[0].prominence == 0 &&
		    pk[0].width == 0 && pk[0].width_height == 1 &&
		    pk[0].left_base == 2 && pk[0].right_base == 2 &&
		    pk[0].left_ip == 2 && pk[0].right_ip == 2,
		    "wlen 2 on a 3-sample plateau");
		free(pk);
		o.wlen = 0;
	}
	/* Distance ranks by height and comes before prominence, as in
	 * scipy: the higher peak (prominence 0.2) removes a lower but more
	 * prominent neighbour (prominence 5). */
	{
		const double x[] = { 9.8, 10, 0, 5, -20, -20 };

		o.distance = 3;
		rail_find_peaks(x, N(x), &o, &pk, &n);
		CHECK(n == 1 && pk[0].index == 1, "distance before prominence");
		free(pk);
		o.distance = 0;
	}
}

static void
parabola(void)
{
	double y[5];
	int i;

	/* A sampled parabola: the vertex is recovered exactly. */
	for (i = 0; i < 5; i++)
		y[i] = -3 * (i - 2.3) * (i - 2.3) + 7;
	CHECK_CLOSE(rail_peak_parabolic(y, 5, 2), 0.3, 1e-12, 1,
	    "vertex of a parabola at +0.3");
	for (i = 0; i < 5; i++)
		y[i] = -(i - 1.6) * (i - 1.6);
	CHECK_CLOSE(rail_peak_parabolic(y, 5, 2), -0.4, 1e-12, 1,
	    "vertex of a parabola at -0.4");
	/* A two-sample plateau: half way. */
	{
		const double p[] = { 0, 1, 1, 0 };

		CHECK(rail_peak_parabolic(p, 4, 1) == 0.5, "2-plateau: +0.5");
	}
	{
		const double p[] = { 0, 1, 1, 1, 0 };

		CHECK(rail_peak_parabolic(p, 5, 2) == 0, "3-plateau: 0");
		CHECK(rail_peak_parabolic(p, 5, 0) == 0, "end: 0");
	}
	{
		const double p[] = { -INFINITY, 1, 0 };

		CHECK(rail_peak_parabolic(p, 3, 1) == 0, "-inf neighbour: 0");
	}
}

int
main(void)
{
	maxima();
	prominences();
	widths();
	find();
	parabola();
	return unit_done();
}
