/*
 * Peaks with the definitions of scipy.signal.find_peaks, and the peaks of
 * a PSD on its dB curve (SPEC §4).
 *
 * The curve searched is the whole 10 log10(psd) curve; the band only
 * selects, afterwards, the peaks whose bin lies in it.  Prominence is a
 * property of the whole curve (a peak's bases are where the curve climbs
 * back above it), so a peak near a band edge keeps the prominence it has
 * in the spectrum instead of one cut by an arbitrary edge.
 */
#include "peaks.h"
#include "colcheck.h"
#include "psdblock.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int
rail_local_maxima(const double *x, size_t n, size_t **mid, size_t **left,
    size_t **right, size_t *count)
{
	size_t *m = NULL, *l = NULL, *r = NULL, i, ahead, k = 0, cap;

	*count = 0;
	if (mid != NULL)
		*mid = NULL;
	if (left != NULL)
		*left = NULL;
	if (right != NULL)
		*right = NULL;
	/* At most one maximum every two samples. */
	cap = n / 2 + 1;
	if ((m = rail_calloc(cap, sizeof *m)) == NULL ||
	    (l = rail_calloc(cap, sizeof *l)) == NULL ||
	    (r = rail_calloc(cap, sizeof *r)) == NULL) {
		free(m);
		free(l);
		return -1;
	}
	for (i = 1; i + 1 < n; i++) {
		if (!(x[i - 1] < x[i]))
			continue;
		/* Walk over a plateau; it must end lower, before the end. */
		ahead = i + 1;
		while (ahead < n - 1 && x[ahead] == x[i])
			ahead++;
		if (x[ahead] < x[i]) {
			l[k] = i;
			r[k] = ahead - 1;
			m[k] = (i + ahead - 1) / 2;
			k++;
			i = ahead;	/* the loop's i++ steps past it */
		}
	}
	*count = k;
	if (mid != NULL)
		*mid = m;
	else
		free(m);
	if (left != NULL)
		*left = l;
	else
		free(l);
	if (right != NULL)
		*right = r;
	else
		free(r);
	return 0;
}

struct prio {
	double p;
	size_t k;
};

/* Ascending priority; equal ones in index order (a stable sort). */
static int
prio_cmp(const void *a, const void *b)
{
	const struct prio *x = a, *y = b;

	if (x->p < y->p)
		return -1;
	if (x->p > y->p)
		return 1;
	return x->k < y->k ? -1 : x->k > y->k;
}

int
rail_select_by_distance(const size_t *peaks, const double *priority,
    size_t count, double distance, unsigned char *keep)
{
	struct prio *order;
	size_t i, j, k, d;

	for (i = 0; i < count; i++)
		keep[i] = 1;
	if (!(distance >= 1) || count == 0)
		return 0;
	if (!(distance < 1e15))
		return rail_fail("distance %g samples is too large", distance);
	d = (size_t)ceil(distance);
	if ((order = rail_calloc(count, sizeof *order)) == NULL)
		return -1;
	for (i = 0; i < count; i++) {
		order[i].p = priority[i];
		order[i].k = i;
	}
	qsort(order, count, sizeof *order, prio_cmp);
	for (i = count; i-- > 0;) {
		j = order[i].k;
		if (!keep[j])
			continue;
		for (k = j; k-- > 0 && peaks[j] - peaks[k] < d;)
			keep[k] = 0;
		for (k = j + 1; k < count && peaks[k] - peaks[j] < d; k++)
			keep[k] = 0;
	}
	free(order);
	return 0;
}

int
rail_peak_prominences(const double *x, size_t n, const size_t *peaks,
    size_t count, double wlen, double *prominence, size_t *left_base,
    size_t *right_base)
{
	size_t p, i, lo, hi, half = 0, peak;
	double lmin, rmin;
	int windowed = 0;

	if (wlen != 0) {
		if (!(wlen > 1))
			return rail_fail("window length %g samples: must exceed 1",
			    wlen);
		if (wlen < 1e15) {
			half = (size_t)ceil(wlen) / 2;
			windowed = 1;
		}
	}
	for (p = 0; p < count; p++) {
		peak = peaks[p];
		if (peak >= n)
			return rail_fail("peak %zu is not an index of %zu samples",
			    peak, n);
		lo = 0;
		hi = n - 1;
		if (windowed) {
			lo = peak > half ? peak - half : 0;
			hi = peak + half < hi ? peak + half : hi;
		}
		/* The lowest point on each side before the curve rises above
		 * the peak (or the window ends). */
		lmin = x[peak];
		left_base[p] = peak;
		for (i = peak; x[i] <= x[peak]; i--) {
			if (x[i] < lmin) {
				lmin = x[i];
				left_base[p] = i;
			}
			if (i == lo)
				break;
		}
		rmin = x[peak];
		right_base[p] = peak;
		for (i = peak; i <= hi && x[i] <= x[peak]; i++)
			if (x[i] < rmin) {
				rmin = x[i];
				right_base[p] = i;
			}
		prominence[p] = x[peak] - (lmin > rmin ? lmin : rmin);
	}
	return 0;
}

