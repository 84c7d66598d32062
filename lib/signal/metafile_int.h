/*
 * Meta-files inside the library: the table (metafile.c) and the matching
 * of its rows to recordings (metafile_match.c).  Not installed.
 */
#ifndef RAIL_METAFILE_INT_H
#define RAIL_METAFILE_INT_H

#include <stddef.h>

#include "metafile.h"

/* A row's file cell as it is compared: composed (NFC), without "./". */
struct mf_rowname {
	char *name;
	const char *base;	/* its last component, in name */
	char *real;		/* realpath of the cell as written, once asked */
	int resolved;
};

/* The path asked about last, with what is known of it (one at a time:
 * the records of one recording come one after another). */
struct mf_path {
	char *path;		/* as given */
	char *name;		/* composed, without "./" */
	const char *base;	/* its last component, in name */
	char *stem;		/* base without its extension */
	char *real, *real_nfc;	/* its realpath, and that composed */
	int resolved;
	char *cwd;		/* the current folder, once asked */
	int cwd_done;
};

/* The rows in the order of their names, and of their realpaths (those
 * that have one, made when first needed). */
struct mf_index {
	size_t *byname, nbyname;
	size_t *byreal, nbyreal;
	int real_done;
};

struct rail_metafile {
	size_t ncols, nrows, nkeys;
	int fcol, scol;		/* file and start columns (scol -1: none) */
	int *keycol;		/* the column of each key */
	char **key, **hunit;	/* per column: key and header unit */
	char ***cell;		/* cell[row][col], NULL when empty */
	long *line;
	double *speed;
	unsigned char *seen;	/* per row: 1 its file was read, 2 it matched */
	/* Matching (metafile_match.c); written through a const table too. */
	struct mf_rowname *rn;
	struct mf_index *ix;
	struct mf_path *last;
	unsigned char *given;	/* per row: names a recording bound */
};

/* The rows' names and the index of their base names; -1 with a message. */
int rail_metafile_index(rail_metafile *m);
void rail_metafile_unindex(rail_metafile *m);

#endif
