/*
 * Recordings: every format libsndfile opens (WAV, RF64, W64, FLAC, ...)
 * and text tables as loggers export them (lib/signal/textread.h), from a file or
 * from stdin ("-"), told apart by their content.  A reader handle yields blocks of frames in constant
 * memory; it selects and calibrates channels, gates to a span of frames,
 * refuses NaN/Inf samples with their position and keeps the statistics
 * (mean, spread, clipped runs) that callers turn into warnings.
 *
 * stdin is copied to an unlinked temporary file in $TMPDIR while it is
 * hashed, so that a pipe can be rewound (format detection, --passage),
 * but only once its first bytes show a text table or a sound format with
 * a signature, only as far as a WAV header announces, and only up to a
 * bound (see spool.h).
 */
#ifndef RAIL_RECORDING_H
#define RAIL_RECORDING_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A sample rate (given, in a header or from a time column) above this is
 * refused. */
#define RAIL_RATE_MAX 1e9

/* A text line longer than this is refused. */
#define RAIL_TEXT_MAX_LINE (1u << 20)

typedef struct rail_recording rail_recording;

typedef struct {
	double rate;		/* Hz; 0: from the file or its time column */
	long time_column;	/* text: 1-based time column; 0: detected;
				 * -1: none */
	const char *time_name;	/* text: the time column by its header name */
	long skip;		/* text: lines before the header, if skip_set */
	int skip_set;
	char delimiter;		/* text: 0 detected; ' ' any blanks */
	char decimal;		/* text: 0 detected; '.' or ',' */
	int64_t stdin_max;	/* bytes of stdin copied at most; 0: 32 GiB */
} rail_recording_opts;

/* The rate and the time column from the file. */
void rail_recording_opts_init(rail_recording_opts *o);

/*
 * Open path ("-" is stdin); NULL with a message (without the path).
 * libsndfile reads sound files through sndio.h, which hides the malformed
 * LIST chunks its header parser would loop on; lossy encodings (MPEG,
 * Vorbis, Opus, GSM, ADPCM, u-law, A-law) are refused.
 * o->rate replaces the rate of a sound file's header or of a text time
 * column (which is still checked for even spacing against its own step).
 */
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
/*
 * The physical value of digital full scale that a sound file states in
 * its comment as railsynth writes it ("full_scale=200 m s-2"): 1 with
 * *v in SI and its SI unit in si (rail_signal_unit), 0 when it states
 * none (or the statement does not parse).
 */
int rail_recording_stated_full_scale(const rail_recording *r, double *v,
    char *si, size_t size);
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
	double max, min;	/* calibrated extremes */
	int64_t n_max, n_min;	/* samples equal to them */
	int clip_max, clip_min;	/* the clipping rule holds at that extreme */
	int64_t first_clip;	/* first frame at a clipped extreme, or -1 */
	int64_t first_bad;	/* first NaN/Inf frame (when tolerated), or -1 */
	int bad_nan;		/* it is a NaN (else an infinity) */
} rail_channel_stats;

/*
 * The clipping rule, for each extreme e (largest, smallest raw value) of
 * a channel of N samples: clipped when
 *   - at least max(RAIL_CLIP_MIN_COUNT, RAIL_CLIP_MIN_FRACTION N) samples
 *     equal e exactly,
 *   - the channel is not constant and e lies more than RAIL_CLIP_MIN_STD
 *     standard deviations from the mean (silence with a few events is
 *     not clipping at its floor), and
 *   - e piles up: it occurs more than RAIL_CLIP_PILEUP times as often as
 *     the next level inside it (the next distinct value, with the values
 *     within RAIL_CLIP_LEVEL_TOL of the largest magnitude of their block
 *     counted as one level, so that rounding does not split a level): a
 *     clean signal thins out towards its extremes, a flattened one stacks
 *     there; or, for a sound file, |e| is within 1 % of full scale and
 *     occurs more than RAIL_CLIP_FS_PILEUP times as often as that level.
 * A periodic signal with few samples per period repeats its extreme, but
 * also the values next to it (at least as often), so it does not pile
 * up, even at full scale; a square wave does (it cannot be told from a
 * clipped one).  Counted in constant memory:
 * the two largest and two smallest distinct values and their counts,
 * updated for the blocks that reach them.
 */
#define RAIL_CLIP_MIN_COUNT 5
#define RAIL_CLIP_MIN_FRACTION 1e-4
#define RAIL_CLIP_MIN_STD 0.5
#define RAIL_CLIP_PILEUP 10.0
#define RAIL_CLIP_FULL_SCALE 0.99
#define RAIL_CLIP_FS_PILEUP 2.0
#define RAIL_CLIP_LEVEL_TOL 1e-9

void rail_recording_stats(const rail_recording *r, size_t j,
    rail_channel_stats *st);

/*
 * Off (the default): a NaN/Inf sample makes rail_recording_read fail,
 * "channel N: NaN at sample I (t = T s)".  On: the read goes on, the
 * channel's non-finite samples are delivered as 0 and the first is
 * reported by rail_recording_stats (first_bad), so that the other
 * channels can still be used.  Text cells are always checked as parsed.
 */
void rail_recording_tolerate_nonfinite(rail_recording *r, int on);

/* The file's own rate (header, time column or a text preamble), 0 when
 * it has none. */
double rail_recording_native_rate(const rail_recording *r);

/*
 * Text tables (lib/signal/textread.h): channel ch's (1-based) name and unit as
 * the header or units row give them, or NULL; what was detected when the
 * table is not plain, or NULL; the first ISO 8601 time stamp, or NULL.
 * All NULL for a sound file.
 */
const char *rail_recording_channel_name(const rail_recording *r, int ch);
const char *rail_recording_channel_unit(const rail_recording *r, int ch);
const char *rail_recording_note(const rail_recording *r);
const char *rail_recording_time_origin(const rail_recording *r);
/* What a text table's reader suspects (rail_text_warning), or NULL. */
const char *rail_recording_warning(const rail_recording *r);
/* The bad cell behind selected channel j's first NaN (first_bad of
 * rail_recording_stats) in a text table: "line 12, column 3: 'x' is not a
 * number"; NULL for a sound file or a channel without one. */
const char *rail_recording_bad_cell(const rail_recording *r, size_t j);

/*
 * A text time column.  Its rate is the mean step over the first
 * RAIL_TIME_SCAN_MIN rows, or over more (up to RAIL_TIME_SCAN_MAX) until
 * the uncertainty of the rate is below RAIL_TIME_RATE_UNC Hz: the span
 * of the rows is known to u, one unit of the last printed digit of each
 * end (a printed 0 is exact), so the rate to (rows - 1) u / span^2.  A
 * whole rate
 * within that uncertainty, when it is below 0.5 Hz (no other whole rate
 * is), is taken as exact.  Every step must then differ from 1 / rate by
 * at most one unit of the last printed digit of its two times (the
 * coarser) plus RAIL_TIME_STEP_TOL of the step, and by less than half a
 * step (so that a missing sample or a repeated time is refused even
 * when the times are printed to the step).  Times printed coarser than
 * half the step but finer than it may instead lie on the rate's grid
 * (on_grid in textread.c).
 */
#define RAIL_TIME_SCAN_MIN 1001
#define RAIL_TIME_SCAN_MAX 1000001
#define RAIL_TIME_RATE_UNC 0.25
#define RAIL_TIME_STEP_TOL 0.01

/* The current gate: [*first, *last) (last -1: to the end). */
void rail_recording_span(const rail_recording *r, int64_t *first,
    int64_t *last);

#ifdef __cplusplus
}
#endif

#endif
