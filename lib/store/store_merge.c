/*
 * store_merge.c: whole-store operations: merging a shard into a store (a
 * record is its name; equal records skipped, conflicts refused with nothing
 * merged), packing a store into one self-contained file; and the
 * store's paths and listing fields for the tools (checking a store is
 * store_check.c).
 */
#define _GNU_SOURCE		/* fallocate(2), nftw(3) */
#include "store.h"
#include "store_int.h"

#include <sys/file.h>
#include <sys/stat.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "atomicfile.h"
#include "escape.h"

/* -------------------------------------------------------- merge, pack */

/*
 * Metadata equal as sets of key = value, "created" aside, and where the
 * source was ("source", "source_path") too when where is 0.
 */
static int
meta_equal(const rail_block *a, const rail_block *b, int where)
{
	size_t i, na = 0, nb = 0;

	for (i = 0; i < rail_block_nmeta(a); i++) {
		const char *k = rail_block_meta_key(a, i), *v;

		if (strcmp(k, "created") == 0 || (!where &&
		    (strcmp(k, "source") == 0 ||
		    strcmp(k, "source_path") == 0)))
			continue;
		na++;
		v = rail_block_get(b, k);
		if (v == NULL || strcmp(v, rail_block_meta_value(a, i)) != 0)
			return 0;
	}
	for (i = 0; i < rail_block_nmeta(b); i++) {
		const char *k = rail_block_meta_key(b, i);

		if (strcmp(k, "created") != 0 && (where ||
		    (strcmp(k, "source") != 0 &&
		    strcmp(k, "source_path") != 0)))
			nb++;
	}
	return na == nb;
}

static int
table_equal(const rail_block *a, const rail_block *b)
{
	size_t j, n = rail_block_nrows(a);

	if (!meta_equal(a, b, 1) ||
	    rail_block_ncols(a) != rail_block_ncols(b) ||
	    n != rail_block_nrows(b))
		return 0;
	for (j = 0; j < rail_block_ncols(a); j++) {
		if (strcmp(rail_block_column_name(a, j),
		    rail_block_column_name(b, j)) != 0 ||
		    strcmp(rail_block_column_unit(a, j),
		    rail_block_column_unit(b, j)) != 0)
			return 0;
		if (n > 0 && memcmp(rail_block_column(a, j),
		    rail_block_column(b, j), n * sizeof(double)) != 0)
			return 0;
	}
	return 1;
}

/*
 * How shard record a stands to the store's record b of the same name: 0
 * equal; 1 a is b and more (an update: the shard's pipeline went on after
 * a merge, b has some of the derived tables of a, each equal); 2 b is a
 * and more (a shard merged before and then rerun, not yet finished); -1
 * different, with why in *why.  With the same source_sha256, where the
 * source lay does not matter: shards of one campaign processed on two
 * machines, in the same layout under different folders, are equal.
 */
static int
rec_relation(const struct rec *a, const struct rec *b, const char **why)
{
	const char *sa = rail_block_get(a->meta, "source_sha256");
	const char *sb = rail_block_get(b->meta, "source_sha256");
	size_t i, common = 0;
	long k;

	*why = "different content";
	if ((sa == NULL) != (sb == NULL) || (sa && strcmp(sa, sb) != 0)) {
		*why = "different source_sha256 (the source file changed)";
		return -1;
	}
	if (!meta_equal(a->meta, b->meta, sa == NULL))
		return -1;
	/* The tables of both are equal; the rest lie in one of them. */
	for (i = 0; i < a->ntab; i++) {
		k = rail_store_rec_find(b, rail_block_table(a->tab[i]));
		if (k < 0)
			continue;
		if (!table_equal(a->tab[i], b->tab[k]))
			return -1;
		common++;
	}
	if (common == 0 && (a->ntab > 0 || b->ntab > 0))
		return -1;
	if (common == a->ntab)
		return common == b->ntab ? 0 : 2;
	return common == b->ntab ? 1 : -1;
}

