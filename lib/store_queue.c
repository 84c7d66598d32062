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
 * a writer killed before has stored nothing of the group, and leaves only
 * files in .tmp, which the next writer removes.
 */
#include "store.h"
#include "store_int.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A group is stored when it has this many records or its first is this
 * old: a reader of the writer's stream waits no longer for a record. */
#define QUEUE_MAX 64
#define QUEUE_S 0.25

struct qitem {
	struct putop op;
	rail_block *b;
	char *pre;		/* its file in .tmp, NULL when it failed */
	char *canon;		/* its source, for names alike in the group */
	char *msg;		/* a failure, reported in order */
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
} q;

static void
item_fail(struct qitem *it)
{
	if (it->msg == NULL)
		it->msg = rail_strdup(rail_error());
	if (it->msg == NULL)
		rail_error_clear();
}

/* An earlier record of the group with k's name and another source. */
static const struct qitem *
name_taken(size_t k)
{
	const struct qitem *it = &q.v[k];
	size_t i;

	for (i = 0; i < k; i++)
		if (q.v[i].msg == NULL && q.v[i].op.final != NULL &&
		    strcmp(q.v[i].op.final, it->op.pc.final) == 0 &&
		    strcmp(q.v[i].canon, it->canon) != 0)
			return &q.v[i];
	return NULL;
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
		const struct qitem *o;

		if (it->msg != NULL)
			continue;
		if ((o = name_taken(i)) != NULL) {
			rail_fail("%s: record %s is the record of another "
			    "source (%s); not overwritten", w.sp.name,
			    o->op.final, o->canon);
			item_fail(it);
			continue;
		}
		w.pre = it->pre;
		it->pre = NULL;
		if (rail_store_put_one(&w, q.store, &it->op, 1) != 0)
			item_fail(it);
		if (w.pre != NULL) {	/* not taken: not stored */
			unlink(w.pre);
			free(w.pre);
			w.pre = NULL;
		}
	}
	commit = rail_store_index_commit(&w);
	{
		char *why = commit < 0 ? rail_strdup(rail_error()) : NULL;

		if (w.fid < 0 && (w.fid = rail_store_h5open(w.sp.abs, 0)) < 0)
			rail_fail("%s: cannot open the index", q.store);
		/*
		 * Stored is what the index leads to: a new record's link was
		 * checked by the commit, a replaced record's is checked here
		 * (the index may lead elsewhere if it was renamed meanwhile).
		 */
		for (i = 0; i < q.n; i++) {
			struct qitem *it = &q.v[i];

			if (it->msg != NULL)
				continue;
			if (commit < 0 && !it->op.verify) {
				rail_fail("%s", why != NULL ? why :
				    "the index could not be written");
				item_fail(it);
			} else if (w.fid < 0 ||
			    rail_store_verify_link(&w, w.fid,
			    it->op.final) < 0)
				item_fail(it);
		}
		free(why);
	}
	for (i = 0; i < q.n; i++)
		rail_store_put_done(&w, &q.v[i].op, q.v[i].msg == NULL);
	rail_store_end_write(&w);
}

int
rail_store_flush(void)
{
	size_t i, n = q.n;
	int rc = 0;

	if (n == 0)
		return 0;
	if (q.open)
		store_group();
	else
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
			if (it->msg != NULL) {
				rail_fail("%s", it->msg);
				rc = -1;
			}
			it->done(it->arg, it->b, it->msg != NULL ? -1 : 0);
			free(it->msg);
			free(it->canon);
		}
		free(v);
	}
	if (rail_store_sync_due() < 0)
		rc = -1;
	return rc;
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
rail_store_put_queued(const char *store, rail_block *b,
    void (*done)(void *arg, rail_block *b, int rc), void *arg)
{
	struct qitem *it;
	int rc;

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
	if (!rail_store_valid_record(rail_block_record(b))) {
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
