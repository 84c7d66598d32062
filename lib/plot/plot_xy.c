/*
 * railplot's x-y panel (-x COLUMN -y COLUMNS, --by): curves of columns of
 * any table, on linear or logarithmic axes, with what could not be drawn
 * noted (rail_figure_note).
 */
#include "plot_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * Why curve b of block i cannot be drawn on the logarithmic axes, as a
 * note: anypx tells whether any of its values had a positive x.
 */
static int
note_undrawn(rail_figure *fig, size_t i, const rail_plot_opts *o,
    const char *y, const char *what, int anypx)
{
	if (o->logx && !anypx)
		return rail_plot_note_add(fig, i,
		    "curve %s (%s): no positive x values, "
		    "not drawn on a log x axis", y, what);
	if (o->logx)
		return rail_plot_note_add(fig, i,
		    "curve %s (%s): no positive values "
		    "where x is positive, not drawn on log axes", y, what);
	return rail_plot_note_add(fig, i, "curve %s (%s): no positive values, "
	    "not drawn on a log axis", y, what);
}

/* What the two passes over the curves (0: ranges and legend; 1: drawing)
 * gather. */
struct xy {
	rail_figure *fig;
	const rail_plot_opts *o;
	struct desc *d;
	struct pctx *c;
	int pass;
	double xlo, xhi, ylo, yhi;	/* the data's, on the axes' scales */
	size_t ncurve, nfound, ndata;
	const char *xunit, *yunit, *title;
	double *xs, *ys;		/* the curve being drawn */
};

/* The distinct values of the --by column c[0..m), in order, into vals;
 * their number. */
static size_t
by_values(const double *c, size_t m, double *vals)
{
	size_t k, v, nv = 0;

	for (k = 0; k < m; k++) {
		for (v = 0; v < nv; v++)
			if (vals[v] == c[k])
				break;
		if (v == nv)
			vals[nv++] = c[k];
	}
	return nv;
}

/*
 * One curve: column y against x of block i (the rows where the --by
 * column bycol is val, when there is one), named leg, what in notes.
 */
static int
xy_curve(struct xy *s, size_t i, const double *x, const double *y,
    const double *bycol, double val, size_t m, const char *ycol,
    const char *leg, const char *what)
{
	const rail_plot_opts *o = s->o;
	size_t k, q = 0, nd = 0, ns = 0;
	int anypx = 0, colour;
	enum fig_dash dash;

	/* The style by the curve's place among all, drawn or not, so that a
	 * curve keeps it on a log axis that leaves another out; past the
	 * palette, dashed, then dotted. */
	colour = COL_CURVE0 + (int)(s->nfound % NCURVE);
	dash = (enum fig_dash)(s->nfound / NCURVE % 3);
	s->nfound++;
	free(s->xs);
	free(s->ys);
	s->xs = rail_calloc(m + 1, sizeof *s->xs);
	s->ys = rail_calloc(m + 1, sizeof *s->ys);
	if (s->xs == NULL || s->ys == NULL)
		return -1;
	for (k = 0; k < m; k++) {
		int in;

		if (bycol != NULL && bycol[k] != val)
			continue;
		in = isfinite(x[k]) && isfinite(y[k]) &&
		    !(isfinite(o->xlo) && x[k] < o->xlo) &&
		    !(isfinite(o->xhi) && x[k] > o->xhi);
		s->xs[q] = in ? wx(o->logx, x[k]) : NAN;
		s->ys[q] = in ? wx(o->logy, y[k]) : NAN;
		nd += in;
		if (isfinite(s->xs[q])) {
			anypx = 1;
			if (s->pass == 0) {
				s->xlo = fmin(s->xlo, s->xs[q]);
				s->xhi = fmax(s->xhi, s->xs[q]);
			}
		}
		if (isfinite(s->xs[q]) && isfinite(s->ys[q])) {
			ns++;
			if (s->pass == 0) {
				s->ylo = fmin(s->ylo, s->ys[q]);
				s->yhi = fmax(s->yhi, s->ys[q]);
			}
		}
		q++;
	}
	s->ndata += nd > 0;
	if (ns == 0) {
		if (nd == 0)
			return 0;
		if (s->pass == 0 && note_undrawn(s->fig, i, o, ycol, what,
		    anypx) < 0)
			return -1;
		if (s->pass == 1)
			rail_plot_desc_add(s->d, "not drawn (no value for the "
			    "log axis): %s; ", leg);
		return 0;
	}
	if (s->pass == 0 && fig_add_legend(s->c->m, s->c->p, 'l',
	    rail_plot_rgb(colour), dash, FIG_CIRCLE, leg) < 0)
		return -1;
	if (s->pass == 1) {
		if (rail_plot_curve(s->c, s->xs, s->ys, q, o->logx, o->logy,
		    colour, dash, 1) < 0)
			return -1;
		rail_plot_desc_add(s->d, "curve: %s", leg);
		if (ns < nd)
			rail_plot_desc_add(s->d, " (%zu of %zu values <= 0 not "
			    "drawn)", nd - ns, nd);
		rail_plot_desc_add(s->d, "; ");
	}
	s->ncurve++;
	return 0;
}

