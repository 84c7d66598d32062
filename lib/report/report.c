/*
 * railreport's model and its text.  A record of the report is the tables
 * of one record name (psd, peaks, matches, predictions); the campaign
 * summary is recomputed from the records given with railmatch's own
 * rail_campaign, from each record's matches and predictions tables, so
 * that the summary of a selection (--record) is that selection's and the
 * same numbers come out of a store and of a stream.
 */
#include "report_int.h"
#include "blockset.h"
#include "escape.h"
#include "names.h"
#include "peaks.h"
#include "psdblock.h"
#include "track.h"
#include "utf8.h"
#include "wavelength.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

rail_report *
rail_report_new(void)
{
	rail_report *r = rail_calloc(1, sizeof(rail_report));

	if (r != NULL && (r->seen = rail_blockset_new()) == NULL) {
		free(r);
		return NULL;
	}
	return r;
}

static void
rrec_clear(struct rrec *c)
{
	free(c->name);
	rail_block_free(c->psd);
	rail_block_free(c->peaks);
	rail_block_free(c->matches);
	rail_block_free(c->pred);
}

void
rail_report_free(rail_report *r)
{
	size_t i;

	if (r == NULL)
		return;
	for (i = 0; i < r->n; i++)
		rrec_clear(&r->r[i]);
	free(r->r);
	rail_block_free(r->summary);
	rail_block_free(r->fit);
	rail_blockset_free(r->seen);
	free(r->psd_note);
	free(r);
}

static struct rrec *
find_rec(rail_report *r, const char *name)
{
	struct rrec *q;
	size_t i;

	for (i = r->n; i-- > 0;)
		if (strcmp(r->r[i].name, name) == 0)
			return &r->r[i];
	if ((q = rail_realloc(r->r, (r->n + 1) * sizeof *q)) == NULL)
		return NULL;
	r->r = q;
	q = &r->r[r->n];
	memset(q, 0, sizeof *q);
	if ((q->name = rail_strdup(name)) == NULL)
		return NULL;
	r->n++;
	r->sorted = 0;
	return q;
}

/* The values of a table the report reads can be what its tool writes
 * (a stream is untrusted): 0, or -1 naming the column and the row. */
static int
check_columns(const rail_block *b, const char *t)
{
	if (strcmp(t, "psd") == 0)
		return rail_psd_check(b);
	if (strcmp(t, "peaks") == 0)
		return rail_peaks_check(b);
	if (strcmp(t, "matches") == 0)
		return rail_matches_check(b);
	if (strcmp(t, "predictions") == 0)
		return rail_predictions_check(b);
	return 0;
}

int
rail_report_add(rail_report *r, rail_block *b)
{
	const char *t = rail_block_table(b);
	rail_block **slot;
	struct rrec *c;
	int again;

	if (strcmp(t, "fit") == 0) {
		rail_block_free(r->fit);
		r->fit = b;
		return 0;
	}
	if (strcmp(t, "summary") == 0) {
		double d = rail_report_meta(b, "wheel_diameter_m");

		if (d > 0)
			r->wheel_d = d;
		rail_block_free(b);
		return 0;
	}
	if (check_columns(b, t) < 0) {
		char pre[512];

		snprintf(pre, sizeof pre, "record %s", rail_block_record(b));
		rail_error_prefix(pre);
		rail_block_free(b);
		return -1;
	}
	if (strcmp(t, "psd") != 0 && strcmp(t, "peaks") != 0 &&
	    strcmp(t, "matches") != 0 && strcmp(t, "predictions") != 0) {
		rail_block_free(b);
		return 0;
	}
	/* A block given twice counts once; another of the same name is
	 * not taken for it.  A block is checked before it is in the set: one
	 * refused leaves the place to its record's corrected block. */
	again = 0;
	if (((strcmp(t, "peaks") == 0 || strcmp(t, "matches") == 0) &&
	    rail_block_rows_distinct(b, "freq_hz") < 0) ||
	    (again = rail_blockset_add(r->seen, b)) != 0) {
		if (again == 2)
			r->nconflicts++;
		else if (again == 0) {
			char pre[512];

			snprintf(pre, sizeof pre, "record %s",
			    rail_block_record(b));
			rail_error_prefix(pre);
		}
		rail_block_free(b);
		return again == 1 ? 1 : -1;
	}
	if ((c = find_rec(r, rail_block_record(b))) == NULL) {
		rail_block_free(b);
		return -1;
	}
	slot = strcmp(t, "psd") == 0 ? &c->psd : strcmp(t, "peaks") == 0 ?
	    &c->peaks : strcmp(t, "matches") == 0 ? &c->matches : &c->pred;
	rail_block_free(*slot);
	*slot = b;
	return 0;
}

