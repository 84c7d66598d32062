/*
 * A recording opened with its options: the channels chosen by number or
 * by a text header's name, calibrated (calib.h), gated to a span of
 * seconds and, on request, to its train pass-by or cut into one span per
 * pass-by (passage.h).  What railwelch(1) does to a file before its
 * analysis, in the order its man page gives; the samples are then read
 * span by span, calibrated and gated, from the recording underneath.
 */
#ifndef RAIL_SOURCE_H
#define RAIL_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#include "calib.h"
#include "recording.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rail_source rail_source;

typedef struct {
	rail_recording_opts read;	/* how the file is read */
	/* The channels, nchan of them (0: all): chan[i] by number
	 * (1-based), or chan[i] 0 and chan_name[i] a text header's name (as
	 * given, or as it appears in a record name). */
	const int *chan;
	const char *const *chan_name;
	size_t nchan;
	const rail_calibration *cal;	/* NULL: none given */
	double start_s, end_s;		/* the span kept (end_s if has_end) */
	int has_end;
	int passage;			/* only the train pass-by */
	int passages;			/* one span per pass-by */
	int tolerate_nonfinite;		/* rail_recording_tolerate_nonfinite */
	/* The warnings (what a file is read as, a rate replaced, a span
	 * beyond the end, ...), each as it arises; NULL: none. */
	void (*warn)(void *arg, const char *msg);
	void *warn_arg;
} rail_source_opts;

/* Every channel, uncalibrated, from 0 s to the end, no warnings. */
void rail_source_opts_init(rail_source_opts *o);

/*
 * Open path ("-" is stdin) with the options o (which must outlive the
 * source): selected, calibrated and gated to its first span.  NULL with
 * a message (without the path).
 */
rail_source *rail_source_open(const char *path, const rail_source_opts *o);
void rail_source_close(rail_source *s);

/* The recording underneath: its rate, statistics, names, ... */
rail_recording *rail_source_recording(const rail_source *s);
/* Selected channel j's calibration: the factor and its SI unit. */
double rail_source_scale(const rail_source *s, size_t j);
const char *rail_source_unit(const rail_source *s, size_t j);

/* The spans: one, or one per pass-by with o->passages (maybe none). */
size_t rail_source_nspans(const rail_source *s);
/*
 * Gate to span k: its frames [*first, *last) (last -1: to the end) and
 * its label ("t0012.5", the pass-by's start in seconds; NULL without
 * o->passages).  -1 with a message.
 */
int rail_source_span(rail_source *s, size_t k, int64_t *first,
    int64_t *last, const char **label);
/*
 * rail_recording_read within the span.  At the end of a text table
 * (whose length is known only then) a span with no samples is an error,
 * and an end_s beyond the end is warned about.
 */
long rail_source_read(rail_source *s, double *const *chan, size_t max);

/*
 * The record name of channel ch (1-based): "stem/NAME" after a text
 * header's name when every channel of the file has a distinct one made
 * of letters, digits and _ . - + (others become _), else "stem/chN".
 */
void rail_source_record_name(const rail_source *s, const char *stem, int ch,
    char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif
