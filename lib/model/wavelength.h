/*
 * A peak on one of a campaign's fixed wavelengths: the rows of kind 2 of
 * railmatch's summary (SPEC: wavelength_mean_m; a corrugation or a wheel
 * polygon makes f = V / lambda at every speed).  The text report and the
 * pictures ask the same questions of the same tables here, so that a
 * peak is called the same everywhere.  Not installed.
 */
#ifndef RAIL_WAVELENGTH_H
#define RAIL_WAVELENGTH_H

#include <stddef.h>

#include "match.h"
#include "stream.h"

/* The summary's kind of a fixed-wavelength row. */
#define RAIL_SUMMARY_WAVELENGTH 2

/* The tolerance railmatch wrote into b's "tolerance" ("max(2 bins, 3%)",
 * "5 Hz", "2%"); the default when there is none or it is unreadable. */
void rail_block_tolerance(const rail_block *b, rail_tolerance *t);

/*
 * The row of summary s whose fixed wavelength a peak at f Hz, of a record
 * at V m/s with bins df Hz apart, lies on: |V/f - lambda| / lambda within
 * rail_tolerance_hz(t, df, f) / f, the nearest; -1 when none (or s is
 * NULL, or V or f is not a positive number).
 */
long rail_wavelength_row(const rail_block *s, const rail_tolerance *t,
    double V, double f, double df);

/*
 * 1 when the campaign's evidence puts wavelength row k of s before the
 * interference (or pinned-pinned) track of a peak matched to pred_hz
 * (kind, spacing): the wavelength was seen in a larger share of the
 * records than the track (rail_same_track) was; else 0.
 */
int rail_wavelength_first(const rail_block *s, size_t k, int kind,
    double spacing, double pred_hz);

#endif
