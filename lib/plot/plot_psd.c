/*
 * The PSD panel of railplot: one or several records' PSDs in dB (a
 * campaign's median and 10-90 % band beyond a handful, plot_median.c),
 * the confidence band, the band of interest, the peaks, and the predicted
 * lines with their labels (placed by plot_labels.c); its x and y ranges.
 */
#include "plot_model.h"
#include "plot_private.h"
#include "plot_labels.h"
#include "plot_median.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track.h"

static void
band_of(const struct rec *const *r, size_t n, const rail_plot_opts *o,
    double *lo, double *hi)
{
	size_t i;

	*lo = o->band_lo;
	*hi = o->band_hi;
	if (isfinite(*lo))
		return;
	*lo = 400;
	*hi = 1000;
	for (i = 0; i < n; i++)
		if (r[i]->peaks != NULL &&
		    rail_block_get_double(r[i]->peaks, "band_lo_hz", lo) == 0 &&
		    rail_block_get_double(r[i]->peaks, "band_hi_hz", hi) == 0)
			break;
	rail_error_clear();
}

static int
pred_add(struct pred **p, size_t *n, double f, int order, double spacing,
    int kind)
{
	struct pred *q;
	size_t i;

	if (!isfinite(f))
		return 0;
	/* One line per prediction (track.h); of one order too, since the
	 * lines of a PSD picture are labelled with it. */
	for (i = 0; i < *n; i++)
		if ((*p)[i].order == order && rail_same_track((*p)[i].kind,
		    (*p)[i].spacing, (*p)[i].f, kind, spacing, f))
			return 0;
	if ((q = rail_realloc(*p, (*n + 1) * sizeof *q)) == NULL)
		return -1;
	*p = q;
	q[*n].f = f;
	q[*n].order = order;
	q[*n].kind = kind;
	q[*n].spacing = spacing;
	q[*n].faint = 0;
	q[*n].row = -1;
	q[*n].lx = 0;
	(*n)++;
	return 0;
}

/* Predicted frequencies: the matches of the records, and predict tables. */
static int
predictions(const rail_figure *f, const struct rec *const *r, size_t n,
    struct pred **p, size_t *np)
{
	size_t i, k, m;

	*p = NULL;
	*np = 0;
	for (i = 0; i < n; i++) {
		const double *ph = col(r[i]->matches, "pred_hz");
		const double *on = col(r[i]->matches, "order");
		const double *sp = col(r[i]->matches, "spacing_m");
		const double *kd = col(r[i]->matches, "pred_kind");

		if (ph == NULL)
			continue;
		m = rail_block_nrows(r[i]->matches);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, ph[k], on ? rail_int_of(on[k]) : 0,
			    sp ? sp[k] : NAN, kd ? rail_int_of(kd[k]) : 0) < 0)
				return -1;
	}
	/* railmatch lists every prediction of the band in its metadata as
	 * "prediction_N: freq_hz=F order=N spacing_m=L ...". */
	for (i = 0; i < n; i++) {
		const rail_block *b = r[i]->matches;

		for (k = 0; b != NULL && k < rail_block_nmeta(b); k++) {
			const char *key = rail_block_meta_key(b, k);
			const char *v = rail_block_meta_value(b, k), *kk;
			double fr, sp;
			int on;

			if (strncmp(key, "prediction_", 11) != 0 ||
			    sscanf(v, "freq_hz=%lf order=%d spacing_m=%lf",
			    &fr, &on, &sp) != 3)
				continue;
			m = *np;
			kk = strstr(v, " kind=");
			if (pred_add(p, np, fr, on, sp, kk ?
			    rail_int_of(strtod(kk + 6, NULL)) : 0) < 0)
				return -1;
			if (*np > m)
				(*p)[m].faint = 1;
		}
	}
	for (i = 0; i < f->nb; i++) {
		const rail_block *b = f->b[i];
		const double *fr = col(b, "freq_hz");
		const double *on = col(b, "order");
		const double *sp = col(b, "spacing_m");
		const double *kd = col(b, "kind");

		if (strcmp(rail_block_table(b), "predict") != 0 || fr == NULL)
			continue;
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, fr[k], on ? rail_int_of(on[k]) : 0,
			    sp ? sp[k] : NAN, kd ? rail_int_of(kd[k]) : 0) < 0)
				return -1;
	}
	return 0;
}

