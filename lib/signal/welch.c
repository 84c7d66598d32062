/*
 * Welch's method, streamed: a buffer of one segment collects samples; each
 * full segment is detrended, windowed and transformed by an FFTW r2c plan
 * owned by the accumulator, and its periodogram is added up (mean) or kept
 * (median).  The arithmetic follows scipy.signal.welch step by step so that
 * the two agree to round-off.
 */
#include "welch.h"

#include <float.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include "rail.h"
#include "window.h"

static const char *const detrend_names[] = { "none", "constant", "linear" };
static const char *const scaling_names[] = { "density", "spectrum" };
static const char *const average_names[] = { "mean", "median" };

#define NAMES(fn, v) \
const char *const * \
fn(size_t *n) \
{ \
	if (n != NULL) \
		*n = sizeof v / sizeof v[0]; \
	return v; \
}
NAMES(rail_detrend_names, detrend_names)
NAMES(rail_scaling_names, scaling_names)
NAMES(rail_average_names, average_names)

struct rail_welch {
	size_t nperseg, noverlap, step, nfft, nbins;
	double *win, sumw, sumw2;
	double *buf;		/* samples not yet consumed: [start, len) */
	size_t cap, start, len;
	double *in;		/* nfft, FFTW-aligned */
	fftw_complex *out;	/* nbins */
	fftw_plan plan;
	double *acc;		/* sum of |X|^2 per bin (mean) */
	double *keep;		/* nbins per segment (median) */
	size_t keepcap;		/* segments */
	size_t nseg;
	rail_detrend detrend;
	rail_scaling scaling;
	rail_average average;
	double fs;
	int done;
	int ready;		/* window, transform and sums are made */
	char *window_name;	/* the window to make, or NULL (given) */
	unsigned fftw_flags;
};

/* Samples held before the first segment, at first. */
#define FIRST_CAP 65536

void
rail_welch_opts_init(rail_welch_opts *o)
{
	memset(o, 0, sizeof *o);
	o->detrend = RAIL_DETREND_CONSTANT;
	o->scaling = RAIL_SCALING_DENSITY;
	o->average = RAIL_AVERAGE_MEAN;
}

rail_welch *
rail_welch_new(const rail_welch_opts *o)
{
	rail_welch *w;

	if (o->nperseg == 0) {
		rail_fail("nperseg must be positive");
		return NULL;
	}
	if (o->noverlap >= o->nperseg) {
		rail_fail("noverlap (%zu) must be less than nperseg (%zu)",
		    o->noverlap, o->nperseg);
		return NULL;
	}
	if (o->nfft < o->nperseg) {
		rail_fail("nfft (%zu) must be at least nperseg (%zu)", o->nfft,
		    o->nperseg);
		return NULL;
	}
	if (o->nfft > ((size_t)1 << 30)) {
		rail_fail("nfft %zu is too large", o->nfft);
		return NULL;
	}
	if ((w = rail_calloc(1, sizeof *w)) == NULL)
		return NULL;
	w->nperseg = o->nperseg;
	w->noverlap = o->noverlap;
	w->step = o->nperseg - o->noverlap;
	w->nfft = o->nfft;
	w->nbins = o->nfft / 2 + 1;
	w->detrend = o->detrend;
	w->scaling = o->scaling;
	w->average = o->average;
	w->fftw_flags = o->fftw_flags ? o->fftw_flags : FFTW_ESTIMATE;
	if (o->window == NULL) {
		if (o->window_name == NULL) {
			rail_fail("no window");
			rail_welch_free(w);
			return NULL;
		}
		if ((w->window_name = rail_strdup(o->window_name)) == NULL) {
			rail_welch_free(w);
			return NULL;
		}
	} else {
		if ((w->win = rail_malloc(w->nperseg * sizeof *w->win)) == NULL) {
			rail_welch_free(w);
			return NULL;
		}
		memcpy(w->win, o->window, w->nperseg * sizeof *w->win);
	}
	/* The segment buffer grows with the input up to its working size. */
	w->cap = w->nperseg + (w->nperseg > 32768 ? w->nperseg : 32768);
	if (w->cap > FIRST_CAP)
		w->cap = FIRST_CAP;
	if ((w->buf = rail_malloc(w->cap * sizeof *w->buf)) == NULL) {
		rail_welch_free(w);
		return NULL;
	}
	return w;
}

