/*
 * store_index.c: index transactions.  Finding a store's kind (index, packed,
 * not a store), a record's place in the index (free, a record, blocked)
 * without following external links, and loading a record through it;
 * opening a store for writing (its private folders, clean-up of dead
 * writers' files, the store's flock and a record's lock); relinking a
 * renamed store; the index update (copied, edited, its links verified,
 * renamed) and writing a record's file into place.  The walk of /records
 * is store_walk.c's, the disk commit store_sync.c's, both below this.
 */
#define _GNU_SOURCE		/* F_OFD_SETLKW */
#include "store.h"
#include "store_int.h"

#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>

/* ---------------------------------------------------------- the index */

/* The kind of store path is; with keep, its open handle into *keep. */
static int
probe_file(const char *name, const char *path, hid_t *keep)
{
	hid_t f;
	htri_t h;
	char *conv, *layout;
	int st;

	h = H5Fis_hdf5(path);
	if (h <= 0)
		return rail_fail("%s: not an HDF5 file; refusing to use it as "
		    "a store (left untouched)", name);
	if ((f = rail_store_h5open(path, 0)) < 0)
		return rail_fail("%s: cannot open the HDF5 file", name);
	conv = rail_store_attr_get(f, "conventions");
	layout = rail_store_attr_get(f, "layout");
	if (keep != NULL && conv != NULL && strcmp(conv, CONVENTIONS) == 0)
		*keep = f;
	else
		H5Fclose(f);
	if (conv == NULL || strcmp(conv, CONVENTIONS) != 0) {
		free(conv);
		free(layout);
		return rail_fail("%s: an HDF5 file but not a railtools store "
		    "(no conventions = \"%s\"); left untouched", name,
		    CONVENTIONS);
	}
	st = layout != NULL && strcmp(layout, "packed") == 0 ? ST_PACKED :
	    ST_INDEX;
	free(conv);
	free(layout);
	return st;
}

/*
 * The index this process opened last, kept open while it is the file at
 * its path: an index is never edited, only replaced (renamed over), so the
 * same file (device, inode, size, modification and change times) is the
 * same index, and a writer of many tables (railpeaks, railmatch) or a
 * reader of many records (railstore export -a) opens it once, not once a
 * table.  Held open, its inode is not reused.  Not under the store's lock
 * (probe_fresh).
 */
static struct {
	dev_t dev;
	ino_t ino;
	off_t size;
	struct timespec mtim, ctim;
	hid_t f;
} kept = { 0, 0, 0, { 0, 0 }, { 0, 0 }, -1 };

static int
same_file(const struct stat *st)
{
	return kept.f >= 0 && st->st_dev == kept.dev && st->st_ino ==
	    kept.ino && st->st_size == kept.size &&
	    st->st_mtim.tv_sec == kept.mtim.tv_sec &&
	    st->st_mtim.tv_nsec == kept.mtim.tv_nsec &&
	    st->st_ctim.tv_sec == kept.ctim.tv_sec &&
	    st->st_ctim.tv_nsec == kept.ctim.tv_nsec;
}

/* The file behind an open handle of the sec2 driver (a descriptor), into
 * *st; -1 for another driver. */
static int
handle_stat(hid_t f, struct stat *st)
{
	hid_t p = H5Fget_access_plist(f);
	void *h = NULL;
	int sec2 = p >= 0 && H5Pget_driver(p) == H5FD_SEC2;

	if (p >= 0)
		H5Pclose(p);
	if (!sec2 || H5Fget_vfd_handle(f, H5P_DEFAULT, &h) < 0 || h == NULL)
		return -1;
	return fstat(*(int *)h, st);
}

