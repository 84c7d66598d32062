/*
 * rail_text_open when memory runs out: each allocation of an open of a
 * table with a preamble, a header, a units row and a time column fails in
 * turn (the allocator wrapped at link time: -Wl,--wrap), and each open
 * must then fail with a message, its file closed, nothing freed twice or
 * read through a null pointer (a sanitizer build also sees leaks).  The
 * open that frees the header's names after its units array could not be
 * had read the missing array (a crash before the stages of issue 24).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"
#include "recording.h"
#include "textread.h"
#include "oom.h"
#include "unit.h"


/* Open path with allocation k failing: 1 opened, 0 failed with a
 * message, -1 failed without one. */
static int
open_failing(const char *path, long k)
{
	rail_recording_opts o = { 0 };
	rail_text *t;
	FILE *f;

	if ((f = fopen(path, "r")) == NULL)
		return -1;
	rail_error_clear();
	count = 0;
	fail_at = k;
	armed = 1;
	t = rail_text_open(f, &o);
	armed = 0;
	if (t != NULL) {
		rail_text_close(t);
		return 1;
	}
	return *rail_error() != '\0' ? 0 : -1;
}

int
main(void)
{
	char path[] = "/tmp/text_oom_XXXXXX";
	long k, n, bad = 0, opened = 0;
	FILE *f;
	int fd, r;

	if ((fd = mkstemp(path)) < 0 || (f = fdopen(fd, "w")) == NULL) {
		CHECK(0, "a temporary file");
		return unit_done();
	}
	/* A logger's export: two preamble lines, a header, a units row. */
	fputs("Sample rate: 1000 Hz\r\nChannels: 2\r\n\r\n"
	    "Time;acc_x;acc_y\r\ns;g;g\r\n", f);
	for (k = 0; k < 64; k++)
		fprintf(f, "%ld,%03ld;0,%ld;-0,%ld\r\n", k / 1000, k % 1000,
		    k % 7, k % 5);
	fclose(f);
	r = open_failing(path, 0);
	n = count;
	CHECK(r == 1 && n > 10, "the table opens when no allocation fails "
	    "(%ld allocations)", n);
	for (k = 1; k <= n; k++) {
		r = open_failing(path, k);
		if (r == 1)
			opened++;
		else if (r < 0) {
			bad++;
			printf("# allocation %ld: failed without a message\n", k);
		}
	}
	CHECK(bad == 0 && opened == 0, "each of the %ld allocations failing "
	    "fails the open with a message (%ld opened anyway, %ld without "
	    "a message)", n, opened, bad);
	unlink(path);
	return unit_done();
}
