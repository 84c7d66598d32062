/* A column's rules (colcheck.h): the bounds and whether the bound itself
 * is in, whole numbers, a set of codes, which of nan, +inf and -inf are
 * let through, the first bad row and rule named, a missing column not
 * checked. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../unit.h"
#include "colcheck.h"
#include "rail.h"

/* A one-column block of the n values v, column "x". */
static rail_block *
one_column(const double *v, size_t n)
{
	rail_block *b = rail_block_new("t", "r/ch1");
	size_t i;

	rail_block_add_column(b, "x", "1");
	for (i = 0; i < n; i++)
		rail_block_append_row(b, &v[i]);
	return b;
}

static int
keeps(const rail_colrule *r, double v)
{
	rail_block *b = one_column(&v, 1);
	int rc = rail_block_check(b, r, 1);

	rail_block_free(b);
	return rc == 0;
}

int
main(void)
{
	static const double codes[] = { 0, 3 };
	rail_colrule pos = { "x", RAIL_COL_GT, 0, DBL_MAX, NULL, 0,
	    "positive" };
	rail_colrule nonneg = { "x", RAIL_COL_POSINF, 0, DBL_MAX, NULL, 0,
	    "0 or more" };
	rail_colrule whole = { "x", RAIL_COL_INT | RAIL_COL_NAN, -999999,
	    999999, NULL, 0, "whole" };
	rail_colrule kind = { "x", RAIL_COL_NAN, 0, 0, codes, 2, "a kind" };
	rail_colrule level = { "x", RAIL_COL_NEGINF, -DBL_MAX, DBL_MAX, NULL,
	    0, "a level" };
	rail_colrule other = { "y", 0, 0, 1, NULL, 0, "in [0, 1]" };
	double v[] = { 1, 2, -5, 4 };
	rail_block *b;

	CHECK(keeps(&pos, 1e-300) && keeps(&pos, DBL_MAX),
	    "GT: the smallest and largest positive numbers");
	CHECK(!keeps(&pos, 0) && !keeps(&pos, -0.0) && !keeps(&pos, -5),
	    "GT: 0, -0 and -5 refused");
	CHECK(!keeps(&pos, NAN) && !keeps(&pos, INFINITY) &&
	    !keeps(&pos, -INFINITY), "no flag: nan, inf, -inf refused");
	CHECK(keeps(&nonneg, 0) && keeps(&nonneg, INFINITY) &&
	    !keeps(&nonneg, -INFINITY) && !keeps(&nonneg, -1e-300),
	    "lo included; POSINF lets +inf through, not -inf");
	CHECK(keeps(&whole, 3) && keeps(&whole, -999999) &&
	    keeps(&whole, NAN) && !keeps(&whole, 3.5) &&
	    !keeps(&whole, 1e6) && !keeps(&whole, 2147483647) &&
	    !keeps(&whole, 1e10) && !keeps(&whole, INFINITY),
	    "INT: whole numbers in range and nan; 3.5, 1e6, 2^31-1, inf not");
	CHECK(keeps(&kind, 0) && keeps(&kind, 3) && keeps(&kind, NAN) &&
	    !keeps(&kind, 1) && !keeps(&kind, 2.5) && !keeps(&kind, -1) &&
	    !keeps(&kind, 7) && !keeps(&kind, INFINITY),
	    "a set: its members and nan only");
	CHECK(keeps(&level, -INFINITY) && keeps(&level, -300) &&
	    !keeps(&level, INFINITY) && !keeps(&level, NAN),
	    "NEGINF: -inf, not +inf or nan");

	b = one_column(v, 4);
	CHECK(rail_block_check(b, &pos, 1) < 0 &&
	    strcmp(rail_error(), "x is -5 at row 3: not positive") == 0,
	    "the first bad row named, 1-based: '%s'", rail_error());
	CHECK(rail_block_check(b, &other, 1) == 0,
	    "a column the block lacks is not checked");
	rail_block_free(b);
	return unit_done();
}
