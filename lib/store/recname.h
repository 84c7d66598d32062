/*
 * Record names on disk (rail-store(5), Names): pure functions, no HDF5, so
 * that they are tested alone (tests/store/test_recname.c).
 */
#ifndef RAIL_RECNAME_H
#define RAIL_RECNAME_H

#include <stddef.h>

/* The longest file name component the store makes (bytes, ".h5" and all):
 * below NAME_MAX (255) of every common file system. */
#define RAIL_RECNAME_COMPONENT_MAX 200

/*
 * The file of record name, relative to STORE.d: one folder per leading
 * component, then the last component and ".h5".  Letters, digits, '_',
 * '+', '-', inner dots and UTF-8 characters other than ASCII stay as they
 * are; every other byte (a '%', a control character, a byte that is not
 * part of UTF-8) becomes %XX, so that distinct names give distinct paths.
 * A component longer than RAIL_RECNAME_COMPONENT_MAX is cut (at a
 * character) and ends in "~" and 16 hexadecimal digits of the SHA-256 of
 * the whole, so that any name a file system allowed for the source can be
 * stored.  Allocated; NULL with a message.
 */
char *rail_record_file(const char *name);

#endif
