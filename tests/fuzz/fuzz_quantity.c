/*
 * Quantities, lists, grids and bands (lib/core/quantity.c) on arbitrary text.
 * The first byte picks the expected unit among those the tools use; the
 * rest is the argument.  Accepted values must be finite, lists must have
 * one value per comma-separated item, grids must be increasing inside
 * [LO, HI] and bands must have LO < HI.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "quantity.h"
#include "rail.h"

static const char *const units[] = {
	"1", "", "m/s", "Hz", "N/m", "m", "s", "kg", "kg m2", "N s/m",
	"N/m2", "m s-2", "Pa", "rad", "N m2", "kg/m", "m2 s-4 Hz-1", "dB",
};

static void
check_list(const char *s, const char *unit)
{
	double *v, w;
	size_t n, i, commas = 0;
	const char *p;
	char *copy, *item, *next;

	if (rail_list_parse(s, unit, &v, &n) < 0) {
		FUZZ_ASSERT(v == NULL && n == 0, "failed list left values");
		FUZZ_ASSERT(rail_error()[0] != '\0', "list failed silently");
		return;
	}
	for (p = s; *p; p++)
		commas += *p == ',';
	FUZZ_ASSERT(n == commas + 1 && n <= RAIL_LIST_MAX, "%zu items for %zu "
	    "commas", n, commas);
	copy = strdup(s);
	item = copy;
	for (i = 0; i < n; i++) {
		next = strchr(item, ',');
		if (next)
			*next++ = '\0';
		FUZZ_ASSERT(isfinite(v[i]), "item %zu not finite", i);
		FUZZ_ASSERT(rail_quantity_parse(item, unit, &w) == 0 &&
		    w == v[i], "item %zu '%s' differs alone", i, item);
		item = next;
	}
	free(copy);
	free(v);
}

static void
check_grid(const char *s, const char *unit)
{
	double *v, lo, hi;
	size_t n, i;

	if (rail_grid_parse(s, unit, &v, &n) < 0) {
		FUZZ_ASSERT(v == NULL && n == 0, "failed grid left values");
		FUZZ_ASSERT(rail_error()[0] != '\0', "grid failed silently");
		return;
	}
	FUZZ_ASSERT(n >= 1 && n <= RAIL_LIST_MAX, "grid of %zu", n);
	for (i = 0; i < n; i++)
		FUZZ_ASSERT(isfinite(v[i]), "grid point %zu not finite", i);
	if (strchr(s, ':') != NULL) {
		char *copy = strdup(s), *c1 = strchr(copy, ':'), *c2;

		*c1 = '\0';
		c2 = strchr(c1 + 1, ':');
		*c2 = '\0';
		FUZZ_ASSERT(rail_quantity_parse(copy, unit, &lo) == 0 &&
		    rail_quantity_parse(c1 + 1, unit, &hi) == 0, "LO or HI");
		FUZZ_ASSERT(v[0] == lo, "grid starts at %.17g, not LO %.17g",
		    v[0], lo);
		FUZZ_ASSERT(v[n - 1] <= hi, "grid ends above HI");
		for (i = 1; i < n; i++)
			FUZZ_ASSERT(v[i] > v[i - 1], "grid not increasing at "
			    "%zu: %.17g %.17g", i, v[i - 1], v[i]);
		free(copy);
	}
	free(v);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *unit;
	char *s;
	double v, lo, hi;

	if (size < 1 || size > 4096)
		return 0;
	unit = units[data[0] % (sizeof units / sizeof units[0])];
	if ((s = malloc(size)) == NULL)
		abort();
	memcpy(s, data + 1, size - 1);
	s[size - 1] = '\0';
	if (strcmp(unit, "dB") == 0) {
		/* Not a unit of the table: the parser must refuse it cleanly. */
		FUZZ_ASSERT(rail_quantity_parse(s, unit, &v) == -1, "bad unit");
		free(s);
		return 0;
	}
	if (rail_quantity_parse(s, unit, &v) == 0) {
		double x = strtod(s, NULL);

		FUZZ_ASSERT(isfinite(v), "'%s' as %s: %g", s, unit, v);
		FUZZ_ASSERT(x == 0 || v != 0, "'%s' as %s became 0", s, unit);
	} else
		FUZZ_ASSERT(rail_error()[0] != '\0', "failed silently");
	check_list(s, unit);
	check_grid(s, unit);
	if (rail_band_parse(s, unit, &lo, &hi) == 0)
		FUZZ_ASSERT(isfinite(lo) && isfinite(hi) && lo < hi,
		    "band %.17g:%.17g", lo, hi);
	free(s);
	return 0;
}