static int
probe_mode(const struct spath *sp, hid_t *keep, int reuse)
{
	struct stat st;
	int s;

	if (stat(sp->abs, &st) < 0) {
		if (errno == ENOENT)
			return ST_ABSENT;
		return rail_fail("%s: %s", sp->name, strerror(errno));
	}
	if (!S_ISREG(st.st_mode))
		return rail_fail("%s: not a regular file", sp->name);
	/* Each holder of the handle closes it: one reference each. */
	if (reuse && keep != NULL && same_file(&st) &&
	    H5Iinc_ref(kept.f) >= 0) {
		*keep = kept.f;
		return ST_INDEX;
	}
	s = probe_file(sp->name, sp->abs, keep);
	/* (the file opened, which may be newer than the one stat saw) */
	if (keep != NULL && s == ST_INDEX && *keep >= 0 &&
	    handle_stat(*keep, &st) == 0 && H5Iinc_ref(*keep) >= 0) {
		if (kept.f >= 0)
			H5Fclose(kept.f);
		kept.f = *keep;
		kept.dev = st.st_dev;
		kept.ino = st.st_ino;
		kept.size = st.st_size;
		kept.mtim = st.st_mtim;
		kept.ctim = st.st_ctim;
	}
	return s;
}

int
rail_store_probe_keep(const struct spath *sp, hid_t *keep)
{
	return probe_mode(sp, keep, 1);
}

/*
 * Under the store's lock the index is opened afresh: on NFS a stat(2) may
 * be answered from the client's cache of attributes, where an open gets
 * the file as the server has it now (close-to-open), and a writer must see
 * what another host's writer has just committed.
 */
static int
probe_fresh(const struct spath *sp, hid_t *keep)
{
	return probe_mode(sp, keep, 0);
}

static int
probe(const struct spath *sp)
{
	return rail_store_probe_keep(sp, NULL);
}

int
rail_store_root_attrs(hid_t f, const char *layout)
{
	if (rail_store_attr_put_string(f, "conventions", CONVENTIONS) < 0 ||
	    rail_store_attr_put_string(f, "software", "railtools") < 0 ||
	    rail_store_attr_put_string(f, "version", rail_version()) < 0 ||
	    rail_store_attr_put_string(f, "layout", layout) < 0)
		return -1;
	return 0;
}

/*
 * A temporary name no other writer makes: the pid and a count (of the
 * process: a queued group's files wait in .tmp while others are made), and a
 * random token drawn once a process, for writers on other machines (or in
 * other pid namespaces) that share the store and may have the same pid.
 */
char *
rail_store_tmp_name(struct wctx *w)
{
	static unsigned long long token;
	static unsigned long seq;	/* a process's writes may overlap */

	if (token == 0 && getrandom(&token, sizeof token, GRND_NONBLOCK) !=
	    (ssize_t)sizeof token)
		token = (unsigned long long)rail_store_mono_now() * 1000003u ^
		    (unsigned long long)getpid() << 32;
	return rail_store_strfmt("%s/%ld.%lu.%016llx.h5", w->sp.tmp,
	    (long)getpid(), ++seq, token);
}

