/*
 * The model alone: rail_forces for the half vehicle on N frequencies,
 * CPU time on stdout.  Built and run by bench_forces.py.
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model.h"

int
main(int argc, char **argv)
{
	rail_params p;
	rail_system s = { 0 };
	struct timespec t0, t1;
	double x[4], psd[4], u[4], ph[4], acc = 0;
	long i, n = argc > 1 ? atol(argv[1]) : 20000;

	if (rail_params_default(&p) < 0) {
		fprintf(stderr, "forces_lib: %s\n", rail_error());
		return 1;
	}
	x[0] = p.a + p.b;
	x[1] = p.a - p.b;
	x[2] = -p.a + p.b;
	x[3] = -p.a - p.b;
	s.n = 4;
	s.x = x;
	s.vehicle = 1;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
	for (i = 1; i <= n; i++) {
		if (rail_forces(&p, &s, 40, i * 0.05, NULL, psd, u, ph) < 0) {
			fprintf(stderr, "forces_lib: %s\n", rail_error());
			return 1;
		}
		acc += psd[0];
	}
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
	printf("%.6f %.17g\n", (double)(t1.tv_sec - t0.tv_sec) +
	    1e-9 * (double)(t1.tv_nsec - t0.tv_nsec), acc);
	return 0;
}
