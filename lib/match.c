/*
 * Measured peaks against predicted interference frequencies (SPEC §5):
 * the tolerance, the pairing rule, the matches block and the campaign
 * summary.
 */
#include "match.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quantity.h"
#include "stream.h"

double
rail_tolerance_hz(const rail_tolerance *t, double df, double f)
{
	double a, b;

	if (t->abs_hz > 0)
		return t->abs_hz;
	if (t->rel > 0)
		return t->rel * fabs(f);
	a = df > 0 ? RAIL_TOL_BINS * df : 0;
	b = RAIL_TOL_REL * fabs(f);
	return a > b ? a : b;
}

int
rail_tolerance_parse(const char *s, rail_tolerance *t)
{
	char buf[64];
	size_t len;
	double v;

	t->abs_hz = t->rel = 0;
	if (s == NULL || (len = strlen(s)) == 0 || len >= sizeof buf)
		return rail_fail("'%s': expected HZ or PCT%%", s ? s : "");
	memcpy(buf, s, len + 1);
	if (buf[len - 1] == '%') {
		buf[len - 1] = '\0';
		if (rail_quantity_parse(buf, "1", &v) < 0)
			return -1;
		if (!(v > 0 && v < 100))
			return rail_fail("'%s': a percentage above 0 and below 100",
			    s);
		t->rel = v / 100;
		return 0;
	}
	if (rail_quantity_parse(buf, "Hz", &v) < 0)
		return -1;
	if (!(v > 0))
		return rail_fail("'%s': the tolerance must be positive", s);
	t->abs_hz = v;
	return 0;
}

void
rail_tolerance_format(const rail_tolerance *t, char *buf, size_t size)
{
	char num[RAIL_DTOA_SIZE];

	if (t->abs_hz > 0)
		snprintf(buf, size, "%s Hz",
		    rail_format_double(num, sizeof num, t->abs_hz));
	else if (t->rel > 0)
		snprintf(buf, size, "%s%%",
		    rail_format_double(num, sizeof num, 100 * t->rel));
	else
		snprintf(buf, size, "max(%g bins, %g%%)", RAIL_TOL_BINS,
		    100 * RAIL_TOL_REL);
}

/* Is candidate a better partner than the incumbent b for a peak at f? */
static int
better(const rail_prediction *a, const rail_prediction *b, double f)
{
	double da, db;

	/* railmatch(1): the nearest; at equal distance the stronger
	 * amplification, then the lower frequency. */
	da = fabs(a->freq_hz - f);
	db = fabs(b->freq_hz - f);
	if (da != db)
		return da < db;
	if (a->amplification != b->amplification)
		return a->amplification > b->amplification;
	return a->freq_hz < b->freq_hz;
}

int
rail_match_pair(const double *freq, size_t n, const rail_prediction *pred,
    size_t npred, const rail_tolerance *t, double df, long *match)
{
	size_t i, j;
	double tol;
	long best;

	for (i = 0; i < n; i++) {
		match[i] = -1;
		if (!isfinite(freq[i]))
			continue;
		tol = rail_tolerance_hz(t, df, freq[i]);
		best = -1;
		for (j = 0; j < npred; j++) {
			if (!(fabs(pred[j].freq_hz - freq[i]) <= tol))
				continue;
			if (best < 0 || better(&pred[j], &pred[best], freq[i]))
				best = (long)j;
		}
		match[i] = best;
	}
	return 0;
}

static int
pred_cmp(const void *a, const void *b)
{
	const rail_prediction *x = a, *y = b;

	if (x->freq_hz != y->freq_hz)
		return x->freq_hz < y->freq_hz ? -1 : 1;
	if (x->spacing_m != y->spacing_m)
		return x->spacing_m < y->spacing_m ? -1 : 1;
	return (x->order > y->order) - (x->order < y->order);
}

int
rail_match_spacings(const char *train, int all, double max_m, double **sp,
    size_t *n)
{
	rail_layout l;
	int rc;

	*sp = NULL;
	*n = 0;
	/* The layout's own messages name the file. */
	if (rail_layout_load(&l, train) < 0)
		return -1;
	rc = (all ? rail_layout_spacings : rail_layout_adjacent_spacings)(&l,
	    max_m, sp, n);
	rail_layout_free(&l);
	if (rc < 0)
		return rail_fail("%s: %s", train, rail_error());
	if (*n == 0) {
		free(*sp);
		*sp = NULL;
		return rail_fail("%s: no wheel spacing up to %g m", train, max_m);
	}
	return 0;
}

