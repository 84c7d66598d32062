/*
 * The recording reader (lib/signal/recording.c) on arbitrary files.  fuzz_text
 * (this file) maps control bytes to separators so that every input is
 * text (CSV, TSV, whitespace): railtools' own parser.  fuzz_sound (the
 * same code with FUZZ_SOUND) passes the bytes as they are, to whatever
 * libsndfile opens (through lib/signal/sndio.c, which masks the LIST chunks
 * libsndfile 1.2 loops on, its issue #1118); tests/fuzz/run leaves it
 * out unless named.
 * The first byte picks the options (--rate or not, a time column); the
 * rest is the file.  Opened
 * recordings must have a positive finite rate and channels; every sample
 * delivered must be finite (NaN/Inf are errors); reading stops; and after
 * rewinding (rail_recording_gate) the same samples come again (except
 * from MPEG, whose decoder does not seek exactly).
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "rail.h"
#include "recording.h"

#define BLOCK 512
#define MAXCH 8
/* Samples compared across the rewind (the rest only counted). */
#define KEEP 65536

static int64_t
read_all(rail_recording *r, size_t nch, double *keep, size_t *nkeep,
    int *failed)
{
	static double buf[MAXCH][BLOCK];
	double *chan[MAXCH];
	int64_t total = 0, pos0 = rail_recording_position(r);
	size_t j;
	long n;
	int i;

	for (j = 0; j < nch; j++)
		chan[j] = buf[j];
	*nkeep = 0;
	*failed = 0;
	for (;;) {
		n = rail_recording_read(r, chan, BLOCK);
		if (n < 0) {
			FUZZ_ASSERT(rail_error()[0] != '\0', "read failed silently");
			*failed = 1;
			break;
		}
		FUZZ_ASSERT((size_t)n <= BLOCK, "read %ld > %d", n, BLOCK);
		if (n == 0)
			break;
		for (i = 0; i < n; i++)
			for (j = 0; j < nch; j++) {
				FUZZ_ASSERT(isfinite(buf[j][i]), "sample %lld of "
				    "channel %zu is %g", (long long)(total + i), j,
				    buf[j][i]);
				if (*nkeep < KEEP)
					keep[(*nkeep)++] = buf[j][i];
			}
		total += n;
		FUZZ_ASSERT(rail_recording_position(r) == pos0 + total,
		    "position %lld after %lld frames",
		    (long long)rail_recording_position(r), (long long)total);
	}
	return total;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static double keep1[KEEP], keep2[KEEP];
	rail_recording_opts o;
	rail_recording *r;
	const char *path;
	size_t nch, n1, n2;
	int64_t t1, t2, frames;
	int f1, f2;

	if (size < 1 || size > (1 << 20))
		return 0;
	rail_recording_opts_init(&o);
	if (data[0] & 1)
		o.rate = 1000;
	if (data[0] & 2)
		o.time_column = 1 + (data[0] >> 2) % 3;
#ifdef FUZZ_SOUND
	path = fuzz_file(data + 1, size - 1);
#else
	{
		static const char sep[] = ",\t\n ;\r";
		static uint8_t text[1 << 20];
		size_t i;

		for (i = 1; i < size; i++)
			text[i - 1] = data[i] < 0x20 && data[i] != '\t' &&
			    data[i] != '\n' && data[i] != '\r' ?
			    (uint8_t)sep[data[i] % 6] : data[i];
		path = fuzz_file(text, size - 1);
	}
#endif
	if ((r = rail_recording_open(path, &o)) == NULL) {
		FUZZ_ASSERT(rail_error()[0] != '\0', "open failed silently");
		return 0;
	}
	FUZZ_ASSERT(rail_recording_channels(r) >= 1, "no channels");
	FUZZ_ASSERT(isfinite(rail_recording_rate(r)) &&
	    rail_recording_rate(r) > 0, "rate %g", rail_recording_rate(r));
	FUZZ_ASSERT(rail_recording_format(r) != NULL, "no format");
	if (rail_recording_channels(r) > MAXCH ||
	    rail_recording_select(r, NULL, 0, NULL, 0) < 0) {
		rail_recording_close(r);
		return 0;
	}
	nch = rail_recording_nselected(r);
	FUZZ_ASSERT(nch == (size_t)rail_recording_channels(r), "selected %zu",
	    nch);
	frames = rail_recording_frames(r);
	t1 = read_all(r, nch, keep1, &n1, &f1);
	if (!f1 && frames >= 0 && rail_recording_full_scale(r))
		FUZZ_ASSERT(t1 <= frames, "%lld frames read of %lld",
		    (long long)t1, (long long)frames);
	/* libsndfile's MPEG decoder (libmpg123) does not seek exactly: a
	 * second reading of a damaged MPEG stream may differ. */
	if (!f1 && strstr(rail_recording_format(r), "MPEG") == NULL &&
	    rail_recording_gate(r, 0, -1) == 0) {
		t2 = read_all(r, nch, keep2, &n2, &f2);
		FUZZ_ASSERT(!f2 && t2 == t1 && n2 == n1 &&
		    memcmp(keep1, keep2, n1 * sizeof *keep1) == 0,
		    "a second reading differs (%lld, %lld frames)",
		    (long long)t1, (long long)t2);
	}
	rail_recording_close(r);
	return 0;
}
