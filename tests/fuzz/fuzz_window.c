/*
 * Window specifications (lib/signal/window.c: "hann", "tukey:0.25", "kaiser:8",
 * ...) on arbitrary text.  The first byte picks the length.  A spec is
 * accepted by rail_window_canonical exactly when rail_window_fill takes
 * it; the canonical name is a fixed point and gives the same window to the
 * bit; every point is finite.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "rail.h"
#include "window.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const size_t lengths[] = { 1, 2, 3, 7, 8, 64, 255, 2048 };
	char spec[256], canon[256], canon2[256];
	double w1[2048], w2[2048];
	size_t n, i;
	int c, f;

	if (size < 1 || size > sizeof spec)
		return 0;
	n = lengths[data[0] % (sizeof lengths / sizeof lengths[0])];
	memcpy(spec, data + 1, size - 1);
	spec[size - 1] = '\0';
	c = rail_window_canonical(spec, canon, sizeof canon);
	f = rail_window_fill(spec, n, w1);
	FUZZ_ASSERT(c == f, "'%s': canonical %d but fill %d (%s)", spec, c, f,
	    rail_error());
	if (c < 0)
		return 0;
	for (i = 0; i < n; i++)
		FUZZ_ASSERT(isfinite(w1[i]), "'%s'[%zu] of %zu = %g", spec, i, n,
		    w1[i]);
	FUZZ_ASSERT(rail_window_canonical(canon, canon2, sizeof canon2) == 0 &&
	    strcmp(canon, canon2) == 0, "'%s' -> '%s' -> '%s'", spec, canon,
	    canon2);
	FUZZ_ASSERT(rail_window_fill(canon, n, w2) == 0 &&
	    memcmp(w1, w2, n * sizeof *w1) == 0, "'%s' and '%s' differ", spec,
	    canon);
	return 0;
}