int
rail_predictions(const rail_params *p, double speed, const double *spacing,
    size_t nspacing, double flo, double fhi, double min_eta,
    rail_prediction **out, size_t *n)
{
	rail_prediction *all = NULL, *v, *q;
	size_t nall = 0, nv, s, i;

	*out = NULL;
	*n = 0;
	for (s = 0; s < nspacing; s++) {
		if (rail_predict(p, speed, spacing[s], flo, fhi, &v, &nv) < 0) {
			free(all);
			return rail_fail("spacing %g m: %s", spacing[s],
			    rail_error());
		}
		if (nv > 0 && (q = rail_realloc(all, (nall + nv) *
		    sizeof *all)) == NULL) {
			free(v);
			free(all);
			return -1;
		}
		if (nv > 0)
			all = q;
		for (i = 0; i < nv; i++)
			if (v[i].eta_r_mag >= min_eta)
				all[nall++] = v[i];
		free(v);
	}
	if (nall > 0)
		qsort(all, nall, sizeof *all, pred_cmp);
	else {
		free(all);
		all = NULL;
	}
	*out = all;
	*n = nall;
	return 0;
}

int
rail_match_predictions(const rail_params *p, double speed,
    const double *spacing, size_t nspacing, double lo, double hi,
    const rail_tolerance *t, double df, double min_eta,
    rail_prediction **out, size_t *n)
{
	double flo, fhi;

	*out = NULL;
	*n = 0;
	if (!(lo < hi))
		return rail_fail("band %g:%g Hz is empty", lo, hi);
	if (!(hi <= RAIL_PREDICT_MAX_HZ))
		return rail_fail("band %g:%g Hz: predictions go up to %g Hz",
		    lo, hi, RAIL_PREDICT_MAX_HZ);
	flo = lo - rail_tolerance_hz(t, df, lo);
	fhi = hi + rail_tolerance_hz(t, df, hi);
	if (flo < 0)
		flo = 0;
	if (fhi > RAIL_PREDICT_MAX_HZ)
		fhi = RAIL_PREDICT_MAX_HZ;
	return rail_predictions(p, speed, spacing, nspacing, flo, fhi,
	    min_eta, out, n);
}

static const char *match_cols[][2] = {
	{ "freq_hz", "Hz" }, { "pred_hz", "Hz" }, { "delta_hz", "Hz" },
	{ "order", "1" }, { "spacing_m", "m" }, { "eta_r_mag", "1" },
	{ "amplification", "1" }, { "prominence_db", "dB" },
	{ "wavelength_m", "m" }, { "level_db", "dB" }, { "significant", "1" },
};
#define NMATCHCOLS (sizeof match_cols / sizeof match_cols[0])

static const double *
column_or_null(const rail_block *b, const char *name)
{
	long j = rail_block_find_column(b, name);

	return j < 0 ? NULL : rail_block_column(b, (size_t)j);
}

