/*
 * railreport's model and its text.  A record of the report is the tables
 * of one record name (psd, peaks, matches, predictions); the campaign
 * summary is recomputed from the records given with railmatch's own
 * rail_campaign, from each record's matches and predictions tables, so
 * that the summary of a selection (--record) is that selection's and the
 * same numbers come out of a store and of a stream.
 */
#include "report_int.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

rail_report *
rail_report_new(void)
{
	return rail_calloc(1, sizeof(rail_report));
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

int
rail_report_add(rail_report *r, rail_block *b)
{
	const char *t = rail_block_table(b);
	rail_block **slot;
	struct rrec *c;

	if (strcmp(t, "psd") != 0 && strcmp(t, "peaks") != 0 &&
	    strcmp(t, "matches") != 0 && strcmp(t, "predictions") != 0) {
		rail_block_free(b);
		return 0;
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

int
rail_report_namecmp(const char *a, const char *b)
{
	const unsigned char *p = (const unsigned char *)a;
	const unsigned char *q = (const unsigned char *)b;

	while (*p != '\0' && *q != '\0') {
		if (isdigit(*p) && isdigit(*q)) {
			const unsigned char *pe, *qe;
			size_t lp, lq;
			int c;

			/* Leading zeros do not make a number larger. */
			while (*p == '0' && isdigit(p[1]))
				p++;
			while (*q == '0' && isdigit(q[1]))
				q++;
			for (pe = p; isdigit(*pe); pe++)
				;
			for (qe = q; isdigit(*qe); qe++)
				;
			lp = (size_t)(pe - p);
			lq = (size_t)(qe - q);
			if (lp != lq)
				return lp < lq ? -1 : 1;
			if ((c = memcmp(p, q, lp)) != 0)
				return c;
			p = pe;
			q = qe;
			continue;
		}
		if (*p != *q)
			return *p < *q ? -1 : 1;
		p++;
		q++;
	}
	if (*p != *q)
		return *p < *q ? -1 : 1;
	/* Equal but for leading zeros: fall back on the bytes. */
	return strcmp(a, b);
}

static int
rec_cmp(const void *x, const void *y)
{
	return rail_report_namecmp(((const struct rrec *)x)->name,
	    ((const struct rrec *)y)->name);
}

const double *
report_col(const rail_block *b, const char *name)
{
	long j;

	if (b == NULL || (j = rail_block_find_column(b, name)) < 0)
		return NULL;
	return rail_block_column(b, (size_t)j);
}

double
report_val(const rail_block *b, const char *name, size_t i)
{
	const double *c = report_col(b, name);

	return c != NULL && i < rail_block_nrows(b) ? c[i] : NAN;
}

double
report_meta(const rail_block *b, const char *key)
{
	double v;

	if (b == NULL || rail_block_get(b, key) == NULL ||
	    rail_block_get_double(b, key, &v) < 0) {
		rail_error_clear();
		return NAN;
	}
	return v;
}

static int
pred_push(rail_prediction **p, size_t *n, size_t *cap,
    const rail_prediction *q)
{
	if (*n == *cap) {
		size_t c = *cap ? 2 * *cap : 16;
		rail_prediction *v = rail_realloc(*p, c * sizeof *v);

		if (v == NULL)
			return -1;
		*p = v;
		*cap = c;
	}
	(*p)[(*n)++] = *q;
	return 0;
}

static int
predcmp(const void *x, const void *y)
{
	const rail_prediction *a = x, *b = y;

	if (a->freq_hz != b->freq_hz)
		return a->freq_hz < b->freq_hz ? -1 : 1;
	if (a->spacing_m != b->spacing_m)
		return a->spacing_m < b->spacing_m ? -1 : 1;
	return (a->order > b->order) - (a->order < b->order);
}

int
report_predictions(const struct rrec *rec, rail_prediction **out, size_t *n)
{
	const rail_block *b = rec->pred != NULL ? rec->pred : rec->matches;
	const char *fcol = rec->pred != NULL ? "freq_hz" : "pred_hz";
	rail_prediction q, *p = NULL;
	size_t i, j, m, cap = 0;

	*out = NULL;
	*n = 0;
	if (b == NULL)
		return 0;
	/* Without a predictions table (railmatch before it wrote one), the
	 * matches' prediction_N strings, else the predictions the peaks
	 * met. */
	for (i = 0; rec->pred == NULL && i < rail_block_nmeta(b); i++) {
		const char *k = rail_block_meta_key(b, i);

		if (strncmp(k, "prediction_", 11) != 0 ||
		    sscanf(rail_block_meta_value(b, i), "freq_hz=%lf order=%d "
		    "spacing_m=%lf eta_r_mag=%lf amplification=%lf",
		    &q.freq_hz, &q.order, &q.spacing_m, &q.eta_r_mag,
		    &q.amplification) != 5)
			continue;
		if (pred_push(&p, n, &cap, &q) < 0) {
			free(p);
			*n = 0;
			return -1;
		}
	}
	if (*n > 0) {
		qsort(p, *n, sizeof *p, predcmp);
		*out = p;
		return 0;
	}
	m = rail_block_nrows(b);
	for (i = 0; i < m; i++) {
		double k = rec->pred != NULL ? report_val(b, "kind", i) : 0;

		q.freq_hz = report_val(b, fcol, i);
		q.order = (int)report_val(b, "order", i);
		q.spacing_m = report_val(b, "spacing_m", i);
		q.eta_r_mag = report_val(b, "eta_r_mag", i);
		q.amplification = report_val(b, "amplification", i);
		/* Kinds other than the interference have no place in the
		 * campaign's tracks of Eq. 38. */
		if (!isfinite(q.freq_hz) || (isfinite(k) && k != 0))
			continue;
		for (j = 0; j < *n; j++)
			if (p[j].freq_hz == q.freq_hz &&
			    p[j].spacing_m == q.spacing_m &&
			    p[j].order == q.order)
				break;
		if (j < *n)
			continue;
		if (pred_push(&p, n, &cap, &q) < 0) {
			free(p);
			*n = 0;
			return -1;
		}
	}
	if (*n > 1)
		qsort(p, *n, sizeof *p, predcmp);
	*out = p;
	return 0;
}

/* The tolerance railmatch wrote ("max(2 bins, 3%)", "5 Hz", "2%"). */
static void
block_tolerance(const rail_block *b, rail_tolerance *t)
{
	const char *s = rail_block_get(b, "tolerance");
	char buf[64];
	size_t i, j = 0;

	t->abs_hz = t->rel = 0;
	if (s == NULL || strncmp(s, "max(", 4) == 0)
		return;
	for (i = 0; s[i] != '\0' && j + 1 < sizeof buf; i++)
		if (s[i] != ' ')
			buf[j++] = s[i];
	buf[j] = '\0';
	if (rail_tolerance_parse(buf, t) < 0) {
		t->abs_hz = t->rel = 0;
		rail_error_clear();
	}
}

static double
block_df(const rail_block *b)
{
	double df = report_meta(b, "df_hz"), fs, nfft;

	if (df > 0)
		return df;
	fs = report_meta(b, "fs_hz");
	nfft = report_meta(b, "nfft");
	return fs > 0 && nfft > 0 ? fs / nfft : 0;
}

int
report_prepare(rail_report *r)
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
			block_tolerance(q->matches, &tol);
			if ((c = rail_campaign_new(&tol)) == NULL)
				return -1;
			first = 0;
		}
		if (report_predictions(q, &p, &np) < 0) {
			rail_campaign_free(c);
			return -1;
		}
		rc = rail_campaign_add(c, q->matches, p, np,
		    block_df(q->matches));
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
report_spacing_name(char *buf, size_t size, double spacing_m,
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

	report_spacing_name(sp, sizeof sp, spacing_m, half_wheelbase);
	snprintf(buf, size, "n=%d interference of the %s, predicted %.1f Hz, "
	    "x%.1f", order, sp, pred_hz, amplification);
}

void
report_heading(const struct rrec *rec, char *buf, size_t size)
{
	const rail_block *b = rec->matches ? rec->matches : rec->psd;
	const char *src = b ? rail_block_get(b, "source") : NULL;
	const char *ch = b ? rail_block_get(b, "channel") : NULL;
	double v = report_meta(b, "speed_mps");
	size_t len = 0;

	buf[0] = '\0';
	if (src != NULL)
		len += (size_t)snprintf(buf + len, size - len, "%s", src);
	if (ch != NULL && len < size)
		len += (size_t)snprintf(buf + len, size - len, "%schannel %s",
		    len ? ", " : "", ch);
	if (isfinite(v) && len < size)
		snprintf(buf + len, size - len, "%s%.1f km/h", len ? ", " : "",
		    v * 3.6);
}

/* ---- text ---- */

/* A line, broken where it would pass the column limit (names only are
 * that long): the rest follows on lines indented by ind. */
static void
put_wrapped(FILE *out, const char *s, int ind)
{
	size_t len = strlen(s), w = RAIL_REPORT_COLUMNS, first = 1;

	while (len > w) {
		fprintf(out, "%.*s\n%*s", (int)w, s, ind, "");
		s += w;
		len -= w;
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
text_record(FILE *out, const struct rrec *q)
{
	const rail_block *m = q->matches;
	size_t i, n = rail_block_nrows(m), nexp = 0;
	double b = report_meta(m, "param_b");
	char head[1024], what[256], line[1200];

	for (i = 0; i < n; i++)
		nexp += isfinite(report_val(m, "pred_hz", i));
	report_heading(q, head, sizeof head);
	put_wrapped(out, q->name, 2);
	snprintf(line, sizeof line, "  %s%s%zu peak%s, %zu explained", head,
	    *head ? "; " : "", n, n == 1 ? "" : "s", nexp);
	put_wrapped(out, line, 4);
	if (n == 0) {
		fputc('\n', out);
		return;
	}
	fprintf(out, "  %10s  %7s  %4s  %s\n", "freq (Hz)", "prom dB",
	    "sig", "explanation");
	for (i = 0; i < n; i++) {
		double ph = report_val(m, "pred_hz", i);
		double pr = report_val(m, "prominence_db", i);
		char prom[32];

		if (isfinite(ph))
			rail_report_explain(what, sizeof what,
			    (int)report_val(m, "order", i),
			    report_val(m, "spacing_m", i), b, ph,
			    report_val(m, "amplification", i));
		else
			snprintf(what, sizeof what, "unexplained");
		if (isfinite(pr))
			snprintf(prom, sizeof prom, "%.1f", pr);
		else
			snprintf(prom, sizeof prom, "-");
		snprintf(line, sizeof line, "  %10.1f  %7s  %4s  %s",
		    report_val(m, "freq_hz", i), prom,
		    sig_word(report_val(m, "significant", i)), what);
		put_wrapped(out, line, 24);
	}
	fputc('\n', out);
}

/* The half wheelbase of the campaign's vehicle, from the first record. */
static double
campaign_b(const rail_report *r)
{
	size_t i;

	for (i = 0; i < r->n; i++)
		if (r->r[i].matches != NULL)
			return report_meta(r->r[i].matches, "param_b");
	return NAN;
}

static void
text_summary(FILE *out, const rail_report *r)
{
	const rail_block *s = r->summary;
	size_t i, n = rail_block_nrows(s), nun = 0, nrec, npk = 0, nexp = 0;
	double b = campaign_b(r);
	char sp[64], meas[96], line[512];

	nrec = rail_report_nmatched(r);
	for (i = 0; i < r->n; i++) {
		const rail_block *m = r->r[i].matches;
		size_t k;

		if (m == NULL)
			continue;
		npk += rail_block_nrows(m);
		for (k = 0; k < rail_block_nrows(m); k++)
			nexp += isfinite(report_val(m, "pred_hz", k));
	}
	fprintf(out, "Campaign: %zu record%s, %zu peak%s, %zu explained\n",
	    nrec, nrec == 1 ? "" : "s", npk, npk == 1 ? "" : "s", nexp);
	fprintf(out, "  %11s  %-4s %-18s %8s   %s\n", "predicted", "n",
	    "spacing", "seen", "measured: mean, sd; prominence");
	for (i = 0; i < n; i++) {
		double nr = report_val(s, "n_records", i);
		double no = report_val(s, "n_observed", i);
		double fm = report_val(s, "freq_mean_hz", i);
		double fsd = report_val(s, "freq_std_hz", i);
		double pm = report_val(s, "prominence_mean_db", i);

		if (report_val(s, "kind", i) != 0) {
			nun++;
			continue;
		}
		report_spacing_name(sp, sizeof sp, report_val(s, "spacing_m",
		    i), b);
		if (no > 0 && isfinite(fsd))
			snprintf(meas, sizeof meas, "%.1f Hz, sd %.1f Hz; %.1f dB",
			    fm, fsd, pm);
		else if (no > 0)
			snprintf(meas, sizeof meas, "%.1f Hz; %.1f dB", fm, pm);
		else
			snprintf(meas, sizeof meas, "not seen");
		snprintf(line, sizeof line, "  %8.1f Hz  n=%-2d %-18s %3.0f of "
		    "%-3.0f  %s", report_val(s, "pred_hz", i),
		    (int)report_val(s, "order", i), sp, no, nr, meas);
		put_wrapped(out, line, 4);
	}
	fputc('\n', out);
	if (nun == 0) {
		fprintf(out, "Recurring unexplained peaks: none (a peak at the "
		    "same frequency in two records or more)\n");
		return;
	}
	fprintf(out, "Recurring unexplained peaks:\n");
	for (i = 0; i < n; i++) {
		double fsd = report_val(s, "freq_std_hz", i);

		if (report_val(s, "kind", i) != 1)
			continue;
		snprintf(meas, sizeof meas, ", sd %.1f", fsd);
		snprintf(line, sizeof line, "  %7.1f Hz%s in %.0f of %.0f "
		    "records, prominence %.1f dB",
		    report_val(s, "freq_mean_hz", i), isfinite(fsd) ? meas : "",
		    report_val(s, "n_observed", i),
		    report_val(s, "n_records", i),
		    report_val(s, "prominence_mean_db", i));
		put_wrapped(out, line, 4);
	}
}

int
rail_report_text(rail_report *r, FILE *out)
{
	size_t i;

	if (report_prepare(r) < 0)
		return -1;
	for (i = 0; i < r->n; i++)
		if (r->r[i].matches != NULL)
			text_record(out, &r->r[i]);
	text_summary(out, r);
	if (ferror(out))
		return rail_fail("write error");
	return 0;
}
