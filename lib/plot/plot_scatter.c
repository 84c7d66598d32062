/*
 * Scatter against a metadata value: -x KEY names no column but a number
 * every table of a record carries (speed_mps, start_s, ...); each row of
 * the record's most derived table with the y column (matches, else peaks,
 * else any but psd and predictions) is a point at that value.  With y
 * freq_hz, the predictions of the records are lines over the x range: one
 * per prediction (spacing within 1 mm and frequency within 3 % of the
 * line's first), through its frequency at each record's x; explained
 * peaks (a pred_hz) and unexplained ones are marked apart.
 */
#include "plot_private.h"
#include "plot_labels.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track.h"

int
rail_plot_is_scatter(const rail_figure *fig, const rail_plot_opts *o)
{
	size_t i;
	double v;
	int meta = 0;

	if (o->xcol == NULL || o->by != NULL || o->nycols != 1)
		return 0;
	for (i = 0; i < fig->nb; i++) {
		if (rail_block_find_column(fig->b[i], o->xcol) >= 0)
			return 0;
		meta |= rail_block_find_column(fig->b[i], o->ycols[0]) >= 0 &&
		    rail_plot_meta_num(fig->b[i], o->xcol, &v);
	}
	return meta;
}

/* The table of block b's record that gives the points, or NULL. */
static int
scatter_source(const rail_figure *fig, const rail_block *b, const char *y)
{
	const char *t = rail_block_table(b);
	size_t i;

	if (rail_block_find_column(b, y) < 0 || strcmp(t, "predictions") == 0)
		return 0;
	if (strcmp(t, "matches") == 0)
		return 1;
	for (i = 0; i < fig->nr; i++) {
		const struct rec *r = &fig->r[i];

		if (strcmp(r->name, rail_block_record(b)) != 0)
			continue;
		if (r->matches != NULL &&
		    rail_block_find_column(r->matches, y) >= 0)
			return 0;
		if (strcmp(t, "psd") == 0 && r->peaks != NULL &&
		    rail_block_find_column(r->peaks, y) >= 0)
			return 0;
	}
	return strcmp(t, "psd") != 0;
}

/* The x of a point: metadata key k of b, in km/h for a speed in m/s
 * (rail_plot_key_unit); 0 when b has no number for it. */
static int
x_of(const rail_block *b, const char *k, double *v)
{
	size_t n = strlen(k);

	if (!rail_plot_meta_num(b, k, v))
		return 0;
	if (n > 4 && strcmp(k + n - 4, "_mps") == 0)
		*v *= 3.6;
	return 1;
}

struct sline {
	double spacing, f0;
	int order, seen, kind;
	double *x, *y;
	size_t n;
};

static void
sline_free(struct sline *l, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++) {
		free(l[i].x);
		free(l[i].y);
	}
	free(l);
}

/* Add the prediction (x, f) to its line, or start one. */
static int
sline_add(struct sline **l, size_t *n, double x, double f, double spacing,
    int order, int seen, int kind)
{
	struct sline *q;
	double *a, *b;
	size_t i;

	for (i = 0; i < *n; i++)
		if (rail_same_track((*l)[i].kind, (*l)[i].spacing, (*l)[i].f0,
		    kind, spacing, f))
			break;
	if (i == *n) {
		if ((q = rail_realloc(*l, (*n + 1) * sizeof *q)) == NULL)
			return -1;
		*l = q;
		memset(&q[i], 0, sizeof q[i]);
		q[i].spacing = spacing;
		q[i].f0 = f;
		q[i].order = order;
		q[i].kind = kind;
		(*n)++;
	}
	q = &(*l)[i];
	if ((a = rail_realloc(q->x, (q->n + 1) * sizeof *a)) == NULL)
		return -1;
	q->x = a;
	if ((b = rail_realloc(q->y, (q->n + 1) * sizeof *b)) == NULL)
		return -1;
	q->y = b;
	q->x[q->n] = x;
	q->y[q->n++] = f;
	q->seen |= seen;
	return 0;
}

/*
 * The wavelengths (m) of the kind 2 rows ("fixed wavelength") of the
 * summary tables among the figure's blocks, into lam (at most max); the
 * number of them.  Only against a speed in m/s (x = speed_mps), where the
 * line f = V / lambda means something.
 */
