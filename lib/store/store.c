/*
 * store.c: the HDF5 survey store (SPEC §6; the layout is in rail-store(5)).
 *
 * STORE is a small HDF5 index: its /records tree holds one external link
 * per record, to the root group of a record file STORE.d/NAME.h5.  HDF5
 * does not survive a crash in the middle of an in-place edit, so nothing
 * that a reader can see is ever edited: a record file is written whole under
 * a temporary name, flushed to disk and renamed over its final name; the
 * index is copied, the copy edited, flushed and renamed, and only when the
 * set of records changes.  rename(2) is atomic, so a reader (or the next
 * writer after a SIGKILL) finds the old file or the new one, never a mix.
 * Writers of the index are serialised by flock(2) on STORE.d/.lock, and
 * writers of one record's file by a byte of the same file
 * (rail_store_record_lock); the kernel releases both when their holder dies: no
 * stale lock, and one order (the store's before a record's), so no
 * deadlock.  Readers take no lock.
 *
 * This file stores a block: the name a source gives, the claim of a name
 * against the store, a derived table's parent, and the paths of a put (a
 * new record, a table added under the record's lock alone, a rewrite).
 * The other rooms are listed in store_int.h: attribute typing, a record
 * file's content, index transactions, reading, and merge/pack/check.
 */
#include "store.h"
#include "store_int.h"

#include <sys/stat.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "digest.h"
#include "escape.h"
#include "sha256.h"

/* ---------------------------------------------------------------- names */

/* "ch" and digits: the shape of a record's channel group. */
static int
chan_shaped(const char *s, size_t n)
{
	size_t i;

	if (n < 3 || s[0] != 'c' || s[1] != 'h')
		return 0;
	for (i = 2; i < n; i++)
		if (s[i] < '0' || s[i] > '9')
			return 0;
	return 1;
}

/* The channel of a block: its "channel", else its name's last component. */
static long
block_channel(const rail_block *b)
{
	const char *v = rail_block_get(b, "channel"), *r;
	char *e;
	long ch;

	if (v == NULL) {
		r = strrchr(rail_block_record(b), '/');
		r = r ? r + 1 : rail_block_record(b);
		if (!chan_shaped(r, strlen(r)))
			return -1;
		v = r + 2;
	}
	errno = 0;
	ch = strtol(v, &e, 10);
	if (e == v || *e != '\0' || errno != 0 || ch < 1 || ch > INT_MAX)
		return -1;
	return ch;
}

/*
 * A relative path (no empty, "." or ".." component) as the first part of a
 * record name: the extension of its last component dropped; control bytes,
 * '%', a leading space (which a stream's header line cannot keep) and the
 * bytes that are not part of UTF-8 sequences (a name in another encoding:
 * HDF5 names are UTF-8) escaped as %XX; and a component shaped like a
 * channel group ("ch7") escaped as "%63h7", so that no record's name
 * begins with another's.
 */
static char *
escape_path(const char *rel)
{
	const char *base = strrchr(rel, '/'), *end, *p, *e, *s;
	char *out, *q;
	size_t n;

	base = base ? base + 1 : rel;
	end = strrchr(base, '.');
	n = end != NULL ? (size_t)(end - base) : 0;
	if (end == NULL || n == 0 || (n == 1 && base[0] == '.') ||
	    (n == 2 && base[0] == '.' && base[1] == '.'))
		end = rel + strlen(rel);
	if ((out = rail_malloc(3 * (size_t)(end - rel) + 4)) == NULL)
		return NULL;
	q = out;
	for (p = rel;; p = e + 1) {
		e = memchr(p, '/', (size_t)(end - p));
		if (e == NULL)
			e = end;
		s = p;
		if (chan_shaped(p, (size_t)(e - p))) {
			q += sprintf(q, "%%%02X", (unsigned char)*s);
			s++;
		}
		q += rail_escape_n(s, (size_t)(e - s), RAIL_ESC_PERCENT |
		    RAIL_ESC_NOT_UTF8 | (s == rel ? RAIL_ESC_LEAD : 0), q);
		if (e == end)
			break;
		*q++ = '/';
	}
	*q = '\0';
	return out;
}

char *
rail_store_path_name(const char *rel)
{
	return escape_path(rel);
}