rail_block *
rail_match_block(const rail_block *peaks, double speed,
    const rail_prediction *pred, size_t npred, const rail_tolerance *t,
    double df, long *match)
{
	rail_block *b = NULL;
	const double *f, *prom, *lev, *sig;
	double row[NMATCHCOLS];
	long *m = match;
	unsigned char *seen = NULL;
	size_t n, i, j, nmatched = 0;
	char key[32], tol[64], a[4][40];

	if ((f = column_or_null(peaks, "freq_hz")) == NULL) {
		rail_fail("table %s: no freq_hz column", rail_block_table(peaks));
		return NULL;
	}
	prom = column_or_null(peaks, "prominence_db");
	lev = column_or_null(peaks, "level_db");
	sig = column_or_null(peaks, "significant");
	n = rail_block_nrows(peaks);
	/* A peak is at a positive frequency: anything else is a data error,
	 * not a row with a nan wavelength. */
	for (i = 0; i < n; i++)
		if (!(f[i] > 0) || !isfinite(f[i])) {
			rail_fail("freq_hz is %g at row %zu: not a positive "
			    "frequency", f[i], i + 1);
			return NULL;
		}
	if (m == NULL && n > 0 && (m = rail_calloc(n, sizeof *m)) == NULL)
		return NULL;
	if (npred > 0 && (seen = rail_calloc(npred, 1)) == NULL)
		goto fail;
	if (rail_match_pair(f, n, pred, npred, t, df, m) < 0)
		goto fail;
	for (i = 0; i < n; i++)
		if (m[i] >= 0) {
			seen[m[i]] = 1;
			nmatched++;
		}
	rail_tolerance_format(t, tol, sizeof tol);
	if ((b = rail_block_new("matches", rail_block_record(peaks))) == NULL ||
	    rail_block_inherit(b, peaks) < 0 ||
	    rail_block_set_double(b, "speed_mps", speed) < 0 ||
	    rail_block_set(b, "tolerance", tol) < 0 ||
	    rail_block_setf(b, "n_predictions", "%zu", npred) < 0)
		goto fail;
	for (j = 0; j < npred; j++) {
		snprintf(key, sizeof key, "prediction_%zu", j + 1);
		if (rail_block_setf(b, key, "freq_hz=%s order=%d spacing_m=%s "
		    "eta_r_mag=%s amplification=%s observed=%d",
		    rail_format_double(a[0], sizeof a[0], pred[j].freq_hz),
		    pred[j].order,
		    rail_format_double(a[1], sizeof a[1], pred[j].spacing_m),
		    rail_format_double(a[2], sizeof a[2], pred[j].eta_r_mag),
		    rail_format_double(a[3], sizeof a[3], pred[j].amplification),
		    seen[j]) < 0)
			goto fail;
	}
	if (rail_block_setf(b, "n_matched", "%zu", nmatched) < 0)
		goto fail;
	for (j = 0; j < NMATCHCOLS; j++)
		if (rail_block_add_column(b, match_cols[j][0],
		    match_cols[j][1]) < 0)
			goto fail;
	if (rail_block_reserve(b, n) < 0)
		goto fail;
	for (i = 0; i < n; i++) {
		const rail_prediction *q = m[i] >= 0 ? &pred[m[i]] : NULL;

		row[0] = f[i];
		row[1] = q ? q->freq_hz : NAN;
		row[2] = q ? f[i] - q->freq_hz : NAN;
		row[3] = q ? q->order : NAN;
		row[4] = q ? q->spacing_m : NAN;
		row[5] = q ? q->eta_r_mag : NAN;
		row[6] = q ? q->amplification : NAN;
		row[7] = prom ? prom[i] : NAN;
		/* The rail wavelength such a peak wears in: V / f. */
		row[8] = speed / f[i];
		row[9] = lev ? lev[i] : NAN;
		row[10] = sig ? sig[i] : NAN;
		if (rail_block_append_row(b, row) < 0)
			goto fail;
	}
	if (m != match)
		free(m);
	free(seen);
	return b;
fail:
	if (m != match)
		free(m);
	free(seen);
	rail_block_free(b);
	return NULL;
}

/* ---- the campaign ---- */

/*
 * One prediction followed across records: a spacing and a frequency.  Not
 * its order n: the unwrapped phase that counts n passes close to a zero of
 * eta_r at low frequency (|eta_r| about 1e-3 near 140 Hz for the metro),
 * on one side or the other with the speed, so that one interference can be
 * n = 3 in one record and n = 4 in another.  Its frequency hardly moves
 * with speed (0.3 % from 10 to 100 m/s); the summary gives the order most
 * records gave it.
 */
#define NORD 4
struct ctrack {
	double spacing;
	size_t npred, nobs, last;	/* last: 1 + the last record */
	double sum_pred, sum_eta, sum_amp;
	double *freq, *prom;	/* nobs values */
	int ord[NORD];		/* the orders seen, and how often */
	size_t nord[NORD];
};

/* One unmatched peak. */
struct loose {
	double freq, prom, df;
	size_t record;
};

