/*
 * Cost of storing a record into a store of 10 records and into a store of
 * 2000 (SPEC §6: about the same).  Times new records (which rewrite the
 * index) and replacements, in-process, median of many, and prints ratios.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "store.h"

static rail_block *
psd(const char *rec, const char *src)
{
	rail_block *b = rail_block_new("psd", rec);
	size_t i;

	rail_block_set(b, "source", src);
	rail_block_set(b, "channel", "1");
	rail_block_set(b, "fs_hz", "10000");
	rail_block_set(b, "window", "hann");
	rail_block_set(b, "nperseg", "2048");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "psd", "m2 s-4 Hz-1");
	rail_block_add_column(b, "psd_lo", "m2 s-4 Hz-1");
	rail_block_add_column(b, "psd_hi", "m2 s-4 Hz-1");
	for (i = 0; i < 1025; i++) {
		double r[4] = { i * 4.8828125, 1.0 / (1 + i), 0.5 / (1 + i),
		    2.0 / (1 + i) };
		rail_block_append_row(b, r);
	}
	return b;
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int
cmpd(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

static int
put(const char *store, const char *rec, double *dt)
{
	char src[300], name[300];
	rail_block *b;
	double t0;
	int rc;

	snprintf(src, sizeof src, "/bench/%s.wav", rec);
	b = psd(rec, src);
	t0 = now();
	rc = rail_store_put_record(store, b, name, sizeof name);
	if (dt)
		*dt = now() - t0;
	rail_block_free(b);
	if (rc < 0)
		fprintf(stderr, "bench_store: %s\n", rail_error());
	return rc;
}

/* Median cost of K new records and of K replacements. */
static void
measure(const char *store, int k, double *add, double *rep)
{
	double *t = malloc(k * sizeof *t);
	char rec[64];
	int i;

	for (i = 0; i < k; i++) {
		snprintf(rec, sizeof rec, "new%04d/ch1", i);
		put(store, rec, &t[i]);
	}
	qsort(t, k, sizeof *t, cmpd);
	*add = t[k / 2];
	for (i = 0; i < k; i++) {
		snprintf(rec, sizeof rec, "r%05d/ch1", i % 10);
		put(store, rec, &t[i]);
	}
	qsort(t, k, sizeof *t, cmpd);
	*rep = t[k / 2];
	free(t);
}

int
main(int argc, char **argv)
{
	char small[512], big[512], rec[64];
	double a10, r10, a2k, r2k;
	int i, nbig = argc > 2 ? atoi(argv[2]) : 2000, k = 40;

	if (argc < 2) {
		fprintf(stderr, "usage: bench_store DIR [N]\n");
		return 2;
	}
	snprintf(small, sizeof small, "%s/small.h5", argv[1]);
	snprintf(big, sizeof big, "%s/big.h5", argv[1]);
	for (i = 0; i < 10; i++) {
		snprintf(rec, sizeof rec, "r%05d/ch1", i);
		if (put(small, rec, NULL) < 0)
			return 1;
	}
	fprintf(stderr, "filling a store of %d records...\n", nbig);
	for (i = 0; i < nbig; i++) {
		snprintf(rec, sizeof rec, "r%05d/ch1", i);
		if (put(big, rec, NULL) < 0)
			return 1;
	}
	measure(small, k, &a10, &r10);
	measure(big, k, &a2k, &r2k);
	printf("store of 10:    new record %7.2f ms, replacement %7.2f ms\n",
	    a10 * 1e3, r10 * 1e3);
	printf("store of %d:  new record %7.2f ms, replacement %7.2f ms\n",
	    nbig, a2k * 1e3, r2k * 1e3);
	printf("ratio %d/10:  new record %.2f, replacement %.2f (goal <= 3)\n",
	    nbig, a2k / a10, r2k / r10);
	return 0;
}