char *
rail_report_db(char *buf, size_t size, double v)
{
	if (isnan(v))
		snprintf(buf, size, "-");
	else if (isinf(v))
		snprintf(buf, size, "%sinf", v < 0 ? "-" : "");
	else
		snprintf(buf, size, "%.1f", v);
	return buf;
}

/* The units railmodel(1) and the paper read the parameters in. */
static const struct {
	const char *name, *unit;
	double factor;
} param_units[] = {
	{ "EI", "MN m²", 1e6 }, { "GA", "MN", 1e6 }, { "kappa", "", 1 },
	{ "rhoA", "kg/m", 1 }, { "rhoI", "kg m", 1 }, { "s", "MN/m²", 1e6 },
	{ "eta_s", "", 1 }, { "eta_rail", "", 1 }, { "mb", "kg", 1 },
	{ "Jb", "kg m²", 1 }, { "mt", "kg", 1 }, { "Jt", "kg m²", 1 },
	{ "mw", "kg", 1 }, { "a", "m", 1 }, { "b", "m", 1 },
	{ "k1", "MN/m", 1e6 }, { "c1", "kN s/m", 1e3 }, { "k2", "MN/m", 1e6 },
	{ "c2", "kN s/m", 1e3 }, { "kc", "GN/m", 1e9 }, { "fra_k", "", 1 },
	{ "fra_Av", "µm", 1e-6 }, { "fra_Oc", "rad/m", 1 },
};

const char *
rail_report_param_unit(const char *name, double *factor)
{
	rail_params probe;
	const char *n, *unit;
	double v;
	size_t i;

	*factor = 1;
	for (i = 0; i < sizeof param_units / sizeof param_units[0]; i++)
		if (strcmp(param_units[i].name, name) == 0) {
			*factor = param_units[i].factor;
			return param_units[i].unit;
		}
	/* Another parameter: its SI unit, as railmodel(1) lists it. */
	memset(&probe, 0, sizeof probe);
	for (i = 0; (n = rail_params_entry(&probe, i, &unit, &v)) != NULL; i++)
		if (strcmp(n, name) == 0)
			return strcmp(unit, "1") == 0 ? "" : unit;
	return "";
}

char *
rail_report_length_sd(char *buf, size_t size, double sd_m)
{
	if (!(sd_m >= 0))
		snprintf(buf, size, "-");
	else if (sd_m < 5e-5)
		snprintf(buf, size, "< 0.1 mm");
	else if (sd_m < 0.1)
		snprintf(buf, size, "%.1f mm", 1e3 * sd_m);
	else
		snprintf(buf, size, "%.3f m", sd_m);
	return buf;
}

size_t
rail_report_nmatched(const rail_report *r)
{
	size_t i, n = 0;

	for (i = 0; i < r->n; i++)
		n += r->r[i].matches != NULL;
	return n;
}

size_t
rail_report_nrecords(const rail_report *r)
{
	return r->n;
}

const char *
rail_report_psd_note(const rail_report *r)
{
	return r->psd_note;
}

size_t
rail_report_nconflicts(const rail_report *r)
{
	return r->nconflicts;
}

int
rail_report_namecmp(const char *a, const char *b)
{
	return rail_namecmp(a, b);
}

static int
rec_cmp(const void *x, const void *y)
{
	return rail_report_namecmp(((const struct rrec *)x)->name,
	    ((const struct rrec *)y)->name);
}

const double *
rail_report_col(const rail_block *b, const char *name)
{
	long j;

	if (b == NULL || (j = rail_block_find_column(b, name)) < 0)
		return NULL;
	return rail_block_column(b, (size_t)j);
}

double
rail_report_val(const rail_block *b, const char *name, size_t i)
{
	const double *c = rail_report_col(b, name);

	return c != NULL && i < rail_block_nrows(b) ? c[i] : NAN;
}

double
rail_report_meta(const rail_block *b, const char *key)
{
	double v;

	if (b == NULL || rail_block_get(b, key) == NULL ||
	    rail_block_get_double(b, key, &v) < 0) {
		rail_error_clear();
		return NAN;
	}
	return v;
}

struct spred {
	rail_prediction p;
	int seen;
};

static int
spred_cmp(const void *x, const void *y)
{
	const struct spred *a = x, *b = y;
	int c = rail_prediction_cmp(&a->p, &b->p);

	return c != 0 ? c : (a->p.kind > b->p.kind) - (a->p.kind < b->p.kind);
}

/* Add q unless it is there (same kind, frequency, spacing and order):
 * then it is seen when either is. */
