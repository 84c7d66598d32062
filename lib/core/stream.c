#include "stream.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"

struct meta {
	char *key;
	char *value;
};

struct rail_block {
	char *table;
	char *record;
	struct meta *meta;
	size_t nmeta, capmeta;
	/* Beyond HASH_MIN keys, an open-addressing index of meta: slots hold
	 * 1 + the entry's index, 0 when empty; hashcap a power of two. */
	size_t *hash, hashcap;
	char **names;
	char **units;
	double **cols;
	size_t ncols, capcols;
	size_t nrows, caprows;
	/* The first failure of a step on the block, as ferror(3) remembers
	 * one for a stream: rail_block_write then refuses the block. */
	int failed;
	char failure[256];
};

/* rc of a step on b; the first failure's message is kept. */
static int
remember(rail_block *b, int rc)
{
	if (rc < 0 && !b->failed) {
		b->failed = 1;
		snprintf(b->failure, sizeof b->failure, "%s", rail_error());
	}
	return rc;
}

static int
valid_key(const char *k)
{
	if (k == NULL || *k == '\0')
		return 0;
	for (; *k; k++)
		if (!isalnum((unsigned char)*k) && *k != '_' && *k != '-' &&
		    *k != '.')
			return 0;
	return 1;
}

static int
valid_value(const char *v)
{
	for (; *v; v++)
		if (*v == '\n' || *v == '\r')
			return 0;
	return 1;
}

/* A column name or a unit is one field: no tab, no line break. */
static int
valid_field(const char *v)
{
	for (; *v; v++)
		if (*v == '\n' || *v == '\r' || *v == '\t')
			return 0;
	return 1;
}

static int
reserved_key(const char *k)
{
	return strcmp(k, "table") == 0 || strcmp(k, "record") == 0 ||
	    strcmp(k, "columns") == 0 || strcmp(k, "units") == 0;
}

rail_block *
rail_block_new(const char *table, const char *record)
{
	rail_block *b = rail_calloc(1, sizeof *b);

	if (b == NULL)
		return NULL;
	if (rail_block_set_table(b, table) < 0 ||
	    rail_block_set_record(b, record) < 0) {
		rail_block_free(b);
		return NULL;
	}
	return b;
}

void
rail_block_free(rail_block *b)
{
	size_t i;

	if (b == NULL)
		return;
	for (i = 0; i < b->nmeta; i++) {
		free(b->meta[i].key);
		free(b->meta[i].value);
	}
	for (i = 0; i < b->ncols; i++) {
		free(b->names[i]);
		free(b->units[i]);
		free(b->cols[i]);
	}
	free(b->meta);
	free(b->hash);
	free(b->names);
	free(b->units);
	free(b->cols);
	free(b->table);
	free(b->record);
	free(b);
}

const char *
rail_block_table(const rail_block *b)
{
	return b->table;
}

const char *
rail_block_record(const rail_block *b)
{
	return b->record;
}

static int
set_string(char **dst, const char *what, const char *s)
{
	char *p;

	if (s == NULL || *s == '\0' || !valid_value(s))
		return rail_fail("invalid %s name", what);
	if ((p = rail_strdup(s)) == NULL)
		return -1;
	free(*dst);
	*dst = p;
	return 0;
}

int
rail_block_set_table(rail_block *b, const char *table)
{
	return remember(b, set_string(&b->table, "table", table));
}

int
rail_block_set_record(rail_block *b, const char *record)
{
	return remember(b, set_string(&b->record, "record", record));
}

#define HASH_MIN 32

/* FNV-1a. */
static size_t
key_hash(const char *k)
{
	uint64_t h = 14695981039346656037ULL;

	for (; *k; k++)
		h = (h ^ (unsigned char)*k) * 1099511628211ULL;
	return (size_t)h;
}

static void
hash_put(size_t *hash, size_t cap, const char *key, size_t i)
{
	size_t j = key_hash(key) & (cap - 1);

	while (hash[j] != 0)
		j = (j + 1) & (cap - 1);
	hash[j] = i + 1;
}

/* (Re)build the index for the keys there are, at most half full; without
 * memory, drop it: lookups fall back to the linear search. */