/*
 * What a segment needs, made when the first is complete: the window (when
 * given by name), its sums, the transform's buffers and plan.
 */
static int
make_ready(rail_welch *w)
{
	size_t i;

	if (w->win == NULL) {
		if ((w->win = rail_malloc(w->nperseg * sizeof *w->win)) == NULL)
			return -1;
		if (rail_window_fill(w->window_name, w->nperseg, w->win) < 0)
			return -1;
	}
	w->acc = rail_calloc(w->nbins, sizeof *w->acc);
	w->in = fftw_malloc(w->nfft * sizeof *w->in);
	w->out = fftw_malloc(w->nbins * sizeof *w->out);
	if (w->acc == NULL || w->in == NULL || w->out == NULL)
		return rail_fail("out of memory for nfft %zu", w->nfft);
	w->sumw = w->sumw2 = 0;
	for (i = 0; i < w->nperseg; i++) {
		w->sumw += w->win[i];
		w->sumw2 += w->win[i] * w->win[i];
	}
	w->plan = fftw_plan_dft_r2c_1d((int)w->nfft, w->in, w->out,
	    w->fftw_flags);
	if (w->plan == NULL)
		return rail_fail("FFTW cannot plan a transform of %zu points",
		    w->nfft);
	/* The zero padding stays: an out-of-place r2c preserves its input. */
	memset(w->in, 0, w->nfft * sizeof *w->in);
	w->ready = 1;
	return 0;
}

void
rail_welch_free(rail_welch *w)
{
	if (w == NULL)
		return;
	if (w->plan != NULL)
		fftw_destroy_plan(w->plan);
	fftw_free(w->in);
	fftw_free(w->out);
	free(w->win);
	free(w->buf);
	free(w->acc);
	free(w->keep);
	free(w->window_name);
	free(w);
}

/* Sum of x[0..n-1] in four running sums (no add-latency chain). */
static double
sum4(const double *x, size_t n)
{
	double a = 0, b = 0, c = 0, d = 0;
	size_t i;

	for (i = 0; i + 4 <= n; i += 4) {
		a += x[i];
		b += x[i + 1];
		c += x[i + 2];
		d += x[i + 3];
	}
	for (; i < n; i++)
		a += x[i];
	return (a + b) + (c + d);
}

/*
 * sum4 of two segments at once: the same sums for each, but twice the
 * independent adds in flight, since one sum4 waits on add latency.
 */
static void
sum4x2(const double *x, const double *y, size_t n, double *sx, double *sy)
{
	double a = 0, b = 0, c = 0, d = 0, e = 0, f = 0, g = 0, h = 0;
	size_t i;

	for (i = 0; i + 4 <= n; i += 4) {
		a += x[i];
		b += x[i + 1];
		c += x[i + 2];
		d += x[i + 3];
		e += y[i];
		f += y[i + 1];
		g += y[i + 2];
		h += y[i + 3];
	}
	for (; i < n; i++) {
		a += x[i];
		e += y[i];
	}
	*sx = (a + b) + (c + d);
	*sy = (e + f) + (g + h);
}

/*
 * The loops below do four (or two) independent lanes per step and keep
 * every lane's arithmetic exactly as the plain loop does it, so that a
 * compiler at -O2 packs them into vector instructions without changing a
 * bit of the result.
 */

/* out[i] = (x[i] - mean) * win[i] */
static void
taper(double *restrict out, const double *restrict x,
    const double *restrict win, double mean, size_t n)
{
	size_t i;

	for (i = 0; i + 4 <= n; i += 4) {
		out[i] = (x[i] - mean) * win[i];
		out[i + 1] = (x[i + 1] - mean) * win[i + 1];
		out[i + 2] = (x[i + 2] - mean) * win[i + 2];
		out[i + 3] = (x[i + 3] - mean) * win[i + 3];
	}
	for (; i < n; i++)
		out[i] = (x[i] - mean) * win[i];
}

