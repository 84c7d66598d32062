/*
 * The PSD panel of railplot: one or several records' PSDs in dB (a
 * campaign's median and 10-90 % band beyond a handful, plot_median.c),
 * the confidence band, the band of interest, the peaks, and the predicted
 * lines with their labels (placed by plot_labels.c); its x and y ranges.
 */
#include "plot_private.h"
#include "plot_labels.h"
#include "plot_legend.h"
#include "plot_median.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track.h"

/*
 * The x and y ranges of the PSD panel of records r[0..n), and the top of
 * the data in dB (*ytop).  Without --xrange, a linear axis goes from the
 * first frequency to the highest, or, when a record has peaks, to 1.5
 * times the upper edge of the band they were searched in, so that the band
 * is seen with what lies around it.
 */
void
rail_plot_psd_range(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct range *g, double *ytop)
{
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double cut = INFINITY, v;
	size_t i, k, m;

	for (i = 0; i < n && !isfinite(o->xhi); i++)
		if (r[i]->peaks != NULL && rail_block_get_double(r[i]->peaks,
		    "band_hi_hz", &v) == 0 && v > 0)
			cut = isfinite(cut) ? fmax(cut, 1.5 * v) : 1.5 * v;
	rail_error_clear();
	for (i = 0; i < n; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *hi = col(r[i]->psd, "psd_hi");
		const double *lo = col(r[i]->psd, "psd_lo");

		m = rail_block_nrows(r[i]->psd);
		for (k = 0; k < m; k++) {
			if (!isfinite(f[k]) || (o->logx && f[k] <= 0))
				continue;
			if ((isfinite(o->xlo) && f[k] < o->xlo) ||
			    (isfinite(o->xhi) && f[k] > o->xhi) || f[k] > cut)
				continue;
			xlo = fmin(xlo, f[k]);
			xhi = fmax(xhi, f[k]);
			if (isfinite(db(p[k]))) {
				ylo = fmin(ylo, db(p[k]));
				yhi = fmax(yhi, db(p[k]));
			}
			if (hi != NULL && isfinite(db(hi[k])))
				yhi = fmax(yhi, db(hi[k]));
			if (lo != NULL && isfinite(db(lo[k])))
				ylo = fmin(ylo, db(lo[k]));
		}
	}
	if (!isfinite(xlo)) {
		xlo = 1;
		xhi = 10;
	}
	if (xhi <= xlo)
		xhi = xlo + 1;
	if (!isfinite(ylo)) {
		ylo = -100;
		yhi = 0;
	}
	if (yhi <= ylo)
		yhi = ylo + 1;
	/* Whole 10 dB below; the top is set with the label rows. */
	*ytop = yhi + 1;
	ylo = 10 * floor((ylo - 3) / 10);
	g->xlo = isfinite(o->xlo) ? o->xlo : xlo;
	g->xhi = isfinite(o->xhi) ? o->xhi : xhi;
	g->ylo = isfinite(o->ylo) ? o->ylo : ylo;
	g->yhi = isfinite(o->yhi) ? o->yhi : NAN;
	if (isfinite(o->ylo) && *ytop <= g->ylo)
		*ytop = g->ylo + 1;
}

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

static void
marker(double x, double y, const struct range *g, int logx)
{
	PLFLT tx[3], ty[3];
	double dx = (wx(logx, g->xhi) - wx(logx, g->xlo)) * 0.006;
	double dy = (g->yhi - g->ylo) * 0.025;

	x = wx(logx, x);
	tx[0] = x - dx;
	tx[1] = x + dx;
	tx[2] = x;
	ty[0] = ty[1] = y + 0.4 * dy + dy;
	ty[2] = y + 0.4 * dy;
	plfill(3, tx, ty);
}

