/*
 * A peak on a campaign's fixed wavelength (wavelength.h).
 */
#include "wavelength.h"

#include <math.h>
#include <string.h>

#include "model.h"
#include "track.h"

/* Value i of column name of b, NAN when there is none. */
static double
val(const rail_block *b, const char *name, size_t i)
{
	long j;

	if (b == NULL || (j = rail_block_find_column(b, name)) < 0 ||
	    i >= rail_block_nrows(b))
		return NAN;
	return rail_block_column(b, (size_t)j)[i];
}

void
rail_block_tolerance(const rail_block *b, rail_tolerance *t)
{
	const char *s = b != NULL ? rail_block_get(b, "tolerance") : NULL;
	char buf[64];
	size_t i, j = 0;

	t->abs_hz = t->rel = 0;
	if (s == NULL || strncmp(s, "max(", 4) == 0)
		return;
	for (i = 0; s[i] != '\0' && j + 1 < sizeof buf; i++)
		if (s[i] != ' ')
			buf[j++] = s[i];
	buf[j] = '\0';
	if (rail_tolerance_parse(buf, t) < 0) {
		t->abs_hz = t->rel = 0;
		rail_error_clear();
	}
}

long
rail_wavelength_row(const rail_block *s, const rail_tolerance *t, double V,
    double f, double df)
{
	size_t j, n = s != NULL ? rail_block_nrows(s) : 0;
	double lam = V / f, tol, best = INFINITY;
	long k = -1;

	if (!(f > 0) || !(lam > 0) || !isfinite(lam))
		return -1;
	tol = rail_tolerance_hz(t, df, f) / f;
	for (j = 0; j < n; j++) {
		double l = val(s, "wavelength_mean_m", j);
		double d = fabs(lam - l) / l;

		if (val(s, "kind", j) == RAIL_SUMMARY_WAVELENGTH && l > 0 &&
		    d <= tol && d < best) {
			best = d;
			k = (long)j;
		}
	}
	return k;
}

/* The share of the campaign's records that saw the interference (or
 * pinned-pinned) track of a prediction at pred_hz, or NAN. */
static double
track_share(const rail_block *s, int kind, double spacing, double pred_hz)
{
	size_t j, n = rail_block_nrows(s);
	double best = INFINITY, share = NAN;

	for (j = 0; j < n; j++) {
		double rp = val(s, "pred_hz", j);
		int rk = rail_int_of(val(s, "kind", j));

		if ((rk != RAIL_PRED_INTERFERENCE &&
		    rk != RAIL_PRED_PINNED_PINNED) ||
		    !rail_same_track(kind, spacing, pred_hz, rk, val(s,
		    "spacing_m", j), rp) || !(fabs(rp - pred_hz) < best))
			continue;
		best = fabs(rp - pred_hz);
		share = val(s, "n_observed", j) / val(s, "n_records", j);
	}
	return share;
}

int
rail_wavelength_first(const rail_block *s, size_t k, int kind,
    double spacing, double pred_hz)
{
	return val(s, "n_observed", k) / val(s, "n_records", k) >
	    track_share(s, kind, spacing, pred_hz);
}
