/*
 * The report's pictures as figure models (lib/plot/figure.h), drawn by the
 * one engine that draws railplot's: a record's PSD with its confidence
 * band, peaks and predictions; the campaign's PSD (each curve when there
 * are a handful, else the median with its 10-90 % band); every peak
 * against the speed (km/h) with the predictions and the fixed wavelengths
 * as lines; the records as a waterfall by speed.  Ticks, label places, the
 * legend, the colours of the ramp and the SVG are the engine's; what is
 * here is what each picture shows.
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quantile.h"

#define HANDFUL 5	/* up to this many curves are drawn one by one */
#define SPEED_STEPS 48	/* points of a fixed-wavelength line */
#define LEFT_NAMED 4	/* records left out named, then a count */
#define NAME_W 230	/* px: a record's name in a legend, at most */

static const fig_rgb curve_rgb[HANDFUL] = {
	FIG_RGB(31, 119, 180), FIG_RGB(255, 127, 14), FIG_RGB(44, 160, 44),
	FIG_RGB(148, 103, 189), FIG_RGB(140, 86, 75)
};

double
rail_report_dbv(double v)
{
	return v > 0 ? 10 * log10(v) : NAN;
}

double
rail_report_x_top(const struct rrec *q, double fmax)
{
	double hi = rail_report_meta(q->peaks ? q->peaks : q->matches,
	    "band_hi_hz");

	return hi > 0 && 1.5 * hi < fmax ? 1.5 * hi : fmax;
}

static void
band_of(const struct rrec *q, double *lo, double *hi)
{
	const rail_block *b = q->peaks ? q->peaks : q->matches;

	*lo = rail_report_meta(b, "band_lo_hz");
	*hi = rail_report_meta(b, "band_hi_hz");
	if (!(*hi > *lo)) {
		*lo = 400;
		*hi = 1000;
	}
}

void
rail_report_pred_text(char *buf, size_t size, int kind, int order, double spacing)
{
	if (kind == RAIL_PRED_PINNED_PINNED)
		snprintf(buf, size, "pinned-pinned %.2f m", spacing);
	else
		snprintf(buf, size, "n=%d %.2f m", order, spacing);
}

/* A range with a margin of a twentieth of its span (at least pad). */
static void
padded(double *lo, double *hi, double pad, double dlo, double dhi)
{
	if (!isfinite(*lo) || !isfinite(*hi)) {
		*lo = dlo;
		*hi = dhi;
	}
	if (!(*hi > *lo))
		*hi = *lo + 1;
	pad = fmax(pad, 0.05 * (*hi - *lo));
	*lo -= pad;
	*hi += pad;
}

/* A new model of one panel; NULL when out of memory. */
static fig_model *
one_panel(const char *title, fig_panel **p)
{
	fig_model *m = fig_new(RAIL_REPORT_PIC_W, RAIL_REPORT_PIC_H);

	if (m == NULL)
		return NULL;
	m->title = fig_strdup(m, title);
	if ((*p = fig_add_panel(m)) == NULL) {
		fig_free(m);
		return NULL;
	}
	fig_panel_title(m, *p, title);
	return m;
}

/* The highest data point of panel p (world y) whose px x falls in the
 * legend's width: curves, the tops of bands, markers (their size above
 * them, in px through *extra); -INFINITY when none. */
static double
under_legend(const fig_panel *p, double *extra)
{
	double top = -INFINITY, x;
	size_t i, k;

	*extra = 0;
#define IN(xv) ((x = fig_px_x(p, (xv))) >= p->lx0 - 2 && x <= p->lx1 + 2)
	for (i = 0; i < p->ncurve; i++)
		for (k = 0; k < p->curve[i].n; k++)
			if (IN(p->curve[i].x[k]) && isfinite(p->curve[i].y[k]))
				top = fmax(top, p->curve[i].y[k]);
	for (i = 0; i < p->nband; i++)
		for (k = 0; k < p->band[i].n; k++)
			if (IN(p->band[i].x[k]) && isfinite(p->band[i].hi[k]))
				top = fmax(top, p->band[i].hi[k]);
	for (i = 0; i < p->nmarker; i++)
		if (IN(p->marker[i].x) && p->marker[i].y > top) {
			top = p->marker[i].y;
			*extra = 2 + 1.6 * p->marker[i].size;
		}
	/* A label written over its point needs its height above it. */
	for (i = 0; i < p->nlabel; i++)
		if (p->label[i].rot == 0 && IN(p->label[i].x) &&
		    p->label[i].y >= top) {
			top = p->label[i].y;
			*extra = 1.9 * p->label[i].size;
		}
#undef IN
	return top;
}