static void
hash_rebuild(rail_block *b)
{
	size_t cap = 2 * HASH_MIN, i;

	free(b->hash);
	b->hash = NULL;
	b->hashcap = 0;
	if (b->nmeta < HASH_MIN)
		return;
	while (cap < 2 * b->nmeta + 2)
		cap *= 2;
	if ((b->hash = rail_calloc(cap, sizeof *b->hash)) == NULL)
		return;
	b->hashcap = cap;
	for (i = 0; i < b->nmeta; i++)
		hash_put(b->hash, cap, b->meta[i].key, i);
}

static struct meta *
find_meta(const rail_block *b, const char *key)
{
	size_t i, j;

	if (b->hash == NULL) {
		for (i = 0; i < b->nmeta; i++)
			if (strcmp(b->meta[i].key, key) == 0)
				return &b->meta[i];
		return NULL;
	}
	for (j = key_hash(key) & (b->hashcap - 1); b->hash[j] != 0;
	    j = (j + 1) & (b->hashcap - 1))
		if (strcmp(b->meta[b->hash[j] - 1].key, key) == 0)
			return &b->meta[b->hash[j] - 1];
	return NULL;
}

size_t
rail_stream_meta_line(const char *key, const char *value)
{
	/* "# key: " and the newline, and the value as put_value escapes it
	 * (one rule: C1 and bidirectional controls are 3 bytes a byte). */
	return strlen(key) + 4 + rail_escape_n(value, strlen(value),
	    RAIL_ESC_PERCENT | RAIL_ESC_EDGE, NULL);
}

static int
block_set(rail_block *b, const char *key, const char *value)
{
	struct meta *m;
	char *v;

	if (!valid_key(key))
		return rail_fail("invalid metadata key '%s'", key ? key : "");
	if (reserved_key(key))
		return rail_fail("'%s' is not a metadata key", key);
	/* Any text: the writer escapes what would break its line. */
	if (value == NULL)
		return rail_fail("metadata %s: no value", key);
	/* No line a reader would refuse. */
	if (rail_stream_meta_line(key, value) > RAIL_STREAM_MAX_LINE)
		return rail_fail("metadata %s: a value of %zu bytes makes a "
		    "stream line longer than %u bytes", key, strlen(value),
		    RAIL_STREAM_MAX_LINE);
	if ((v = rail_strdup(value)) == NULL)
		return -1;
	if ((m = find_meta(b, key)) != NULL) {
		free(m->value);
		m->value = v;
		return 0;
	}
	/* No block a reader would refuse. */
	if (b->nmeta >= RAIL_STREAM_MAX_KEYS) {
		free(v);
		return rail_fail("metadata %s: a block has at most %d keys", key,
		    RAIL_STREAM_MAX_KEYS);
	}
	if (b->nmeta == b->capmeta) {
		size_t cap = b->capmeta ? 2 * b->capmeta : 16;
		struct meta *p = rail_realloc(b->meta, cap * sizeof *p);

		if (p == NULL) {
			free(v);
			return -1;
		}
		b->meta = p;
		b->capmeta = cap;
	}
	if ((b->meta[b->nmeta].key = rail_strdup(key)) == NULL) {
		free(v);
		return -1;
	}
	b->meta[b->nmeta++].value = v;
	if (b->hash != NULL && 2 * b->nmeta + 2 <= b->hashcap)
		hash_put(b->hash, b->hashcap, key, b->nmeta - 1);
	else if (b->nmeta >= HASH_MIN)
		hash_rebuild(b);
	return 0;
}

int
rail_block_set(rail_block *b, const char *key, const char *value)
{
	return remember(b, block_set(b, key, value));
}

int
rail_block_setf(rail_block *b, const char *key, const char *fmt, ...)
{
	char buf[4096];
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n < 0 || (size_t)n >= sizeof buf)
		return remember(b, rail_fail("metadata %s: value too long",
		    key));
	return rail_block_set(b, key, buf);
}

char *
rail_format_double(char *buf, size_t size, double v)
{
	char tmp[RAIL_DTOA_SIZE];

	rail_dtoa(tmp, v);
	snprintf(buf, size, "%s", tmp);
	return buf;
}