/* The lowest value drawn (dB) between world x a and b: the 10 % curve of
 * a campaign, else each record's PSD and lower bound. */
static double
column_min(const struct rec *const *r, size_t n, const struct mband *mb,
    double a, double b, int logx)
{
	double lo = INFINITY, x;
	size_t i, k, m;

	if (mb != NULL) {
		for (k = 0; k < mb->n; k++)
			if ((x = wx(logx, mb->f[k])) >= a && x <= b &&
			    isfinite(mb->q10[k]))
				lo = fmin(lo, mb->q10[k]);
		return lo;
	}
	for (i = 0; i < n; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *pl = col(r[i]->psd, "psd_lo");

		m = rail_block_nrows(r[i]->psd);
		for (k = 0; k < m; k++) {
			if (!((x = wx(logx, f[k])) >= a && x <= b))
				continue;
			if (isfinite(db(p[k])))
				lo = fmin(lo, db(p[k]));
			if (pl != NULL && n == 1 && isfinite(db(pl[k])))
				lo = fmin(lo, db(pl[k]));
		}
	}
	return lo;
}

/*
 * The band between up and dn (values at frequencies f[0..n), in dB, or
 * power when power is set) within the x range, clamped to the y range;
 * a gap where a value is missing.
 */
static int
fill_between(struct pctx *c, const double *f, const double *up,
    const double *dn, size_t n, int power, const struct range *g, int logx)
{
	double *lo = rail_calloc(n + 1, sizeof *lo);
	double *hi = rail_calloc(n + 1, sizeof *hi);
	size_t k;
	int rc = -1;

	if (lo != NULL && hi != NULL) {
		for (k = 0; k < n; k++) {
			int in = isfinite(wx(logx, f[k])) && f[k] >= g->xlo &&
			    f[k] <= g->xhi && (power ? up[k] > 0 && dn[k] > 0 :
			    isfinite(dn[k]) && isfinite(up[k]));

			hi[k] = in ? fmin(fmax(power ? db(up[k]) : up[k],
			    g->ylo), g->yhi) : NAN;
			lo[k] = in ? fmin(fmax(power ? db(dn[k]) : dn[k],
			    g->ylo), g->yhi) : NAN;
		}
		rc = fig_add_band(c->m, c->p, f, lo, hi, n,
		    rail_plot_rgb(COL_CONF), NULL);
	}
	free(lo);
	free(hi);
	return rc;
}

/* The curve v (dB, or power when power is set) at f[0..n) within the x
 * range, clamped to the y range. */
static int
draw_curve(struct pctx *c, const double *f, const double *v, size_t n,
    int power, const struct range *g, int colour, double width)
{
	double *ys = rail_calloc(n + 1, sizeof *ys);
	double *xs = rail_calloc(n + 1, sizeof *xs);
	size_t k;
	int rc = -1;

	if (xs != NULL && ys != NULL) {
		for (k = 0; k < n; k++) {
			int in = f[k] >= g->xlo && f[k] <= g->xhi;

			xs[k] = in ? f[k] : NAN;
			ys[k] = in ? fmin(fmax(power ? db(v[k]) : v[k],
			    g->ylo), g->yhi) : NAN;
		}
		rc = rail_plot_curve(c, xs, ys, n, 0, 0, colour, FIG_SOLID,
		    width);
	}
	free(xs);
	free(ys);
	return rc;
}

/* Row of matches m whose freq_hz is f (railmatch copies the peaks'), or
 * -1. */
static long
match_row(const rail_block *m, double f)
{
	const double *mf = col(m, "freq_hz");
	size_t k, n = m != NULL ? rail_block_nrows(m) : 0;

	for (k = 0; mf != NULL && k < n; k++)
		if (mf[k] == f)
			return (long)k;
	return -1;
}

