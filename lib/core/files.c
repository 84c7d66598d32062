/* Stores told from streams (files.h). */
#include "files.h"

#include <sys/stat.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"

int
rail_is_store(const char *path)
{
	static const unsigned char sig[8] = { 0x89, 'H', 'D', 'F', '\r', '\n',
	    0x1a, '\n' };
	unsigned char buf[8];
	struct stat st;
	FILE *f;
	size_t n;

	/* Only a regular file can be a store: reading a pipe's or a FIFO's
	 * first bytes to look would take them from the stream. */
	if (strcmp(path, "-") == 0 || stat(path, &st) != 0 ||
	    !S_ISREG(st.st_mode) || (f = fopen(path, "rb")) == NULL)
		return 0;
	n = fread(buf, 1, sizeof buf, f);
	fclose(f);
	return n == sizeof buf && memcmp(buf, sig, sizeof sig) == 0;
}
