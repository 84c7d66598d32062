/*
 * Track parameters from the measured peaks of a campaign (railfit): the
 * named parameters are moved until the predicted interference frequencies
 * of every record, at its own speed, match the peaks paired with them.
 */
#ifndef RAIL_FIT_H
#define RAIL_FIT_H

#include <stddef.h>

#include "match.h"
#include "model.h"
#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RAIL_FIT_MAX 8		/* parameters fitted at once */

/* One record: its speed, PSD bin spacing, band and peaks. */
typedef struct {
	double speed;		/* m/s */
	double df;		/* Hz; 0: unknown */
	double band_lo, band_hi;	/* Hz */
	size_t n;
	const double *freq;	/* n peak frequencies (Hz) */
	const double *sd;	/* n standard uncertainties (Hz), or NULL */
	/* How the peaks were measured, when known (rail_fit_record_welch):
	 * located by parabolic interpolation of the dB curve on the bins
	 * k df of a Welch PSD whose spectral window has this standard
	 * deviation (Hz, 0: unknown).  The fit then predicts what that
	 * estimate makes of the model's PSD, not its maximum. */
	int parabolic;
	double kernel_sd;
} rail_fit_record;

/*
 * From a peaks block's metadata (interpolation, window, nperseg, fs_hz):
 * R->parabolic when railpeaks interpolated parabolically on the dB curve,
 * R->kernel_sd the standard deviation of the spectral window |W(f)|^2 of
 * its PSD's segments (0 when the window is not named).  0, or -1 with a
 * message for a window or length that cannot be.
 */
int rail_fit_record_welch(rail_fit_record *R, const rail_block *b);

/*
 * The frequency uncertainty (Hz) of each of the n peaks of a peaks block
 * that railpeaks found in a Welch PSD (its interpolation parabolic-db,
 * its PSD's dof, its columns level_db, width_height_db and width_hz), bin
 * spacing df: the vertex's scatter under the estimate's noise, from the
 * peak's curvature (peaksd.c; railfit(1)).  1 with sd[] filled, 0 when
 * the block does not say enough (sd untouched).
 */
int rail_fit_peak_sd(const rail_block *b, double df, double *sd, size_t n);

typedef struct {
	const char *names[RAIL_FIT_MAX];	/* parameters to fit */
	size_t nnames;
	const double *spacing;	/* wheel spacings (m) */
	size_t nspacing;
	double min_eta;		/* of the predictions a peak may pair with */
	rail_tolerance tol;	/* the reach of a prediction */
} rail_fit_opts;

/* No parameter, no spacing, min_eta 0.5 and the default tolerance (those
 * of railmatch(1)). */
void rail_fit_opts_init(rail_fit_opts *o);

/*
 * Fit o->names of *p (which holds the start and every other parameter)
 * to the records: a global stage over the parameters' ranges of real
 * tracks and vehicles, then the local fit from its best starts.  Returns
 * the fit block (table fit, record campaign; see railfit(1): its verdict
 * says whether the fit is ambiguous or the model does not fit the peaks,
 * its sens_ and assumes_ lines what the fit assumes of the parameters
 * held) or NULL with a message: no parameter, an unknown or fixed name, no
 * peak paired from any start or fewer than the parameters + 1.  Only the
 * peaks within each record's band are paired, and none that a
 * pinned-pinned mode explains better; an undetermined parameter keeps its
 * start value.
 */
rail_block *rail_fit(const rail_params *p, const rail_fit_opts *o,
    const rail_fit_record *rec, size_t nrec);

#ifdef __cplusplus
}
#endif

#endif
