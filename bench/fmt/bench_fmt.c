/*
 * rail_fmt17 against glibc's snprintf("%.17g") on the same numbers in the
 * same run: N doubles log-uniform in 1e-11..1e7 (the span of PSD tables),
 * best of 5 passes each, CPU time per number, the ratio, and whether the
 * two texts agree.  Built and run by bench/fmt/run.sh.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stream.h"
#include "../cputime.h"

int
main(int argc, char **argv)
{
	long n = argc > 1 ? atol(argv[1]) : 1000000, i, bad = 0;
	double *v, best_fast = 1e30, best_libc = 1e30, t0;
	unsigned long sum_fast = 0, sum_libc = 0;
	uint64_t s = 1;
	char a[32], b[32];

	if (n <= 0 || (v = malloc((size_t)n * sizeof *v)) == NULL)
		return 1;
	for (i = 0; i < n; i++) {
		s = s * 6364136223846793005ULL + 1442695040888963407ULL;
		v[i] = pow(10, -11 + 18 * ((double)(s >> 11) * 0x1p-53));
	}
	for (int pass = 0; pass < 5; pass++) {
		t0 = cpu_now();
		for (i = 0; i < n; i++)
			sum_fast += rail_fmt17(a, v[i]) + (unsigned char)a[1];
		t0 = cpu_now() - t0;
		if (t0 < best_fast)
			best_fast = t0;
		t0 = cpu_now();
		for (i = 0; i < n; i++)
			sum_libc += (unsigned)snprintf(b, sizeof b, "%.17g", v[i]) +
			    (unsigned char)b[1];
		t0 = cpu_now() - t0;
		if (t0 < best_libc)
			best_libc = t0;
	}
	for (i = 0; i < n; i++) {
		rail_fmt17(a, v[i]);
		snprintf(b, sizeof b, "%.17g", v[i]);
		bad += strcmp(a, b) != 0;
	}
	printf("%ld doubles, log-uniform in 1e-11..1e7, best of 5 passes\n", n);
	printf("  snprintf(\"%%.17g\")  %7.1f ns/number\n", 1e9 * best_libc / n);
	printf("  rail_fmt17         %7.1f ns/number\n", 1e9 * best_fast / n);
	printf("  snprintf / rail_fmt17  %5.1fx\n", best_libc / best_fast);
	printf("  texts that differ: %ld of %ld%s\n", bad, n,
	    sum_fast == sum_libc ? "" : " (checksums differ)");
	free(v);
	return bad != 0;
}