/* A label the engine could only place far from the point it names (more
 * than two heights of its text away) would name something else: it is
 * not drawn (the picture's <desc> keeps its words). */
static void
drop_far_labels(fig_panel *p)
{
	size_t i;

	for (i = 0; i < p->nlabel; i++) {
		fig_label *l = &p->label[i];
		double ax = fig_px_x(p, l->x), ay = fig_px_y(p, l->y);
		double dx = fmax(fmax(l->bx0 - ax, ax - l->bx1), 0);
		double dy = fmax(fmax(l->by0 - ay, ay - l->by1), 0);

		if (l->placed && !l->fixed && l->rot == 0 &&
		    hypot(dx, dy) > 2 * l->size)
			l->placed = 0;
	}
}

/*
 * Lay m out with nothing drawn under the legend of its panel (the engine
 * puts it in the box's top right corner): while the highest data point
 * in the legend's width reaches into it, the y range grows at its top by
 * what brings that point under the legend (a few passes: new ticks move
 * the box).  A line across the whole height may still pass behind it.
 */
int
rail_report_fig_layout(fig_model *m)
{
	int pass;

	fig_panel *p = m->panel[0];

	for (pass = 0; pass < 4; pass++) {
		double extra, y, a, want;

		if (fig_layout(m) < 0)
			return -1;
		if (p->nlegend == 0 || p->y.log || !isfinite(y = under_legend(p,
		    &extra)) || !(y <= p->y.hi))
			break;
		/* The point's px under the legend's bottom, with a margin. */
		want = p->ly1 + 4 + extra;
		if (fig_px_y(p, y) >= want)
			break;
		a = (want - p->top) / p->h;
		if (!(a > 0 && a < 0.8))
			break;
		p->y.hi = (y - a * p->y.lo) / (1 - a);
	}
	if (pass == 4 && fig_layout(m) < 0)
		return -1;
	drop_far_labels(p);
	return 0;
}

/* Laid out, or freed and -1. */
static int
done(fig_model *m, fig_model **out)
{
	if (rail_report_fig_layout(m) < 0) {
		fig_free(m);
		*out = NULL;
		return -1;
	}
	*out = m;
	return 0;
}

/*
 * A prediction at f Hz as a vertical line, dashed when a peak was paired
 * with it, dotted when none, and for the seen ones its label reading
 * upwards beside the line, placed by the engine where it meets nothing.
 */
static void
pred_line(fig_model *m, fig_panel *p, double f, const char *text, int seen)
{
	fig_label *l;

	if (!(f >= p->x.lo && f <= p->x.hi))
		return;
	fig_add_line(m, p, f, NAN, f, NAN, seen ? C_PRED : C_FAINT,
	    seen ? FIG_DASHED : FIG_DOTTED, seen ? "predicted" :
	    "predicted, no peak");
	fig_desc_add(m, "predicted %.1f Hz, %s%s; ", f, text, seen ? "" :
	    " (no peak)");
	if (!seen || fig_add_label(m, p, f, p->y.lo, text, C_LABEL) < 0 ||
	    (l = fig_last_label(p)) == NULL)
		return;
	l->rot = 90;
}

int
rail_report_peak_kind(const rail_report *r, const struct rrec *q, size_t k, char *why,
    size_t size)
{
	char buf[512];
	int on;

	*why = '\0';
	if (rail_report_explained(q->matches, k))
		return RAIL_PK_EXPLAINED;
	rail_report_record_explanation(r, q, k, buf, sizeof buf, &on);
	if (on) {
		/* "fixed wavelength 0.0300 m, in 6 of 6 records...": its
		 * first words. */
		snprintf(why, size, ", %.*s", (int)strcspn(buf, ","), buf);
		return RAIL_PK_WL;
	}
	snprintf(why, size, ", unexplained");
	return RAIL_PK_UNEXP;
}

const char *const rail_report_peak_legend[] = { "peak, explained",
	"peak, fixed wavelength", "peak, unexplained" };
const fig_rgb rail_report_peak_rgb[] = { FIG_PEAK_RGB, C_WL,
	FIG_UNEXP_RGB };

