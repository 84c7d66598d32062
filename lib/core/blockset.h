/*
 * The blocks a campaign tool has read (railreport, railmatch --summary,
 * railfit), by record name and table, so that a block given twice counts
 * once and two different blocks of one name are refused instead of one
 * silently replacing the other (SPEC §6: a stream's record names are
 * unique per source).
 */
#ifndef RAIL_BLOCKSET_H
#define RAIL_BLOCKSET_H

#include <stddef.h>

#include "stream.h"

typedef struct rail_blockset rail_blockset;

rail_blockset *rail_blockset_new(void);
void rail_blockset_free(rail_blockset *s);

/*
 * Note block b (its record and table).  0 when it is the first block of
 * that name; 1 when one of that name came before and b is the same block
 * again: the same numbers (rail_table_digest), the same source (the first
 * of source_sha256, source_path and source that both name), and the same
 * channel, passage, start_s, end_s and speed_mps; 2 with a message naming
 * the record and both sources (rail_error) when it is another block of
 * that name; -1 with a message when out of memory.
 */
int rail_blockset_add(rail_blockset *s, const rail_block *b);

/*
 * 0 when no two rows of b have the same value in column (a peak given
 * twice within a block); -1 with a message naming both rows.  A block
 * without that column passes.
 */
int rail_block_rows_distinct(const rail_block *b, const char *column);

#endif