static size_t
wavelengths(const rail_figure *fig, const rail_plot_opts *o, double *lam,
    size_t max)
{
	size_t i, k, n = 0;

	if (strcmp(o->xcol, "speed_mps") != 0)
		return 0;
	for (i = 0; i < fig->nb; i++) {
		const rail_block *b = fig->b[i];
		const double *kd = col(b, "kind"), *wl = col(b,
		    "wavelength_mean_m");

		if (strcmp(rail_block_table(b), "summary") != 0 || kd == NULL ||
		    wl == NULL)
			continue;
		for (k = 0; k < rail_block_nrows(b); k++)
			if (kd[k] == 2 && wl[k] > 0 && isfinite(wl[k])) {
				if (lam != NULL && n < max)
					lam[n] = wl[k];
				n++;
			}
	}
	return lam != NULL && n > max ? max : n;
}

/* The predicted lines, from the predictions tables (else the predictions
 * the matches name), within --yrange; *ylo and *yhi widened to them. */
static int
scatter_lines(const rail_figure *fig, const rail_plot_opts *o,
    struct sline **ln, size_t *nln, double *ylo, double *yhi)
{
	size_t i, k, m;
	double v;

	for (i = 0; i < fig->nr; i++) {
		const struct rec *r = &fig->r[i];
		const rail_block *pb = r->pred ? r->pred : r->matches;
		const double *pf, *ps, *po, *ob, *kd;

		if (pb == NULL || !x_of(pb, o->xcol, &v))
			continue;
		kd = col(pb, r->pred ? "kind" : "pred_kind");
		pf = col(pb, r->pred ? "freq_hz" : "pred_hz");
		ps = col(pb, "spacing_m");
		po = col(pb, "order");
		ob = r->pred ? col(pb, "observed") : NULL;
		if (pf == NULL || ps == NULL)
			continue;
		m = rail_block_nrows(pb);
		for (k = 0; k < m; k++) {
			if (!isfinite(pf[k]) || (isfinite(o->ylo) &&
			    (pf[k] < o->ylo || pf[k] > o->yhi)))
				continue;
			if (sline_add(ln, nln, v, pf[k], ps[k], po ?
			    rail_int_of(po[k]) : 0, ob ? ob[k] != 0 : 1, kd ?
			    rail_int_of(kd[k]) : 0) < 0)
				return -1;
			*ylo = fmin(*ylo, pf[k]);
			*yhi = fmax(*yhi, pf[k]);
		}
	}
	return 0;
}

/* y of line q at x: linear between its points, its ends beyond them. */
static double
sline_at(const struct sline *q, double x)
{
	size_t a;

	if (x <= q->x[0] || q->x[q->n - 1] == q->x[0])
		return q->y[0];
	for (a = 1; a < q->n; a++)
		if (x <= q->x[a])
			return q->x[a] == q->x[a - 1] ? q->y[a] : q->y[a - 1] +
			    (q->y[a] - q->y[a - 1]) * (x - q->x[a - 1]) /
			    (q->x[a] - q->x[a - 1]);
	return q->y[q->n - 1];
}

/* The line of prediction q sorted by x. */
static void
sline_sort(struct sline *q)
{
	size_t a, b;
	double t;

	for (a = 1; a < q->n; a++)
		for (b = a; b > 0 && q->x[b - 1] > q->x[b]; b--) {
			t = q->x[b];
			q->x[b] = q->x[b - 1];
			q->x[b - 1] = t;
			t = q->y[b];
			q->y[b] = q->y[b - 1];
			q->y[b - 1] = t;
		}
}

/*
 * The predicted lines under the points, each with its label near the
 * right end of the box, where fig_place_labels finds it room clear of
 * every marker, line and label (else it is left out: its line and the
 * legend remain).  The labels are placed when the points are in.
 */