/*
 * Record name of out, which the decision found a part of r, replaced by
 * r under the record's lock (a writer adding a table to it meanwhile,
 * which takes that lock alone, is not lost: the record is read again
 * under the lock).  0 replaced; 1 nothing to do (it has all of r now);
 * -1 with a message, also when it has changed so that r is no longer an
 * update of it.
 */
static int
merge_update(struct wctx *w, const char *out, const char *name,
    const struct rec *r)
{
	char *target = NULL;
	struct rec *old = NULL;
	const char *why;
	hid_t rf;
	int rel;

	if (rail_store_record_lock(w, name) < 0)
		return -1;
	if (rail_store_name_state(w->fid, &w->sp, name, &target) !=
	    NAME_RECORD || (rf = rail_store_h5open(target, 0)) < 0) {
		free(target);
		rail_error_clear();
		return rail_store_rec(w, name, r, 0);
	}
	old = rail_store_read_rec(rf, name);
	H5Fclose(rf);
	if (old == NULL) {
		rail_error_prefix(target);
		free(target);
		return -1;
	}
	free(target);
	rel = rec_relation(r, old, &why);
	rail_store_rec_free(old);
	if (rel == 0 || rel == 2)
		return 1;
	if (rel < 0) {
		rail_fail("record %s of %s changed during the merge (%s); "
		    "merge again", name, out, why);
		return -1;
	}
	return rail_store_rec(w, name, r, 0);
}

/*
 * What makes two records the same recording: its source_sha256 and its
 * channel (the channels of one file share the file's digest).  Allocated;
 * "" when the record has no digest; NULL on failure.
 */
static char *
source_key(const char *sha, const char *channel)
{
	if (sha == NULL)
		return rail_strdup("");
	return rail_store_strfmt("%s\t%s", sha, channel ? channel : "");
}

/* The source_key of each record of the index. */
static int
index_shas(struct wctx *w, struct strv *names, struct strv *shas)
{
	size_t i;

	if (H5Lexists(w->fid, "/records", H5P_DEFAULT) <= 0)
		return 0;
	if (rail_store_walk(w->fid, "/records", "", ST_INDEX, names) < 0) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	for (i = 0; i < names->n; i++) {
		char *target = NULL, *sha = NULL, *ch = NULL, *key;
		hid_t rf;

		if (rail_store_name_state(w->fid, &w->sp, names->v[i],
		    &target) ==
		    NAME_RECORD && (rf = rail_store_h5open(target, 0)) >= 0) {
			sha = rail_store_attr_get(rf, "source_sha256");
			ch = rail_store_attr_get(rf, "channel");
			H5Fclose(rf);
		}
		free(target);
		rail_error_clear();
		key = source_key(sha, ch);
		free(sha);
		free(ch);
		if (key == NULL || rail_store_strv_add(shas, key) < 0) {
			free(key);
			return -1;
		}
		free(key);
	}
	return 0;
}

/*
 * What a merge does with record name of shard: 0 nothing (out has it, or
 * more of it), 1 add it, 2 write its file again (out's is gone), 3 replace
 * out's (an update: more tables); -1 on a conflict or a failure, with a
 * message.  For a new record only its attributes are read here (the
 * copy reads the whole of it), and *key is its source_key.
 */
