/*
 * Which rows of a meta-file name a recording (metafile.h).  A row names it
 * by its path, by another path to the same file, or by its base name with
 * or without the extension; names are compared composed (NFC), so that a
 * log typed on one machine names the decomposed file names macOS writes.
 *
 * The rows are found by exact lookups in the rows sorted by their names
 * and by their realpaths, and every realpath is asked once: once per row
 * and once per recording.  The usual layout runs/pNNN/run.wav, where
 * every row has the same base name, used to cost a realpath of both for
 * every (row, recording) pair.
 */
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "metafile_int.h"
#include "quantity.h"
#include "rail.h"
#include "textread.h"
#include "utf8.h"

/* Without a leading "./" (any number of them). */
static const char *
dotless(const char *p)
{
	while (p[0] == '.' && p[1] == '/')
		for (p += 2; *p == '/'; p++)
			;
	return p;
}

static const char *
base_of(const char *p)
{
	const char *b = strrchr(p, '/');

	return b ? b + 1 : p;
}

/* An order of names (the row's number second: a total order). */
struct byname {
	const char *name;
	size_t row;
};

static int
cmp_name(const void *a, const void *b)
{
	const struct byname *x = a, *y = b;
	int c = strcmp(x->name, y->name);

	return c ? c : (x->row > y->row) - (x->row < y->row);
}

/* The rows sorted by key(row) (those with one), into *out, their number
 * in *n; -1 without memory. */
static int
sort_rows(const rail_metafile *m, const char *(*key)(const rail_metafile *,
    size_t), size_t **out, size_t *n)
{
	struct byname *v;
	size_t i;

	*n = 0;
	if ((v = rail_calloc(m->nrows + 1, sizeof *v)) == NULL ||
	    (*out = rail_calloc(m->nrows + 1, sizeof **out)) == NULL) {
		free(v);
		return -1;
	}
	for (i = 0; i < m->nrows; i++)
		if ((v[*n].name = key(m, i)) != NULL)
			v[(*n)++].row = i;
	qsort(v, *n, sizeof *v, cmp_name);
	for (i = 0; i < *n; i++)
		(*out)[i] = v[i].row;
	free(v);
	return 0;
}

static const char *
key_name(const rail_metafile *m, size_t i)
{
	return m->rn[i].name;
}

static const char *
key_real(const rail_metafile *m, size_t i)
{
	return m->rn[i].real;
}

int
rail_metafile_index(rail_metafile *m)
{
	size_t i;

	if (m->nrows == 0)
		return 0;
	if ((m->rn = rail_calloc(m->nrows, sizeof *m->rn)) == NULL ||
	    (m->ix = rail_calloc(1, sizeof *m->ix)) == NULL ||
	    (m->last = rail_calloc(1, sizeof *m->last)) == NULL ||
	    (m->given = rail_calloc(m->nrows, 1)) == NULL)
		return -1;
	for (i = 0; i < m->nrows; i++) {
		if ((m->rn[i].name = rail_utf8_nfc(dotless(
		    m->cell[i][m->fcol]))) == NULL)
			return -1;
		m->rn[i].base = base_of(m->rn[i].name);
	}
	return sort_rows(m, key_name, &m->ix->byname, &m->ix->nbyname);
}

/* The rows by their realpath, once: each row's resolved once. */
static int
index_real(const rail_metafile *m)
{
	struct mf_index *x = m->ix;
	size_t i;

	if (x->real_done)
		return 0;
	x->real_done = 1;
	for (i = 0; i < m->nrows; i++) {
		struct mf_rowname *r = &m->rn[i];

		if (strchr(r->name, '/') != NULL && !r->resolved) {
			r->resolved = 1;
			r->real = realpath(dotless(m->cell[i][m->fcol]), NULL);
		}
	}
	return sort_rows(m, key_real, &x->byreal, &x->nbyreal);
}