static int
draw_slines(struct pctx *c, struct sline *ln, size_t nln,
    const struct range *g)
{
	double dx = g->xhi - g->xlo;
	char lab[64];
	size_t k, a;

	for (k = 0; k < nln; k++) {
		struct sline *q = &ln[k];
		int colour = q->seen ? COL_PRED : COL_FAINT;
		enum fig_dash dash = q->seen ? FIG_DASHED : FIG_DOTTED;
		double t, lw, xl;

		sline_sort(q);
		if (q->x[q->n - 1] == q->x[0]) {
			/* One x: its frequency across the range. */
			for (a = 1, t = q->y[0]; a < q->n; a++)
				t += q->y[a];
			t /= (double)q->n;
			if (fig_add_line(c->m, c->p, g->xlo, t, g->xhi, t,
			    rail_plot_rgb(colour), dash, NULL) < 0)
				return -1;
			for (a = 0; a < q->n; a++)
				q->y[a] = t;
		} else if (rail_plot_curve(c, q->x, q->y, q->n, 0, 0, colour,
		    dash, 1) < 0)
			return -1;
		rail_plot_pred_label(&(struct pred){ .order = q->order,
		    .spacing = q->spacing, .kind = q->kind }, lab,
		    sizeof lab);
		rail_plot_desc_add(c->d, "predicted%s: %s; ", q->seen ? "" :
		    " (not observed)", lab);
		if (!q->seen)
			continue;
		/* Its middle half a label's width (and the margin that
		 * fig_place_labels keeps from the frame) in from the right
		 * end. */
		lw = fig_text_width(lab, chr_px(c, 0.8));
		xl = g->xhi - (0.55 * lw + 0.5 * chr_px(c, 0.8)) / c->p->w * dx;
		if (fig_add_label(c->m, c->p, xl, sline_at(q, xl), lab,
		    rail_plot_rgb(COL_PRED)) < 0)
			return -1;
		fig_last_label(c->p)->size = chr_px(c, 0.8);
	}
	return 0;
}

/* The summary's fixed wavelengths: f = V / lambda (V in m/s, the axis in
 * km/h), the part inside the box. */
static int
draw_wavelengths(struct pctx *c, const struct range *g)
{
	double lam[FIG_LEGEND_MAX * 2], x0, x1, k = 1;
	size_t nw = wavelengths(c->fig, c->o, lam, FIG_LEGEND_MAX * 2), j;

	if (strcmp(c->o->xcol, "speed_mps") == 0)
		k = 3.6;
	for (j = 0; j < nw; j++) {
		x0 = fmax(g->xlo, g->ylo * lam[j] * k);
		x1 = fmin(g->xhi, g->yhi * lam[j] * k);
		if (!(x1 > x0))
			continue;
		if (fig_add_line(c->m, c->p, x0, x0 / lam[j] / k, x1,
		    x1 / lam[j] / k, rail_plot_rgb(COL_WL), FIG_DASHED,
		    NULL) < 0)
			return -1;
		rail_plot_desc_add(c->d, "fixed wavelength: %g m; ", lam[j]);
	}
	return 0;
}

/* The ranges of the points (x of key, y column y) and the predicted
 * lines, padded, or --xrange and --yrange. */
static int
scatter_range(struct pctx *c, struct sline **ln, size_t *nln,
    struct range *g, const char **yunit)
{
	const rail_plot_opts *o = c->o;
	const char *y = o->ycols[0];
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double v;
	size_t i, k, m;

	for (i = 0; i < c->fig->nb; i++) {
		const rail_block *b = c->fig->b[i];
		const double *yc;

		if (!x_of(b, o->xcol, &v) || !scatter_source(c->fig, b, y))
			continue;
		yc = col(b, y);
		if (*yunit == NULL)
			*yunit = rail_block_column_unit(b,
			    (size_t)rail_block_find_column(b, y));
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++)
			if (isfinite(yc[k])) {
				xlo = fmin(xlo, v);
				xhi = fmax(xhi, v);
				ylo = fmin(ylo, yc[k]);
				yhi = fmax(yhi, yc[k]);
			}
	}
	if (!isfinite(xlo)) {
		c->fig->input_err = 1;
		return rail_fail("no finite values of %s in the tables with a "
		    "%s value", y, o->xcol);
	}
	if (strcmp(y, "freq_hz") == 0 && scatter_lines(c->fig, o, ln, nln,
	    &ylo, &yhi) < 0)
		return -1;
	if (xhi - xlo < 1e-9 * fmax(fabs(xlo), 1)) {
		double h = fmax(0.1 * fabs(xlo), 1);

		xlo -= h;
		xhi += h;
	} else {
		double pad = 0.05 * (xhi - xlo);

		xlo -= pad;
		/* Room on the right for the lines' labels, past the last
		 * points. */
		xhi += *nln > 0 ? 4 * pad : pad;
	}
	if (!(yhi > ylo)) {
		ylo -= 1;
		yhi += 1;
	} else {
		double pad = 0.06 * (yhi - ylo);

		ylo -= pad;
		yhi += pad;
	}
	g->xlo = isfinite(o->xlo) ? o->xlo : xlo;
	g->xhi = isfinite(o->xlo) ? o->xhi : xhi;
	g->ylo = isfinite(o->ylo) ? o->ylo : ylo;
	g->yhi = isfinite(o->ylo) ? o->yhi : yhi;
	return 0;
}

