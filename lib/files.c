/* Output files beside their final name; stores told from streams
 * (files.h). */
#include "files.h"

#include <sys/stat.h>
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"

/* A new empty file next to path (same folder, so that rename is atomic),
 * with the mode a new file would get: created 0666 with O_EXCL, the kernel
 * applies the process's umask (which the library neither reads nor
 * changes). */
int
rail_tmp_create(const char *path, char *tmp, size_t size)
{
	static atomic_ulong seq;
	const char *slash = strrchr(path, '/');
	int fd, len, tries;

	for (tries = 0; tries < 100; tries++) {
		unsigned long tag = (unsigned long)getpid() * 1000003UL ^
		    (atomic_fetch_add(&seq, 1) + 1) * 2654435761UL ^
		    (unsigned long)tries;

		if (slash != NULL)
			len = snprintf(tmp, size, "%.*s/.%s.%06lx",
			    (int)(slash - path), path, slash + 1, tag & 0xffffff);
		else
			len = snprintf(tmp, size, ".%s.%06lx", path,
			    tag & 0xffffff);
		if (len < 0 || (size_t)len >= size)
			return rail_fail("file name too long");
		fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd >= 0) {
			if (close(fd) != 0) {
				rail_fail("%s", strerror(errno));
				unlink(tmp);
				return -1;
			}
			return 0;
		}
		if (errno != EEXIST)
			return rail_fail("%s", strerror(errno));
	}
	return rail_fail("cannot make a temporary file next to it");
}

int
rail_is_store(const char *path)
{
	static const unsigned char sig[8] = { 0x89, 'H', 'D', 'F', '\r', '\n',
	    0x1a, '\n' };
	unsigned char buf[8];
	FILE *f;
	size_t n;

	if (strcmp(path, "-") == 0 || (f = fopen(path, "rb")) == NULL)
		return 0;
	n = fread(buf, 1, sizeof buf, f);
	fclose(f);
	return n == sizeof buf && memcmp(buf, sig, sizeof sig) == 0;
}
