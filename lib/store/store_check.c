/*
 * store_check.c: railstore check.  Every record is opened and read whole
 * (a record that cannot be is damaged); a record with a psd but without
 * its peaks or matches is incomplete (a pipeline interrupted after
 * railwelch -o); with a list of inputs, each recording must have a
 * record and each of its records all three tables.
 *
 * What writers leave is judged by their locks (rail-store(5), Crash
 * safety), never by its look alone.  A record file that the index does
 * not name is renamed into place and linked under the store's lock, in
 * one transaction: such a file seen without the lock may be a live
 * writer's, so it is looked at again under that lock taken shared (the
 * few milliseconds of a writer's transaction, waited for), against the
 * index read afresh.  Files in .tmp are a live writer's while any writer
 * holds .tmp's shared lock; they are a dead writer's, records it wrote
 * but never stored, only when .tmp can be locked exclusive at once.
 */
#include "store.h"
#include "store_int.h"

#include <sys/file.h>
#include <sys/stat.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>

#include "sha256.h"

struct chk {
	const char *store;
	void (*report)(void *arg, int kind, const char *what,
	    const char *msg);
	void *arg;
	struct rail_check_counts *n;
};

static void
say(const struct chk *k, int kind, const char *what, const char *msg)
{
	k->report(k->arg, kind, what, msg);
}

static int
bsearch_has(const struct strv *sv, const char *s)
{
	return sv->n > 0 && bsearch(&s, sv->v, sv->n, sizeof *sv->v,
	    rail_store_cmpstr) != NULL;
}

/* Files under STORE.d (but its dot files: .lock, .reclock, .tmp) that no
 * record names, added to out; known is sorted.  -1 when memory runs out
 * (a file left out of out would be a stray never told, one put in
 * wrongly a linked file called a stray). */
static int
orphans(const char *dir, const char *rel, const struct strv *known,
    struct strv *out)
{
	char *path = *rel ? rail_store_strfmt("%s/%s", dir,
	    rel) : rail_strdup(dir);
	DIR *d;
	struct dirent *e;
	int rc = 0;

	if (path == NULL)
		return -1;
	if ((d = opendir(path)) == NULL) {
		free(path);
		return 0;
	}
	while (rc == 0 && (e = readdir(d)) != NULL) {
		char *sub, *full;
		struct stat st;

		if (e->d_name[0] == '.')
			continue;
		sub = *rel ? rail_store_strfmt("%s/%s", rel, e->d_name) :
		    rail_strdup(e->d_name);
		full = sub ? rail_store_strfmt("%s/%s", dir, sub) : NULL;
		if (full == NULL)
			rc = -1;
		else if (lstat(full, &st) == 0) {
			if (S_ISDIR(st.st_mode))
				rc = orphans(dir, sub, known, out);
			else if (!bsearch_has(known, sub))
				rc = rail_store_strv_add(out, sub);
		}
		free(full);
		free(sub);
	}
	closedir(d);
	free(path);
	return rc;
}

/* The record files the index names now, sorted (relative to STORE.d). */
static int
known_files(const char *store, struct strv *known)
{
	struct rctx c;
	struct strv recs = { 0 };
	size_t i;

	if (rail_store_begin_read(&c, store) < 0)
		return -1;
	if (rail_store_list_records(&c, &recs) < 0) {
		rail_store_end_read(&c);
		return -1;
	}
	for (i = 0; i < recs.n; i++) {
		char *rel = rail_store_record_relpath(recs.v[i]);

		if (rel == NULL || rail_store_strv_add(known, rel) < 0) {
			free(rel);
			rail_store_strv_free(&recs);
			rail_store_end_read(&c);
			return -1;
		}
		free(rel);
	}
	rail_store_strv_free(&recs);
	rail_store_end_read(&c);
	if (known->n > 0)
		qsort(known->v, known->n, sizeof *known->v, rail_store_cmpstr);
	return 0;
}

/*
 * The store's lock, shared, waited for as long as a writer's update of
 * the index takes (milliseconds), but no longer than LOCK_WAIT_S: a
 * writer stopped (SIGSTOP) or stuck on a dead file server must not hang
 * the check.  1 when taken.
 */
#define LOCK_WAIT_S 10
static int
lock_shared(int fd)
{
	struct timespec ts = { 0, 20 * 1000 * 1000 };
	int i;

	for (i = 0; i < LOCK_WAIT_S * 50; i++) {
		if (flock(fd, LOCK_SH | LOCK_NB) == 0)
			return 1;
		if (errno != EWOULDBLOCK && errno != EINTR)
			return 0;
		nanosleep(&ts, NULL);
	}
	return 0;
}