/* The finite dB range of y, lo, hi (may be NULL) within x0..x1. */
static void
db_range(const double *fr, const double *y, const double *lo,
    const double *hi, size_t n, double x0, double x1, double *ylo,
    double *yhi)
{
	size_t i;

	*ylo = INFINITY;
	*yhi = -INFINITY;
	for (i = 0; i < n; i++) {
		if (!(fr[i] >= x0 && fr[i] <= x1))
			continue;
		if (isfinite(y[i])) {
			*ylo = fmin(*ylo, y[i]);
			*yhi = fmax(*yhi, y[i]);
		}
		if (lo != NULL && isfinite(lo[i]))
			*ylo = fmin(*ylo, lo[i]);
		if (hi != NULL && isfinite(hi[i]))
			*yhi = fmax(*yhi, hi[i]);
	}
}

/* The peaks of record q as markers at their levels. */
static void
record_peaks(fig_model *m, fig_panel *p, const rail_report *r,
    const struct rrec *q)
{
	const rail_block *mt = q->matches;
	size_t k, nm = rail_block_nrows(mt);

	for (k = 0; mt != NULL && k < nm; k++) {
		double fk = rail_report_val(mt, "freq_hz", k);
		double lv = rail_report_val(mt, "level_db", k);
		char tip[160], why[48];
		int kind = rail_report_peak_kind(r, q, k, why, sizeof why);

		if (!isfinite(lv) && q->peaks != NULL)
			lv = rail_report_val(q->peaks, "level_db", k);
		if (!(fk >= p->x.lo && fk <= p->x.hi && lv >= p->y.lo &&
		    lv <= p->y.hi))
			continue;
		snprintf(tip, sizeof tip, "peak %.1f Hz, %.1f dB%s", fk, lv,
		    why);
		fig_add_marker(m, p, fk, lv, kind == RAIL_PK_UNEXP ? FIG_CROSS :
		    FIG_TRI_DOWN, rail_report_peak_rgb[kind], tip,
		    rail_report_peak_legend[kind]);
	}
}

int
rail_report_fig_record(const rail_report *r, const struct rrec *q,
    fig_model **out)
{
	const rail_block *ps = q->psd;
	const double *fr = rail_report_col(ps, "freq_hz"),
	    *pw = rail_report_col(ps, "psd");
	const double *lo = rail_report_col(ps, "psd_lo"),
	    *hi = rail_report_col(ps, "psd_hi");
	size_t n = rail_block_nrows(ps), i, np = 0;
	double x0 = INFINITY, x1 = -INFINITY, ylo, yhi, blo, bhi, conf;
	double *y = NULL, *yl = NULL, *yh = NULL;
	rail_prediction *pr = NULL;
	fig_model *m = NULL;
	fig_panel *p;
	char lab[160];
	int *seen = NULL, rc = -1;

	*out = NULL;
	if (fr == NULL || pw == NULL)
		return 0;
	for (i = 0; i < n; i++)
		if (isfinite(fr[i])) {
			x0 = fmin(x0, fr[i]);
			x1 = fmax(x1, fr[i]);
		}
	if (!isfinite(x0))
		return 0;
	x1 = rail_report_x_top(q, x1);
	if (!(x1 > x0))
		x1 = x0 + 1;
	if ((y = rail_calloc(n + 1, sizeof *y)) == NULL ||
	    (yl = rail_calloc(n + 1, sizeof *yl)) == NULL ||
	    (yh = rail_calloc(n + 1, sizeof *yh)) == NULL ||
	    rail_report_predictions(q, &pr, &seen, &np) < 0 ||
	    (m = one_panel(q->name, &p)) == NULL)
		goto out;
	for (i = 0; i < n; i++) {
		y[i] = rail_report_dbv(pw[i]);
		yl[i] = lo && hi ? rail_report_dbv(lo[i]) : NAN;
		yh[i] = lo && hi ? rail_report_dbv(hi[i]) : NAN;
	}
	db_range(fr, y, yl, yh, n, x0, x1, &ylo, &yhi);
	padded(&ylo, &yhi, 1.5, -100, 0);
	snprintf(lab, sizeof lab, "PSD (dB re 1 %s)", rail_report_psd_unit(q));
	fig_axis_set(m, &p->x, "Frequency (Hz)", x0, x1, 0);
	fig_axis_set(m, &p->y, lab, ylo, yhi, 0);
	band_of(q, &blo, &bhi);
	snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
	fig_add_span(m, p, fmax(blo, x0), fmin(bhi, x1), 0, C_BAND, lab);
	conf = rail_report_meta(ps, "confidence");
	if (lo != NULL && hi != NULL) {
		if (conf > 0 && conf < 1)
			snprintf(lab, sizeof lab, "%g %% confidence", 100 * conf);
		else
			snprintf(lab, sizeof lab, "confidence band");
		fig_add_band(m, p, fr, yl, yh, n, C_CONF, lab);
	}
	fig_add_curve(m, p, fr, y, n, C_PSD, FIG_SOLID, "PSD");
	for (i = 0; i < np; i++) {
		rail_report_pred_text(lab, sizeof lab, pr[i].kind, pr[i].order,
		    pr[i].spacing_m);
		pred_line(m, p, pr[i].freq_hz, lab, seen[i]);
	}
	record_peaks(m, p, r, q);
	rc = done(m, out);
	m = NULL;
out:
	if (rc < 0 && m != NULL)
		fig_free(m);
	free(pr);
	free(seen);
	free(y);
	free(yl);
	free(yh);
	return rc < 0 ? rail_fail("out of memory") : 0;
}

