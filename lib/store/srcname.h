/*
 * The record names of a run's sources (SPEC §6: a stream's record names
 * are unique per source; rail-store(5), Names): the stem before each
 * channel, and the sources that are one file under two names.  Pure
 * functions of the paths and the file system, no HDF5.  Not installed.
 */
#ifndef RAIL_SRCNAME_H
#define RAIL_SRCNAME_H

#include <stddef.h>

/*
 * The stem of source path ("-": "stdin"): its file name without the
 * extension, escaped as the store escapes names and cut to size bytes
 * with its NUL, before an escape, never inside one.  -1 out of memory.
 */
int rail_source_stem(const char *path, char *buf, size_t size);

/*
 * The stem of each of the n sources paths[]: rail_source_stem, unless
 * another of them has that stem; then both are named by their path, as
 * the store names a source from the current directory
 * (rail_store_path_name), "a/run" and "b/run".  A source whose stem is
 * still another's (run.wav and run.flac side by side) gets NULL, and in
 * (*why)[i] the path of the source that has it, unless stored: a store
 * names the records and refuses such a pair itself.  Both arrays
 * allocated, n entries each allocated or NULL; NULL with a message.
 */
char **rail_source_stems(char *const *paths, size_t n, int stored,
    char ***why);

/*
 * For each of the n sources, the index of the first source before it that
 * is the same regular file (a symbolic or hard link to it, ./run.wav
 * beside run.wav), or -1: one recording read under two names would be two
 * records of one pass-by.  Allocated; NULL with a message.
 */
int *rail_same_files(char *const *paths, size_t n);

/* Free the n entries of v and v. */
void rail_source_stems_free(char **v, size_t n);

#endif
