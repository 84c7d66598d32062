/*
 * Pairing measured peaks with the interference frequencies the model
 * predicts (railmatch(1)), and the campaign summary of railmatch --summary.
 * The pairing functions are pure: peaks and predictions in, pairs out.
 */
#ifndef RAIL_MATCH_H
#define RAIL_MATCH_H

#include <stddef.h>

#include "model.h"
#include "stream.h"

/*
 * The reach of a prediction around a measured peak at f.  abs_hz > 0: that
 * many Hz; else rel > 0: rel * f; else the default, the larger of 2 bins
 * (2 df, when df > 0) and 3 % of f.
 */
typedef struct {
	double abs_hz;
	double rel;
} rail_tolerance;

#define RAIL_TOL_BINS 2.0
#define RAIL_TOL_REL 0.03

double rail_tolerance_hz(const rail_tolerance *t, double df, double f);
/* "5Hz", "5" (Hz), "2.5%"; 0 or -1 with a message. */
int rail_tolerance_parse(const char *s, rail_tolerance *t);
/* The rule as text for the metadata: "max(2 bins, 3%)", "5 Hz", "2.5%". */
void rail_tolerance_format(const rail_tolerance *t, char *buf, size_t size);

/*
 * For each peak frequency freq[i], the prediction it is paired with, or -1:
 * among the predictions within rail_tolerance_hz(t, df, freq[i]) of it,
 * the nearest; at equal distance the one of the larger amplification, then
 * the lower frequency (railmatch(1)).  A prediction may take several peaks.
 */
int rail_match_pair(const double *freq, size_t n, const rail_prediction *pred,
    size_t npred, const rail_tolerance *t, double df, long *match);

/*
 * The wheel spacings of the axle layout of train (a train or vehicle file,
 * or a preset, as rail_layout_load): between neighbouring wheels only, or,
 * with all, between any two wheels; up to max_m, ascending, merged within
 * 1 mm.  railmatch and railmodel predict share it.  None is an error; the
 * messages name the file.  *sp is allocated (free it).
 */
int rail_match_spacings(const char *train, int all, double max_m, double **sp,
    size_t *n);

/*
 * The predictions of all spacings in [flo, fhi] with |eta_r| >= min_eta,
 * ascending in frequency; equal frequencies by spacing, then order.  *out
 * is allocated (free it).
 */
int rail_predictions(const rail_params *p, double speed, const double *spacing,
    size_t nspacing, double flo, double fhi, double min_eta,
    rail_prediction **out, size_t *n);

/*
 * The predictions of all spacings in [lo - tol(lo), hi + tol(hi)] (lo
 * clamped at 0) with |eta_r| >= min_eta, ascending in frequency; equal
 * frequencies by spacing.  *out is allocated (free it).
 */
int rail_match_predictions(const rail_params *p, double speed,
    const double *spacing, size_t nspacing, double lo, double hi,
    const rail_tolerance *t, double df, double min_eta,
    rail_prediction **out, size_t *n);

/*
 * The matches block of a peaks block (column freq_hz required;
 * prominence_db, level_db, significant carried when present): every
 * metadata entry of peaks, then speed_mps, tolerance, n_predictions,
 * prediction_1 ... ("freq_hz=F order=N spacing_m=L eta_r_mag=E
 * amplification=A observed=0|1"), n_matched.  match[] (npeaks entries,
 * may be NULL) receives the pairing.
 */
rail_block *rail_match_block(const rail_block *peaks, double speed,
    const rail_prediction *pred, size_t npred, const rail_tolerance *t,
    double df, long *match);

/*
 * The campaign summary.  Add the matches blocks one by one (with the
 * predictions they were paired with); the summary has one row per
 * prediction (kind 0; identified by spacing within 1 mm and order) with the
 * number of records where it was predicted and where a peak matched it, and
 * the mean and sample standard deviation over those records of the
 * measured frequency and prominence (the most prominent matching peak of
 * each record); then one row per cluster of unmatched peaks seen in at
 * least two records (kind 1): peaks sorted by frequency join a cluster
 * while within the tolerance of its first (lowest) peak.
 */
typedef struct rail_campaign rail_campaign;

rail_campaign *rail_campaign_new(const rail_tolerance *t);
void rail_campaign_free(rail_campaign *c);
int rail_campaign_add(rail_campaign *c, const rail_block *matches,
    const rail_prediction *pred, size_t npred, double df);
rail_block *rail_campaign_summary(const rail_campaign *c);

#endif
