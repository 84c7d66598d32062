/*
 * %XX escaping: the one escaper of record names, their files on disk,
 * stream metadata values (rail-stream(5)) and the fields railstore prints.
 * Pure functions, no HDF5 (tests/store/test_recname.c).
 */
#ifndef RAIL_ESCAPE_H
#define RAIL_ESCAPE_H

#include <stddef.h>

/*
 * What is escaped besides control characters (bytes below 0x20) and DEL,
 * which always are, and, but with RAIL_ESC_DISK, every byte of a C1
 * control or a bidirectional formatting character (rail_cp_unsafe in
 * utf8.h: U+202E as %E2%80%AE), which would reorder or control what is
 * shown after it.
 */
#define RAIL_ESC_PERCENT   0x01	/* '%' itself */
#define RAIL_ESC_NOT_UTF8  0x02	/* a byte that is not part of UTF-8 */
#define RAIL_ESC_LEAD      0x04	/* a space at the start */
#define RAIL_ESC_EDGE      0x08	/* a space at the start or the end */
/* Only letters, digits, '_', '+', '-', inner dots and UTF-8 characters
 * beyond ASCII stay (a record's file on disk); implies the others. */
#define RAIL_ESC_DISK      0x10

/*
 * The n bytes at s escaped into out (room for 3 * n bytes; not
 * terminated): the bytes written.  With out NULL, only their count: the
 * length the escaped text will have.
 */
size_t rail_escape_n(const char *s, size_t n, unsigned how, char *out);

/* s escaped, allocated; NULL with a message. */
char *rail_escape(const char *s, unsigned how);

/*
 * s with every %XX (two hexadecimal digits) made its byte again, in place;
 * a '%' not followed by two hexadecimal digits stays as it is.  A %00 stays
 * too (a C string cannot hold the byte).
 */
void rail_unescape(char *s);

#endif