int
rail_peak_widths(const double *x, size_t n, const size_t *peaks,
    size_t count, double rel_height, const double *prominence,
    const size_t *left_base, const size_t *right_base, double *width,
    double *width_height, double *left_ip, double *right_ip)
{
	size_t p, i, lo, hi, peak;
	double h, l, r;

	if (!(rel_height >= 0))
		return rail_fail("relative height %g: must be at least 0",
		    rel_height);
	for (p = 0; p < count; p++) {
		peak = peaks[p];
		lo = left_base[p];
		hi = right_base[p];
		if (!(lo <= peak && peak <= hi && hi < n))
			return rail_fail("bases %zu, %zu do not surround peak "
			    "%zu", lo, hi, peak);
		h = x[peak] - prominence[p] * rel_height;
		/* Step outwards while the curve stays above h, then place the
		 * crossing between the last two samples. */
		for (i = peak; lo < i && h < x[i]; i--)
			;
		l = (double)i;
		if (x[i] < h)
			l += (h - x[i]) / (x[i + 1] - x[i]);
		for (i = peak; i < hi && h < x[i]; i++)
			;
		r = (double)i;
		if (x[i] < h)
			r -= (h - x[i]) / (x[i - 1] - x[i]);
		width[p] = r - l;
		width_height[p] = h;
		left_ip[p] = l;
		right_ip[p] = r;
	}
	return 0;
}

int
rail_interval_holds(const rail_interval *r, double v)
{
	if (r->has_lo && !(r->lo <= v))
		return 0;
	if (r->has_hi && !(v <= r->hi))
		return 0;
	return 1;
}

static int
interval_given(const rail_interval *r)
{
	return r->has_lo || r->has_hi;
}

/* The working set of rail_find_peaks: one entry per peak still kept. */
struct cands {
	size_t *mid, *left, *right, *lb, *rb;
	double *prom, *w, *wh, *lip, *rip;
	size_t m;
};

/* Keep the entries k with keep[k], in order, in every array allocated. */
static void
compact(struct cands *c, const unsigned char *keep)
{
	size_t i, k;

	for (i = k = 0; i < c->m; i++) {
		if (!keep[i])
			continue;
		c->mid[k] = c->mid[i];
		c->left[k] = c->left[i];
		c->right[k] = c->right[i];
		if (c->prom != NULL) {
			c->prom[k] = c->prom[i];
			c->lb[k] = c->lb[i];
			c->rb[k] = c->rb[i];
		}
		if (c->w != NULL) {
			c->w[k] = c->w[i];
			c->wh[k] = c->wh[i];
			c->lip[k] = c->lip[i];
			c->rip[k] = c->rip[i];
		}
		k++;
	}
	c->m = k;
}