/*
 * What peak k of record r is (RAIL_PEAK_*, its words into why): by its
 * row of the record's matches and the campaign's summary s; a peak of a
 * record without matches is just a peak (-1).
 */
static int
peak_class(const rail_block *s, const struct rec *r, double f, char *why,
    size_t size)
{
	long j = match_row(r->matches, f);

	*why = '\0';
	if (j < 0)
		return -1;
	return rail_plot_peak_class(s, r->matches, (size_t)j, f, why, size);
}

/* Which kinds of peak (RAIL_PEAK_*) the panel's records have: bit 1 << k
 * for kind k, bit 8 for a peak of a record without matches. */
static int
peak_kinds(const struct pctx *c)
{
	const rail_block *s = rail_plot_summary(c->fig);
	size_t i, k, m;
	char why[160];
	int cl, bits = 0;

	for (i = 0; i < c->n; i++) {
		const double *pf = col(c->r[i]->peaks, "freq_hz");

		m = pf != NULL ? rail_block_nrows(c->r[i]->peaks) : 0;
		for (k = 0; k < m; k++) {
			cl = peak_class(s, c->r[i], pf[k], why, sizeof why);
			bits |= cl < 0 ? 8 : 1 << cl;
		}
	}
	return bits;
}

/* An entry of the legend. */
static void
leg(struct pctx *c, char kind, int colour, enum fig_dash dash,
    const char *text)
{
	fig_add_legend(c->m, c->p, kind, rail_plot_rgb(colour), dash,
	    FIG_TRI_DOWN, text);
}

/* The legend of a PSD panel (none for one panel of a grid). */
static void
psd_legend(struct pctx *c, int campaign, int any_conf, int any_peak,
    int any_pred, int any_faint, double blo, double bhi,
    const struct range *g)
{
	const struct rec *const *r = c->r;
	size_t i, n = c->n;
	char lab[64];

	if (campaign) {
		snprintf(lab, sizeof lab, "median of %zu records", n);
		leg(c, 'l', COL_CURVE0, FIG_SOLID, lab);
		leg(c, 'b', COL_CONF, FIG_SOLID, "10-90 % of records");
		any_peak = 0;
	}
	if (c->o->grid)
		return;
	for (i = 0; i < n && n > 1 && !campaign; i++)
		leg(c, 'l', COL_CURVE0 + (int)(i % NCURVE), FIG_SOLID,
		    r[i]->name);
	if (n == 1)
		leg(c, 'l', COL_CURVE0, FIG_SOLID, "PSD");
	if (any_conf && n == 1) {
		const char *cs = rail_block_get(r[0]->psd, "confidence");
		double cv;

		if (cs != NULL && sscanf(cs, "%lf", &cv) == 1 && cv > 0 &&
		    cv < 1)
			snprintf(lab, sizeof lab, "%g%% confidence", 100 * cv);
		else
			snprintf(lab, sizeof lab, "confidence band");
		leg(c, 'b', COL_CONF, FIG_SOLID, lab);
	}
	if (any_peak) {
		int kinds = peak_kinds(c);

		if (kinds & (8 | 1 << RAIL_PEAK_EXPLAINED))
			leg(c, 'm', COL_PEAK_KEY, FIG_SOLID, kinds & 8 ?
			    "peak" : "peak, explained");
		if (kinds & 1 << RAIL_PEAK_WAVELENGTH)
			leg(c, 'm', COL_WL_KEY, FIG_SOLID,
			    "peak, fixed wavelength");
		if (kinds & 1 << RAIL_PEAK_UNEXPLAINED)
			leg(c, 'm', COL_UNEXP_KEY, FIG_SOLID,
			    "peak, unexplained");
	}
	if (any_pred)
		leg(c, 'l', COL_PRED, FIG_DASHED, "predicted");
	if (any_faint)
		leg(c, 'l', COL_FAINT, FIG_DOTTED, "predicted, no peak");
	if (bhi > blo && bhi > g->xlo && blo < g->xhi) {
		snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
		leg(c, 'b', COL_BAND, FIG_SOLID, lab);
	}
}