/* out[i] = x[i] * win[i] */
static void
taper0(double *restrict out, const double *restrict x,
    const double *restrict win, size_t n)
{
	size_t i;

	for (i = 0; i + 4 <= n; i += 4) {
		out[i] = x[i] * win[i];
		out[i + 1] = x[i + 1] * win[i + 1];
		out[i + 2] = x[i + 2] * win[i + 2];
		out[i + 3] = x[i + 3] * win[i + 3];
	}
	for (; i < n; i++)
		out[i] = x[i] * win[i];
}

/* p[k] (add: p[k] +=) |X_k|^2 of n interleaved complex values. */
static void
power(double *restrict p, const double *restrict c, size_t n, int add)
{
	size_t k;

	if (add) {
		for (k = 0; k + 2 <= n; k += 2) {
			p[k] += c[2 * k] * c[2 * k] +
			    c[2 * k + 1] * c[2 * k + 1];
			p[k + 1] += c[2 * k + 2] * c[2 * k + 2] +
			    c[2 * k + 3] * c[2 * k + 3];
		}
		for (; k < n; k++)
			p[k] += c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
	} else {
		for (k = 0; k + 2 <= n; k += 2) {
			p[k] = c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
			p[k + 1] = c[2 * k + 2] * c[2 * k + 2] +
			    c[2 * k + 3] * c[2 * k + 3];
		}
		for (; k < n; k++)
			p[k] = c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
	}
}

/* One segment x whose mean (when detrended) is mean. */
static int
segment(rail_welch *w, const double *x, double mean)
{
	const double *win = w->win;
	double *in = w->in, *row;
	size_t i, n = w->nperseg;
	double slope = 0, c, sxy, sxx;

	if (w->detrend == RAIL_DETREND_LINEAR) {
		/* Least-squares line through the segment, in centred time. */
		c = ((double)n - 1) / 2;
		sxy = sxx = 0;
		for (i = 0; i < n; i++) {
			sxy += ((double)i - c) * x[i];
			sxx += ((double)i - c) * ((double)i - c);
		}
		slope = sxx > 0 ? sxy / sxx : 0;
		for (i = 0; i < n; i++)
			in[i] = (x[i] - mean - slope * ((double)i - c)) * win[i];
	} else if (w->detrend == RAIL_DETREND_CONSTANT)
		taper(in, x, win, mean, n);
	else
		taper0(in, x, win, n);
	fftw_execute(w->plan);
	if (w->average == RAIL_AVERAGE_MEDIAN) {
		if (w->nseg == w->keepcap) {
			size_t cap = w->keepcap ? 2 * w->keepcap : 64;
			double *k;

			if (cap > SIZE_MAX / sizeof *k / w->nbins)
				return rail_fail("too many segments for the median");
			k = rail_realloc(w->keep, cap * w->nbins * sizeof *k);
			if (k == NULL)
				return -1;
			w->keep = k;
			w->keepcap = cap;
		}
		row = w->keep + w->nseg * w->nbins;
		power(row, (const double *)w->out, w->nbins, 0);
	} else
		power(w->acc, (const double *)w->out, w->nbins, 1);
	w->nseg++;
	return 0;
}

double *
rail_welch_space(rail_welch *w, size_t want)
{
	size_t tail = w->len - w->start, cap, full;
	double *b;

	if (w->cap - w->len >= want)
		return w->buf + w->len;
	/* Move what is left of the input (less than a segment) to the front. */
	if (w->start > 0) {
		memmove(w->buf, w->buf + w->start, tail * sizeof *w->buf);
		w->len = tail;
		w->start = 0;
	}
	if (w->cap - w->len < want) {
		if (want > SIZE_MAX / sizeof *b / 2 - tail) {
			rail_fail("block of %zu samples is too large", want);
			return NULL;
		}
		/* Doubling, up to the working size (or what is asked). */
		full = w->nperseg + (w->nperseg > 32768 ? w->nperseg : 32768);
		cap = 2 * w->cap < full ? 2 * w->cap : full;
		if (cap < tail + want)
			cap = tail + want;
		if ((b = rail_realloc(w->buf, cap * sizeof *b)) == NULL)
			return NULL;
		w->buf = b;
		w->cap = cap;
	}
	return w->buf + w->len;
}