int
rail_find_peaks(const double *x, size_t n, const rail_find_opts *o,
    rail_peak **out, size_t *count)
{
	struct cands c;
	double *pri = NULL, lt, rt;
	unsigned char *keep = NULL;
	rail_peak *pk = NULL;
	size_t m, i;
	int rc = -1;

	*out = NULL;
	*count = 0;
	memset(&c, 0, sizeof c);
	if (rail_local_maxima(x, n, &c.mid, &c.left, &c.right, &m) < 0)
		return -1;
	c.m = m;
	if (m == 0) {
		rc = 0;
		goto out;
	}
	if ((pri = rail_calloc(m, sizeof *pri)) == NULL ||
	    (keep = rail_calloc(m, 1)) == NULL ||
	    (c.prom = rail_calloc(m, sizeof *c.prom)) == NULL ||
	    (c.lb = rail_calloc(m, sizeof *c.lb)) == NULL ||
	    (c.rb = rail_calloc(m, sizeof *c.rb)) == NULL ||
	    (c.w = rail_calloc(m, sizeof *c.w)) == NULL ||
	    (c.wh = rail_calloc(m, sizeof *c.wh)) == NULL ||
	    (c.lip = rail_calloc(m, sizeof *c.lip)) == NULL ||
	    (c.rip = rail_calloc(m, sizeof *c.rip)) == NULL)
		goto out;
	/* Plateau size, height and threshold: conditions on each peak by
	 * itself.  The threshold is measured at the peak's (middle) sample,
	 * so a plateau's is 0, as in scipy. */
	for (i = 0; i < c.m; i++) {
		size_t k = c.mid[i];

		keep[i] = rail_interval_holds(&o->plateau,
		    (double)(c.right[i] - c.left[i] + 1)) &&
		    rail_interval_holds(&o->height, x[k]);
		if (keep[i] && interval_given(&o->threshold)) {
			lt = x[k] - x[k - 1];
			rt = x[k] - x[k + 1];
			if (o->threshold.has_lo &&
			    !(o->threshold.lo <= fmin(lt, rt)))
				keep[i] = 0;
			if (o->threshold.has_hi &&
			    !(fmax(lt, rt) <= o->threshold.hi))
				keep[i] = 0;
		}
	}
	compact(&c, keep);
	for (i = 0; i < c.m; i++)
		pri[i] = x[c.mid[i]];
	if (rail_select_by_distance(c.mid, pri, c.m, o->distance, keep) < 0)
		goto out;
	compact(&c, keep);
	if (rail_peak_prominences(x, n, c.mid, c.m, o->wlen, c.prom, c.lb,
	    c.rb) < 0)
		goto out;
	for (i = 0; i < c.m; i++)
		keep[i] = o->min_prominence <= c.prom[i];
	compact(&c, keep);
	if (rail_peak_widths(x, n, c.mid, c.m, o->rel_height, c.prom, c.lb,
	    c.rb, c.w, c.wh, c.lip, c.rip) < 0)
		goto out;
	for (i = 0; i < c.m; i++)
		keep[i] = (unsigned char)rail_interval_holds(&o->width, c.w[i]);
	compact(&c, keep);
	if (c.m == 0) {
		rc = 0;
		goto out;
	}
	if ((pk = rail_calloc(c.m, sizeof *pk)) == NULL)
		goto out;
	for (i = 0; i < c.m; i++) {
		pk[i].index = c.mid[i];
		pk[i].left_edge = c.left[i];
		pk[i].right_edge = c.right[i];
		pk[i].prominence = c.prom[i];
		pk[i].left_base = c.lb[i];
		pk[i].right_base = c.rb[i];
		pk[i].width = c.w[i];
		pk[i].width_height = c.wh[i];
		pk[i].left_ip = c.lip[i];
		pk[i].right_ip = c.rip[i];
	}
	*out = pk;
	pk = NULL;
	*count = c.m;
	rc = 0;
out:
	free(c.mid);
	free(c.left);
	free(c.right);
	free(c.lb);
	free(c.rb);
	free(c.prom);
	free(c.w);
	free(c.wh);
	free(c.lip);
	free(c.rip);
	free(pri);
	free(keep);
	free(pk);
	return rc;
}

double
rail_peak_parabolic(const double *y, size_t n, size_t k)
{
	double a, b, c, den, d;

	if (k == 0 || k + 1 >= n)
		return 0;
	a = y[k - 1];
	b = y[k];
	c = y[k + 1];
	if (!isfinite(a) || !isfinite(b) || !isfinite(c))
		return 0;
	den = a - 2 * b + c;
	if (!(den < 0))
		return 0;
	d = 0.5 * (a - c) / den;
	if (d > 0.5)
		d = 0.5;
	if (d < -0.5)
		d = -0.5;
	return d;
}

void
rail_find_opts_init(rail_find_opts *o)
{
	memset(o, 0, sizeof *o);
	o->min_prominence = -INFINITY;
	o->rel_height = 0.5;
}

void
rail_peaks_opts_init(rail_peaks_opts *o)
{
	memset(o, 0, sizeof *o);
	o->band_lo = 400;
	o->band_hi = 1000;
	o->min_prominence_db = 3;
	o->rel_height = 0.5;
}

/* "LO:HI" with an empty side for a bound not given. */
static int
set_interval(rail_block *b, const char *key, const rail_interval *r)
{
	char lo[40] = "", hi[40] = "";

	if (!interval_given(r))
		return 0;
	if (r->has_lo)
		rail_format_double(lo, sizeof lo, r->lo);
	if (r->has_hi)
		rail_format_double(hi, sizeof hi, r->hi);
	return rail_block_setf(b, key, "%s:%s", lo, hi);
}

struct cand {
	size_t i;	/* into the peaks found */
	double prom;
};

/* Most prominent first; equal prominences in frequency order. */
static int
cand_cmp(const void *a, const void *b)
{
	const struct cand *x = a, *y = b;

	if (x->prom > y->prom)
		return -1;
	if (x->prom < y->prom)
		return 1;
	return x->i < y->i ? -1 : x->i > y->i;
}