/* Where the labels of the predicted lines go in the box: wmm x hmm px,
 * nrow rows of pitch rowh px in characters lht px high. */
struct rows {
	double wmm, hmm, lht, rowh, x0, x1;
	int nrow;
};

/*
 * The y range is the data's: room above them for the peak markers only,
 * in whole 5 dB.  The labels stand at the foot of their lines, where a
 * predicted line's own column of data is low (a matched line runs through
 * its peak, so a label at the top would need room above the highest
 * peak); the bottom goes down only as far as the lowest column under a
 * label needs (lam: the rows' share of the box's height).
 */
static void
psd_yrange(struct range *g, double ytop, const rail_plot_opts *o,
    const struct rows *w, const struct pred *pr, size_t npr,
    const struct rec *const *r, size_t n, const struct mband *mb, int logx)
{
	size_t i;

	if (!isfinite(o->yhi)) {
		g->yhi = ytop + 0.08 * (ytop - g->ylo);
		g->yhi = 5 * ceil(g->yhi / 5) + 0.0;	/* not -0 */
	}
	if (!isfinite(o->ylo) && w->nrow > 0) {
		double lam = (w->nrow * w->rowh + 0.6 * w->lht) / w->hmm;
		double lo = g->ylo;

		if (lam > 0.6)
			lam = 0.6;
		for (i = 0; i < npr; i++) {
			double c, hw = 1.5 * CHR_ACROSS * w->lht / w->wmm *
			    (w->x1 - w->x0);

			if (pr[i].row < 0)
				continue;
			c = column_min(r, n, mb, wx(logx, pr[i].f) - hw,
			    wx(logx, pr[i].f) + hw, logx);
			if (isfinite(c))
				lo = fmin(lo, (c - 1 - lam * g->yhi) /
				    (1 - lam));
		}
		g->ylo = 10 * floor(lo / 10);
	}
}

/*
 * Predicted interference frequencies: dashed lines from their label up;
 * dotted, unlabelled and above the labels (from top) when no peak matched
 * them.  A label reads upwards, its middle at its place in its row.
 */
static int
draw_predictions(struct pctx *c, const struct pred *pr, size_t npr,
    const struct range *g, const struct rows *w, double top, int logx)
{
	double size = w->lht;
	char lab[64];
	size_t i;

	for (i = 0; i < npr; i++) {
		fig_label *l;
		double x, y;

		if (pr[i].f < g->xlo || pr[i].f > g->xhi)
			continue;
		if (fig_add_line(c->m, c->p, pr[i].f, pr[i].row >= 0 ? g->ylo :
		    top, pr[i].f, g->yhi, rail_plot_rgb(pr[i].faint ?
		    COL_FAINT : COL_PRED), pr[i].faint ? FIG_DOTTED :
		    FIG_DASHED, NULL) < 0)
			return -1;
		if (pr[i].faint) {
			rail_plot_desc_add(c->d,
			    "predicted (not observed): %.6g Hz "
			    "n=%d %.3g m; ", pr[i].f, pr[i].order,
			    pr[i].spacing);
			continue;
		}
		rail_plot_pred_label(&pr[i], lab, sizeof lab);
		if (pr[i].row < 0) {
			rail_plot_desc_add(c->d, "predicted: %.6g Hz %s (no room "
			    "for the label); ", pr[i].f, lab);
			continue;
		}
		if (fig_add_label(c->m, c->p, pr[i].f, g->ylo, lab,
		    rail_plot_rgb(COL_PRED)) < 0)
			return -1;
		l = fig_last_label(c->p);
		x = c->p->left + pr[i].lx;
		y = c->p->top + c->p->h - (pr[i].row * w->rowh + 0.3 * w->lht);
		l->size = size;
		l->rot = 90;
		l->fixed = 1;
		l->px = x + 0.35 * size;
		l->py = y;
		l->bx0 = x - 0.6 * size;
		l->bx1 = x + 0.6 * size;
		l->by0 = y - fig_text_width(lab, size);
		l->by1 = y;
		rail_plot_desc_add(c->d, "predicted: %.6g Hz %s; ", pr[i].f,
		    lab);
	}
	(void)logx;
	return 0;
}

