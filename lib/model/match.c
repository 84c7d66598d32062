/*
 * Measured peaks against predicted interference frequencies (SPEC §5):
 * the tolerance, the pairing rule, the matches block and the campaign
 * summary.
 */
#include "match.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "colcheck.h"
#include "peaks.h"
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

int
rail_block_speed(const rail_block *b, double given, double *v)
{
	const char *s;

	if (given > 0) {
		*v = given;
		return 0;
	}
	if ((s = rail_block_get(b, "speed_mps")) != NULL) {
		if (rail_parse_double(s, v) < 0 || !(*v > 0) || !isfinite(*v))
			return rail_fail("speed_mps '%s' is not a positive number",
			    s);
		return 0;
	}
	if ((s = rail_block_get(b, "speed")) != NULL) {
		if (rail_speed_parse(s, v) < 0)
			return rail_fail("speed: %s", rail_error());
		if (!(*v > 0))
			return rail_fail("speed '%s' is not positive", s);
		return 0;
	}
	return rail_fail("no speed: give --speed, or set it upstream "
	    "(railwelch --meta speed=60km/h)");
}

int
rail_block_band(const rail_block *b, double lo_given, double hi_given,
    double *lo, double *hi)
{
	double fs;

	if (hi_given > 0) {
		*lo = lo_given;
		*hi = hi_given;
	} else {
		if (rail_block_get_double(b, "band_lo_hz", lo) < 0 ||
		    rail_block_get_double(b, "band_hi_hz", hi) < 0)
			return rail_fail("%s; give --band", rail_error());
		if (!(*lo < *hi) || !(*lo >= 0))
			return rail_fail("band %g:%g Hz in the metadata is "
			    "empty", *lo, *hi);
	}
	if (rail_block_get(b, "fs_hz") != NULL) {
		if (rail_block_get_double(b, "fs_hz", &fs) < 0 || !(fs > 0))
			return rail_fail("fs_hz: not a positive rate");
		if (*lo >= fs / 2)
			return rail_fail("band %g:%g Hz lies above the Nyquist "
			    "frequency (%g Hz)", *lo, *hi, fs / 2);
		if (*hi > fs / 2)
			*hi = fs / 2;
	}
	return 0;
}

double
rail_block_df(const rail_block *b)
{
	double df, fs, nfft;

	if (rail_block_get(b, "df_hz") != NULL &&
	    rail_block_get_double(b, "df_hz", &df) == 0 && df > 0)
		return df;
	if (rail_block_get(b, "fs_hz") != NULL &&
	    rail_block_get(b, "nfft") != NULL &&
	    rail_block_get_double(b, "fs_hz", &fs) == 0 &&
	    rail_block_get_double(b, "nfft", &nfft) == 0 && fs > 0 && nfft > 0)
		return fs / nfft;
	rail_error_clear();
	return 0;
}

int
rail_prediction_cmp(const void *a, const void *b)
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

/*
 * The pinned-pinned modes in [flo, fhi], appended to *all: a resonance of
 * the rail over its fasteners, not an interference, so |eta_r| and the
 * amplification are nan and --min-eta does not apply.  It does not move
 * with speed.  Mode 1 is near 1 kHz for a 60 kg/m rail at 0.6 m; a beam
 * model stops holding a few modes up, so at most 8.
 */
static int
pinned_pinned(const rail_params *p, double flo, double fhi,
    rail_prediction **all, size_t *nall)
{
	rail_prediction *q;
	double f;
	int m;

	for (m = 1; m <= 8; m++) {
		if (rail_pinned_pinned(p, p->d, m, &f) < 0)
			return -1;
		if (f > fhi)
			break;
		if (f < flo)
			continue;
		if ((q = rail_realloc(*all, (*nall + 1) * sizeof *q)) == NULL)
			return -1;
		*all = q;
		q[*nall].kind = RAIL_PRED_PINNED_PINNED;
		q[*nall].order = m;
		q[*nall].freq_hz = f;
		q[*nall].spacing_m = p->d;
		q[*nall].eta_r_mag = NAN;
		q[*nall].amplification = NAN;
		(*nall)++;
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
	if (pinned_pinned(p, flo, fhi, &all, &nall) < 0) {
		free(all);
		return -1;
	}
	if (nall > 0)
		qsort(all, nall, sizeof *all, rail_prediction_cmp);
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
	{ "pred_kind", "1" },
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
	/* A peak is at a positive frequency, of a prominence and
	 * significance railpeaks can give: anything else is a data error,
	 * not a row with a nan wavelength. */
	if (rail_peaks_check(peaks) < 0)
		return NULL;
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
		    "eta_r_mag=%s amplification=%s observed=%d kind=%d",
		    rail_format_double(a[0], sizeof a[0], pred[j].freq_hz),
		    pred[j].order,
		    rail_format_double(a[1], sizeof a[1], pred[j].spacing_m),
		    rail_format_double(a[2], sizeof a[2], pred[j].eta_r_mag),
		    rail_format_double(a[3], sizeof a[3], pred[j].amplification),
		    seen[j], pred[j].kind) < 0)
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
		row[11] = q ? q->kind : NAN;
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