static int
pred_push(struct spred **p, size_t *n, size_t *cap, const rail_prediction *q,
    int seen)
{
	size_t j;

	for (j = 0; j < *n; j++)
		if ((*p)[j].p.kind == q->kind &&
		    (*p)[j].p.freq_hz == q->freq_hz &&
		    (*p)[j].p.spacing_m == q->spacing_m &&
		    (*p)[j].p.order == q->order) {
			(*p)[j].seen |= seen;
			return 0;
		}
	if (*n == *cap) {
		size_t c = *cap ? 2 * *cap : 16;
		struct spred *v = rail_realloc(*p, c * sizeof *v);

		if (v == NULL)
			return -1;
		*p = v;
		*cap = c;
	}
	(*p)[*n].p = *q;
	(*p)[(*n)++].seen = seen;
	return 0;
}

/* Was a peak of matches paired with q?  The matches rows carry the
 * prediction's own numbers, so equality is exact. */
static int
met(const rail_block *m, const rail_prediction *q)
{
	size_t i, n = rail_block_nrows(m);

	for (i = 0; i < n; i++) {
		double k = rail_report_val(m, "pred_kind", i);

		if (rail_report_val(m, "pred_hz", i) == q->freq_hz &&
		    rail_report_val(m, "spacing_m", i) == q->spacing_m &&
		    rail_report_val(m, "order", i) == q->order &&
		    (isnan(k) ? q->kind == RAIL_PRED_INTERFERENCE :
		    k == q->kind))
			return 1;
	}
	return 0;
}

/* A kind code of a table: nan (an older table) is the interference. */
static int
kind_of(double k)
{
	return isfinite(k) && k >= 0 && k <= 1000 ? (int)k :
	    RAIL_PRED_INTERFERENCE;
}

int
rail_report_predictions(const struct rrec *rec, rail_prediction **out,
    int **seen,
    size_t *n)
{
	const rail_block *b = rec->pred != NULL ? rec->pred : rec->matches;
	const double *obs = rail_report_col(rec->pred, "observed");
	rail_prediction q;
	struct spred *p = NULL;
	size_t i, m, cap = 0;

	*out = NULL;
	if (seen != NULL)
		*seen = NULL;
	*n = 0;
	if (b == NULL)
		return 0;
	/* Without a predictions table (railmatch before it wrote one), the
	 * matches' prediction_N strings, else the predictions the peaks
	 * met; what was seen, from the matches rows. */
	for (i = 0; rec->pred == NULL && i < rail_block_nmeta(b); i++) {
		const char *k = rail_block_meta_key(b, i), *v, *kk;

		if (strncmp(k, "prediction_", 11) != 0 ||
		    sscanf(v = rail_block_meta_value(b, i), "freq_hz=%lf "
		    "order=%d spacing_m=%lf", &q.freq_hz, &q.order,
		    &q.spacing_m) != 3 || !isfinite(q.freq_hz))
			continue;
		q.eta_r_mag = q.amplification = NAN;
		if ((kk = strstr(v, "eta_r_mag=")) != NULL)
			q.eta_r_mag = strtod(kk + 10, NULL);
		if ((kk = strstr(v, "amplification=")) != NULL)
			q.amplification = strtod(kk + 14, NULL);
		q.kind = (kk = strstr(v, " kind=")) != NULL ?
		    kind_of(strtod(kk + 6, NULL)) : RAIL_PRED_INTERFERENCE;
		if (pred_push(&p, n, &cap, &q, met(b, &q)) < 0)
			goto fail;
	}
	m = *n > 0 ? 0 : rail_block_nrows(b);
	for (i = 0; i < m; i++) {
		double ov;

		q.freq_hz = rail_report_val(b, rec->pred != NULL ? "freq_hz" :
		    "pred_hz", i);
		ov = rail_report_val(b, "order", i);
		q.order = isfinite(ov) && fabs(ov) < 1e6 ? (int)ov : 0;
		q.spacing_m = rail_report_val(b, "spacing_m", i);
		q.eta_r_mag = rail_report_val(b, "eta_r_mag", i);
		q.amplification = rail_report_val(b, "amplification", i);
		q.kind = kind_of(rail_report_val(b, rec->pred != NULL ? "kind" :
		    "pred_kind", i));
		if (!isfinite(q.freq_hz))
			continue;
		if (pred_push(&p, n, &cap, &q, rec->pred == NULL ? 1 :
		    obs != NULL ? obs[i] != 0 : rec->matches != NULL &&
		    met(rec->matches, &q)) < 0)
			goto fail;
	}
	if (*n > 1)
		qsort(p, *n, sizeof *p, spred_cmp);
	if (*n > 0) {
		if ((*out = rail_calloc(*n, sizeof **out)) == NULL ||
		    (seen != NULL && (*seen = rail_calloc(*n,
		    sizeof **seen)) == NULL))
			goto fail;
		for (i = 0; i < *n; i++) {
			(*out)[i] = p[i].p;
			if (seen != NULL)
				(*seen)[i] = p[i].seen;
		}
	}
	free(p);
	return 0;
fail:
	free(p);
	free(*out);
	*out = NULL;
	*n = 0;
	return -1;
}

