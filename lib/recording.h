/*
 * Recordings: every format libsndfile opens (WAV, RF64, W64, FLAC, ...)
 * and CSV/TSV/whitespace text, from a file or from stdin ("-"), told apart
 * by their content.  A reader handle yields blocks of frames in constant
 * memory; it selects and calibrates channels, gates to a span of frames,
 * refuses NaN/Inf samples with their position and keeps the statistics
 * (mean, spread, clipped runs) that callers turn into warnings.
 *
 * stdin is copied to an unlinked temporary file while it is hashed, so
 * that a pipe can be rewound (format detection, --passage).
 */
#ifndef RAIL_RECORDING_H
#define RAIL_RECORDING_H

#include <stddef.h>
#include <stdint.h>

/* A text line longer than this is refused. */
#define RAIL_TEXT_MAX_LINE (1u << 20)

typedef struct rail_recording rail_recording;

typedef struct {
	double rate;		/* Hz; 0: from the file or its time column */
	long time_column;	/* text: 1-based time column; 0: by name */
} rail_recording_opts;

/* Open path ("-" is stdin); NULL with a message (without the path). */
rail_recording *rail_recording_open(const char *path,
    const rail_recording_opts *o);
void rail_recording_close(rail_recording *r);

int rail_recording_channels(const rail_recording *r);
double rail_recording_rate(const rail_recording *r);
/* Frames in the file, or -1 when unknown before reading (text). */
int64_t rail_recording_frames(const rail_recording *r);
/* "WAV (Microsoft) float 32", "text (comma-separated)", ... */
const char *rail_recording_format(const rail_recording *r);
/* 1 when samples are relative to a digital full scale (sound files). */
int rail_recording_full_scale(const rail_recording *r);
/* SHA-256 of the bytes read from stdin, or NULL for a named file. */
const char *rail_recording_sha256(const rail_recording *r);

/*
 * Choose channels (1-based, nch of them; ch NULL: all) and the factor each
 * is multiplied by (nscale 0: 1; 1: the same for all; else one each).
 */
int rail_recording_select(rail_recording *r, const int *ch, size_t nch,
    const double *scale, size_t nscale);
size_t rail_recording_nselected(const rail_recording *r);
/* The file's channel number (1-based) of selected channel j. */
int rail_recording_selected(const rail_recording *r, size_t j);

/* Deliver frames [first, last) only (last < 0: to the end); restarts
 * reading at first and clears the statistics. */
int rail_recording_gate(rail_recording *r, int64_t first, int64_t last);
/*
 * Read up to max frames of the selected channels, calibrated, into
 * chan[j][0..]; the number of frames, 0 at the end of the gate, or -1 with
 * a message (bad cell, NaN, truncated file, I/O error).
 */
long rail_recording_read(rail_recording *r, double *const *chan, size_t max);
/* Index (from the start of the file) of the next frame to be read. */
int64_t rail_recording_position(const rail_recording *r);
/* Fraction of the input consumed, or -1 when unknown. */
double rail_recording_progress(const rail_recording *r);

typedef struct {
	int64_t n;		/* samples seen since the gate */
	double mean, std;	/* calibrated */
	size_t clipped_runs;	/* runs of >= 3 equal samples at full scale */
	int64_t first_clip;	/* frame index of the first, or -1 */
} rail_channel_stats;

void rail_recording_stats(const rail_recording *r, size_t j,
    rail_channel_stats *st);

/* The pass-by rule (see rail_recording_passage and railwelch(1)). */
#define RAIL_PASSAGE_FRAME_S 0.1
#define RAIL_PASSAGE_FLOOR_QUANTILE 0.1
#define RAIL_PASSAGE_MIN_RATIO 2.0
#define RAIL_PASSAGE_BRIDGE_S 2.0
#define RAIL_PASSAGE_MARGIN_S 0.5

/*
 * Find the pass-by inside the current gate and gate to it: the RMS
 * envelope of the selected channels in frames of 0.1 s (mean removed per
 * frame); the noise floor is its 10th percentile; frames above the
 * geometric mean of floor and maximum (half-way in dB) that connect to the
 * loudest frame, across gaps shorter than 2 s, form the pass-by, widened
 * by 0.5 s on each side.  Fails when the maximum is less than twice the
 * floor (6 dB).  Sets [*first, *last).  Reads the gated input twice.
 */
int rail_recording_passage(rail_recording *r, int64_t *first, int64_t *last);

#endif