int
rail_block_set_double(rail_block *b, const char *key, double v)
{
	char buf[RAIL_DTOA_SIZE];

	/* rail_block_set remembers a failure. */
	return rail_block_set(b, key, rail_format_double(buf, sizeof buf, v));
}

const char *
rail_block_get(const rail_block *b, const char *key)
{
	struct meta *m = find_meta(b, key);

	return m ? m->value : NULL;
}

int
rail_parse_double(const char *s, double *v)
{
	char *end;

	const char *p;

	if (s == NULL || *s == '\0' || isspace((unsigned char)*s))
		return -1;
	/* Decimal numbers, nan and inf only, as numpy.loadtxt reads them:
	 * strtod's hexadecimal floats and "nan(...)" are not numbers here. */
	p = s + (*s == '-' || *s == '+');
	if ((p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) || strchr(p, '(') != NULL)
		return -1;
	errno = 0;
	*v = strtod(s, &end);
	if (end == s || *end != '\0')
		return -1;
	/* Overflow to inf is refused; underflow to a subnormal or zero is fine. */
	if (errno == ERANGE && isinf(*v))
		return -1;
	return 0;
}

int
rail_block_get_double(const rail_block *b, const char *key, double *v)
{
	const char *s = rail_block_get(b, key);

	if (s == NULL)
		return rail_fail("no '%s' in the metadata", key);
	if (rail_parse_double(s, v) < 0)
		return rail_fail("metadata %s: '%s' is not a number", key, s);
	return 0;
}

void
rail_block_unset(rail_block *b, const char *key)
{
	struct meta *m = find_meta(b, key);
	size_t i;

	if (m == NULL)
		return;
	i = (size_t)(m - b->meta);
	free(m->key);
	free(m->value);
	memmove(&b->meta[i], &b->meta[i + 1],
	    (b->nmeta - i - 1) * sizeof *b->meta);
	b->nmeta--;
	if (b->hash != NULL)
		hash_rebuild(b);
}

size_t
rail_block_nmeta(const rail_block *b)
{
	return b->nmeta;
}

const char *
rail_block_meta_key(const rail_block *b, size_t i)
{
	return i < b->nmeta ? b->meta[i].key : NULL;
}

const char *
rail_block_meta_value(const rail_block *b, size_t i)
{
	return i < b->nmeta ? b->meta[i].value : NULL;
}

int
rail_block_inherit(rail_block *dst, const rail_block *src)
{
	size_t i;

	for (i = 0; i < src->nmeta; i++)
		if (rail_block_set(dst, src->meta[i].key, src->meta[i].value) < 0)
			return -1;
	return 0;
}

static int
block_add_column(rail_block *b, const char *name, const char *unit)
{
	char *n, *u;
	double *col;

	if (name == NULL || *name == '\0' || !valid_field(name) ||
	    strchr(name, ' ') != NULL)
		return rail_fail("invalid column name '%s'", name ? name : "");
	if (unit == NULL)
		unit = "";
	if (!valid_field(unit))
		return rail_fail("column %s: invalid unit", name);
	if (rail_block_find_column(b, name) >= 0)
		return rail_fail("duplicate column '%s'", name);
	if (b->ncols >= RAIL_STREAM_MAX_COLUMNS)
		return rail_fail("column %s: a block has at most %d columns", name,
		    RAIL_STREAM_MAX_COLUMNS);
	if (b->ncols == b->capcols) {
		size_t cap = b->capcols ? 2 * b->capcols : 8;
		char **pn = rail_realloc(b->names, cap * sizeof *pn);

		if (pn == NULL)
			return -1;
		b->names = pn;
		if ((pn = rail_realloc(b->units, cap * sizeof *pn)) == NULL)
			return -1;
		b->units = pn;
		double **pc = rail_realloc(b->cols, cap * sizeof *pc);
		if (pc == NULL)
			return -1;
		b->cols = pc;
		b->capcols = cap;
	}
	n = rail_strdup(name);
	u = rail_strdup(unit);
	col = rail_calloc(b->caprows ? b->caprows : 1, sizeof *col);
	if (n == NULL || u == NULL || col == NULL) {
		free(n);
		free(u);
		free(col);
		return -1;
	}
	/* A column added to a block with rows is filled with nan. */
	for (size_t i = 0; i < b->nrows; i++)
		col[i] = NAN;
	b->names[b->ncols] = n;
	b->units[b->ncols] = u;
	b->cols[b->ncols] = col;
	b->ncols++;
	return 0;
}

