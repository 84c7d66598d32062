/*
 * The x and y ranges of a picture of PSDs (plot_private.h), which the PSD
 * panel and the waterfall share: below both panels, so that neither
 * borrows from the other.
 */
#include "plot_private.h"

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

