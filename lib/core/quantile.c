/* Quantiles (quantile.h). */
#include "quantile.h"

#include <math.h>

int
rail_dbl_cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

double
rail_quantile(const double *v, size_t n, double q)
{
	double pos = q * (double)(n - 1);
	size_t i;

	if (n == 0)
		return NAN;
	i = (size_t)floor(pos);
	if (i + 1 >= n)
		return v[n - 1];
	return v[i] + (pos - (double)i) * (v[i + 1] - v[i]);
}
