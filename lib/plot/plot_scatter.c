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
#include "plot_legend.h"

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

/* A filled marker of radius rad mm: a circle (12-gon), or a diamond. */
static void
dot(double x, double y, double rx, double ry, int diamond)
{
	PLFLT px[12], py[12];
	int k, m = diamond ? 4 : 12;

	for (k = 0; k < m; k++) {
		double a = 2 * M_PI * k / m;

		px[k] = x + (diamond ? 1.3 : 1) * rx * cos(a);
		py[k] = y + (diamond ? 1.3 : 1) * ry * sin(a);
	}
	plfill(m, px, py);
}

/* An axis's word for a column or metadata key, as the HTML report's
 * pictures say it ("Speed (m/s)", "Frequency (Hz)"); other keys as they
 * are. */
static const char *
key_word(const char *k)
{
	static const char *const w[][2] = {
		{ "speed_mps", "Speed" }, { "freq_hz", "Frequency" },
		{ "pred_hz", "Predicted frequency" },
		{ "prominence_db", "Prominence" }, { "level_db", "Level" },
		{ "start_s", "Start" },
	};
	size_t i;

	for (i = 0; i < sizeof w / sizeof w[0]; i++)
		if (strcmp(k, w[i][0]) == 0)
			return w[i][1];
	return k;
}