static void
path_clear(struct mf_path *p)
{
	free(p->path);
	free(p->name);
	free(p->real);
	free(p->real_nfc);
	free(p->stem);
	p->path = p->name = p->real = p->real_nfc = p->stem = NULL;
	p->resolved = 0;
}

void
rail_metafile_unindex(rail_metafile *m)
{
	size_t i;

	for (i = 0; m->rn != NULL && i < m->nrows; i++) {
		free(m->rn[i].name);
		free(m->rn[i].real);
	}
	free(m->rn);
	if (m->ix != NULL) {
		free(m->ix->byname);
		free(m->ix->byreal);
	}
	free(m->ix);
	if (m->last != NULL) {
		path_clear(m->last);
		free(m->last->cwd);
	}
	free(m->last);
	free(m->given);
}

/* What is known of path (m->last); NULL without memory. */
static struct mf_path *
path_info(const rail_metafile *m, const char *path)
{
	struct mf_path *p = m->last;
	const char *dot;

	if (p->path != NULL && strcmp(p->path, path) == 0)
		return p;
	path_clear(p);
	if ((p->path = rail_strdup(path)) == NULL ||
	    (p->name = rail_utf8_nfc(dotless(path))) == NULL) {
		path_clear(p);
		return NULL;
	}
	p->base = base_of(p->name);
	dot = strrchr(p->base, '.');
	if ((p->stem = rail_strdup(p->base)) == NULL) {
		path_clear(p);
		return NULL;
	}
	if (dot != NULL && dot != p->base)
		p->stem[dot - p->base] = '\0';
	return p;
}

/* The realpath of the recording (raw and composed), asked once. */
static const char *
path_real(struct mf_path *p)
{
	if (!p->resolved) {
		p->resolved = 1;
		if ((p->real = realpath(p->path, NULL)) != NULL &&
		    (p->real_nfc = rail_utf8_nfc(p->real)) == NULL) {
			free(p->real);
			p->real = NULL;
		}
	}
	return p->real;
}

/* The recording's composed realpath relative to the current folder, or
 * NULL when it lies outside (path_real first). */
static const char *
relative(struct mf_path *p)
{
	size_t n;

	if (!p->cwd_done) {
		char cwd[PATH_MAX];

		p->cwd_done = 1;
		if (getcwd(cwd, sizeof cwd) != NULL)
			p->cwd = rail_utf8_nfc(cwd);
	}
	if (p->cwd == NULL || p->real_nfc == NULL)
		return NULL;
	n = strlen(p->cwd);
	return strncmp(p->real_nfc, p->cwd, n) == 0 && p->real_nfc[n] == '/' ?
	    p->real_nfc + n + 1 : NULL;
}

/* Whether row i names the recording p (see metafile.h). */
static int
row_names(const rail_metafile *m, size_t i, struct mf_path *p)
{
	struct mf_rowname *r = &m->rn[i];
	const char *c = r->name, *rp, *rel;

	if (strcmp(c, p->name) == 0)
		return 1;
	if (strchr(c, '/') == NULL && (strcmp(c, p->base) == 0 ||
	    strcmp(c, p->stem) == 0))
		return 1;
	/* The same file by another path relative to the current folder
	 * ("runs/../runs/a.wav"), or an absolute one. */
	if (strcmp(r->base, p->base) != 0 || (rp = path_real(p)) == NULL)
		return 0;
	if (!r->resolved) {
		r->resolved = 1;
		r->real = realpath(dotless(m->cell[i][m->fcol]), NULL);
	}
	if (r->real != NULL)
		return strcmp(r->real, rp) == 0;
	/* A cell that names no file as written: composed otherwise
	 * (a decomposed folder name on disk), against the recording's. */
	if (*c == '/')
		return strcmp(c, p->real_nfc) == 0;
	return (rel = relative(p)) != NULL && strcmp(rel, c) == 0;
}

struct rows {
	size_t *v, n, cap;
};

