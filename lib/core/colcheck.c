/*
 * A table's columns checked against their rules (colcheck.h).
 */
#include "colcheck.h"
#include "rail.h"

#include <math.h>

const double *
rail_block_column_or_null(const rail_block *b, const char *name)
{
	long j = rail_block_find_column(b, name);

	return j < 0 ? NULL : rail_block_column(b, (size_t)j);
}

int
rail_colrule_keeps(const rail_colrule *r, double v)
{
	size_t k;

	if (isnan(v))
		return (r->flags & RAIL_COL_NAN) != 0;
	if (isinf(v))
		return (r->flags & (v > 0 ? RAIL_COL_POSINF :
		    RAIL_COL_NEGINF)) != 0;
	if (r->nset > 0) {
		for (k = 0; k < r->nset; k++)
			if (v == r->set[k])
				return 1;
		return 0;
	}
	if ((r->flags & RAIL_COL_INT) && v != floor(v))
		return 0;
	if ((r->flags & RAIL_COL_GT) ? !(v > r->lo) : !(v >= r->lo))
		return 0;
	return v <= r->hi;
}

int
rail_block_check(const rail_block *b, const rail_colrule *rules, size_t n)
{
	size_t i, k, nr = rail_block_nrows(b);

	for (i = 0; i < nr; i++)
		for (k = 0; k < n; k++) {
			long j = rail_block_find_column(b, rules[k].column);
			double v;

			if (j < 0)
				continue;
			v = rail_block_column(b, (size_t)j)[i];
			if (!rail_colrule_keeps(&rules[k], v))
				return rail_fail("%s is %.15g at row %zu: not %s",
				    rules[k].column, v, i + 1, rules[k].what);
		}
	return 0;
}
