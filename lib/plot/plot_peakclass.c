/*
 * What a peak is, as the campaign tells it (railreport's words,
 * wavelength.h): matched to a prediction (a pred_hz), on one of the
 * summary's fixed wavelengths (f = V / lambda within the tolerance
 * railmatch used), both, or neither.  A peak that is both is drawn as the
 * one the campaign's evidence puts first, and its text says both.
 */
#include "plot_private.h"
#include "plot_labels.h"

#include <stdio.h>
#include <string.h>

#include "track.h"
#include "wavelength.h"

const rail_block *
rail_plot_summary(const rail_figure *fig)
{
	size_t i;

	for (i = 0; i < fig->nb; i++)
		if (strcmp(rail_block_table(fig->b[i]), "summary") == 0 &&
		    col(fig->b[i], "kind") != NULL &&
		    col(fig->b[i], "wavelength_mean_m") != NULL)
			return fig->b[i];
	return NULL;
}

/* Value k of column name of b, NAN when there is none. */
static double
val(const rail_block *b, const char *name, size_t k)
{
	const double *c = col(b, name);

	return c != NULL ? c[k] : NAN;
}

int
rail_plot_peak_class(const rail_block *s, const rail_block *b, size_t k,
    double f, char *why, size_t size)
{
	double ph = val(b, "pred_hz", k), V;
	struct pred p;
	rail_tolerance tol;
	char own[64];
	long w = -1;
	int kind = rail_int_of(val(b, "pred_kind", k));

	memset(&p, 0, sizeof p);
	p.order = rail_int_of(val(b, "order", k));
	p.spacing = val(b, "spacing_m", k);
	p.kind = kind;
	rail_plot_pred_label(&p, own, sizeof own);
	if (s != NULL && rail_plot_meta_num(b, "speed_mps", &V)) {
		rail_block_tolerance(b, &tol);
		w = rail_wavelength_row(s, &tol, V, f, rail_block_df(b));
	}
	if (w < 0) {
		snprintf(why, size, "%s", isfinite(ph) ? own : "unexplained");
		return isfinite(ph) ? RAIL_PEAK_EXPLAINED :
		    RAIL_PEAK_UNEXPLAINED;
	}
	if (!isfinite(ph)) {
		snprintf(why, size, "fixed wavelength %.4f m",
		    val(s, "wavelength_mean_m", (size_t)w));
		return RAIL_PEAK_WAVELENGTH;
	}
	if (rail_wavelength_first(s, (size_t)w, kind, p.spacing, ph)) {
		snprintf(why, size, "fixed wavelength %.4f m, or %s",
		    val(s, "wavelength_mean_m", (size_t)w), own);
		return RAIL_PEAK_WAVELENGTH;
	}
	snprintf(why, size, "%s, or fixed wavelength %.4f m", own,
	    val(s, "wavelength_mean_m", (size_t)w));
	return RAIL_PEAK_EXPLAINED;
}