/* The count of each kind of point (RAIL_PEAK_*) and whether any table
 * tells explained peaks from the others (a pred_hz column). */
struct npts {
	size_t n[3];
	int paired;
};

/* The points: explained peaks (a pred_hz) as circles, unexplained ones as
 * diamonds, those on a fixed wavelength of the campaign's summary as
 * squares in its lines' green (a peak on both drawn as what the campaign
 * puts first); pass 0 counts them, pass 1 draws them. */
static int
scatter_points(struct pctx *c, const struct range *g, int pass,
    struct npts *np)
{
	static const enum fig_mark shape[] = { FIG_DIAMOND, FIG_CIRCLE,
	    FIG_SQUARE };
	static const int colour[] = { COL_UNEXP, COL_PEAK, COL_WL };
	const char *y = c->o->ycols[0];
	const rail_block *s = strcmp(y, "freq_hz") == 0 &&
	    strcmp(c->o->xcol, "speed_mps") == 0 ? rail_plot_summary(c->fig) :
	    NULL;
	size_t i, k, m;
	char why[160], tip[224];
	double v;

	for (i = 0; i < c->fig->nb; i++) {
		const rail_block *b = c->fig->b[i];
		const double *yc = col(b, y), *ph = col(b, "pred_hz");

		if (!x_of(b, c->o->xcol, &v) || !scatter_source(c->fig, b, y))
			continue;
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++) {
			int cl;

			if (!isfinite(yc[k]) || yc[k] < g->ylo ||
			    yc[k] > g->yhi || v < g->xlo || v > g->xhi)
				continue;
			cl = rail_plot_peak_class(s, b, k, yc[k], why,
			    sizeof why);
			/* A table without pred_hz: no explanation to tell. */
			if (ph == NULL && cl == RAIL_PEAK_UNEXPLAINED)
				cl = RAIL_PEAK_EXPLAINED;
			if (pass == 0) {
				np->n[cl]++;
				np->paired |= ph != NULL;
				continue;
			}
			snprintf(tip, sizeof tip, "%.4g km/h %.6g Hz: %s", v,
			    yc[k], why);
			if (fig_add_marker(c->m, c->p, v, yc[k], shape[cl],
			    rail_plot_rgb(colour[cl]), s != NULL ||
			    ph != NULL ? tip : NULL, NULL) < 0)
				return -1;
			c->p->marker[c->p->nmarker - 1].size = chr_px(c, 0.8);
			c->npeaks++;
			if (cl == RAIL_PEAK_WAVELENGTH || strstr(why,
			    ", or ") != NULL)
				rail_plot_desc_add(c->d, "%s: %g %g; ", why, v,
				    yc[k]);
			else
				rail_plot_desc_add(c->d, "%s: %g %g; ",
				    cl == RAIL_PEAK_UNEXPLAINED ?
				    "unexplained" : "point", v, yc[k]);
		}
	}
	return 0;
}

/* The legend: what is drawn. */
static void
scatter_legend(struct pctx *c, const struct sline *ln, size_t nln,
    const struct npts *np)
{
	int freq = strcmp(c->o->ycols[0], "freq_hz") == 0;
	size_t k, seen = 0;

	if (np->n[RAIL_PEAK_EXPLAINED] > 0)
		fig_add_legend(c->m, c->p, 'm', rail_plot_rgb(COL_PEAK_KEY),
		    FIG_SOLID, FIG_CIRCLE, np->paired ? "peak, explained" :
		    freq ? "peak" : c->o->ycols[0]);
	if (np->n[RAIL_PEAK_WAVELENGTH] > 0)
		fig_add_legend(c->m, c->p, 'm', rail_plot_rgb(COL_WL_KEY),
		    FIG_SOLID, FIG_SQUARE, "peak, fixed wavelength");
	if (np->n[RAIL_PEAK_UNEXPLAINED] > 0)
		fig_add_legend(c->m, c->p, 'm', rail_plot_rgb(COL_UNEXP_KEY),
		    FIG_SOLID, FIG_DIAMOND, "peak, unexplained");
	for (k = 0; k < nln; k++)
		seen += ln[k].seen != 0;
	if (seen > 0)
		fig_add_legend(c->m, c->p, 'l', rail_plot_rgb(COL_PRED),
		    FIG_DASHED, FIG_CIRCLE, "predicted");
	if (seen < nln)
		fig_add_legend(c->m, c->p, 'l', rail_plot_rgb(COL_FAINT),
		    FIG_DOTTED, FIG_CIRCLE, "predicted, no peak");
	if (wavelengths(c->fig, c->o, NULL, 0) > 0)
		fig_add_legend(c->m, c->p, 'l', rail_plot_rgb(COL_WL),
		    FIG_DASHED, FIG_CIRCLE, "fixed wavelength");
}

