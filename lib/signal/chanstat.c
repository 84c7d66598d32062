/*
 * The statistics of a recording's channels, taken as the samples go by
 * (rail_recording_read): the mean and spread from shifted sums, in four
 * lanes (SSE2 where there is one, the same bits either way), the extremes
 * with their counts and the clipping rule of recording.h.
 */
#include "chanstat.h"

#include <math.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

void
rail_chanstat_reset(struct cstat *st)
{
	memset(st, 0, sizeof *st);
	st->hi1 = st->hi2 = -INFINITY;
	st->lo1 = st->lo2 = INFINITY;
	st->fhi = st->flo = st->bad = -1;
}

/* Interleaved input: also writes the calibrated out[i] = v k. */
void
rail_chanstat_sums_strided(const double *in, size_t stride, size_t n,
    double k, double sh, double *out, struct bsums *bs)
{
	double s1, s2, a1, a2, b1, b2, c1, c2, amax, bmax, amin, bmin, v, d;
	size_t i;

	s1 = s2 = a1 = a2 = b1 = b2 = c1 = c2 = 0;
	amax = bmax = -INFINITY;
	amin = bmin = INFINITY;
	for (i = 0; i + 4 <= n; i += 4) {
		double v0 = in[i * stride], v1 = in[(i + 1) * stride];
		double v2 = in[(i + 2) * stride], v3 = in[(i + 3) * stride];
		double d0, d1, d2, d3;

		amax = v0 > amax ? v0 : amax;
		amax = v1 > amax ? v1 : amax;
		bmax = v2 > bmax ? v2 : bmax;
		bmax = v3 > bmax ? v3 : bmax;
		amin = v0 < amin ? v0 : amin;
		amin = v1 < amin ? v1 : amin;
		bmin = v2 < bmin ? v2 : bmin;
		bmin = v3 < bmin ? v3 : bmin;
		out[i] = v0 *= k;
		out[i + 1] = v1 *= k;
		out[i + 2] = v2 *= k;
		out[i + 3] = v3 *= k;
		d0 = v0 - sh;
		d1 = v1 - sh;
		d2 = v2 - sh;
		d3 = v3 - sh;
		s1 += d0;
		s2 += d0 * d0;
		a1 += d1;
		a2 += d1 * d1;
		b1 += d2;
		b2 += d2 * d2;
		c1 += d3;
		c2 += d3 * d3;
	}
	for (; i < n; i++) {
		v = in[i * stride];
		amax = v > amax ? v : amax;
		amin = v < amin ? v : amin;
		out[i] = v *= k;
		d = v - sh;
		s1 += d;
		s2 += d * d;
	}
	bs->s1 = (s1 + a1) + (b1 + c1);
	bs->s2 = (s2 + a2) + (b2 + c2);
	bs->vmax = bmax > amax ? bmax : amax;
	bs->vmin = bmin < amin ? bmin : amin;
}

/*
 * Contiguous input, read only: the same sums lane for lane, and one
 * maximum and minimum per lane (the extremes of finite values do not
 * depend on the order).  With SSE2 lanes 0-1 and 2-3 are each one
 * register: the same operations on each lane, so the same bits, in half
 * the instructions.
 */
void
rail_chanstat_sums_contig(const double *restrict in, size_t n, double k,
    double sh, struct bsums *bs)
{
	double s[4] = { 0, 0, 0, 0 }, q[4] = { 0, 0, 0, 0 };
	double mx[4] = { -INFINITY, -INFINITY, -INFINITY, -INFINITY };
	double mn[4] = { INFINITY, INFINITY, INFINITY, INFINITY }, d;
	size_t i = 0;
#ifdef __SSE2__
	__m128d vk = _mm_set1_pd(k), vsh = _mm_set1_pd(sh);
	__m128d z = _mm_setzero_pd(), hi = _mm_set1_pd(-INFINITY);
	__m128d lo = _mm_set1_pd(INFINITY);
	__m128d s01 = z, s23 = z, q01 = z, q23 = z;
	__m128d x01 = hi, x23 = hi, n01 = lo, n23 = lo;
	__m128d v01, v23, d01, d23;

	for (; i + 4 <= n; i += 4) {
		v01 = _mm_loadu_pd(in + i);
		v23 = _mm_loadu_pd(in + i + 2);
		/* x = v > x ? v : x, n = v < n ? v : n */
		x01 = _mm_max_pd(v01, x01);
		x23 = _mm_max_pd(v23, x23);
		n01 = _mm_min_pd(v01, n01);
		n23 = _mm_min_pd(v23, n23);
		d01 = _mm_sub_pd(_mm_mul_pd(v01, vk), vsh);
		d23 = _mm_sub_pd(_mm_mul_pd(v23, vk), vsh);
		s01 = _mm_add_pd(s01, d01);
		s23 = _mm_add_pd(s23, d23);
		q01 = _mm_add_pd(q01, _mm_mul_pd(d01, d01));
		q23 = _mm_add_pd(q23, _mm_mul_pd(d23, d23));
	}
	_mm_storeu_pd(s, s01);
	_mm_storeu_pd(s + 2, s23);
	_mm_storeu_pd(q, q01);
	_mm_storeu_pd(q + 2, q23);
	_mm_storeu_pd(mx, x01);
	_mm_storeu_pd(mx + 2, x23);
	_mm_storeu_pd(mn, n01);
	_mm_storeu_pd(mn + 2, n23);
#else
	size_t l;

	for (; i + 4 <= n; i += 4)
		for (l = 0; l < 4; l++) {
			mx[l] = in[i + l] > mx[l] ? in[i + l] : mx[l];
			mn[l] = in[i + l] < mn[l] ? in[i + l] : mn[l];
			d = in[i + l] * k - sh;
			s[l] += d;
			q[l] += d * d;
		}
#endif
	for (; i < n; i++) {
		mx[0] = in[i] > mx[0] ? in[i] : mx[0];
		mn[0] = in[i] < mn[0] ? in[i] : mn[0];
		d = in[i] * k - sh;
		s[0] += d;
		q[0] += d * d;
	}
	bs->s1 = (s[0] + s[1]) + (s[2] + s[3]);
	bs->s2 = (q[0] + q[1]) + (q[2] + q[3]);
	mx[0] = mx[1] > mx[0] ? mx[1] : mx[0];
	mx[2] = mx[3] > mx[2] ? mx[3] : mx[2];
	bs->vmax = mx[2] > mx[0] ? mx[2] : mx[0];
	mn[0] = mn[1] < mn[0] ? mn[1] : mn[0];
	mn[2] = mn[3] < mn[2] ? mn[3] : mn[2];
	bs->vmin = mn[2] < mn[0] ? mn[2] : mn[0];
}

