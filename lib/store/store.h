/*
 * The HDF5 survey store (rail-store(5)).  The tools call only these functions;
 * every call opens, locks, writes and releases the store, so that several
 * processes can share one store and a killed writer never damages it.
 */
#ifndef RAIL_STORE_H
#define RAIL_STORE_H

#include <stddef.h>

#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Store a psd block as a record: a new record, or the replacement of the
 * record of the same source (its derived tables go with it).  The name is
 * a function of the source alone, given the store's folder (rail-store(5),
 * Names); a name that another source's record holds is refused.  The final
 * name is written to name (namesz bytes).  The store is created when
 * absent; a file that is not a railtools store is refused and left
 * untouched.
 */
int rail_store_put_record(const char *store, const rail_block *psd,
    char *name, size_t namesz);
/* Store a derived table (peaks, matches, summary) under its record (named
 * as above; a block without a source keeps its name), replacing a table of
 * the same name; the record is created from the block's metadata when
 * absent. */
int rail_store_put_table(const char *store, const rail_block *b);
/*
 * Every record in name order, from one open index, with its attributes
 * and the names of its tables only (no column is read): fn(arg, record,
 * meta, tables, ntables), or fn(arg, record, NULL, NULL, 0) for a record
 * that cannot be read (the message in rail_error()).  fn returns 0, or -1
 * to stop.  0, or -1 with a message.
 */
int rail_store_list(const char *store, int (*fn)(void *arg,
    const char *record, const rail_block *meta, const char *const *tables,
    size_t ntables), void *arg);
/* Names of the records, sorted; free each and the array. */
int rail_store_records(const char *store, char ***names, size_t *n);
/* A stored table as a block (with the record's metadata), or NULL. */
rail_block *rail_store_get(const char *store, const char *record,
    const char *table);

/*
 * Additions (railstore and tests).  The names of a record's tables, in the
 * order they were stored; free each and the array.  rail_store_get with a
 * NULL table gives the record's own metadata in a block of table "record".
 */
int rail_store_tables(const char *store, const char *record, char ***names,
    size_t *n);
/*
 * Every table of a record, as rail_store_get gives each, read from one
 * open file, so that a writer replacing the record meanwhile cannot mix
 * two versions or hide a table; free each and the array.
 */
int rail_store_get_record(const char *store, const char *record,
    rail_block ***tables, size_t *n);
/*
 * What the tools call: a psd block as a record (rail_store_put_record),
 * any other as a table (rail_store_put_table), and b then takes the name of
 * its record in the store, so that the stream and the store agree.
 */
int rail_store_put(const char *store, rail_block *b);
/*
 * The same for a store that the stream names (its "store" metadata) rather
 * than the user: never a psd, only into a store that exists, only to a
 * record that exists, and a derived table (peaks, matches) only when the
 * record's stored parent table is the one b was made from (b carries its
 * digest, psd_sha256 or peaks_sha256: rail_table_digest).  A block without
 * a source (the campaign summary) may make its own record.  A stream can
 * thus never create a store or change a record it did not come from.
 */
int rail_store_add(const char *store, rail_block *b);
/*
 * rail_store_put and rail_store_add for b and a table made from it, as the
 * next table of the derivation (railmatch's predictions from its matches),
 * in one step, so that both are stored or neither: also must carry b's
 * digest (rail_table_digest) under the key TABLE_sha256 of b's table
 * (matches_sha256), and takes b's record name in the store.
 */
int rail_store_put_pair(const char *store, rail_block *b, rail_block *also);
int rail_store_add_pair(const char *store, rail_block *b, rail_block *also);
/*
 * A psd block stored as one of a group (a writer of many records: railwelch
 * -o, railstore put): its record file is written now, and the group is
 * stored together, with one update of the index, when it has 64 records,
 * when its first is a quarter of a second old (rail_store_flush_due, also
 * called here), at rail_store_flush, or before anything else is stored
 * through this function.  Until then the record is not in the store.
 * done(arg, b, rc) is then called, in the order of the calls, with rc 0
 * and b named as in the store (rail_store_put), or with rc -1 and the
 * reason in rail_error(); it takes b.  Any other block is stored at once
 * (after the group), and done called as well.  0, or -1 when a block
 * stored by this call failed (as told to done).
 */
int rail_store_put_queued(const char *store, rail_block *b,
    void (*done)(void *arg, rail_block *b, int rc), void *arg);
