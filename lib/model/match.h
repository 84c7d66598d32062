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

#ifdef __cplusplus
extern "C" {
#endif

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

/* The bin spacing (Hz) of the PSD a block's peaks came from: its df_hz,
 * else fs_hz / nfft; 0 when unknown (the default tolerance is then 3 %
 * alone). */
double rail_block_df(const rail_block *b);

/* A peaks block's train speed (m/s): given when > 0 (--speed), else its
 * speed_mps, else its speed with a unit; 0, or -1 with a message. */
int rail_block_speed(const rail_block *b, double given, double *v);

/* The band of the predictions: [lo_given, hi_given] when hi_given > 0
 * (--band), else the block's band_lo_hz/band_hi_hz; either ends at the
 * Nyquist frequency when the block gives the rate, since no peak lies
 * above it.  0, or -1 with a message. */
int rail_block_band(const rail_block *b, double lo_given, double hi_given,
    double *lo, double *hi);

/* qsort order of predictions: by frequency, then spacing, then order. */
int rail_prediction_cmp(const void *a, const void *b);

/*
 * The matches block of a peaks block (column freq_hz required;
 * prominence_db, level_db, significant carried when present): every
 * metadata entry of peaks, then speed_mps, tolerance, n_predictions,
 * prediction_1 ... ("freq_hz=F order=N spacing_m=L eta_r_mag=E
 * amplification=A observed=0|1 kind=K", K a RAIL_PRED_*), n_matched;
 * columns as railmatch(1), the last pred_kind.  match[] (npeaks entries,
 * may be NULL) receives the pairing.
 */
rail_block *rail_match_block(const rail_block *peaks, double speed,
    const rail_prediction *pred, size_t npred, const rail_tolerance *t,
    double df, long *match);

/*
 * 0 when the columns of the matches block b hold what railmatch(1) writes
 * in them (a stream is untrusted): freq_hz finite and positive; pred_hz,
 * spacing_m positive, delta_hz, eta_r_mag (>= 0) finite, order a whole
 * number below 1e6 in size, amplification >= 1 or inf, pred_kind a
 * RAIL_PRED_*, each or nan (no prediction paired); prominence_db >= 0 or
 * inf, level_db finite or -inf, significant 0 or 1, each or nan (the peaks
 * lacked it); wavelength_m finite and positive.  A column b lacks is not
 * checked.  Else -1 naming the column and the row.
 */
int rail_matches_check(const rail_block *b);

/*
 * The same for a predictions block: kind a RAIL_PRED_*, freq_hz and
 * spacing_m finite and positive, order whole, eta_r_mag and amplification
 * as in the matches, observed 0 or 1.  In both, a row with a prediction
 * has its order, spacing, kind and, for an interference, |eta_r| and the
 * amplification: none of them nan.
 */
int rail_predictions_check(const rail_block *b);

/*
 * The kind codes, one numbering wherever a table has a kind column (the
 * predictions table, the matches' pred_kind, the summary): 0 interference,
 * 1 fixed frequency, unexplained (summary only), 2 fixed wavelength
 * (summary only), 3 pinned-pinned.  The name of a code, as the kind_N
 * metadata write it ("unknown" for another).
 */
const char *rail_kind_name(int kind);

/*
 * The predictions table of a matches block (SPEC §6): one row per
 * prediction (a prediction repeated, as from a spacing given twice, once),
 * with columns kind (its RAIL_PRED_*; the metadata kind_0 and kind_3 name
 * the codes), freq_hz, order, spacing_m, eta_r_mag, amplification and
 * observed (1 when a peak of matches was paired with it: same pred_hz,
 * spacing_m, order and pred_kind), and every metadata entry of matches but
 * the prediction_N strings.
 */
rail_block *rail_predictions_block(const rail_block *matches,
    const rail_prediction *pred, size_t npred);

/*
 * The campaign summary.  Add the matches blocks one by one (with the
 * predictions they were paired with; each block's speed_mps is its
 * speed); the summary has one row per prediction (kind 0, or 3 for a
 * pinned-pinned mode; identified by kind, spacing within 1 mm and
 * frequency) with the number of records where it was predicted and where
 * a peak matched it, and the mean and sample standard deviation over those
 * records of the measured frequency and prominence (the most prominent
 * matching peak of each record).  Then the unmatched peaks: clusters by
 * wavelength V/f that rail_speed_verdict calls a fixed wavelength are
 * rows of kind 2 and take their peaks; the peaks left, sorted by
 * frequency, join a cluster while within the tolerance of its first
 * (lowest) peak, and the clusters seen in at least two records are rows
 * of kind 1, with the verdict of their speeds.  See railmatch(1).
 */
typedef struct rail_campaign rail_campaign;

rail_campaign *rail_campaign_new(const rail_tolerance *t);
/* The wheel diameter (m) for the polygon order pi D / lambda of kind 2
 * rows; 0 (the default): none. */
void rail_campaign_set_wheel_diameter(rail_campaign *c, double d);
void rail_campaign_free(rail_campaign *c);
int rail_campaign_add(rail_campaign *c, const rail_block *matches,
    const rail_prediction *pred, size_t npred, double df);
rail_block *rail_campaign_summary(const rail_campaign *c);

/*
 * Speed dependence (speedfit.c): the exponent p of f ~ V^p over n peaks
 * (speeds V, frequencies f, bin spacings df or NULL), by least squares on
 * the logarithms, with its 95 % half-width.  slope and halfwidth are nan
 * unless n >= RAIL_SPEED_MIN_RECORDS and max V >= RAIL_SPEED_MIN_RATIO
 * min V: the speeds must span a real range.
 */
#define RAIL_SPEED_MIN_RECORDS 3
#define RAIL_SPEED_MIN_RATIO 1.2

typedef struct {
	size_t n;
	double slope, halfwidth;
	double vmin, vmax;
} rail_speed_fit;

void rail_speed_slope(const double *V, const double *f, const double *df,
    size_t n, rail_speed_fit *fit);

/* The verdict of a fit: fixed frequency when the interval meets [plo, phi]
 * (the drift of the model's own predictions, which holds 0), fixed
 * wavelength when it holds 1; when it does both, or the fit is nan, it
 * cannot tell. */
typedef enum {
	RAIL_SPEED_CANNOT_TELL = -1, RAIL_SPEED_NEITHER = 0,
	RAIL_SPEED_FIXED_FREQUENCY = 1, RAIL_SPEED_FIXED_WAVELENGTH = 2
} rail_speed_kind;
int rail_speed_verdict(const rail_speed_fit *fit, double plo, double phi);
/* Student's t 97.5 % quantile for dof degrees of freedom (inf at 0). */
double rail_t975(size_t dof);

#ifdef __cplusplus
}
#endif

#endif
