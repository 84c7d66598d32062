/*
 * The order of record names wherever records are listed (railreport, the
 * pictures of railplot): like strcmp, except that runs of digits compare
 * as numbers (pass2 before pass10), leading zeros aside; names equal but
 * for leading zeros by their bytes, so that the order is total.  Not
 * installed.
 */
#ifndef RAIL_NAMES_H
#define RAIL_NAMES_H

int rail_namecmp(const char *a, const char *b);

#endif