static const char *pred_cols[][2] = {
	{ "kind", "1" }, { "freq_hz", "Hz" }, { "order", "1" },
	{ "spacing_m", "m" }, { "eta_r_mag", "1" }, { "amplification", "1" },
	{ "observed", "1" },
};
#define NPREDCOLS (sizeof pred_cols / sizeof pred_cols[0])

const char *
rail_kind_name(int kind)
{
	switch (kind) {
	case RAIL_PRED_INTERFERENCE:
		return "interference";
	case 1:
		return "fixed frequency, unexplained";
	case 2:
		return "fixed wavelength";
	case RAIL_PRED_PINNED_PINNED:
		return "pinned-pinned";
	default:
		return "unknown";
	}
}

/* Was a peak of matches paired with q?  The matches rows carry the
 * prediction's own numbers, so equality is exact. */
static int
observed(const rail_block *matches, const rail_prediction *q)
{
	const double *ph = column_or_null(matches, "pred_hz");
	const double *sp = column_or_null(matches, "spacing_m");
	const double *od = column_or_null(matches, "order");
	const double *kd = column_or_null(matches, "pred_kind");
	size_t i, n = rail_block_nrows(matches);

	if (ph == NULL)
		return 0;
	for (i = 0; i < n; i++)
		if (ph[i] == q->freq_hz && (sp == NULL || sp[i] == q->spacing_m) &&
		    (od == NULL || od[i] == q->order) &&
		    (kd == NULL || isnan(kd[i]) || kd[i] == q->kind))
			return 1;
	return 0;
}

/* Is pred[i] one of pred[0..i) again (a spacing given twice)? */
static int
repeated(const rail_prediction *pred, size_t i)
{
	size_t j;

	for (j = 0; j < i; j++)
		if (pred[j].kind == pred[i].kind &&
		    pred[j].order == pred[i].order &&
		    pred[j].freq_hz == pred[i].freq_hz &&
		    fabs(pred[j].spacing_m - pred[i].spacing_m) <= 1e-9)
			return 1;
	return 0;
}

rail_block *
rail_predictions_block(const rail_block *matches, const rail_prediction *pred,
    size_t npred)
{
	rail_block *b;
	double row[NPREDCOLS];
	size_t i, j;

	if ((b = rail_block_new("predictions", rail_block_record(matches))) ==
	    NULL)
		return NULL;
	for (i = 0; i < rail_block_nmeta(matches); i++) {
		const char *k = rail_block_meta_key(matches, i);

		if (strncmp(k, "prediction_", 11) == 0 ||
		    strcmp(k, "n_matched") == 0)
			continue;
		if (rail_block_set(b, k, rail_block_meta_value(matches, i)) < 0)
			goto fail;
	}
	for (i = j = 0; i < npred; i++)
		j += !repeated(pred, i);
	if (rail_block_setf(b, "n_predictions", "%zu", j) < 0 ||
	    rail_block_set(b, "kind_0", rail_kind_name(0)) < 0 ||
	    rail_block_set(b, "kind_3", rail_kind_name(3)) < 0)
		goto fail;
	for (j = 0; j < NPREDCOLS; j++)
		if (rail_block_add_column(b, pred_cols[j][0],
		    pred_cols[j][1]) < 0)
			goto fail;
	if (rail_block_reserve(b, npred) < 0)
		goto fail;
	for (i = 0; i < npred; i++) {
		if (repeated(pred, i))
			continue;
		row[0] = pred[i].kind;
		row[1] = pred[i].freq_hz;
		row[2] = pred[i].order;
		row[3] = pred[i].spacing_m;
		row[4] = pred[i].eta_r_mag;
		row[5] = pred[i].amplification;
		row[6] = observed(matches, &pred[i]);
		if (rail_block_append_row(b, row) < 0)
			goto fail;
	}
	return b;
fail:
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
	int kind;		/* RAIL_PRED_* */
	double spacing;
	size_t npred, nobs, last;	/* last: 1 + the last record */
	double sum_pred, sum_eta, sum_amp;
	double *freq, *prom;	/* nobs values */
	double *pv, *pf;	/* npred speeds and predicted frequencies */
	int ord[NORD];		/* the orders seen, and how often */
	size_t nord[NORD];
};

