/*
 * The text reader alone (lib/signal/textread.c through rail_recording_read):
 *     bench_text read FILE      CPU seconds, rows, channels, column sums
 *     bench_text gen FILE N plain|catman   an export of N rows, 2 channels
 * The sums let run.sh check that pandas read the same numbers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../cputime.h"
#include "rail.h"
#include "recording.h"

#define BLOCK 8192

static int
gen(const char *path, long n, int catman)
{
	FILE *f = fopen(path, "w");
	char line[128], *p;
	long i;
	double a, b;
	unsigned long long s = 88172645463325252ULL;

	if (f == NULL)
		return 1;
	if (catman)
		fputs("\"Datei:\";\"C:\\\\Messung\\\\run07.bin\"\r\n"
		    "\"Abtastrate:\";\"10000 Hz\"\r\n"
		    "\"Zeit [s]\";\"MP2_vertikal [m/s\xb2]\";"
		    "\"MP3_lateral [m/s\xb2]\"\r\n", f);
	else
		fputs("time,a,b\n", f);
	for (i = 0; i < n; i++) {
		/* xorshift64 noise and a 655 Hz tone. */
		s ^= s << 13, s ^= s >> 7, s ^= s << 17;
		a = sin(2 * M_PI * 655 * (double)i / 1e4) +
		    (double)(s >> 11) / 9007199254740992.0 - 0.5;
		b = (double)(s & 0xffff) / 65536.0 - 0.5;
		snprintf(line, sizeof line, catman ? "%.4f;%.6f;%.6f\r\n" :
		    "%.4f,%.6f,%.6f\n", (double)i / 1e4, a, b);
		if (catman)
			for (p = line; *p; p++)
				if (*p == '.')
					*p = ',';
		fputs(line, f);
	}
	return fclose(f) != 0;
}

int
main(int argc, char **argv)
{
	rail_recording_opts o = { 0 };
	rail_recording *r;
	double *buf, *chan[64], t0, sum[64] = { 0 };
	long got, rows = 0, i;
	int nch, j;

	if (argc == 5 && strcmp(argv[1], "gen") == 0)
		return gen(argv[2], atol(argv[3]), strcmp(argv[4], "catman") == 0);
	if (argc != 3 || strcmp(argv[1], "read") != 0) {
		fprintf(stderr, "usage: bench_text read FILE | gen FILE N plain|catman\n");
		return 2;
	}
	t0 = cpu_now();
	if ((r = rail_recording_open(argv[2], &o)) == NULL) {
		fprintf(stderr, "bench_text: %s\n", rail_error());
		return 1;
	}
	nch = rail_recording_channels(r);
	if (nch > 64 || (buf = malloc((size_t)nch * BLOCK * sizeof *buf)) == NULL)
		return 1;
	for (j = 0; j < nch; j++)
		chan[j] = buf + (size_t)j * BLOCK;
	while ((got = rail_recording_read(r, chan, BLOCK)) > 0) {
		for (j = 0; j < nch; j++)
			for (i = 0; i < got; i++)
				sum[j] += chan[j][i];
		rows += got;
	}
	if (got < 0) {
		fprintf(stderr, "bench_text: %s\n", rail_error());
		return 1;
	}
	printf("%.3f %ld %d", cpu_now() - t0, rows, nch);
	for (j = 0; j < nch; j++)
		printf(" %.10g", sum[j]);
	printf(" %.9g\n", rail_recording_rate(r));
	rail_recording_close(r);
	free(buf);
	return 0;
}