/* Peaks: filled triangles, explained ones of a colour used for nothing
 * else, unexplained ones orange, those on a fixed wavelength of the
 * campaign green (as the speed picture's). */
static int
draw_peaks(struct pctx *c, const struct range *g, int logx)
{
	static const int colour[] = { COL_UNEXP, COL_PEAK, COL_WL };
	const struct rec *const *r = c->r;
	const rail_block *s = rail_plot_summary(c->fig);
	size_t i, k, m;
	char tip[224], why[160];
	int cl;

	for (i = 0; i < c->n; i++) {
		const double *pf = col(r[i]->peaks, "freq_hz");
		const double *pp = col(r[i]->peaks, "psd");
		const double *pl = col(r[i]->peaks, "level_db");

		if (pf == NULL || (pp == NULL && pl == NULL))
			continue;
		m = rail_block_nrows(r[i]->peaks);
		for (k = 0; k < m; k++) {
			double y = pl != NULL ? pl[k] : db(pp[k]);

			if (!isfinite(y) || !(pf[k] >= g->xlo &&
			    pf[k] <= g->xhi))
				continue;
			if (logx && pf[k] <= 0)
				continue;
			cl = peak_class(s, r[i], pf[k], why, sizeof why);
			snprintf(tip, sizeof tip, "peak %.6g Hz %.4g dB%s%s",
			    pf[k], y, *why ? ": " : "", why);
			if (fig_add_marker(c->m, c->p, pf[k], y, FIG_TRI_DOWN,
			    cl < 0 ? FIG_PEAK_RGB : rail_plot_rgb(colour[cl]),
			    tip, NULL) < 0)
				return -1;
			c->npeaks++;
			rail_plot_desc_add(c->d, "peak: %.6g Hz %.4g dB%s%s; ",
			    pf[k], y, *why ? " " : "", why);
		}
	}
	return 0;
}

/* The unit of a PSD block's psd column, "" when it has none
 * (plot_model.h). */
const char *
rail_plot_psd_unit(const rail_block *psd)
{
	long j = rail_block_find_column(psd, "psd");
	const char *u = j >= 0 ? rail_block_column_unit(psd, (size_t)j) :
	    NULL;

	return u != NULL ? u : "";
}

/* Of a record's PSD. */
static const char *
psd_unit(const struct rec *r)
{
	return rail_plot_psd_unit(r->psd);
}

#define UNITS_NAMED 3	/* records named per unit, then a count */

int
rail_plot_psd_units(const struct rec *const *r, size_t n)
{
	char msg[900];
	size_t i, k, len, named, count, nunits = 0;
	const char *u;

	for (i = 1; i < n; i++)
		if (strcmp(psd_unit(r[i]), psd_unit(r[0])) != 0)
			break;
	if (i >= n)
		return 0;
	len = (size_t)snprintf(msg, sizeof msg, "records of different PSD "
	    "units, not drawn on one axis:");
	/* Each unit at its first record, with its records. */
	for (i = 0; i < n && len < sizeof msg; i++) {
		u = psd_unit(r[i]);
		for (k = 0; k < i && strcmp(psd_unit(r[k]), u) != 0; k++)
			;
		if (k < i)
			continue;
		for (k = i, count = 0; k < n; k++)
			count += strcmp(psd_unit(r[k]), u) == 0;
		len += (size_t)snprintf(msg + len, sizeof msg - len, "%s %s "
		    "in %s", nunits++ ? ";" : "", count == 1 ? "record" :
		    "records", *u ? u : "no unit");
		for (k = i, named = 0; k < n && len < sizeof msg; k++) {
			if (strcmp(psd_unit(r[k]), u) != 0)
				continue;
			if (named++ == UNITS_NAMED) {
				len += (size_t)snprintf(msg + len, sizeof msg -
				    len, " and %zu more", count - UNITS_NAMED);
				break;
			}
			len += (size_t)snprintf(msg + len, sizeof msg - len,
			    "%s %s", named > 1 ? "," : ":", r[k]->name);
		}
	}
	return rail_fail("%s (a recording processed without its "
	    "--sensitivity or --scale?); plot each unit apart, or use --grid "
	    "(a panel and an axis each)", msg);
}