int
rail_report_prepare(rail_report *r)
{
	rail_campaign *c = NULL;
	rail_tolerance tol;
	size_t i;
	int first = 1;

	if (!r->sorted && r->n > 1)
		qsort(r->r, r->n, sizeof *r->r, rec_cmp);
	r->sorted = 1;
	if (rail_report_nmatched(r) == 0)
		return rail_fail("no matches table (run railpeaks | railmatch "
		    "first)");
	rail_block_free(r->summary);
	r->summary = NULL;
	for (i = 0; i < r->n; i++) {
		const struct rrec *q = &r->r[i];
		rail_prediction *p;
		size_t np;
		int rc;

		if (q->matches == NULL)
			continue;
		if (first) {
			rail_block_tolerance(q->matches, &tol);
			r->tol = tol;
			if ((c = rail_campaign_new(&tol)) == NULL)
				return -1;
			if (r->wheel_d > 0)
				rail_campaign_set_wheel_diameter(c,
				    r->wheel_d);
			first = 0;
		}
		if (rail_report_predictions(q, &p, NULL, &np) < 0) {
			rail_campaign_free(c);
			return -1;
		}
		rc = rail_campaign_add(c, q->matches, p, np,
		    rail_block_df(q->matches));
		free(p);
		if (rc < 0) {
			rail_campaign_free(c);
			return -1;
		}
	}
	r->summary = rail_campaign_summary(c);
	rail_campaign_free(c);
	return r->summary == NULL ? -1 : 0;
}

void
rail_report_spacing_name(char *buf, size_t size, double spacing_m,
    double half_wheelbase)
{
	if (isfinite(half_wheelbase) &&
	    fabs(spacing_m - 2 * half_wheelbase) <= 1e-3)
		snprintf(buf, size, "%.2f m wheelbase", spacing_m);
	else
		snprintf(buf, size, "%.2f m spacing", spacing_m);
}

void
rail_report_explain(char *buf, size_t size, int order, double spacing_m,
    double half_wheelbase, double pred_hz, double amplification)
{
	char sp[64];

	rail_report_spacing_name(sp, sizeof sp, spacing_m, half_wheelbase);
	snprintf(buf, size, "n=%d interference of the %s, predicted %.1f Hz, "
	    "x%.1f", order, sp, pred_hz, amplification);
}

void
rail_report_explain_pinned(char *buf, size_t size, double span_m,
    double pred_hz)
{
	snprintf(buf, size, "pinned-pinned resonance, d = %.2f m, predicted "
	    "%.1f Hz", span_m, pred_hz);
}

int
rail_report_int(double v)
{
	return rail_int_of(v);
}

void
rail_report_peak_explanation(char *buf, size_t size, const rail_block *m,
    size_t i, double half_wheelbase)
{
	double ph = rail_report_val(m, "pred_hz", i);

	if (!isfinite(ph))
		snprintf(buf, size, "unexplained");
	else if (rail_report_val(m, "pred_kind", i) == RAIL_PRED_PINNED_PINNED)
		rail_report_explain_pinned(buf, size, rail_report_val(m,
		    "spacing_m", i), ph);
	else
		rail_report_explain(buf, size,
		    rail_report_int(rail_report_val(m,
		    "order", i)), rail_report_val(m, "spacing_m", i),
		    half_wheelbase, ph, rail_report_val(m, "amplification", i));
}

void
rail_report_record_explanation(const rail_report *r, const struct rrec *q,
    size_t i, char *buf, size_t size, int *wl)
{
	const rail_block *m = q->matches, *s = r->summary;
	double V = rail_report_meta(m, "speed_mps");
	double f = rail_report_val(m, "freq_hz", i), ord;
	char own[256], lam[160], po[48];
	long k;

	rail_report_peak_explanation(own, sizeof own, m, i,
	    rail_report_meta(m, "param_b"));
	*wl = 0;
	if (s == NULL || (k = rail_wavelength_row(s, &r->tol, V, f,
	    rail_block_df(m))) < 0) {
		snprintf(buf, size, "%s", own);
		return;
	}
	*wl = 1;
	ord = rail_report_val(s, "polygon_order", (size_t)k);
	snprintf(po, sizeof po, ", polygon order %.1f", ord);
	snprintf(lam, sizeof lam, "fixed wavelength %.4f m, in %.0f of %.0f "
	    "records%s", rail_report_val(s, "wavelength_mean_m", (size_t)k),
	    rail_report_val(s, "n_observed", (size_t)k),
	    rail_report_val(s, "n_records", (size_t)k), isfinite(ord) ? po :
	    "");
	if (!isfinite(rail_report_val(m, "pred_hz", i))) {
		snprintf(buf, size, "%s", lam);
		return;
	}
	/* Both: the campaign's evidence first. */
	if (rail_wavelength_first(s, (size_t)k, rail_report_int(
	    rail_report_val(m, "pred_kind", i)), rail_report_val(m,
	    "spacing_m", i), rail_report_val(m, "pred_hz", i)))
		snprintf(buf, size, "%s; or %s", lam, own);
	else
		snprintf(buf, size, "%s; or %s", own, lam);
}

