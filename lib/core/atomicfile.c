/*
 * Write-temporary, flush, rename: a file replaced whole (atomicfile.h).
 */
#include "atomicfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"

int
rail_file_tmp_beside(const char *path, char *tmp, size_t size)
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
rail_file_fsync(const char *path, int dir)
{
	int fd = open(path, O_RDONLY | (dir ? O_DIRECTORY : 0) | O_CLOEXEC);
	int rc;

	if (fd < 0)
		return rail_fail("%s: %s", path, strerror(errno));
	rc = fsync(fd);
	/* Some file systems refuse fsync on folders; the rename still holds. */
	if (rc < 0 && !(dir && (errno == EINVAL || errno == EBADF))) {
		rail_fail("%s: fsync: %s", path, strerror(errno));
		close(fd);
		return -1;
	}
	close(fd);
	return 0;
}

int
rail_file_commit(const char *tmp, const char *path, int flags)
{
	const char *slash;
	char *dir;

	if ((flags & RAIL_FILE_SYNC) && rail_file_fsync(tmp, 0) < 0)
		return -1;
	if (rename(tmp, path) != 0)
		return rail_fail("%s", strerror(errno));
	if (!(flags & RAIL_FILE_SYNC))
		return 0;
	/* The new entry in the folder: the folder's own flush. */
	slash = strrchr(path, '/');
	if (slash == NULL)
		dir = rail_strdup(".");
	else if (slash == path)
		dir = rail_strdup("/");
	else if ((dir = rail_malloc((size_t)(slash - path) + 1)) != NULL) {
		memcpy(dir, path, (size_t)(slash - path));
		dir[slash - path] = '\0';
	}
	if (dir == NULL)
		return -1;
	if (rail_file_fsync(dir, 1) < 0) {
		free(dir);
		return -1;
	}
	free(dir);
	return 0;
}
