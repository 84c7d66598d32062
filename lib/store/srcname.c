/*
 * The record names of a run's sources (srcname.h).
 */
#include "srcname.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "escape.h"
#include "rail.h"
#include "store.h"

int
rail_source_stem(const char *path, char *buf, size_t size)
{
	const char *b = strrchr(path, '/'), *dot;
	char *e;
	size_t n;

	if (strcmp(path, "-") == 0) {
		snprintf(buf, size, "stdin");
		return 0;
	}
	b = b ? b + 1 : path;
	dot = strrchr(b, '.');
	n = dot != NULL && dot != b ? (size_t)(dot - b) : strlen(b);
	/* Escaped as the store escapes names (rail-store(5), Names), and cut
	 * to fit before an escape, never inside one. */
	if ((e = rail_malloc(3 * n + 1)) == NULL)
		return -1;
	n = rail_escape_n(b, n, RAIL_ESC_PERCENT | RAIL_ESC_NOT_UTF8 |
	    RAIL_ESC_LEAD, e);
	if (n >= size)
		n = size - 1;
	if (n >= 1 && e[n - 1] == '%')
		n -= 1;
	else if (n >= 2 && e[n - 2] == '%')
		n -= 2;
	snprintf(buf, size, "%.*s", (int)n, e);
	free(e);
	return 0;
}

/* The stem of a source as its stem, allocated. */
static char *
stem_dup(const char *path)
{
	char stem[PATH_MAX];

	if (rail_source_stem(path, stem, sizeof stem) < 0)
		return NULL;
	return rail_strdup(stem);
}

/*
 * The stem of a source given as path, by the store's rule from the
 * current directory (rail-store(5), Names): its canonical path relative
 * to the current directory, or absolute without its '/', without the
 * extension.  Allocated.
 */
static char *
path_stem(const char *path, const char *canon)
{
	char cwd[PATH_MAX], *s;
	const char *rel = canon + 1;
	size_t n;

	if (getcwd(cwd, sizeof cwd) != NULL && strcmp(cwd, "/") != 0 &&
	    strncmp(canon, cwd, (n = strlen(cwd))) == 0 && canon[n] == '/')
		rel = canon + n + 1;
	if (*rel != '\0' && (s = rail_store_path_name(rel)) != NULL)
		return s;
	/* No name of its path: its stem, as before. */
	rail_error_clear();
	return stem_dup(path);
}

struct src {
	size_t i;		/* in paths */
	char **stem;		/* its stem, where the caller gets it */
	char *canon;		/* realpath, or the path as given */
};

static int
src_cmp(const void *x, const void *y)
{
	const struct src *a = x, *b = y;
	int c = strcmp(*a->stem, *b->stem);

	return c != 0 ? c : (a->i > b->i) - (a->i < b->i);
}

/* The canonical paths of v[i..j), and whether they differ. */
static int
canonical(char *const *paths, struct src *v, size_t i, size_t j)
{
	size_t k;
	char *rp;
	int distinct = 0;

	for (k = i; k < j; k++) {
		const char *a = paths[v[k].i];

		rp = strcmp(a, "-") == 0 ? NULL : realpath(a, NULL);
		v[k].canon = rail_strdup(rp != NULL ? rp : a);
		free(rp);
		if (v[k].canon == NULL)
			return -1;
		if (strcmp(v[k].canon, v[i].canon) != 0)
			distinct = 1;
	}
	return distinct;
}

/* Sources of one stem named by their paths, when they are distinct. */
static int
by_path(char *const *paths, struct src *v, size_t n)
{
	size_t i, j, k;
	int distinct;

	for (i = 0; i < n; i = j) {
		for (j = i + 1; j < n && strcmp(*v[j].stem, *v[i].stem) == 0;
		    j++)
			;
		if (j - i < 2)
			continue;
		if ((distinct = canonical(paths, v, i, j)) < 0)
			return -1;
		for (k = i; distinct && k < j; k++) {
			if (strcmp(paths[v[k].i], "-") == 0 ||
			    v[k].canon[0] != '/')
				continue;
			free(*v[k].stem);
			if ((*v[k].stem = path_stem(paths[v[k].i],
			    v[k].canon)) == NULL)
				return -1;
		}
	}
	return 0;
}