size_t
rail_report_nwavelength(const rail_report *r, const struct rrec *q)
{
	size_t i, n = rail_block_nrows(q->matches), k = 0;
	char buf[8];
	int on;

	for (i = 0; r->summary != NULL && i < n; i++) {
		rail_report_record_explanation(r, q, i, buf, sizeof buf, &on);
		k += on;
	}
	return k;
}

void
rail_report_row_name(char *buf, size_t size, const rail_block *s, size_t i,
    double half_wheelbase)
{
	if (rail_report_val(s, "kind", i) == RAIL_PRED_PINNED_PINNED)
		snprintf(buf, size, "pinned-pinned %.2f m",
		    rail_report_val(s, "spacing_m", i));
	else
		rail_report_spacing_name(buf, size, rail_report_val(s,
		    "spacing_m", i),
		    half_wheelbase);
}

double
rail_report_campaign_b(const rail_report *r)
{
	size_t i;

	for (i = 0; i < r->n; i++)
		if (r->r[i].matches != NULL)
			return rail_report_meta(r->r[i].matches, "param_b");
	return NAN;
}

int
rail_report_explained(const rail_block *m, size_t i)
{
	return isfinite(rail_report_val(m, "pred_hz", i));
}

size_t
rail_report_nexplained(const rail_block *m)
{
	size_t i, n = 0;

	for (i = 0; m != NULL && i < rail_block_nrows(m); i++)
		n += (size_t)rail_report_explained(m, i);
	return n;
}

void
rail_report_counts(const rail_report *r, size_t *nrec, size_t *npeaks,
    size_t *nexplained)
{
	size_t i;

	*nrec = *npeaks = *nexplained = 0;
	for (i = 0; i < r->n; i++) {
		const rail_block *m = r->r[i].matches;

		if (m == NULL)
			continue;
		(*nrec)++;
		*npeaks += rail_block_nrows(m);
		*nexplained += rail_report_nexplained(m);
	}
}

void
rail_report_fit_entry(const rail_block *fit, const char *name, double *v,
    double *lo, double *hi, const char **status)
{
	char key[160];

	snprintf(key, sizeof key, "fit_%s", name);
	*v = rail_report_meta(fit, key);
	snprintf(key, sizeof key, "fit_%s_lo", name);
	*lo = rail_report_meta(fit, key);
	snprintf(key, sizeof key, "fit_%s_hi", name);
	*hi = rail_report_meta(fit, key);
	snprintf(key, sizeof key, "fit_%s_status", name);
	*status = rail_block_get(fit, key);
}

const char *
rail_report_fit_param(const rail_block *fit, size_t *i)
{
	static const char *const tail[] = { "_lo", "_hi", "_start",
	    "_status" };
	size_t n = rail_block_nmeta(fit), j;

	for (; fit != NULL && *i < n; (*i)++) {
		const char *k = rail_block_meta_key(fit, *i);
		size_t len = strlen(k);
		int other = 0;

		if (strncmp(k, "fit_", 4) != 0 || len == 4)
			continue;
		for (j = 0; j < sizeof tail / sizeof tail[0]; j++)
			if (len > strlen(tail[j]) && strcmp(k + len -
			    strlen(tail[j]), tail[j]) == 0)
				other = 1;
		if (!other)
			return rail_block_meta_key(fit, (*i)++) + 4;
	}
	return NULL;
}

/*
 * s at buf + len, %XX-escaped as railstore ls shows it (control
 * characters, bytes not UTF-8, and for a value '%' too: a name or a
 * source never moves the terminal's cursor or splits a line), cut to
 * the room left: the new length.
 */
size_t
rail_report_put_escaped(char *buf, size_t size, size_t len, const char *s,
    unsigned how)
{
	char tmp[3 * 1024];
	size_t n = strlen(s), m;

	if (len >= size)
		return len;
	if (n > 1024)
		for (n = 1024; n > 0 && ((unsigned char)s[n] & 0xc0) == 0x80;
		    n--)
			;
	m = rail_escape_n(s, n, how | RAIL_ESC_NOT_UTF8, tmp);
	if (m > size - len - 1) {
		/* Cut between whole characters and whole %XX. */
		m = size - len - 1;
		while (m > 0 && ((unsigned char)tmp[m] & 0xc0) == 0x80)
			m--;
		if (m >= 1 && tmp[m - 1] == '%')
			m -= 1;
		else if (m >= 2 && tmp[m - 2] == '%')
			m -= 2;
	}
	memcpy(buf + len, tmp, m);
	buf[len + m] = '\0';
	return len + m;
}

