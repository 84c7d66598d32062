/* The blocks a campaign tool has read (blockset.h): thousands of records
 * (the table grows many times), each given again counts as the same, a
 * changed number, source, speed or table tells them apart; a peak given
 * twice within a block. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../unit.h"
#include "blockset.h"

static rail_block *
peaks(int i, const char *source, double speed, double f0)
{
	char rec[32];
	rail_block *b;
	double v;

	snprintf(rec, sizeof rec, "r%d/ch1", i);
	b = rail_block_new("peaks", rec);
	rail_block_set(b, "source", source);
	rail_block_set_double(b, "speed_mps", speed);
	rail_block_add_column(b, "freq_hz", "Hz");
	v = f0 + i;
	rail_block_append_row(b, &v);
	v = f0 + i + 100;
	rail_block_append_row(b, &v);
	return b;
}

int
main(void)
{
	enum { N = 5000 };
	rail_blockset *s = rail_blockset_new();
	rail_block *b;
	int i, first = 0, again = 0, other = 0, rc;
	double v;

	for (i = 0; i < N; i++) {
		b = peaks(i, "a.wav", 20, 400);
		first += rail_blockset_add(s, b) == 0;
		rail_block_free(b);
	}
	CHECK(first == N, "%d records: each the first of its name (%d)", N,
	    first);
	for (i = N; i-- > 0;) {
		b = peaks(i, "a.wav", 20, 400);
		again += rail_blockset_add(s, b) == 1;
		rail_block_free(b);
	}
	CHECK(again == N, "each given again: the same block (%d)", again);
	for (i = 0; i < N; i += 7) {
		b = peaks(i, "a.wav", 20, 400.5);
		other += rail_blockset_add(s, b) == 2;
		rail_block_free(b);
	}
	CHECK(other == (N + 6) / 7, "another number: another block (%d)", other);
	CHECK(strstr(rail_error(), "both of a.wav") != NULL,
	    "its message names the source: %s", rail_error());
	b = peaks(3, "b.wav", 20, 400);
	rc = rail_blockset_add(s, b);
	CHECK(rc == 2 && strstr(rail_error(), "of a.wav and of b.wav") != NULL,
	    "the same numbers of another source: %s", rail_error());
	rail_block_free(b);
	b = peaks(4, "a.wav", 25, 400);
	CHECK(rail_blockset_add(s, b) == 2, "the same numbers at another speed");
	rail_block_free(b);
	b = peaks(5, "a.wav", 20, 400);
	rail_block_set_table(b, "matches");
	CHECK(rail_blockset_add(s, b) == 0, "another table of a record: first");
	rail_block_free(b);
	rail_blockset_free(s);

	b = peaks(1, "a.wav", 20, 400);
	CHECK(rail_block_rows_distinct(b, "freq_hz") == 0, "distinct rows pass");
	v = 401;
	rail_block_append_row(b, &v);
	CHECK(rail_block_rows_distinct(b, "freq_hz") < 0 &&
	    strstr(rail_error(), "rows 1 and 3 have the same freq_hz 401") !=
	    NULL, "a row given twice: %s", rail_error());
	rail_block_free(b);
	b = peaks(1, "a.wav", 20, 400);
	v = NAN;
	rail_block_append_row(b, &v);
	rail_block_append_row(b, &v);
	CHECK(rail_block_rows_distinct(b, "freq_hz") == 0,
	    "nan rows are no peak given twice");
	CHECK(rail_block_rows_distinct(b, "nope") == 0, "no such column: pass");
	rail_block_free(b);
	return unit_done();
}