int
rail_welch_commit(rail_welch *w, size_t n)
{
	const double *x;
	double s[2] = { 0, 0 }, len = (double)w->nperseg;

	w->len += n;
	if (!w->ready && w->len - w->start >= w->nperseg && make_ready(w) < 0)
		return -1;
	while (w->len - w->start >= w->nperseg) {
		x = w->buf + w->start;
		if (w->len - w->start >= w->nperseg + w->step) {
			/* Two segments are here: their means together. */
			if (w->detrend != RAIL_DETREND_NONE)
				sum4x2(x, x + w->step, w->nperseg, &s[0], &s[1]);
			if (segment(w, x, s[0] / len) < 0 ||
			    segment(w, x + w->step, s[1] / len) < 0)
				return -1;
			w->start += 2 * w->step;
			continue;
		}
		if (w->detrend != RAIL_DETREND_NONE)
			s[0] = sum4(x, w->nperseg);
		if (segment(w, x, s[0] / len) < 0)
			return -1;
		w->start += w->step;
	}
	return 0;
}

int
rail_welch_feed(rail_welch *w, const double *x, size_t n)
{
	size_t take;
	double *to;

	while (n > 0) {
		take = w->cap - w->len;
		if (take == 0)
			take = w->cap - (w->len - w->start);
		if (take > n)
			take = n;
		if ((to = rail_welch_space(w, take)) == NULL)
			return -1;
		memcpy(to, x, take * sizeof *x);
		if (rail_welch_commit(w, take) < 0)
			return -1;
		x += take;
		n -= take;
	}
	return 0;
}

size_t
rail_welch_nsegments(const rail_welch *w)
{
	return w->nseg;
}

size_t
rail_welch_nbins(const rail_welch *w)
{
	return w->nbins;
}

double
rail_median_bias(size_t n)
{
	double b = 1;
	size_t i;

	/* Allen et al. (FINDCHIRP), App. B, as scipy's _median_bias. */
	for (i = 1; i <= (n - 1) / 2 && n > 0; i++)
		b += 1.0 / (2.0 * (double)i + 1) - 1.0 / (2.0 * (double)i);
	return b;
}

/* The k-th smallest of v[0..n-1] (0-based), by Wirth's selection; v is
 * reordered so that v[i] <= v[k] for every i < k. */
static double
select_kth(double *v, size_t n, size_t k)
{
	long l = 0, m = (long)n - 1, i, j, kk = (long)k;
	double x, t;

	while (l < m) {
		x = v[kk];
		i = l;
		j = m;
		do {
			while (v[i] < x)
				i++;
			while (x < v[j])
				j--;
			if (i <= j) {
				t = v[i];
				v[i] = v[j];
				v[j] = t;
				i++;
				j--;
			}
		} while (i <= j);
		if (j < kk)
			l = i;
		if (kk < i)
			m = j;
	}
	return v[kk];
}

static double
median(double *v, size_t n)
{
	double a, b;
	size_t i;

	if (n % 2)
		return select_kth(v, n, n / 2);
	a = select_kth(v, n, n / 2);
	/* After selection everything below n/2 is <= a: take its maximum. */
	b = v[0];
	for (i = 1; i < n / 2; i++)
		if (v[i] > b)
			b = v[i];
	return (a + b) / 2;
}