void
rail_report_heading_parts(const struct rrec *rec, const char **src,
    const char **ch, double *speed_mps)
{
	const rail_block *b = rec->matches ? rec->matches : rec->psd;

	*src = b ? rail_block_get(b, "source") : NULL;
	*ch = b ? rail_block_get(b, "channel") : NULL;
	*speed_mps = rail_report_meta(b, "speed_mps");
}

void
rail_report_heading(const struct rrec *rec, char *buf, size_t size)
{
	const char *src, *ch;
	double v;
	size_t len = 0;

	rail_report_heading_parts(rec, &src, &ch, &v);
	buf[0] = '\0';
	if (src != NULL)
		len = rail_report_put_escaped(buf, size, len, src,
		    RAIL_ESC_PERCENT);
	if (ch != NULL && len < size) {
		len += (size_t)snprintf(buf + len, size - len, "%schannel ",
		    len ? ", " : "");
		len = rail_report_put_escaped(buf, size, len, ch,
		    RAIL_ESC_PERCENT);
	}
	if (isfinite(v) && len < size)
		snprintf(buf + len, size - len, "%s%.1f km/h", len ? ", " : "",
		    v * 3.6);
}

/* ---- text ---- */

/* Where to break the first w columns of s (b bytes): after the last
 * "; " past the middle, else the last space, else the last '/' (a record
 * name's folders); else at w.  The bytes of the first line. */
static size_t
break_at(const char *s, size_t b)
{
	static const char seps[] = { ';', ' ', '/' };
	size_t i, k;

	for (i = 0; i < sizeof seps; i++)
		for (k = b; k > b / 2; k--)
			if (s[k - 1] == seps[i] && (seps[i] != ';' ||
			    s[k] == ' '))
				return seps[i] == ';' ? k + 1 : k;
	return b;
}

/* A line, broken where it would pass the column limit (names only are
 * that long), between words or folders where it can: the rest follows
 * on lines indented by ind. */
static void
put_wrapped(FILE *out, const char *s, int ind)
{
	size_t w = RAIL_REPORT_COLUMNS, first = 1, b, e;

	/* Terminal columns (East Asian wide characters take two): never a
	 * line cut inside a character. */
	while (rail_utf8_columns(s) > w) {
		b = break_at(s, rail_utf8_columns_prefix(s, w));
		for (e = b; e > 0 && s[e - 1] == ' '; e--)
			;
		fprintf(out, "%.*s\n%*s", (int)e, s, ind, "");
		s += b;
		if (first) {
			w -= (size_t)ind;
			first = 0;
		}
	}
	fprintf(out, "%s\n", s);
}

static const char *
sig_word(double v)
{
	return isnan(v) ? "-" : v != 0 ? "yes" : "no";
}

static void
text_record(FILE *out, const rail_report *r, const struct rrec *q)
{
	const rail_block *m = q->matches;
	size_t i, n = rail_block_nrows(m), nexp = rail_report_nexplained(m);
	size_t nwl = rail_report_nwavelength(r, q);
	char head[1024], nm[1024], what[512], line[1200], wl[64] = "";
	int on;

	rail_report_heading(q, head, sizeof head);
	rail_report_put_escaped(nm, sizeof nm, 0, q->name, 0);
	put_wrapped(out, nm, 2);
	if (nwl > 0)
		snprintf(wl, sizeof wl, ", %zu on a fixed wavelength", nwl);
	snprintf(line, sizeof line, "  %s%s%zu peak%s, %zu explained%s", head,
	    *head ? "; " : "", n, n == 1 ? "" : "s", nexp, wl);
	put_wrapped(out, line, 4);
	if (n == 0) {
		fputc('\n', out);
		return;
	}
	fprintf(out, "  %10s  %7s  %4s  %s\n", "freq (Hz)", "prom dB",
	    "sig", "explanation");
	for (i = 0; i < n; i++) {
		double pr = rail_report_val(m, "prominence_db", i);
		char prom[32];

		rail_report_record_explanation(r, q, i, what, sizeof what, &on);
		rail_report_db(prom, sizeof prom, pr);
		snprintf(line, sizeof line, "  %10.1f  %7s  %4s  %s",
		    rail_report_val(m, "freq_hz", i), prom,
		    sig_word(rail_report_val(m, "significant", i)), what);
		put_wrapped(out, line, 24);
	}
	fputc('\n', out);
}

