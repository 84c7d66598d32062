/* Output files beside their final name; stores told from streams
 * (files.h). */
#include "files.h"

#include <sys/stat.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"

int
rail_tmp_create(const char *path, char *tmp, size_t size)
{
	const char *slash = strrchr(path, '/');
	mode_t um;
	int fd, len;

	if (slash != NULL)
		len = snprintf(tmp, size, "%.*s/.%s.XXXXXX",
		    (int)(slash - path), path, slash + 1);
	else
		len = snprintf(tmp, size, ".%s.XXXXXX", path);
	if (len < 0 || (size_t)len >= size)
		return rail_fail("file name too long");
	if ((fd = mkstemp(tmp)) < 0)
		return rail_fail("%s", strerror(errno));
	um = umask(0);
	umask(um);
	if (fchmod(fd, 0666 & ~um) != 0 || close(fd) != 0) {
		rail_fail("%s", strerror(errno));
		unlink(tmp);
		return -1;
	}
	return 0;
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
