/*
 * store_queue.c: the records of a writer of many (railwelch -o, railstore
 * put) stored as a group.  A new record's index update copies the index,
 * which grows with the store: in a store of 10,000 records that copy was
 * most of what a record cost (rail-store(5), Crash safety).  So a queued
 * psd's file is written at once, outside the store's lock, into .tmp
 * (where no other writer's clean-up removes it: the queue holds .tmp's
 * shared flock), and the group is stored together: under one lock, each
 * record's claim and rename as rail_store_put makes them, then one index
 * update for all.  A record is stored, and reported so (done), only then:
 * a writer killed before has stored nothing of the group, and leaves files
 * in .tmp, which the next writer removes, or record files renamed into
 * place that the index does not name yet (railstore check mentions them;
 * the record's next store replaces its file).
 */
#include "store.h"
#include "store_int.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "finish.h"

/* A group is stored when it has this many records, or when its first is
 * this old at the writer's next record (or, railwelch, next read): a
 * reader of the writer's stream waits about no longer for a record. */
#define QUEUE_MAX 64
#define QUEUE_S 0.25
/* A group whose records a reader waits for (rail_store_flush_idle) is
 * stored once it has waited this many times what storing the last group
 * took (the first at once): storing then takes at most about a
 * seventeenth of the time. */
#define IDLE_RATIO 16

struct qitem {
	struct putop op;
	rail_block *b;
	char *pre;		/* its file in .tmp, NULL when it failed */
	char *canon;		/* its source, for names alike in the group */
	char *given;		/* its record name in the stream */
	int failed;
	char *msg;		/* why, reported in order (NULL: no memory) */
	void (*done)(void *arg, rail_block *b, int rc);
	void *arg;
};

static struct {
	char *store;
	struct wctx w;		/* prepared: .tmp held shared */
	int open;
	struct qitem *v;
	size_t n, cap;
	double since;
	double cost;		/* how long the last group took to store */
} q;

static void
item_fail(struct qitem *it)
{
	if (!it->failed)
		it->msg = rail_strdup(rail_error());
	it->failed = 1;
	rail_error_clear();
}

/* Whether two blocks of the group are of one source (as same_source in
 * store.c): one path, and for standard input one content. */
static int
one_source(const struct qitem *a, const struct qitem *b)
{
	const char *sa = rail_block_get(a->b, "source_sha256");
	const char *sb = rail_block_get(b->b, "source_sha256");

	if (strcmp(a->canon, b->canon) != 0)
		return 0;
	if (strcmp(a->canon, "-") == 0)
		return sa != NULL && sb != NULL && strcmp(sa, sb) == 0;
	return 1;
}

/* Whether record name a lies inside record b, or b inside a. */
static int
nested(const char *a, const char *b)
{
	size_t na = strlen(a), nb = strlen(b), n = na < nb ? na : nb;

	return na != nb && strncmp(a, b, n) == 0 &&
	    (na > nb ? a : b)[n] == '/';
}

/*
 * A name that the index cannot tell of yet: an earlier record of the
 * group with k's name and another source, or one inside or around it.
 * 0, or -1 with the message rail_store_put gives.
 */
static int
name_in_group(const struct wctx *w, size_t k)
{
	const struct qitem *it = &q.v[k], *o;
	const char *name = it->op.pc.final;
	size_t i;

	for (i = 0; i < k; i++) {
		o = &q.v[i];
		if (o->failed || o->op.final == NULL)
			continue;
		if (strcmp(o->op.final, name) == 0 && !one_source(o, it))
			return rail_store_refuse_other(w, name, o->canon);
		if (nested(o->op.final, name))
			return rail_store_refuse_nested(w, name);
	}
	return 0;
}

/* Back to what w was given before an item that failed. */
static void
pending_cut(struct wctx *w, size_t n)
{
	while (w->pending.n > n) {
		free(w->pending.v[--w->pending.n]);
		w->pending.v[w->pending.n] = NULL;
	}
	while (w->pendtarget.n > n) {
		free(w->pendtarget.v[--w->pendtarget.n]);
		w->pendtarget.v[w->pendtarget.n] = NULL;
	}
}

/* Under the store's lock: each record, then the index once. */
static void
store_group(void)
{
	struct wctx w;
	size_t i;
	int commit;

	if (rail_store_begin_write_mode(&w, q.store, 1, NULL, NULL, 0) < 0) {
		for (i = 0; i < q.n; i++)
			item_fail(&q.v[i]);
		return;
	}
	for (i = 0; i < q.n; i++) {
		struct qitem *it = &q.v[i];
		size_t np = w.pending.n < w.pendtarget.n ? w.pending.n :
		    w.pendtarget.n;

		if (it->failed)
			continue;
		if (name_in_group(&w, i) < 0) {
			item_fail(it);
			continue;
		}
		w.pre = it->pre;
		it->pre = NULL;
		if (rail_store_put_one(&w, q.store, &it->op, 1) != 0) {
			item_fail(it);
			/* none of its links: the others' commit is theirs */
			pending_cut(&w, np);
		}
		if (w.pre != NULL) {	/* not taken: not stored */
			unlink(w.pre);
			free(w.pre);
			w.pre = NULL;
		}
	}
	commit = rail_store_index_commit(&w);
	{
		char *why = commit < 0 ? rail_strdup(rail_error()) : NULL;

		if (w.fid < 0)
			w.fid = rail_store_h5open(w.sp.abs, 0);
		/*
		 * Stored is what the index leads to: a new record's link was
		 * checked by the commit, a replaced record's is checked here
		 * (the index may lead elsewhere if it was renamed meanwhile).
		 */
		for (i = 0; i < q.n; i++) {
			struct qitem *it = &q.v[i];

			if (it->failed)
				continue;
			if (commit < 0 && !it->op.verify) {
				rail_fail("%s", why != NULL ? why :
				    "the index could not be written");
				item_fail(it);
			} else if (w.fid < 0) {
				rail_fail("%s: cannot open the index",
				    q.store);
				item_fail(it);
			} else if (rail_store_verify_link(&w, w.fid,
			    it->op.final) < 0)
				item_fail(it);
		}
		free(why);
	}
	for (i = 0; i < q.n; i++)
		rail_store_put_done(&w, &q.v[i].op, !q.v[i].failed);
	rail_store_end_write(&w);
	/* The group commit to disk, if due: its failure is each stored
	 * record's, or, when none was, the writer's (rail_store_sync). */
	if (rail_store_disk_sync_due() < 0) {
		char *why = rail_strdup(rail_error());
		int told = 0;

		for (i = 0; i < q.n; i++)
			if (!q.v[i].failed) {
				rail_fail("%s", why != NULL ? why :
				    "cannot flush to disk");
				item_fail(&q.v[i]);
				told = 1;
			}
		if (!told)
			rail_store_sync_keep(why != NULL ? why :
			    "cannot flush to disk");
		free(why);
	}
}

