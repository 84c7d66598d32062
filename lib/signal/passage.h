/*
 * Pass-bys in a recording, from the RMS envelope of its selected
 * channels: the loudest one (--passage) or every one (--passages) of a
 * continuous wayside recording.
 */
#ifndef RAIL_PASSAGE_H
#define RAIL_PASSAGE_H

#include <stddef.h>
#include <stdint.h>

#include "recording.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The pass-by rule (see rail_recording_passage and railwelch(1)). */
#define RAIL_PASSAGE_FRAME_S 0.1
#define RAIL_PASSAGE_FLOOR_QUANTILE 0.1
#define RAIL_PASSAGE_MIN_RATIO 2.0
#define RAIL_PASSAGE_BRIDGE_S 2.0
#define RAIL_PASSAGE_MARGIN_S 0.5
/* The shortest pass-by of rail_recording_passages, before the margins. */
#define RAIL_PASSAGES_MIN_S 1.0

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

/*
 * Every pass-by inside the current gate, in time order: the frames more
 * than twice the floor (6 dB) that lie closer than 2 s to each other form
 * one event; in each, the pass-by is found as rail_recording_passage
 * finds it with the event's loudest frame; pass-bys shorter than
 * RAIL_PASSAGES_MIN_S (a knock) are dropped.  Events are at least 2 s
 * apart, so the widened pass-bys do not overlap.  *first and *last
 * (malloc'd, *n of them) are frames; the gate is left at its end.  Fails
 * when there is none.
 */
int rail_recording_passages(rail_recording *r, int64_t **first,
    int64_t **last, size_t *n);

#ifdef __cplusplus
}
#endif

#endif
