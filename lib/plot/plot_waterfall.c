/*
 * A waterfall: one row per record, ordered by a metadata value (speed, or
 * time with --order start_s), the PSD in dB as colour over the x range,
 * on the first record's frequencies (others interpolated, as the median).
 * The colours span the 2nd to the 99.5th percentile of the values shown,
 * so that a few deep notches do not wash out the rest.
 */
#include "plot_private.h"
#include "plot_median.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "names.h"
#include "quantile.h"

struct wrow {
	double key;
	const struct rec *r;
};

static int
wrow_cmp(const void *a, const void *b)
{
	const struct wrow *x = a, *y = b;

	if (isfinite(x->key) != isfinite(y->key))
		return isfinite(x->key) ? -1 : 1;
	if (isfinite(x->key) && x->key != y->key)
		return x->key < y->key ? -1 : 1;
	return rail_namecmp(x->r->name, y->r->name);
}

/* The record of each row and its order's value, sorted; NULL when out of
 * memory. */
static struct wrow *
wrows(const struct rec *const *r, size_t n, const char *key)
{
	struct wrow *w = rail_calloc(n + 1, sizeof *w);
	size_t i;
	double v;

	if (w == NULL)
		return NULL;
	for (i = 0; i < n; i++) {
		w[i].r = r[i];
		w[i].key = rail_plot_meta_num(r[i]->psd, key, &v) ? v : NAN;
	}
	qsort(w, n, sizeof *w, wrow_cmp);
	return w;
}

/* Row i of z (nx values): record w's PSD in dB at the frequencies f0,
 * interpolated between its own; the finite ones also into all. */
static void
wrow_values(const struct wrow *w, const double *f0, size_t nx, double *z,
    double *all, size_t *nall)
{
	const double *f = col(w->r->psd, "freq_hz");
	const double *p = col(w->r->psd, "psd");
	size_t m = rail_block_nrows(w->r->psd), j, k;

	for (j = 0, k = 0; j < nx; j++) {
		double x = f0[j], y = NAN;

		while (k + 1 < m && f[k + 1] <= x)
			k++;
		if (k < m && f[k] == x)
			y = db(p[k]);
		else if (k + 1 < m && f[k] < x && f[k + 1] > x)
			y = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
			    (x - f[k]) / (f[k + 1] - f[k]);
		z[j] = y;
		if (isfinite(y))
			all[(*nall)++] = y;
	}
}

/* The y axis's title: "records by speed (km/h)", "records by start (s)",
 * a key without a word or unit as it is ("records by train_no"). */
static void
axis_title(const char *key, char *buf, size_t size)
{
	const char *word = rail_plot_key_word(key), *u;
	char ut[48];
	int n;

	n = snprintf(buf, size, "records by %s", word);
	/* The word in lower case within the title ("Start": start). */
	if (word != key && n > 11 && (size_t)n < size)
		buf[11] = (char)tolower((unsigned char)buf[11]);
	u = rail_plot_key_unit(key);
	if (strcmp(u, "1") != 0 && n > 0 && (size_t)n < size) {
		rail_plot_unit_text(u, ut, sizeof ut);
		snprintf(buf + n, size - (size_t)n, " (%s)", ut);
	}
}

/* The rows' labels (the order's values with their unit: a speed in km/h,
 * "24.7 s"), as many as fit the box's height, as the y axis's ticks. */
static int
row_ticks(struct pctx *c, const struct wrow *w, size_t n, const char *key,
    double hpx, int say)
{
	double tv[FIG_MAX_TICKS];
	char lab[FIG_MAX_TICKS][32];
	const char *lp[FIG_MAX_TICKS];
	const char *u = rail_plot_key_unit(key);
	size_t i, nt = 0;
	int step = (int)ceil(1.3 * chr_px(c, 0.8) / (hpx / (double)n));

	if (step < 1)
		step = 1;
	while ((n + (size_t)step - 1) / (size_t)step > FIG_MAX_TICKS)
		step++;
	for (i = 0; i < n; i += (size_t)step) {
		if (!isfinite(w[i].key))
			snprintf(lab[nt], sizeof lab[nt], "-");
		else if (strcmp(u, "km/h") == 0)
			snprintf(lab[nt], sizeof lab[nt], "%.0f km/h",
			    3.6 * w[i].key);
		else if (strcmp(u, "1") == 0)
			snprintf(lab[nt], sizeof lab[nt], "%.4g", w[i].key);
		else
			snprintf(lab[nt], sizeof lab[nt], "%.4g %s", w[i].key,
			    u);
		if (say)
			rail_plot_desc_add(c->d, "row %zu: %s %s; ", i + 1,
			    w[i].r->name, lab[nt]);
		tv[nt] = (double)i + 0.5;
		lp[nt] = lab[nt];
		nt++;
	}
	return fig_axis_fixed_ticks(c->m, &c->p->y, tv, lp, nt);
}