/*
 * The name of a block's record, a function of its source alone given the
 * store's folder (rail-store(5), Names): the canonical path relative to
 * that folder, or absolute without its '/' when outside it, without the
 * extension, then "/chN"; standard input is "stdin-" and the first 8 hex
 * digits of its content's SHA-256.  A block without a source keeps its
 * own name.
 */
static char *
source_name(const struct spath *sp, const rail_block *b, const char *canon)
{
	const char *rel, *sha, *rec = rail_block_record(b), *pas;
	size_t i, n = strlen(sp->top);
	long ch;
	char *p, *name;

	if (*canon == '\0') {
		/* Only the store's escaping makes other names safe. */
		if (rail_store_has_control(rec)) {
			rail_fail("%s: the record name of a %s block has a "
			    "control character (or a bidirectional override); "
			    "not stored", sp->name, rail_block_table(b));
			return NULL;
		}
		if (!rail_store_utf8_valid(rec)) {
			rail_fail("%s: the record name of a %s block is not "
			    "UTF-8; not stored", sp->name, rail_block_table(b));
			return NULL;
		}
		return rail_strdup(rec);
	}
	if ((ch = block_channel(b)) < 0) {
		rail_fail("%s: record %s: no channel number", sp->name, rec);
		return NULL;
	}
	/* A pass-by of railwelch --passages: one record per pass-by. */
	if ((pas = rail_block_get(b, "passage")) != NULL &&
	    (*pas == '\0' || *pas == '.' || strspn(pas,
	    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")
	    != strlen(pas) || chan_shaped(pas, strlen(pas)))) {
		rail_fail("%s: record %s: passage '%s' cannot name a record",
		    sp->name, rec, pas);
		return NULL;
	}
	if (strcmp(canon, "-") == 0) {
		sha = rail_block_get(b, "source_sha256");
		for (i = 0; sha != NULL && i < 8; i++)
			if (!((sha[i] >= '0' && sha[i] <= '9') ||
			    (sha[i] >= 'a' && sha[i] <= 'f')))
				sha = NULL;
		if (sha == NULL) {
			rail_fail("%s: record %s: standard input without "
			    "source_sha256 cannot be named", sp->name, rec);
			return NULL;
		}
		if (pas != NULL)
			return rail_store_strfmt("stdin-%.8s/%s/ch%ld", sha,
			    pas, ch);
		return rail_store_strfmt("stdin-%.8s/ch%ld", sha, ch);
	}
	if (canon[0] != '/') {
		rail_fail("%s: %s: no absolute path", sp->name, canon);
		return NULL;
	}
	if (strcmp(sp->top, "/") != 0 && strncmp(canon, sp->top, n) == 0 &&
	    canon[n] == '/')
		rel = canon + n + 1;
	else
		rel = canon + 1;
	if (*rel == '\0') {
		rail_fail("%s: %s: not a file", sp->name, canon);
		return NULL;
	}
	if ((p = escape_path(rel)) == NULL)
		return NULL;
	if (pas != NULL)
		name = rail_store_strfmt("%s/%s/ch%ld", p, pas, ch);
	else
		name = rail_store_strfmt("%s/ch%ld", p, ch);
	free(p);
	if (name != NULL && !rail_store_valid_record(name)) {
		rail_fail("%s: %s: cannot name its record", sp->name, canon);
		free(name);
		return NULL;
	}
	return name;
}

/*
 * Whether the block of source canon is the source of the record r that
 * has its name: the same canonical path; or the same content (the store
 * moved or was copied with its sources); or r's source is gone.  Standard
 * input is its content.
 */
static int
same_source(const struct rec *r, const char *canon, const rail_block *b)
{
	const char *rp = rail_block_get(r->meta, "source_path");
	const char *rs = rail_block_get(r->meta, "source_sha256");
	const char *bs = rail_block_get(b, "source_sha256");
	char hex[65];
	struct stat st;

	if (*canon == '\0')
		return rp == NULL || *rp == '\0';
	if (rp == NULL)
		return 0;
	if (strcmp(canon, "-") == 0 || strcmp(rp, "-") == 0)
		return strcmp(rp, canon) == 0 && rs != NULL && bs != NULL &&
		    strcmp(rs, bs) == 0;
	if (strcmp(rp, canon) == 0)
		return 1;
	if (bs == NULL && stat(canon, &st) == 0 && S_ISREG(st.st_mode) &&
	    rail_sha256_file(canon, hex) == 0)
		bs = hex;
	rail_error_clear();
	if (rs != NULL && bs != NULL && strcmp(rs, bs) == 0)
		return 1;
	return rp[0] == '/' && stat(rp, &st) < 0 && errno == ENOENT;
}

/*
 * The refusals of a name, the same whether the index or a group not yet
 * indexed (store_queue.c) holds the other record: -1 with the message.
 */
int
rail_store_refuse_other(const struct wctx *w, const char *name,
    const char *src)
{
	return rail_fail("%s: record %s is the record of another source (%s); "
	    "not overwritten", w->sp.name, name, src);
}

int
rail_store_refuse_nested(const struct wctx *w, const char *name)
{
	return rail_fail("%s: record %s would lie inside another record or "
	    "contain one (a folder named like a record); not stored",
	    w->sp.name, name);
}

/*
 * Claim name for the block of source canon: *linked tells whether the
 * index has the name, *old gets its record when it is the same source's.
 * A name that is another source's record, or that lies inside a record or
 * contains one, is refused: names never depend on what the store holds.
 */
static int
claim_name(struct wctx *w, const char *name, const char *canon,
    const rail_block *b, const char *only, struct rec **old, int *linked,
    char **file)
{
	struct rec *r;
	char *target;
	const char *rp;
	hid_t rf;
	int st;

	*old = NULL;
	*linked = 0;
	if ((st = rail_store_name_state(w->fid, &w->sp, name, &target)) < 0)
		return rail_fail("%s: record %s: %s", w->sp.name, name,
		    rail_error());
	if (st == NAME_FREE)
		return 0;
	if (st == NAME_BLOCKED)
		return rail_store_refuse_nested(w, name);
	*linked = 1;
	if ((st = rail_store_record_lock(w, name)) < 0 || (st == 1
	    && w->fast)) {
		free(target);
		if (st == 1)
			rail_fail("%s: record %s: its file cannot be locked",
			    w->sp.name, name);
		return -1;
	}
	/*
	 * A table to add is added to a copy of the record's file, read here
	 * once: the copy, in memory, is kept for store_append (w->recf), and
	 * the record's lock keeps its file as it is meanwhile.
	 */
	if (w->recf >= 0)
		H5Fclose(w->recf);
	free(w->rectmp);
	w->recf = -1;
	w->rectmp = NULL;
	if (*only != '\0' && (w->rectmp = rail_store_tmp_name(w)) == NULL) {
		free(target);
		return -1;
	}
	rf = w->rectmp != NULL ? rail_store_h5open_copy(target, w->rectmp) :
	    rail_store_h5open(target, 0);
	if (rf < 0) {
		struct stat sb;

		/*
		 * Its file is gone, or for a psd damaged (stored again to
		 * repair it, rail-store(5)): take the name.  Not for a table
		 * when the file cannot be read (no memory, an I/O error):
		 * the record would lose its other tables.
		 */
		if (strcmp(rail_block_table(b), "psd") == 0 ||
		    (lstat(target, &sb) < 0 && errno == ENOENT)) {
			rail_error_clear();
			free(target);
			return 0;
		}
		rail_fail("%s: record %s: its file cannot be read (%s); store "
		    "its psd again to repair it; not stored", w->sp.name, name,
		    rail_error());
		free(target);
		return -1;
	}
	r = rail_store_read_rec_only(rf, name, only, 1);
	if (w->rectmp != NULL && r != NULL)
		w->recf = rf;
	else
		H5Fclose(rf);
	if (r == NULL) {
		free(target);
		rail_error_prefix(w->sp.name);
		return -1;
	}
	if (!same_source(r, canon, b)) {
		rp = rail_block_get(r->meta, "source_path");
		rail_store_refuse_other(w, name, rp != NULL ? rp :
		    "no source file");
		rail_store_rec_free(r);
		free(target);
		return -1;
	}
	*old = r;
	free(*file);
	*file = target;
	return 0;
}

/*
 * A derived table belongs to the version of its parent table that it was
 * made from: the block carries the parent's digest (psd_sha256 in a peaks
 * block, peaks_sha256 in matches), which must be the stored parent's.
 * Stale peaks (made from a psd that has been replaced since) are refused.
 * strict (a store named by the stream, not by -o): the record and its
 * parent must exist and the digest must be there, so that a stream can
 * only add to a record it came from; a table without a source (the
 * campaign summary) is the stream's own record.
 */
static int
check_parent(const struct wctx *w, const rail_block *b,
    const struct rec *old, const char *name, const char *canon, int strict)
{
	const char *table = rail_block_table(b), *given;
	char key[64], hex[65];
	long rank = rail_store_derived_rank(table), k;

	if (strict && old == NULL && *canon != '\0')
		return rail_fail("%s: no record %s; a stream adds only to the "
		    "records it came from (give -o to store it); not stored",
		    w->sp.name, name);
	if (rank < 1)
		return 0;
	snprintf(key, sizeof key, "%s_sha256", rail_store_derivation[rank - 1]);
	given = rail_block_get(b, key);
	k = old != NULL ? rail_store_rec_find(old,
	    rail_store_derivation[rank - 1]) : -1;
	if (k >= 0 && given != NULL) {
		const char *stored = rail_block_get(old->tab[k], DIGEST_ATTR);

		if (stored != NULL)
			snprintf(hex, sizeof hex, "%s", stored);
		else
			rail_table_digest(old->tab[k], hex);
		if (strcmp(hex, given) != 0)
			return rail_fail("%s: record %s: the stored %s is not "
			    "the one these %s were made from (it was replaced "
			    "since, or the stream is another's); not stored",
			    w->sp.name, name, rail_store_derivation[rank - 1],
			    table);
		return 0;
	}
	if (strict)
		return rail_fail("%s: record %s: %s", w->sp.name, name, k < 0 ?
		    "has no table to derive these from; not stored" :
		    "the block does not say which table it was made from "
		    "(no digest); not stored");
	return 0;
}

static int
verify_record(const struct wctx *w, const char *name)
{
	return rail_store_verify_link(w, w->fid, name);
}

/*
 * Whether storing table into r only adds it: r has no table of that name
 * and none made from it (which it would drop).
 */
static int
appends(const struct rec *r, const char *table)
{
	long k = rail_store_derived_rank(table);
	size_t i;

	if (rail_store_rec_find(r, table) >= 0)
		return 0;
	for (i = 0; k >= 0 && i < r->ntab; i++)
		if (rail_store_derived_rank(rail_block_table(r->tab[i])) > k)
			return 0;
	return 1;
}

/*
 * A table added to a record: a copy of its file gets the new group (an
 * edit of a private copy, which no reader sees until the rename) and is
 * renamed over the record's file, as a whole record would be.
 */
static int
store_append(struct wctx *w, const char *name, const char *file,
    const rail_block *t, const rail_block *t2)
{
	char *rel = rail_store_record_relpath(name), *final = NULL, *tmp = NULL;
	hid_t f;
	int rc = -1;

	if (rel == NULL || (final = rail_store_strfmt("%s/%s", w->sp.dir,
	    rel)) == NULL ||
	    (tmp = rail_store_tmp_name(w)) == NULL)
		goto out;
	if (w->recf >= 0 && w->rectmp != NULL) {
		f = w->recf;		/* read by claim_name */
		free(tmp);
		tmp = w->rectmp;
		w->recf = -1;
		w->rectmp = NULL;
	} else if ((f = rail_store_h5open_copy(file, tmp)) < 0) {
		rail_fail("%s: record %s: cannot open a copy of %s: %s",
		    w->sp.name, name, file, rail_error());
		goto out;
	}
	rc = rail_store_write_table(f, t);
	if (rc == 0 && t2 != NULL)
		rc = rail_store_write_table(f, t2);
	if (rc < 0)
		H5Fclose(f);
	else
		rc = rail_store_h5close_write(f, tmp);
	if (rc == 0)
		rc = rail_store_commit_file(tmp, final);
	if (rc < 0)
		rail_error_prefix(w->sp.name);
out:
	if (rc < 0 && tmp != NULL)
		unlink(tmp);
	free(tmp);
	free(final);
	free(rel);
	return rc;
}

/*
 * A record whose link names another file than its name gives now (written
 * by an older version, which escaped every byte of a non-ASCII name): the
 * link is queued to name the new file, and *stale gets the old file, to
 * be removed once the index no longer names it.
 */
static int
link_moved(struct wctx *w, const char *name, char **stale)
{
	char *rel = rail_store_record_relpath(name), *p = NULL, *fn = NULL,
	    *want = NULL;
	const char *sl;
	int rc = -1;

	*stale = NULL;
	if (rel == NULL ||
	    (p = rail_store_strfmt("/records/%s", name)) == NULL ||
	    (want = rail_store_strfmt("%s.d/%s", w->sp.base, rel)) == NULL)
		goto out;
	rc = 0;
	fn = rail_store_elink_file(w->fid, p);
	/* (the rest of the path: a renamed store's links are relinked
	 * anyway, index_relink) */
	if (fn != NULL && fn[0] != '/' && (sl = strchr(fn, '/')) != NULL &&
	    strcmp(sl + 1, rel) != 0) {
		if (rail_store_strv_add(&w->pending, name) < 0 ||
		    rail_store_strv_add(&w->pendtarget, want) < 0 ||
		    (*stale = rail_store_link_target(&w->sp, fn)) == NULL)
			rc = -1;
	}
out:
	free(rel);
	free(p);
	free(fn);
	free(want);
	return rc;
}

/* Whether the store path s (a stream's "store") is the store of sp. */
static int
same_store(const char *s, const struct spath *sp)
{
	struct spath o;
	int r;

	if (strcmp(s, sp->abs) == 0)
		return 1;
	if (rail_store_sp_init(&o, s) < 0) {
		rail_error_clear();
		return 0;
	}
	r = strcmp(o.abs, sp->abs) == 0;
	rail_store_sp_free(&o);
	return r;
}

/*
 * A psd block makes a new record from the block alone (a replacement
 * drops the old record's tables), so its file is written before the lock:
 * the name, the record and its file depend on the block, not on the
 * store.  The checks of the name against the store come under the lock.
 */
int
rail_store_pre_psd(struct wctx *w, void *arg)
{
	struct prepsd *c = arg;
	rail_block *t;

	if ((c->canon = rail_store_canonical_source(c->b)) == NULL ||
	    (c->final = source_name(&w->sp, c->b, c->canon)) == NULL ||
	    (c->r = rail_store_rec_from_block(c->b, c->final,
	    c->canon)) == NULL)
		return -1;
	if ((t = rail_store_table_from_block(c->b, c->r->meta)) == NULL ||
	    rail_store_rec_set_table(c->r, t) < 0
	    || (w->pre = rail_store_tmp_name(w)) == NULL) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	if (rail_store_write_rec_file(w->pre, c->r) < 0) {
		rail_error_prefix(w->sp.name);
		unlink(w->pre);
		free(w->pre);
		w->pre = NULL;
		return -1;
	}
	return 0;
}

/*
 * also, a table made from b (b's digest under the key "TABLE_sha256"), as
 * the next table of the derivation, goes with b under its record, so that
 * both are stored in one step or neither is.
 */
static int
check_also(const struct wctx *w, const rail_block *b, const rail_block *also,
    const char *name)
{
	const char *table = rail_block_table(b), *given;
	long rank = rail_store_derived_rank(table);
	char key[64], hex[65];

	if (rank < 0
	    || rail_store_derived_rank(rail_block_table(also)) != rank + 1)
		return rail_fail("%s: record %s: a %s table is not made from "
		    "%s; not stored", w->sp.name, name, rail_block_table(also),
		    table);
	snprintf(key, sizeof key, "%s_sha256", table);
	rail_table_digest(b, hex);
	if ((given = rail_block_get(also, key)) == NULL ||
	    strcmp(given, hex) != 0)
		return rail_fail("%s: record %s: the %s are not made from "
		    "these %s; not stored", w->sp.name, name,
		    rail_block_table(also), table);
	return 0;
}

/* A put under way: what rail_store_put_one's stages hand on. */
struct put {
	struct wctx *w;
	const char *store;
	struct putop *op;
	const rail_block *b;
	int istable;
	char *canon, *final;	/* the source, the record's name */
	struct rec *old, *r;	/* the record there was, the one written */
	char *oldfile;		/* its file */
	int linked;		/* the name had a link already */
};

/*
 * The record's name, claimed (claim_name): a table whose stream names
 * this store carries the name the store gave its record (railwelch -o);
 * it is kept when that record is its source's, even if the source's path
 * reads otherwise from here.  Else the source's name, p->final.  0, or -1
 * with a message.
 */
static int
put_claim(struct put *p, const char *only)
{
	const char *proposed = rail_block_record(p->b), *bst;

	bst = rail_block_get(p->b, "store");
	if (p->istable && *p->canon && strcmp(p->final, proposed) != 0 &&
	    bst != NULL && same_store(bst, &p->w->sp)) {
		if (claim_name(p->w, proposed, p->canon, p->b, only, &p->old,
		    &p->linked, &p->oldfile) == 0 &&
		    p->old != NULL) {
			free(p->final);
			if ((p->final = rail_strdup(proposed)) == NULL)
				return -1;
		} else {
			rail_error_clear();
			rail_store_rec_free(p->old);
			p->old = NULL;
		}
	}
	if (p->old == NULL &&
	    claim_name(p->w, p->final, p->canon, p->b, only, &p->old,
	    &p->linked, &p->oldfile) < 0)
		return -1;
	return 0;
}

/*
 * The common case, a new table of the record (railpeaks after railwelch
 * -o): the record file as it is, and the table (with op->also), the index
 * written (rail_store_index_commit: the links of a renamed store, if any)
 * and the record verified.  0, or -1 with a message.
 */
static int
put_append(struct put *p)
{
	struct wctx *w = p->w;
	rail_block *t, *t2 = NULL;
	int rc;

	if ((t = rail_store_table_from_block(p->b, p->old->meta)) == NULL ||
	    (p->op->also != NULL &&
	    (t2 = rail_store_table_from_block(p->op->also,
	    p->old->meta)) == NULL)) {
		rail_block_free(t);
		rail_error_prefix(p->store);
		return -1;
	}
	rc = store_append(w, p->final, p->oldfile, t, t2);
	rail_block_free(t);
	rail_block_free(t2);
	if (rc < 0 || rail_store_index_commit(w) < 0 ||
	    (w->fid < 0 &&
	    (w->fid = rail_store_h5open(w->sp.abs, 0)) < 0) ||
	    verify_record(w, p->final) < 0) {
		if (w->fid < 0)
			rail_fail("%s: cannot open the index", p->store);
		return -1;
	}
	return 0;
}

/*
 * The record to write whole (p->r) with its new tables: the old one read
 * all, its tables made from the replaced one dropped (new peaks make the
 * old matches stale: psd -> peaks -> matches), or a new one (a psd makes a
 * new record; pre_psd may have written it already).  0, or -1 with a
 * message.
 */
static int
put_record(struct put *p)
{
	struct wctx *w = p->w;
	struct putop *op = p->op;
	rail_block *t, *t2;

	if (p->istable && p->old != NULL) {
		/* (from the copy claim_name read, when it kept one) */
		hid_t rf = w->recf >= 0 ? w->recf :
		    rail_store_h5open(p->oldfile, 0);

		rail_store_rec_free(p->old);
		p->old = NULL;
		if (rf < 0)
			return rail_fail("%s: record %s: cannot open %s",
			    p->store, p->final, p->oldfile);
		p->r = rail_store_read_rec(rf, p->final);
		if (rf != w->recf)
			H5Fclose(rf);
		if (p->r == NULL) {
			rail_error_prefix(p->store);
			return -1;
		}
		rail_store_rec_drop_derived(p->r, rail_block_table(p->b));
	} else if (op->pc.r != NULL) {
		p->r = op->pc.r;	/* written already, by pre_psd */
		op->pc.r = NULL;
	} else if ((p->r = rail_store_rec_from_block(p->b, p->final,
	    p->canon)) == NULL)
		return -1;
	if (w->pre == NULL && ((t = rail_store_table_from_block(p->b,
	    p->r->meta)) == NULL ||
	    rail_store_rec_set_table(p->r, t) < 0 || (op->also != NULL &&
	    ((t2 = rail_store_table_from_block(op->also, p->r->meta)) ==
	    NULL || rail_store_rec_set_table(p->r, t2) < 0)))) {
		rail_error_prefix(p->store);
		return -1;
	}
	return 0;
}

/*
 * The record p->r written under its name and, unless defer, the index
 * with it: rail_store_index_commit verifies the new links; an old one is
 * verified after it (deferred: by the caller, op->verify).  0, or -1 with
 * a message.
 */
static int
put_write(struct put *p, int defer)
{
	struct wctx *w = p->w;
	struct putop *op = p->op;

	if (op->name != NULL && op->namesz > 0 &&
	    strlen(p->final) >= op->namesz)
		return rail_fail("%s: record name %s too long", p->store,
		    p->final);
	if (rail_store_rec(w, p->final, p->r, !p->linked) < 0)
		return -1;
	if (defer) {
		op->verify = p->linked;
		return 0;
	}
	if (rail_store_index_commit(w) < 0)
		return -1;
	if (p->linked && w->fid < 0 &&
	    (w->fid = rail_store_h5open(w->sp.abs, 0)) < 0)
		return rail_fail("%s: cannot open the index", p->store);
	if (p->linked && verify_record(w, p->final) < 0)
		return -1;
	return 0;
}

/* Stored: the final name to the caller (op->name) and to the blocks
 * that carry the record's name on (op->renamed, op->also).  0 or -1. */
static int
put_stored(const struct put *p)
{
	struct putop *op = p->op;

	if (op->name != NULL && op->namesz > 0)
		strcpy(op->name, p->final);
	if (op->renamed != NULL &&
	    strcmp(p->final, rail_block_record(op->renamed)) != 0 &&
	    rail_block_set_record(op->renamed, p->final) < 0)
		return -1;
	if (op->renamed != NULL && op->also != NULL &&
	    strcmp(p->final, rail_block_record(op->also)) != 0 &&
	    rail_block_set_record(op->also, p->final) < 0)
		return -1;
	return 0;
}

/*
 * The part of a put under the store's lock (or, fast, its record's): the
 * claim of the name, the parent's check and the record's file.  Unless
 * defer, the index is written too; deferred (a group of records,
 * rail_store_put_queued), the caller writes it once for the group and
 * verifies the links of the records that had one (op->verify).  0, 1 (the
 * fast path cannot take it) or -1.
 */
int
rail_store_put_one(struct wctx *w, const char *store, struct putop *op,
    int defer)
{
	struct put p = { 0 };
	const char *only = "";
	long rank = rail_store_derived_rank(rail_block_table(op->b));
	int rc = -1;

	p.w = w;
	p.store = store;
	p.op = op;
	p.b = op->b;
	p.istable = op->istable;
	/* What a writer reads of the old record: the parent table alone
	 * (check_parent), or nothing but its attributes and table names. */
	if (p.istable && rank >= 1)
		only = rail_store_derivation[rank - 1];
	p.canon = op->pc.canon;
	p.final = op->pc.final;
	op->pc.canon = op->pc.final = NULL;
	if ((p.canon == NULL &&
	    (p.canon = rail_store_canonical_source(p.b)) == NULL) ||
	    (p.final == NULL &&
	    (p.final = source_name(&w->sp, p.b, p.canon)) == NULL) ||
	    put_claim(&p, only) < 0)
		goto out;
	if (p.istable && check_parent(w, p.b, p.old, p.final, p.canon,
	    op->strict) < 0)
		goto out;
	if (op->also != NULL && (!p.istable || check_also(w, p.b, op->also,
	    p.final) < 0)) {
		if (!p.istable)
			rail_fail("%s: a psd is stored alone", store);
		goto out;
	}
	if (p.linked && link_moved(w, p.final, &op->stale) < 0)
		goto out;
	if (w->fast && (p.old == NULL || w->pending.n > 0 ||
	    !appends(p.old, rail_block_table(p.b)))) {
		rc = 1;			/* not an addition: under the lock */
		goto out;
	}
	if (p.istable && p.old != NULL &&
	    appends(p.old, rail_block_table(p.b))) {
		if (put_append(&p) < 0)
			goto out;
	} else if (put_record(&p) < 0 || put_write(&p, defer) < 0)
		goto out;
	if (put_stored(&p) == 0)
		rc = 0;
out:
	rail_store_rec_free(p.r);
	rail_store_rec_free(p.old);
	free(p.canon);
	free(p.oldfile);
	op->final = p.final;
	return rc;
}

/* After a put that succeeded, or failed: the file the old link named,
 * now named by none; what is left of op. */
void
rail_store_put_done(const struct wctx *w, struct putop *op, int ok)
{
	if (ok)
		rail_store_mark_dirty(w->sp.dir);
	if (ok && op->stale != NULL && unlink(op->stale) == 0) {
		char *sd = rail_store_dirname_of(op->stale);

		if (sd != NULL && strcmp(sd, w->sp.dir) != 0)
			rmdir(sd);	/* if now empty */
		free(sd);
	}
	free(op->stale);
	free(op->final);
	rail_store_rec_free(op->pc.r);
	free(op->pc.canon);
	free(op->pc.final);
	op->stale = op->final = op->pc.canon = op->pc.final = NULL;
	op->pc.r = NULL;
}

/*
 * Store b (a record, or a table of one), and also (a table made from it)
 * when not NULL; its final name into name, and into the record of renamed
 * (and of also) when that is not NULL.  fast: only a table added to a
 * record that has none of its name (the common case, railpeaks after
 * railwelch -o), under the record's lock alone, so that writers of other
 * records go on meanwhile; 1 for anything else, which the caller then
 * stores with the store's lock (all of it again: nothing is kept of a
 * failed fast attempt).
 */
static int
put_mode(const char *store, const rail_block *b, int istable, int strict,
    char *name, size_t namesz, rail_block *renamed, rail_block *also,
    int fast)
{
	struct wctx w;
	struct putop op;
	int rc;

	if (!rail_store_valid_record(rail_block_record(b)))
		return rail_fail("%s: invalid record name '%s'", store,
		    rail_block_record(b));
	memset(&op, 0, sizeof op);
	op.b = op.pc.b = b;
	op.istable = istable;
	op.strict = strict;
	op.name = name;
	op.namesz = namesz;
	op.renamed = renamed;
	op.also = also;
	if ((rc = rail_store_begin_write_mode(&w, store, !strict,
	    istable ? NULL : rail_store_pre_psd, &op.pc, fast)) != 0) {
		rail_store_put_done(&w, &op, 0);
		return rc > 0 ? 1 : -1;
	}
	rc = rail_store_put_one(&w, store, &op, 0);
	if (w.fast && rc < 0) {
		rc = 1;			/* again, under the lock */
		rail_error_clear();
	}
	rail_store_put_done(&w, &op, rc == 0);
	rail_store_end_write(&w);
	if (rc == 0 && rail_store_disk_sync_due() < 0)
		rc = -1;
	return rc;
}

static int
put(const char *store, const rail_block *b, int istable, int strict,
    char *name, size_t namesz, rail_block *renamed, rail_block *also)
{
	int rc = 1;

	if (istable)
		rc = put_mode(store, b, istable, strict, name, namesz, renamed,
		    also, 1);
	if (rc == 1)
		rc = put_mode(store, b, istable, strict, name, namesz, renamed,
		    also, 0);
	return rc;
}

int
rail_store_put_record(const char *store, const rail_block *psd, char *name,
    size_t namesz)
{
	return put(store, psd, 0, 0, name, namesz, NULL, NULL);
}

int
rail_store_put_table(const char *store, const rail_block *b)
{
	return put(store, b, 1, 0, NULL, 0, NULL, NULL);
}

int
rail_store_put(const char *store, rail_block *b)
{
	return put(store, b, strcmp(rail_block_table(b), "psd") != 0, 0, NULL,
	    0, b, NULL);
}

int
rail_store_put_pair(const char *store, rail_block *b, rail_block *also)
{
	return put(store, b, strcmp(rail_block_table(b), "psd") != 0, 0, NULL,
	    0, b, also);
}

int
rail_store_add(const char *store, rail_block *b)
{
	if (strcmp(rail_block_table(b), "psd") == 0)
		return rail_fail("%s: a stream stores no psd table into the "
		    "store it names (give -o to store it)", store);
	return put(store, b, 1, 1, NULL, 0, b, NULL);
}

int
rail_store_add_pair(const char *store, rail_block *b, rail_block *also)
{
	if (strcmp(rail_block_table(b), "psd") == 0)
		return rail_fail("%s: a stream stores no psd table into the "
		    "store it names (give -o to store it)", store);
	return put(store, b, 1, 1, NULL, 0, b, also);
}
