/*
 * librail: common conventions.
 *
 * Functions return 0 (or a valid pointer) on success and -1 (or NULL) on
 * failure, leaving a message in a thread-local buffer that rail_error()
 * returns.  The library never prints and never exits; quantities are SI.
 */
#ifndef RAIL_H
#define RAIL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define RAIL_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define RAIL_PRINTF(a, b)
#endif

/* The message of the last failure in this thread ("" when none). */
const char *rail_error(void);
/* Set the message; returns -1 so that callers can `return rail_fail(...)`. */
int rail_fail(const char *fmt, ...) RAIL_PRINTF(1, 2);
/* Prefix the current message with "prefix: ". */
void rail_error_prefix(const char *prefix);
void rail_error_clear(void);

/* Allocation that fails with a message instead of returning NULL silently. */
void *rail_malloc(size_t n);
void *rail_calloc(size_t count, size_t size);
void *rail_realloc(void *p, size_t n);
char *rail_strdup(const char *s);

const char *rail_version(void);

#ifdef __cplusplus
}
#endif

#endif
