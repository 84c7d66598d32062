/*
 * Meta-files (lib/signal/metafile.c) on arbitrary bytes.  A table that loads must
 * answer every question about every row without failing silently: each
 * value is NULL or a non-empty string, each speed is 0 or positive and
 * finite, and matching a few paths (and spans) gives 0, 1 with a row that
 * names the path, or -1 with a message.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "metafile.h"
#include "rail.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const char *paths[] = { "run07.wav", "runs/run07.wav",
		"./a/b.csv", "-", "x" };
	rail_metafile *m;
	const char *v;
	size_t i, k, row;
	int rc;

	if (size > (1 << 16))
		return 0;
	if ((m = rail_metafile_load(fuzz_file(data, size))) == NULL) {
		FUZZ_ASSERT(rail_error()[0] != '\0', "load failed silently");
		return 0;
	}
	for (i = 0; i < rail_metafile_rows(m); i++) {
		FUZZ_ASSERT(rail_metafile_line(m, i) >= 2, "row %zu at line %ld",
		    i, rail_metafile_line(m, i));
		FUZZ_ASSERT(rail_metafile_speed(m, i) == 0 ||
		    (rail_metafile_speed(m, i) > 0 &&
		    isfinite(rail_metafile_speed(m, i))), "speed %g",
		    rail_metafile_speed(m, i));
		for (k = 0; k < rail_metafile_nkeys(m); k++) {
			FUZZ_ASSERT(rail_metafile_key(m, k) != NULL &&
			    *rail_metafile_key(m, k) != '\0', "empty key");
			v = rail_metafile_value(m, i, k);
			FUZZ_ASSERT(v == NULL || *v != '\0', "empty value");
		}
	}
	for (i = 0; i < sizeof paths / sizeof paths[0]; i++) {
		rail_error_clear();
		rc = rail_metafile_match(m, paths[i], 0, 1e9, NULL, &row);
		FUZZ_ASSERT(rc >= -1 && rc <= 1, "match %d", rc);
		if (rc < 0)
			FUZZ_ASSERT(rail_error()[0] != '\0', "match failed "
			    "silently");
		if (rc == 1)
			FUZZ_ASSERT(row < rail_metafile_rows(m) &&
			    rail_metafile_names(m, row, paths[i]),
			    "row %zu does not name %s", row, paths[i]);
	}
	rail_metafile_free(m);
	return 0;
}