const char *
rail_report_psd_unit(const struct rrec *q)
{
	long j = rail_block_find_column(q->psd, "psd");
	const char *u = j >= 0 ? rail_block_column_unit(q->psd, (size_t)j) :
	    NULL;

	return u != NULL ? u : "";
}

/* A record the campaign's pictures draw (of the unit r->psd_unit, once
 * rail_report_campaign_unit has chosen it). */
static int
in_campaign(const rail_report *r, const struct rrec *q)
{
	return q->psd != NULL && q->matches != NULL &&
	    rail_report_col(q->psd, "freq_hz") != NULL &&
	    rail_report_col(q->psd, "psd") != NULL &&
	    (r->psd_unit == NULL || strcmp(rail_report_psd_unit(q),
	    r->psd_unit) == 0);
}

/* The records left out of the campaign's pictures, named in r->psd_note
 * after its first len bytes. */
static int
left_out_note(rail_report *r, char *note, size_t size, size_t len)
{
	size_t i, nleft = 0;

	for (i = 0; i < r->n; i++) {
		const struct rrec *q = &r->r[i];
		const char *u;

		if (q->psd == NULL || q->matches == NULL || in_campaign(r, q) ||
		    rail_report_col(q->psd, "freq_hz") == NULL ||
		    rail_report_col(q->psd, "psd") == NULL)
			continue;
		u = rail_report_psd_unit(q);
		if (nleft++ >= LEFT_NAMED || len >= size)
			continue;
		len += (size_t)snprintf(note + len, size - len, "%s ",
		    nleft > 1 ? "," : "");
		if (len < size)
			len = rail_report_put_escaped(note, size, len, q->name,
			    0);
		if (len < size)
			len += (size_t)snprintf(note + len, size - len,
			    " (%s)", *u ? u : "no unit");
	}
	if (nleft == 0)
		return 0;
	if (nleft > LEFT_NAMED && len < size)
		len += (size_t)snprintf(note + len, size - len,
		    " and %zu more", nleft - LEFT_NAMED);
	if (len < size)
		snprintf(note + len, size - len, " (a recording "
		    "processed without its --sensitivity or --scale?); each "
		    "record's own picture shows it in its unit");
	return (r->psd_note = rail_strdup(note)) == NULL ? -1 : 0;
}

int
rail_report_campaign_unit(rail_report *r)
{
	char note[900];
	size_t i, k, best = 0, nbest = 0, cnt, len;

	free(r->psd_note);
	r->psd_note = NULL;
	r->psd_unit = NULL;
	for (i = 0; i < r->n; i++) {
		if (!in_campaign(r, &r->r[i]))
			continue;
		for (k = i, cnt = 0; k < r->n; k++)
			cnt += in_campaign(r, &r->r[k]) && strcmp(
			    rail_report_psd_unit(&r->r[k]),
			    rail_report_psd_unit(&r->r[i])) == 0;
		if (cnt > nbest) {
			nbest = cnt;
			best = i;
		}
	}
	if (nbest == 0)
		return 0;
	r->psd_unit = rail_report_psd_unit(&r->r[best]);
	len = (size_t)snprintf(note, sizeof note, "the campaign's pictures "
	    "show the %zu records whose PSD is in %s; left out, in another "
	    "unit:", nbest, *r->psd_unit ? r->psd_unit : "no unit");
	return left_out_note(r, note, sizeof note, len);
}

