/*
 * blockset.c: the blocks a campaign tool has read (blockset.h).  An open
 * addressing table keyed by record name and table; each entry keeps what
 * makes a block that block: the digest of its numbers and the metadata
 * that say where they came from and what they mean.
 */
#include "blockset.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "digest.h"
#include "escape.h"

#define ESC (RAIL_ESC_PERCENT | RAIL_ESC_NOT_UTF8)

/* The metadata compared, besides the source: where the numbers come
 * from in the recording and the speed they are read at. */
static const char *const same_keys[] = { "channel", "passage", "start_s",
    "end_s", "speed_mps" };
#define NSAME (sizeof same_keys / sizeof same_keys[0])
/* The source, by the first of these that both blocks carry. */
static const char *const source_keys[] = { "source_sha256", "source_path",
    "source" };
#define NSOURCE (sizeof source_keys / sizeof source_keys[0])

struct entry {
	char *record, *table;
	char digest[65];
	char *source[NSOURCE];
	char *same[NSAME];
};

struct rail_blockset {
	struct entry **slot;
	size_t cap, n;
};

static uint64_t
key_hash(const char *record, const char *table)
{
	uint64_t h = 14695981039346656037u;
	const unsigned char *p;

	for (p = (const unsigned char *)record; *p; p++)
		h = (h ^ *p) * 1099511628211u;
	h = (h ^ 0xff) * 1099511628211u;
	for (p = (const unsigned char *)table; *p; p++)
		h = (h ^ *p) * 1099511628211u;
	return h;
}

rail_blockset *
rail_blockset_new(void)
{
	return rail_calloc(1, sizeof(rail_blockset));
}

static void
entry_free(struct entry *e)
{
	size_t k;

	if (e == NULL)
		return;
	free(e->record);
	free(e->table);
	for (k = 0; k < NSOURCE; k++)
		free(e->source[k]);
	for (k = 0; k < NSAME; k++)
		free(e->same[k]);
	free(e);
}

void
rail_blockset_free(rail_blockset *s)
{
	size_t i;

	if (s == NULL)
		return;
	for (i = 0; i < s->cap; i++)
		entry_free(s->slot[i]);
	free(s->slot);
	free(s);
}

/* A copy of b's value of key, or NULL (absent, or out of memory: *fail). */
static char *
dup_meta(const rail_block *b, const char *key, int *fail)
{
	const char *v = rail_block_get(b, key);
	char *c;

	if (v == NULL)
		return NULL;
	if ((c = rail_strdup(v)) == NULL)
		*fail = 1;
	return c;
}

static struct entry *
entry_new(const rail_block *b)
{
	struct entry *e = rail_calloc(1, sizeof *e);
	size_t k;
	int fail = 0;

	if (e == NULL)
		return NULL;
	e->record = rail_strdup(rail_block_record(b));
	e->table = rail_strdup(rail_block_table(b));
	fail = e->record == NULL || e->table == NULL;
	rail_table_digest(b, e->digest);
	for (k = 0; k < NSOURCE; k++)
		e->source[k] = dup_meta(b, source_keys[k], &fail);
	for (k = 0; k < NSAME; k++)
		e->same[k] = dup_meta(b, same_keys[k], &fail);
	if (fail) {
		entry_free(e);
		return NULL;
	}
	return e;
}

static int
grow(rail_blockset *s)
{
	size_t cap = s->cap ? 2 * s->cap : 64, i, j;
	struct entry **v = rail_calloc(cap, sizeof *v);

	if (v == NULL)
		return -1;
	for (i = 0; i < s->cap; i++) {
		struct entry *e = s->slot[i];

		if (e == NULL)
			continue;
		j = key_hash(e->record, e->table) & (cap - 1);
		while (v[j] != NULL)
			j = (j + 1) & (cap - 1);
		v[j] = e;
	}
	free(s->slot);
	s->slot = v;
	s->cap = cap;
	return 0;
}