/* One unmatched peak. */
struct loose {
	double freq, prom, df, speed;
	size_t record;
	int paired;		/* paired with a prediction: a candidate of a
				 * fixed wavelength only */
};

struct rail_campaign {
	rail_tolerance tol;
	size_t nrecords;
	struct ctrack *tr;
	size_t ntr, captr;
	struct loose *lo;
	size_t nlo, caplo;
	char *store;
	double wheel_d;		/* m; 0: no polygon order */
	double vmin, vmax;	/* the speeds of the records */
};

rail_campaign *
rail_campaign_new(const rail_tolerance *t)
{
	rail_campaign *c = rail_calloc(1, sizeof *c);

	if (c != NULL) {
		c->tol = *t;
		c->vmin = INFINITY;
		c->vmax = -INFINITY;
	}
	return c;
}

void
rail_campaign_set_wheel_diameter(rail_campaign *c, double d)
{
	c->wheel_d = d > 0 ? d : 0;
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
		free(c->tr[i].pv);
		free(c->tr[i].pf);
	}
	free(c->tr);
	free(c->lo);
	free(c->store);
	free(c);
}

/* Append (x, y) to the n-long arrays *a and *b, grown by one each. */
static int
push_pair(double **a, double **b, size_t n, double x, double y)
{
	double *p;

	if ((p = rail_realloc(*a, (n + 1) * sizeof *p)) == NULL)
		return -1;
	*a = p;
	if ((p = rail_realloc(*b, (n + 1) * sizeof *p)) == NULL)
		return -1;
	*b = p;
	(*a)[n] = x;
	(*b)[n] = y;
	return 0;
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
		if (t->kind != p->kind ||
		    fabs(t->spacing - p->spacing_m) > 1e-3 ||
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
	t->kind = p->kind;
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
	const double *f, *pr, *ph, *sig;
	const char *store;
	size_t n, i, j;
	double *bestp = NULL, *bestf = NULL, V;

	if ((f = column_or_null(matches, "freq_hz")) == NULL ||
	    (ph = column_or_null(matches, "pred_hz")) == NULL)
		return rail_fail("record %s: not a matches table",
		    rail_block_record(matches));
	/* The speed the predictions were made for (rail_match_block). */
	if (rail_block_get_double(matches, "speed_mps", &V) < 0 ||
	    !(V > 0) || !isfinite(V))
		return rail_fail("record %s: no positive speed_mps",
		    rail_block_record(matches));
	pr = column_or_null(matches, "prominence_db");
	sig = column_or_null(matches, "significant");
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
	 * peaks join the loose ones, but for those that the PSD's
	 * confidence bounds call not significant (0; nan, without bounds,
	 * cannot tell and stays): noise must not recur.  A paired peak is
	 * a loose one only as a candidate of a fixed wavelength (a
	 * corrugation that meets an interference line at one speed). */
	for (i = 0; i < n; i++) {
		double p = pr ? pr[i] : 0;

		if (!(sig != NULL && sig[i] == 0)) {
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
			c->lo[c->nlo].speed = V;
			c->lo[c->nlo].record = c->nrecords;
			c->lo[c->nlo].paired = !isnan(ph[i]);
			c->nlo++;
		}
		if (isnan(ph[i]))
			continue;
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
		if (push_pair(&t->pv, &t->pf, t->npred, V, pred[j].freq_hz) < 0)
			goto fail;
		t->npred++;
		t->sum_pred += pred[j].freq_hz;
		t->sum_eta += pred[j].eta_r_mag;
		t->sum_amp += pred[j].amplification;
		if (!isnan(bestf[j])) {
			if (push_pair(&t->freq, &t->prom, t->nobs, bestf[j],
			    bestp[j]) < 0)
				goto fail;
			t->nobs++;
		}
	}
	c->nrecords++;
	c->vmin = fmin(c->vmin, V);
	c->vmax = fmax(c->vmax, V);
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

static const char *summary_cols[][2] = {
	{ "kind", "1" }, { "order", "1" }, { "spacing_m", "m" },
	{ "pred_hz", "Hz" }, { "eta_r_mag", "1" }, { "amplification", "1" },
	{ "n_records", "1" }, { "n_observed", "1" }, { "freq_mean_hz", "Hz" },
	{ "freq_std_hz", "Hz" }, { "prominence_mean_db", "dB" },
	{ "prominence_std_db", "dB" }, { "speed_slope", "1" },
	{ "speed_slope_hw", "1" }, { "speed_test", "1" },
	{ "wavelength_mean_m", "m" }, { "wavelength_std_m", "m" },
	{ "polygon_order", "1" },
};
#define NSUMCOLS (sizeof summary_cols / sizeof summary_cols[0])
#define C_SLOPE 12	/* the first of the speed columns */

/* The peaks of one cluster, one per record (its most prominent). */
struct per_record {
	double *f, *p, *v, *df, *lam;
	size_t *slot;	/* nrecords entries */
	size_t m;
};

/* A cluster: the loose peaks lo[idx[i]], i in [i0, i1). */
static void
cluster_stats(const struct loose *lo, const size_t *idx, size_t i0,
    size_t i1, size_t nrec, struct per_record *s)
{
	size_t k, r, q;

	for (r = 0; r < nrec; r++)
		s->slot[r] = (size_t)-1;
	s->m = 0;
	for (k = i0; k < i1; k++) {
		const struct loose *x = &lo[idx[k]];

		r = x->record;
		if (s->slot[r] == (size_t)-1)
			s->slot[r] = s->m++;
		else if (!(x->prom > s->p[s->slot[r]]))
			continue;
		q = s->slot[r];
		s->f[q] = x->freq;
		s->p[q] = x->prom;
		s->v[q] = x->speed;
		s->df[q] = x->df;
		s->lam[q] = x->speed / x->freq;
	}
}

/* The loose peaks idx[0..n) in the order of a key (the frequency or the
 * wavelength), equal keys by record: sorted through a copy with the key,
 * so that no comparison needs more than its two arguments. */
struct skey {
	double key;
	size_t record, i;
};

static int
skey_cmp(const void *a, const void *b)
{
	const struct skey *x = a, *y = b;

	if (x->key != y->key)
		return x->key < y->key ? -1 : 1;
	return (x->record > y->record) - (x->record < y->record);
}

static int
sort_loose(const struct loose *lo, size_t *idx, size_t n, int wavelength)
{
	struct skey *k;
	size_t i;

	if (n == 0)
		return 0;
	if ((k = rail_calloc(n, sizeof *k)) == NULL)
		return -1;
	for (i = 0; i < n; i++) {
		const struct loose *x = &lo[idx[i]];

		k[i].key = wavelength ? x->speed / x->freq : x->freq;
		k[i].record = x->record;
		k[i].i = idx[i];
	}
	qsort(k, n, sizeof *k, skey_cmp);
	for (i = 0; i < n; i++)
		idx[i] = k[i].i;
	free(k);
	return 0;
}

/*
 * The drift of the model's interference frequencies with speed: the
 * exponent of f ~ V^p of each prediction followed over records of
 * different speeds, as [lo, hi] with 0 in it.
 */
static void
model_drift(const rail_campaign *c, double *lo, double *hi)
{
	size_t i, j;

	*lo = *hi = 0;
	for (i = 0; i < c->ntr; i++) {
		const struct ctrack *t = &c->tr[i];
		double mx = 0, my = 0, sxx = 0, sxy = 0, x;

		if (t->kind != RAIL_PRED_INTERFERENCE || t->npred < 2)
			continue;
		for (j = 0; j < t->npred; j++) {
			mx += log(t->pv[j]);
			my += log(t->pf[j]);
		}
		mx /= (double)t->npred;
		my /= (double)t->npred;
		for (j = 0; j < t->npred; j++) {
			x = log(t->pv[j]) - mx;
			sxx += x * x;
			sxy += x * (log(t->pf[j]) - my);
		}
		if (!(sxx > 1e-12))
			continue;
		*lo = fmin(*lo, sxy / sxx);
		*hi = fmax(*hi, sxy / sxx);
	}
}

/* The row of a cluster of kind 1 or 2. */
static void
cluster_row(const rail_campaign *c, int kind, const struct per_record *s,
    const rail_speed_fit *fit, double test, double *row)
{
	size_t j;

	row[0] = kind;
	for (j = 1; j < 6; j++)
		row[j] = NAN;
	row[6] = (double)c->nrecords;
	row[7] = (double)s->m;
	mean_std(s->f, s->m, &row[8], &row[9]);
	mean_std(s->p, s->m, &row[10], &row[11]);
	row[C_SLOPE] = fit->slope;
	row[C_SLOPE + 1] = fit->halfwidth;
	row[C_SLOPE + 2] = test;
	row[C_SLOPE + 3] = row[C_SLOPE + 4] = row[C_SLOPE + 5] = NAN;
	if (kind == 2) {
		mean_std(s->lam, s->m, &row[C_SLOPE + 3], &row[C_SLOPE + 4]);
		if (c->wheel_d > 0)
			row[C_SLOPE + 5] = M_PI * c->wheel_d / row[C_SLOPE + 3];
	}
}

/* The campaign's speeds in the metadata, and whether they can tell. */
static int
speed_meta(const rail_campaign *c, rail_block *b, double plo, double phi)
{
	char a[40], z[40];

	if (c->nrecords == 0)
		return rail_block_set(b, "speed_dependence", "no records");
	if (rail_block_setf(b, "speed_range_mps", "%s:%s",
	    rail_format_double(a, sizeof a, c->vmin),
	    rail_format_double(z, sizeof z, c->vmax)) < 0 ||
	    rail_block_set_double(b, "model_slope_lo", plo) < 0 ||
	    rail_block_set_double(b, "model_slope_hi", phi) < 0 ||
	    rail_block_setf(b, "speed_min_records", "%d",
	    RAIL_SPEED_MIN_RECORDS) < 0 ||
	    rail_block_set_double(b, "speed_min_ratio", RAIL_SPEED_MIN_RATIO) < 0)
		return -1;
	if (c->vmax == c->vmin)
		return rail_block_setf(b, "speed_dependence", "cannot tell: one "
		    "speed (%s m/s); a fixed frequency and a fixed wavelength "
		    "look alike", a);
	if (c->nrecords < RAIL_SPEED_MIN_RECORDS)
		return rail_block_setf(b, "speed_dependence", "cannot tell: "
		    "%zu records, fewer than %d", c->nrecords,
		    RAIL_SPEED_MIN_RECORDS);
	if (!(c->vmax >= RAIL_SPEED_MIN_RATIO * c->vmin))
		return rail_block_setf(b, "speed_dependence", "cannot tell: the "
		    "speeds %s to %s m/s span less than %g:1", a, z,
		    RAIL_SPEED_MIN_RATIO);
	return rail_block_setf(b, "speed_dependence", "tested: fixed "
	    "frequency against fixed wavelength over %s to %s m/s", a, z);
}

/* The summary's metadata and columns. */
static int
summary_head(const rail_campaign *c, rail_block *b, double plo, double phi)
{
	char buf[64];
	size_t j;

	rail_tolerance_format(&c->tol, buf, sizeof buf);
	if (rail_block_setf(b, "n_records", "%zu", c->nrecords) < 0 ||
	    rail_block_set(b, "tolerance", buf) < 0 ||
	    rail_block_set(b, "min_recurrence", "2") < 0 ||
	    rail_block_set(b, "kind_0", rail_kind_name(0)) < 0 ||
	    rail_block_set(b, "kind_1", rail_kind_name(1)) < 0 ||
	    rail_block_set(b, "kind_2", rail_kind_name(2)) < 0 ||
	    rail_block_set(b, "kind_3", rail_kind_name(3)) < 0 ||
	    speed_meta(c, b, plo, phi) < 0 ||
	    (c->wheel_d > 0 &&
	    rail_block_set_double(b, "wheel_diameter_m", c->wheel_d) < 0) ||
	    (c->store != NULL && rail_block_set(b, "store", c->store) < 0))
		return -1;
	for (j = 0; j < NSUMCOLS; j++)
		if (rail_block_add_column(b, summary_cols[j][0],
		    summary_cols[j][1]) < 0)
			return -1;
	return 0;
}

/* A row per predicted track, in track_cmp's order. */
static int
summary_tracks(const rail_campaign *c, rail_block *b)
{
	struct ctrack *tr = NULL;
	double row[NSUMCOLS];
	size_t i, j;
	int rc = -1;

	if (c->ntr > 0) {
		if ((tr = rail_calloc(c->ntr, sizeof *tr)) == NULL)
			return -1;
		memcpy(tr, c->tr, c->ntr * sizeof *tr);
		qsort(tr, c->ntr, sizeof *tr, track_cmp);
	}
	for (i = 0; i < c->ntr; i++) {
		const struct ctrack *t = &tr[i];
		double np = (double)t->npred;

		row[0] = t->kind;
		row[1] = track_mode(t);
		row[2] = t->spacing;
		row[3] = t->sum_pred / np;
		row[4] = t->sum_eta / np;
		row[5] = t->sum_amp / np;
		row[6] = np;
		row[7] = (double)t->nobs;
		mean_std(t->freq, t->nobs, &row[8], &row[9]);
		mean_std(t->prom, t->nobs, &row[10], &row[11]);
		for (j = C_SLOPE; j < NSUMCOLS; j++)
			row[j] = NAN;
		if (rail_block_append_row(b, row) < 0)
			goto out;
	}
	rc = 0;
out:
	free(tr);
	return rc;
}

/* The clustering of the loose peaks: its work arrays (c->nlo entries,
 * per_record's c->nrecords) and the kind 2 rows it keeps for the end. */
struct clusters {
	size_t *idx, *rest;
	unsigned char *taken;	/* by a kind 2 cluster */
	double *rows2;		/* n2 rows of NSUMCOLS */
	size_t n1, n2;
	struct per_record s;
};

static int
clusters_alloc(const rail_campaign *c, struct clusters *w)
{
	size_t nr = c->nrecords, i;

	memset(w, 0, sizeof *w);
	if (c->nlo > 0 &&
	    ((w->idx = rail_calloc(c->nlo, sizeof *w->idx)) == NULL ||
	    (w->rest = rail_calloc(c->nlo, sizeof *w->rest)) == NULL ||
	    (w->taken = rail_calloc(c->nlo, 1)) == NULL ||
	    (w->rows2 = rail_calloc(c->nlo * NSUMCOLS,
	    sizeof *w->rows2)) == NULL ||
	    (w->s.f = rail_calloc(nr, sizeof *w->s.f)) == NULL ||
	    (w->s.p = rail_calloc(nr, sizeof *w->s.p)) == NULL ||
	    (w->s.v = rail_calloc(nr, sizeof *w->s.v)) == NULL ||
	    (w->s.df = rail_calloc(nr, sizeof *w->s.df)) == NULL ||
	    (w->s.lam = rail_calloc(nr, sizeof *w->s.lam)) == NULL ||
	    (w->s.slot = rail_calloc(nr, sizeof *w->s.slot)) == NULL))
		return -1;
	for (i = 0; i < c->nlo; i++)
		w->idx[i] = i;
	return 0;
}

static void
clusters_free(struct clusters *w)
{
	free(w->idx);
	free(w->rest);
	free(w->taken);
	free(w->rows2);
	free(w->s.f);
	free(w->s.p);
	free(w->s.v);
	free(w->s.df);
	free(w->s.lam);
	free(w->s.slot);
}

/*
 * Fixed wavelengths first: the loose peaks sorted by V/f form clusters,
 * a cluster taking the peaks whose wavelength is within the relative
 * tolerance of its shortest one's; a cluster whose exponent says fixed
 * wavelength, not fixed frequency, is a kind 2 row (w->rows2) and its
 * peaks are taken, so that they are not listed again below.
 */
static int
wavelength_clusters(const rail_campaign *c, struct clusters *w, double plo,
    double phi)
{
	rail_speed_fit fit;
	size_t i, j, k;
	double tol;

	if (sort_loose(c->lo, w->idx, c->nlo, 1) < 0)
		return -1;
	for (i = 0; i < c->nlo; i = k) {
		const struct loose *x = &c->lo[w->idx[i]];
		double l0 = x->speed / x->freq;

		tol = rail_tolerance_hz(&c->tol, x->df, x->freq) / x->freq;
		for (k = i + 1; k < c->nlo; k++) {
			const struct loose *y = &c->lo[w->idx[k]];

			if (y->speed / y->freq - l0 > tol * l0)
				break;
		}
		for (j = i; j < k && c->lo[w->idx[j]].paired; j++)
			;
		if (j == k)
			continue;	/* every peak explained already */
		cluster_stats(c->lo, w->idx, i, k, c->nrecords, &w->s);
		rail_speed_slope(w->s.v, w->s.f, w->s.df, w->s.m, &fit);
		if (rail_speed_verdict(&fit, plo, phi) !=
		    RAIL_SPEED_FIXED_WAVELENGTH)
			continue;
		cluster_row(c, 2, &w->s, &fit, 1, w->rows2 + w->n2 * NSUMCOLS);
		w->n2++;
		for (j = i; j < k; j++)
			w->taken[w->idx[j]] = 1;
	}
	return 0;
}

/*
 * Then fixed frequencies: the peaks left, sorted by frequency, form
 * clusters within the tolerance of their lowest peak; those seen in two
 * records or more are kind 1 rows, with speed_test 1 where the exponent
 * says fixed frequency, 0 where it rules that out, nan where the records
 * cannot tell.
 */
static int
frequency_clusters(const rail_campaign *c, rail_block *b,
    struct clusters *w, double plo, double phi)
{
	rail_speed_fit fit;
	double row[NSUMCOLS], tol;
	size_t i, k, nrest;

	for (i = nrest = 0; i < c->nlo; i++)
		if (!w->taken[i] && !c->lo[i].paired)
			w->rest[nrest++] = i;
	if (sort_loose(c->lo, w->rest, nrest, 0) < 0)
		return -1;
	for (i = 0; i < nrest; i = k) {
		const struct loose *x = &c->lo[w->rest[i]];
		int v;

		tol = rail_tolerance_hz(&c->tol, x->df, x->freq);
		for (k = i + 1; k < nrest &&
		    c->lo[w->rest[k]].freq - x->freq <= tol; k++)
			;
		cluster_stats(c->lo, w->rest, i, k, c->nrecords, &w->s);
		if (w->s.m < 2)
			continue;
		rail_speed_slope(w->s.v, w->s.f, w->s.df, w->s.m, &fit);
		v = rail_speed_verdict(&fit, plo, phi);
		cluster_row(c, 1, &w->s, &fit, v == RAIL_SPEED_FIXED_FREQUENCY ?
		    1 : v == RAIL_SPEED_CANNOT_TELL ? NAN : 0, row);
		if (rail_block_append_row(b, row) < 0)
			return -1;
		w->n1++;
	}
	return 0;
}

/*
 * The campaign's summary: a row per predicted track, then the loose
 * peaks that recur in clusters (kind 1, fixed frequency, before kind 2,
 * fixed wavelength, though the wavelengths are clustered first).
 */
rail_block *
rail_campaign_summary(const rail_campaign *c)
{
	rail_block *b;
	struct clusters w;
	double plo, phi;
	size_t i;

	memset(&w, 0, sizeof w);
	if ((b = rail_block_new("summary", "campaign")) == NULL)
		return NULL;
	model_drift(c, &plo, &phi);
	if (summary_head(c, b, plo, phi) < 0 || summary_tracks(c, b) < 0 ||
	    clusters_alloc(c, &w) < 0 ||
	    wavelength_clusters(c, &w, plo, phi) < 0 ||
	    frequency_clusters(c, b, &w, plo, phi) < 0)
		goto fail;
	for (i = 0; i < w.n2; i++)
		if (rail_block_append_row(b, w.rows2 + i * NSUMCOLS) < 0)
			goto fail;
	if (rail_block_setf(b, "n_unexplained", "%zu", w.n1) < 0 ||
	    rail_block_setf(b, "n_fixed_wavelength", "%zu", w.n2) < 0)
		goto fail;
	clusters_free(&w);
	return b;
fail:
	clusters_free(&w);
	rail_block_free(b);
	return NULL;
}

/* The kind codes a prediction can have; a flag's values. */
static const double pred_kinds[] = { RAIL_PRED_INTERFERENCE,
    RAIL_PRED_PINNED_PINNED };
static const double flag[] = { 0, 1 };

/* What the prediction's columns hold, in a matches or predictions
 * block; nan there (in a matches block) is a peak no prediction paired. */
#define PRED_RULES(nan) \
	{ "order", RAIL_COL_INT | (nan), -999999, 999999, NULL, 0, \
	    "a whole order below 1e6 in size" }, \
	{ "spacing_m", RAIL_COL_GT | (nan), 0, DBL_MAX, NULL, 0, \
	    "a positive spacing" }, \
	{ "eta_r_mag", RAIL_COL_NAN, 0, DBL_MAX, NULL, 0, \
	    "a finite |eta_r| of 0 or more" }, \
	{ "amplification", RAIL_COL_NAN | RAIL_COL_POSINF, 1, DBL_MAX, \
	    NULL, 0, "an amplification of 1 or more" }

/*
 * A row with a prediction (its frequency fcol not nan) has the numbers of
 * its kind: an order, a spacing and, for an interference, |eta_r| and the
 * amplification (nan only for a pinned-pinned mode, railmodel(1)); kcol
 * nan there is an interference only in a table without that column.
 */
static int
paired_rows_check(const rail_block *b, const char *fcol, const char *kcol)
{
	static const char *const need[] = { "delta_hz", "order", "spacing_m",
	    "eta_r_mag", "amplification" };
	const double *f = rail_block_column_or_null(b, fcol),
	    *k = rail_block_column_or_null(b, kcol), *c;
	size_t i, j, n = rail_block_nrows(b);

	for (i = 0; f != NULL && i < n; i++) {
		if (isnan(f[i]))
			continue;
		if (k != NULL && isnan(k[i]))
			return rail_fail("%s is nan at row %zu: not the kind of "
			    "its prediction (%s %g)", kcol, i + 1, fcol, f[i]);
		for (j = 0; j < sizeof need / sizeof need[0]; j++) {
			if (j >= 3 && k != NULL && k[i] != RAIL_PRED_INTERFERENCE)
				break;
			if ((c = rail_block_column_or_null(b, need[j])) != NULL &&
			    isnan(c[i]))
				return rail_fail("%s is nan at row %zu: not a "
				    "number of its prediction (%s %g)", need[j],
				    i + 1, fcol, f[i]);
		}
	}
	return 0;
}

/*
 * The prediction_N strings of a matches block (railreport reads them when
 * no predictions table came): each KEY=VALUE of a known key keeps the rule
 * of that column.
 */
static int
prediction_strings_check(const rail_block *b)
{
	static const rail_colrule rules[] = {
		{ "freq_hz", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
		    "a positive frequency" },
		PRED_RULES(0),
		{ "observed", 0, 0, 0, flag, 2, "0 or 1" },
		{ "kind", 0, 0, 0, pred_kinds, 2, "a prediction's kind (0 or 3)" },
	};
	char buf[512], *tok, *save, *eq;
	size_t i, k;
	double v;

	for (i = 0; i < rail_block_nmeta(b); i++) {
		const char *key = rail_block_meta_key(b, i);

		if (strncmp(key, "prediction_", 11) != 0)
			continue;
		if (strlen(rail_block_meta_value(b, i)) >= sizeof buf)
			return rail_fail("%s: longer than a prediction", key);
		strcpy(buf, rail_block_meta_value(b, i));
		for (tok = strtok_r(buf, " ", &save); tok != NULL;
		    tok = strtok_r(NULL, " ", &save)) {
			if ((eq = strchr(tok, '=')) == NULL)
				continue;
			*eq++ = '\0';
			for (k = 0; k < sizeof rules / sizeof rules[0] &&
			    strcmp(rules[k].column, tok) != 0; k++)
				;
			if (k == sizeof rules / sizeof rules[0])
				continue;
			if (rail_parse_double(eq, &v) < 0)
				return rail_fail("%s: %s '%s' is not a number", key,
				    tok, eq);
			if (!rail_colrule_keeps(&rules[k], v))
				return rail_fail("%s: %s is %.15g: not %s", key, tok,
				    v, rules[k].what);
		}
	}
	return 0;
}

int
rail_matches_check(const rail_block *b)
{
	static const rail_colrule rules[] = {
		{ "freq_hz", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
		    "a positive frequency" },
		{ "pred_hz", RAIL_COL_GT | RAIL_COL_NAN, 0, DBL_MAX, NULL, 0,
		    "a positive frequency" },
		{ "delta_hz", RAIL_COL_NAN, -DBL_MAX, DBL_MAX, NULL, 0,
		    "a finite difference" },
		PRED_RULES(RAIL_COL_NAN),
		{ "prominence_db", RAIL_COL_NAN | RAIL_COL_POSINF, 0, DBL_MAX,
		    NULL, 0, "a prominence of 0 dB or more" },
		{ "wavelength_m", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
		    "a positive wavelength" },
		{ "level_db", RAIL_COL_NAN | RAIL_COL_NEGINF, -DBL_MAX, DBL_MAX,
		    NULL, 0, "a level in dB (finite or -inf)" },
		{ "significant", RAIL_COL_NAN, 0, 0, flag, 2, "0, 1 or nan" },
		{ "pred_kind", RAIL_COL_NAN, 0, 0, pred_kinds, 2,
		    "a prediction's kind (0 or 3) or nan" },
	};

	if (rail_block_check(b, rules, sizeof rules / sizeof rules[0]) < 0 ||
	    prediction_strings_check(b) < 0)
		return -1;
	return paired_rows_check(b, "pred_hz", "pred_kind");
}

int
rail_predictions_check(const rail_block *b)
{
	static const rail_colrule rules[] = {
		{ "kind", 0, 0, 0, pred_kinds, 2,
		    "a prediction's kind (0 or 3)" },
		{ "freq_hz", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
		    "a positive frequency" },
		PRED_RULES(0),
		{ "observed", 0, 0, 0, flag, 2, "0 or 1" },
	};

	if (rail_block_check(b, rules, sizeof rules / sizeof rules[0]) < 0)
		return -1;
	return paired_rows_check(b, "freq_hz", "kind");
}
