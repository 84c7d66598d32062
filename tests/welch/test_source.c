/*
 * A recording opened with its options (source.h), on a CSV table and a
 * WAV file written here: channels chosen by number and by a header's
 * name (as written, or as a record name spells it), the samples of a
 * span read back calibrated (the table's values times 9.80665 for a
 * header's [g]), the record names, and the refusals and warnings of a
 * span beyond the end, which a text table shows only once it is read.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sndfile.h>

#include "rail.h"
#include "source.h"
#include "unit.h"

#define GN 9.80665
#define ROWS 200

static char warned[8][256];
static int nwarned;

static void
collect(void *arg, const char *msg)
{
	(void)arg;
	if (nwarned < 8)
		snprintf(warned[nwarned++], sizeof warned[0], "%s", msg);
}

/* Row i of the table: MP1 [g] is i % 5, "MP2 vert" [mV] is i % 3. */
static void
write_csv(const char *path, const char *h1, const char *h2)
{
	FILE *f = fopen(path, "w");
	int i;

	if (f == NULL) {
		printf("Bail out! %s\n", path);
		exit(1);
	}
	fprintf(f, "Zeit [s];%s;%s\r\n", h1, h2);
	for (i = 0; i < ROWS; i++)
		fprintf(f, "%d,%03d;%d;%d\r\n", i / 1000, i % 1000, i % 5, i % 3);
	fclose(f);
}

/* Read the whole span of s into x[j][...]; the frames read or -1. */
static long
read_all(rail_source *s, double x[2][ROWS])
{
	double *chan[2] = { x[0], x[1] };
	long got, n = 0;

	while ((got = rail_source_read(s, chan, 64)) > 0) {
		n += got;
		chan[0] = x[0] + n;
		chan[1] = x[1] + n;
	}
	return got < 0 ? -1 : n;
}

static void
csv_checks(const char *csv)
{
	static const int chan[] = { 0, 2 };
	const char *names[] = { "MP2_vert", NULL };
	rail_source_opts o;
	rail_source *s;
	const char *label = "x";
	double x[2][ROWS];
	int64_t first, last;
	char rec[128];
	long n, i;
	int ok;

	write_csv(csv, "MP1 [g]", "MP2 vert [mV]");
	rail_source_opts_init(&o);
	o.chan = chan;
	o.chan_name = names;
	o.nchan = 1;
	o.start_s = 0.05;
	o.end_s = 0.15;
	o.has_end = 1;
	o.warn = collect;
	s = rail_source_open(csv, &o);
	CHECK(s != NULL, "a CSV opened with channel 'MP2_vert' by its record "
	    "name (%s)", s ? "" : rail_error());
	if (s == NULL)
		return;
	CHECK(rail_recording_nselected(rail_source_recording(s)) == 1 &&
	    rail_recording_selected(rail_source_recording(s), 0) == 2,
	    "... which is channel 2");
	CHECK(fabs(rail_source_scale(s, 0) - 1e-3) <= 1e-18 &&
	    strcmp(rail_source_unit(s, 0), "V") == 0,
	    "... in its header's mV: 0.001 V");
	CHECK(rail_source_nspans(s) == 1 && rail_source_span(s, 0, &first,
	    &last, &label) == 0 && first == 50 && last == 150 && label == NULL,
	    "one span, 0.05..0.15 s at 1 kHz: frames [50, 150), no label");
	n = read_all(s, x);
	for (i = 0, ok = n == 100; ok && i < n; i++)
		ok = fabs(x[0][i] - 1e-3 * (double)((50 + i) % 3)) <= 1e-15;
	CHECK(ok, "100 samples read, row 50 + i's value in mV as volts");
	CHECK(nwarned == 1 && strcmp(warned[0], "read as semicolon-separated, "
	    "decimal comma") == 0, "one warning, what the table is read as "
	    "(%s)", nwarned ? warned[0] : "");
	rail_source_record_name(s, "run", 2, rec, sizeof rec);
	CHECK(strcmp(rec, "run/MP2_vert") == 0, "record name %s", rec);
	rail_source_record_name(s, "run", 1, rec, sizeof rec);
	CHECK(strcmp(rec, "run/MP1") == 0, "record name %s", rec);
	rail_source_close(s);

	/* Both channels, all of it, the end beyond the table's. */
	nwarned = 0;
	rail_source_opts_init(&o);
	o.end_s = 1;
	o.has_end = 1;
	o.warn = collect;
	s = rail_source_open(csv, &o);
	CHECK(s != NULL && rail_source_span(s, 0, &first, &last, &label) ==
	    0 && first == 0 && last == 1000, "--end 1 s: frames [0, 1000)");
	if (s == NULL)
		return;
	CHECK(rail_source_scale(s, 0) == GN &&
	    strcmp(rail_source_unit(s, 0), "m s-2") == 0,
	    "MP1 [g]: 9.80665 m s-2");
	n = read_all(s, x);
	for (i = 0, ok = n == ROWS; ok && i < n; i++)
		ok = x[0][i] == GN * (double)(i % 5);
	CHECK(ok, "every row of MP1 read in m s-2 (%ld)", n);
	CHECK(nwarned == 2 && strcmp(warned[1], "--end 1 s is beyond the end "
	    "of the recording (0.2 s)") == 0, "then warned, at its end: %s",
	    nwarned == 2 ? warned[1] : "(not so)");
	rail_source_close(s);
	nwarned = 0;

	/* A start beyond the end, known when the table has been read. */
	o.has_end = 0;
	o.start_s = 5;
	s = rail_source_open(csv, &o);
	CHECK(s != NULL && rail_source_span(s, 0, &first, &last, &label) == 0 &&
	    read_all(s, x) == -1 && strcmp(rail_error(), "--start 5 s is "
	    "beyond the end (0.2 s)") == 0, "--start 5 s: %s", rail_error());
	rail_source_close(s);

	names[0] = "MP3";
	o.start_s = 0;
	o.chan = chan;
	o.chan_name = names;
	o.nchan = 1;
	CHECK(rail_source_open(csv, &o) == NULL && strcmp(rail_error(),
	    "no channel named 'MP3'") == 0, "%s", rail_error());
	names[0] = NULL;
	names[1] = "MP2 vert";
	o.chan = (const int[]){ 2, 0 };
	o.nchan = 2;
	CHECK(rail_source_open(csv, &o) == NULL && strcmp(rail_error(),
	    "--channel: channel 2 is given twice") == 0,
	    "channel 2 by number and by its name: %s", rail_error());

	/* Names shaped like another channel's "chN" are not used. */
	write_csv(csv, "ch2", "MP2");
	rail_source_opts_init(&o);
	s = rail_source_open(csv, &o);
	if (s != NULL) {
		rail_source_record_name(s, "run", 1, rec, sizeof rec);
		CHECK(strcmp(rec, "run/ch1") == 0, "a channel named ch2 is "
		    "recorded as run/ch1 (%s)", rec);
		rail_source_record_name(s, "run", 2, rec, sizeof rec);
		CHECK(strcmp(rec, "run/ch2") == 0, "and so is its neighbour's "
		    "name (%s)", rec);
	}
	rail_source_close(s);
	unlink(csv);
}