/*
 * Why the candidates could not be looked at again under the lock, in the
 * note each of them gets: the lock file would not open, the lock was not
 * given within LOCK_WAIT_S, or the index would not read again.
 */
static char *
unsure_note(const char *why)
{
	return rail_store_strfmt("file not in the index (left by an "
	    "interrupted writer, or one at work: %s; harmless)", why);
}

/*
 * The candidates (files no record named when the records were read)
 * looked at again under the store's lock, shared: a writer links what it
 * renames into place before it lets the lock go, so what the index still
 * does not name then is a dead writer's.  Without the lock (a store one
 * may read but not lock), the old look is all there is, and is said so,
 * with the reason.  -1 when memory runs out.
 */
static int
strays(const struct chk *k, const struct spath *sp, struct strv *cand)
{
	struct strv known = { 0 }, now = { 0 };
	char *lock = rail_store_strfmt("%s/.lock", sp->dir), *note = NULL;
	int fd, err = 0, rc = 0, unsure = 1;
	size_t i;

	if (lock == NULL)
		return -1;
	fd = open(lock, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
	err = errno;
	free(lock);
	if (fd < 0) {
		char why[300];

		snprintf(why, sizeof why, "the store's lock file .lock could "
		    "not be opened: %s", strerror(err));
		note = unsure_note(why);
	} else if (!lock_shared(fd))
		note = unsure_note("the store's lock could not be taken "
		    "within 10 s");
	else if (known_files(sp->name, &known) < 0) {
		char why[512];

		snprintf(why, sizeof why, "the index could not be read "
		    "again under the store's lock: %s", rail_error());
		note = unsure_note(why);
	} else {
		/* Still there, and still not linked. */
		unsure = 0;
		for (i = 0; rc == 0 && i < cand->n; i++) {
			char *full = rail_store_strfmt("%s/%s", sp->dir,
			    cand->v[i]);

			if (full == NULL)
				rc = -1;
			else if (access(full, F_OK) == 0 &&
			    !bsearch_has(&known, cand->v[i]))
				rc = rail_store_strv_add(&now, cand->v[i]);
			free(full);
		}
	}
	if (fd >= 0)
		close(fd);	/* the lock with it */
	if (unsure && note == NULL)
		rc = -1;	/* out of memory for the note */
	for (i = 0; rc == 0 && unsure && i < cand->n; i++)
		rc = rail_store_strv_add(&now, cand->v[i]);
	for (i = 0; rc == 0 && i < now.n; i++)
		say(k, RAIL_CHECK_STRAY, now.v[i], unsure ? note :
		    "file not in the index (left by an interrupted writer; "
		    "harmless)");
	free(note);
	rail_store_strv_free(&known);
	rail_store_strv_free(&now);
	if (rc == 0)
		rail_error_clear();
	return rc;
}

/* What a record file in .tmp holds: its record's source and channel. */
static char *
tmp_what(const char *path)
{
	hid_t f = rail_store_h5open(path, 0), g = -1;
	struct rec *r = NULL;
	const char *src = NULL, *ch = NULL;
	char *s;

	if (f >= 0 && (g = H5Gopen2(f, "/", H5P_DEFAULT)) >= 0)
		r = rail_store_read_rec_only(g, ".tmp", "", 0);
	if (r != NULL) {
		src = rail_block_get(r->meta, "source");
		ch = rail_block_get(r->meta, "channel");
	}
	if (src != NULL)
		s = rail_store_strfmt("a record of %s%s%s", src,
		    ch ? ", channel " : "", ch ? ch : "");
	else
		s = rail_strdup("a file");
	rail_store_rec_free(r);
	if (g >= 0)
		H5Gclose(g);
	if (f >= 0)
		H5Fclose(f);
	rail_error_clear();
	return s;
}

/*
 * The files of .tmp, when no writer is at work (its lock taken exclusive
 * at once, and held while they are read, so that no writer starts
 * meanwhile): records that a writer wrote and died before storing, for
 * example railwelch -o when the tool it fed left.  With a writer at work
 * they may be its own: one note says so.  -1 when memory runs out.
 */
static int
tmp_left(const struct chk *k, const struct spath *sp)
{
	int fd = open(sp->tmp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
	struct strv files = { 0 };
	struct dirent *e;
	struct stat st;
	DIR *d;
	size_t i;
	int rc = 0;

	if (fd < 0)
		return 0;
	if (flock(fd, LOCK_EX | LOCK_NB) < 0) {
		close(fd);
		k->n->busy = 1;
		say(k, RAIL_CHECK_BUSY, ".tmp", "a writer is at work: the "
		    "records it has not stored yet are not counted");
		return 0;
	}
	if ((d = opendir(sp->tmp)) != NULL) {
		while (rc == 0 && (e = readdir(d)) != NULL)
			if (e->d_name[0] != '.' && fstatat(fd, e->d_name, &st,
			    AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode))
				rc = rail_store_strv_add(&files, e->d_name);
		closedir(d);
	}
	if (rc < 0) {
		close(fd);
		rail_store_strv_free(&files);
		return -1;
	}
	if (files.n > 0)
		qsort(files.v, files.n, sizeof *files.v, rail_store_cmpstr);
	for (i = 0; i < files.n; i++) {
		char *p = rail_store_strfmt("%s/%s", sp->tmp, files.v[i]);
		char *what = p ? tmp_what(p) : NULL;
		char *rel = rail_store_strfmt(".tmp/%s", files.v[i]);
		char *msg = rail_store_strfmt("incomplete: %s, written but "
		    "never stored: its writer ended first (the next writer "
		    "removes the file; run the pipeline again on that "
		    "source)", what ? what : "a file");

		k->n->incomplete++;
		say(k, RAIL_CHECK_INCOMPLETE, rel ? rel : files.v[i],
		    msg ? msg : "incomplete: written but never stored");
		free(msg);
		free(rel);
		free(what);
		free(p);
	}
	close(fd);
	rail_store_strv_free(&files);
	return 0;
}

/* The three tables of a processed record (rail_store_derivation). */
static const char *const wanted[] = { "psd", "peaks", "matches" };
#define NWANTED 3

/* Which of psd, peaks, matches r has (bits 1, 2, 4). */
static unsigned
tables_of(const struct rec *r)
{
	unsigned has = 0;
	size_t j;

	for (j = 0; j < NWANTED; j++)
		if (rail_store_rec_find(r, wanted[j]) >= 0)
			has |= 1u << j;
	return has;
}

/* "peaks, matches": the tables missing from has, in buf. */
static const char *
missing(unsigned has, char *buf, size_t size)
{
	size_t j, len = 0;

	buf[0] = '\0';
	for (j = 0; j < NWANTED; j++)
		if (!(has & 1u << j) && len < size)
			len += (size_t)snprintf(buf + len, size - len, "%s%s",
			    len ? " or " : "", wanted[j]);
	return buf;
}

/* A record of a source, for the inputs' check. */
struct srec {
	char *canon;		/* source_path */
	char *sha;		/* source_sha256, or NULL */
	char *name;
	unsigned has;		/* tables_of */
	int claimed;		/* found by content for an input */
};

struct srecs {
	struct srec *v;
	size_t n, cap;
};

static int
srec_cmp(const void *a, const void *b)
{
	return strcmp(((const struct srec *)a)->canon,
	    ((const struct srec *)b)->canon);
}

static int
srec_add(struct srecs *s, const char *name, const struct rec *r)
{
	const char *c = rail_block_get(r->meta, "source_path");
	const char *h = rail_block_get(r->meta, "source_sha256");
	struct srec *e;

	if (c == NULL || c[0] != '/')
		return 0;	/* no file's record (a campaign summary) */
	if (s->n == s->cap) {
		size_t cap = s->cap ? 2 * s->cap : 64;
		struct srec *v = rail_realloc(s->v, cap * sizeof *v);

		if (v == NULL)
			return -1;
		s->v = v;
		s->cap = cap;
	}
	e = &s->v[s->n];
	e->canon = rail_strdup(c);
	e->sha = h ? rail_strdup(h) : NULL;
	e->name = rail_strdup(name);
	e->has = tables_of(r);
	e->claimed = 0;
	if (e->canon == NULL || e->name == NULL || (h && e->sha == NULL)) {
		free(e->canon);
		free(e->sha);
		free(e->name);
		return -1;
	}
	s->n++;
	return 0;
}

static void
srecs_free(struct srecs *s)
{
	size_t i;

	for (i = 0; i < s->n; i++) {
		free(s->v[i].canon);
		free(s->v[i].sha);
		free(s->v[i].name);
	}
	free(s->v);
}

/* The records of one input's source in s (sorted by canon): first, count. */
static size_t
srec_range(const struct srecs *s, const char *canon, size_t *count)
{
	size_t lo = 0, hi = s->n, end;

	while (lo < hi) {
		size_t m = lo + (hi - lo) / 2;

		if (strcmp(s->v[m].canon, canon) < 0)
			lo = m + 1;
		else
			hi = m;
	}
	for (end = lo; end < s->n && strcmp(s->v[end].canon, canon) == 0;
	    end++)
		;
	*count = end - lo;
	return lo;
}

/*
 * Finding a record by its source's content, for a store moved with its
 * recordings: only when no record's source_path names a file any more
 * (else a recording that was never processed but whose bytes equal a
 * stored one's, a silent or dead-channel recording, would be taken for
 * it), and each source's records for one input only.  The records with a
 * source_sha256, sorted by it once; cur[lo] is where the search of the
 * run of one digest starting at lo goes on (its first ones claimed).
 */
struct byhash {
	int state;		/* 0 not decided yet, 1 in use, -1 not */
	struct srec **v;
	size_t *cur;
	size_t n;
};

static int
srecp_sha_cmp(const void *a, const void *b)
{
	const struct srec *x = *(struct srec *const *)a;
	const struct srec *y = *(struct srec *const *)b;
	int c = strcmp(x->sha, y->sha);

	return c ? c : strcmp(x->canon, y->canon);
}

/* 1 when no record's source (s sorted by it) is there any more. */
static int
sources_gone(const struct srecs *s)
{
	size_t i;

	for (i = 0; i < s->n; i++) {
		if (i > 0 && strcmp(s->v[i].canon, s->v[i - 1].canon) == 0)
			continue;
		if (access(s->v[i].canon, F_OK) == 0 ||
		    (errno != ENOENT && errno != ENOTDIR))
			return 0;
	}
	return 1;
}

static void
byhash_build(struct byhash *h, struct srecs *s)
{
	size_t i;

	h->state = -1;
	if (!sources_gone(s))
		return;
	h->v = rail_calloc(s->n ? s->n : 1, sizeof *h->v);
	h->cur = rail_calloc(s->n ? s->n : 1, sizeof *h->cur);
	if (h->v == NULL || h->cur == NULL)
		return;		/* found by path only */
	for (i = 0; i < s->n; i++)
		if (s->v[i].sha != NULL)
			h->v[h->n++] = &s->v[i];
	if (h->n > 0)
		qsort(h->v, h->n, sizeof *h->v, srecp_sha_cmp);
	h->state = 1;
}

static void
byhash_free(struct byhash *h)
{
	free(h->v);
	free(h->cur);
}

/* The records (first, *n) of the first source not claimed yet whose
 * content has the digest hex, now claimed; *n 0 when none. */
static size_t
byhash_claim(struct byhash *h, struct srecs *s, const char *hex, size_t *n)
{
	size_t lo = 0, hi = h->n, i, first;

	*n = 0;
	while (lo < hi) {
		size_t m = lo + (hi - lo) / 2;

		if (strcmp(h->v[m]->sha, hex) < 0)
			lo = m + 1;
		else
			hi = m;
	}
	if (lo == h->n || strcmp(h->v[lo]->sha, hex) != 0)
		return 0;
	for (i = h->cur[lo] > lo ? h->cur[lo] : lo; i < h->n &&
	    strcmp(h->v[i]->sha, hex) == 0 && h->v[i]->claimed; i++)
		;
	h->cur[lo] = i;
	if (i == h->n || strcmp(h->v[i]->sha, hex) != 0)
		return 0;
	first = srec_range(s, h->v[i]->canon, n);
	for (i = first; i < first + *n; i++)
		s->v[i].claimed = 1;
	return first;
}

/* One input: complete, or said why not (1). */
static int
check_input(const struct chk *k, struct srecs *s, struct byhash *h,
    const char *input)
{
	rail_block *b = rail_block_new("input", "input");
	char *canon = NULL, *msg = NULL, hex[65], miss[40];
	size_t first, n, i;
	int bad = 0;

	if (b == NULL || rail_block_set(b, "source", input) < 0 ||
	    (canon = rail_store_canonical_source(b)) == NULL) {
		rail_block_free(b);
		say(k, RAIL_CHECK_INPUT, input, rail_error());
		return 1;
	}
	rail_block_free(b);
	first = srec_range(s, canon, &n);
	if (n == 0 && h->state == 0)
		byhash_build(h, s);
	if (n == 0 && h->state == 1 && access(input, R_OK) == 0 &&
	    rail_sha256_file(input, hex) == 0)
		first = byhash_claim(h, s, hex, &n);	/* a moved store */
	rail_error_clear();
	if (n == 0) {
		msg = rail_strdup(access(input, F_OK) == 0 ? "no record: not "
		    "stored (its pipeline failed or never ran on it)" :
		    "no record, and no such file (a name mistyped, or the "
		    "file moved)");
		bad = 1;
	} else
		for (i = first; i < first + n; i++) {
			const struct srec *e = &s->v[i];
			char *m;

			if (e->has == 7)
				continue;
			m = rail_store_strfmt("%s%s record %s has no %s",
			    msg ? msg : "incomplete:", msg ? ";" : "",
			    e->name, missing(e->has, miss, sizeof miss));
			free(msg);
			msg = m;
			bad = 1;
		}
	if (bad)
		say(k, RAIL_CHECK_INPUT, input, msg ? msg : "incomplete");
	free(msg);
	free(canon);
	return bad;
}

int
rail_store_check_complete(const char *store, const char *const *inputs,
    size_t ninputs, void (*report)(void *arg, int kind, const char *what,
    const char *msg), void *arg, struct rail_check_counts *counts)
{
	struct chk k = { store, report, arg, counts };
	struct rctx c;
	struct strv recs = { 0 }, known = { 0 }, cand = { 0 };
	struct srecs s = { 0 };
	struct byhash h = { 0 };
	size_t i;
	char miss[40];
	int rc = 0;

	memset(counts, 0, sizeof *counts);
	if (rail_store_begin_read(&c, store) < 0)
		return -1;
	if (rail_store_list_records(&c, &recs) < 0) {
		rail_store_end_read(&c);
		return -1;
	}
	counts->records = recs.n;
	for (i = 0; i < recs.n; i++) {
		struct rec *r;
		char *rel, *msg;
		unsigned has;

		/* The file a link names is never a stray, even damaged. */
		if ((rel = rail_store_record_relpath(recs.v[i])) == NULL ||
		    rail_store_strv_add(&known, rel) < 0) {
			free(rel);
			rc = -1;
			break;
		}
		free(rel);
		if ((r = rail_store_load_record_bare(c.fid, &c.sp, c.layout,
		    recs.v[i])) == NULL) {
			say(&k, RAIL_CHECK_DAMAGED, recs.v[i], rail_error());
			counts->damaged++;
			continue;
		}
		if (r->ntab == 0) {
			say(&k, RAIL_CHECK_DAMAGED, recs.v[i], "no tables");
			counts->damaged++;
		} else if (((has = tables_of(r)) & 1) && has != 7) {
			msg = rail_store_strfmt("incomplete: a psd without %s "
			    "(its pipeline was interrupted: run it again on "
			    "the record's source)", missing(has, miss,
			    sizeof miss));
			say(&k, RAIL_CHECK_INCOMPLETE, recs.v[i], msg ? msg :
			    "incomplete");
			free(msg);
			counts->incomplete++;
		}
		if (ninputs > 0 && srec_add(&s, recs.v[i], r) < 0)
			rc = -1;
		rail_store_rec_free(r);
	}
	if (c.layout == ST_INDEX && rc == 0) {
		if (known.n > 0)
			qsort(known.v, known.n, sizeof *known.v,
			    rail_store_cmpstr);
		if (orphans(c.sp.dir, "", &known, &cand) < 0 ||
		    (cand.n > 0 && strays(&k, &c.sp, &cand) < 0) ||
		    tmp_left(&k, &c.sp) < 0)
			rc = -1;
	}
	if (rc == 0 && ninputs > 0) {
		if (s.n > 0)
			qsort(s.v, s.n, sizeof *s.v, srec_cmp);
		for (i = 0; i < ninputs; i++)
			counts->inputs_incomplete += (size_t)check_input(&k,
			    &s, &h, inputs[i]);
	}
	byhash_free(&h);
	srecs_free(&s);
	rail_store_strv_free(&recs);
	rail_store_strv_free(&known);
	rail_store_strv_free(&cand);
	rail_store_end_read(&c);
	if (rc == 0)
		rail_error_clear();
	return rc;
}

/* The older interface: damaged records (1) and stray files (0) only. */
struct old_report {
	void (*report)(void *arg, const char *record, const char *msg,
	    int bad);
	void *arg;
};

static void
old_one(void *arg, int kind, const char *what, const char *msg)
{
	const struct old_report *o = arg;

	if (kind == RAIL_CHECK_DAMAGED || kind == RAIL_CHECK_STRAY)
		o->report(o->arg, what, msg, kind == RAIL_CHECK_DAMAGED);
}

int
rail_store_check(const char *store,
    void (*report)(void *arg, const char *record, const char *msg, int bad),
    void *arg)
{
	struct old_report o = { report, arg };
	struct rail_check_counts n;

	if (rail_store_check_complete(store, NULL, 0, old_one, &o, &n) < 0)
		return -1;
	return (int)n.damaged;
}