int
rail_plot_waterfall_panel(struct pctx *c)
{
	const rail_plot_opts *o = c->o;
	const struct rec *const *r = c->r;
	size_t n = c->n;
	const char *key = o->order ? o->order : "speed_mps";
	const double *f0 = col(r[0]->psd, "freq_hz");
	size_t nb = rail_block_nrows(r[0]->psd), i, j, nx = 0, j0, nall = 0;
	struct wrow *w = NULL;
	struct range g;
	double ytop, *z = NULL, *all = NULL, *xe = NULL, *ye = NULL, lo, hi;
	double wpx, hpx;
	char lab[160], tbuf[512];
	int rc = -1;

	rail_plot_psd_range(r, n, o, &g, &ytop);
	for (j0 = 0; j0 < nb && !(f0[j0] >= g.xlo); j0++)
		;
	for (j = j0; j < nb && f0[j] <= g.xhi; j++)
		nx++;
	if (nx < 2) {
		c->fig->input_err = 1;
		return rail_fail("fewer than two frequencies in the x range");
	}
	if ((w = wrows(r, n, key)) == NULL ||
	    (z = rail_calloc(nx * n + 1, sizeof *z)) == NULL ||
	    (all = rail_calloc(nx * n + 1, sizeof *all)) == NULL ||
	    (xe = rail_calloc(nx + 1, sizeof *xe)) == NULL ||
	    (ye = rail_calloc(n + 1, sizeof *ye)) == NULL)
		goto out;
	for (i = 0; i < n; i++)
		wrow_values(&w[i], f0 + j0, nx, z + i * nx, all, &nall);
	/* No finite dB (a PSD of zeros): no colour scale, no picture. */
	if (nall == 0) {
		c->fig->input_err = 1;
		rail_fail("no finite PSD in the x range");
		goto out;
	}
	qsort(all, nall, sizeof *all, rail_dbl_cmp);
	lo = rail_quantile(all, nall, 0.02);
	hi = rail_quantile(all, nall, 0.995);
	if (!(hi > lo))
		hi = lo + 1;
	/* Values beyond the scale take its ends; a missing one its bottom. */
	for (i = 0; i < nx * n; i++)
		z[i] = isfinite(z[i]) ? fmin(fmax(z[i], lo), hi) : lo;
	/* Cell j spans from frequency j to j + 1, coloured by the first
	 * (nx - 1 cells a row); row i from i to i + 1. */
	for (i = 0; i < n; i++)
		memmove(z + i * (nx - 1), z + i * nx, (nx - 1) * sizeof *z);
	for (j = 0; j < nx; j++)
		xe[j] = f0[j0 + j];
	for (i = 0; i <= n; i++)
		ye[i] = (double)i;
	axis_title(key, lab, sizeof lab);
	fig_axis_set(c->m, &c->p->x, "Frequency (Hz)", f0[j0],
	    f0[j0 + nx - 1], 0);
	fig_axis_set(c->m, &c->p->y, lab, 0, (double)n, 0);
	rc = fig_set_image(c->m, c->p, z, xe, ye, nx - 1, n, lo, hi,
	    "PSD (dB)");
	z = xe = ye = NULL;
	if (rc < 0)
		goto out;
	rc = -1;
	c->p->title = "";
	/* The rows' labels, for the box's left margin, then as many as the
	 * box's height holds. */
	if (row_ticks(c, w, n, key, 1e9, 0) < 0)
		goto out;
	rail_plot_set_box(c, 0, &wpx, &hpx);
	if (row_ticks(c, w, n, key, hpx, 1) < 0)
		goto out;
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : "");
	if (o->title == NULL)
		snprintf(tbuf, sizeof tbuf, "%zu records by %s, PSD in dB", n,
		    strcmp(key, "speed_mps") == 0 ? "speed" : key);
	rail_plot_fit_title_keep(tbuf, fig_title_room(c->m, c->p), 1.15 * c->chr, strlen(tbuf));
	fig_panel_title(c->m, c->p, tbuf);
	rail_plot_desc_add(c->d, "colour scale: %.0f to %.0f dB; ", lo, hi);
	rail_plot_desc_add(c->d, "waterfall: %zu records ordered by %s; x range: "
	    "%g to %g Hz; title: %s; ", n, key, g.xlo, g.xhi, tbuf);
	rc = 0;
out:
	free(z);
	free(xe);
	free(ye);
	free(w);
	free(all);
	return rc;
}
