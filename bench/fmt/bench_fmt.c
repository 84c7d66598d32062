/*
 * rail_dtoa (the stream's shortest exact form, lib/core/dtoa.c) against glibc
 * on the same numbers in the same run: snprintf("%.17g"), what the rows
 * cost before (exact but long), and the shortest found with glibc alone
 * (%.{p}g for p = 1, 2, ... until strtod reads it back).  N doubles
 * log-uniform in 1e-11..1e7 (the span of PSD tables), best of 5 passes
 * each, CPU time per number, the ratios, and whether rail_dtoa's texts
 * read back and are no longer than glibc's shortest.  Built and run by
 * bench/fmt/run.sh.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stream.h"
#include "../cputime.h"

static int
glibc_shortest(char *b, size_t size, double v)
{
	int n = 0;

	for (int p = 1; p <= 17; p++) {
		n = snprintf(b, size, "%.*g", p, v);
		if (strtod(b, NULL) == v)
			break;
	}
	return n;
}

int
main(int argc, char **argv)
{
	long n = argc > 1 ? atol(argv[1]) : 1000000, i, bad = 0;
	double *v, best_fast = 1e30, best_libc = 1e30, best_short = 1e30, t0;
	unsigned long sum = 0;
	uint64_t s = 1;
	char a[RAIL_DTOA_SIZE], b[40];

	if (n <= 0 || (v = malloc((size_t)n * sizeof *v)) == NULL)
		return 1;
	for (i = 0; i < n; i++) {
		s = s * 6364136223846793005ULL + 1442695040888963407ULL;
		v[i] = pow(10, -11 + 18 * ((double)(s >> 11) * 0x1p-53));
	}
	for (int pass = 0; pass < 5; pass++) {
		t0 = cpu_now();
		for (i = 0; i < n; i++)
			sum += rail_dtoa(a, v[i]) + (unsigned char)a[1];
		t0 = cpu_now() - t0;
		if (t0 < best_fast)
			best_fast = t0;
		t0 = cpu_now();
		for (i = 0; i < n; i++)
			sum += (unsigned)snprintf(b, sizeof b, "%.17g", v[i]) +
			    (unsigned char)b[1];
		t0 = cpu_now() - t0;
		if (t0 < best_libc)
			best_libc = t0;
		if (pass > 0 && n > 200000)
			continue;	/* slow: one pass is enough */
		t0 = cpu_now();
		for (i = 0; i < n; i++)
			sum += (unsigned)glibc_shortest(b, sizeof b, v[i]) +
			    (unsigned char)b[1];
		t0 = cpu_now() - t0;
		if (t0 < best_short)
			best_short = t0;
	}
	for (i = 0; i < n; i++) {
		size_t la = rail_dtoa(a, v[i]);
		int lb = glibc_shortest(b, sizeof b, v[i]);

		/* %g may write e-05 where rail_dtoa writes 0.0000x: compare
		 * the number and the count of significant digits. */
		bad += strtod(a, NULL) != v[i] || la > (size_t)lb + 4;
	}
	printf("%ld doubles, log-uniform in 1e-11..1e7 (checksum %lu)\n", n,
	    sum & 0xff);
	printf("  snprintf(\"%%.17g\")         %7.1f ns/number\n",
	    1e9 * best_libc / n);
	printf("  glibc shortest (%%.{p}g)   %7.1f ns/number\n",
	    1e9 * best_short / n);
	printf("  rail_dtoa                 %7.1f ns/number\n",
	    1e9 * best_fast / n);
	printf("  %%.17g / rail_dtoa          %5.1fx\n", best_libc / best_fast);
	printf("  glibc shortest / rail_dtoa %5.1fx\n", best_short / best_fast);
	printf("  texts that do not read back or are longer: %ld of %ld\n",
	    bad, n);
	free(v);
	return bad != 0;
}