int
rail_report_psd_matrix(const rail_report *r, const struct rrec ***recs, size_t *nrec,
    const double **freq, size_t *nf, double **m)
{
	const struct rrec **v;
	size_t i, j, k, n = 0, nb;
	const double *f0 = NULL;

	*m = NULL;
	*nrec = *nf = 0;
	*recs = NULL;
	if ((v = rail_calloc(r->n + 1, sizeof *v)) == NULL)
		return -1;
	for (i = 0; i < r->n; i++)
		if (in_campaign(r, &r->r[i]))
			v[n++] = &r->r[i];
	if (n == 0) {
		free(v);
		return 0;
	}
	f0 = rail_report_col(v[0]->psd, "freq_hz");
	nb = rail_block_nrows(v[0]->psd);
	if ((*m = rail_calloc(n * nb + 1, sizeof **m)) == NULL) {
		free(v);
		return -1;
	}
	for (i = 0; i < n; i++) {
		const double *f = rail_report_col(v[i]->psd, "freq_hz");
		const double *p = rail_report_col(v[i]->psd, "psd");
		size_t mi = rail_block_nrows(v[i]->psd);

		for (j = 0, k = 0; j < nb; j++) {
			double val = NAN;

			while (k + 1 < mi && f[k + 1] < f0[j])
				k++;
			if (mi == nb && f[j] == f0[j])
				val = rail_report_dbv(p[j]);
			else if (k + 1 < mi && f[k] <= f0[j] &&
			    f[k + 1] >= f0[j] && f[k + 1] > f[k])
				val = rail_report_dbv(p[k]) + (rail_report_dbv(p[k + 1]) - rail_report_dbv(p[k])) *
				    (f0[j] - f[k]) / (f[k + 1] - f[k]);
			(*m)[i * nb + j] = val;
		}
	}
	*recs = v;
	*nrec = n;
	*freq = f0;
	*nf = nb;
	return 0;
}

/* The campaign's predictions (the summary's rows of kind 0 and 3) and its
 * recurring unexplained peaks (kind 1) as lines. */
static void
summary_lines(fig_model *m, fig_panel *p, const rail_block *s)
{
	size_t i, n = rail_block_nrows(s);
	char lab[64];

	for (i = 0; i < n; i++) {
		int kind = rail_report_int(rail_report_val(s, "kind", i));

		if (kind == 1) {
			double fu = rail_report_val(s, "freq_mean_hz", i);

			if (!(fu >= p->x.lo && fu <= p->x.hi))
				continue;
			fig_add_line(m, p, fu, NAN, fu, NAN, FIG_UNEXP_RGB,
			    FIG_DOTTED, "recurring unexplained");
			fig_desc_add(m, "recurring unexplained peak %.1f Hz; ",
			    fu);
			continue;
		}
		if (kind != RAIL_PRED_INTERFERENCE &&
		    kind != RAIL_PRED_PINNED_PINNED)
			continue;
		rail_report_pred_text(lab, sizeof lab, kind, rail_report_int(
		    rail_report_val(s, "order", i)), rail_report_val(s,
		    "spacing_m", i));
		pred_line(m, p, rail_report_val(s, "pred_hz", i), lab,
		    rail_report_val(s, "n_observed", i) > 0);
	}
}

/* Column j's quantiles of the nrec x nf dB matrix mx (col: work). */
static void
column_stats(const double *mx, size_t nrec, size_t nf, size_t j, double *col,
    double *med, double *q10, double *q90, double *mn, double *mxv)
{
	size_t i, k;

	for (i = k = 0; i < nrec; i++)
		if (isfinite(mx[i * nf + j]))
			col[k++] = mx[i * nf + j];
	qsort(col, k, sizeof *col, rail_dbl_cmp);
	*med = rail_quantile(col, k, 0.5);
	*q10 = rail_quantile(col, k, 0.1);
	*q90 = rail_quantile(col, k, 0.9);
	*mn = k > 0 ? col[0] : NAN;
	*mxv = k > 0 ? col[k - 1] : NAN;
}

/* The campaign's curves: each of a handful, else the median and its
 * 10-90 % band; *ylo, *yhi their range within x0..x1. */