struct rail_campaign {
	rail_tolerance tol;
	size_t nrecords;
	struct ctrack *tr;
	size_t ntr, captr;
	struct loose *lo;
	size_t nlo, caplo;
	char *store;
};

rail_campaign *
rail_campaign_new(const rail_tolerance *t)
{
	rail_campaign *c = rail_calloc(1, sizeof *c);

	if (c != NULL)
		c->tol = *t;
	return c;
}

void
rail_campaign_free(rail_campaign *c)
{
	size_t i;

	if (c == NULL)
		return;
	for (i = 0; i < c->ntr; i++) {
		free(c->tr[i].freq);
		free(c->tr[i].prom);
	}
	free(c->tr);
	free(c->lo);
	free(c->store);
	free(c);
}

/* The track of a prediction of this record: the one of its spacing whose
 * mean frequency is nearest and within the tolerance, and not yet fed by
 * this record; else a new one. */
static struct ctrack *
find_track(rail_campaign *c, const rail_prediction *p, double df)
{
	struct ctrack *t, *best = NULL;
	double tol = rail_tolerance_hz(&c->tol, df, p->freq_hz), bd = INFINITY;
	size_t i;

	for (i = 0; i < c->ntr; i++) {
		double d;

		t = &c->tr[i];
		if (fabs(t->spacing - p->spacing_m) > 1e-3 ||
		    t->last == c->nrecords + 1)
			continue;
		d = fabs(t->sum_pred / (double)t->npred - p->freq_hz);
		if (d <= tol && d < bd) {
			bd = d;
			best = t;
		}
	}
	if (best != NULL)
		return best;
	if (c->ntr == c->captr) {
		size_t cap = c->captr ? 2 * c->captr : 16;

		if ((t = rail_realloc(c->tr, cap * sizeof *t)) == NULL)
			return NULL;
		c->tr = t;
		c->captr = cap;
	}
	t = &c->tr[c->ntr++];
	memset(t, 0, sizeof *t);
	t->spacing = p->spacing_m;
	return t;
}

static void
track_order(struct ctrack *t, int order)
{
	size_t i, least = 0;

	for (i = 0; i < NORD && t->nord[i] > 0; i++)
		if (t->ord[i] == order) {
			t->nord[i]++;
			return;
		}
	if (i == NORD) {
		/* More orders than slots (it does not happen): the rarest
		 * gives way. */
		for (i = 1; i < NORD; i++)
			if (t->nord[i] < t->nord[least])
				least = i;
		i = least;
	}
	t->ord[i] = order;
	t->nord[i] = 1;
}

/* The order most predictions of the track had; the lower on a tie. */
static int
track_mode(const struct ctrack *t)
{
	size_t i, b = 0;

	for (i = 1; i < NORD && t->nord[i] > 0; i++)
		if (t->nord[i] > t->nord[b] ||
		    (t->nord[i] == t->nord[b] && t->ord[i] < t->ord[b]))
			b = i;
	return t->ord[b];
}

