/*
 * The model alone: rail_forces for the half vehicle on N frequencies,
 * CPU time on stdout.  With a second argument "out", also the output
 * alone: the same table railmodel forces writes (4 N rows of 5 columns
 * in %.17g through lib/core/stream.c) to stdout, its CPU time on stderr.
 * Built and run by bench_forces.py.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model.h"
#include "stream.h"
#include "../cputime.h"

int
main(int argc, char **argv)
{
	rail_params p;
	rail_system s = { 0 };
	double x[4], *psd, *u, *ph, acc = 0, t0, t1;
	long i, j, n = argc > 1 ? atol(argv[1]) : 20000;
	int out = argc > 2 && strcmp(argv[2], "out") == 0;

	if (rail_params_default(&p) < 0) {
		fprintf(stderr, "forces_lib: %s\n", rail_error());
		return 1;
	}
	psd = calloc((size_t)n * 4, sizeof *psd);
	u = calloc((size_t)n * 4, sizeof *u);
	ph = calloc((size_t)n * 4, sizeof *ph);
	if (psd == NULL || u == NULL || ph == NULL)
		return 1;
	x[0] = p.a + p.b;
	x[1] = p.a - p.b;
	x[2] = -p.a + p.b;
	x[3] = -p.a - p.b;
	s.n = 4;
	s.x = x;
	s.vehicle = 1;
	t0 = cpu_now();
	for (i = 0; i < n; i++) {
		if (rail_forces(&p, &s, 40, (double)(i + 1) * 0.05, NULL,
		    psd + 4 * i, u + 4 * i, ph + 4 * i) < 0) {
			fprintf(stderr, "forces_lib: %s\n", rail_error());
			return 1;
		}
		acc += psd[4 * i];
	}
	t1 = cpu_now();
	if (!out) {
		printf("%.6f %.17g\n", t1 - t0, acc);
		return 0;
	}
	t0 = cpu_now();
	{
		rail_block *b = rail_block_new("forces", "model/forces");

		if (b == NULL)
			return 1;
		rail_block_add_column(b, "freq_hz", "Hz");
		rail_block_add_column(b, "wheel", "1");
		rail_block_add_column(b, "psd", "N2 Hz-1");
		rail_block_add_column(b, "rail_psd", "m2 Hz-1");
		rail_block_add_column(b, "phase_rad", "rad");
		rail_block_reserve(b, (size_t)n * 4);
		for (j = 0; j < 4; j++)
			for (i = 0; i < n; i++) {
				double row[5];

				row[0] = (double)(i + 1) * 0.05;
				row[1] = (double)(j + 1);
				row[2] = psd[4 * i + j];
				row[3] = u[4 * i + j];
				row[4] = ph[4 * i + j];
				rail_block_append_row(b, row);
			}
		if (rail_block_write(stdout, b) < 0 || fflush(stdout) != 0)
			return 1;
		rail_block_free(b);
	}
	t1 = cpu_now();
	fprintf(stderr, "%.6f\n", t1 - t0);
	free(psd);
	free(u);
	free(ph);
	return 0;
}
