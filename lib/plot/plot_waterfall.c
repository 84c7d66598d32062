/*
 * A waterfall: one row per record, ordered by a metadata value (speed, or
 * time with --order start_s), the PSD in dB as colour over the x range,
 * on the first record's frequencies (others interpolated, as the median).
 * The colours span the 2nd to the 99.5th percentile of the values shown,
 * so that a few deep notches do not wash out the rest.
 */
#include "plot_private.h"
#include "plot_legend.h"
#include "plot_median.h"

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

int
rail_plot_waterfall_panel(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct desc *d)
{
	const char *key = o->order ? o->order : "speed_mps";
	const double *f0 = col(r[0]->psd, "freq_hz");
	size_t nb = rail_block_nrows(r[0]->psd), i, j, k, nx = 0, j0, nall = 0;
	struct wrow *w = NULL;
	struct range g;
	double ytop, **z = NULL, *all = NULL, lo, hi, wmm, hmm, v;
	struct legend lg;
	char lab[64], tbuf[512];
	int rc = -1, step;

	memset(&lg, 0, sizeof lg);
	rail_plot_psd_range(r, n, o, &g, &ytop);
	for (j0 = 0; j0 < nb && !(f0[j0] >= g.xlo); j0++)
		;
	for (j = j0; j < nb && f0[j] <= g.xhi; j++)
		nx++;
	if (nx < 2)
		return rail_fail("fewer than two frequencies in the x range");
	if ((w = rail_calloc(n, sizeof *w)) == NULL ||
	    (z = rail_calloc(nx, sizeof *z)) == NULL ||
	    (all = rail_calloc(nx * n + 1, sizeof *all)) == NULL)
		goto out;
	for (i = 0; i < n; i++) {
		w[i].r = r[i];
		w[i].key = rail_plot_meta_num(r[i]->psd, key, &v) ? v : NAN;
	}
	qsort(w, n, sizeof *w, wrow_cmp);
	/* n + 1 values a column: plimage colours the cell between two
	 * samples by the first, so that n rows need n + 1 samples (the last
	 * repeats the top row). */
	for (j = 0; j < nx; j++)
		if ((z[j] = rail_calloc(n + 1, sizeof **z)) == NULL)
			goto out;
	for (i = 0; i < n; i++) {
		const double *f = col(w[i].r->psd, "freq_hz");
		const double *p = col(w[i].r->psd, "psd");
		size_t m = rail_block_nrows(w[i].r->psd);

		for (j = 0, k = 0; j < nx; j++) {
			double x = f0[j0 + j], y = NAN;

			while (k + 1 < m && f[k + 1] <= x)
				k++;
			if (k < m && f[k] == x)
				y = db(p[k]);
			else if (k + 1 < m && f[k] < x && f[k + 1] > x)
				y = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
				    (x - f[k]) / (f[k + 1] - f[k]);
			z[j][i] = y;
			if (isfinite(y))
				all[nall++] = y;
		}
	}
	qsort(all, nall, sizeof *all, rail_dbl_cmp);
	lo = rail_quantile(all, nall, 0.02);
	hi = rail_quantile(all, nall, 0.995);
	if (!(hi > lo))
		hi = lo + 1;
	/* plimage leaves values outside [lo, hi] blank: clamp them. */
	for (j = 0; j < nx; j++) {
		for (i = 0; i < n; i++)
			z[j][i] = isfinite(z[j][i]) ? fmin(fmax(z[j][i], lo),
			    hi) :
			    lo;
		z[j][n] = z[j][n - 1];
	}
	for (k = 0; k < NRAMP; k++) {
		snprintf(lab, sizeof lab, "%.0f dB", round(lo + (hi - lo) *
		    (double)(NRAMP - 1 - k) / (NRAMP - 1)) + 0.0);
		rail_plot_leg_add(&lg, PL_LEGEND_COLOR_BOX,
		    COL_RAMP0 + NRAMP - 1 -
		    (int)k, 1, lab);
	}
	rail_plot_set_box(rail_plot_leg_room(&lg, 8 * chr_mm()), &wmm, &hmm);
	plwind(g.xlo, g.xhi, 0, (double)n);
	{
		PLFLT pos[NRAMP], rr[NRAMP], gg[NRAMP], bb[NRAMP];

		for (k = 0; k < NRAMP; k++) {
			pos[k] = (double)k / (NRAMP - 1);
			rr[k] = ramp_rgb[k][0] / 255.0;
			gg[k] = ramp_rgb[k][1] / 255.0;
			bb[k] = ramp_rgb[k][2] / 255.0;
		}
		plscmap1l(1, NRAMP, pos, rr, gg, bb, NULL);
	}
	plimage((const PLFLT *const *)z, (PLINT)nx, (PLINT)n + 1, f0[j0],
	    f0[j0 + nx - 1], 0, (double)n, lo, hi, f0[j0], f0[j0 + nx - 1],
	    0, (double)n);
	plcol0(COL_FG);
	plbox("bcnst", 0, 0, "bc", 0, 0);
	/* The order's values beside the rows, as many as fit. */
	plschr(0, 0.7 * rail_plot_base_chr);
	step = (int)ceil(1.3 * chr_mm() / (hmm / (double)n));
	if (step < 1)
		step = 1;
	for (i = 0; i < n; i += (size_t)step) {
		if (!isfinite(w[i].key))
			snprintf(lab, sizeof lab, "-");
		else if (strcmp(key, "speed_mps") == 0)
			snprintf(lab, sizeof lab, "%.0f km/h", 3.6 * w[i].key);
		else
			snprintf(lab, sizeof lab, "%.4g", w[i].key);
		plmtex("rv", 0.6, ((double)i + 0.5) / (double)n, 0, lab);
		rail_plot_desc_add(d, "row %zu: %s %s; ", i + 1, w[i].r->name,
		    lab);
	}
	plschr(0, rail_plot_base_chr);
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : "");
	if (o->title == NULL)
		snprintf(tbuf, sizeof tbuf, "%zu records by %s, PSD in dB", n,
		    strcmp(key, "speed_mps") == 0 ? "speed" : key);
	rail_plot_fit_title(tbuf, rail_plot_title_room(wmm));
	snprintf(lab, sizeof lab, "records by %s", strcmp(key, "speed_mps") ==
	    0 ? "speed" : key);
	pllab("Frequency (Hz)", lab, tbuf);
	rail_plot_leg_fit(&lg, hmm);
	{
		/* The colour scale right of the row labels. */
		PLFLT lw, lh;
		double ht = chr_mm() * LEG_SCALE;

		pllegend(&lw, &lh, PL_LEGEND_BOUNDING_BOX,
		    PL_POSITION_OUTSIDE | PL_POSITION_RIGHT |
		    PL_POSITION_VIEWPORT, 8 * chr_mm() / wmm, 0,
		    LEG_SAMPLE * ht / wmm, COL_BG, COL_FAINT, 1, 0, 0, lg.n,
		    lg.opt, 1.0, LEG_SCALE, 2.0, 0, lg.tcol, lg.text, lg.bcol,
		    lg.bpat, lg.bscale, lg.bwidth, lg.lcol, lg.lsty, lg.lwidth,
		    lg.scol, lg.sscale, lg.snum, lg.sym);
	}
	rail_plot_leg_desc(&lg, d);
	rail_plot_desc_add(d, "waterfall: %zu records ordered by %s; x range: "
	    "%g-%g Hz; title: %s; ", n, key, g.xlo, g.xhi, tbuf);
	rc = 0;
out:
	for (j = 0; z != NULL && j < nx; j++)
		free(z[j]);
	free(z);
	free(w);
	free(all);
	return rc;
}