/* Units as PLplot text: "m2 s-4 Hz-1" with superscript exponents. */
static void
unit_text(const char *u, char *buf, size_t size)
{
	size_t len = 0;
	const char *p;

	buf[0] = '\0';
	while (*u != '\0' && len + 16 < size) {
		if (*u == ' ') {
			buf[len++] = *u++;
			continue;
		}
		for (p = u; *p != '\0' && *p != ' ' && !(*p == '-' ||
		    (*p >= '0' && *p <= '9')); p++)
			buf[len++] = *p;
		if (p > u && (*p == '-' || (*p >= '0' && *p <= '9'))) {
			len += (size_t)snprintf(buf + len, size - len, "#u");
			for (; *p == '-' || (*p >= '0' && *p <= '9'); p++)
				if (len + 8 < size)
					buf[len++] = *p;
			len += (size_t)snprintf(buf + len, size - len, "#d");
		}
		for (; *p != '\0' && *p != ' '; p++)
			if (len + 8 < size)
				buf[len++] = *p;
		u = p;
	}
	buf[len] = '\0';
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
 * power when power is set), one polygon per run of finite values within
 * the x range; xs and ys hold 2 n.
 */
static void
fill_between(const double *f, const double *up, const double *dn, size_t n,
    int power, const struct range *g, int logx, double *xs, double *ys)
{
	size_t a = 0, b, c, q;

#define IN(k) (isfinite(wx(logx, f[k])) && f[k] >= g->xlo && f[k] <= g->xhi && \
	(power ? up[k] > 0 && dn[k] > 0 : isfinite(dn[k]) && isfinite(up[k])))
#define DB(v) (power ? db(v) : (v))
	while (a < n) {
		for (; a < n; a++)
			if (IN(a))
				break;
		for (b = a; b < n; b++)
			if (!IN(b))
				break;
		if (b - a >= 2) {
			for (q = 0, c = a; c < b; c++, q++) {
				xs[q] = wx(logx, f[c]);
				ys[q] = fmin(fmax(DB(up[c]), g->ylo), g->yhi);
			}
			for (c = b; c-- > a; q++) {
				xs[q] = wx(logx, f[c]);
				ys[q] = fmin(fmax(DB(dn[c]), g->ylo), g->yhi);
			}
			plcol0(COL_CONF);
			plfill((PLINT)q, xs, ys);
		}
		a = b;
	}
#undef IN
#undef DB
}

/* The curve v (dB, or power when power is set) at f[0..n) within the x
 * range, clipped to the y range; xs and ys hold n. */
static void
draw_curve(const double *f, const double *v, size_t n, int power,
    const struct range *g, int logx, double *xs, double *ys)
{
	size_t k;

	for (k = 0; k < n; k++) {
		int in = f[k] >= g->xlo && f[k] <= g->xhi;

		xs[k] = in ? wx(logx, f[k]) : NAN;
		ys[k] = in ? fmin(fmax(power ? db(v[k]) : v[k], g->ylo),
		    g->yhi) : NAN;
	}
	rail_plot_line_runs(xs, ys, n);
}