/* A unit for a metadata key from its suffix (SPEC: SI everywhere). */
static const char *
key_unit(const char *k)
{
	size_t n = strlen(k);

	if (n > 4 && strcmp(k + n - 4, "_mps") == 0)
		return "m/s";
	if (n > 3 && strcmp(k + n - 3, "_hz") == 0)
		return "Hz";
	if (n > 2 && strcmp(k + n - 2, "_s") == 0)
		return "s";
	if (n > 2 && strcmp(k + n - 2, "_m") == 0)
		return "m";
	return "1";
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

		if (pb == NULL || !rail_plot_meta_num(pb, o->xcol, &v))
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

/* The markers (world coordinates) a label must not cover. */
struct pts {
	double *x, *y;
	size_t n;
	double rx, ry;	/* a marker's half size */
};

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

/* Whether box b (x0, x1, y0, y1) is clear of every marker and of the
 * boxes placed before (nb of them) and inside the frame g. */
static int
box_clear(const double *b, const struct pts *p, const double (*done)[4],
    size_t nb, const struct range *g)
{
	size_t i;

	if (b[0] < g->xlo || b[1] > g->xhi || b[2] < g->ylo || b[3] > g->yhi)
		return 0;
	for (i = 0; i < p->n; i++)
		if (p->x[i] + 1.3 * p->rx > b[0] &&
		    p->x[i] - 1.3 * p->rx < b[1] &&
		    p->y[i] + 1.3 * p->ry > b[2] &&
		    p->y[i] - 1.3 * p->ry < b[3])
			return 0;
	for (i = 0; i < nb; i++)
		if (done[i][0] < b[1] && done[i][1] > b[0] &&
		    done[i][2] < b[3] && done[i][3] > b[2])
			return 0;
	return 1;
}

/*
 * The predicted lines under the points, each labelled once: right-aligned
 * just above or below its line (else above or below the markers on it),
 * at the right end of the box or, when a marker or another label is
 * there, at the first place leftwards where none is (steps of half a
 * label); a label that finds no such place in the frame is left out (its
 * line and the legend remain).  wmm x hmm: the
 * box (mm); p: the markers.
 */
static void
draw_slines(struct sline *ln, size_t nln, const struct range *g, double wmm,
    double hmm, const struct pts *p, struct desc *d)
{
	double (*done)[4] = rail_calloc(nln + 1, sizeof *done);
	double dx = g->xhi - g->xlo, dy = g->yhi - g->ylo;
	char lab[64];
	size_t k, nb = 0;

	plschr(0, 0.7 * rail_plot_base_chr);
	for (k = 0; k < nln; k++) {
		struct sline *q = &ln[k];
		size_t a, b;
		PLFLT lx[2], ly[2];
		double t, lw, lh, gap, xr;
		int side, placed = 0;

		for (a = 1; a < q->n; a++)
			for (b = a; b > 0 &&
			    q->x[b - 1] > q->x[b]; b--) {
				t = q->x[b];
				q->x[b] = q->x[b - 1];
				q->x[b - 1] = t;
				t = q->y[b];
				q->y[b] = q->y[b - 1];
				q->y[b - 1] = t;
			}
		plcol0(q->seen ? COL_PRED : COL_FAINT);
		if (q->seen)
			pllsty(2);
		else
			rail_plot_dotted();
		if (q->x[q->n - 1] == q->x[0]) {
			/* One x: its frequency across the range. */
			for (a = 1, t = q->y[0]; a < q->n; a++)
				t += q->y[a];
			lx[0] = g->xlo;
			lx[1] = g->xhi;
			ly[0] = ly[1] = t / (double)q->n;
			plline(2, lx, ly);
			for (a = 0; a < q->n; a++)
				q->y[a] = ly[0];
		} else
			rail_plot_line_runs(q->x, q->y, q->n);
		pllsty(1);
		rail_plot_pred_label(&(struct pred){ .order = q->order,
		    .spacing = q->spacing, .kind = q->kind }, lab,
		    sizeof lab);
		rail_plot_desc_add(d, "predicted%s: %s; ", q->seen ?
		    "" :
		    " (not observed)", lab);
		if (!q->seen || done == NULL)
			continue;
		/* The label's box in world units: its text measured, a line
		 * and a half of height; a quarter line off the line. */
		lw = rail_plot_text_w(lab) * chr_mm() / wmm * dx;
		lh = 1.5 * chr_mm() / hmm * dy;
		gap = 0.25 * chr_mm() / hmm * dy;
		for (xr = g->xhi - 0.01 * dx; !placed && xr - lw >= g->xlo;
		    xr -= 0.5 * lw)
			for (side = 0; side < 4 && !placed; side++) {
				double yl = sline_at(q, xr - 0.5 * lw), bx[4];
				/* Just off the line, else past the markers on
				 * it. */
				double off = side < 2 ? gap : 1.3 * p->ry + gap;

				bx[0] = xr - lw;
				bx[1] = xr;
				bx[2] = side % 2 == 0 ? yl + off : yl - off - lh;
				bx[3] = bx[2] + lh;
				if (!box_clear(bx, p, (const double (*)[4])done,
				    nb, g))
					continue;
				memcpy(done[nb++], bx, sizeof bx);
				plcol0(COL_PRED);
				/* plptex's point: the text's right end, half
				 * way up its height. */
				plptex(xr, 0.5 * (bx[2] + bx[3]), 1, 0, 1,
				    lab);
				rail_plot_desc_add(d, "label: %s; ", lab);
				placed = 1;
			}
	}
	free(done);
	plschr(0, rail_plot_base_chr);
}

/* The summary's fixed wavelengths: f = V / lambda, the part inside the
 * box. */
static void
draw_wavelengths(const rail_figure *fig, const rail_plot_opts *o,
    const struct range *g, struct desc *d)
{
	double lam[NLEG];
	size_t nw = wavelengths(fig, o, lam, NLEG), j;
	PLFLT lx[2], ly[2];

	plcol0(COL_WL);
	pllsty(4);
	for (j = 0; j < nw; j++) {
		lx[0] = fmax(g->xlo, g->ylo * lam[j]);
		lx[1] = fmin(g->xhi, g->yhi * lam[j]);
		if (!(lx[1] > lx[0]))
			continue;
		ly[0] = lx[0] / lam[j];
		ly[1] = lx[1] / lam[j];
		plline(2, lx, ly);
		rail_plot_desc_add(d,
		    "fixed wavelength: %g m; ", lam[j]);
	}
	pllsty(1);
}

int
rail_plot_scatter_panel(rail_figure *fig, const rail_plot_opts *o,
    struct desc *d, int *npoints)
{
	const char *y = o->ycols[0], *yunit = NULL;
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double wmm = 1, hmm = 1, rx = 0, ry = 0, v;
	struct sline *ln = NULL;
	struct pts pt = { NULL, NULL, 0, 0, 0 };
	struct legend lg;
	size_t i, k, m, nln = 0, nex = 0, nun = 0;
	char xl[160], yl[160], tbuf[512];
	int pass, rc = -1, freq = strcmp(y, "freq_hz") == 0, paired = 0;

	memset(&lg, 0, sizeof lg);
	for (i = 0; i < fig->nb; i++) {
		const rail_block *b = fig->b[i];
		const double *yc;

		if (!rail_plot_meta_num(b, o->xcol, &v) || !scatter_source(fig,
		    b, y))
			continue;
		yc = col(b, y);
		if (yunit == NULL)
			yunit = rail_block_column_unit(b,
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
	if (!isfinite(xlo))
		return rail_fail("no finite values of %s in the tables with a "
		    "%s value", y, o->xcol);
	if (freq && scatter_lines(fig, o, &ln, &nln, &ylo, &yhi) < 0)
		goto out;
	if (xhi - xlo < 1e-9 * fmax(fabs(xlo), 1)) {
		double h = fmax(0.1 * fabs(xlo), 1);

		xlo -= h;
		xhi += h;
	} else {
		double pad = 0.05 * (xhi - xlo);

		xlo -= pad;
		/* Room on the right for the lines' labels, past the last
		 * points. */
		xhi += nln > 0 ? 4 * pad : pad;
	}
	if (!(yhi > ylo)) {
		ylo -= 1;
		yhi += 1;
	} else {
		double pad = 0.06 * (yhi - ylo);

		ylo -= pad;
		yhi += pad;
	}
	if (isfinite(o->xlo)) {
		xlo = o->xlo;
		xhi = o->xhi;
	}
	if (isfinite(o->ylo)) {
		ylo = o->ylo;
		yhi = o->yhi;
	}
	/* The markers, for the labels to keep clear of. */
	for (i = 0, m = 0; i < fig->nb; i++)
		m += rail_block_nrows(fig->b[i]);
	if ((pt.x = rail_calloc(m + 1, sizeof *pt.x)) == NULL ||
	    (pt.y = rail_calloc(m + 1, sizeof *pt.y)) == NULL)
		goto out;
	/* The legend: what was drawn. */
	for (pass = 0; pass < 2; pass++) {
		for (i = 0; i < fig->nb; i++) {
			const rail_block *b = fig->b[i];
			const double *yc = col(b, y), *ph = col(b, "pred_hz");

			if (!rail_plot_meta_num(b, o->xcol, &v) ||
			    !scatter_source(fig, b, y))
				continue;
			m = rail_block_nrows(b);
			for (k = 0; k < m; k++) {
				int un = ph != NULL && isnan(ph[k]);

				if (!isfinite(yc[k]) || yc[k] < ylo ||
				    yc[k] > yhi || v < xlo || v > xhi)
					continue;
				if (pass == 0) {
					if (pt.x != NULL) {
						pt.x[pt.n] = v;
						pt.y[pt.n++] = yc[k];
					}
					nun += un;
					nex += !un;
					paired |= ph != NULL;
					continue;
				}
				plcol0(un ? COL_UNEXP : COL_PEAK);
				dot(v, yc[k], rx, ry, un);
				(*npoints)++;
				rail_plot_desc_add(d, "%s: %g %g; ", un ?
				    "unexplained" :
				    "point", v, yc[k]);
			}
		}
		if (pass == 1)
			break;
		if (nex > 0)
			rail_plot_leg_add(&lg, PL_LEGEND_COLOR_BOX,
			    COL_PEAK_KEY, 1,
			    paired ? "peak, explained" : freq ? "peak" : y);
		if (nun > 0)
			rail_plot_leg_add(&lg, PL_LEGEND_COLOR_BOX,
			    COL_UNEXP_KEY, 1,
			    "peak, unexplained");
		for (k = 0, v = 0; k < nln; k++)
			v += ln[k].seen ? 1 : 0;
		if (v > 0)
			rail_plot_leg_add(&lg, PL_LEGEND_LINE, COL_PRED, 2,
			    "predicted");
		if (v < (double)nln)
			rail_plot_leg_add(&lg, PL_LEGEND_LINE, COL_FAINT,
			    LSTY_DOTTED,
			    "predicted, no peak");
		if (wavelengths(fig, o, NULL, 0) > 0)
			rail_plot_leg_add(&lg, PL_LEGEND_LINE, COL_WL, 4,
			    "fixed wavelength");
		rail_plot_set_box(rail_plot_leg_room(&lg, 0), &wmm, &hmm);
		rail_plot_leg_fit(&lg, hmm);
		plwind(xlo, xhi, ylo, yhi);
		plcol0(COL_GRID);
		plbox("g", 0, 0, "g", 0, 0);
		rx = 0.9 * chr_mm() * 0.45 / wmm * (xhi - xlo);
		ry = 0.9 * chr_mm() * 0.45 / hmm * (yhi - ylo);
		{
			struct range g = { xlo, xhi, ylo, yhi };

			pt.rx = rx;
			pt.ry = ry;
			draw_slines(ln, nln, &g, wmm, hmm, &pt, d);
		}
		{
			struct range g = { xlo, xhi, ylo, yhi };

			draw_wavelengths(fig, o, &g, d);
		}
	}
	plcol0(COL_FG);
	plbox("bcnst", 0, 0, "bcnstv", 0, 0);
	snprintf(xl, sizeof xl, "%s (%s)", key_word(o->xcol),
	    key_unit(o->xcol));
	snprintf(yl, sizeof yl, "%s (%s)", key_word(y), yunit && *yunit ?
	    yunit : "1");
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : freq ?
	    "Peak frequency against speed" : "");
	if (o->title == NULL && !freq)
		snprintf(tbuf, sizeof tbuf, "%s against %s", y, o->xcol);
	rail_plot_fit_title(tbuf, rail_plot_title_room(wmm));
	pllab(xl, yl, tbuf);
	rail_plot_leg_draw(&lg, wmm);
	rail_plot_leg_desc(&lg, d);
	rail_plot_desc_add(d,
	    "x range: %g-%g; title: %s; x: %s; y: %s; points: %zu "
	    "explained, %zu unexplained; lines: %zu; ", xlo, xhi, tbuf, xl, yl,
	    nex, nun, nln);
	rc = 0;
out:
	free(pt.x);
	free(pt.y);
	sline_free(ln, nln);
	return rc;
}