static int
size_cmp(const void *a, const void *b)
{
	size_t x = ((const struct cand *)a)->i, y = ((const struct cand *)b)->i;

	return x < y ? -1 : x > y;
}

/* The bin spacing: fs_hz / nfft when the metadata has both, else the
 * spacing of the frequency column, which must be uniform either way. */
static int
psd_df(const rail_block *psd, const double *f, size_t n, double *df)
{
	double fs, nfft, d;
	size_t i;

	if (n < 2)
		return rail_fail("%zu frequencies: too few for peaks", n);
	d = (f[n - 1] - f[0]) / (double)(n - 1);
	if (rail_block_get(psd, "fs_hz") != NULL &&
	    rail_block_get(psd, "nfft") != NULL) {
		if (rail_block_get_double(psd, "fs_hz", &fs) < 0 ||
		    rail_block_get_double(psd, "nfft", &nfft) < 0)
			return -1;
		if (!(fs > 0) || !(nfft >= 1))
			return rail_fail("fs_hz %g and nfft %g: not a sampling",
			    fs, nfft);
		d = fs / nfft;
	}
	if (!(d > 0) || !isfinite(d))
		return rail_fail("freq_hz does not increase");
	for (i = 0; i < n; i++)
		if (!(fabs(f[i] - (f[0] + (double)i * d)) <= 1e-6 * d))
			return rail_fail("freq_hz is not a uniform grid of %.17g Hz"
			    " (row %zu: %.17g Hz)", d, i + 1, f[i]);
	*df = d;
	return 0;
}

/* The psd column keeps the unit of the psd it came from. */
static int
add_columns(rail_block *b, const char *punit)
{
	static const char *cols[][2] = {
		{ "freq_hz", "Hz" }, { "bin", "1" }, { "psd", NULL },
		{ "level_db", "dB" }, { "prominence_db", "dB" },
		{ "width_hz", "Hz" }, { "significant", "1" },
		{ "left_base_hz", "Hz" }, { "right_base_hz", "Hz" },
		{ "width_height_db", "dB" }, { "left_ips_hz", "Hz" },
		{ "right_ips_hz", "Hz" },
	};
	size_t j;

	for (j = 0; j < sizeof cols / sizeof cols[0]; j++)
		if (rail_block_add_column(b, cols[j][0],
		    cols[j][1] ? cols[j][1] : punit ? punit : "") < 0)
			return -1;
	return 0;
}

