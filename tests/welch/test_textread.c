/*
 * The text reader's numbers are the doubles strtod gives for the printed
 * decimals, bit for bit, whichever path reads them (the exact fast path
 * of up to 15 significant digits, or strtod): 200000 random decimals of
 * 1 to 19 significant digits, 0 to 25 decimals, signs, leading zeros and
 * exponents, with a decimal point and, in a ';' table, a decimal comma.
 * Also the ISO 8601 time parser against days counted here.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"
#include "recording.h"
#include "textread.h"
#include "unit.h"

#define N 200000

static unsigned long long seed = 0x9e3779b97f4a7c15ULL;

static unsigned
rnd(unsigned n)
{
	seed ^= seed << 13;
	seed ^= seed >> 7;
	seed ^= seed << 17;
	return (unsigned)(seed % n);
}

/* A random decimal into b. */
static void
decimal(char *b)
{
	int sig = 1 + (int)rnd(19), frac = (int)rnd(26), lead = (int)rnd(4);
	int i, k = 0, intd;

	if (rnd(3) == 0)
		b[k++] = '-';
	else if (rnd(20) == 0)
		b[k++] = '+';
	intd = sig - frac > 0 ? sig - frac : 0;
	if (intd == 0)
		b[k++] = '0';
	for (i = 0; i < intd; i++)
		b[k++] = (char)('0' + (i == 0 ? 1 + rnd(9) : rnd(10)));
	if (frac > 0) {
		b[k++] = '.';
		for (i = 0; i < frac; i++)
			b[k++] = (char)('0' + (i < frac - sig + intd && lead ? 0 :
			    rnd(10)));
	}
	if (rnd(10) == 0)
		k += sprintf(b + k, "e%d", (int)rnd(40) - 20);
	b[k] = '\0';
}

static int
check(const char *path, char **cells, char dec, const char *desc)
{
	rail_recording_opts o = { 0 };
	rail_recording *r;
	double buf[4096], *chan[1] = { buf };
	long got, at = 0, bad = -1;
	char tmp[64], *p;
	int one = 1;

	o.rate = 1000;
	if ((r = rail_recording_open(path, &o)) == NULL) {
		CHECK(0, "%s: open (%s)", desc, rail_error());
		return 1;
	}
	if (rail_recording_select(r, &one, 1, NULL, 0) < 0)
		return 1;
	while ((got = rail_recording_read(r, chan, 4096)) > 0)
		for (long i = 0; i < got; i++, at++) {
			snprintf(tmp, sizeof tmp, "%s", cells[at]);
			if (dec == ',' && (p = strchr(tmp, ',')) != NULL)
				*p = '.';
			if (bad < 0 && memcmp(&buf[i], &(double){ strtod(tmp,
			    NULL) }, sizeof(double)) != 0)
				bad = at;
		}
	CHECK(got == 0 && at == N, "%s: %ld rows read", desc, at);
	CHECK(bad < 0, "%s: every value as strtod reads it%s%s", desc,
	    bad >= 0 ? ", not " : "", bad >= 0 ? cells[bad] : "");
	rail_recording_close(r);
	return 0;
}

int
main(void)
{
	char path[] = "/tmp/test_textreadXXXXXX", **cells, *p;
	int fd, i;
	FILE *f;
	long d;
	double sod;
	int nd;

	cells = malloc(N * sizeof *cells);
	for (i = 0; i < N; i++) {
		cells[i] = malloc(64);
		decimal(cells[i]);
	}
	if ((fd = mkstemp(path)) < 0 || (f = fdopen(fd, "w")) == NULL)
		return 1;
	fprintf(f, "x\n");
	for (i = 0; i < N; i++)
		fprintf(f, "%s\n", cells[i]);
	fclose(f);
	check(path, cells, '.', "decimal point");
	/* The same with decimal commas in a ';' table of two columns. */
	for (i = 0; i < N; i++)
		if ((p = strchr(cells[i], '.')) != NULL)
			*p = ',';
	f = fopen(path, "w");
	fprintf(f, "x;y\n");
	for (i = 0; i < N; i++)
		fprintf(f, "%s;1,5\n", cells[i]);
	fclose(f);
	check(path, cells, ',', "decimal comma, ';'");
	unlink(path);
	for (i = 0; i < N; i++)
		free(cells[i]);
	free(cells);

	CHECK(rail_iso_time("1970-01-01T00:00:00Z", &d, &sod, &nd) == 0 &&
	    d == 0 && sod == 0 && nd == 0, "the epoch");
	CHECK(rail_iso_time("2024-05-14 10:35:00.000100", &d, &sod, &nd) == 0 &&
	    d == 19857 && sod == 38100.0001 && nd == 6,
	    "2024-05-14 10:35:00.000100: day 19857, 38100.0001 s");
	CHECK(rail_iso_time("2000-03-01T00:00", &d, &sod, &nd) == 0 &&
	    d == 11017, "2000-03-01 after the leap day of 2000: day 11017");
	CHECK(rail_iso_time("2024-05-14T12:00:00+02:00", &d, &sod, &nd) == 0 &&
	    d == 19857 && sod == 36000, "an offset is taken to UTC");
	CHECK(rail_iso_time("2024-02-30 00:00:00", &d, &sod, &nd) < 0 &&
	    rail_iso_time("2024-05-14 10:35", &d, &sod, &nd) == 0 &&
	    rail_iso_time("2024-05-14", &d, &sod, &nd) < 0 &&
	    rail_iso_time("2024-05-14 10:35:00.", &d, &sod, &nd) < 0,
	    "bad dates and times refused");
	return unit_done();
}
