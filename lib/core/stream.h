/*
 * The rail stream (rail-stream(5)): text blocks of "# key: value" metadata,
 * a "# columns:" line, an optional "# units:" line and tab-separated rows of
 * numbers, every number (rows and metadata) written in the shortest form
 * that reads back to the same double (rail_dtoa, lib/core/dtoa.c).
 */
#ifndef RAIL_STREAM_H
#define RAIL_STREAM_H

#include <stdio.h>

#include "rail.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RAIL_STREAM_MAGIC "# rail-stream 1"
/* A line longer than this is refused, so that garbage cannot exhaust memory. */
#define RAIL_STREAM_MAX_LINE (16u << 20)
/* At most this many metadata keys and columns in a block, for writers
 * and readers alike, so that garbage cannot make the reader crawl (column
 * lookups are linear; keys are indexed).  A railmatch block carries a key
 * per prediction: some thousands over a wide band with every spacing. */
#define RAIL_STREAM_MAX_KEYS 65536
#define RAIL_STREAM_MAX_COLUMNS 4096

typedef struct rail_block rail_block;

rail_block *rail_block_new(const char *table, const char *record);
void rail_block_free(rail_block *b);

const char *rail_block_table(const rail_block *b);
const char *rail_block_record(const rail_block *b);
int rail_block_set_table(rail_block *b, const char *table);
int rail_block_set_record(rail_block *b, const char *record);

/*
 * Metadata, kept in insertion order.  Setting a key that exists replaces its
 * value in place.  Keys are [A-Za-z0-9_.-]+; values are one line of UTF-8.
 * "table", "record", "columns" and "units" are not metadata: they have their
 * own accessors.
 */
int rail_block_set(rail_block *b, const char *key, const char *value);
int rail_block_setf(rail_block *b, const char *key, const char *fmt, ...)
    RAIL_PRINTF(3, 4);
/* The value in its shortest exact form; non-finite as nan/inf/-inf. */
int rail_block_set_double(rail_block *b, const char *key, double v);
const char *rail_block_get(const rail_block *b, const char *key);
/* 0 and *v set, or -1 with a message when missing or not a number. */
int rail_block_get_double(const rail_block *b, const char *key, double *v);
void rail_block_unset(rail_block *b, const char *key);
size_t rail_block_nmeta(const rail_block *b);
const char *rail_block_meta_key(const rail_block *b, size_t i);
const char *rail_block_meta_value(const rail_block *b, size_t i);
/* Copy every metadata entry of src into dst (replacing equal keys). */
int rail_block_inherit(rail_block *dst, const rail_block *src);
/*
 * Whether key is one the tools write themselves (lib/core/ownkeys.c): its
 * writer ("railmatch", "the store", "the tools (a digest)"), else NULL.  A user's key
 * (--meta, a meta-file's column) that is one is refused, so that no tool
 * replaces it downstream (SPEC §6).
 */
const char *rail_stream_own_key(const char *key);
/* The bytes of the line "# key: value" as the writer escapes it, without
 * its newline; rail_block_set refuses one beyond RAIL_STREAM_MAX_LINE. */
size_t rail_stream_meta_line(const char *key, const char *value);

/* Columns; their data are stored column by column (contiguous). */
int rail_block_add_column(rail_block *b, const char *name, const char *unit);
size_t rail_block_ncols(const rail_block *b);
const char *rail_block_column_name(const rail_block *b, size_t j);
const char *rail_block_column_unit(const rail_block *b, size_t j);
/* Index of the named column, or -1 (no message set). */
long rail_block_find_column(const rail_block *b, const char *name);
size_t rail_block_nrows(const rail_block *b);
int rail_block_reserve(rail_block *b, size_t nrows);
/* Append one row of ncols values. */
int rail_block_append_row(rail_block *b, const double *row);
/* Set all rows of a column at once (the block must have 0 rows or n rows). */
int rail_block_set_column(rail_block *b, size_t j, const double *v, size_t n);
const double *rail_block_column(const rail_block *b, size_t j);
double rail_block_value(const rail_block *b, size_t row, size_t col);

/*
 * A block remembers the first failure of any step on it (the setters,
 * columns, rows), as ferror(3) does for a stream: 1 when one failed.
 * rail_block_write then refuses to write the block ("... not written: an
 * earlier step failed: <its message>"), so that a block that misses a
 * key, a column or rows is never taken for a whole one.
 */
int rail_block_failed(const rail_block *b);
/* Write one block; -1 with a message (e.g. broken pipe) on I/O failure,
 * or when a step on the block failed before. */
int rail_block_write(FILE *f, const rail_block *b);
/*
 * A double as the stream writes it (rows and metadata alike): the
 * shortest decimal that reads back to the same double (lib/core/dtoa.c), fixed
 * notation for decimal exponents -4..15 and d.ddde+XX beyond, "nan",
 * "inf", "-inf", "-0" (rail-stream(5)).  rail_dtoa needs RAIL_DTOA_SIZE
 * bytes at buf (the text is at most 25 with the '\0'; the rest is
 * scratch) and returns the length; rail_format_double fits the text in
 * size bytes and returns buf.
 */
#define RAIL_DTOA_SIZE 40
size_t rail_dtoa(char *buf, double v);
char *rail_format_double(char *buf, size_t size, double v);
/* Parse a whole field as a double (nan/inf accepted); 0 or -1, no message. */
int rail_parse_double(const char *s, double *v);

typedef struct rail_reader rail_reader;

/* name is used in messages ("-" or a path); f is not closed by the reader. */
rail_reader *rail_reader_new(FILE *f, const char *name);
void rail_reader_free(rail_reader *r);
/*
 * Read the next block: 1 and *out (caller frees), 0 at the end of the
 * stream, -1 with a message "NAME: line N: what" on malformed input.
 */
int rail_reader_next(rail_reader *r, rail_block **out);

#ifdef __cplusplus
}
#endif

#endif