/* The summary's rows of kind 2: peaks of a fixed wavelength V/f. */
static void
text_wavelengths(FILE *out, const rail_block *s)
{
	size_t i, n = rail_block_nrows(s), k = 0;
	char sd[48], po[48], line[512], db[32];

	for (i = 0; i < n; i++) {
		double lsd = rail_report_val(s, "wavelength_std_m", i);
		double ord = rail_report_val(s, "polygon_order", i);

		if (rail_report_val(s, "kind", i) != 2)
			continue;
		if (k++ == 0)
			fprintf(out, "Fixed wavelengths (f = V / lambda: "
			    "corrugation, wheel polygons):\n");
		snprintf(sd, sizeof sd, ", sd ");
		rail_report_length_sd(sd + 5, sizeof sd - 5, lsd);
		snprintf(po, sizeof po, ", polygon order %.1f", ord);
		snprintf(line, sizeof line, "  lambda %.4f m%s%s in %.0f of "
		    "%.0f records, %.1f Hz mean, prominence %s dB",
		    rail_report_val(s, "wavelength_mean_m", i), isfinite(lsd) ?
		    sd : "", isfinite(ord) ? po : "",
		    rail_report_val(s, "n_observed", i),
		    rail_report_val(s, "n_records", i),
		    rail_report_val(s, "freq_mean_hz", i), rail_report_db(db,
		    sizeof db, rail_report_val(s, "prominence_mean_db", i)));
		put_wrapped(out, line, 4);
	}
	if (k > 0)
		fputc('\n', out);
}

int
rail_report_fit_alt(const rail_block *fit, const char *name, char *buf,
    size_t size)
{
	char key[160], nm[128];
	double v, lo, hi;

	snprintf(key, sizeof key, "alt_%s", name);
	if (isnan(v = rail_report_meta(fit, key)))
		return 0;
	snprintf(key, sizeof key, "alt_%s_lo", name);
	lo = rail_report_meta(fit, key);
	snprintf(key, sizeof key, "alt_%s_hi", name);
	hi = rail_report_meta(fit, key);
	rail_report_put_escaped(nm, sizeof nm, 0, name, 0);
	snprintf(buf, size, "or %s = %.4g (95 %%: %.4g to %.4g): the peaks "
	    "cannot tell which", nm, v, lo, hi);
	return 1;
}

int
rail_report_fit_assumes(const rail_block *fit, const char *name, size_t k,
    char *buf, size_t size)
{
	char key[160], held[64], hn[128], nm[128];
	const char *p;
	size_t n, len;
	double e, v;

	snprintf(key, sizeof key, "assumes_%s", name);
	if (k >= 3 || (p = rail_block_get(fit, key)) == NULL ||
	    strcmp(p, "none") == 0)
		return 0;
	for (n = 0; *p != '\0' && n < k; n++)
		p += strcspn(p, ",") + (p[strcspn(p, ",")] == ',');
	if (*p == '\0')
		return 0;
	len = strcspn(p, ",");
	snprintf(held, sizeof held, "%.*s", (int)len, p);
	rail_report_put_escaped(hn, sizeof hn, 0, held, 0);
	rail_report_put_escaped(nm, sizeof nm, 0, name, 0);
	snprintf(key, sizeof key, "sens_%s_%s", name, held);
	e = rail_report_meta(fit, key);
	snprintf(key, sizeof key, "param_%s", held);
	v = rail_report_meta(fit, key);
	/* Per percent: the elasticity is the fit's slope, and a large one
	 * is far from proportional over 20 %. */
	snprintf(buf, size, "assumes %s = %.4g: 1 %% more %s moves %s by "
	    "%+.2g %%", hn, v, hn, nm, 100 * (pow(1.01, e) - 1));
	return 1;
}

/* A fit's lines under a parameter: its other fit, what it assumes. */
static void
text_fit_notes(FILE *out, const rail_block *fit, const char *name)
{
	char line[512], ind[520];
	size_t k;

	if (rail_report_fit_alt(fit, name, line, sizeof line)) {
		snprintf(ind, sizeof ind, "    %s", line);
		put_wrapped(out, ind, 6);
	}
	for (k = 0; rail_report_fit_assumes(fit, name, k, line, sizeof line);
	    k++) {
		snprintf(ind, sizeof ind, "    %s", line);
		put_wrapped(out, ind, 6);
	}
}

