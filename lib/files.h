/*
 * Files as the tools meet them: a new output written beside its final
 * name, and whether a path is a store.  Not installed.
 */
#ifndef RAIL_FILES_H
#define RAIL_FILES_H

#include <stddef.h>

/*
 * A new empty file next to path (same folder, so that rename is atomic),
 * created with mkstemp (O_EXCL: no name another user could guess and
 * place first) and given the mode a new file would get; its name into tmp
 * (size bytes).  0, or -1 with a message.
 */
int rail_tmp_create(const char *path, char *tmp, size_t size);

/* Is path an HDF5 file (a store: its signature at offset 0)?  "-" and a
 * file that cannot be read are not. */
int rail_is_store(const char *path);

#endif