int
rail_welch_result(rail_welch *w, double fs, double *freq, double *psd)
{
	double scale, val, *col;
	size_t k, s;

	if (w->nseg == 0)
		return rail_fail("shorter than one segment (nperseg %zu)",
		    w->nperseg);
	if (!(fs > 0) || !isfinite(fs))
		return rail_fail("bad sample rate %g", fs);
	w->fs = fs;
	if (w->scaling == RAIL_SCALING_DENSITY)
		scale = 1.0 / (fs * w->sumw2);
	else
		scale = 1.0 / (w->sumw * w->sumw);
	/* rfftfreq: k / (nfft * d) with d = 1 / fs. */
	val = 1.0 / ((double)w->nfft * (1.0 / fs));
	for (k = 0; k < w->nbins; k++)
		freq[k] = (double)k * val;
	if (w->average == RAIL_AVERAGE_MEDIAN) {
		if ((col = rail_malloc(w->nseg * sizeof *col)) == NULL)
			return -1;
		for (k = 0; k < w->nbins; k++) {
			for (s = 0; s < w->nseg; s++)
				col[s] = w->keep[s * w->nbins + k] * scale;
			psd[k] = median(col, w->nseg);
		}
		free(col);
	} else {
		for (k = 0; k < w->nbins; k++)
			psd[k] = w->acc[k] * scale;
	}
	/* One-sided: double all but DC and, for even nfft, Nyquist. */
	for (k = 1; k < w->nbins; k++)
		if (w->nfft % 2 == 1 || k < w->nbins - 1)
			psd[k] *= 2;
	if (w->average == RAIL_AVERAGE_MEDIAN) {
		if (w->nseg > 1) {
			val = rail_median_bias(w->nseg);
			for (k = 0; k < w->nbins; k++)
				psd[k] /= val;
		}
	} else {
		for (k = 0; k < w->nbins; k++)
			psd[k] /= (double)w->nseg;
	}
	w->done = 1;
	return 0;
}

int
rail_welch_check(const double *psd, size_t n, double amplitude)
{
	size_t k;

	if (amplitude > RAIL_WELCH_MAX_AMPLITUDE)
		return rail_fail("samples of up to %.3g are too large: their "
		    "squares overflow doubles; give them in a larger unit "
		    "(--scale)", amplitude);
	if (amplitude > 0 && amplitude < RAIL_WELCH_MIN_AMPLITUDE)
		return rail_fail("samples of at most %.3g are too small: their "
		    "squares underflow and the PSD would lose its digits; give "
		    "them in a smaller unit (--scale)", amplitude);
	for (k = 0; k < n; k++) {
		if (!isfinite(psd[k]))
			return rail_fail("the PSD is %s at bin %zu (samples of "
			    "up to %.3g)", isnan(psd[k]) ? "NaN" : "infinite",
			    k, amplitude);
		if (psd[k] != 0 && fabs(psd[k]) < DBL_MIN)
			return rail_fail("the PSD underflows at bin %zu (%.3g): "
			    "samples of at most %.3g are too small; give them "
			    "in a smaller unit (--scale)", k, psd[k], amplitude);
	}
	return 0;
}

double
rail_welch_enbw(const rail_welch *w, double fs)
{
	if (!w->ready)
		return NAN;
	return fs * w->sumw2 / (w->sumw * w->sumw);
}

/*
 * Percival and Walden (1993), Spectral Analysis for Physical Applications,
 * Eq. (292b): nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m/K) rho(m)^2), with
 * rho(m) = sum_t h_t h_{t+mS} / sum_t h_t^2 the window's overlap
 * correlation at a shift of m segment steps S.
 */
double
rail_welch_edof(const double *win, size_t nperseg, size_t noverlap,
    size_t nseg)
{
	size_t step = nperseg - noverlap, m, t;
	double s2 = 0, r, sum = 0, K = (double)nseg;

	if (nseg == 0)
		return 0;
	for (t = 0; t < nperseg; t++)
		s2 += win[t] * win[t];
	for (m = 1; m < nseg && m * step < nperseg; m++) {
		r = 0;
		for (t = 0; t + m * step < nperseg; t++)
			r += win[t] * win[t + m * step];
		r /= s2;
		sum += (1 - (double)m / K) * r * r;
	}
	return 2 * K / (1 + 2 * sum);
}

double
rail_welch_dof(const rail_welch *w)
{
	double nu;

	if (!w->ready)
		return NAN;
	nu = rail_welch_edof(w->win, w->nperseg, w->noverlap, w->nseg);

	/*
	 * The median of K exponential periodograms has the variance of a
	 * mean of K (ln 2)^2 of them (asymptotic variance of a sample median,
	 * 1 / (4 K f(m)^2), after scipy's bias correction).
	 */
	if (w->average == RAIL_AVERAGE_MEDIAN && w->nseg > 1)
		nu *= M_LN2 * M_LN2;
	return nu;
}