/* The axis labels and the title (shortened to fit). */
static void
psd_titles(struct pctx *c, const struct range *g, int logx)
{
	const struct rec *const *r = c->r;
	const rail_plot_opts *o = c->o;
	char title[512], lab[96], ylab[128], ytext[192];
	const char *u;
	size_t head = 0;

	if (o->title != NULL)
		snprintf(title, sizeof title, "%s", o->title);
	else if (c->n == 1)
		head = rail_plot_record_title(r[0], title, sizeof title);
	else
		snprintf(title, sizeof title, "%zu records", c->n);
	if (o->title != NULL || c->n != 1)
		head = strlen(title);
	u = rail_block_column_unit(r[0]->psd,
	    (size_t)rail_block_find_column(r[0]->psd, "psd"));
	if (u == NULL || *u == '\0')
		u = "unit2 Hz-1";
	snprintf(ylab, sizeof ylab, "PSD (dB re 1 %s)", u);
	rail_plot_unit_text(u, lab, sizeof lab);
	snprintf(ytext, sizeof ytext, "PSD (dB re 1 %s)", lab);
	rail_plot_fit_title_keep(title, fig_title_room(c->m, c->p), 1.15 * c->chr, head);
	fig_panel_title(c->m, c->p, title);
	fig_axis_set(c->m, &c->p->x, "Frequency (Hz)", g->xlo, g->xhi, logx);
	fig_axis_set(c->m, &c->p->y, ytext, g->ylo, g->yhi, 0);
	rail_plot_desc_add(c->d, "title: %s; x: Frequency (Hz); y: %s; ", title,
	    ylab);
}

/* The campaign's median and band: its y range (the band's, not the
 * deepest notch or highest bound of any one record). */
static void
campaign_range(const struct mband *mb, const rail_plot_opts *o,
    struct range *g, double *ytop)
{
	double lo = INFINITY, hi = -INFINITY;
	size_t k;

	for (k = 0; k < mb->n; k++)
		if (mb->f[k] >= g->xlo && mb->f[k] <= g->xhi &&
		    isfinite(mb->q10[k]) && isfinite(mb->q90[k])) {
			lo = fmin(lo, mb->q10[k]);
			hi = fmax(hi, mb->q90[k]);
		}
	if (isfinite(lo)) {
		*ytop = hi + 1;
		if (!isfinite(o->ylo))
			g->ylo = 10 * floor((lo - 3) / 10);
	}
}

/* The curves: the median over its band, or each record (with its
 * confidence band when alone). */
static int
psd_curves(struct pctx *c, const struct mband *mb, int campaign,
    const struct range *g)
{
	size_t i, m, n = c->n;

	if (campaign) {
		rail_plot_desc_add(c->d, "median of %zu records; 10-90%% band; ",
		    n);
		return fill_between(c, mb->f, mb->q90, mb->q10, mb->n, 0, g,
		    c->o->logx) < 0 || draw_curve(c, mb->f, mb->med, mb->n, 0,
		    g, COL_CURVE0, 1.6 * 1.5) < 0 ? -1 : 0;
	}
	for (i = 0; i < n; i++) {
		const rail_block *b = c->r[i]->psd;
		const double *f = col(b, "freq_hz"), *p = col(b, "psd");
		const double *lo = col(b, "psd_lo"), *hi = col(b, "psd_hi");

		m = rail_block_nrows(b);
		/* Confidence band: psd_hi above, psd_lo below. */
		if (lo != NULL && hi != NULL && n == 1) {
			if (fill_between(c, f, hi, lo, m, 1, g, c->o->logx) < 0)
				return -1;
			rail_plot_desc_add(c->d, "confidence band; ");
		}
		if (draw_curve(c, f, p, m, 1, g, n == 1 ? COL_CURVE0 :
		    COL_CURVE0 + (int)(i % NCURVE), 1.2 * 1.5) < 0)
			return -1;
		rail_plot_desc_add(c->d, "record: %s; ", c->r[i]->name);
	}
	return 0;
}