/*
 * Add to *out the rows of idx (n of them, sorted by key) whose key is s
 * and that name p; -1 without memory.
 */
static int
add_rows(const rail_metafile *m, const size_t *idx, size_t n,
    const char *(*key)(const rail_metafile *, size_t), const char *s,
    struct mf_path *p, struct rows *out)
{
	size_t lo = 0, hi = n, mid, *q;

	if (s == NULL)
		return 0;
	while (lo < hi) {
		mid = (lo + hi) / 2;
		if (strcmp(key(m, idx[mid]), s) < 0)
			lo = mid + 1;
		else
			hi = mid;
	}
	for (; lo < n && strcmp(key(m, idx[lo]), s) == 0; lo++) {
		if (!row_names(m, idx[lo], p))
			continue;
		if (out->n == out->cap) {
			out->cap = out->cap ? 2 * out->cap : 8;
			if ((q = rail_realloc(out->v, out->cap * sizeof *q)) ==
			    NULL)
				return -1;
			out->v = q;
		}
		out->v[out->n++] = idx[lo];
	}
	return 0;
}

static int
cmp_size(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;

	return (i > j) - (i < j);
}

/*
 * The rows that name the recording p, in the table's order, into *out
 * (allocated; caller frees), found by exact lookups: its name, base name
 * and stem among the rows' names, its realpath among theirs, and (for a
 * cell that names no file as written) its composed realpath, absolute or
 * relative to the current folder.  Their number, or -1 without memory.
 */
static long
naming_rows(const rail_metafile *m, struct mf_path *p, size_t **out)
{
	const struct mf_index *x = m->ix;
	struct rows r = { NULL, 0, 0 };
	size_t i, k;
	int rc;

	rc = add_rows(m, x->byname, x->nbyname, key_name, p->name, p, &r);
	if (rc == 0 && strcmp(p->base, p->name) != 0)
		rc = add_rows(m, x->byname, x->nbyname, key_name, p->base, p,
		    &r);
	if (rc == 0 && strcmp(p->stem, p->base) != 0)
		rc = add_rows(m, x->byname, x->nbyname, key_name, p->stem, p,
		    &r);
	if (rc == 0 && path_real(p) != NULL) {
		if ((rc = index_real(m)) == 0)
			rc = add_rows(m, x->byreal, x->nbyreal, key_real,
			    p->real, p, &r);
		if (rc == 0)
			rc = add_rows(m, x->byname, x->nbyname, key_name,
			    p->real_nfc, p, &r);
		if (rc == 0)
			rc = add_rows(m, x->byname, x->nbyname, key_name,
			    relative(p), p, &r);
	}
	if (rc < 0) {
		free(r.v);
		return -1;
	}
	if (r.n > 1)
		qsort(r.v, r.n, sizeof *r.v, cmp_size);
	for (i = k = 0; i < r.n; i++)
		if (k == 0 || r.v[k - 1] != r.v[i])
			r.v[k++] = r.v[i];
	*out = r.v;
	return (long)k;
}

int
rail_metafile_names(const rail_metafile *m, size_t i, const char *path)
{
	struct mf_path *p;

	if (m->rn == NULL || (p = path_info(m, path)) == NULL) {
		rail_error_clear();
		return 0;
	}
	return row_names(m, i, p);
}

int
rail_metafile_bind(rail_metafile *m, char *const *paths, size_t n)
{
	size_t a, k, *rows, *by;
	struct mf_path *p;
	long nr;

	if (m->nrows == 0)
		return 0;
	if ((by = rail_calloc(m->nrows, sizeof *by)) == NULL)
		return -1;
	for (a = 0; a < n; a++) {
		if ((p = path_info(m, paths[a])) == NULL ||
		    (nr = naming_rows(m, p, &rows)) < 0) {
			free(by);
			return -1;
		}
		for (k = 0; k < (size_t)nr; k++) {
			size_t i = rows[k];

			if (m->given[i] && strcmp(paths[by[i]], paths[a]) != 0) {
				rail_fail("line %ld names both %s and %s",
				    m->line[i], paths[by[i]], paths[a]);
				free(rows);
				free(by);
				return -1;
			}
			if (!m->given[i])
				by[i] = a;
			m->given[i] = 1;
		}
		free(rows);
	}
	free(by);
	return 0;
}