/* Stems still shared by different sources: the later get in msg the
 * path of the first. */
static int
still_shared(char *const *paths, struct src *v, size_t n, char **msg)
{
	size_t i, j;

	for (i = 0; i < n; i = j)
		for (j = i + 1; j < n && strcmp(*v[j].stem, *v[i].stem) == 0;
		    j++)
			if ((v[j].canon == NULL || v[i].canon == NULL ||
			    strcmp(v[j].canon, v[i].canon) != 0) &&
			    (msg[v[j].i] = rail_strdup(paths[v[i].i])) == NULL)
				return -1;
	return 0;
}

char **
rail_source_stems(char *const *paths, size_t n, int stored, char ***why)
{
	struct src *v;
	char **out, **msg;
	size_t i;
	int rc = -1;

	out = rail_calloc(n + 1, sizeof *out);
	msg = rail_calloc(n + 1, sizeof *msg);
	v = rail_calloc(n + 1, sizeof *v);
	if (out == NULL || msg == NULL || v == NULL)
		goto done;
	for (i = 0; i < n; i++) {
		if ((out[i] = stem_dup(paths[i])) == NULL)
			goto done;
		v[i].i = i;
		v[i].stem = &out[i];
	}
	qsort(v, n, sizeof *v, src_cmp);
	if (by_path(paths, v, n) < 0)
		goto done;
	qsort(v, n, sizeof *v, src_cmp);
	if (still_shared(paths, v, n, msg) < 0)
		goto done;
	for (i = 0; i < n; i++) {
		if (msg[i] != NULL && stored) {
			free(msg[i]);
			msg[i] = NULL;
		} else if (msg[i] != NULL) {
			free(out[i]);
			out[i] = NULL;
		}
	}
	rc = 0;
done:
	for (i = 0; v != NULL && i < n; i++)
		free(v[i].canon);
	free(v);
	if (rc < 0) {
		rail_source_stems_free(out, out != NULL ? n : 0);
		rail_source_stems_free(msg, msg != NULL ? n : 0);
		return NULL;
	}
	*why = msg;
	return out;
}

void
rail_source_stems_free(char **v, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		free(v[i]);
	free(v);
}

struct file_id {
	dev_t dev;
	ino_t ino;
	size_t i;		/* in paths */
};

static int
file_id_cmp(const void *x, const void *y)
{
	const struct file_id *a = x, *b = y;

	if (a->dev != b->dev)
		return a->dev < b->dev ? -1 : 1;
	if (a->ino != b->ino)
		return a->ino < b->ino ? -1 : 1;
	return (a->i > b->i) - (a->i < b->i);
}

int *
rail_same_files(char *const *paths, size_t n)
{
	struct file_id *v = rail_calloc(n + 1, sizeof *v);
	int *first = rail_calloc(n + 1, sizeof *first);
	struct stat sb;
	size_t i, j, m = 0;

	if (v == NULL || first == NULL) {
		free(v);
		free(first);
		return NULL;
	}
	for (i = 0; i < n; i++) {
		first[i] = -1;
		if (strcmp(paths[i], "-") != 0 && stat(paths[i], &sb) == 0 &&
		    S_ISREG(sb.st_mode)) {
			v[m].dev = sb.st_dev;
			v[m].ino = sb.st_ino;
			v[m++].i = i;
		}
	}
	qsort(v, m, sizeof *v, file_id_cmp);
	for (i = 0; i < m; i = j)
		for (j = i + 1; j < m && v[j].dev == v[i].dev &&
		    v[j].ino == v[i].ino; j++)
			first[v[j].i] = (int)v[i].i;
	free(v);
	return first;
}