int
rail_campaign_add(rail_campaign *c, const rail_block *matches,
    const rail_prediction *pred, size_t npred, double df)
{
	const double *f, *pr, *ph;
	const char *store;
	size_t n, i, j;
	double *bestp = NULL, *bestf = NULL;

	if ((f = column_or_null(matches, "freq_hz")) == NULL ||
	    (ph = column_or_null(matches, "pred_hz")) == NULL)
		return rail_fail("record %s: not a matches table",
		    rail_block_record(matches));
	pr = column_or_null(matches, "prominence_db");
	n = rail_block_nrows(matches);
	if (c->store == NULL && (store = rail_block_get(matches, "store")) &&
	    *store && (c->store = rail_strdup(store)) == NULL)
		return -1;
	if (npred > 0 && ((bestp = rail_calloc(npred, sizeof *bestp)) == NULL ||
	    (bestf = rail_calloc(npred, sizeof *bestf)) == NULL)) {
		free(bestp);
		return -1;
	}
	for (j = 0; j < npred; j++) {
		bestp[j] = -INFINITY;
		bestf[j] = NAN;
	}
	/* The most prominent peak of this record on each prediction; the
	 * unmatched peaks join the loose ones. */
	for (i = 0; i < n; i++) {
		double p = pr ? pr[i] : 0;

		if (isnan(ph[i])) {
			if (c->nlo == c->caplo) {
				size_t cap = c->caplo ? 2 * c->caplo : 64;
				struct loose *q = rail_realloc(c->lo,
				    cap * sizeof *q);

				if (q == NULL)
					goto fail;
				c->lo = q;
				c->caplo = cap;
			}
			c->lo[c->nlo].freq = f[i];
			c->lo[c->nlo].prom = p;
			c->lo[c->nlo].df = df;
			c->lo[c->nlo].record = c->nrecords;
			c->nlo++;
			continue;
		}
		for (j = 0; j < npred; j++)
			if (pred[j].freq_hz == ph[i] && (isnan(bestf[j]) ||
			    p > bestp[j])) {
				bestp[j] = p;
				bestf[j] = f[i];
				break;
			}
	}
	for (j = 0; j < npred; j++) {
		struct ctrack *t = find_track(c, &pred[j], df);

		if (t == NULL)
			goto fail;
		t->last = c->nrecords + 1;
		track_order(t, pred[j].order);
		t->npred++;
		t->sum_pred += pred[j].freq_hz;
		t->sum_eta += pred[j].eta_r_mag;
		t->sum_amp += pred[j].amplification;
		if (!isnan(bestf[j])) {
			double *a = rail_realloc(t->freq, (t->nobs + 1) *
			    sizeof *a), *b;

			if (a == NULL)
				goto fail;
			t->freq = a;
			if ((b = rail_realloc(t->prom, (t->nobs + 1) *
			    sizeof *b)) == NULL)
				goto fail;
			t->prom = b;
			t->freq[t->nobs] = bestf[j];
			t->prom[t->nobs] = bestp[j];
			t->nobs++;
		}
	}
	c->nrecords++;
	free(bestp);
	free(bestf);
	return 0;
fail:
	free(bestp);
	free(bestf);
	return -1;
}

/* Mean and sample standard deviation (nan below two values). */
static void
mean_std(const double *v, size_t n, double *mean, double *std)
{
	double s = 0, q = 0;
	size_t i;

	*mean = *std = NAN;
	if (n == 0)
		return;
	for (i = 0; i < n; i++)
		s += v[i];
	*mean = s / (double)n;
	if (n < 2)
		return;
	for (i = 0; i < n; i++)
		q += (v[i] - *mean) * (v[i] - *mean);
	*std = sqrt(q / (double)(n - 1));
}

static int
track_cmp(const void *a, const void *b)
{
	const struct ctrack *x = a, *y = b;
	double fx = x->sum_pred / (double)x->npred;
	double fy = y->sum_pred / (double)y->npred;

	if (fx != fy)
		return fx < fy ? -1 : 1;
	if (x->spacing != y->spacing)
		return x->spacing < y->spacing ? -1 : 1;
	return (track_mode(x) > track_mode(y)) - (track_mode(x) < track_mode(y));
}

static int
loose_cmp(const void *a, const void *b)
{
	const struct loose *x = a, *y = b;

	if (x->freq != y->freq)
		return x->freq < y->freq ? -1 : 1;
	return (x->record > y->record) - (x->record < y->record);
}

static const char *summary_cols[][2] = {
	{ "kind", "1" }, { "order", "1" }, { "spacing_m", "m" },
	{ "pred_hz", "Hz" }, { "eta_r_mag", "1" }, { "amplification", "1" },
	{ "n_records", "1" }, { "n_observed", "1" }, { "freq_mean_hz", "Hz" },
	{ "freq_std_hz", "Hz" }, { "prominence_mean_db", "dB" },
	{ "prominence_std_db", "dB" },
};
#define NSUMCOLS (sizeof summary_cols / sizeof summary_cols[0])

/* A cluster of loose peaks [i, j): one value per record, its most
 * prominent peak; returns the number of records.  slot has nrec entries. */
