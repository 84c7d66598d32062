/*
 * Text tables as loggers export them: CSV, TSV, ';' with decimal commas,
 * blank-separated columns; a preamble of instrument lines before the
 * header ("Abtastrate:";"10000 Hz", "Abtastzeit: 0,1 ms", "Einheit:
 * m/s²"), quoted names with units in brackets ("Zeit [s]"), a units row
 * under the header (s,g,g), a time column in s, ms, us or ns or as ISO
 * 8601 time stamps, LF, CRLF or CR line ends; LabVIEW .lvm, LMS Test.Lab
 * and imc FAMOS ASCII exports among them.  The layout is detected from the
 * first lines (see rail_text_open); the caller's options override what
 * detection cannot decide.  Rows are read one at a time, in constant
 * memory; a bad or empty cell costs its own channel only (it reads as NaN
 * and the first one of each channel is kept with its line), a bad time
 * cell or a gap in the time column ends the reading.
 */
#ifndef RAIL_TEXTREAD_H
#define RAIL_TEXTREAD_H

#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "recording.h"

typedef struct rail_text rail_text;

/* Cells of a line at most (a longer line is refused, with its line). */
#define RAIL_TEXT_MAX_COLS 4096

/* Lines looked at to detect the layout (preamble, header, units row and
 * the first data rows); a longer preamble needs --skip. */
#define RAIL_TEXT_SNIFF_LINES 400

/*
 * Detect the layout of the table in f (which the handle then owns, also
 * on failure) and position it at the first data row.  With a time column,
 * its rate is measured over the first rows (RAIL_TIME_SCAN_* in
 * recording.h) and every later step is checked against it.  NULL with a
 * message.
 */
rail_text *rail_text_open(FILE *f, const rail_recording_opts *o);
void rail_text_close(rail_text *t);

int rail_text_channels(const rail_text *t);
/* The rate of the time column, else of the preamble, else 0. */
double rail_text_rate(const rail_text *t);
/* Channel ch's (1-based) name and unit from the header or units row, as
 * written there (quotes and the brackets around the unit removed), or
 * NULL. */
const char *rail_text_name(const rail_text *t, int ch);
const char *rail_text_unit(const rail_text *t, int ch);
/* "text (semicolon-separated, decimal comma, header, time column)". */
const char *rail_text_format(const rail_text *t);
/* What was detected, in one line, when the table is not plain (a
 * preamble, a units row, ';' with decimal commas, a time unit other than
 * s, ISO time stamps, a rate from the preamble); else NULL. */
const char *rail_text_note(const rail_text *t);
/* What the reader suspects and the caller should say, or NULL: a first
 * column that is a ramp of constant step, read as a channel ("column 1,
 * read as channel 1, is a ramp of constant step 1 (a sample counter, or
 * a time column: --time-column 1)").  With --rate and a step of 1/rate it is the time
 * column instead (in s, ms, us or ns), said in the note. */
const char *rail_text_warning(const rail_text *t);
/* The first time stamp of an ISO 8601 time column ("2024-05-14T10:35:00"),
 * or NULL. */
const char *rail_text_origin(const rail_text *t);

/*
 * The next data row: the channels' values into out[0..channels-1] (a bad
 * or empty cell as NaN); 1, 0 at the end, or -1 with a message (a row
 * with too few or too many cells, a bad time cell, a gap).
 */
int rail_text_next(rail_text *t, double *out);
/* Back to the first data row; bad cells are then noted from row `from`
 * (0-based) on. */
int rail_text_rewind(rail_text *t, int64_t from);
/* The first bad cell of channel ch (1-based) noted since the rewind:
 * "line 12, column 3: 'x' is not a number", its row in *row; or NULL. */
const char *rail_text_bad(const rail_text *t, int ch, int64_t *row);
/* Bytes consumed (for progress), or -1. */
off_t rail_text_offset(const rail_text *t);

/* A copy of s in UTF-8: as it is, or read as Latin-1 when it is not UTF-8
 * (NULL when out of memory). */
char *rail_text_to_utf8(const char *s);

/*
 * An ISO 8601 date and time "YYYY-MM-DD[T ]hh:mm[:ss[.frac]]" with an
 * optional "Z" or "+hh:mm"/"-hh:mm" (then converted to UTC): the days
 * since 1970-01-01 into *days, the seconds of the day into *sod and the
 * number of decimals of the seconds into *decimals.  0, or -1 (no
 * message: callers say what the cell was).
 */
int rail_iso_time(const char *s, long *days, double *sod, int *decimals);

#endif
