/*
 * Meta-files (see metafile.h).  The table is small (a row per recording
 * or train) and read whole.  Cells are split as RFC 4180 splits them
 * (double quotes around a cell that holds the delimiter, "" for a quote);
 * the delimiter is the header's tab, else ';', else ','.  In a table
 * separated by tabs or ';', a number with a decimal comma ("16,7 m/s")
 * is read with a point.
 */
#include "metafile.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "escape.h"
#include "quantity.h"
#include "rail.h"
#include "stream.h"
#include "textread.h"
#include "utf8.h"
#include "metafile_int.h"


/* Split s in place; quotes removed.  The count, or -1 with an unclosed
 * quote. */
static int
split_csv(char *s, char delim, char ***out, size_t *cap)
{
	size_t n = 0;
	char *p = s, *q, **f;

	for (;;) {
		if (n == *cap) {
			*cap = *cap ? 2 * *cap : 16;
			if ((f = rail_realloc(*out, *cap * sizeof *f)) == NULL)
				return -2;
			*out = f;
		}
		while (*p == ' ')
			p++;
		if (*p == '"') {
			(*out)[n++] = q = ++p;
			for (;;) {
				if (*p == '\0')
					return -1;
				if (*p == '"' && p[1] == '"') {
					*q++ = '"';
					p += 2;
				} else if (*p == '"') {
					p++;
					break;
				} else
					*q++ = *p++;
			}
			while (*p == ' ')
				p++;
			if (*p != delim && *p != '\0')
				return -1;
			*q = '\0';
			if (*p == '\0')
				return (int)n;
		} else {
			(*out)[n++] = p;
			while (*p != delim && *p != '\0')
				p++;
			for (q = p; q > (*out)[n - 1] && q[-1] == ' '; q--)
				;
			if (*p == '\0') {
				*q = '\0';
				return (int)n;
			}
			*q = '\0';
		}
		p++;
	}
}

/* "speed [km/h]" into the name "speed" and the unit "km/h" (in place). */
static char *
header_unit(char *h, char **unit)
{
	size_t n = strlen(h);
	char *b;

	*unit = NULL;
	if (n > 1 && (h[n - 1] == ']' || h[n - 1] == ')') &&
	    (b = strrchr(h, h[n - 1] == ']' ? '[' : '(')) != NULL && b > h) {
		h[n - 1] = '\0';
		*unit = b + 1;
		while (b > h && b[-1] == ' ')
			b--;
		*b = '\0';
	}
	return h;
}

/* Whether unit is one of speed ("km/h", "m/s"). */
static int
is_speed_unit(const char *unit)
{
	char q[64];
	double v;
	int ok;

	snprintf(q, sizeof q, "1 %s", unit);
	ok = rail_quantity_parse(q, "m/s", &v) == 0;
	rail_error_clear();
	return ok;
}

/*
 * The speed column however written: "Speed", "SPEED", "Geschwindigkeit",
 * "vitesse" (its unit in () or [] already split off), "v"
 * with a unit, "speed_kmh", "v_mps" become the key "speed" (*namep then
 * points to a constant), the suffix its unit when the header gives none.
 * 1 when it is one.
 */
static int
speed_key(char **namep, char **unit)
{
	char *name = *namep;
	static const char *const names[] = { "speed", "train_speed", "geschwindigkeit", "geschw.", "geschw",
		"zuggeschwindigkeit", "vitesse", "vitesse_du_train", "v", NULL };
	static const struct {
		const char *suffix, *unit;
	} sfx[] = { { "_kmh", "km/h" }, { "_km/h", "km/h" }, { "_mps", "m/s" },
		{ "_ms", "m/s" }, { "_m/s", "m/s" } };
	size_t i, k, n;
	int bare = *unit == NULL || **unit == '\0';

	for (i = 0; names[i] != NULL; i++) {
		n = strlen(names[i]);
		if (strncasecmp(name, names[i], n) != 0)
			continue;
		/* "v" alone says nothing without a speed's unit. */
		if (name[n] == '\0' && (n > 1 || (!bare && is_speed_unit(*unit)))) {
			*namep = (char *)"speed";
			return 1;
		}
		for (k = 0; k < sizeof sfx / sizeof sfx[0]; k++)
			if (strcasecmp(name + n, sfx[k].suffix) == 0 && bare) {
				*namep = (char *)"speed";
				*unit = (char *)sfx[k].unit;
				return 1;
			}
	}
	return 0;
}

