/*
 * The values a table's column may hold (rail-stream(5): a stream is
 * untrusted input), checked row by row before a program believes them:
 * rail_psd_check, rail_peaks_check, rail_matches_check and
 * rail_predictions_check list their columns' rules.  Not installed.
 */
#ifndef RAIL_COLCHECK_H
#define RAIL_COLCHECK_H

#include <stddef.h>

#include "stream.h"

/* What a rule lets through besides a finite value in its range. */
#define RAIL_COL_NAN	0x01	/* nan: not known, not paired */
#define RAIL_COL_POSINF	0x02	/* +inf */
#define RAIL_COL_NEGINF	0x04	/* -inf */
#define RAIL_COL_INT	0x08	/* a finite value must be whole */
#define RAIL_COL_GT	0x10	/* a finite value must be above lo, not at it */

typedef struct {
	const char *column;	/* a column the block lacks is not checked */
	unsigned flags;		/* RAIL_COL_* */
	double lo, hi;		/* finite values in [lo, hi] (lo excluded: GT) */
	const double *set;	/* when nset > 0, finite values one of these */
	size_t nset;
	const char *what;	/* what a value must be, for the message */
} rail_colrule;

/* The column of b named name, or NULL when b has none. */
const double *rail_block_column_or_null(const rail_block *b,
    const char *name);

/* 1 when v keeps rule r, else 0. */
int rail_colrule_keeps(const rail_colrule *r, double v);

/*
 * 0 when every row of b keeps every rule of rules[0..n); else -1 with
 * "COLUMN is V at row R: not WHAT" (the first row, the first rule).
 */
int rail_block_check(const rail_block *b, const rail_colrule *rules,
    size_t n);

#endif