/* The curves of block i: each y column, for each --by value. */
static int
xy_block(struct xy *s, size_t i, double **vals)
{
	const rail_plot_opts *o = s->o;
	const rail_block *b = s->fig->b[i];
	long jx = rail_block_find_column(b, o->xcol);
	long jb = o->by ? rail_block_find_column(b, o->by) : -1;
	const double *x, *bycol;
	char leg[128], what[128];
	size_t j, v, nv = 1, m;

	if (jx < 0 || (o->by != NULL && jb < 0))
		return 0;
	x = rail_block_column(b, (size_t)jx);
	bycol = jb >= 0 ? rail_block_column(b, (size_t)jb) : NULL;
	m = rail_block_nrows(b);
	free(*vals);
	if ((*vals = rail_calloc(m + 1, sizeof **vals)) == NULL)
		return -1;
	if (bycol != NULL)
		nv = by_values(bycol, m, *vals);
	for (j = 0; j < o->nycols; j++) {
		long jy = rail_block_find_column(b, o->ycols[j]);

		if (jy < 0)
			continue;
		if (s->xunit == NULL) {
			s->xunit = rail_block_column_unit(b, (size_t)jx);
			s->yunit = rail_block_column_unit(b, (size_t)jy);
			s->title = rail_block_table(b);
		}
		for (v = 0; v < nv; v++) {
			if (bycol != NULL) {
				snprintf(leg, sizeof leg, "%s %s=%g",
				    o->ycols[j], o->by, (*vals)[v]);
				snprintf(what, sizeof what, "%s %g", o->by,
				    (*vals)[v]);
			} else {
				snprintf(leg, sizeof leg, "%s %s",
				    rail_block_record(b), o->ycols[j]);
				snprintf(what, sizeof what, "%s",
				    rail_block_record(b));
			}
			if (xy_curve(s, i, x, rail_block_column(b, (size_t)jy),
			    bycol, bycol ? (*vals)[v] : 0, m, o->ycols[j], leg,
			    what) < 0)
				return -1;
		}
	}
	return 0;
}

/* After the first pass: what is missing as a message, or the ranges set
 * (padded, or --xrange and --yrange), the box, the grid. */