static int
cmp_key(const void *a, const void *b)
{
	const char *const *x = a, *const *y = b;

	return strcmp(*x, *y);
}

/* Two columns of one key: sorted, O(n log n) for a header of any width. */
static int
check_twice(const rail_metafile *m, long lineno)
{
	const char **k;
	size_t i, n = 0;

	if ((k = rail_calloc(m->ncols + 1, sizeof *k)) == NULL)
		return -1;
	for (i = 0; i < m->ncols; i++)
		if (m->key[i] != NULL)
			k[n++] = m->key[i];
	qsort(k, n, sizeof *k, cmp_key);
	for (i = 1; i < n; i++)
		if (strcmp(k[i - 1], k[i]) == 0) {
			rail_fail("line %ld: column '%s' twice", lineno, k[i]);
			free(k);
			return -1;
		}
	free(k);
	return 0;
}

/*
 * The header's n cells: the file, start and speed columns, the keys with
 * their units.  speed_col: the speed column's name (without its unit,
 * any case), or NULL to recognise it by its name.
 */
static int
parse_header(rail_metafile *m, char **fld, size_t n, long lineno,
    const char *speed_col)
{
	char *name, *unit, *p, *given;
	const char *own;
	size_t j;
	int speed = -1, is_speed;

	if (n > RAIL_METAFILE_MAX_COLUMNS)
		return rail_fail("line %ld: %zu columns; a meta-file has at most "
		    "%d", lineno, n, RAIL_METAFILE_MAX_COLUMNS);
	m->ncols = n;
	m->key = rail_calloc(m->ncols, sizeof *m->key);
	m->hunit = rail_calloc(m->ncols, sizeof *m->hunit);
	m->keycol = rail_calloc(m->ncols, sizeof *m->keycol);
	if (m->key == NULL || m->hunit == NULL || m->keycol == NULL)
		return -1;
	m->fcol = -1;
	for (j = 0; j < m->ncols; j++)
		if (strcasecmp(fld[j], "file") == 0) {
			if (m->fcol >= 0)
				return rail_fail("line %ld: column 'file' "
				    "twice ('%s' and '%s')", lineno,
				    fld[m->fcol], fld[j]);
			m->fcol = (int)j;
		}
	if (m->fcol < 0)
		m->fcol = 0;
	for (j = 0; j < m->ncols; j++) {
		if ((given = rail_strdup(fld[j])) == NULL)
			return -1;
		name = header_unit(fld[j], &unit);
		for (p = name; *p; p++)
			if (*p == ' ')
				*p = '_';
		if (speed_col != NULL) {
			is_speed = strcasecmp(name, speed_col) == 0 ||
			    strcasecmp(given, speed_col) == 0;
			if (is_speed)
				name = (char *)"speed";
			else if (strcasecmp(name, "speed") == 0) {
				rail_fail("line %ld: column '%s' is not the "
				    "speed --meta-speed-column names: give it "
				    "another name", lineno, given);
				free(given);
				return -1;
			}
		} else
			is_speed = speed_key(&name, &unit);
		if (is_speed && (int)j != m->fcol) {
			if (speed >= 0) {
				rail_fail("line %ld: columns %d and %d ('%s') "
				    "both give the speed; name the one with "
				    "--meta-speed-column", lineno, speed + 1,
				    (int)j + 1, given);
				free(given);
				return -1;
			}
			speed = (int)j;
		}
		if ((int)j == m->fcol) {
			free(given);
			continue;
		}
		if (strcasecmp(name, "start") == 0 && m->scol < 0) {
			m->scol = (int)j;
		} else if (*name == '\0' || strspn(name,
		    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopq"
		    "rstuvwxyz0123456789_.-") != strlen(name)) {
			rail_fail("line %ld: column '%s' is not a metadata key "
			    "(letters, digits, _ . -)", lineno, name);
			free(given);
			return -1;
		} else if ((own = rail_stream_own_key(name)) != NULL) {
			rail_fail("line %ld: column '%s' is a key written by %s: "
			    "give the column another name", lineno, given, own);
			free(given);
			return -1;
		} else
			m->keycol[m->nkeys++] = (int)j;
		free(given);
		if ((m->key[j] = rail_strdup(name)) == NULL ||
		    (unit != NULL && *unit != '\0' &&
		    (m->hunit[j] = rail_strdup(unit)) == NULL))
			return -1;
	}
	if (speed_col != NULL && speed < 0)
		return rail_fail("line %ld: no column '%s' (--meta-speed-column)",
		    lineno, speed_col);
	return check_twice(m, lineno);
}