static int
campaign_curves(fig_model *m, fig_panel *p, const struct rrec **v,
    size_t nrec, const double *fr, size_t nf, const double *mx)
{
	double *med, *q10, *q90, *col, mn, mxv;
	size_t i, j;
	char name[256];

	if (nrec <= HANDFUL) {
		for (i = 0; i < nrec; i++) {
			snprintf(name, sizeof name, "%s", v[i]->name);
			fig_fit_text(name, sizeof name, NAME_W,
			    0.85 * m->font);
			fig_add_curve(m, p, fr, mx + i * nf, nf, curve_rgb[i],
			    FIG_SOLID, name);
		}
		return 0;
	}
	med = rail_calloc(nf + 1, sizeof *med);
	q10 = rail_calloc(nf + 1, sizeof *q10);
	q90 = rail_calloc(nf + 1, sizeof *q90);
	col = rail_calloc(nrec + 1, sizeof *col);
	if (med != NULL && q10 != NULL && q90 != NULL && col != NULL) {
		for (j = 0; j < nf; j++)
			column_stats(mx, nrec, nf, j, col, &med[j], &q10[j],
			    &q90[j], &mn, &mxv);
		fig_add_band(m, p, fr, q10, q90, nf, C_CONF,
		    "10-90 % of records");
		fig_add_curve(m, p, fr, med, nf, C_MEDIAN, FIG_SOLID,
		    "median");
		p->curve[p->ncurve - 1].width = 1.8;
	}
	free(med);
	free(q10);
	free(q90);
	free(col);
	return med && q10 && q90 && col ? 0 : -1;
}

/* The dB range the campaign's picture shows: of the curves of a handful,
 * else of the 10-90 % band. */
static void
campaign_range(const double *mx, size_t nrec, const double *fr, size_t nf,
    double x0, double x1, double *ylo, double *yhi)
{
	double *col = rail_calloc(nrec + 1, sizeof *col), med, q10, q90, mn,
	    mxv;
	size_t j;

	*ylo = INFINITY;
	*yhi = -INFINITY;
	for (j = 0; col != NULL && j < nf; j++) {
		if (!(fr[j] >= x0 && fr[j] <= x1))
			continue;
		column_stats(mx, nrec, nf, j, col, &med, &q10, &q90, &mn, &mxv);
		if (!isfinite(mn))
			continue;
		*ylo = fmin(*ylo, nrec <= HANDFUL ? mn : q10);
		*yhi = fmax(*yhi, nrec <= HANDFUL ? mxv : q90);
	}
	free(col);
}

int
rail_report_fig_campaign_psd(const rail_report *r, fig_model **out)
{
	const struct rrec **v;
	const double *fr;
	double *mx, x0, x1, ylo, yhi, blo, bhi;
	size_t nrec, nf;
	fig_model *m;
	fig_panel *p;
	char lab[160];
	int rc = -1;

	*out = NULL;
	if (rail_report_psd_matrix(r, &v, &nrec, &fr, &nf, &mx) < 0)
		return rail_fail("out of memory");
	if (nrec == 0)
		return 0;
	if (nrec == 1)
		snprintf(lab, sizeof lab, "PSD of the record");
	else if (nrec <= HANDFUL)
		snprintf(lab, sizeof lab, "PSD of the %zu records", nrec);
	else
		snprintf(lab, sizeof lab, "Median PSD of %zu records, 10-90 %% "
		    "band", nrec);
	x0 = fr[0];
	x1 = rail_report_x_top(v[0], fr[nf - 1]);
	if (!(x1 > x0))
		x1 = x0 + 1;
	if ((m = one_panel(lab, &p)) == NULL)
		goto out;
	campaign_range(mx, nrec, fr, nf, x0, x1, &ylo, &yhi);
	padded(&ylo, &yhi, 1.5, -100, 0);
	snprintf(lab, sizeof lab, "PSD (dB re 1 %s)", r->psd_unit != NULL &&
	    *r->psd_unit ? r->psd_unit : "unit2 Hz-1");
	fig_axis_set(m, &p->x, "Frequency (Hz)", x0, x1, 0);
	fig_axis_set(m, &p->y, lab, ylo, yhi, 0);
	band_of(v[0], &blo, &bhi);
	snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
	fig_add_span(m, p, fmax(blo, x0), fmin(bhi, x1), 0, C_BAND, lab);
	if (campaign_curves(m, p, v, nrec, fr, nf, mx) < 0) {
		fig_free(m);
		goto out;
	}
	summary_lines(m, p, r->summary);
	rc = done(m, out);
out:
	free(mx);
	free(v);
	return rc < 0 ? rail_fail("out of memory") : 0;
}
