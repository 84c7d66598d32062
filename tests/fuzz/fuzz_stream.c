/*
 * The rail stream reader on arbitrary bytes: it must return blocks whose
 * accessors agree with each other, or fail with "NAME: line N: message",
 * and never crash, hang or leak.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "stream.h"

static void
check_block(const rail_block *b)
{
	size_t j, i, nc = rail_block_ncols(b), nr = rail_block_nrows(b);

	FUZZ_ASSERT(nc > 0, "a block without columns was returned");
	FUZZ_ASSERT(rail_block_table(b)[0] != '\0', "empty table");
	FUZZ_ASSERT(rail_block_record(b)[0] != '\0', "empty record");
	for (j = 0; j < nc; j++) {
		const char *name = rail_block_column_name(b, j);

		FUZZ_ASSERT(name != NULL && *name != '\0', "column %zu", j);
		FUZZ_ASSERT(rail_block_find_column(b, name) == (long)j,
		    "column %s found elsewhere", name);
		FUZZ_ASSERT(rail_block_column_unit(b, j) != NULL, "unit %zu", j);
		FUZZ_ASSERT(nr == 0 || rail_block_column(b, j) != NULL,
		    "column %zu has no data", j);
		for (i = 0; i < nr; i++) {
			double v = rail_block_value(b, i, j);

			FUZZ_ASSERT(memcmp(&v, &rail_block_column(b, j)[i],
			    sizeof v) == 0, "value (%zu, %zu)", i, j);
		}
	}
	FUZZ_ASSERT(isnan(rail_block_value(b, nr, 0)), "row past the end");
	for (i = 0; i < rail_block_nmeta(b); i++) {
		const char *k = rail_block_meta_key(b, i);

		FUZZ_ASSERT(k != NULL && rail_block_get(b, k) ==
		    rail_block_meta_value(b, i), "metadata %zu", i);
	}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f;
	rail_reader *r;
	rail_block *b;
	int rc, n = 0;

	if (size == 0 || (f = fmemopen((void *)data, size, "r")) == NULL)
		return 0;
	if ((r = rail_reader_new(f, "fuzz")) == NULL)
		abort();
	while ((rc = rail_reader_next(r, &b)) == 1) {
		FUZZ_ASSERT(b != NULL, "1 without a block");
		check_block(b);
		rail_block_free(b);
		n++;
	}
	FUZZ_ASSERT(b == NULL, "a block with rc %d", rc);
	if (rc < 0)
		FUZZ_ASSERT(strncmp(rail_error(), "fuzz: line ", 11) == 0,
		    "message without a line number: %s", rail_error());
	/* After the end or an error, the reader stays at the end. */
	FUZZ_ASSERT(rail_reader_next(r, &b) == 0 && b == NULL, "read past end");
	rail_reader_free(r);
	fclose(f);
	return 0;
}