/* A number followed by something: a quantity with its unit. */
static int
has_unit(const char *v)
{
	char *end;

	strtod(v, &end);
	while (*end == ' ')
		end++;
	return end != v && *end != '\0';
}

void
rail_metafile_free(rail_metafile *m)
{
	size_t i, j;

	if (m == NULL)
		return;
	for (i = 0; i < m->nrows; i++) {
		for (j = 0; j < m->ncols; j++)
			free(m->cell[i][j]);
		free(m->cell[i]);
	}
	for (j = 0; j < m->ncols; j++) {
		free(m->key[j]);
		free(m->hunit[j]);
	}
	free(m->key);
	free(m->hunit);
	free(m->keycol);
	free(m->cell);
	free(m->line);
	free(m->speed);
	free(m->seen);
	rail_metafile_unindex(m);
	free(m);
}

/* A cell's value: a decimal comma read as a point (not in a ','
 * table), the header's unit appended when the cell has none. */
static char *
value(const char *cell, const char *unit, char delim)
{
	char *v, *c;
	size_t n;

	if (*cell == '\0')
		return NULL;
	n = strlen(cell) + (unit ? strlen(unit) + 2 : 1);
	if ((v = rail_malloc(n)) == NULL)
		return NULL;
	snprintf(v, n, "%s", cell);
	if (delim != ',' && (c = strchr(v, ',')) != NULL && c > v &&
	    isdigit((unsigned char)c[-1]) && isdigit((unsigned char)c[1]) &&
	    strspn(v, "+-0123456789") == (size_t)(c - v))
		*c = '.';
	if (unit != NULL && !has_unit(v)) {
		if (strlen(v) + strlen(unit) + 2 > n)
			return v;
		strcat(v, " ");
		strcat(v, unit);
	}
	return v;
}

/* A value the stream cannot carry (rail-stream(5)): 1, said, with its
 * size as the stream counts it, escaped as its writer escapes it ('%'
 * as %25). */
static int
too_long(long lineno, const char *key, const char *v)
{
	size_t esc, len = strlen(v);

	if (rail_stream_meta_line(key, v) <= RAIL_STREAM_MAX_LINE)
		return 0;
	esc = rail_escape_n(v, len, RAIL_ESC_PERCENT | RAIL_ESC_EDGE, NULL);
	if (esc == len)
		rail_fail("line %ld, column '%s': a value of %zu bytes, longer "
		    "than a stream line holds (%u bytes)", lineno, key, len,
		    RAIL_STREAM_MAX_LINE);
	else
		rail_fail("line %ld, column '%s': a value of %zu bytes escaped "
		    "(%zu as given), longer than a stream line holds (%u "
		    "bytes)", lineno, key, esc, len, RAIL_STREAM_MAX_LINE);
	return 1;
}