static int
merge_decide(struct wctx *w, struct rctx *c, const char *out,
    const char *shard, const char *name, char **key)
{
	struct rec *r, *old = NULL;
	const char *why;
	char *target = NULL;
	hid_t rf;
	int st, d = 1;

	st = rail_store_name_state(w->fid, &w->sp, name, &target);
	if (st < 0) {
		rail_fail("%s: record %s: %s", out, name, rail_error());
		return -1;
	}
	if (st == NAME_BLOCKED) {
		free(target);
		rail_fail("%s: record %s would lie inside a record of %s or "
		    "contain one; nothing merged", shard, name, out);
		return -1;
	}
	if (st == NAME_RECORD) {
		d = 2;
		if ((rf = rail_store_h5open(target, 0)) >= 0) {
			old = rail_store_read_rec(rf, name);
			H5Fclose(rf);
			if (old == NULL) {
				rail_error_prefix(target);
				free(target);
				return -1;
			}
		}
	}
	free(target);
	r = old != NULL ? rail_store_load_record(shard, c->fid, &c->sp,
	    c->layout, name) : rail_store_load_record_only(c->fid, &c->sp,
	    c->layout, name, "");
	if (r == NULL) {
		if (old == NULL)
			rail_fail("%s: record %s: %s", shard, name,
			    rail_error());
		rail_store_rec_free(old);
		return -1;
	}
	if (old != NULL) {
		int rel = rec_relation(r, old, &why);

		rail_store_rec_free(old);
		if (rel < 0) {
			rail_fail("%s: record %s conflicts with record %s of "
			    "%s: %s; nothing merged", shard, name, name, out,
			    why);
			rail_store_rec_free(r);
			return -1;
		}
		d = rel == 1 ? 3 : 0;
	}
	*key = source_key(rail_block_get(r->meta, "source_sha256"),
	    rail_block_get(r->meta, "channel"));
	rail_store_rec_free(r);
	return *key == NULL ? -1 : d;
}

/*
 * A new record name whose recording (key) out holds under another name:
 * a warning for the end; then name joins the names and keys of out.
 */
static int
merge_same_source(const char *name, const char *key, struct strv *onames,
    struct strv *oshas, struct strv *warns, struct strv *wrecs)
{
	size_t j;
	char *msg;

	for (j = 0; *key != '\0' && j < onames->n; j++) {
		if (strcmp(oshas->v[j], key) != 0 ||
		    strcmp(onames->v[j], name) == 0)
			continue;
		msg = rail_store_strfmt("same source_sha256 as record %s (the "
		    "same recording stored under two paths)", onames->v[j]);
		if (msg == NULL || rail_store_strv_add(warns, msg) < 0 ||
		    rail_store_strv_add(wrecs, name) < 0) {
			free(msg);
			return -1;
		}
		free(msg);
		break;
	}
	if (rail_store_strv_add(onames, name) < 0 ||
	    rail_store_strv_add(oshas, key) < 0)
		return -1;
	return 0;
}

/*
 * The bytes of file fd into a new file path (0666 less the umask,
 * O_EXCL): 0, or -1 with a message (the file then removed).
 */
static int
copy_fd(int fd, const char *path)
{
	char buf[65536];
	int o = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
	ssize_t n;

	if (o < 0)
		return rail_fail("cannot create %s: %s", path, strerror(errno));
	if (lseek(fd, 0, SEEK_SET) != 0)
		goto fail;
	while ((n = read(fd, buf, sizeof buf)) != 0) {
		char *p = buf;

		if (n < 0) {
			if (errno == EINTR)
				continue;
			goto fail;
		}
		while (n > 0) {
			ssize_t k = write(o, p, (size_t)n);

			if (k < 0 && errno == EINTR)
				continue;
			if (k <= 0)
				goto fail;
			p += k;
			n -= k;
		}
	}
	if (close(o) != 0) {
		o = -1;
		goto fail;
	}
	return 0;
fail:
	rail_fail("cannot copy a record into %s: %s", path,
	    strerror(errno ? errno : EIO));
	if (o >= 0)
		close(o);
	unlink(path);
	return -1;
}

/*
 * The shard's record name, read whole (so that a damaged one is refused)
 * into *rp, and, for a shard of record files, the very file that was
 * read copied into the survey's .tmp as w->pre, so that rail_store_rec
 * stores that copy instead of writing the record again through HDF5
 * (which costs the merge as much again as the reading).  A record file
 * is never changed in place, only replaced (rename(2)): the file read is
 * the one opened first when the name still leads to the same inode
 * after the reading; when it does not (a writer replaced it meanwhile),
 * or the shard is packed, no copy is made and the record is written from
 * *rp.  0, or -1 with a message.
 */
