/*
 * The text reader through the library: values come back exactly in any
 * block size, gating restarts at the right row, statistics match sums
 * computed here, and the time column gives the rate.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "rail.h"
#include "recording.h"
#include "unit.h"

int
main(void)
{
	char path[] = "/tmp/test_recordingXXXXXX";
	rail_recording_opts o;
	rail_recording *r;
	rail_channel_stats st;
	double a[1000], b[1000], buf[2][64], *chan[2] = { buf[0], buf[1] };
	double mean, var;
	int fd, i, n = 1000, same = 1, ch2 = 2;
	long got, at;
	FILE *f;

	rail_recording_opts_init(&o);
	if ((fd = mkstemp(path)) < 0 || (f = fdopen(fd, "w")) == NULL)
		return 1;
	fprintf(f, "# made by test_recording\nTime [s]; a; b\n");
	for (i = 0; i < n; i++) {
		a[i] = sin(i * 0.37) * 3 + 1;
		b[i] = (double)(i % 13) - 6;
		fprintf(f, "%.17g; %.17g; %.17g\n", i / 250.0, a[i], b[i]);
	}
	fclose(f);
	r = rail_recording_open(path, &o);
	CHECK(r != NULL, "open a semicolon table with a header (%s)",
	    r ? "" : rail_error());
	if (r == NULL)
		return unit_done();
	CHECK(rail_recording_channels(r) == 2, "two channels besides the time");
	CHECK(fabs(rail_recording_rate(r) - 250) < 1e-9,
	    "rate 250 Hz from the time column: %.17g", rail_recording_rate(r));
	for (at = 0, i = 1; (got = rail_recording_read(r, chan, (size_t)(i % 64) + 1)) > 0;
	    at += got, i += 7)
		for (long k = 0; k < got; k++)
			same &= buf[0][k] == a[at + k] && buf[1][k] == b[at + k];
	CHECK(same && at == n, "every value back exactly (%ld rows)", at);
	rail_recording_stats(r, 0, &st);
	for (mean = 0, i = 0; i < n; i++)
		mean += a[i];
	mean /= n;
	for (var = 0, i = 0; i < n; i++)
		var += (a[i] - mean) * (a[i] - mean);
	CHECK_CLOSE(st.mean, mean, 1e-12, 1, "mean of channel 1");
	CHECK_CLOSE(st.std, sqrt(var / n), 1e-12, 0, "standard deviation");
	CHECK(!st.clip_max && !st.clip_min && !rail_recording_full_scale(r),
	    "text has no full scale");
	CHECK(rail_recording_select(r, &ch2, 1, NULL, 0) == 0 &&
	    rail_recording_gate(r, 100, 110) == 0, "select channel 2, gate 100-110");
	got = rail_recording_read(r, chan, 64);
	CHECK(got == 10 && buf[0][0] == b[100] && buf[0][9] == b[109] &&
	    rail_recording_read(r, chan, 64) == 0, "the gate's ten rows, then the end");
	CHECK(rail_recording_position(r) == 110, "position after the gate");
	rail_recording_close(r);
	unlink(path);
	return unit_done();
}