static int
same_str(const char *a, const char *b)
{
	return (a == NULL && b == NULL) || (a != NULL && b != NULL &&
	    strcmp(a, b) == 0);
}

/* 1 when e and f are the same block (blockset.h), else 0. */
static int
same_block(const struct entry *e, const struct entry *f)
{
	size_t k;

	if (strcmp(e->digest, f->digest) != 0)
		return 0;
	for (k = 0; k < NSOURCE; k++)
		if (e->source[k] != NULL && f->source[k] != NULL)
			break;
	if (k < NSOURCE && strcmp(e->source[k], f->source[k]) != 0)
		return 0;
	for (k = 0; k < NSAME; k++)
		if (!same_str(e->same[k], f->same[k]))
			return 0;
	return 1;
}

/* How a message names the source of an entry. */
static const char *
source_of(const struct entry *e)
{
	return e->source[2] ? e->source[2] : e->source[1] ? e->source[1] :
	    "no source";
}

int
rail_blockset_add(rail_blockset *s, const rail_block *b)
{
	const char *record = rail_block_record(b), *table = rail_block_table(b);
	struct entry *e, *old;
	size_t j;
	int rc;

	if (2 * (s->n + 1) > s->cap && grow(s) < 0)
		return -1;
	j = key_hash(record, table) & (s->cap - 1);
	while ((old = s->slot[j]) != NULL && (strcmp(old->record, record) != 0 ||
	    strcmp(old->table, table) != 0))
		j = (j + 1) & (s->cap - 1);
	if ((e = entry_new(b)) == NULL)
		return -1;
	if (old == NULL) {
		s->slot[j] = e;
		s->n++;
		return 0;
	}
	rc = same_block(old, e) ? 1 : 2;
	if (rc == 2) {
		/* The sources as railstore ls shows them: no control
		 * character reaches a terminal. */
		char *a = rail_escape(source_of(old), ESC);
		char *z = rail_escape(source_of(e), ESC);

		if (a == NULL || z == NULL)
			rc = -1;
		else if (strcmp(a, z) != 0)
			rail_fail("two different %s blocks named %s, of %s and "
			    "of %s: record names must be unique (railwelch -o "
			    "names records by their path)", table, record, a,
			    z);
		else
			rail_fail("two different %s blocks named %s, both of %s "
			    "(made with other options, or at another speed?)",
			    table, record, z);
		free(a);
		free(z);
	}
	entry_free(e);
	return rc;
}

struct row {
	double v;
	size_t i;
};

static int
row_cmp(const void *x, const void *y)
{
	const struct row *a = x, *b = y;

	if (a->v != b->v)
		return (a->v > b->v) - (a->v < b->v);
	/* Rows of one value in their order, for the message. */
	return (a->i > b->i) - (a->i < b->i);
}

int
rail_block_rows_distinct(const rail_block *b, const char *column)
{
	long jc = rail_block_find_column(b, column);
	size_t n = rail_block_nrows(b), i, k = 0;
	const double *v;
	struct row *r;
	char num[40];
	int rc = 0;

	if (jc < 0 || n < 2)
		return 0;
	v = rail_block_column(b, (size_t)jc);
	if ((r = rail_calloc(n, sizeof *r)) == NULL)
		return -1;
	/* NaN is no value to compare, and would upset the order. */
	for (i = 0; i < n; i++)
		if (!isnan(v[i])) {
			r[k].v = v[i];
			r[k++].i = i;
		}
	qsort(r, k, sizeof *r, row_cmp);
	for (i = 1; i < k; i++)
		if (r[i].v == r[i - 1].v) {
			rc = rail_fail("rows %zu and %zu have the same %s %s: "
			    "a peak given twice", r[i - 1].i + 1, r[i].i + 1,
			    column, rail_format_double(num, sizeof num, r[i].v));
			break;
		}
	free(r);
	return rc;
}