rail_metafile *
rail_metafile_load(const char *path)
{
	return rail_metafile_open(path, NULL);
}

/*
 * The start and the speed of row i (line lineno, its cells fld as split):
 * a start in seconds or an ISO 8601 time, a speed a number with a unit
 * and positive, into m->speed[i].  0, or -1 with a message.
 */
static int
check_row(rail_metafile *m, size_t i, char **fld, long lineno)
{
	size_t j;

	for (j = 0; j < m->ncols; j++) {
		const char *v = m->cell[i][j];
		char *end;
		double sp;

		if (v == NULL || m->key[j] == NULL)
			continue;
		if ((int)j == m->scol) {
			long dd;
			double sod;
			int nd;

			if (rail_iso_time(v, &dd, &sod, &nd) < 0 &&
			    rail_quantity_parse(v, "s", &sp) < 0)
				return rail_fail("line %ld: start '%s' is "
				    "neither seconds nor an ISO 8601 time",
				    lineno, v);
		}
		if (strcmp(m->key[j], "speed") != 0)
			continue;
		strtod(v, &end);
		if (end == v)
			return rail_fail("line %ld: speed '%s' is not a number",
			    lineno, fld[j]);
		if (!has_unit(v))
			return rail_fail("line %ld: speed '%s' has no unit: "
			    "give a unit: 60km/h or 16.7m/s (in the cell, or in "
			    "the header: 'speed [km/h]')", lineno, v);
		if (rail_quantity_parse(v, "m/s", &sp) < 0) {
			char why[256];

			snprintf(why, sizeof why, "%s", rail_error());
			return rail_fail("line %ld: speed: %s", lineno, why);
		}
		if (!(sp > 0))
			return rail_fail("line %ld: speed '%s' is not positive",
			    lineno, v);
		m->speed[i] = sp;
	}
	return 0;
}

/* Room for one more row: the row arrays doubled when full (*rcap). */
static int
grow_rows(rail_metafile *m, size_t *rcap)
{
	char ***c;
	long *l;
	double *s;

	if (m->nrows != *rcap)
		return 0;
	*rcap = *rcap ? 2 * *rcap : 64;
	if ((c = rail_realloc(m->cell, *rcap * sizeof *c)) == NULL)
		return -1;
	m->cell = c;
	if ((l = rail_realloc(m->line, *rcap * sizeof *l)) == NULL)
		return -1;
	m->line = l;
	if ((s = rail_realloc(m->speed, *rcap * sizeof *s)) == NULL)
		return -1;
	m->speed = s;
	return 0;
}

/*
 * A data row of n cells fld (line lineno) into m: the empty cell a
 * delimiter ending every line makes (trail) dropped, each cell read as
 * a value in the header's unit, the file named, start and speed checked.
 * 0, or -1 with a message.
 */
static int
add_row(rail_metafile *m, char **fld, int n, long lineno, char delim,
    int trail, size_t *rcap)
{
	char **row;
	size_t j;

	if (trail && (size_t)n == m->ncols + 1) {
		if (*fld[n - 1] != '\0')
			return rail_fail("line %ld: '%s' in column %d, which "
			    "the header leaves without a name", lineno,
			    fld[n - 1], n);
		n--;
	}
	if ((size_t)n > m->ncols)
		return rail_fail("line %ld: %d cells, the header has %zu",
		    lineno, n, m->ncols);
	if (grow_rows(m, rcap) < 0 ||
	    (m->cell[m->nrows] = rail_calloc(m->ncols, sizeof **m->cell)) ==
	    NULL)
		return -1;
	row = m->cell[m->nrows];
	m->line[m->nrows] = lineno;
	m->speed[m->nrows] = 0;
	m->nrows++;
	for (j = 0; j < (size_t)n; j++) {
		if (*fld[j] == '\0')
			continue;
		if ((row[j] = value(fld[j], (int)j == m->fcol ? NULL :
		    m->hunit[j], delim)) == NULL)
			return -1;
		/* No value the stream cannot carry (rail-stream(5)). */
		if (m->key[j] != NULL && (int)j != m->scol &&
		    too_long(lineno, m->key[j], row[j]))
			return -1;
	}
	if (row[m->fcol] == NULL)
		return rail_fail("line %ld: no file named", lineno);
	return check_row(m, m->nrows - 1, fld, lineno);
}