static int
xy_frame(struct xy *s, double *wmm, double *hmm)
{
	const rail_plot_opts *o = s->o;

	/* What follows fails on the inputs' content (railplot names them). */
	s->fig->input_err = 1;
	if (s->nfound == 0)
		/* x may be a metadata key (speed_mps) that the tables
		 * lack: say that too. */
		return rail_fail("no table has the columns %s and "
		    "%s%s%s%s%s%s", o->xcol, o->ycols[0],
		    o->by ? " and " : "", o->by ? o->by : "",
		    o->by ? "" : ", nor a metadata entry ",
		    o->by ? "" : o->xcol, o->by ? "" :
		    strcmp(o->xcol, "speed_mps") == 0 ?
		    " (no speed: railwelch --meta speed=...)" : "");
	if (s->ndata == 0)
		return rail_fail("no finite values of %s and %s%s", o->xcol,
		    o->ycols[0], isfinite(o->xlo) ? " within --xrange" : "");
	if (s->ncurve == 0)
		return rail_fail("no curve has a value that the logarithmic "
		    "axis can show");
	if (isfinite(o->ylo) && (s->yhi < wx(o->logy, o->ylo) ||
	    s->ylo > wx(o->logy, o->yhi)))
		/* Every value above or below --yrange: an empty frame. */
		return rail_fail("nothing to draw: no value of %s within "
		    "--yrange %g:%g (the values: %g to %g)", o->ycols[0],
		    o->ylo, o->yhi, o->logy ? pow(10, s->ylo) : s->ylo,
		    o->logy ? pow(10, s->yhi) : s->yhi);
	s->fig->input_err = 0;
	if (s->xhi <= s->xlo) {
		s->xlo -= 0.5;
		s->xhi = s->xlo + 1;
	}
	if (s->yhi <= s->ylo) {
		s->yhi = s->ylo + 1;
		s->ylo -= 1;
	}
	if (isfinite(o->ylo)) {
		s->ylo = wx(o->logy, o->ylo);
		s->yhi = wx(o->logy, o->yhi);
	} else {
		double pad = 0.05 * (s->yhi - s->ylo);

		s->ylo -= pad;
		s->yhi += pad;
	}
	if (isfinite(o->xlo)) {
		s->xlo = wx(o->logx, o->xlo);
		s->xhi = wx(o->logx, o->xhi);
	}
	if (s->ndata < 2)
		s->c->p->legend_off = 1;
	fig_axis_set(s->c->m, &s->c->p->x, "x", o->logx ? pow(10, s->xlo) :
	    s->xlo, o->logx ? pow(10, s->xhi) : s->xhi, o->logx);
	fig_axis_set(s->c->m, &s->c->p->y, "y", o->logy ? pow(10, s->ylo) :
	    s->ylo, o->logy ? pow(10, s->yhi) : s->yhi, o->logy);
	s->c->p->title = "";
	rail_plot_set_box(s->c, 0, wmm, hmm);
	return 0;
}

/*
 * x-y curves of columns of every block that has them.  The data of a curve
 * are its rows with finite x and y (within --xrange); the x range is the
 * data's, the y range that of the values drawn.  On a logarithmic axis the
 * values <= 0 are not drawn (a gap in the line); a curve with no value
 * left is not drawn, not in the legend, and noted (rail_figure_note).
 */
int
rail_plot_xy_panel(struct pctx *c)
{
	rail_figure *fig = c->fig;
	const rail_plot_opts *o = c->o;
	struct desc *d = c->d;
	struct xy s;
	double *vals = NULL, wmm = 1, hmm = 1;
	char xl[128], yl[256], ut[96], tbuf[512];
	size_t i;
	int rc = -1;

	memset(&s, 0, sizeof s);
	s.fig = fig;
	s.o = o;
	s.d = d;
	s.c = c;
	s.xlo = s.ylo = INFINITY;
	s.xhi = s.yhi = -INFINITY;
	for (s.pass = 0; s.pass < 2; s.pass++) {
		s.ncurve = s.nfound = s.ndata = 0;
		for (i = 0; i < fig->nb; i++)
			if (xy_block(&s, i, &vals) < 0)
				goto out;
		if (s.pass == 0 && xy_frame(&s, &wmm, &hmm) < 0)
			goto out;
	}
	rail_plot_unit_text(s.xunit && *s.xunit ? s.xunit : "1", ut,
	    sizeof ut);
	snprintf(xl, sizeof xl, "%s (%s)", o->xcol, ut);
	rail_plot_unit_text(s.yunit && *s.yunit ? s.yunit : "1", ut,
	    sizeof ut);
	if (o->nycols == 1)
		snprintf(yl, sizeof yl, "%s (%s)", o->ycols[0], ut);
	else
		snprintf(yl, sizeof yl, "(%s)", ut);
	if (o->title != NULL)
		s.title = o->title;
	snprintf(tbuf, sizeof tbuf, "%s", s.title ? s.title : "");
	rail_plot_fit_title_keep(tbuf, fig_title_room(c->m, c->p), 1.15 * c->chr, strlen(tbuf));
	fig_panel_title(c->m, c->p, tbuf);
	c->p->x.title = fig_strdup(c->m, xl);
	c->p->y.title = fig_strdup(c->m, yl);
	rail_plot_desc_add(d, "x range: %g to %g%s%s; title: %s; x: %s; y: %s; ",
	    o->logx ? pow(10, s.xlo) : s.xlo, o->logx ? pow(10, s.xhi) :
	    s.xhi, s.xunit && *s.xunit ? " " : "", s.xunit ? s.xunit : "",
	    s.title, xl, yl);
	rc = 0;
out:
	free(s.xs);
	free(s.ys);
	free(vals);
	return rc;
}
