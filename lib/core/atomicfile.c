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
#include <sys/stat.h>
#include <unistd.h>

#include "rail.h"

/*
 * A target that is written into, not renamed over: a device (/dev/null),
 * a FIFO, a terminal, and whatever /dev/stdout, /dev/fd/N or
 * /proc/self/fd/N lead to (a pipe, or the file the shell opened for a
 * redirection).  A rename over it would put a regular file in its place
 * (run as root, -o /dev/null replaced the system's /dev/null; -o
 * /dev/stdout the link /dev/stdout) and the reader would never see it.
 */
static int
special(const char *path)
{
	struct stat st, lst;

	if (stat(path, &st) != 0 || S_ISDIR(st.st_mode))
		return 0;
	if (!S_ISREG(st.st_mode))
		return 1;
	return lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode) &&
	    (strncmp(path, "/dev/", 5) == 0 || strncmp(path, "/proc/", 6) == 0);
}

/*
 * The name the new file is renamed to: path, or for a symbolic link to a
 * regular file the file it leads to, so that the link stays a link (as
 * an editor saving through a link does).  Allocated; NULL with a message.
 */
static char *
final_path(const char *path)
{
	struct stat lst;
	char *real;

	if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode) &&
	    (real = realpath(path, NULL)) != NULL)
		return real;
	return rail_strdup(path);
}

/* Beside a device the folder is /dev: the file waits in TMPDIR. */
static int
tmp_in_tmpdir(char *tmp, size_t size)
{
	const char *tmpdir = getenv("TMPDIR");
	int fd, len;

	if (tmpdir == NULL || *tmpdir != '/')
		tmpdir = "/tmp";
	len = snprintf(tmp, size, "%s/.rail.XXXXXX", tmpdir);
	if (len < 0 || (size_t)len >= size)
		return rail_fail("file name too long");
	if ((fd = mkstemp(tmp)) < 0)
		return rail_fail("%s: %s", tmpdir, strerror(errno));
	if (close(fd) != 0) {
		rail_fail("%s", strerror(errno));
		unlink(tmp);
		return -1;
	}
	return 0;
}

static int tmp_beside(const char *path, char *tmp, size_t size);

int
rail_file_tmp_beside(const char *path, char *tmp, size_t size)
{
	char *final;
	int rc;

	if (special(path))
		return tmp_in_tmpdir(tmp, size);
	if ((final = final_path(path)) == NULL)
		return -1;
	rc = tmp_beside(final, tmp, size);
	free(final);
	return rc;
}

static int
tmp_beside(const char *path, char *tmp, size_t size)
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

static int commit(const char *tmp, const char *path, int flags);

/* tmp's bytes written into the special file path, then tmp removed. */
static int
copy_into(const char *tmp, const char *path)
{
	char buf[65536];
	ssize_t n, w, off;
	int in, out, rc = 0;

	if ((in = open(tmp, O_RDONLY | O_CLOEXEC)) < 0)
		return rail_fail("%s", strerror(errno));
	if ((out = open(path, O_WRONLY | O_TRUNC | O_CLOEXEC)) < 0) {
		rail_fail("%s", strerror(errno));
		close(in);
		return -1;
	}
	while (rc == 0 && (n = read(in, buf, sizeof buf)) != 0) {
		if (n < 0) {
			if (errno != EINTR)
				rc = rail_fail("%s", strerror(errno));
			continue;
		}
		for (off = 0; rc == 0 && off < n; off += w)
			if ((w = write(out, buf + off, (size_t)(n - off))) < 0) {
				if (errno != EINTR)
					rc = rail_fail("%s", strerror(errno));
				w = 0;
			}
	}
	close(in);
	if (close(out) != 0 && rc == 0)
		rc = rail_fail("%s", strerror(errno));
	if (rc == 0)
		unlink(tmp);
	return rc;
}

int
rail_file_commit(const char *tmp, const char *path, int flags)
{
	char *final;
	int rc;

	if (special(path))
		return copy_into(tmp, path);
	if ((final = final_path(path)) == NULL)
		return -1;
	rc = commit(tmp, final, flags);
	free(final);
	return rc;
}

static int
commit(const char *tmp, const char *path, int flags)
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
