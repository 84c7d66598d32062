/*
 * store_sync.c: the disk commit, below everything else of the store.  The
 * writers mark the folders they wrote in (rail_store_mark_dirty); the
 * commit flushes them with one syncfs(2) per file system, when the oldest
 * unflushed write is due (rail_store_disk_sync_due, after each record or
 * group) and when a tool ends (rail_store_sync, store_queue.c, which
 * stores the queued group first).  It calls nothing of the store above it.
 */
#define _GNU_SOURCE		/* syncfs(2) */
#include "store.h"
#include "store_int.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "finish.h"

/*
 * The group commit.  A kill (even -9) cannot undo a rename(2): the page
 * cache belongs to the kernel, so a record renamed into place survives its
 * writer at once.  Only a power cut or a crash of the system needs the
 * data on the disk, and an fsync costs milliseconds (a journal commit and
 * a cache flush) where writing a record costs a fraction of one.  So the
 * files of one process's stores are flushed together, by one syncfs(2) per
 * file system: at rail_store_sync (the tools call it before they exit) and
 * whenever the oldest unflushed write is RAIL_STORE_COMMIT_S old.
 */
#define RAIL_STORE_COMMIT_S 1.0

static struct strv dirty;	/* store folders with unflushed writes */
static double dirty_since;
static int dirty_unlisted;	/* a folder that could not be listed */

double
rail_store_mono_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void
rail_store_mark_dirty(const char *dir)
{
	/* The tool's end flushes what is marked (cli_finish). */
	rail_at_finish(rail_store_disk_sync);
	if (dirty.n == 0)
		dirty_since = rail_store_mono_now();
	if (!rail_store_strv_has(&dirty, dir) && rail_store_strv_add(&dirty,
	    dir) < 0) {
		rail_error_clear();
		dirty_unlisted = 1;	/* rail_store_disk_sync syncs all */
	}
}

/* A failed flush to disk that no caller could report (a group whose
 * every record failed otherwise): the next rail_store_disk_sync returns
 * it. */
static char *sync_kept;

void
rail_store_sync_keep(const char *msg)
{
	if (sync_kept == NULL && (sync_kept = rail_strdup(msg)) == NULL)
		rail_error_clear();
}

int
rail_store_disk_sync(void)
{
	size_t i;
	int rc = 0, fd;

	for (i = 0; i < dirty.n; i++) {
		fd = open(dirty.v[i], O_RDONLY | O_DIRECTORY | O_CLOEXEC);
		if (fd < 0 && errno == ENOENT)
			continue;	/* removed since: nothing to keep */
		if (fd < 0 || syncfs(fd) < 0) {
			if (rc == 0)
				rc = rail_fail("%s: cannot flush to disk: %s",
				    dirty.v[i], strerror(errno));
		}
		if (fd >= 0)
			close(fd);
	}
	rail_store_strv_free(&dirty);
	if (dirty_unlisted) {
		sync();
		dirty_unlisted = 0;
	}
	if (rc == 0 && sync_kept != NULL)
		rc = rail_fail("%s", sync_kept);
	free(sync_kept);
	sync_kept = NULL;
	return rc;
}

/* After a write: flush when the group's oldest write is old enough. */
int
rail_store_disk_sync_due(void)
{
	if ((dirty.n > 0 || dirty_unlisted) &&
	    rail_store_mono_now() - dirty_since >= RAIL_STORE_COMMIT_S)
		return rail_store_disk_sync();
	return 0;
}
