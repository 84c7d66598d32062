/*
 * The psd block of one channel (rail-stream(5), the psd table): its
 * metadata (the recording, the calibration, the Welch parameters and the
 * estimate's statistics) and its columns freq_hz, psd, psd_lo, psd_hi with
 * their units, built here as peaks and matches blocks are (rail_peaks_block,
 * rail_match_block), so that every program makes the same block.
 */
#ifndef RAIL_PSDBLOCK_H
#define RAIL_PSDBLOCK_H

#include <stddef.h>

#include "stream.h"
#include "welch.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
	const char *source;	/* the recording as named; "-" for stdin */
	int channel;		/* 1-based */
	double fs_hz;
	long long n_samples;	/* analysed */
	double start_s, end_s;	/* the analysed span */
	const char *unit;	/* of the calibrated samples; "1": none */
	double scale;		/* the calibration applied to the samples */
	double confidence;	/* of psd_lo, psd_hi (rail_welch_interval) */
	/* Each NULL (the default) when not known. */
	const char *source_sha256;
	const char *passage;
	const char *channel_name, *channel_unit;	/* a text header's */
	const char *time_origin;
	const char *store;	/* the absolute store path */
} rail_psd_opts;

/* Channel 1, unit "1", scale 1, confidence 0.95, the rest 0 or NULL. */
void rail_psd_opts_init(rail_psd_opts *o);

/*
 * The block of record name record for the estimate of w (made with the
 * options wo; wo->window_name names the window) at o->fs_hz: nb rows of
 * freq[] (Hz), psd[] and the interval lo[], hi[] in the unit of psd
 * (the square of o->unit, per Hz under density scaling).  A source other
 * than "-" carries its canonical path too (source_path).  NULL with a
 * message.
 */
rail_block *rail_psd_block(const char *record, const rail_psd_opts *o,
    const rail_welch_opts *wo, const rail_welch *w, const double *freq,
    const double *psd, const double *lo, const double *hi, size_t nb);

/*
 * 0 when the columns of the psd block b can be a PSD (rail-stream(5) is
 * untrusted input): freq_hz finite, >= 0 and increasing; psd finite and
 * >= 0; psd_lo and psd_hi, when there, finite with 0 <= psd_lo <= psd <=
 * psd_hi, or nan (no bound at that row).  Else -1 naming the column and
 * the row.
 */
int rail_psd_check(const rail_block *b);

#ifdef __cplusplus
}
#endif

#endif