static int
merge_load(struct wctx *w, struct rctx *c, const char *shard,
    const char *name, struct rec **rp)
{
	struct stat a, b;
	char *target = NULL, *tmp;
	int fd = -1;

	if (c->layout != ST_PACKED && rail_store_name_state(c->fid, &c->sp,
	    name, &target) == NAME_RECORD)
		fd = open(target, O_RDONLY | O_CLOEXEC);
	rail_error_clear();
	if (fd >= 0 && fstat(fd, &a) != 0) {
		close(fd);
		fd = -1;
	}
	*rp = rail_store_load_record(shard, c->fid, &c->sp, c->layout, name);
	if (*rp == NULL || fd < 0 || stat(target, &b) != 0 ||
	    a.st_dev != b.st_dev || a.st_ino != b.st_ino) {
		if (fd >= 0)
			close(fd);
		free(target);
		return *rp == NULL ? -1 : 0;
	}
	free(target);
	if ((tmp = rail_store_tmp_name(w)) == NULL || copy_fd(fd, tmp) < 0) {
		if (tmp != NULL)
			rail_error_prefix(w->sp.name);
		free(tmp);
		close(fd);
		rail_store_rec_free(*rp);
		*rp = NULL;
		return -1;
	}
	close(fd);
	w->pre = tmp;
	return 0;
}

int
rail_store_merge(const char *out, const char *shard, size_t *added,
    size_t *skipped, void (*warn)(void *arg, const char *record,
    const char *msg), void *arg)
{
	struct rctx c;
	struct wctx w;
	struct strv recs = { 0 }, onames = { 0 }, oshas = { 0 };
	struct strv warns = { 0 }, wrecs = { 0 };
	char *todo = NULL;
	size_t i;
	int rc = -1;

	*added = *skipped = 0;
	if (rail_store_begin_read(&c, shard) < 0)
		return -1;
	if (rail_store_list_records(&c, &recs) < 0) {
		rail_store_end_read(&c);
		return -1;
	}
	if (rail_store_begin_write(&w, out, 1, NULL, NULL) < 0) {
		rail_store_strv_free(&recs);
		rail_store_end_read(&c);
		return -1;
	}
	if (index_shas(&w, &onames, &oshas) < 0 ||
	    (todo = rail_calloc(recs.n + 1, 1)) == NULL)
		goto done;
	/*
	 * A record is its name.  First decide every record, so that a
	 * conflict leaves OUT as it was; the lock holds the decisions true
	 * until the end, but for a record's tables, which a writer may add
	 * under the record's lock alone.  todo: 0 already there (or more of
	 * it), 1 new, 2 relink (its file is gone), 3 an update (more tables).
	 */
	for (i = 0; i < recs.n; i++) {
		char *key = NULL;
		int d = merge_decide(&w, &c, out, shard, recs.v[i], &key);

		if (d < 0 || (d == 1 && merge_same_source(recs.v[i], key,
		    &onames, &oshas, &warns, &wrecs) < 0)) {
			free(key);
			goto done;
		}
		free(key);
		todo[i] = (char)d;
	}
	for (i = 0; i < recs.n; i++) {
		struct rec *r;
		int st;

		if (!todo[i]) {
			(*skipped)++;
			continue;
		}
		/* The record keeps its name and its creation time. */
		if (todo[i] == 3) {
			r = rail_store_load_record(shard, c.fid, &c.sp,
			    c.layout, recs.v[i]);
			if (r == NULL)
				goto done;
			st = merge_update(&w, out, recs.v[i], r);
		} else {
			if (merge_load(&w, &c, shard, recs.v[i], &r) < 0)
				goto done;
			st = rail_store_rec(&w, recs.v[i], r, todo[i] == 1);
		}
		rail_store_rec_free(r);
		if (st < 0)
			goto done;
		if (st > 0)
			(*skipped)++;
		else
			(*added)++;
	}
	if (rail_store_index_commit(&w) < 0)
		goto done;
	rail_store_mark_dirty(w.sp.dir);
	if (rail_store_sync() < 0)
		goto done;
	for (i = 0; warn != NULL && i < warns.n; i++)
		warn(arg, wrecs.v[i], warns.v[i]);
	rc = 0;
done:
	if (rc < 0)
		*added = *skipped = 0;
	free(todo);
	rail_store_strv_free(&recs);
	rail_store_strv_free(&onames);
	rail_store_strv_free(&oshas);
	rail_store_strv_free(&warns);
	rail_store_strv_free(&wrecs);
	rail_store_end_write(&w);
	rail_store_end_read(&c);
	return rc;
}