int
rail_block_add_column(rail_block *b, const char *name, const char *unit)
{
	return remember(b, block_add_column(b, name, unit));
}

size_t
rail_block_ncols(const rail_block *b)
{
	return b->ncols;
}

const char *
rail_block_column_name(const rail_block *b, size_t j)
{
	return j < b->ncols ? b->names[j] : NULL;
}

const char *
rail_block_column_unit(const rail_block *b, size_t j)
{
	return j < b->ncols ? b->units[j] : NULL;
}

long
rail_block_find_column(const rail_block *b, const char *name)
{
	size_t j;

	for (j = 0; j < b->ncols; j++)
		if (strcmp(b->names[j], name) == 0)
			return (long)j;
	return -1;
}

size_t
rail_block_nrows(const rail_block *b)
{
	return b->nrows;
}

static int
block_reserve(rail_block *b, size_t nrows)
{
	size_t j;

	if (nrows <= b->caprows)
		return 0;
	if (nrows > SIZE_MAX / sizeof(double))
		return rail_fail("too many rows");
	for (j = 0; j < b->ncols; j++) {
		double *p = rail_realloc(b->cols[j], nrows * sizeof *p);

		if (p == NULL)
			return -1;
		b->cols[j] = p;
	}
	b->caprows = nrows;
	return 0;
}

int
rail_block_reserve(rail_block *b, size_t nrows)
{
	return remember(b, block_reserve(b, nrows));
}

static int
block_append_row(rail_block *b, const double *row)
{
	size_t j;

	if (b->ncols == 0)
		return rail_fail("a row in a block without columns");
	if (b->nrows == b->caprows &&
	    rail_block_reserve(b, b->caprows ? 2 * b->caprows : 64) < 0)
		return -1;
	for (j = 0; j < b->ncols; j++)
		b->cols[j][b->nrows] = row[j];
	b->nrows++;
	return 0;
}

int
rail_block_append_row(rail_block *b, const double *row)
{
	return remember(b, block_append_row(b, row));
}

static int
block_set_column(rail_block *b, size_t j, const double *v, size_t n)
{
	size_t k;

	if (j >= b->ncols)
		return rail_fail("no column %zu", j);
	if (b->nrows != 0 && b->nrows != n)
		return rail_fail("column %s: %zu values for %zu rows",
		    b->names[j], n, b->nrows);
	if (rail_block_reserve(b, n) < 0)
		return -1;
	if (b->nrows == 0) {
		/* The other columns get nan until they are set too. */
		for (k = 0; k < b->ncols; k++)
			for (size_t i = 0; i < n; i++)
				b->cols[k][i] = NAN;
		b->nrows = n;
	}
	memcpy(b->cols[j], v, n * sizeof *v);
	return 0;
}

int
rail_block_set_column(rail_block *b, size_t j, const double *v, size_t n)
{
	return remember(b, block_set_column(b, j, v, n));
}

const double *
rail_block_column(const rail_block *b, size_t j)
{
	return j < b->ncols ? b->cols[j] : NULL;
}

double
rail_block_value(const rail_block *b, size_t row, size_t col)
{
	if (col >= b->ncols || row >= b->nrows)
		return NAN;
	return b->cols[col][row];
}

int
rail_block_failed(const rail_block *b)
{
	return b->failed;
}

/*
 * A metadata line: the value with control characters, '%' and a space at
 * either end as %XX (rail-stream(5)), so that any text keeps one line and
 * reads back as it was.
 */
static int
put_value(FILE *f, const char *key, const char *v)
{
	char buf[1024], *e = buf;
	size_t n = strlen(v);

	if (3 * n + 1 > sizeof buf && (e = rail_malloc(3 * n + 1)) == NULL)
		return -1;
	e[rail_escape_n(v, n, RAIL_ESC_PERCENT | RAIL_ESC_EDGE, e)] = '\0';
	fprintf(f, "# %s: %s\n", key, e);
	if (e != buf)
		free(e);
	return 0;
}

