/*
 * A minimal TAP producer for the C unit tests (meson parses TAP and counts
 * every check).  CHECK never stops a test; main returns the failure count.
 */
#ifndef RAIL_UNIT_H
#define RAIL_UNIT_H

#include <math.h>
#include <stdio.h>

static int unit_n, unit_failed;

#define CHECK(cond, ...) do { \
	int ok_ = (cond) ? 1 : 0; \
	unit_n++; \
	if (ok_) { printf("ok %d - ", unit_n); } \
	else { unit_failed++; printf("not ok %d - ", unit_n); } \
	printf(__VA_ARGS__); \
	printf("\n"); \
	if (!ok_) printf("# %s:%d: %s\n", __FILE__, __LINE__, #cond); \
} while (0)

/* |a - b| <= tol * max(|b|, floor): a relative check with an absolute floor. */
#define CHECK_CLOSE(a, b, tol, floor_, ...) do { \
	double ca_ = (a), cb_ = (b); \
	double sc_ = fabs(cb_) > (floor_) ? fabs(cb_) : (floor_); \
	int cok_ = fabs(ca_ - cb_) <= (tol) * sc_; \
	CHECK(cok_, __VA_ARGS__); \
	if (!cok_) \
		printf("#   got %.17g, expected %.17g\n", ca_, cb_); \
} while (0)

static inline int
unit_done(void)
{
	printf("1..%d\n", unit_n);
	return unit_failed ? 1 : 0;
}

#endif