/* railfit's fit: each parameter with its interval, the residuals. */
static void
text_fit(FILE *out, const rail_block *fit)
{
	const char *name, *st;
	size_t i = 0;
	char line[512], nm[128];
	double v, lo, hi, k, nout;

	if (fit == NULL)
		return;
	nout = rail_report_meta(fit, "n_outliers");
	fprintf(out, "\nFit (railfit), %.0f peaks used of %.0f paired, "
	    "%.0f outlier%s; residual rms %.2f Hz:\n",
	    rail_report_meta(fit, "n_used"), rail_report_meta(fit, "n_paired"),
	    nout, nout == 1 ? "" : "s", rail_report_meta(fit,
	    "residual_rms_hz"));
	while ((name = rail_report_fit_param(fit, &i)) != NULL) {
		const char *u = rail_report_param_unit(name, &k);
		const char *sp = *u ? " " : "";

		rail_report_fit_entry(fit, name, &v, &lo, &hi, &st);
		rail_report_put_escaped(nm, sizeof nm, 0, name, 0);
		snprintf(line, sizeof line, "  %s = %.4g%s%s (95 %%: %.4g to "
		    "%.4g%s%s)%s%s", nm, v / k, sp, u, lo / k, hi / k, sp, u,
		    st ? ", " : "", st ? st : "");
		put_wrapped(out, line, 4);
		text_fit_notes(out, fit, name);
	}
}

static void
text_summary(FILE *out, const rail_report *r)
{
	const rail_block *s = r->summary;
	size_t i, n = rail_block_nrows(s), nun = 0, nrec, npk, nexp, nwl;
	double b = rail_report_campaign_b(r);
	char sp[64], meas[96], line[512], db[32];

	rail_report_counts(r, &nrec, &npk, &nexp);
	for (i = 0, nwl = 0; i < r->n; i++)
		if (r->r[i].matches != NULL)
			nwl += rail_report_nwavelength(r, &r->r[i]);
	if (nwl > 0)
		snprintf(meas, sizeof meas, ", %zu on a fixed wavelength", nwl);
	fprintf(out, "Campaign: %zu record%s, %zu peak%s, %zu explained%s\n",
	    nrec, nrec == 1 ? "" : "s", npk, npk == 1 ? "" : "s", nexp,
	    nwl > 0 ? meas : "");
	fprintf(out, "  %11s  %-4s %-20s %8s   %s\n", "predicted", "n",
	    "spacing", "seen", "measured: mean, sd; prominence");
	for (i = 0; i < n; i++) {
		double nr = rail_report_val(s, "n_records", i);
		double no = rail_report_val(s, "n_observed", i);
		double fm = rail_report_val(s, "freq_mean_hz", i);
		double fsd = rail_report_val(s, "freq_std_hz", i);
		double pm = rail_report_val(s, "prominence_mean_db", i);
		double kind = rail_report_val(s, "kind", i);

		nun += kind == 1;
		if (kind != RAIL_PRED_INTERFERENCE &&
		    kind != RAIL_PRED_PINNED_PINNED)
			continue;
		rail_report_row_name(sp, sizeof sp, s, i, b);
		rail_report_db(db, sizeof db, pm);
		if (no > 0 && isfinite(fsd))
			snprintf(meas, sizeof meas, "%.1f Hz, sd %.1f Hz; %s dB",
			    fm, fsd, db);
		else if (no > 0)
			snprintf(meas, sizeof meas, "%.1f Hz; %s dB", fm, db);
		else
			snprintf(meas, sizeof meas, "not seen");
		snprintf(line, sizeof line, "  %8.1f Hz  n=%-2d %-20s %3.0f of "
		    "%-3.0f  %s", rail_report_val(s, "pred_hz", i),
		    rail_report_int(rail_report_val(s, "order", i)), sp, no, nr,
		    meas);
		put_wrapped(out, line, 4);
	}
	fputc('\n', out);
	text_wavelengths(out, s);
	if (nun == 0)
		fprintf(out, "Recurring unexplained peaks: none (a peak at the "
		    "same frequency in two records or more)\n");
	else
		fprintf(out, "Recurring unexplained peaks:\n");
	for (i = 0; i < n; i++) {
		double fsd = rail_report_val(s, "freq_std_hz", i);

		if (rail_report_val(s, "kind", i) != 1)
			continue;
		snprintf(meas, sizeof meas, ", sd %.1f Hz", fsd);
		snprintf(line, sizeof line, "  %7.1f Hz%s in %.0f of %.0f "
		    "records, prominence %s dB",
		    rail_report_val(s, "freq_mean_hz", i),
		    isfinite(fsd) ? meas : "",
		    rail_report_val(s, "n_observed", i),
		    rail_report_val(s, "n_records", i), rail_report_db(db,
		    sizeof db, rail_report_val(s, "prominence_mean_db", i)));
		put_wrapped(out, line, 4);
	}
	text_fit(out, r->fit);
}

int
rail_report_text(rail_report *r, FILE *out)
{
	size_t i;

	if (rail_report_prepare(r) < 0)
		return -1;
	for (i = 0; i < r->n; i++)
		if (r->r[i].matches != NULL)
			text_record(out, r, &r->r[i]);
	text_summary(out, r);
	if (ferror(out))
		return rail_fail("write error");
	return 0;
}
