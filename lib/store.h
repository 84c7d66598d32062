/*
 * The HDF5 survey store (SPEC §6).  The tools call only these functions;
 * every call opens, locks, writes and releases the store, so that several
 * processes can share one store and a killed writer never damages it.
 */
#ifndef RAIL_STORE_H
#define RAIL_STORE_H

#include <stddef.h>

#include "stream.h"

/*
 * Store a psd block as a record: a new record, or the replacement of the
 * record of the same source (its derived tables go with it).  The proposed
 * name is rail_block_record(psd); a different source that already owns that
 * name makes the store choose another, deterministic one.  The final name is
 * written to name (namesz bytes).  The store is created when absent; a file
 * that is not a railtools store is refused and left untouched.
 */
int rail_store_put_record(const char *store, const rail_block *psd,
    char *name, size_t namesz);
/* Store a derived table (peaks, matches, summary) under its record,
 * replacing a table of the same name; the record is created from the
 * block's metadata when absent. */
int rail_store_put_table(const char *store, const rail_block *b);
/* Names of the records, sorted; free each and the array. */
int rail_store_records(const char *store, char ***names, size_t *n);
/* A stored table as a block (with the record's metadata), or NULL. */
rail_block *rail_store_get(const char *store, const char *record,
    const char *table);

#endif