/*
 * The temporary files OUT.tmp-PID of packs that died (killed): each live
 * pack holds a lock on its own, so a file that can be locked is a dead
 * pack's.
 */
static void
pack_clean(const char *out)
{
	char *dir = rail_store_dirname_of(out);
	const char *base = strrchr(out, '/');
	size_t n;
	DIR *d;
	int dfd;
	struct dirent *e;

	base = base ? base + 1 : out;
	n = strlen(base);
	if (dir == NULL || (dfd = open(dir, O_RDONLY | O_DIRECTORY |
	    O_CLOEXEC)) < 0) {
		free(dir);
		rail_error_clear();
		return;
	}
	free(dir);
	if ((d = fdopendir(dfd)) == NULL) {
		close(dfd);
		return;
	}
	while ((e = readdir(d)) != NULL) {
		const char *p = e->d_name + n + 5;
		int fd;

		if (strncmp(e->d_name, base, n) != 0 ||
		    strncmp(e->d_name + n, ".tmp-", 5) != 0 || *p == '\0' ||
		    strspn(p, "0123456789") != strlen(p))
			continue;
		fd = openat(dfd, e->d_name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
		if (fd < 0)
			continue;
		if (flock(fd, LOCK_EX | LOCK_NB) == 0)
			unlinkat(dfd, e->d_name, 0);
		close(fd);
	}
	closedir(d);
}

/* The bytes of the plain files under dir (nftw(3) keeps no state of
 * ours: a static sum, as pack runs one at a time in a process). */
static unsigned long long du_sum;

static int
du_one(const char *path, const struct stat *st, int type, struct FTW *ftw)
{
	(void)path;
	(void)ftw;
	if (type == FTW_F && S_ISREG(st->st_mode))
		du_sum += (unsigned long long)st->st_size;
	return 0;
}

/*
 * Room for the packed file, taken before HDF5 writes it (fallocate(2),
 * keeping the size): a write of HDF5's own that fails for want of room
 * leaves HDF5 1.10 with a file it cannot close, and it crashes at exit.
 * The packed file holds what the record files and the index hold, with
 * less overhead; a quarter and 64 KiB more are kept.  0; -1 with the
 * system's reason when the disk has not that room.  A file system that
 * cannot reserve (EOPNOTSUPP) is written without.
 */
static int
pack_reserve(int fd, const struct spath *sp, off_t *len)
{
	struct stat st;

	du_sum = 0;
	if (nftw(sp->dir, du_one, 16, FTW_PHYS) != 0)
		du_sum = 0;
	if (stat(sp->abs, &st) == 0)
		du_sum += (unsigned long long)st.st_size;
	*len = (off_t)(du_sum + du_sum / 4 + (64u << 10));
	if (fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, *len) == 0)
		return 0;
	*len = 0;
	if (errno == EOPNOTSUPP || errno == ENOSYS)
		return 0;
	return -1;
}

