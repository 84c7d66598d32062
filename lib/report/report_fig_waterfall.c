/*
 * The report's waterfall, a figure model of the one engine (figure.h):
 * one row per record of the campaign's pictures, ordered by speed (then
 * by name; records without a speed last), the PSD in dB as the engine's
 * colour ramp, each row's speed at its side, and the colour bar.  The
 * colours span the 2nd to the 99.5th percentile of the values shown, so
 * that a few deep notches do not wash out the rest; the frequencies are
 * gathered into cells of about 3 px (the mean dB of the bins in a cell,
 * else the nearest bin), so that the page stays small.
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quantile.h"

#define CELL_PX 3	/* about this wide a cell */

struct wrow {
	double speed;
	size_t i;
	const char *name;
};

static int
wrow_cmp(const void *a, const void *b)
{
	const struct wrow *x = a, *y = b;

	if (isfinite(x->speed) != isfinite(y->speed))
		return isfinite(x->speed) ? -1 : 1;
	if (x->speed != y->speed && isfinite(x->speed))
		return x->speed < y->speed ? -1 : 1;
	return rail_report_namecmp(x->name, y->name);
}

/* Row (nf values at fr) as ncell cells over x0..x1 in out. */
static void
cells(const double *row, const double *fr, size_t nf, double x0, double x1,
    size_t ncell, double *out)
{
	size_t k, a, b, cnt;

	for (k = 0; k < ncell; k++) {
		double fa = x0 + (x1 - x0) * (double)k / (double)ncell;
		double fb = x0 + (x1 - x0) * (double)(k + 1) / (double)ncell;
		double s = 0;

		for (a = 0; a < nf && fr[a] < fa; a++)
			;
		for (b = a, cnt = 0; b < nf && fr[b] < fb; b++)
			if (isfinite(row[b])) {
				s += row[b];
				cnt++;
			}
		if (cnt == 0 && a < nf && isfinite(row[a])) {
			s = row[a];
			cnt = 1;
		}
		out[k] = cnt > 0 ? s / (double)cnt : NAN;
	}
}

/* The colours' range: the 2nd to 99.5th percentile of the finite v. */
static int
colour_range(const double *v, size_t n, double *lo, double *hi)
{
	double *all = rail_calloc(n + 1, sizeof *all);
	size_t i, na = 0;

	if (all == NULL)
		return -1;
	for (i = 0; i < n; i++)
		if (isfinite(v[i]))
			all[na++] = v[i];
	qsort(all, na, sizeof *all, rail_dbl_cmp);
	*lo = rail_quantile(all, na, 0.02);
	*hi = rail_quantile(all, na, 0.995);
	if (!isfinite(*lo) || !isfinite(*hi))
		*lo = 0, *hi = 1;
	if (!(*hi > *lo))
		*hi = *lo + 1;
	free(all);
	return 0;
}

/* The rows' speeds as the y axis's tick labels, as many as fit. */
static int
row_ticks(fig_model *m, fig_panel *p, const struct wrow *rows, size_t nrec)
{
	double *at = rail_calloc(nrec + 1, sizeof *at);
	char **lab = rail_calloc(nrec + 1, sizeof *lab);
	size_t i, n = 0, every = (size_t)ceil(1.3 * m->font / ((double)
	    RAIL_REPORT_PIC_H * 0.7 / (double)nrec));
	int rc = -1;

	if (at == NULL || lab == NULL)
		goto out;
	for (i = 0; i < nrec; i += every > 0 ? every : 1) {
		char t[32];

		if (isfinite(rows[i].speed))
			snprintf(t, sizeof t, "%.0f km/h", rows[i].speed);
		else
			snprintf(t, sizeof t, "no speed");
		at[n] = (double)i + 0.5;
		if ((lab[n++] = rail_strdup(t)) == NULL)
			goto out;
	}
	rc = fig_axis_fixed_ticks(m, &p->y, at, (const char *const *)lab, n);
out:
	for (i = 0; lab != NULL && i < n; i++)
		free(lab[i]);
	free(lab);
	free(at);
	return rc;
}

/* The image of the rows, in cells over x0..x1. */
static int
waterfall_image(fig_model *m, fig_panel *p, const struct wrow *rows,
    size_t nrec, const double *mx, const double *fr, size_t nf, double x0,
    double x1)
{
	size_t ncell = RAIL_REPORT_PIC_W / CELL_PX * 3 / 4, i;
	double *v = rail_calloc(nrec * ncell + 1, sizeof *v);
	double *xe = rail_calloc(ncell + 2, sizeof *xe);
	double *ye = rail_calloc(nrec + 2, sizeof *ye), lo, hi;

	if (v == NULL || xe == NULL || ye == NULL)
		goto fail;
	for (i = 0; i < nrec; i++) {
		cells(mx + rows[i].i * nf, fr, nf, x0, x1, ncell, v + i *
		    ncell);
		ye[i] = (double)i;
	}
	ye[nrec] = (double)nrec;
	for (i = 0; i <= ncell; i++)
		xe[i] = x0 + (x1 - x0) * (double)i / (double)ncell;
	if (colour_range(v, nrec * ncell, &lo, &hi) < 0)
		goto fail;
	return fig_set_image(m, p, v, xe, ye, ncell, nrec, lo, hi,
	    "PSD (dB)");
fail:
	free(v);
	free(xe);
	free(ye);
	return -1;
}

int
rail_report_fig_waterfall(const rail_report *r, fig_model **out)
{
	const struct rrec **v;
	const double *fr;
	double *mx, x0, x1;
	size_t nrec, nf, i;
	struct wrow *rows = NULL;
	fig_model *m = NULL;
	fig_panel *p;
	const char *title = "Waterfall: records by speed, PSD in dB";
	int rc = -1;

	*out = NULL;
	if (rail_report_psd_matrix(r, &v, &nrec, &fr, &nf, &mx) < 0)
		return rail_fail("out of memory");
	if (nrec < 2) {
		free(mx);
		free(v);
		return 0;
	}
	x0 = fr[0];
	x1 = rail_report_x_top(v[0], fr[nf - 1]);
	if (!(x1 > x0))
		x1 = x0 + 1;
	if ((rows = rail_calloc(nrec, sizeof *rows)) == NULL ||
	    (m = fig_new(RAIL_REPORT_PIC_W, RAIL_REPORT_PIC_H)) == NULL ||
	    (p = fig_add_panel(m)) == NULL)
		goto out;
	for (i = 0; i < nrec; i++) {
		rows[i].speed = rail_report_meta(v[i]->matches,
		    "speed_mps") * 3.6;
		rows[i].i = i;
		rows[i].name = v[i]->name;
	}
	qsort(rows, nrec, sizeof *rows, wrow_cmp);
	m->title = fig_strdup(m, "Waterfall: records by speed");
	fig_panel_title(m, p, title);
	fig_axis_set(m, &p->x, "Frequency (Hz)", x0, x1, 0);
	fig_axis_set(m, &p->y, "record (by speed)", 0, (double)nrec, 0);
	if (row_ticks(m, p, rows, nrec) < 0 ||
	    waterfall_image(m, p, rows, nrec, mx, fr, nf, x0, x1) < 0)
		goto out;
	rc = fig_layout(m);
out:
	free(rows);
	free(mx);
	free(v);
	if (rc < 0) {
		fig_free(m);
		return rail_fail("out of memory");
	}
	*out = m;
	return 0;
}
