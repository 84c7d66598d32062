/*
 * What HDF5 alone costs a record (issue 16): the tables of each record of
 * a pipeline's output (railwelch | railpeaks | railmatch, read from the
 * stream file given) made as the store makes them, in files that stay in
 * memory: no disk, no lock, no index, no check.  Two ways:
 *   once    one file per record with all its tables (the least HDF5 can
 *           do with the store's layout, rail-store(5));
 *   staged  as the pipeline stores them: the psd record made, then opened
 *           again from its image for the peaks, then again for the
 *           matches and predictions (three files made and two opened).
 * Prints the CPU time a record costs each way (median of the runs).
 *
 *     floor STREAM [RUNS]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>

#include "store.h"
#include "store_int.h"

static double
cpu(void)
{
	struct timespec t;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static int
cmp_rec(const void *a, const void *b)
{
	const rail_block *x = *(rail_block *const *)a;
	const rail_block *y = *(rail_block *const *)b;
	long rx = rail_store_derived_rank(rail_block_table(x));
	long ry = rail_store_derived_rank(rail_block_table(y));
	int c = strcmp(rail_block_record(x), rail_block_record(y));

	return c != 0 ? c : (rx > ry) - (rx < ry);
}

static int
cmp_dbl(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* The image of f, closed (as the store writes it); its size in *n. */
static void *
image(hid_t f, size_t *n)
{
	void *p = rail_store_h5image(f, n);

	if (p == NULL) {
		fprintf(stderr, "floor: %s\n", rail_error());
		exit(1);
	}
	return p;
}

/* A file opened from an image, in memory, for writing (as the store opens
 * a copy of a record's file). */
static hid_t
reopen(void *img, size_t n)
{
	hid_t f = rail_store_h5open_image(img, n, "floor.h5");

	free(img);
	if (f < 0) {
		fprintf(stderr, "floor: cannot open an image\n");
		exit(1);
	}
	return f;
}

static void
fail(void)
{
	fprintf(stderr, "floor: %s\n", rail_error());
	exit(1);
}

int
main(int argc, char **argv)
{
	FILE *in;
	rail_reader *r;
	rail_block *b, **v = NULL;
	size_t n = 0, cap = 0, i, j, k, nrec = 0;
	int runs = argc > 2 ? atoi(argv[2]) : 5, run, staged;
	double t[2][64];

	if (argc < 2 || (in = fopen(argv[1], "r")) == NULL) {
		fprintf(stderr, "usage: floor STREAM [RUNS]\n");
		return 2;
	}
	if (runs < 1 || runs > 64)
		runs = 5;
	if ((r = rail_reader_new(in, argv[1])) == NULL)
		fail();
	while (rail_reader_next(r, &b) > 0) {
		if (n == cap && (v = realloc(v, (cap = cap ? 2 * cap : 256) *
		    sizeof *v)) == NULL)
			return 1;
		v[n++] = b;
	}
	qsort(v, n, sizeof *v, cmp_rec);
	for (run = 0; run < runs; run++)
		for (staged = 0; staged < 2; staged++) {
			double c0 = cpu();

			nrec = 0;
			for (i = 0; i < n; i = j) {
				struct rec *rc;
				hid_t f;
				void *img;
				size_t sz;

				for (j = i + 1; j < n && strcmp(rail_block_record(
				    v[j]), rail_block_record(v[i])) == 0; j++)
					;
				if (strcmp(rail_block_table(v[i]), "psd") != 0)
					continue;
				if ((rc = rail_store_rec_from_block(v[i],
				    rail_block_record(v[i]), "")) == NULL)
					fail();
				for (k = i; k < j; k++)
					if (rail_store_rec_set_table(rc,
					    rail_store_table_from_block(v[k],
					    rc->meta)) < 0)
						fail();
				f = rail_store_h5create_drv("floor.h5", 1);
				if (!staged) {
					if (rail_store_write_rec(f, rc) < 0)
						fail();
					free(image(f, &sz));
				} else {
					/* psd; peaks; matches and predictions */
					size_t ntab = rc->ntab;

					rc->ntab = 1;
					if (rail_store_write_rec(f, rc) < 0)
						fail();
					rc->ntab = ntab;
					img = image(f, &sz);
					for (k = 1; k < ntab; k++) {
						f = reopen(img, sz);
						if (rail_store_write_table(f,
						    rc->tab[k]) < 0 || (k == 2 &&
						    k + 1 < ntab &&
						    rail_store_write_table(f,
						    rc->tab[++k]) < 0))
							fail();
						img = image(f, &sz);
					}
					free(img);
				}
				rail_store_rec_free(rc);
				nrec++;
			}
			t[staged][run] = (cpu() - c0) / (double)(nrec ? nrec : 1);
		}
	qsort(t[0], (size_t)runs, sizeof(double), cmp_dbl);
	qsort(t[1], (size_t)runs, sizeof(double), cmp_dbl);
	printf("%zu records: HDF5 alone, in memory, cpu ms a record: once "
	    "%.3f, staged %.3f\n", nrec, 1e3 * t[0][runs / 2],
	    1e3 * t[1][runs / 2]);
	for (i = 0; i < n; i++)
		rail_block_free(v[i]);
	free(v);
	rail_reader_free(r);
	return 0;
}