int
rail_block_write(FILE *f, const rail_block *b)
{
	char buf[8192];
	size_t i, j, len = 0;
	int werr = 0;

	if (b->failed)
		return rail_fail("block %s/%s not written: an earlier step "
		    "failed: %s", b->table, b->record, b->failure);
	if (b->ncols == 0)
		return rail_fail("block %s/%s has no columns", b->table, b->record);
	fprintf(f, "%s\n# table: %s\n# record: %s\n", RAIL_STREAM_MAGIC,
	    b->table, b->record);
	for (i = 0; i < b->nmeta; i++)
		if (put_value(f, b->meta[i].key, b->meta[i].value) < 0)
			return -1;
	fputs("# columns:", f);
	for (j = 0; j < b->ncols; j++)
		fprintf(f, "%c%s", j ? '\t' : ' ', b->names[j]);
	fputs("\n# units:", f);
	for (j = 0; j < b->ncols; j++)
		fprintf(f, "%c%s", j ? '\t' : ' ', b->units[j]);
	fputc('\n', f);
	/* Data rows: the shortest exact form (lib/core/dtoa.c), gathered in buf
	 * and written a few rows at a time. */
	for (i = 0; i < b->nrows && !werr; i++) {
		for (j = 0; j < b->ncols; j++) {
			if (len > sizeof buf - RAIL_DTOA_SIZE - 1) {
				if (fwrite(buf, 1, len, f) != len) {
					werr = 1;
					break;
				}
				len = 0;
			}
			len += rail_dtoa(buf + len, b->cols[j][i]);
			buf[len++] = j + 1 < b->ncols ? '\t' : '\n';
		}
	}
	if (!werr && len > 0 && fwrite(buf, 1, len, f) != len)
		werr = 1;
	if (werr || fflush(f) == EOF || ferror(f))
		return rail_fail("write error: %s", strerror(errno));
	return 0;
}

/* ---- reading ---- */

struct rail_reader {
	FILE *f;
	char *name;
	char *line;
	size_t cap;
	size_t len;
	unsigned long lineno;
	int pending;	/* the current line starts the next block */
	int eof;
};

rail_reader *
rail_reader_new(FILE *f, const char *name)
{
	rail_reader *r = rail_calloc(1, sizeof *r);

	if (r == NULL)
		return NULL;
	r->f = f;
	if ((r->name = rail_strdup(name ? name : "-")) == NULL) {
		free(r);
		return NULL;
	}
	return r;
}

void
rail_reader_free(rail_reader *r)
{
	if (r == NULL)
		return;
	free(r->name);
	free(r->line);
	free(r);
}

static int
rfail(rail_reader *r, const char *fmt, ...) RAIL_PRINTF(2, 3);

