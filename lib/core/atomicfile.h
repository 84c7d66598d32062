/*
 * A file replaced whole (private to librail and its tools, not
 * installed): written under a temporary name in its own folder, flushed
 * when asked, and renamed over its final name, so that a reader sees the
 * old file or the new one, never a part (rename(2) is atomic within a
 * file system).  The store (rail-store(5)), railplot's pictures and
 * railreport's -o use it.
 */
#ifndef RAIL_ATOMICFILE_H
#define RAIL_ATOMICFILE_H

#include <stddef.h>

/* rail_file_commit: flush the file's data, and the folder's entry after
 * the rename, to the disk (fsync(2)); without it a power cut may lose
 * what a kill cannot (the store flushes its files as a group instead). */
#define RAIL_FILE_SYNC 1

/*
 * A new empty file beside path (same folder, so that the rename is
 * atomic), named .BASE.XXXXXX, its name into tmp (size bytes); created
 * 0666 with O_EXCL, so that the kernel applies the process's umask (which
 * the library neither reads nor changes).  When path is a device, a
 * FIFO or what /dev/stdout, /dev/fd/N or /proc/self/fd/N lead to, which a
 * rename would replace by a regular file, the new file is made in TMPDIR
 * (or /tmp) instead and rail_file_commit writes it into path; when path
 * is a symbolic link to a regular file, the new file goes beside that file
 * and replaces it, and the link stays.  0, or -1 with a message.
 */
int rail_file_tmp_beside(const char *path, char *tmp, size_t size);
/*
 * fsync(2) of the file or (dir) folder path; a folder on a file system
 * that refuses it is fine (the rename still holds).  0, or -1 with a
 * message naming path.
 */
int rail_file_fsync(const char *path, int dir);
/*
 * The finished file tmp renamed over path (flags: RAIL_FILE_SYNC), or
 * for a device or FIFO written into it and removed.  On failure tmp is
 * left for the caller to remove; the message is the
 * system's (strerror), for the caller to prefix.
 */
int rail_file_commit(const char *tmp, const char *path, int flags);

#endif
