/*
 * Peaks of a sampled curve with the semantics of scipy.signal.find_peaks
 * (local maxima with plateaus, distance, prominence with an optional
 * window, widths by linear interpolation), and the peaks of a psd block on
 * its dB curve (railpeaks(1)).  Indices are 0-based sample numbers.
 */
#ifndef RAIL_PEAKS_H
#define RAIL_PEAKS_H

#include <stddef.h>

#include "rail.h"
#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Local maxima, plateaus included: x[i-1] < x[i] = ... = x[j] > x[j+1].
 * mid[k] is (i + j) / 2 rounded down, left[k] = i, right[k] = j.  The first
 * and last samples are never maxima.  Any of the three arrays may be NULL;
 * the others are allocated (free them).  Comparisons involving nan fail,
 * so nan samples never take part in a maximum.
 */
int rail_local_maxima(const double *x, size_t n, size_t **mid,
    size_t **left, size_t **right, size_t *count);

/*
 * scipy's distance rule: peaks are visited from the highest priority down
 * (equal priorities: the later peak first) and every peak still kept
 * removes the kept peaks closer than ceil(distance) samples.  keep[k] is
 * set to 1 or 0.  distance below 1 keeps everything.
 */
int rail_select_by_distance(const size_t *peaks, const double *priority,
    size_t count, double distance, unsigned char *keep);

/*
 * scipy's wlen: a window of wlen samples centred on the peak, wlen rounded
 * up to an integer; the search reaches ceil(wlen) / 2 (rounded down)
 * samples either side, so an even count acts as the next odd one.  0 means
 * no window (the whole curve); otherwise wlen must exceed 1.
 */
int rail_peak_prominences(const double *x, size_t n, const size_t *peaks,
    size_t count, double wlen, double *prominence, size_t *left_base,
    size_t *right_base);

/*
 * Widths at rel_height (>= 0) of the prominence below each peak, between
 * the bases; the crossings are interpolated linearly between samples and a
 * sample exactly at the evaluation height counts as the crossing.
 */
int rail_peak_widths(const double *x, size_t n, const size_t *peaks,
    size_t count, double rel_height, const double *prominence,
    const size_t *left_base, const size_t *right_base, double *width,
    double *width_height, double *left_ip, double *right_ip);

/*
 * One of find_peaks' (min, max) conditions; a side not given is None in
 * scipy's terms: it keeps everything, nan included.  All zero: no
 * condition.
 */
typedef struct {
	double lo, hi;
	int has_lo, has_hi;
} rail_interval;

/* lo <= v (when given) and v <= hi (when given), scipy's comparisons. */
int rail_interval_holds(const rail_interval *r, double v);

typedef struct {
	double min_prominence;	/* keep prominence >= this (-inf: all) */
	double wlen;		/* samples; 0: no window */
	double distance;	/* samples; < 1: no distance rule */
	double rel_height;	/* for the widths; scipy's default is 0.5 */
	rail_interval height;	/* x[peak] */
	rail_interval threshold; /* vertical distance to both neighbours */
	rail_interval plateau;	/* plateau size, samples */
	rail_interval width;	/* width at rel_height, samples */
} rail_find_opts;

/* scipy.signal.find_peaks's defaults: every prominence, no window, no
 * distance rule, widths at half the prominence. */
void rail_find_opts_init(rail_find_opts *o);

typedef struct {
	size_t index, left_edge, right_edge;
	double prominence;
	size_t left_base, right_base;
	double width, width_height, left_ip, right_ip;
} rail_peak;

/*
 * find_peaks(x, height=, threshold=, distance=, prominence=(min, None),
 * width=, wlen=, rel_height=, plateau_size=), in scipy's order: maxima,
 * plateau size, height, threshold, distance on the heights, prominence,
 * width.  *out (ascending index) is allocated; free it.
 */
int rail_find_peaks(const double *x, size_t n, const rail_find_opts *o,
    rail_peak **out, size_t *count);

/*
 * Sub-bin position of a maximum at k: the vertex of the parabola through
 * (k-1, y[k-1]), (k, y[k]), (k+1, y[k+1]), as an offset in [-0.5, 0.5]
 * samples; 0 at the ends of the curve, on a flat top (three equal values)
 * or when the three values are not finite.
 */
double rail_peak_parabolic(const double *y, size_t n, size_t k);

typedef struct {
	double band_lo, band_hi;	/* Hz; peaks whose bin lies inside */
	double min_prominence_db;	/* default 3 */
	double wlen_hz;			/* 0: none */
	double distance_hz;		/* 0: none */
	size_t max_peaks;		/* 0: all; else the most prominent */
	double rel_height;		/* of the widths; default 0.5 */
	rail_interval height_db;	/* level of the peak */
	rail_interval threshold_db;	/* above both neighbouring bins */
	rail_interval plateau_bins;	/* bins of a flat top */
	rail_interval width_hz;		/* width at rel_height */
} rail_peaks_opts;

/* railpeaks(1)'s defaults: 400-1000 Hz, 3 dB, no window, distance or
 * limit. */
void rail_peaks_opts_init(rail_peaks_opts *o);

/*
 * The peaks block of a psd block (columns freq_hz and psd, optional psd_lo
 * and psd_hi): every metadata entry of psd, then band_lo_hz, band_hi_hz,
 * min_prominence_db, wlen_hz, distance_hz, max_peaks, rel_height, the
 * conditions given (height_db, threshold_db, plateau_size, width_hz, as
 * LO:HI with an empty side for None), df_hz, interpolation, n_peaks.  NULL with a message on bad data (a non-uniform
 * or too short frequency axis, a negative or nan psd, a window too short).
 */
rail_block *rail_peaks_block(const rail_block *psd, const rail_peaks_opts *o);

/*
 * 0 when the columns of the peaks block b that a campaign tool reads hold
 * what railpeaks(1) writes in them (a stream is untrusted): freq_hz
 * finite and positive, psd finite and >= 0, level_db finite or -inf,
 * prominence_db >= 0 or inf, significant 0, 1 or nan.  A column b lacks
 * is not checked.  Else -1 naming the column and the row.
 */
int rail_peaks_check(const rail_block *b);

#ifdef __cplusplus
}
#endif

#endif