int
rail_store_flush(void)
{
	size_t i, n = q.n;
	int rc = 0;

	if (n == 0)
		return 0;
	if (q.open) {
		double t0 = rail_store_mono_now();

		store_group();
		q.cost = rail_store_mono_now() - t0;
	} else
		for (i = 0; i < n; i++)
			item_fail(&q.v[i]);
	if (q.open)
		rail_store_end_write(&q.w);
	q.open = 0;
	/* The queue is empty before done runs: done may queue again. */
	{
		struct qitem *v = q.v;

		q.v = NULL;
		q.n = q.cap = 0;
		free(q.store);
		q.store = NULL;
		for (i = 0; i < n; i++) {
			struct qitem *it = &v[i];

			rail_store_put_done(&q.w, &it->op, 0);
			if (it->pre != NULL) {
				unlink(it->pre);
				free(it->pre);
			}
			if (it->failed) {
				/* not stored: the stream's own name */
				if (it->given != NULL && strcmp(it->given,
				    rail_block_record(it->b)) != 0 &&
				    rail_block_set_record(it->b,
				    it->given) < 0)
					rail_error_clear();
				rail_fail("%s", it->msg != NULL ? it->msg :
				    "out of memory");
				rc = -1;
			}
			it->done(it->arg, it->b, it->failed ? -1 : 0);
			free(it->msg);
			free(it->canon);
			free(it->given);
		}
		free(v);
	}
	return rc;
}

int
rail_store_sync(void)
{
	/* A queued group first (its failures went to their done), then the
	 * disk commit of everything written. */
	if (rail_store_flush() < 0)
		rail_error_clear();
	return rail_store_disk_sync();
}

int
rail_store_flush_due(void)
{
	if (q.n > 0 && (q.n >= QUEUE_MAX ||
	    rail_store_mono_now() - q.since >= QUEUE_S))
		return rail_store_flush();
	return 0;
}

int
rail_store_flush_idle(void)
{
	if (q.n > 0 && rail_store_mono_now() - q.since >= IDLE_RATIO * q.cost)
		return rail_store_flush();
	return rail_store_flush_due();
}

int
rail_store_put_queued(const char *store, rail_block *b,
    void (*done)(void *arg, rail_block *b, int rc), void *arg)
{
	struct qitem *it;
	int rc;

	/* The tool's end stores the queued group (cli_finish). */
	rail_at_finish(rail_store_sync);
	/* Anything else is stored at once, after the group, in order. */
	if (strcmp(rail_block_table(b), "psd") != 0 ||
	    (q.n > 0 && strcmp(q.store, store) != 0)) {
		int one;

		rc = rail_store_flush();
		one = rail_store_put(store, b);
		done(arg, b, one);
		return one < 0 ? -1 : rc;
	}
	if (q.n == q.cap) {
		size_t nc = q.cap ? 2 * q.cap : 16;
		struct qitem *v = rail_realloc(q.v, nc * sizeof *v);

		if (v == NULL) {
			done(arg, b, -1);
			return -1;
		}
		q.v = v;
		q.cap = nc;
	}
	if (q.n == 0) {
		if ((q.store = rail_strdup(store)) == NULL) {
			done(arg, b, -1);
			return -1;
		}
		q.since = rail_store_mono_now();
	}
	it = &q.v[q.n++];
	memset(it, 0, sizeof *it);
	it->b = b;
	it->done = done;
	it->arg = arg;
	it->op.b = it->op.pc.b = b;
	it->op.renamed = b;
	if ((it->given = rail_strdup(rail_block_record(b))) == NULL)
		item_fail(it);
	else if (!rail_store_valid_record(rail_block_record(b))) {
		rail_fail("%s: invalid record name '%s'", store,
		    rail_block_record(b));
		item_fail(it);
	} else if (!q.open && rail_store_begin_write_mode(&q.w, store, 1,
	    NULL, NULL, 2) < 0)
		item_fail(it);
	else {
		q.open = 1;
		if (rail_store_pre_psd(&q.w, &it->op.pc) < 0 ||
		    (it->canon = rail_strdup(it->op.pc.canon)) == NULL) {
			item_fail(it);
			if (q.w.pre != NULL)
				unlink(q.w.pre);
			free(q.w.pre);
		} else
			it->pre = q.w.pre;
		q.w.pre = NULL;
	}
	return rail_store_flush_due();
}