int
rail_plot_scatter_panel(struct pctx *c)
{
	const rail_plot_opts *o = c->o;
	const char *y = o->ycols[0], *yunit = NULL;
	struct sline *ln = NULL;
	struct range g;
	size_t i, nln = 0;
	struct npts np;
	char xl[160], yl[160], ut[96], tbuf[512];
	int rc = -1, freq = strcmp(y, "freq_hz") == 0;
	double wpx, hpx;

	memset(&g, 0, sizeof g);
	memset(&np, 0, sizeof np);
	if (scatter_range(c, &ln, &nln, &g, &yunit) < 0)
		goto out;
	rail_plot_unit_text(rail_plot_key_unit(o->xcol), ut, sizeof ut);
	snprintf(xl, sizeof xl, "%s (%s)", rail_plot_key_word(o->xcol), ut);
	rail_plot_unit_text(yunit && *yunit ? yunit : "1", ut, sizeof ut);
	snprintf(yl, sizeof yl, "%s (%s)", rail_plot_key_word(y), ut);
	fig_axis_set(c->m, &c->p->x, xl, g.xlo, g.xhi, 0);
	fig_axis_set(c->m, &c->p->y, yl, g.ylo, g.yhi, 0);
	scatter_points(c, &g, 0, &np);
	/* Lines and labels alone are not a picture (railplot(1)). */
	if (np.n[0] + np.n[1] + np.n[2] == 0) {
		c->fig->input_err = 1;
		rail_fail("nothing to draw: no value of %s within the %s "
		    "%g to %g and the %s %g to %g", y, isfinite(o->xlo) ?
		    "--xrange" : "x range", g.xlo, g.xhi, isfinite(o->ylo) ?
		    "--yrange" : "y range", g.ylo, g.yhi);
		goto out;
	}
	scatter_legend(c, ln, nln, &np);
	c->p->title = "";
	rail_plot_set_box(c, 0, &wpx, &hpx);
	if (draw_slines(c, ln, nln, &g) < 0 || draw_wavelengths(c, &g) < 0 ||
	    scatter_points(c, &g, 1, &np) < 0)
		goto out;
	/* The labels now that every marker and line is in. */
	fig_place_labels(c->p, chr_px(c, 0.8));
	for (i = 0; i < c->p->nlabel; i++) {
		c->p->label[i].fixed = c->p->label[i].placed;
		if (c->p->label[i].placed)
			rail_plot_desc_add(c->d, "label: %s; ",
			    c->p->label[i].text);
	}
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : freq ?
	    "Peak frequency against speed" : "");
	if (o->title == NULL && !freq)
		snprintf(tbuf, sizeof tbuf, "%s against %s", y, o->xcol);
	rail_plot_fit_title_keep(tbuf, fig_title_room(c->m, c->p), 1.15 * c->chr, strlen(tbuf));
	fig_panel_title(c->m, c->p, tbuf);
	rail_plot_desc_add(c->d,
	    "x range: %g to %g %s; title: %s; x: %s; y: %s; points: %zu "
	    "explained, %zu unexplained, %zu fixed wavelength; lines: %zu; ",
	    g.xlo, g.xhi, rail_plot_key_unit(o->xcol), tbuf, xl, yl, np.n[RAIL_PEAK_EXPLAINED],
	    np.n[RAIL_PEAK_UNEXPLAINED], np.n[RAIL_PEAK_WAVELENGTH], nln);
	rc = 0;
out:
	sline_free(ln, nln);
	return rc;
}