int
rail_welch_interval(const rail_welch *w, double p, const double *psd,
    double *lo, double *hi)
{
	double nu, a, qlo[2], qhi[2], n2[2];
	size_t k;
	int h;

	if (!(p > 0 && p < 1))
		return rail_fail("confidence %g is not between 0 and 1", p);
	nu = rail_welch_dof(w);
	if (!(nu > 0))
		return rail_fail("no degrees of freedom");
	a = 1 - p;
	n2[0] = nu;
	n2[1] = nu / 2;	/* DC and Nyquist: a real coefficient, chi2(1) */
	for (h = 0; h < 2; h++) {
		qlo[h] = rail_chi2_quantile(a / 2, n2[h]);
		qhi[h] = rail_chi2_quantile(1 - a / 2, n2[h]);
	}
	for (k = 0; k < w->nbins; k++) {
		h = (k == 0 || (w->nfft % 2 == 0 && k == w->nbins - 1));
		lo[k] = n2[h] * psd[k] / qhi[h];
		hi[k] = n2[h] * psd[k] / qlo[h];
	}
	return 0;
}

/*
 * P(a, x) by its series when x < a + 1 and by the continued fraction of
 * Q(a, x) = 1 - P(a, x) otherwise (Lentz's method).
 */
double
rail_gamma_p(double a, double x)
{
	double lpre, sum, term, ap, b, c, d, h, an, del;
	int n;

	if (x <= 0)
		return 0;
	if (isinf(x))
		return 1;
	lpre = -x + a * log(x) - lgamma(a);
	if (x < a + 1) {
		ap = a;
		sum = term = 1 / a;
		for (n = 0; n < 100000; n++) {
			ap += 1;
			term *= x / ap;
			sum += term;
			if (fabs(term) < fabs(sum) * 1e-17)
				break;
		}
		return sum * exp(lpre);
	}
	b = x + 1 - a;
	c = 1 / DBL_MIN;
	d = 1 / b;
	h = d;
	for (n = 1; n < 100000; n++) {
		an = -n * (n - a);
		b += 2;
		d = an * d + b;
		if (fabs(d) < DBL_MIN)
			d = DBL_MIN;
		c = b + an / c;
		if (fabs(c) < DBL_MIN)
			c = DBL_MIN;
		d = 1 / d;
		del = d * c;
		h *= del;
		if (fabs(del - 1) < 1e-17)
			break;
	}
	return 1 - exp(lpre) * h;
}

/*
 * x = 2 P^-1(nu/2, p): a bracket grown until it holds the root, then
 * Newton steps on P(a, x) - p that fall back to bisection whenever they
 * leave the bracket.
 */
double
rail_chi2_quantile(double p, double nu)
{
	double a = nu / 2, lo = 0, hi = a > 1 ? a : 1, x, f, dens, nx;
	int i;

	if (!(nu > 0) || isnan(p) || p < 0 || p > 1)
		return NAN;
	if (p == 0)
		return 0;
	if (p == 1)
		return INFINITY;
	while (rail_gamma_p(a, hi) < p) {
		lo = hi;
		hi *= 2;
		if (hi > 1e300)
			return INFINITY;
	}
	x = (lo + hi) / 2;
	if (lo == 0) {
		/* Small quantiles: P(a, x) ~ x^a / Gamma(a + 1) near 0. */
		x = exp((log(p) + lgamma(a + 1)) / a);
		if (!(x > 0 && x < hi))
			x = hi / 2;
	}
	for (i = 0; i < 500; i++) {
		f = rail_gamma_p(a, x) - p;
		if (f == 0)
			break;
		if (f < 0)
			lo = x;
		else
			hi = x;
		dens = exp(-x + (a - 1) * log(x) - lgamma(a));
		nx = dens > 0 ? x - f / dens : NAN;
		if (!(nx > lo && nx < hi))
			nx = lo > 0 ? (lo + hi) / 2 : hi / 4;
		if (fabs(nx - x) <= 1e-15 * x) {
			x = nx;
			break;
		}
		x = nx;
	}
	return 2 * x;
}