static int
index_create(struct wctx *w)
{
	char *tmp = rail_store_tmp_name(w);
	hid_t f, g, gcpl;
	int rc = -1;

	if (tmp == NULL)
		return -1;
	if ((f = rail_store_h5create(tmp)) < 0) {
		rail_fail("%s: cannot create %s", w->sp.name, tmp);
		goto out;
	}
	gcpl = rail_store_gcpl_new();
	g = H5Gcreate2(f, "records", H5P_DEFAULT, gcpl, H5P_DEFAULT);
	H5Pclose(gcpl);
	if (g < 0 || rail_store_root_attrs(f, "index") < 0) {
		rail_error_prefix(w->sp.name);
		H5Fclose(f);
		goto out;
	}
	H5Gclose(g);
	if (rail_store_h5close_write(f, tmp) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	if (rail_store_commit_file(tmp, w->sp.abs) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	rc = 0;
out:
	if (rc < 0)
		unlink(tmp);
	free(tmp);
	return rc;
}

/*
 * The file an external link of the index names, as HDF5 finds it: an
 * absolute name as it is, a relative one in the folder of the (real) index
 * file.  Links name the record folder STORE.h5.d by the index's name; when
 * the link's folder is another STORE.d (the store was renamed as a pair,
 * mv a.h5 b.h5; mv a.h5.d b.h5.d, or copied, cp a.h5 b.h5; cp -r a.h5.d
 * b.h5.d) and this store's folder has the same path, that is the record's:
 * a copy is read from its own folder, not from its original's (which HDF5
 * follows, silently, while the original is there).  The next writer
 * rewrites such links (index_relink), so that HDF5 itself finds the
 * records again.
 */
char *
rail_store_link_target(const struct spath *sp, const char *fn)
{
	const char *sl = strchr(fn, '/');
	size_t n = strlen(sp->base);
	struct stat st;
	char *t;

	if (fn[0] == '/')
		return rail_strdup(fn);
	if ((t = rail_store_strfmt("%s/%s", sp->top, fn)) == NULL)
		return NULL;
	if (sl != NULL && sl - fn > 2 && sl[-1] == 'd' && sl[-2] == '.' &&
	    !((size_t)(sl - fn) == n + 2 && strncmp(fn, sp->base, n) == 0)) {
		char *alt = rail_store_strfmt("%s%s", sp->dir, sl);

		if (alt != NULL && stat(alt, &st) == 0) {
			free(t);
			return alt;
		}
		free(alt);
	}
	return t;
}

/* Whether an external link's file name is in this store's own folder. */
static int
link_is_ours(const struct spath *sp, const char *fn)
{
	size_t n = strlen(sp->base);

	return strncmp(fn, sp->base, n) == 0 && strncmp(fn + n, ".d/", 3) == 0;
}

/*
 * Where a name stands in the index: free, a record (an external link,
 * whose target file is returned), or blocked (a prefix of another record,
 * or has a record as its prefix).  Walks one component at a time so as
 * never to follow an external link.
 */
int
rail_store_name_state(hid_t f, const struct spath *sp, const char *name,
    char **target)
{
	char *path = rail_store_strfmt("/records/%s", name), *p;
	H5L_info_t li;
	int st = NAME_FREE;

	*target = NULL;
	if (path == NULL)
		return -1;
	p = path + strlen("/records");
	for (;;) {
		char *e = strchr(p + 1, '/'), c = 0;
		htri_t ex;

		if (e != NULL) {
			c = *e;
			*e = '\0';
		}
		ex = H5Lexists(f, path, H5P_DEFAULT);
		if (ex <= 0) {
			st = NAME_FREE;
			break;
		}
		if (H5Lget_info(f, path, &li, H5P_DEFAULT) < 0) {
			st = NAME_BLOCKED;
			break;
		}
		if (e == NULL) {
			if (li.type == H5L_TYPE_EXTERNAL) {
				char *buf = rail_malloc(li.u.val_size + 1);
				const char *fn = NULL, *on = NULL;
				unsigned fl;

				st = NAME_RECORD;
				if (buf != NULL && H5Lget_val(f, path, buf,
				    li.u.val_size, H5P_DEFAULT) >= 0 &&
				    H5Lunpack_elink_val(buf, li.u.val_size,
				    &fl, &fn, &on) >= 0)
					*target = rail_store_link_target(sp,
					    fn);
				free(buf);
				if (*target == NULL) {
					free(path);
					return rail_fail("cannot read its "
					    "link in the index");
				}
			} else
				st = NAME_BLOCKED;
			break;
		}
		if (li.type != H5L_TYPE_HARD ||
		    rail_store_object_type(f, path) != H5I_GROUP) {
			st = NAME_BLOCKED;
			break;
		}
		*e = c;
		p = e;
	}
	free(path);
	return st;
}

/*
 * A record of a store, from its file (index layout) or its group; the
 * message names neither the store nor the record (rail_store_load_record does).
 */
struct rec *
rail_store_load_record_only(hid_t f, const struct spath *sp, int layout,
    const char *name, const char *only)
{
	struct rec *r = NULL;
	char *target = NULL, *path;
	struct stat st;
	hid_t rf, g;
	int s;

	if (!rail_store_valid_record(name)) {
		rail_fail("invalid record name");
		return NULL;
	}
	if (layout == ST_PACKED) {
		if ((path = rail_store_strfmt("/records/%s", name)) == NULL)
			return NULL;
		if (H5Lexists(f, "/records", H5P_DEFAULT) > 0 &&
		    (g = H5Gopen2(f, path, H5P_DEFAULT)) >= 0) {
			if (H5Aexists(g, "created") > 0)
				r = rail_store_read_rec_only(g, name, only, 0);
			else
				rail_fail("no such record");
			H5Gclose(g);
		} else
			rail_fail("no such record");
		free(path);
		return r;
	}
	if ((s = rail_store_name_state(f, sp, name, &target)) < 0)
		return NULL;
	if (s != NAME_RECORD) {
		rail_fail("no such record");
		return NULL;
	}
	if ((rf = rail_store_h5open(target, 0)) < 0) {
		if (stat(target, &st) < 0)
			rail_fail("cannot open %s: %s", target,
			    strerror(errno));
		else
			rail_fail("cannot open %s: damaged, or not an HDF5 "
			    "file", target);
		free(target);
		return NULL;
	}
	if ((r = rail_store_read_rec_only(rf, name, only, 0)) == NULL)
		rail_error_prefix(target);
	H5Fclose(rf);
	free(target);
	return r;
}

struct rec *
rail_store_load_record_bare(hid_t f, const struct spath *sp, int layout,
    const char *name)
{
	return rail_store_load_record_only(f, sp, layout, name, NULL);
}

struct rec *
rail_store_load_record(const char *sname, hid_t f, const struct spath *sp,
    int layout,
    const char *name)
{
	struct rec *r = rail_store_load_record_bare(f, sp, layout, name);

	if (r == NULL)
		rail_fail("%s: record %s: %s", sname, name, rail_error());
	return r;
}

/* ------------------------------------------------------------- writing */

static int index_relink(struct wctx *w);

void
rail_store_end_write(struct wctx *w)
{
	if (w->fid >= 0)
		H5Fclose(w->fid);
	if (w->recf >= 0)
		H5Fclose(w->recf);	/* a copy in memory: nothing on disk */
	free(w->rectmp);
	if (w->reclock >= 0)
		close(w->reclock);	/* releases the record's OFD lock */
	if (w->lockfd >= 0)
		close(w->lockfd);	/* releases the flock */
	if (w->pre != NULL)
		unlink(w->pre);		/* written, not stored */
	free(w->pre);
	if (w->tmpfd >= 0)
		close(w->tmpfd);
	rail_store_strv_free(&w->pending);
	rail_store_strv_free(&w->pendtarget);
	rail_store_sp_free(&w->sp);
}

/*
 * Files in .tmp are a dead writer's: every live writer holds the lock.
 * The folder is opened without following a link and only its own entries
 * are removed (a link among them is removed, not followed; a folder is left
 * alone), so that clean-up never reaches outside the store.
 */
static void
clean_tmp(const char *dir)
{
	int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
	int fd;
	DIR *d;
	struct dirent *e;
	struct stat st;

	if (dfd < 0)
		return;
	fd = openat(dfd, ".tmp", O_RDONLY | O_DIRECTORY | O_NOFOLLOW |
	    O_CLOEXEC);
	close(dfd);
	if (fd < 0)
		return;
	if ((d = fdopendir(fd)) == NULL) {
		close(fd);
		return;
	}
	while ((e = readdir(d)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		if (fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
		    !S_ISDIR(st.st_mode))
			unlinkat(fd, e->d_name, 0);
	}
	closedir(d);
}

/*
 * A private folder of the store (STORE.d, STORE.d/.tmp), created when
 * absent: it must be a plain folder, not a symbolic link, owned by the
 * user who writes or by owner (the owner of the store's index), or it is
 * refused; clean-up removes files in it.
 */
static int
private_dir(const char *store, const char *path, uid_t owner, uid_t *uid)
{
	struct stat st;

	if (mkdir(path, 0777) < 0 && errno != EEXIST)
		return rail_fail("%s: cannot create %s: %s", store, path,
		    strerror(errno));
	if (lstat(path, &st) < 0)
		return rail_fail("%s: %s: %s", store, path, strerror(errno));
	if (S_ISLNK(st.st_mode))
		return rail_fail("%s: %s is a symbolic link; a store's "
		    "private folders must be plain folders (refused, nothing "
		    "written)", store, path);
	if (!S_ISDIR(st.st_mode))
		return rail_fail("%s: %s is not a folder", store, path);
	if (st.st_uid != geteuid() && st.st_uid != owner)
		return rail_fail("%s: %s belongs to user %ld, neither you nor "
		    "the owner of the store (refused, nothing written)", store,
		    path, (long)st.st_uid);
	if (uid != NULL)
		*uid = st.st_uid;
	return 0;
}

/*
 * Open a store for writing.  Every writer holds a shared flock on .tmp
 * while it works, so that clean-up (which needs it exclusive) removes only
 * files of writers that died.  pre(w, arg), when given, runs before the
 * store's lock is taken: work that does not depend on the store's state
 * (writing a new record's file) is not serialised with other writers.
 * fast 1: the fast path (below); 2: no more than that, no lock and no
 * index (the queue of a group of records, store_queue.c, which takes the
 * lock later, once for the group).
 */
int
rail_store_begin_write_mode(struct wctx *w, const char *store, int create,
    int (*pre)(struct wctx *, void *), void *arg, int fast)
{
	struct stat st;
	char *lock;
	uid_t owner;
	int s;

	memset(w, 0, sizeof *w);
	w->lockfd = -1;
	w->reclock = -1;
	w->fid = -1;
	w->recf = -1;
	w->tmpfd = -1;
	w->fast = fast == 1;
	rail_store_h5_quiet();
	if (rail_store_sp_init(&w->sp, store) < 0)
		return -1;
	/*
	 * Refuse a foreign file before creating anything next to it; a store
	 * in use (its lock file exists) is probed once, under the lock.
	 */
	if ((lock = rail_store_strfmt("%s/.lock", w->sp.dir)) == NULL)
		goto fail;
	if (lstat(lock, &st) == 0 && S_ISREG(st.st_mode) &&
	    stat(w->sp.abs, &st) == 0)
		s = ST_INDEX;
	else if ((s = probe(&w->sp)) < 0) {
		free(lock);
		goto fail;
	}
	free(lock);
	if (s == ST_PACKED) {
		rail_fail("%s: a packed store is read-only (merge it into a "
		    "new store to add to it)", store);
		goto fail;
	}
	if (s == ST_ABSENT && !create) {
		rail_fail("%s: no such store; a stream adds only to a store "
		    "that exists (give -o to create one)", store);
		goto fail;
	}
	owner = s == ST_ABSENT || stat(w->sp.abs, &st) < 0 ? geteuid() :
	    st.st_uid;
	if (private_dir(store, w->sp.dir, owner, &owner) < 0 ||
	    private_dir(store, w->sp.tmp, owner, NULL) < 0)
		goto fail;
	if ((w->tmpfd = open(w->sp.tmp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW |
	    O_CLOEXEC)) < 0) {
		rail_fail("%s: %s: %s", store, w->sp.tmp, strerror(errno));
		goto fail;
	}
	/* No writer at work (none holds .tmp): what is there is a dead
	 * writer's. */
	if (flock(w->tmpfd, LOCK_EX | LOCK_NB) == 0)
		clean_tmp(w->sp.dir);
	while (flock(w->tmpfd, LOCK_SH) < 0)
		if (errno != EINTR) {
			rail_fail("%s: cannot lock %s: %s", store, w->sp.tmp,
			    strerror(errno));
			goto fail;
		}
	if (pre != NULL && pre(w, arg) < 0)
		goto fail;
	if (fast == 2)
		return 0;	/* prepared: the files are ours, no lock */
	if (fast) {
		/*
		 * A table added to a record changes no link of the index:
		 * the index is read as a reader reads it, and the record is
		 * locked by itself (rail_store_record_lock).  Anything else
		 * takes the store's lock (1: not for the fast path).
		 */
		if ((s = rail_store_probe_keep(&w->sp, &w->fid)) != ST_INDEX ||
		    index_relink(w) < 0 || w->pending.n > 0) {
			rail_store_end_write(w);
			rail_error_clear();
			return 1;
		}
		return 0;
	}
	if ((lock = rail_store_strfmt("%s/.lock", w->sp.dir)) == NULL)
		goto fail;
	w->lockfd = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC,
	    0666);
	if (w->lockfd < 0) {
		rail_fail("%s: %s: %s", store, lock, strerror(errno));
		free(lock);
		goto fail;
	}
	while (flock(w->lockfd, LOCK_EX) < 0) {
		if (errno != EINTR) {
			rail_fail("%s: cannot lock %s: %s", store, lock,
			    strerror(errno));
			free(lock);
			goto fail;
		}
	}
	free(lock);
	/* Another writer may have created or replaced it meanwhile. */
	if ((s = probe_fresh(&w->sp, &w->fid)) < 0)
		goto fail;
	if (s == ST_PACKED) {
		rail_fail("%s: a packed store is read-only", store);
		goto fail;
	}
	if (s == ST_ABSENT && !create) {
		rail_fail("%s: no such store; a stream adds only to a store "
		    "that exists (give -o to create one)", store);
		goto fail;
	}
	if (s == ST_ABSENT && index_create(w) < 0)
		goto fail;
	if (w->fid < 0 && (w->fid = rail_store_h5open(w->sp.abs, 0)) < 0) {
		rail_fail("%s: cannot open the index", store);
		goto fail;
	}
	if (index_relink(w) < 0)
		goto fail;
	return 0;
fail:
	rail_store_end_write(w);
	return -1;
}

int
rail_store_begin_write(struct wctx *w, const char *store, int create,
    int (*pre)(struct wctx *, void *), void *arg)
{
	return rail_store_begin_write_mode(w, store, create, pre, arg, 0);
}

/*
 * A record file is rewritten only by a writer that holds its record's lock:
 * one byte of STORE.d/.reclock, at an offset hashed from the record's name
 * (FNV-1a, modulo 65521), locked with an open file description lock
 * (F_OFD_SETLKW), which the kernel releases when its holder dies, as it
 * does the store's flock.  A file of its own: NFS and SMB emulate flock(2)
 * as a byte-range lock of the whole file, which would meet these on
 * .lock.  No reader takes either (HDF5's own flock of the files it opens
 * is not disturbed).  Writers that add a table hold this lock alone;
 * writers that replace a record hold the store's lock first, so no two
 * wait for each other in the other order.  Two names on one byte only wait
 * for each other.  0 with w->reclock, 1 when the system has no such locks
 * (then the store's lock alone serialises writers), or -1.
 */
int
rail_store_record_lock(struct wctx *w, const char *name)
{
	uint64_t h = 0xcbf29ce484222325u;
	const unsigned char *p;
	struct flock fl;
	char *lock;
	int fd;

	if (w->reclock >= 0)
		close(w->reclock);
	w->reclock = -1;
	for (p = (const unsigned char *)name; *p; p++)
		h = (h ^ *p) * 0x100000001b3u;
	if ((lock = rail_store_strfmt("%s/.reclock", w->sp.dir)) == NULL)
		return -1;
	fd = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
	if (fd < 0) {
		rail_fail("%s: %s", lock, strerror(errno));
		free(lock);
		return -1;
	}
	free(lock);
#ifdef F_OFD_SETLKW
	memset(&fl, 0, sizeof fl);
	fl.l_type = F_WRLCK;
	fl.l_whence = SEEK_SET;
	fl.l_start = (off_t)(h % 65521);	/* small: NLM may be 32-bit */
	fl.l_len = 1;
	while (fcntl(fd, F_OFD_SETLKW, &fl) < 0) {
		int e = errno;

		if (e == EINTR)
			continue;
		close(fd);
		/* No such locks here (or not so many): the store's lock. */
		if (e == EINVAL || e == EOVERFLOW || e == ENOLCK ||
		    e == EOPNOTSUPP)
			return 1;
		return rail_fail("cannot lock record %s: %s", name,
		    strerror(e));
	}
	w->reclock = fd;
	return 0;
#else
	(void)fl;
	close(fd);
	return 1;
#endif
}

/* The file name of the external link at path, allocated; NULL if none. */
char *
rail_store_elink_file(hid_t f, const char *path)
{
	H5L_info_t li;
	const char *fn = NULL, *on = NULL;
	unsigned fl;
	char *buf, *out = NULL;

	if (H5Lget_info(f, path, &li, H5P_DEFAULT) < 0 ||
	    li.type != H5L_TYPE_EXTERNAL)
		return NULL;
	if ((buf = rail_malloc(li.u.val_size + 1)) == NULL)
		return NULL;
	if (H5Lget_val(f, path, buf, li.u.val_size, H5P_DEFAULT) >= 0 &&
	    H5Lunpack_elink_val(buf, li.u.val_size, &fl, &fn, &on) >= 0)
		out = rail_strdup(fn);
	free(buf);
	return out;
}

/*
 * A write reports success only for a record that reads back: the index's
 * link (in f, the index or its new copy), resolved as HDF5 resolves it
 * (an absolute name, or relative to the folder of the index file), leads
 * to the file just written (the same inode).
 */
int
rail_store_verify_link(const struct wctx *w, hid_t f, const char *name)
{
	char *rel = rail_store_record_relpath(name), *final = NULL,
	    *path = NULL;
	char *fn = NULL, *got = NULL;
	struct stat a, b;
	int ok = 0;

	if (rel == NULL || (final = rail_store_strfmt("%s/%s", w->sp.dir,
	    rel)) == NULL ||
	    (path = rail_store_strfmt("/records/%s", name)) == NULL)
		goto out;
	if ((fn = rail_store_elink_file(f, path)) != NULL &&
	    (got = fn[0] == '/' ? rail_strdup(fn) : rail_store_strfmt("%s/%s",
	    w->sp.top,
	    fn)) != NULL && stat(got, &a) == 0 && stat(final, &b) == 0)
		ok = a.st_dev == b.st_dev && a.st_ino == b.st_ino;
	if (!ok)
		rail_fail("%s: record %s was written to %s, but the index does "
		    "not lead there; not stored", w->sp.name, name, final);
out:
	free(got);
	free(fn);
	free(path);
	free(final);
	free(rel);
	return ok ? 0 : -1;
}

static herr_t
first_cb(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
	(void)g;
	(void)info;
	*(char **)data = rail_strdup(name);
	return 1;
}

/*
 * Whether the index's links name another STORE.d than this store's (the
 * store was renamed): looks at the first record only, as one writer makes
 * all the links of a store alike.
 */
static int
index_renamed(const struct wctx *w)
{
	char *path = rail_strdup("/records"), *name, *fn;
	int r = 0, depth;

	/* Bounded: a hostile index's groups may link back to an ancestor. */
	for (depth = 0; path != NULL && depth < 256; depth++) {
		H5L_info_t li;
		hid_t g = H5Gopen2(w->fid, path, H5P_DEFAULT);
		hsize_t idx = 0;
		char *sub;

		name = NULL;
		if (g < 0)
			break;
		H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, first_cb,
		    &name);
		H5Gclose(g);
		if (name == NULL)
			break;
		sub = rail_store_strfmt("%s/%s", path, name);
		free(name);
		free(path);
		path = sub;
		if (path == NULL || H5Lget_info(w->fid, path, &li,
		    H5P_DEFAULT) < 0)
			break;
		if (li.type == H5L_TYPE_EXTERNAL) {
			fn = rail_store_elink_file(w->fid, path);
			r = fn != NULL && fn[0] != '/' && !link_is_ours(&w->sp,
			    fn);
			free(fn);
			break;
		}
		if (li.type != H5L_TYPE_HARD ||
		    rail_store_object_type(w->fid, path) != H5I_GROUP)
			break;
	}
	free(path);
	rail_error_clear();
	return r;
}

/*
 * A renamed store: every relative link that names another STORE.d is
 * queued to name this one (the rest of its path kept), so that the next
 * index commit makes HDF5 find the records again.
 */
static int
index_relink(struct wctx *w)
{
	struct strv names = { 0 };
	static struct strv checked;	/* stores found in place */
	size_t i;
	int rc = 0;

	/* A store is renamed between runs: one look per process. */
	if (rail_store_strv_has(&checked, w->sp.abs))
		return 0;
	if (!index_renamed(w)) {
		if (rail_store_strv_add(&checked, w->sp.abs) < 0)
			rail_error_clear();
		return 0;
	}
	if (rail_store_walk(w->fid, "/records", "", ST_INDEX, &names) < 0) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	for (i = 0; i < names.n && rc == 0; i++) {
		char *p = rail_store_strfmt("/records/%s", names.v[i]), *fn,
		    *nt;
		const char *sl;

		fn = p != NULL ? rail_store_elink_file(w->fid, p) : NULL;
		free(p);
		if (fn == NULL || fn[0] == '/' || link_is_ours(&w->sp, fn) ||
		    (sl = strchr(fn, '/')) == NULL) {
			free(fn);
			continue;
		}
		nt = rail_store_strfmt("%s.d%s", w->sp.base, sl);
		if (nt == NULL || rail_store_strv_add(&w->pending,
		    names.v[i]) < 0 ||
		    rail_store_strv_add(&w->pendtarget, nt) < 0)
			rc = -1;
		free(nt);
		free(fn);
	}
	rail_store_strv_free(&names);
	return rc;
}

/* Add external links for the names in w->pending: a copy (in memory),
 * edited, written, renamed. */
int
rail_store_index_commit(struct wctx *w)
{
	char *tmp, *lname;
	hid_t f, lcpl;
	size_t i, j;
	int rc = -1;

	if (w->pending.n == 0)
		return 0;
	if ((tmp = rail_store_tmp_name(w)) == NULL)
		return -1;
	if ((f = rail_store_h5open_copy(w->sp.abs, tmp)) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	for (i = 0; i < w->pending.n; i++) {
		if ((lname = rail_store_strfmt("/records/%s",
		    w->pending.v[i])) == NULL)
			break;
		lcpl = rail_store_lcpl_new(1, w->pending.v[i]);
		/* A relinked record's old link goes first. */
		if (H5Lexists(f, lname, H5P_DEFAULT) > 0)
			H5Ldelete(f, lname, H5P_DEFAULT);
		if (H5Lcreate_external(w->pendtarget.v[i], "/", f, lname, lcpl,
		    H5P_DEFAULT) < 0) {
			rail_fail("%s: cannot link record %s", w->sp.name,
			    w->pending.v[i]);
			H5Pclose(lcpl);
			free(lname);
			break;
		}
		H5Pclose(lcpl);
		free(lname);
	}
	/* Each new link leads to its record file, or nothing is renamed. */
	for (j = 0; i == w->pending.n && j < w->pending.n; j++)
		if (rail_store_verify_link(w, f, w->pending.v[j]) < 0)
			i = 0;
	if (i < w->pending.n) {
		H5Fclose(f);
		goto out;
	}
	if (rail_store_h5close_write(f, tmp) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	H5Fclose(w->fid);
	w->fid = -1;
	if (rail_store_commit_file(tmp, w->sp.abs) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	rail_store_strv_free(&w->pending);
	rail_store_strv_free(&w->pendtarget);
	rc = 0;
out:
	if (rc < 0)
		unlink(tmp);
	free(tmp);
	return rc;
}

/* Write a record's file (whole, then renamed) and note a new name. */
int
rail_store_rec(struct wctx *w, const char *name, const struct rec *r, int isnew)
{
	char *rel = rail_store_record_relpath(name), *final = NULL, *d = NULL,
	    *tmp;
	int rc = -1;

	if (rel == NULL || (final = rail_store_strfmt("%s/%s", w->sp.dir,
	    rel)) == NULL ||
	    (d = rail_store_dirname_of(final)) == NULL
	    || (tmp = rail_store_tmp_name(w)) == NULL)
		goto out;
	if (rail_store_mkdir_p(d) < 0) {
		rail_error_prefix(w->sp.name);
		free(tmp);
		goto out;
	}
	/* A file written before the lock (pre_psd) is this record's. */
	if (w->pre != NULL) {
		free(tmp);
		tmp = w->pre;
		w->pre = NULL;
	} else if (rail_store_write_rec_file(tmp, r) < 0) {
		rail_error_prefix(w->sp.name);
		unlink(tmp);
		free(tmp);
		goto out;
	}
	if (rail_store_commit_file(tmp, final) < 0) {
		rail_error_prefix(w->sp.name);
		unlink(tmp);
		free(tmp);
		goto out;
	}
	free(tmp);
	rc = 0;
	if (isnew) {
		char *target = rail_store_strfmt("%s.d/%s", w->sp.base, rel);

		if (target == NULL ||
		    rail_store_strv_add(&w->pending, name) < 0 ||
		    rail_store_strv_add(&w->pendtarget, target) < 0)
			rc = -1;
		free(target);
	}
out:
	free(rel);
	free(final);
	free(d);
	return rc;
}