/* The legend of a PSD panel (none for one panel of a grid). */
static void
psd_legend(struct legend *leg, const struct rec *const *r, size_t n,
    const rail_plot_opts *o, int campaign, int any_conf, int any_peak,
    int any_pred, int any_faint, double blo, double bhi,
    const struct range *g)
{
	char lab[64];
	size_t i;

	if (campaign) {
		snprintf(lab, sizeof lab, "median of %zu records", n);
		rail_plot_leg_add(leg, PL_LEGEND_LINE, COL_CURVE0, 1, lab);
		rail_plot_leg_add(leg, PL_LEGEND_COLOR_BOX, COL_CONF, 1,
		    "10-90 % of records");
		any_peak = 0;
	}
	if (o->grid)
		return;
	for (i = 0; i < n && n > 1 && !campaign; i++)
		rail_plot_leg_add(leg, PL_LEGEND_LINE, COL_CURVE0 +
		    (int)(i % NCURVE), 1, r[i]->name);
	if (n == 1)
		rail_plot_leg_add(leg, PL_LEGEND_LINE, COL_CURVE0, 1, "PSD");
	if (any_conf && n == 1) {
		const char *c = rail_block_get(r[0]->psd, "confidence");
		double cv;

		if (c != NULL && sscanf(c, "%lf", &cv) == 1 && cv > 0 && cv < 1)
			snprintf(lab, sizeof lab, "%g%% confidence", 100 * cv);
		else
			snprintf(lab, sizeof lab, "confidence band");
		rail_plot_leg_add(leg, PL_LEGEND_COLOR_BOX, COL_CONF, 1, lab);
	}
	if (any_peak)
		rail_plot_leg_add(leg, PL_LEGEND_SYMBOL, COL_PEAK_KEY, 1,
		    "peak");
	if (any_pred)
		rail_plot_leg_add(leg, PL_LEGEND_LINE, COL_PRED, 2,
		    "predicted");
	if (any_faint)
		rail_plot_leg_add(leg, PL_LEGEND_LINE, COL_FAINT, LSTY_DOTTED,
		    "predicted, no peak");
	if (bhi > blo && bhi > g->xlo && blo < g->xhi) {
		snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
		rail_plot_leg_add(leg, PL_LEGEND_COLOR_BOX, COL_BAND, 1, lab);
	}
}

/* Where the labels of the predicted lines go in the box: wmm x hmm mm,
 * nrow rows of pitch rowh mm in characters lht mm high. */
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
 * them.
 */
static void
draw_predictions(const struct pred *pr, size_t npr, const struct range *g,
    const struct rows *w, double top, int logx, struct desc *d)
{
	char lab[64];
	size_t i;

	plschr(0, 0.7 * rail_plot_base_chr);
	for (i = 0; i < npr; i++) {
		PLFLT lx[2], ly[2];

		if (pr[i].f < g->xlo || pr[i].f > g->xhi)
			continue;
		lx[0] = lx[1] = wx(logx, pr[i].f);
		ly[0] = pr[i].row >= 0 ? g->ylo : top;
		ly[1] = g->yhi;
		plcol0(pr[i].faint ? COL_FAINT : COL_PRED);
		if (pr[i].faint)
			rail_plot_dotted();
		else
			pllsty(2);
		plline(2, lx, ly);
		pllsty(1);
		if (pr[i].faint) {
			rail_plot_desc_add(d,
			    "predicted (not observed): %.6g Hz "
			    "n=%d %.3g m; ", pr[i].f, pr[i].order,
			    pr[i].spacing);
			continue;
		}
		rail_plot_pred_label(&pr[i], lab, sizeof lab);
		if (pr[i].row < 0) {
			rail_plot_desc_add(d, "predicted: %.6g Hz %s (no room "
			    "for the label); ", pr[i].f, lab);
			continue;
		}
		/* Rotated text: the reference point is at the middle of its
		 * height, at its start for justification 0. */
		plptex(w->x0 + pr[i].lx / w->wmm * (w->x1 - w->x0),
		    g->ylo + (pr[i].row * w->rowh + 0.3 * w->lht) / w->hmm *
		    (g->yhi - g->ylo), 0, 1, 0, lab);
		rail_plot_desc_add(d, "predicted: %.6g Hz %s; ", pr[i].f, lab);
	}
	plschr(0, rail_plot_base_chr);
}

/* Peaks: filled triangles of a colour used for nothing else. */
static void
draw_peaks(const struct rec *const *r, size_t n, const struct range *g,
    int logx, struct desc *d, int *npeaks)
{
	size_t i, k, m;

	plcol0(COL_PEAK);
	for (i = 0; i < n; i++) {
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
			marker(pf[k], y, g, logx);
			(*npeaks)++;
			rail_plot_desc_add(d, "peak: %.6g Hz %.4g dB; ", pf[k],
			    y);
		}
	}
}