int
rail_metafile_given(const rail_metafile *m, size_t i)
{
	return m->given != NULL && m->given[i];
}

/* Row i's start in seconds from the recording's start (origin: the ISO
 * time of its first sample); 0 and *s, or -1 when it cannot be. */
static int
row_start(const rail_metafile *m, size_t i, const char *origin, double *s)
{
	const char *v = m->cell[i][m->scol];
	long d, d0;
	double sod, sod0;
	int nd;

	if (rail_iso_time(v, &d, &sod, &nd) == 0) {
		if (origin == NULL || rail_iso_time(origin, &d0, &sod0, &nd) < 0)
			return -1;
		*s = (double)(d - d0) * 86400 + (sod - sod0);
		return 0;
	}
	return rail_quantity_parse(v, "s", s);
}

int
rail_metafile_match(rail_metafile *m, const char *path,
    double start_s, double end_s, const char *origin, size_t *row)
{
	size_t i, k, found = 0, plain = 0, fi = 0, pi = 0, *rows = NULL;
	struct mf_path *p;
	long nr = 0;
	double s;
	int rc = 0;

	if (m->nrows == 0)
		return 0;
	if ((p = path_info(m, path)) == NULL ||
	    (nr = naming_rows(m, p, &rows)) < 0)
		return -1;
	/* Without memory the rows are not tracked: only a warning is lost. */
	if (m->seen == NULL && (m->seen = rail_calloc(m->nrows, 1)) == NULL)
		rail_error_clear();
	for (k = 0; k < (size_t)nr; k++) {
		i = rows[k];
		if (m->seen != NULL && m->seen[i] == 0)
			m->seen[i] = 1;
		if (m->scol >= 0 && m->cell[i][m->scol] != NULL) {
			if (row_start(m, i, origin, &s) < 0) {
				rail_error_clear();
				continue;
			}
			if (!(s >= start_s && s <= end_s))
				continue;
			if (found++ == 0)
				fi = i;
			else {
				rc = rail_fail("lines %ld and %ld of the "
				    "meta-file both start in %.6g..%.6g s",
				    m->line[fi], m->line[i], start_s, end_s);
				goto out;
			}
		} else if (plain++ == 0)
			pi = i;
		else {
			rc = rail_fail("lines %ld and %ld of the meta-file both "
			    "name it", m->line[pi], m->line[i]);
			goto out;
		}
	}
	if (found) {
		*row = fi;
		if (m->seen != NULL)
			m->seen[fi] = 2;
		rc = 1;
	} else if (plain) {
		*row = pi;
		rc = 1;
	}
out:
	free(rows);
	return rc;
}

long
rail_metafile_timed(rail_metafile *m, const char *path, const char *origin,
    long *unplaced)
{
	struct mf_path *p;
	size_t *rows = NULL;
	long nr, k, n = 0;
	double s;

	*unplaced = 0;
	if (m->nrows == 0 || m->scol < 0)
		return 0;
	if ((p = path_info(m, path)) == NULL ||
	    (nr = naming_rows(m, p, &rows)) < 0)
		return -1;
	for (k = 0; k < nr; k++) {
		if (m->cell[rows[k]][m->scol] == NULL)
			continue;
		n++;
		if (row_start(m, rows[k], origin, &s) < 0) {
			rail_error_clear();
			(*unplaced)++;
		}
	}
	free(rows);
	return n;
}

int
rail_metafile_missed(const rail_metafile *m, size_t i)
{
	return m->seen != NULL && m->seen[i] == 1 && m->scol >= 0 &&
	    m->cell[i][m->scol] != NULL;
}