/* Store the queued group now; 0, or -1 when a record failed. */
int rail_store_flush(void);
/* The same when the group is due; 0 when nothing is. */
int rail_store_flush_due(void);
/*
 * The same for a writer whose reader has nothing left to read (railwelch
 * -o into a pipe that is empty): the group is due sooner, once it has
 * waited 16 times what storing the last group took (the first group at
 * once), so that the next tool starts at once and gets records steadily,
 * while the index update (longer in a larger store) stays a small part of
 * the time.
 */
int rail_store_flush_idle(void);
/*
 * The group commit: every store call makes its records visible at once and
 * safe from a kill of the writer (rename(2)); this flushes to disk what the
 * process has stored since the last call, so that it also survives a power
 * cut.  The store functions call it by themselves when the oldest unflushed
 * write is a second old; a writer calls it before it exits.  0, or -1 with
 * a message.  A queued group is stored first.
 */
int rail_store_sync(void);
/*
 * Merge every record of the store shard into the store out (created when
 * absent).  A record is its name: one that out has with the same content
 * (and source_sha256) is skipped, so a merge can be repeated.  A record
 * whose tables in out are equal to some of its own and that has more
 * (its pipeline went on after a merge) replaces out's and counts as added;
 * one that has fewer (a shard rerun and not yet finished) is skipped.  The
 * same name with another source_sha256 or other content, or a name inside
 * another record, is a conflict, refused with nothing merged.  A record added
 * with the source_sha256 of another record under another name is merged,
 * and warn(arg, record, message) says so (warn may be NULL).
 */
int rail_store_merge(const char *out, const char *shard, size_t *added,
    size_t *skipped, void (*warn)(void *arg, const char *record,
    const char *msg), void *arg);
/* Copy a store into one new self-contained file out (read-only store). */
int rail_store_pack(const char *store, const char *out);
/*
 * Open every record; report(arg, record, message, bad) for each damaged
 * record (bad 1) and each stray file (bad 0).  The number of damaged
 * records, or -1.
 */
int rail_store_check(const char *store,
    void (*report)(void *arg, const char *record, const char *msg, int bad),
    void *arg);
/* What rail_store_check_complete reports: the kind, then what (a record
 * name, a file relative to STORE.d, or an input as given). */
enum {
	RAIL_CHECK_STRAY,	/* a file no record names, its writer dead */
	RAIL_CHECK_DAMAGED,	/* a record that cannot be read whole */
	RAIL_CHECK_INCOMPLETE,	/* a psd without peaks or matches, or a
				 * record a dead writer left in .tmp */
	RAIL_CHECK_INPUT,	/* an input without a complete record */
	RAIL_CHECK_BUSY		/* a writer at work (what it left uncounted) */
};
struct rail_check_counts {
	size_t records, damaged, incomplete, inputs_incomplete;
	int busy;
};
/*
 * rail_store_check, and also: records that have a psd but not its peaks
 * and matches, and records in .tmp of a writer that died (incomplete);
 * and each of the n inputs (recordings as given to railwelch -o, relative
 * to the current folder) that has no record of its source, or a record
 * without psd, peaks or matches.  A file is judged left by a dead writer
 * only under the writers' locks (store_check.c).  0, or -1 with a message.
 */
int rail_store_check_complete(const char *store, const char *const *inputs,
    size_t ninputs, void (*report)(void *arg, int kind, const char *what,
    const char *msg), void *arg, struct rail_check_counts *counts);
/*
 * s as one tab-separated field of a listing (railstore ls): control bytes
 * as %XX, so that no field holds a tab or a line break; unless s is a
 * record name (escaped already), '%' and bytes that are not UTF-8 as %XX
 * too, as in names (rail-store(5), Names).  Allocated; NULL with a message.
 */
char *rail_store_field(const char *s, int isname);
/*
 * The part of a record name before the channel that the store gives the
 * source at rel, a path relative to the store's folder (rail-store(5),
 * Names): its extension dropped, escaped, a component shaped like a
 * channel group escaped.  railwelch names a stream's records by it, from
 * the current directory, when two sources have one stem.  Allocated;
 * NULL with a message.
 */
char *rail_store_path_name(const char *rel);
/* The absolute path the store is known by (the "store" metadata value). */
int rail_store_abspath(const char *store, char *buf, size_t size);
/* The same, allocated (free it); NULL with a message. */
char *rail_store_abspath_dup(const char *store);

#ifdef __cplusplus
}
#endif

#endif