/* The unit of a record's psd column, "" when it has none. */
static const char *
psd_unit(const struct rec *r)
{
	long j = rail_block_find_column(r->psd, "psd");
	const char *u = j >= 0 ? rail_block_column_unit(r->psd, (size_t)j) :
	    NULL;

	return u != NULL ? u : "";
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

/* The frame, the axis labels and the title (shortened to fit). */
static void
psd_titles(const struct rec *const *r, size_t n, const rail_plot_opts *o,
    double wmm, int logx, struct desc *d)
{
	char title[512], lab[64], ylab[128], ytext[192];
	const char *u;
	size_t head = 0;

	plcol0(COL_FG);
	plbox(logx ? "bcnstl" : "bcnst", 0, 0, "bcnstv", 0, 0);
	if (o->title != NULL)
		snprintf(title, sizeof title, "%s", o->title);
	else if (n == 1)
		head = rail_plot_record_title(r[0], title, sizeof title);
	else
		snprintf(title, sizeof title, "%zu records", n);
	if (o->title != NULL || n != 1)
		head = strlen(title);
	u = rail_block_column_unit(r[0]->psd,
	    (size_t)rail_block_find_column(r[0]->psd, "psd"));
	if (u == NULL || *u == '\0')
		u = "unit2 Hz-1";
	snprintf(ylab, sizeof ylab, "PSD (dB re 1 %s)", u);
	unit_text(u, lab, sizeof lab);
	snprintf(ytext, sizeof ytext, "PSD (dB re 1 %s)", lab);
	rail_plot_fit_title_keep(title, rail_plot_title_room(wmm), head);
	pllab("Frequency (Hz)", ytext, title);
	rail_plot_desc_add(d, "title: %s; x: Frequency (Hz); y: %s; ", title,
	    ylab);
}

/* One PSD panel with records r[0..n). */
int
rail_plot_psd_panel(const rail_figure *fig, const struct rec *const *r,
    size_t n, const rail_plot_opts *o, struct desc *d, int *npeaks)
{
	struct range g;
	struct pred *pr = NULL;
	struct legend leg;
	struct rows w;
	size_t i, k, m, npr = 0;
	double blo, bhi, *xs = NULL, *ys = NULL, top, ytop;
	int logx = o->logx, rc = -1, any_conf = 0, any_faint = 0;
	int any_pred = 0, any_peak = 0, campaign;
	struct mband mb;
	PLFLT bx[4], by[4];

	memset(&leg, 0, sizeof leg);
	memset(&mb, 0, sizeof mb);
	band_of(r, n, o, &blo, &bhi);
	rail_plot_psd_range(r, n, o, &g, &ytop);
	campaign = n > HANDFUL && !o->grid;
	if (campaign) {
		double lo = INFINITY, hi = -INFINITY;

		if (rail_plot_mband_make(r, n, &mb) < 0)
			return -1;
		/* The y range of what is drawn: the band, not the deepest
		 * notch or highest bound of any one record. */
		for (k = 0; k < mb.n; k++)
			if (mb.f[k] >= g.xlo && mb.f[k] <= g.xhi &&
			    isfinite(mb.q10[k]) && isfinite(mb.q90[k])) {
				lo = fmin(lo, mb.q10[k]);
				hi = fmax(hi, mb.q90[k]);
			}
		if (isfinite(lo)) {
			ytop = hi + 1;
			if (!isfinite(o->ylo))
				g.ylo = 10 * floor((lo - 3) / 10);
		}
	}
	if (predictions(fig, r, n, &pr, &npr) < 0)
		return -1;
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
	psd_legend(&leg, r, n, o, campaign, any_conf, any_peak, any_pred,
	    any_faint, blo, bhi, &g);
	rail_plot_set_box(rail_plot_leg_room(&leg, 0), &w.wmm, &w.hmm);
	rail_plot_leg_fit(&leg, w.hmm);
	w.x0 = wx(logx, g.xlo);
	w.x1 = wx(logx, g.xhi);
	plschr(0, 0.7 * rail_plot_base_chr);
	w.lht = chr_mm();
	plschr(0, rail_plot_base_chr);
	if ((w.nrow = rail_plot_place_labels(pr, npr, logx, w.x0, w.x1, w.wmm,
	    w.lht, &w.rowh)) < 0)
		goto out;
	w.rowh += 0.5 * w.lht;	/* the pitch of the rows */
	psd_yrange(&g, ytop, o, &w, pr, npr, r, n, campaign ? &mb : NULL,
	    logx);
	plwind(w.x0, w.x1, g.ylo, g.yhi);
	rail_plot_desc_add(d, "x range: %g-%g Hz; ", g.xlo, g.xhi);
	rail_plot_desc_add(d, "y range: %g-%g dB; ", g.ylo, g.yhi);
	/* The top of the label rows, in dB. */
	top = g.ylo + (w.nrow * w.rowh + 0.3 * w.lht) / w.hmm * (g.yhi - g.ylo);
	/* The band of interest, shaded, under everything. */
	if (bhi > blo && bhi > g.xlo && blo < g.xhi) {
		plcol0(COL_BAND);
		bx[0] = bx[3] = wx(logx, fmax(blo, g.xlo));
		bx[1] = bx[2] = wx(logx, fmin(bhi, g.xhi));
		by[0] = by[1] = g.ylo;
		by[2] = by[3] = g.yhi;
		plfill(4, bx, by);
		rail_plot_desc_add(d, "band: %g-%g Hz; ", blo, bhi);
	}
	plcol0(COL_GRID);
	plbox(logx ? "glh" : "g", 0, 0, "g", 0, 0);
	if (campaign && (xs = rail_calloc(2 * mb.n + 1, sizeof *xs)) != NULL &&
	    (ys = rail_calloc(2 * mb.n + 1, sizeof *ys)) != NULL) {
		/* The 10-90 % band, then the median over it. */
		fill_between(mb.f, mb.q90, mb.q10, mb.n, 0, &g, logx, xs, ys);
		plcol0(COL_CURVE0);
		plwidth(1.6);
		draw_curve(mb.f, mb.med, mb.n, 0, &g, logx, xs, ys);
		plwidth(1);
		rail_plot_desc_add(d, "median of %zu records; 10-90%% band; ",
		    n);
	}
	for (i = 0; i < n && !campaign; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *lo = col(r[i]->psd, "psd_lo");
		const double *hi = col(r[i]->psd, "psd_hi");

		m = rail_block_nrows(r[i]->psd);
		free(xs);
		free(ys);
		xs = rail_calloc(2 * m + 1, sizeof *xs);
		ys = rail_calloc(2 * m + 1, sizeof *ys);
		if (xs == NULL || ys == NULL)
			goto out;
		/* Confidence band: psd_hi forward, psd_lo back. */
		if (lo != NULL && hi != NULL && n == 1) {
			fill_between(f, hi, lo, m, 1, &g, logx, xs, ys);
			rail_plot_desc_add(d, "confidence band; ");
		}
		plcol0(n == 1 ? COL_CURVE0 : COL_CURVE0 + (int)(i % NCURVE));
		plwidth(1.2);
		draw_curve(f, p, m, 1, &g, logx, xs, ys);
		plwidth(1);
		rail_plot_desc_add(d, "record: %s; ", r[i]->name);
	}
	draw_predictions(pr, npr, &g, &w, top, logx, d);
	if (!campaign)
		draw_peaks(r, n, &g, logx, d, npeaks);
	psd_titles(r, n, o, w.wmm, logx, d);
	rail_plot_leg_draw(&leg, w.wmm);
	rail_plot_leg_desc(&leg, d);
	rc = 0;
out:
	rail_plot_mband_free(&mb);
	free(xs);
	free(ys);
	free(pr);
	return rc;
}