/* One PSD panel with the records c->r[0..c->n). */
int
rail_plot_psd_panel(struct pctx *c)
{
	const struct rec *const *r = c->r;
	const rail_plot_opts *o = c->o;
	size_t i, npr = 0, n = c->n;
	struct pred *pr = NULL;
	struct range g;
	struct rows w;
	double blo, bhi, top, ytop;
	int logx = o->logx, rc = -1, any_conf = 0, any_faint = 0;
	int any_pred = 0, any_peak = 0, campaign;
	struct mband mb;

	memset(&mb, 0, sizeof mb);
	band_of(r, n, o, &blo, &bhi);
	rail_plot_psd_range(r, n, o, &g, &ytop);
	campaign = n > HANDFUL && !o->grid;
	if (campaign) {
		if (rail_plot_mband_make(r, n, &mb) < 0)
			return -1;
		campaign_range(&mb, o, &g, &ytop);
	}
	if (predictions(c->fig, r, n, &pr, &npr) < 0)
		goto out;
	if (npr > 0)
		qsort(pr, npr, sizeof *pr, rail_plot_pred_cmp);
	for (i = 0; i < npr; i++) {
		if (pr[i].f < g.xlo || pr[i].f > g.xhi)
			continue;
		any_faint |= pr[i].faint;
		any_pred |= !pr[i].faint;
	}
	for (i = 0; i < n; i++) {
		any_conf |= col(r[i]->psd, "psd_lo") != NULL &&
		    col(r[i]->psd, "psd_hi") != NULL;
		any_peak |= r[i]->peaks != NULL &&
		    rail_block_nrows(r[i]->peaks) > 0;
	}
	psd_legend(c, campaign, any_conf, any_peak, any_pred, any_faint, blo,
	    bhi, &g);
	/* A provisional y axis, for the width of its tick labels. */
	fig_axis_set(c->m, &c->p->y, "PSD", g.ylo, fmax(ytop, g.ylo + 1), 0);
	fig_axis_set(c->m, &c->p->x, "Frequency (Hz)", g.xlo, g.xhi, logx);
	c->p->title = "";
	rail_plot_set_box(c, 0, &w.wmm, &w.hmm);
	w.x0 = wx(logx, g.xlo);
	w.x1 = wx(logx, g.xhi);
	w.lht = chr_px(c, 0.8);
	if ((w.nrow = rail_plot_place_labels(pr, npr, logx, w.x0, w.x1, w.wmm,
	    w.lht, &w.rowh)) < 0)
		goto out;
	w.rowh += 0.5 * w.lht;	/* the pitch of the rows */
	psd_yrange(&g, ytop, o, &w, pr, npr, r, n, campaign ? &mb : NULL,
	    logx);
	psd_titles(c, &g, logx);
	rail_plot_desc_add(c->d, "x range: %g to %g Hz; ", g.xlo, g.xhi);
	rail_plot_desc_add(c->d, "y range: %g to %g dB; ", g.ylo, g.yhi);
	/* The top of the label rows, in dB. */
	top = g.ylo + (w.nrow * w.rowh + 0.3 * w.lht) / w.hmm * (g.yhi - g.ylo);
	/* The band of interest, shaded, under everything. */
	if (bhi > blo && bhi > g.xlo && blo < g.xhi) {
		if (fig_add_span(c->m, c->p, fmax(blo, g.xlo), fmin(bhi,
		    g.xhi), 0, rail_plot_rgb(COL_BAND), NULL) < 0)
			goto out;
		rail_plot_desc_add(c->d, "band: %g to %g Hz; ", blo, bhi);
	}
	if (psd_curves(c, &mb, campaign, &g) < 0 ||
	    draw_predictions(c, pr, npr, &g, &w, top, logx) < 0 ||
	    (!campaign && draw_peaks(c, &g, logx) < 0))
		goto out;
	rc = 0;
out:
	rail_plot_mband_free(&mb);
	free(pr);
	return rc;
}
