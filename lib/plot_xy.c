/*
 * railplot's x-y panel (-x COLUMN -y COLUMNS, --by): curves of columns of
 * any table, on linear or logarithmic axes, with what could not be drawn
 * noted (rail_figure_note).
 */
#include "plot_private.h"
#include "plot_legend.h"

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

/*
 * x-y curves of columns of every block that has them.  The data of a curve
 * are its rows with finite x and y (within --xrange); the x range is the
 * data's, the y range that of the values drawn.  On a logarithmic axis the
 * values <= 0 are not drawn (a gap in the line); a curve with no value
 * left is not drawn, not in the legend, and noted (rail_figure_note).
 */
int
rail_plot_xy_panel(rail_figure *fig, const rail_plot_opts *o, struct desc *d)
{
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	size_t i, j, k, m, ncurve = 0, nfound = 0, ndata = 0;
	double *xs = NULL, *ys = NULL, *vals = NULL, wmm, hmm;
	struct legend lg;
	const char *xunit = NULL, *yunit = NULL, *title = NULL;
	char xl[128], yl[256], leg[128], what[128], tbuf[512];
	int pass, rc = -1;

	memset(&lg, 0, sizeof lg);
	for (pass = 0; pass < 2; pass++) {
		ncurve = nfound = ndata = 0;
		for (i = 0; i < fig->nb; i++) {
			const rail_block *b = fig->b[i];
			long jx = rail_block_find_column(b, o->xcol);
			long jb = o->by ? rail_block_find_column(b, o->by) : -1;
			const double *x, *bycol;
			size_t nv = 0, v;

			if (jx < 0 || (o->by != NULL && jb < 0))
				continue;
			x = rail_block_column(b, (size_t)jx);
			bycol = jb >= 0 ? rail_block_column(b, (size_t)jb) :
			    NULL;
			m = rail_block_nrows(b);
			free(vals);
			if ((vals = rail_calloc(m + 1, sizeof *vals)) == NULL)
				goto out;
			/* The distinct values of the --by column, in order. */
			if (bycol != NULL) {
				for (k = 0; k < m; k++) {
					for (v = 0; v < nv; v++)
						if (vals[v] == bycol[k])
							break;
					if (v == nv)
						vals[nv++] = bycol[k];
				}
			} else
				nv = 1;
			for (j = 0; j < o->nycols; j++) {
				long jy = rail_block_find_column(b,
				    o->ycols[j]);
				const double *y;

				if (jy < 0)
					continue;
				y = rail_block_column(b, (size_t)jy);
				if (xunit == NULL) {
					xunit = rail_block_column_unit(b,
					    (size_t)jx);
					yunit = rail_block_column_unit(b,
					    (size_t)jy);
					title = rail_block_table(b);
				}
				for (v = 0; v < nv; v++) {
					size_t q = 0, nd = 0, ns = 0;
					int anypx = 0;

					nfound++;
					free(xs);
					free(ys);
					xs = rail_calloc(m + 1, sizeof *xs);
					ys = rail_calloc(m + 1, sizeof *ys);
					if (xs == NULL || ys == NULL)
						goto out;
					for (k = 0; k < m; k++) {
						int in;

						if (bycol != NULL &&
						    bycol[k] != vals[v])
							continue;
						in = isfinite(x[k]) &&
						    isfinite(y[k]) &&
						    !(isfinite(o->xlo) &&
						    x[k] < o->xlo) &&
						    !(isfinite(o->xhi) &&
						    x[k] > o->xhi);
						xs[q] = in ? wx(o->logx, x[k]) :
						    NAN;
						ys[q] = in ? wx(o->logy, y[k]) :
						    NAN;
						nd += in;
						if (isfinite(xs[q])) {
							anypx = 1;
							if (pass == 0) {
								xlo = fmin(xlo,
								    xs[q]);
								xhi = fmax(xhi,
								    xs[q]);
							}
						}
						if (isfinite(xs[q]) &&
						    isfinite(ys[q])) {
							ns++;
							if (pass == 0) {
								ylo = fmin(ylo,
								    ys[q]);
								yhi = fmax(yhi,
								    ys[q]);
							}
						}
						q++;
					}
					if (bycol != NULL) {
						snprintf(leg, sizeof leg,
						    "%s %s=%g",
						    o->ycols[j], o->by,
						    vals[v]);
						snprintf(what, sizeof what,
						    "%s %g", o->by, vals[v]);
					} else {
						snprintf(leg, sizeof leg,
						    "%s %s",
						    rail_block_record(b),
						    o->ycols[j]);
						snprintf(what, sizeof what,
						    "%s",
						    rail_block_record(b));
					}
					ndata += nd > 0;
					if (ns == 0) {
						if (nd == 0)
							continue;
						if (pass == 0 &&
						    note_undrawn(fig,
						    i, o, o->ycols[j], what,
						    anypx) < 0)
							goto out;
						if (pass == 1)
							rail_plot_desc_add(d,
							    "not drawn "
							    "(no value for the "
							    "log axis): %s; ",
							    leg);
						continue;
					}
					if (pass == 0)
						rail_plot_leg_add(&lg,
						    PL_LEGEND_LINE,
						    COL_CURVE0 +
						    (int)(ncurve % NCURVE), 1,
						    leg);
					if (pass == 1) {
						plcol0(COL_CURVE0 +
						    (int)(ncurve % NCURVE));
						rail_plot_line_runs(xs, ys, q);
						rail_plot_desc_add(d,
						    "curve: %s", leg);
						if (ns < nd)
							rail_plot_desc_add(d,
							    " (%zu of "
							    "%zu values <= 0 not "
							    "drawn)", nd - ns,
							    nd);
						rail_plot_desc_add(d, "; ");
					}
					ncurve++;
				}
			}
		}
		if (pass == 0) {
			if (nfound == 0) {
				/* x may be a metadata key (speed_mps) that
				 * the tables lack: say that too. */
				rc = rail_fail("no table has the columns %s and "
				    "%s%s%s%s%s%s", o->xcol, o->ycols[0],
				    o->by ? " and " : "", o->by ? o->by : "",
				    o->by ? "" : ", nor a metadata entry ",
				    o->by ? "" : o->xcol, o->by ? "" :
				    strcmp(o->xcol, "speed_mps") == 0 ?
				    " (no speed: railwelch --meta speed=...)" :
				    "");
				goto out;
			}
			if (ndata == 0) {
				rc = rail_fail("no finite values of %s and %s%s",
				    o->xcol, o->ycols[0], isfinite(o->xlo) ?
				    " within --xrange" : "");
				goto out;
			}
			if (ncurve == 0) {
				rc = rail_fail("no curve has a value that the "
				    "logarithmic axis can show");
				goto out;
			}
			if (xhi <= xlo) {
				xlo -= 0.5;
				xhi = xlo + 1;
			}
			if (yhi <= ylo) {
				yhi = ylo + 1;
				ylo -= 1;
			}
			if (isfinite(o->ylo)) {
				ylo = wx(o->logy, o->ylo);
				yhi = wx(o->logy, o->yhi);
			} else {
				double pad = 0.05 * (yhi - ylo);

				ylo -= pad;
				yhi += pad;
			}
			if (isfinite(o->xlo)) {
				xlo = wx(o->logx, o->xlo);
				xhi = wx(o->logx, o->xhi);
			}
			if (ndata < 2)
				lg.n = 0;
			rail_plot_set_box(rail_plot_leg_room(&lg, 0), &wmm,
			    &hmm);
			rail_plot_leg_fit(&lg, hmm);
			plwind(xlo, xhi, ylo, yhi);
			plcol0(COL_GRID);
			plbox(o->logx ? "glh" : "g", 0, 0, o->logy ? "glh" :
			    "g", 0, 0);
		}
	}
	plcol0(COL_FG);
	plbox(o->logx ? "bcnstl" : "bcnst", 0, 0,
	    o->logy ? "bcnstvl" : "bcnstv", 0, 0);
	snprintf(xl, sizeof xl, "%s (%s)", o->xcol, xunit && *xunit ?
	    xunit : "1");
	if (o->nycols == 1)
		snprintf(yl, sizeof yl, "%s (%s)", o->ycols[0], yunit &&
		    *yunit ? yunit : "1");
	else
		snprintf(yl, sizeof yl, "(%s)", yunit && *yunit ? yunit : "1");
	if (o->title != NULL)
		title = o->title;
	snprintf(tbuf, sizeof tbuf, "%s", title ? title : "");
	rail_plot_fit_title(tbuf,
	    wmm + 2 * fmax(rail_plot_box_margin - chr_mm(), 0));
	pllab(xl, yl, tbuf);
	rail_plot_leg_draw(&lg, wmm);
	rail_plot_leg_desc(&lg, d);
	rail_plot_desc_add(d, "x range: %g-%g; title: %s; x: %s; y: %s; ",
	    o->logx ? pow(10, xlo) : xlo, o->logx ? pow(10, xhi) : xhi, title,
	    xl, yl);
	rc = 0;
out:
	free(xs);
	free(ys);
	free(vals);
	return rc;
}