rail_metafile *
rail_metafile_open(const char *path, const char *speed_col)
{
	FILE *f;
	rail_metafile *m;
	char *line = NULL, **fld = NULL, delim = ',', *p;
	char *u8 = NULL;
	size_t cap = 0, fcap = 0, rcap = 0;
	ssize_t len;
	long lineno = 0;
	int n, header = 1, trail = 0;
	unsigned char head[512];

	if ((f = fopen(path, "r")) == NULL) {
		rail_fail("%s", strerror(errno));
		return NULL;
	}
	/* UTF-16 would read as Latin-1 with a NUL every other byte. */
	if (rail_utf16_bom(head, fread(head, 1, sizeof head, f))) {
		fclose(f);
		rail_fail("%s", RAIL_UTF16_MSG);
		return NULL;
	}
	rewind(f);
	if ((m = rail_calloc(1, sizeof *m)) == NULL) {
		fclose(f);
		return NULL;
	}
	m->scol = -1;
	while ((len = getline(&line, &cap, f)) >= 0) {
		lineno++;
		while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'))
			line[--len] = '\0';
		/* Latin-1 (Excel on Windows) into UTF-8, as the data reader. */
		free(u8);
		if ((u8 = rail_text_to_utf8(line)) == NULL)
			goto fail;
		p = u8;
		if (lineno == 1 && strncmp(p, "\xef\xbb\xbf", 3) == 0)
			p += 3;
		while (*p == ' ' || *p == '\t')
			p++;
		if (*p == '\0' || *p == '#')
			continue;
		if (header) {
			delim = strchr(p, '\t') ? '\t' : strchr(p, ';') ? ';' :
			    ',';
			if ((n = split_csv(p, delim, &fld, &fcap)) < 0)
				goto badline;
			/* A delimiter ending every line, as Excel writes a
			 * table: an empty last column, not a key. */
			if ((trail = n > 1 && *fld[n - 1] == '\0'))
				n--;
			if (parse_header(m, fld, (size_t)n, lineno, speed_col) < 0)
				goto fail;
			header = 0;
			continue;
		}
		if ((n = split_csv(p, delim, &fld, &fcap)) < 0)
			goto badline;
		if (add_row(m, fld, n, lineno, delim, trail, &rcap) < 0)
			goto fail;
	}
	if (ferror(f)) {
		rail_fail("read error: %s", strerror(errno));
		goto fail;
	}
	if (header) {
		rail_fail("no header");
		goto fail;
	}
	if (rail_metafile_index(m) < 0)
		goto fail;
	free(line);
	free(u8);
	free(fld);
	fclose(f);
	return m;
badline:
	rail_fail("line %ld: a quote is not closed", lineno);
fail:
	free(line);
	free(u8);
	free(fld);
	fclose(f);
	rail_metafile_free(m);
	return NULL;
}

size_t
rail_metafile_rows(const rail_metafile *m)
{
	return m->nrows;
}

size_t
rail_metafile_nkeys(const rail_metafile *m)
{
	return m->nkeys;
}

const char *
rail_metafile_key(const rail_metafile *m, size_t k)
{
	return m->key[m->keycol[k]];
}

const char *
rail_metafile_value(const rail_metafile *m, size_t i, size_t k)
{
	return m->cell[i][m->keycol[k]];
}

double
rail_metafile_speed(const rail_metafile *m, size_t i)
{
	return m->speed[i];
}

const char *
rail_metafile_file(const rail_metafile *m, size_t i)
{
	return m->cell[i][m->fcol];
}

long
rail_metafile_line(const rail_metafile *m, size_t i)
{
	return m->line[i];
}

