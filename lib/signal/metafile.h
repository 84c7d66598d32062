/*
 * Meta-files: a campaign's log of its recordings, one row each (or one per
 * train of a continuous recording), as a CSV/TSV table with a header:
 *
 *     file,start,speed [km/h],train
 *     runs/run07.wav,,60,ICE 3
 *     wayside.wav,2024-05-14T10:35:12,80,RE 7
 *
 * A column "file" (any case), else the first column, names the recording:
 * its path as given, relative to the current folder, or its base name
 * (with or without the extension).  An optional column "start" gives a
 * pass-by's start, in seconds from the start of the recording (a unit in
 * the header or the cell: "start [min]", "90 s") or as an ISO 8601 time;
 * a row then matches the record whose span [start_s, end_s] contains it.
 * Every other column is a metadata key (blanks become '_'), its cells the
 * values, with the header's unit ("speed [km/h]") appended to a cell that
 * has none; an empty cell sets nothing.  The speed column ("speed",
 * "Geschwindigkeit", "vitesse", "v [km/h]", "speed_kmh", ...) becomes
 * the key "speed"; a speed must carry a unit, in the header or the cell.
 * A column may not be a key the tools write themselves
 * (rail_stream_own_key), and no value may make a stream line longer than
 * RAIL_STREAM_MAX_LINE; at most RAIL_METAFILE_MAX_COLUMNS columns.
 */
#ifndef RAIL_METAFILE_H
#define RAIL_METAFILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rail_metafile rail_metafile;

/* As many columns as a text table may have. */
#define RAIL_METAFILE_MAX_COLUMNS 4096

/* Read the table at path; NULL with a message ("line 3: ..."). */
rail_metafile *rail_metafile_load(const char *path);
/* The same, the speed in the column named speed_col (its header without
 * the unit, any case) when not NULL, rather than the one recognised. */
rail_metafile *rail_metafile_open(const char *path, const char *speed_col);
void rail_metafile_free(rail_metafile *m);

size_t rail_metafile_rows(const rail_metafile *m);
/* The metadata keys (the columns besides file and start). */
size_t rail_metafile_nkeys(const rail_metafile *m);
const char *rail_metafile_key(const rail_metafile *m, size_t k);
/* Row i's value of key k, with the header's unit; NULL when empty. */
const char *rail_metafile_value(const rail_metafile *m, size_t i, size_t k);
/* Row i's speed in m/s, 0 when it has none. */
double rail_metafile_speed(const rail_metafile *m, size_t i);
/* Row i's file cell, as written. */
const char *rail_metafile_file(const rail_metafile *m, size_t i);
/* The line of row i in the file. */
long rail_metafile_line(const rail_metafile *m, size_t i);
/*
 * Whether row i names the recording at path (see above).  Names are
 * compared composed (Unicode NFC, rail_utf8_nfc): a row typed "Brücke"
 * names a file whose name macOS wrote decomposed.
 */
int rail_metafile_names(const rail_metafile *m, size_t i, const char *path);
/*
 * The recordings of a run (n paths): -1 with a message when a row names
 * two of them ("line 3 names both a/run.wav and b/run.wav"), else 0; then
 * rail_metafile_given tells whether row i names one of them.  Each path
 * and each row is resolved once (realpath), and a path is compared only
 * with the rows its name, base name, stem or realpath finds.
 */
int rail_metafile_bind(rail_metafile *m, char *const *paths, size_t n);
int rail_metafile_given(const rail_metafile *m, size_t i);

/*
 * The row for the record of recording path spanning [start_s, end_s] s
 * (origin: the ISO time of the recording's first sample, or NULL): among
 * the rows that name it, the one whose start lies in the span, else the
 * one without a start.  1 and *row, 0 when there is none, -1 with a
 * message when two rows do.
 */
int rail_metafile_match(rail_metafile *m, const char *path,
    double start_s, double end_s, const char *origin, size_t *row);
/*
 * For a record rail_metafile_match found no row for: how many rows name
 * recording path with a start (none of them in the record's span), and
 * of them *unplaced, those whose ISO start the origin cannot place (no
 * origin).  -1 with a message.
 */
long rail_metafile_timed(rail_metafile *m, const char *path,
    const char *origin, long *unplaced);
/*
 * Whether row i has a start and names a recording matched since (by
 * rail_metafile_match) but never matched a record: a pass-by not found.
 */
int rail_metafile_missed(const rail_metafile *m, size_t i);

#ifdef __cplusplus
}
#endif

#endif