static size_t
cluster_stats(const struct loose *lo, size_t i, size_t j, size_t nrec,
    double *f, double *p, size_t *slot)
{
	size_t k, r, m = 0;

	for (r = 0; r < nrec; r++)
		slot[r] = (size_t)-1;
	for (k = i; k < j; k++) {
		r = lo[k].record;
		if (slot[r] == (size_t)-1) {
			slot[r] = m;
			f[m] = lo[k].freq;
			p[m] = lo[k].prom;
			m++;
		} else if (lo[k].prom > p[slot[r]]) {
			f[slot[r]] = lo[k].freq;
			p[slot[r]] = lo[k].prom;
		}
	}
	return m;
}

rail_block *
rail_campaign_summary(const rail_campaign *c)
{
	rail_block *b;
	struct ctrack *tr = NULL;
	struct loose *lo = NULL;
	double row[NSUMCOLS], *f = NULL, *p = NULL, tol;
	size_t *slot = NULL, i, j, k, m, nclusters = 0;
	char buf[64];

	if ((b = rail_block_new("summary", "campaign")) == NULL)
		return NULL;
	rail_tolerance_format(&c->tol, buf, sizeof buf);
	if (rail_block_setf(b, "n_records", "%zu", c->nrecords) < 0 ||
	    rail_block_set(b, "tolerance", buf) < 0 ||
	    rail_block_set(b, "min_recurrence", "2") < 0 ||
	    rail_block_set(b, "kind_0", "prediction") < 0 ||
	    rail_block_set(b, "kind_1", "unexplained") < 0 ||
	    (c->store != NULL && rail_block_set(b, "store", c->store) < 0))
		goto fail;
	for (j = 0; j < NSUMCOLS; j++)
		if (rail_block_add_column(b, summary_cols[j][0],
		    summary_cols[j][1]) < 0)
			goto fail;
	if (c->ntr > 0) {
		if ((tr = rail_calloc(c->ntr, sizeof *tr)) == NULL)
			goto fail;
		memcpy(tr, c->tr, c->ntr * sizeof *tr);
		qsort(tr, c->ntr, sizeof *tr, track_cmp);
	}
	for (i = 0; i < c->ntr; i++) {
		const struct ctrack *t = &tr[i];
		double np = (double)t->npred;

		row[0] = 0;
		row[1] = track_mode(t);
		row[2] = t->spacing;
		row[3] = t->sum_pred / np;
		row[4] = t->sum_eta / np;
		row[5] = t->sum_amp / np;
		row[6] = np;
		row[7] = (double)t->nobs;
		mean_std(t->freq, t->nobs, &row[8], &row[9]);
		mean_std(t->prom, t->nobs, &row[10], &row[11]);
		if (rail_block_append_row(b, row) < 0)
			goto fail;
	}
	if (c->nlo > 0) {
		if ((lo = rail_calloc(c->nlo, sizeof *lo)) == NULL ||
		    (f = rail_calloc(c->nlo, sizeof *f)) == NULL ||
		    (p = rail_calloc(c->nlo, sizeof *p)) == NULL ||
		    (slot = rail_calloc(c->nrecords, sizeof *slot)) == NULL)
			goto fail;
		memcpy(lo, c->lo, c->nlo * sizeof *lo);
		qsort(lo, c->nlo, sizeof *lo, loose_cmp);
	}
	for (i = 0; i < c->nlo; i = k) {
		tol = rail_tolerance_hz(&c->tol, lo[i].df, lo[i].freq);
		for (k = i + 1; k < c->nlo && lo[k].freq - lo[i].freq <= tol; k++)
			;
		m = cluster_stats(lo, i, k, c->nrecords, f, p, slot);
		if (m < 2)
			continue;
		row[0] = 1;
		for (j = 1; j < 6; j++)
			row[j] = NAN;
		row[6] = (double)c->nrecords;
		row[7] = (double)m;
		mean_std(f, m, &row[8], &row[9]);
		mean_std(p, m, &row[10], &row[11]);
		if (rail_block_append_row(b, row) < 0)
			goto fail;
		nclusters++;
	}
	if (rail_block_setf(b, "n_unexplained", "%zu", nclusters) < 0)
		goto fail;
	free(tr);
	free(lo);
	free(f);
	free(p);
	free(slot);
	return b;
fail:
	free(tr);
	free(lo);
	free(f);
	free(p);
	free(slot);
	rail_block_free(b);
	return NULL;
}