int
rail_store_pack(const char *store, const char *out)
{
	struct rctx c;
	struct strv recs = { 0 };
	char *tmp = NULL, *d = NULL;
	hid_t f = -1, gcpl = -1, lcpl = -1, g;
	size_t i;
	int rc = -1, tfd = -1;
	off_t reserved = 0;
	struct stat st;

	if (rail_store_begin_read(&c, store) < 0)
		return -1;
	if (rail_store_list_records(&c, &recs) < 0)
		goto done;
	if (access(out, F_OK) == 0) {
		rail_fail("%s: exists; pack writes a new file", out);
		goto done;
	}
	pack_clean(out);
	if ((tmp = rail_store_strfmt("%s.tmp-%ld", out,
	    (long)getpid())) == NULL)
		goto done;
	/* Locked while it is written: only a dead pack's file is removed. */
	if ((tfd = open(tmp, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW |
	    O_CLOEXEC, 0666)) < 0 || flock(tfd, LOCK_EX) < 0) {
		rail_fail("%s: cannot create %s: %s", out, tmp,
		    strerror(errno));
		if (tfd >= 0)
			unlink(tmp);
		free(tmp);
		tmp = NULL;
		goto done;
	}
	errno = 0;
	if ((f = rail_store_h5create_drv(tmp, 0)) < 0) {
		/* HDF5 says no why; the system call that failed left errno. */
		int e = errno;

		rail_fail("%s: cannot create %s%s%s", out, tmp, e ? ": " : "",
		    e ? strerror(e) : "");
		goto done;
	}
	if (pack_reserve(tfd, &c.sp, &reserved) < 0) {
		rail_fail("%s: cannot write %s: %s", out, tmp, strerror(errno));
		goto done;
	}
	gcpl = rail_store_gcpl_new();
	if (rail_store_root_attrs(f, "packed") < 0 || (g = H5Gcreate2(f,
	    "records",
	    H5P_DEFAULT, gcpl, H5P_DEFAULT)) < 0) {
		rail_error_prefix(out);
		goto done;
	}
	H5Gclose(g);
	for (i = 0; i < recs.n; i++) {
		struct rec *r = rail_store_load_record(store, c.fid, &c.sp,
		    c.layout,
		    recs.v[i]);
		char *p;

		if (r == NULL)
			goto done;
		p = rail_store_strfmt("/records/%s", recs.v[i]);
		lcpl = rail_store_lcpl_new(1, recs.v[i]);
		g = p ? H5Gcreate2(f, p, lcpl, gcpl, H5P_DEFAULT) : -1;
		H5Pclose(lcpl);
		lcpl = -1;
		free(p);
		if (g < 0 || rail_store_write_rec(g, r) < 0) {
			if (g < 0)
				rail_fail("cannot create record %s", recs.v[i]);
			rail_error_prefix(out);
			if (g >= 0)
				H5Gclose(g);
			rail_store_rec_free(r);
			goto done;
		}
		H5Gclose(g);
		rail_store_rec_free(r);
	}
	if (H5Fclose(f) < 0) {
		f = -1;
		rail_fail("%s: cannot write %s", out, tmp);
		goto done;
	}
	f = -1;
	/* The room reserved beyond the end goes back to the disk. */
	if (reserved > 0 && fstat(tfd, &st) == 0 && st.st_size < reserved)
		fallocate(tfd, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE,
		    st.st_size, reserved - st.st_size);
	if (rail_file_fsync(tmp, 0) < 0) {
		rail_error_prefix(out);
		goto done;
	}
	/* link(2) does not replace: a file made meanwhile is not lost. */
	if (link(tmp, out) < 0) {
		rail_fail("%s: %s", out, strerror(errno));
		goto done;
	}
	if ((d = rail_store_dirname_of(out)) != NULL)
		rail_file_fsync(d, 1);
	rc = 0;
done:
	if (f >= 0)
		H5Fclose(f);
	if (gcpl >= 0)
		H5Pclose(gcpl);
	if (lcpl >= 0)
		H5Pclose(lcpl);
	if (tmp != NULL)
		unlink(tmp);
	if (tfd >= 0)
		close(tfd);
	free(tmp);
	free(d);
	rail_store_strv_free(&recs);
	rail_store_end_read(&c);
	return rc;
}

int
rail_store_abspath(const char *store, char *buf, size_t size)
{
	char *abs = rail_store_abspath_dup(store);

	if (abs == NULL)
		return -1;
	if (strlen(abs) >= size) {
		free(abs);
		return rail_fail("%s: path too long", store);
	}
	strcpy(buf, abs);
	free(abs);
	return 0;
}

char *
rail_store_abspath_dup(const char *store)
{
	struct spath sp;
	char *abs;

	if (rail_store_sp_init(&sp, store) < 0)
		return NULL;
	abs = rail_strdup(sp.abs);
	rail_store_sp_free(&sp);
	return abs;
}

char *
rail_store_field(const char *s, int isname)
{
	return rail_escape(s,
	    isname ? 0 : RAIL_ESC_PERCENT | RAIL_ESC_NOT_UTF8);
}
