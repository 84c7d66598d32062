/*
 * The digest of a table's content, by which a derived table names the
 * table it was made from (rail-store(5), "Tables made from one another").
 */
#ifndef RAIL_DIGEST_H
#define RAIL_DIGEST_H

#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * SHA-256 of a table's columns: their number, the number of rows, each
 * column's name and its values as IEEE 754 binary64 little-endian bytes
 * (every NaN as the one quiet NaN, as a stream writes "nan" for all of
 * them).  Not its metadata or units: the same numbers read from a stream
 * or from a store give the same digest.  64 hex digits and a NUL.
 */
void rail_table_digest(const rail_block *b, char hex[65]);

#ifdef __cplusplus
}
#endif

#endif