rail_block *
rail_peaks_block(const rail_block *psd, const rail_peaks_opts *o)
{
	rail_block *b = NULL;
	const double *f, *p, *plo = NULL, *phi = NULL;
	double *y = NULL, df = 0, row[12], sig, bhi;
	long jf, jp, jlo, jhi;
	size_t n, i, m = 0, nc = 0;
	rail_peak *pk = NULL;
	struct cand *c = NULL;
	rail_find_opts fo;

	/* A frequency, PSD or bound that cannot be one is a data error: no
	 * peak is reported from a block that has one. */
	if (rail_psd_check(psd) < 0)
		return NULL;
	jf = rail_block_find_column(psd, "freq_hz");
	jp = rail_block_find_column(psd, "psd");
	jlo = rail_block_find_column(psd, "psd_lo");
	jhi = rail_block_find_column(psd, "psd_hi");
	n = rail_block_nrows(psd);
	f = rail_block_column(psd, (size_t)jf);
	p = rail_block_column(psd, (size_t)jp);
	if (jlo >= 0 && jhi >= 0) {
		plo = rail_block_column(psd, (size_t)jlo);
		phi = rail_block_column(psd, (size_t)jhi);
	}
	if (psd_df(psd, f, n, &df) < 0)
		return NULL;
	if ((y = rail_calloc(n, sizeof *y)) == NULL)
		return NULL;
	for (i = 0; i < n; i++)
		y[i] = 10 * log10(p[i]);
	rail_find_opts_init(&fo);
	fo.min_prominence = o->min_prominence_db;
	fo.wlen = o->wlen_hz > 0 ? o->wlen_hz / df : 0;
	fo.distance = o->distance_hz > 0 ? o->distance_hz / df : 0;
	fo.rel_height = o->rel_height;
	fo.height = o->height_db;
	fo.threshold = o->threshold_db;
	fo.plateau = o->plateau_bins;
	/* The width condition is on the width in bins, as scipy sees it. */
	fo.width = o->width_hz;
	fo.width.lo /= df;
	fo.width.hi /= df;
	if (fo.wlen != 0 && !(fo.wlen > 1)) {
		rail_fail("--wlen %g Hz is not more than one bin (%.6g Hz)",
		    o->wlen_hz, df);
		goto fail;
	}
	if (rail_find_peaks(y, n, &fo, &pk, &m) < 0)
		goto fail;
	/* Keep the peaks whose bin lies in the band, then the most
	 * prominent --max of them, reported in frequency order. */
	if (m > 0 && (c = rail_calloc(m, sizeof *c)) == NULL)
		goto fail;
	for (i = 0; i < m; i++)
		if (f[pk[i].index] >= o->band_lo && f[pk[i].index] <= o->band_hi) {
			c[nc].i = i;
			c[nc].prom = pk[i].prominence;
			nc++;
		}
	if (o->max_peaks > 0 && nc > o->max_peaks) {
		qsort(c, nc, sizeof *c, cand_cmp);
		nc = o->max_peaks;
		qsort(c, nc, sizeof *c, size_cmp);
	}
	if ((b = rail_block_new("peaks", rail_block_record(psd))) == NULL ||
	    rail_block_inherit(b, psd) < 0 ||
	    rail_block_set_double(b, "band_lo_hz", o->band_lo) < 0 ||
	    rail_block_set_double(b, "band_hi_hz", o->band_hi) < 0 ||
	    rail_block_set_double(b, "min_prominence_db",
	    o->min_prominence_db) < 0 ||
	    rail_block_set_double(b, "wlen_hz", o->wlen_hz) < 0 ||
	    rail_block_set_double(b, "distance_hz", o->distance_hz) < 0 ||
	    rail_block_setf(b, "max_peaks", "%zu", o->max_peaks) < 0 ||
	    rail_block_set_double(b, "rel_height", o->rel_height) < 0 ||
	    set_interval(b, "height_db", &o->height_db) < 0 ||
	    set_interval(b, "threshold_db", &o->threshold_db) < 0 ||
	    set_interval(b, "plateau_size", &o->plateau_bins) < 0 ||
	    set_interval(b, "width_hz", &o->width_hz) < 0 ||
	    rail_block_set_double(b, "df_hz", df) < 0 ||
	    rail_block_set(b, "interpolation", "parabolic-db") < 0 ||
	    rail_block_setf(b, "n_peaks", "%zu", nc) < 0 ||
	    add_columns(b, rail_block_column_unit(psd, (size_t)jp)) < 0)
		goto fail;
	if (rail_block_reserve(b, nc) < 0)
		goto fail;
	for (i = 0; i < nc; i++) {
		const rail_peak *q = &pk[c[i].i];
		size_t k = q->index;

		sig = NAN;
		if (plo != NULL) {
			bhi = phi[q->left_base] > phi[q->right_base] ?
			    phi[q->left_base] : phi[q->right_base];
			if (!isnan(plo[k]) && !isnan(bhi))
				sig = plo[k] > bhi ? 1 : 0;
		}
		row[0] = f[k] + rail_peak_parabolic(y, n, k) * df;
		row[1] = (double)k;
		row[2] = p[k];
		row[3] = y[k];
		row[4] = q->prominence;
		row[5] = q->width * df;
		row[6] = sig;
		row[7] = f[q->left_base];
		row[8] = f[q->right_base];
		row[9] = q->width_height;
		/* The interpolated positions, in Hz on the bin grid. */
		row[10] = f[0] + q->left_ip * df;
		row[11] = f[0] + q->right_ip * df;
		if (rail_block_append_row(b, row) < 0)
			goto fail;
	}
	free(y);
	free(pk);
	free(c);
	return b;
fail:
	rail_block_free(b);
	free(y);
	free(pk);
	free(c);
	return NULL;
}

int
rail_peaks_check(const rail_block *b)
{
	static const double flag[] = { 0, 1 };
	static const rail_colrule rules[] = {
		{ "freq_hz", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
		    "a positive frequency" },
		{ "psd", 0, 0, DBL_MAX, NULL, 0, "a finite PSD of 0 or more" },
		{ "level_db", RAIL_COL_NEGINF, -DBL_MAX, DBL_MAX, NULL, 0,
		    "a level in dB (finite or -inf)" },
		{ "prominence_db", RAIL_COL_POSINF, 0, DBL_MAX, NULL, 0,
		    "a prominence of 0 dB or more" },
		{ "significant", RAIL_COL_NAN, 0, 0, flag, 2, "0, 1 or nan" },
	};

	return rail_block_check(b, rules, sizeof rules / sizeof rules[0]);
}