static int
rfail(rail_reader *r, const char *fmt, ...)
{
	char msg[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return rail_fail("%s: line %lu: %s", r->name, r->lineno, msg);
}

/* Read one line without its terminator: 1, 0 at EOF, -1 on error. */
static int
read_line(rail_reader *r)
{
	int c;

	/* The buffer must exist even for an empty first line. */
	if (r->line == NULL) {
		if ((r->line = rail_malloc(4096)) == NULL)
			return -1;
		r->cap = 4096;
	}
	r->len = 0;
	for (;;) {
		c = getc_unlocked(r->f);
		if (c == EOF) {
			if (ferror(r->f))
				return rail_fail("%s: read error: %s", r->name,
				    strerror(errno));
			if (r->len == 0)
				return 0;
			/* Every line ends with LF: a stream cut short (a
			 * copy interrupted, a full disk) must not pass for
			 * a complete one with a shortened last number. */
			r->lineno++;
			return rfail(r, "the stream ends inside a line, without "
			    "its newline (truncated?)");
		}
		if (c == '\n')
			break;
		if (r->len + 2 > r->cap) {
			size_t cap = r->cap ? 2 * r->cap : 4096;
			char *p;

			if (cap > RAIL_STREAM_MAX_LINE + 2)
				cap = RAIL_STREAM_MAX_LINE + 2;
			if (r->len + 2 > cap) {
				r->lineno++;
				return rfail(r, "line longer than %u bytes",
				    RAIL_STREAM_MAX_LINE);
			}
			if ((p = rail_realloc(r->line, cap)) == NULL)
				return -1;
			r->line = p;
			r->cap = cap;
		}
		r->line[r->len++] = (char)c;
	}
	if (r->len > 0 && r->line[r->len - 1] == '\r')
		r->len--;
	r->line[r->len] = '\0';
	r->lineno++;
	if (memchr(r->line, '\0', r->len) != NULL)
		return rfail(r, "NUL byte in the stream (binary data?)");
	return 1;
}

static int
is_magic(const char *s)
{
	return strncmp(s, "# rail-stream ", 14) == 0;
}

static char *
trim(char *s)
{
	char *e;

	while (*s == ' ' || *s == '\t')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
		*--e = '\0';
	return s;
}

/* Split a tab-separated header list in place; returns the count. */
static size_t
split_tabs(char *s, char ***out)
{
	size_t n = 1, i = 0;
	char *p, **v;

	for (p = s; *p; p++)
		if (*p == '\t')
			n++;
	if ((v = rail_calloc(n, sizeof *v)) == NULL)
		return (size_t)-1;
	v[i++] = s;
	for (p = s; *p; p++)
		if (*p == '\t') {
			*p = '\0';
			v[i++] = p + 1;
		}
	for (i = 0; i < n; i++)
		v[i] = trim(v[i]);
	*out = v;
	return n;
}

struct header {
	char *table, *record, *columns, *units;
	unsigned long columns_line;
};

static void
header_free(struct header *h)
{
	free(h->table);
	free(h->record);
	free(h->columns);
	free(h->units);
}

static int
parse_header_line(rail_reader *r, rail_block *b, struct header *h)
{
	char *s = r->line + 1, *colon, *key, *value;

	/* A "#" line that is not "# key: value" is a comment. */
	colon = strchr(s, ':');
	if (colon == NULL)
		return 0;
	*colon = '\0';
	key = trim(s);
	value = trim(colon + 1);
	if (!valid_key(key))
		return 0;
	if (strcmp(key, "table") == 0 || strcmp(key, "record") == 0 ||
	    strcmp(key, "columns") == 0 || strcmp(key, "units") == 0) {
		char **dst = key[0] == 't' ? &h->table : key[0] == 'r' ?
		    &h->record : key[0] == 'c' ? &h->columns : &h->units;

		if (*dst != NULL)
			return rfail(r, "'%s' given twice in one block", key);
		/* Column lists are tab-separated: keep the raw text. */
		if ((*dst = rail_strdup(key[0] == 'c' || key[0] == 'u' ?
		    colon + 1 : value)) == NULL)
			return -1;
		if (key[0] == 'c')
			h->columns_line = r->lineno;
		return 0;
	}
	if (rail_block_nmeta(b) >= RAIL_STREAM_MAX_KEYS &&
	    rail_block_get(b, key) == NULL)
		return rfail(r, "more than %d metadata keys in one block",
		    RAIL_STREAM_MAX_KEYS);
	/* Values are %XX-escaped (rail-stream(5)). */
	rail_unescape(value);
	if (rail_block_set(b, key, value) < 0)
		return rfail(r, "%s", rail_error());
	return 0;
}

static int
setup_columns(rail_reader *r, rail_block *b, struct header *h)
{
	char **names = NULL, **units = NULL;
	size_t n, nu = 0, j;
	char *cols = h->columns, *un = h->units;
	int rc = -1;

	if (h->table == NULL || *h->table == '\0')
		return rfail(r, "block without a '# table:' line");
	if (h->record == NULL || *h->record == '\0')
		return rfail(r, "block without a '# record:' line");
	if (cols == NULL)
		return rfail(r, "block without a '# columns:' line");
	/* "# columns: a<TAB>b": the separator after the colon is a space. */
	if (*cols == ' ')
		cols++;
	if (*trim(cols) == '\0')
		return rfail(r, "empty '# columns:' line");
	if ((n = split_tabs(cols, &names)) == (size_t)-1)
		return -1;
	if (n > RAIL_STREAM_MAX_COLUMNS) {
		free(names);
		return rfail(r, "%zu columns; a block has at most %d", n,
		    RAIL_STREAM_MAX_COLUMNS);
	}
	if (un != NULL) {
		if (*un == ' ')
			un++;
		if ((nu = split_tabs(un, &units)) == (size_t)-1)
			goto out;
		if (nu != n && !(n > 1 && nu == 1 && *units[0] == '\0')) {
			rfail(r, "%zu units for %zu columns", nu, n);
			goto out;
		}
	}
	if (rail_block_set_table(b, trim(h->table)) < 0 ||
	    rail_block_set_record(b, trim(h->record)) < 0) {
		rfail(r, "%s", rail_error());
		goto out;
	}
	for (j = 0; j < n; j++)
		if (rail_block_add_column(b, names[j],
		    units && nu == n ? units[j] : "") < 0) {
			rfail(r, "%s", rail_error());
			goto out;
		}
	rc = 0;
out:
	free(names);
	free(units);
	return rc;
}

static int
parse_row(rail_reader *r, rail_block *b, double *row)
{
	size_t ncols = rail_block_ncols(b), j = 0;
	char *p = r->line, *end;

	for (;;) {
		while (*p == '\t' || *p == ' ')
			p++;
		if (*p == '\0')
			break;
		if (j == ncols)
			return rfail(r, "more than %zu values in a row", ncols);
		end = p;
		while (*end && *end != '\t' && *end != ' ')
			end++;
		char save = *end;
		*end = '\0';
		if (rail_parse_double(p, &row[j]) < 0)
			return rfail(r, "'%.40s' is not a number (column %s)",
			    p, rail_block_column_name(b, j));
		*end = save;
		j++;
		p = end;
	}
	if (j != ncols)
		return rfail(r, "%zu value%s in a row of %zu columns", j,
		    j == 1 ? "" : "s", ncols);
	return rail_block_append_row(b, row);
}

int
rail_reader_next(rail_reader *r, rail_block **out)
{
	struct header h = { 0 };
	rail_block *b = NULL;
	double *row = NULL;
	int rc, in_data = 0;

	*out = NULL;
	if (r->eof)
		return 0;
	if (!r->pending) {
		/* Skip blank lines before the first block. */
		do {
			if ((rc = read_line(r)) <= 0) {
				r->eof = 1;
				if (rc == 0 && r->lineno == 0)
					return 0;
				return rc;
			}
		} while (*trim(r->line) == '\0');
	}
	r->pending = 0;
	/* A bad start ends the stream too, as every other error does. */
	if (!is_magic(r->line)) {
		r->eof = 1;
		return rfail(r, "not a rail stream (expected '%s')",
		    RAIL_STREAM_MAGIC);
	}
	if (strcmp(trim(r->line), RAIL_STREAM_MAGIC) != 0) {
		r->eof = 1;
		return rfail(r, "unsupported stream version '%s'", r->line + 14);
	}
	/* Placeholders; the header gives the real names. */
	if ((b = rail_block_new("?", "?")) == NULL)
		return -1;
	for (;;) {
		if ((rc = read_line(r)) < 0)
			goto fail;
		if (rc == 0) {
			r->eof = 1;
			break;
		}
		if (r->line[0] == '#') {
			if (is_magic(r->line)) {
				r->pending = 1;
				break;
			}
			if (in_data) {
				/* Comments may follow data; metadata may not. */
				char *c = strchr(r->line, ':');
				if (c != NULL) {
					*c = '\0';
					if (valid_key(trim(r->line + 1))) {
						rfail(r, "metadata after the data rows");
						goto fail;
					}
				}
				continue;
			}
			if (parse_header_line(r, b, &h) < 0)
				goto fail;
			continue;
		}
		if (*trim(r->line) == '\0')
			continue;
		if (!in_data) {
			if (setup_columns(r, b, &h) < 0)
				goto fail;
			if ((row = rail_calloc(rail_block_ncols(b),
			    sizeof *row)) == NULL)
				goto fail;
			in_data = 1;
		}
		if (parse_row(r, b, row) < 0)
			goto fail;
	}
	if (!in_data && setup_columns(r, b, &h) < 0)
		goto fail;
	header_free(&h);
	free(row);
	*out = b;
	return 1;
fail:
	r->eof = 1;
	header_free(&h);
	free(row);
	rail_block_free(b);
	return -1;
}