static void
wav_checks(const char *wav)
{
	SF_INFO info;
	SNDFILE *sf;
	short x[2 * ROWS];
	rail_source_opts o;
	int i;

	memset(&info, 0, sizeof info);
	info.samplerate = 1000;
	info.channels = 2;
	info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
	for (i = 0; i < 2 * ROWS; i++)
		x[i] = (short)(100 * i);
	if ((sf = sf_open(wav, SFM_WRITE, &info)) == NULL) {
		printf("Bail out! %s\n", wav);
		exit(1);
	}
	sf_writef_short(sf, x, ROWS);
	sf_close(sf);
	rail_source_opts_init(&o);
	o.start_s = 0.2;
	CHECK(rail_source_open(wav, &o) == NULL && strcmp(rail_error(),
	    "--start 0.2 s is beyond the end (0.2 s)") == 0,
	    "a WAV of 0.2 s from 0.2 s: %s", rail_error());
	o.start_s = 0;
	o.end_s = 0.5;
	o.has_end = 1;
	o.warn = collect;
	nwarned = 0;
	rail_source_close(rail_source_open(wav, &o));
	CHECK(nwarned == 1 && strcmp(warned[0], "--end 0.5 s is beyond the "
	    "end of the recording (0.2 s)") == 0, "a WAV's end, known at once: "
	    "%s", nwarned ? warned[0] : "(nothing)");
	unlink(wav);
}

int
main(void)
{
	char dir[] = "/tmp/rail-source.XXXXXX", csv[256], wav[256];

	if (mkdtemp(dir) == NULL) {
		printf("Bail out! mkdtemp\n");
		return 1;
	}
	snprintf(csv, sizeof csv, "%s/t.csv", dir);
	snprintf(wav, sizeof wav, "%s/t.wav", dir);
	csv_checks(csv);
	wav_checks(wav);
	rmdir(dir);
	return unit_done();
}
