/*
 * Write/read round trip of the rail stream: every block the reader accepts
 * from arbitrary bytes is written, read back, and must come back identical
 * (names, metadata in order, columns, units, every double to the bit, nan
 * as nan), and writing it again must give the same bytes.
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "stream.h"

static char *
write_block(const rail_block *b, size_t *len)
{
	char *buf = NULL;
	FILE *f = open_memstream(&buf, len);

	if (f == NULL)
		abort();
	FUZZ_ASSERT(rail_block_write(f, b) == 0, "write: %s", rail_error());
	fclose(f);
	return buf;
}

static int
same_double(double a, double b)
{
	if (isnan(a) || isnan(b))
		return isnan(a) && isnan(b);
	return memcmp(&a, &b, sizeof a) == 0;
}

static void
compare(const rail_block *a, const rail_block *b)
{
	size_t i, j;

	FUZZ_ASSERT(strcmp(rail_block_table(a), rail_block_table(b)) == 0,
	    "table '%s' became '%s'", rail_block_table(a), rail_block_table(b));
	FUZZ_ASSERT(strcmp(rail_block_record(a), rail_block_record(b)) == 0,
	    "record '%s' became '%s'", rail_block_record(a),
	    rail_block_record(b));
	FUZZ_ASSERT(rail_block_nmeta(a) == rail_block_nmeta(b),
	    "%zu metadata became %zu", rail_block_nmeta(a), rail_block_nmeta(b));
	for (i = 0; i < rail_block_nmeta(a); i++) {
		FUZZ_ASSERT(strcmp(rail_block_meta_key(a, i),
		    rail_block_meta_key(b, i)) == 0, "key %zu", i);
		FUZZ_ASSERT(strcmp(rail_block_meta_value(a, i),
		    rail_block_meta_value(b, i)) == 0, "value of %s: '%s' '%s'",
		    rail_block_meta_key(a, i), rail_block_meta_value(a, i),
		    rail_block_meta_value(b, i));
	}
	FUZZ_ASSERT(rail_block_ncols(a) == rail_block_ncols(b), "ncols");
	FUZZ_ASSERT(rail_block_nrows(a) == rail_block_nrows(b), "nrows");
	for (j = 0; j < rail_block_ncols(a); j++) {
		FUZZ_ASSERT(strcmp(rail_block_column_name(a, j),
		    rail_block_column_name(b, j)) == 0, "column %zu", j);
		FUZZ_ASSERT(strcmp(rail_block_column_unit(a, j),
		    rail_block_column_unit(b, j)) == 0, "unit of column %zu: "
		    "'%s' became '%s'", j, rail_block_column_unit(a, j),
		    rail_block_column_unit(b, j));
		for (i = 0; i < rail_block_nrows(a); i++)
			FUZZ_ASSERT(same_double(rail_block_value(a, i, j),
			    rail_block_value(b, i, j)), "(%zu, %zu): %.17g %.17g",
			    i, j, rail_block_value(a, i, j),
			    rail_block_value(b, i, j));
	}
}

static void
round_trip(const rail_block *b)
{
	size_t len1, len2;
	char *t1 = write_block(b, &len1), *t2;
	FILE *f = fmemopen(t1, len1, "r");
	rail_reader *r = rail_reader_new(f, "again");
	rail_block *c = NULL, *d = NULL;

	FUZZ_ASSERT(rail_reader_next(r, &c) == 1, "written block not read "
	    "back: %s\n%s", rail_error(), t1);
	FUZZ_ASSERT(rail_reader_next(r, &d) == 0, "one block became two");
	compare(b, c);
	t2 = write_block(c, &len2);
	FUZZ_ASSERT(len1 == len2 && memcmp(t1, t2, len1) == 0,
	    "second write differs");
	rail_block_free(c);
	rail_reader_free(r);
	fclose(f);
	free(t1);
	free(t2);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f;
	rail_reader *r;
	rail_block *b;

	if (size == 0 || (f = fmemopen((void *)data, size, "r")) == NULL)
		return 0;
	if ((r = rail_reader_new(f, "fuzz")) == NULL)
		abort();
	while (rail_reader_next(r, &b) == 1) {
		round_trip(b);
		rail_block_free(b);
	}
	rail_reader_free(r);
	fclose(f);
	return 0;
}