/*
 * The two largest and two smallest distinct raw values with their counts,
 * over n samples in[i * stride] starting at frame pos.  The extremes are
 * exact; the second values are levels: values within tol of the first one
 * seen count as the same (rounding must not split a level of a periodic
 * signal into many values seen once).  Called only for a block that
 * reaches the second value on a side, which after the first blocks of a
 * clean signal is rare.
 */
void
rail_chanstat_extremes(struct cstat *st, const double *in, size_t stride,
    size_t n, int64_t pos, double tol)
{
	double v;
	size_t i;

	for (i = 0; i < n; i++) {
		v = in[i * stride];
		if (v >= st->hi2 - tol) {
			if (v > st->hi1) {
				st->hi2 = st->hi1;
				st->nhi2 = st->nhi1;
				st->hi1 = v;
				st->nhi1 = 1;
				st->fhi = pos + (int64_t)i;
			} else if (v == st->hi1)
				st->nhi1++;
			else if (v > st->hi2 + tol) {
				st->hi2 = v;
				st->nhi2 = 1;
			} else
				st->nhi2++;
		}
		if (v <= st->lo2 + tol) {
			if (v < st->lo1) {
				st->lo2 = st->lo1;
				st->nlo2 = st->nlo1;
				st->lo1 = v;
				st->nlo1 = 1;
				st->flo = pos + (int64_t)i;
			} else if (v == st->lo1)
				st->nlo1++;
			else if (v < st->lo2 - tol) {
				st->lo2 = v;
				st->nlo2 = 1;
			} else
				st->nlo2++;
		}
	}
}

/* One side of the clipping rule (recording.h), raw values. */
static int
clipped(int full_scale, const struct cstat *st, double e,
    int64_t ne, int64_t ninside, double k, double mean, double sd)
{
	double need = RAIL_CLIP_MIN_FRACTION * (double)st->n;

	if (need < RAIL_CLIP_MIN_COUNT)
		need = RAIL_CLIP_MIN_COUNT;
	if ((double)ne < need || !(st->hi1 > st->lo1) ||
	    !(fabs(e * k - mean) > RAIL_CLIP_MIN_STD * sd))
		return 0;
	return (double)ne > RAIL_CLIP_PILEUP * (double)ninside ||
	    (full_scale && fabs(e) >= RAIL_CLIP_FULL_SCALE &&
	    (double)ne > RAIL_CLIP_FS_PILEUP * (double)ninside);
}

void
rail_chanstat_get(const struct cstat *st, double k, int full_scale,
    rail_channel_stats *out)
{
	double m, var;
	int ch, cl;

	memset(out, 0, sizeof *out);
	out->n = st->n;
	out->first_clip = -1;
	out->first_bad = st->bad;
	out->bad_nan = st->badnan;
	if (st->n == 0) {
		out->mean = out->std = out->max = out->min = NAN;
		return;
	}
	m = st->s1 / (double)st->n;
	var = st->s2 / (double)st->n - m * m;
	out->mean = st->shift + m;
	out->std = var > 0 ? sqrt(var) : 0;
	/* Calibrated: a negative factor swaps the extremes. */
	ch = clipped(full_scale, st, st->hi1, st->nhi1, st->nhi2, k, out->mean,
	    out->std);
	cl = clipped(full_scale, st, st->lo1, st->nlo1, st->nlo2, k, out->mean,
	    out->std);
	if (k >= 0) {
		out->max = st->hi1 * k;
		out->n_max = st->nhi1;
		out->clip_max = ch;
		out->min = st->lo1 * k;
		out->n_min = st->nlo1;
		out->clip_min = cl;
	} else {
		out->max = st->lo1 * k;
		out->n_max = st->nlo1;
		out->clip_max = cl;
		out->min = st->hi1 * k;
		out->n_min = st->nhi1;
		out->clip_min = ch;
	}
	if (ch)
		out->first_clip = st->fhi;
	if (cl && (out->first_clip < 0 || st->flo < out->first_clip))
		out->first_clip = st->flo;
}
