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
 * writers of one record's file by a byte of the same file (record_lock);
 * the kernel releases both when their holder dies: no stale lock, and one
 * order (the store's before a record's), so no deadlock.  Readers take no
 * lock.
 */
#define _GNU_SOURCE		/* syncfs(2) */
#include "store.h"

#include <sys/file.h>
#include <sys/stat.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "rail_config.h"
#include "atomicfile.h"
#include "digest.h"
#include "escape.h"
#include "recname.h"
#include "sha256.h"
#include "utf8.h"


#define CONVENTIONS "rail-store 1"
/*
 * Datasets this long are chunked and deflated.  A PSD's columns (a few
 * thousand doubles of noise) hardly compress and deflating them cost more
 * than the rest of a record's writing; long tables still compress.
 */
#define CHUNK_MIN 65536
/* Each table group's digest of its columns (rail_table_digest), so that a
 * derived table's parent is checked without reading the parent. */
#define DIGEST_ATTR "table_sha256"
#define CHUNK_MAX 65536

enum { ST_ABSENT, ST_INDEX, ST_PACKED };
enum { NAME_FREE, NAME_RECORD, NAME_BLOCKED };

struct spath {
	const char *name;	/* as given, for messages */
	char *abs;		/* absolute path of the index file */
	char *top;		/* the folder that holds it */
	char *base;		/* its file name */
	char *dir;		/* abs + ".d": the record files */
	char *tmp;		/* dir + "/.tmp": files being written */
};

struct strv {
	char **v;
	size_t n, cap;
};

/* A record in memory: its attributes and its tables. */
struct rec {
	rail_block *meta;	/* table "record", metadata only */
	rail_block **tab;	/* each with the attributes of its own group */
	size_t ntab;
};

struct wctx {
	struct spath sp;
	int lockfd;		/* the store's lock; -1 on the fast path */
	int fast;		/* adding a table under its record's lock only */
	int reclock;		/* the record file, flock'ed (record_lock) */
	hid_t fid;		/* the index, read-only */
	unsigned long seq;	/* temporary names */
	struct strv pending;	/* names given in this call, not yet indexed */
	struct strv pendtarget;
	int tmpfd;		/* STORE.d/.tmp, flock shared while writing */
	char *pre;		/* a record file written before the lock */
};

/* Record-level attributes (SPEC §6), in the order they are written. */
static const char *const reckeys[] = {
	"source", "source_path", "source_sha256", "channel", "fs_hz",
	"n_samples", "start_s", "end_s", "speed_mps", NULL
};
/* Always numbers (doubles), whatever the digits look like. */
static const char *const dblkeys[] = {
	"fs_hz", "start_s", "end_s", "scale", "enbw_hz", "dof", "confidence",
	"speed_mps", "band_lo_hz", "band_hi_hz", "min_prominence_db",
	"df_hz", "tolerance", NULL
};
/* Always strings (a file may be called "2024"). */
static const char *const strkeys[] = {
	"source", "source_path", "source_sha256", "unit", "window",
	"detrend", "scaling", "average", "interpolation", "created", NULL
};

static int
inlist(const char *const *l, const char *s)
{
	for (; *l != NULL; l++)
		if (strcmp(*l, s) == 0)
			return 1;
	return 0;
}

/* Doubles by name: the vocabulary's numbers, SI-suffixed keys, parameters. */
static int
dblkey(const char *k)
{
	static const char *const suf[] = { "_hz", "_s", "_m", "_mps", "_db",
	    NULL };
	size_t i, n = strlen(k), m;

	if (inlist(dblkeys, k) || strncmp(k, "param_", 6) == 0)
		return 1;
	for (i = 0; suf[i] != NULL; i++) {
		m = strlen(suf[i]);
		if (n > m && strcmp(k + n - m, suf[i]) == 0)
			return 1;
	}
	return 0;
}

static char *
strfmt(const char *fmt, ...) RAIL_PRINTF(1, 2);

static char *
strfmt(const char *fmt, ...)
{
	va_list ap;
	int n;
	char *s;

	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0 || (s = rail_malloc((size_t)n + 1)) == NULL)
		return NULL;
	va_start(ap, fmt);
	vsnprintf(s, (size_t)n + 1, fmt, ap);
	va_end(ap);
	return s;
}

static int
strv_add(struct strv *sv, const char *s)
{
	char **nv;

	if (sv->n == sv->cap) {
		size_t cap = sv->cap ? 2 * sv->cap : 16;

		if ((nv = rail_realloc(sv->v, cap * sizeof *nv)) == NULL)
			return -1;
		sv->v = nv;
		sv->cap = cap;
	}
	if ((sv->v[sv->n] = rail_strdup(s)) == NULL)
		return -1;
	sv->n++;
	return 0;
}

static void
strv_free(struct strv *sv)
{
	size_t i;

	for (i = 0; i < sv->n; i++)
		free(sv->v[i]);
	free(sv->v);
	memset(sv, 0, sizeof *sv);
}

static int
strv_has(const struct strv *sv, const char *s)
{
	size_t i;

	for (i = 0; i < sv->n; i++)
		if (strcmp(sv->v[i], s) == 0)
			return 1;
	return 0;
}

static int
utf8_valid(const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	size_t n = strlen(s), k;

	for (; n > 0; p += k, n -= k)
		if ((k = rail_utf8_seq(p, n)) == 0)
			return 0;
	return 1;
}

static int
has_control(const char *s)
{
	for (; *s; s++)
		if ((unsigned char)*s < 0x20 || *s == 0x7f)
			return 1;
	return 0;
}

static int
cmpstr(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* HDF5 prints its error stack by default; the library never prints. */
static void
h5_quiet(void)
{
	H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

/*
 * File access: our own locking replaces HDF5's (which fails on file systems
 * without flock and would not protect a rename-based design anyway); the
 * v1.8 file format keeps the files readable by MATLAB and older tools.
 */
static hid_t
fapl_drv(int writing, int core)
{
	hid_t p = H5Pcreate(H5P_FILE_ACCESS);

	if (p < 0)
		return -1;
	H5Pset_fclose_degree(p, H5F_CLOSE_STRONG);
	H5Pset_file_locking(p, 0, 1);
	/*
	 * A file being written is private (a temporary name) and small: it
	 * is made in memory and written in one piece when it is closed,
	 * instead of in HDF5's hundreds of small writes and reads.
	 */
	if (writing) {
		H5Pset_libver_bounds(p, H5F_LIBVER_V18, H5F_LIBVER_V18);
		if (core)
			H5Pset_fapl_core(p, 1 << 16, 1);
	}
	return p;
}

static hid_t
fapl_new(int writing)
{
	return fapl_drv(writing, 1);
}

static hid_t
h5open(const char *path, int rdwr)
{
	hid_t p = fapl_new(rdwr), f;

	f = H5Fopen(path, rdwr ? H5F_ACC_RDWR : H5F_ACC_RDONLY, p);
	H5Pclose(p);
	return f;
}

/*
 * Attributes (and a group's links) stay in the object's header (compact
 * storage) up to this many rather than the default 8: a table has 20 to
 * 40 attributes and up to a dozen columns, and HDF5's dense storage (a
 * fractal heap and two B-trees per object) costs more to make than the
 * table's data.
 */
#define ATTR_COMPACT 64

/* Groups that remember the order of their links and attributes. */
static hid_t
gcpl_new(void)
{
	hid_t p = H5Pcreate(H5P_GROUP_CREATE);

	H5Pset_link_creation_order(p, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_creation_order(p, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_phase_change(p, ATTR_COMPACT, ATTR_COMPACT - 16);
	/* Likewise a table's columns: a group of more than 8 links would
	 * move them to dense storage, condensing its header at each. */
	H5Pset_link_phase_change(p, ATTR_COMPACT, ATTR_COMPACT - 16);
	return p;
}

/* A new file; core: made in memory (a record, an index), else on disk (a
 * packed store, which may be large). */
static hid_t
h5create_drv(const char *path, int core)
{
	hid_t fc = H5Pcreate(H5P_FILE_CREATE), fa = fapl_drv(1, core), f;

	H5Pset_link_creation_order(fc, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_creation_order(fc, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_phase_change(fc, ATTR_COMPACT, ATTR_COMPACT - 16);
	f = H5Fcreate(path, H5F_ACC_TRUNC, fc, fa);
	H5Pclose(fc);
	H5Pclose(fa);
	return f;
}

static hid_t
h5create(const char *path)
{
	return h5create_drv(path, 1);
}

/* Links named by name: labelled UTF-8 when the name is, else ASCII. */
static hid_t
lcpl_new(int intermediate, const char *name)
{
	hid_t p = H5Pcreate(H5P_LINK_CREATE);

	H5Pset_char_encoding(p, utf8_valid(name) ? H5T_CSET_UTF8 :
	    H5T_CSET_ASCII);
	if (intermediate)
		H5Pset_create_intermediate_group(p, 1);
	return p;
}

/* ---------------------------------------------------------------- paths */

static void
sp_free(struct spath *sp)
{
	free(sp->abs);
	free(sp->top);
	free(sp->base);
	free(sp->dir);
	free(sp->tmp);
	memset(sp, 0, sizeof *sp);
}

static int
sp_init(struct spath *sp, const char *store)
{
	const char *slash;
	char *d, *top;
	struct stat st;

	memset(sp, 0, sizeof *sp);
	sp->name = store;
	if (store == NULL || *store == '\0')
		return rail_fail("empty store name");
	slash = strrchr(store, '/');
	if (slash != NULL && slash[1] == '\0')
		return rail_fail("%s: a store is a file, not a folder", store);
	if (slash == NULL)
		d = rail_strdup(".");
	else if (slash == store)
		d = rail_strdup("/");
	else {
		d = rail_malloc((size_t)(slash - store) + 1);
		if (d != NULL) {
			memcpy(d, store, (size_t)(slash - store));
			d[slash - store] = '\0';
		}
	}
	if (d == NULL)
		return -1;
	top = realpath(d, NULL);
	if (top == NULL) {
		rail_fail("%s: %s: %s", store, d, strerror(errno));
		free(d);
		return -1;
	}
	free(d);
	sp->top = top;
	sp->base = rail_strdup(slash ? slash + 1 : store);
	if (sp->base == NULL)
		goto fail;
	if (strcmp(sp->base, ".") == 0 || strcmp(sp->base, "..") == 0) {
		rail_fail("%s: a store is a file, not a folder", store);
		goto fail;
	}
	sp->abs = strfmt("%s%s%s", top, strcmp(top, "/") ? "/" : "",
	    sp->base);
	if (sp->abs == NULL)
		goto fail;
	/*
	 * An index reached through a symbolic link is the file it points to:
	 * its folder is the one HDF5 resolves the links against when the
	 * real file is opened, and a writer renames over the real file, not
	 * over the link (which would fork the store).
	 */
	if (lstat(sp->abs, &st) == 0 && S_ISLNK(st.st_mode)) {
		char *real = realpath(sp->abs, NULL), *s2;

		if (real == NULL) {
			rail_fail("%s: a symbolic link to %s", store,
			    errno == ENOENT ? "a missing file" :
			    strerror(errno));
			goto fail;
		}
		s2 = strrchr(real, '/');
		free(sp->top);
		free(sp->base);
		free(sp->abs);
		sp->top = s2 == real ? rail_strdup("/") :
		    strndup(real, (size_t)(s2 - real));
		sp->base = rail_strdup(s2 + 1);
		sp->abs = real;
		if (sp->top == NULL || sp->base == NULL)
			goto fail;
	}
	if ((sp->dir = strfmt("%s.d", sp->abs)) == NULL ||
	    (sp->tmp = strfmt("%s/.tmp", sp->dir)) == NULL)
		goto fail;
	return 0;
fail:
	sp_free(sp);
	return -1;
}

/* Lexical clean-up of an absolute path: no ".", "..", or "//". */
static char *
path_clean(const char *in)
{
	char *out = rail_malloc(strlen(in) + 2);
	size_t n = 0;
	const char *p = in, *e;

	if (out == NULL)
		return NULL;
	while (*p) {
		while (*p == '/')
			p++;
		if (*p == '\0')
			break;
		e = strchr(p, '/');
		if (e == NULL)
			e = p + strlen(p);
		if (e - p == 1 && p[0] == '.') {
			/* nothing */
		} else if (e - p == 2 && p[0] == '.' && p[1] == '.') {
			while (n > 0 && out[n - 1] != '/')
				n--;
			if (n > 0)
				n--;
		} else {
			out[n++] = '/';
			memcpy(out + n, p, (size_t)(e - p));
			n += (size_t)(e - p);
		}
		p = e;
	}
	if (n == 0)
		out[n++] = '/';
	out[n] = '\0';
	return out;
}

/*
 * The identity of a block's source: the canonical absolute path (realpath
 * when the file exists, else the cleaned cwd-relative path), or "" when the
 * block names no source.  A block may carry it as source_path already.
 */
static char *
canonical_source(const rail_block *b)
{
	const char *s = rail_block_get(b, "source_path");
	char *r, *j, cwd[PATH_MAX];

	if (s != NULL && s[0] == '/')
		return rail_strdup(s);
	s = rail_block_get(b, "source");
	if (s == NULL || *s == '\0')
		return rail_strdup("");
	if (strcmp(s, "-") == 0)
		return rail_strdup("-");
	if ((r = realpath(s, NULL)) != NULL) {
		j = rail_strdup(r);
		free(r);
		return j;
	}
	if (s[0] == '/')
		return path_clean(s);
	if (getcwd(cwd, sizeof cwd) == NULL)
		return rail_strdup(s);
	if ((j = strfmt("%s/%s", cwd, s)) == NULL)
		return NULL;
	r = path_clean(j);
	free(j);
	return r;
}

/* Record names: components separated by '/', none empty, "." or "..". */
static int
valid_record(const char *name)
{
	const char *p = name, *e;

	if (name == NULL || *name == '\0')
		return 0;
	for (;;) {
		e = strchr(p, '/');
		if (e == NULL)
			e = p + strlen(p);
		if (e == p || (e - p == 1 && p[0] == '.') ||
		    (e - p == 2 && p[0] == '.' && p[1] == '.'))
			return 0;
		if (*e == '\0')
			return 1;
		p = e + 1;
	}
}

/* The record file of a record, relative to STORE.d (recname.c). */
static char *
record_relpath(const char *name)
{
	return rail_record_file(name);
}

static int
mkdir_p(const char *path)
{
	char *p, *s;
	struct stat st;

	/* Usually there already (the folder of the last record). */
	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return 0;
	if ((p = rail_strdup(path)) == NULL)
		return -1;
	for (s = p + 1; ; s++) {
		if (*s == '/' || *s == '\0') {
			char c = *s;

			*s = '\0';
			if (mkdir(p, 0777) < 0 && errno != EEXIST) {
				rail_fail("cannot create %s: %s", p,
				    strerror(errno));
				free(p);
				return -1;
			}
			*s = c;
			if (c == '\0')
				break;
		}
	}
	free(p);
	return 0;
}

static char *
dirname_of(const char *path)
{
	const char *s = strrchr(path, '/');
	char *d;

	if (s == NULL)
		return rail_strdup(".");
	if (s == path)
		return rail_strdup("/");
	if ((d = rail_malloc((size_t)(s - path) + 1)) == NULL)
		return NULL;
	memcpy(d, path, (size_t)(s - path));
	d[s - path] = '\0';
	return d;
}

/*
 * The group commit.  A kill (even -9) cannot undo a rename(2): the page
 * cache belongs to the kernel, so a record renamed into place survives its
 * writer at once.  Only a power cut or a crash of the system needs the
 * data on the disk, and an fsync costs milliseconds (a journal commit and
 * a cache flush) where writing a record costs a fraction of one.  So the
 * files of one process's stores are flushed together, by one syncfs(2) per
 * file system: at rail_store_sync (the tools call it before they exit) and
 * whenever the oldest unflushed write is RAIL_STORE_COMMIT_S old.
 */
#define RAIL_STORE_COMMIT_S 1.0

static struct strv dirty;	/* store folders with unflushed writes */
static double dirty_since;

static double
mono_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void
mark_dirty(const char *dir)
{
	if (dirty.n == 0)
		dirty_since = mono_now();
	if (!strv_has(&dirty, dir) && strv_add(&dirty, dir) < 0)
		rail_error_clear();	/* synced by sync() below instead */
}

int
rail_store_sync(void)
{
	size_t i;
	int rc = 0, fd;

	for (i = 0; i < dirty.n; i++) {
		fd = open(dirty.v[i], O_RDONLY | O_DIRECTORY | O_CLOEXEC);
		if (fd < 0 && errno == ENOENT)
			continue;	/* removed since: nothing to keep */
		if (fd < 0 || syncfs(fd) < 0) {
			if (rc == 0)
				rc = rail_fail("%s: cannot flush to disk: %s",
				    dirty.v[i], strerror(errno));
		}
		if (fd >= 0)
			close(fd);
	}
	strv_free(&dirty);
	return rc;
}

/* After a write: flush when the group's oldest write is old enough. */
static int
sync_due(void)
{
	if (dirty.n > 0 && mono_now() - dirty_since >= RAIL_STORE_COMMIT_S)
		return rail_store_sync();
	return 0;
}

/* Rename a finished temporary file over its final name (flushed with the
 * group, above). */
static int
commit_file(const char *tmp, const char *final)
{
	char what[PATH_MAX * 2 + 32];

	if (rail_file_commit(tmp, final, 0) < 0) {
		snprintf(what, sizeof what, "cannot rename %s to %s", tmp,
		    final);
		rail_error_prefix(what);
		return -1;
	}
	return 0;
}

static int
copy_file(const char *from, const char *to)
{
	char buf[1 << 16];
	int in, out;
	ssize_t n;

	if ((in = open(from, O_RDONLY | O_CLOEXEC)) < 0)
		return rail_fail("%s: %s", from, strerror(errno));
	out = open(to, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	if (out < 0) {
		rail_fail("%s: %s", to, strerror(errno));
		close(in);
		return -1;
	}
	while ((n = read(in, buf, sizeof buf)) != 0) {
		char *p = buf;

		if (n < 0) {
			if (errno == EINTR)
				continue;
			goto ioerr;
		}
		while (n > 0) {
			ssize_t w = write(out, p, (size_t)n);

			if (w < 0) {
				if (errno == EINTR)
					continue;
				goto ioerr;
			}
			p += w;
			n -= w;
		}
	}
	close(in);
	if (close(out) < 0)
		return rail_fail("%s: %s", to, strerror(errno));
	return 0;
ioerr:
	rail_fail("copying %s: %s", from, strerror(errno));
	close(in);
	close(out);
	return -1;
}

static void
utc_now(char buf[32])
{
	time_t t = time(NULL);
	struct tm tm;

	gmtime_r(&t, &tm);
	strftime(buf, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* ----------------------------------------------------------- attributes */

/* The shortest %g form that reads back to the same double. */
static void
fmt_shortest(char *buf, size_t size, double v)
{
	int prec;

	if (!isfinite(v)) {
		rail_format_double(buf, size, v);
		return;
	}
	for (prec = 15; prec <= 17; prec++) {
		snprintf(buf, size, "%.*g", prec, v);
		if (strtod(buf, NULL) == v)
			return;
	}
}

enum { K_STR, K_INT, K_DBL };

/*
 * How a metadata value is stored: numbers as HDF5 numbers when nothing is
 * lost (the value reads back as the same text, or the key is one that the
 * vocabulary defines as a number), everything else as a string.
 */
static int
value_kind(const char *key, const char *val, long long *ll, double *d)
{
	char buf[64];
	const char *p = val;

	if (inlist(strkeys, key))
		return K_STR;
	if (!dblkey(key)) {
		if (*p == '-')
			p++;
		if (*p != '\0' && strspn(p, "0123456789") == strlen(p) &&
		    strlen(p) <= 18 && (p[0] != '0' || p[1] == '\0') &&
		    strcmp(val, "-0") != 0) {
			*ll = strtoll(val, NULL, 10);
			return K_INT;
		}
	}
	if (rail_parse_double(val, d) < 0)
		return K_STR;
	if (dblkey(key))
		return K_DBL;
	fmt_shortest(buf, sizeof buf, *d);
	if (strcmp(buf, val) == 0)
		return K_DBL;
	rail_format_double(buf, sizeof buf, *d);
	if (strcmp(buf, val) == 0)
		return K_DBL;
	return K_STR;
}

static hid_t
vlen_str(H5T_cset_t cset)
{
	hid_t t = H5Tcopy(H5T_C_S1);

	H5Tset_size(t, H5T_VARIABLE);
	H5Tset_cset(t, cset);
	return t;
}

/*
 * A scalar, variable-length string attribute: UTF-8, or, when the value
 * is not UTF-8 (a file name in another encoding), its bytes labelled ASCII
 * rather than mislabelled (rail-store(5), Layout).
 */
static int
attr_put_string(hid_t loc, const char *key, const char *val)
{
	hid_t t = vlen_str(utf8_valid(val) ? H5T_CSET_UTF8 : H5T_CSET_ASCII);
	hid_t s = H5Screate(H5S_SCALAR), a;
	int rc = -1;

	a = H5Acreate2(loc, key, t, s, H5P_DEFAULT, H5P_DEFAULT);
	if (a >= 0) {
		rc = H5Awrite(a, t, &val) < 0 ? -1 : 0;
		H5Aclose(a);
	}
	H5Tclose(t);
	H5Sclose(s);
	if (rc < 0)
		return rail_fail("cannot write attribute %s", key);
	return 0;
}

static int
attr_put(hid_t loc, const char *key, const char *val)
{
	long long ll;
	double d;
	hid_t s, a;
	int rc = -1, k = value_kind(key, val, &ll, &d);

	if (k == K_STR)
		return attr_put_string(loc, key, val);
	s = H5Screate(H5S_SCALAR);
	if (k == K_INT) {
		a = H5Acreate2(loc, key, H5T_STD_I64LE, s, H5P_DEFAULT,
		    H5P_DEFAULT);
		if (a >= 0)
			rc = H5Awrite(a, H5T_NATIVE_LLONG, &ll);
	} else {
		a = H5Acreate2(loc, key, H5T_IEEE_F64LE, s, H5P_DEFAULT,
		    H5P_DEFAULT);
		if (a >= 0)
			rc = H5Awrite(a, H5T_NATIVE_DOUBLE, &d);
	}
	if (a >= 0)
		H5Aclose(a);
	H5Sclose(s);
	if (rc < 0)
		return rail_fail("cannot write attribute %s", key);
	return 0;
}

/* An attribute as text (strings, integers, floats); NULL if another type. */
static char *
attr_text(hid_t a)
{
	hid_t t = H5Aget_type(a), s = H5Aget_space(a), mt;
	H5T_class_t c = H5Tget_class(t);
	char *out = NULL, buf[64];

	if (H5Sget_simple_extent_npoints(s) != 1)
		goto done;
	if (c == H5T_STRING && H5Tis_variable_str(t) > 0) {
		char *p = NULL;

		mt = vlen_str(H5Tget_cset(t));
		if (H5Aread(a, mt, &p) >= 0) {
			out = rail_strdup(p ? p : "");
			H5free_memory(p);
		}
		H5Tclose(mt);
	} else if (c == H5T_STRING) {
		size_t n = H5Tget_size(t);

		if ((out = rail_calloc(1, n + 1)) != NULL &&
		    H5Aread(a, t, out) < 0) {
			free(out);
			out = NULL;
		}
		if (out != NULL)
			while (n > 0 && (out[n - 1] == ' ' ||
			    out[n - 1] == '\0'))
				out[--n] = '\0';
	} else if (c == H5T_INTEGER) {
		long long v;

		if (H5Aread(a, H5T_NATIVE_LLONG, &v) >= 0) {
			snprintf(buf, sizeof buf, "%lld", v);
			out = rail_strdup(buf);
		}
	} else if (c == H5T_FLOAT) {
		double v;

		if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0) {
			fmt_shortest(buf, sizeof buf, v);
			out = rail_strdup(buf);
		}
	}
done:
	H5Tclose(t);
	H5Sclose(s);
	return out;
}

static char *
attr_get(hid_t loc, const char *name)
{
	hid_t a;
	char *s;

	if (H5Aexists(loc, name) <= 0)
		return NULL;
	if ((a = H5Aopen(loc, name, H5P_DEFAULT)) < 0)
		return NULL;
	s = attr_text(a);
	H5Aclose(a);
	return s;
}

struct attrs_ctx {
	rail_block *b;
	int failed;
};

static herr_t
attrs_cb(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
	struct attrs_ctx *c = data;
	hid_t a;
	char *v;

	(void)info;
	/* The store's own digest of a table is not the stream's metadata. */
	if (strcmp(name, DIGEST_ATTR) == 0)
		return 0;
	if ((a = H5Aopen(loc, name, H5P_DEFAULT)) < 0)
		return 0;
	v = attr_text(a);
	H5Aclose(a);
	/* Attributes that cannot be stream metadata are left out. */
	if (v != NULL && rail_block_set(c->b, name, v) < 0)
		rail_error_clear();
	free(v);
	return 0;
}

/* Every attribute of loc as metadata of b, in creation order if known. */
static int
attrs_read(hid_t loc, rail_block *b)
{
	struct attrs_ctx c = { b, 0 };
	hsize_t idx = 0;

	if (H5Aiterate2(loc, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, attrs_cb,
	    &c) < 0) {
		idx = 0;
		if (H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, &idx,
		    attrs_cb, &c) < 0)
			return rail_fail("cannot read the attributes");
	}
	return 0;
}

static int
attrs_write(hid_t loc, const rail_block *b)
{
	size_t i;

	for (i = 0; i < rail_block_nmeta(b); i++)
		if (attr_put(loc, rail_block_meta_key(b, i),
		    rail_block_meta_value(b, i)) < 0)
			return -1;
	return 0;
}

/* ------------------------------------------------------- links, groups */

static herr_t
names_cb(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
	(void)g;
	(void)info;
	return strv_add(data, name) < 0 ? -1 : 0;
}

/* The link names of a group, in creation order when it is tracked. */
static int
link_names(hid_t g, struct strv *sv, int byname)
{
	hsize_t idx = 0;

	if (!byname && H5Literate(g, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx,
	    names_cb, sv) >= 0)
		return 0;
	strv_free(sv);
	idx = 0;
	if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, names_cb, sv) < 0)
		return rail_fail("cannot list a group");
	return 0;
}

/* H5I_GROUP, H5I_DATASET, ... of a hard link's object; -1 if none. */
static int
object_type(hid_t loc, const char *name)
{
	hid_t o = H5Oopen(loc, name, H5P_DEFAULT);
	int t;

	if (o < 0)
		return -1;
	t = (int)H5Iget_type(o);
	H5Oclose(o);
	return t;
}

/* ------------------------------------------------------------- records */

static void
rec_free(struct rec *r)
{
	size_t i;

	if (r == NULL)
		return;
	rail_block_free(r->meta);
	for (i = 0; i < r->ntab; i++)
		rail_block_free(r->tab[i]);
	free(r->tab);
	free(r);
}

static long
rec_find(const struct rec *r, const char *table)
{
	size_t i;

	for (i = 0; i < r->ntab; i++)
		if (strcmp(rail_block_table(r->tab[i]), table) == 0)
			return (long)i;
	return -1;
}

/* Take t into r, replacing a table of the same name. */
static int
rec_set_table(struct rec *r, rail_block *t)
{
	long i = rec_find(r, rail_block_table(t));
	rail_block **nt;

	if (i >= 0) {
		rail_block_free(r->tab[i]);
		r->tab[i] = t;
		return 0;
	}
	if ((nt = rail_realloc(r->tab, (r->ntab + 1) * sizeof *nt)) == NULL) {
		rail_block_free(t);
		return -1;
	}
	r->tab = nt;
	r->tab[r->ntab++] = t;
	return 0;
}

/*
 * Tables made from one another, in order: each from the one before it.
 * Other tables depend on none of these.
 */
static const char *const derivation[] = { "psd", "peaks", "matches",
    "predictions", NULL };

static long
derived_rank(const char *table)
{
	long i;

	for (i = 0; derivation[i] != NULL; i++)
		if (strcmp(derivation[i], table) == 0)
			return i;
	return -1;
}

/* Drop the tables that were made from the old version of table. */
static void
rec_drop_derived(struct rec *r, const char *table)
{
	long k = derived_rank(table), l;
	size_t i, j = 0;

	if (k < 0)
		return;
	for (i = 0; i < r->ntab; i++) {
		l = derived_rank(rail_block_table(r->tab[i]));
		if (l > k)
			rail_block_free(r->tab[i]);
		else
			r->tab[j++] = r->tab[i];
	}
	r->ntab = j;
}

static int
copy_columns(rail_block *dst, const rail_block *src)
{
	size_t j, n = rail_block_nrows(src);

	for (j = 0; j < rail_block_ncols(src); j++)
		if (rail_block_add_column(dst, rail_block_column_name(src, j),
		    rail_block_column_unit(src, j)) < 0)
			return -1;
	if (n == 0)
		return 0;
	for (j = 0; j < rail_block_ncols(src); j++)
		if (rail_block_set_column(dst, j, rail_block_column(src, j),
		    n) < 0)
			return -1;
	return 0;
}

/* A new record's attributes, from the metadata of its first block. */
static struct rec *
rec_from_block(const rail_block *b, const char *name, const char *canon)
{
	struct rec *r = rail_calloc(1, sizeof *r);
	const char *v;
	char now[32], hex[65];
	size_t i;
	struct stat st;

	if (r == NULL || (r->meta = rail_block_new("record", name)) == NULL)
		goto fail;
	for (i = 0; reckeys[i] != NULL; i++) {
		const char *k = reckeys[i];

		if (strcmp(k, "source_path") == 0) {
			if (*canon && rail_block_set(r->meta, k, canon) < 0)
				goto fail;
			continue;
		}
		v = rail_block_get(b, k);
		if (v == NULL && strcmp(k, "source_sha256") == 0 &&
		    canon[0] == '/' && stat(canon, &st) == 0 &&
		    S_ISREG(st.st_mode) && rail_sha256_file(canon, hex) == 0)
			v = hex;
		if (v != NULL && rail_block_set(r->meta, k, v) < 0)
			goto fail;
	}
	utc_now(now);
	if (rail_block_set(r->meta, "created", now) < 0)
		goto fail;
	rail_error_clear();
	return r;
fail:
	rec_free(r);
	return NULL;
}

/*
 * A block as a stored table: its metadata without what the record group
 * already says (same key, same value), without "store" (where it was, not
 * what it is) and "created" (the store's own).
 */
static rail_block *
table_from_block(const rail_block *b, const rail_block *recmeta)
{
	rail_block *t = rail_block_new(rail_block_table(b),
	    rail_block_record(recmeta));
	size_t i;

	if (t == NULL)
		return NULL;
	for (i = 0; i < rail_block_nmeta(b); i++) {
		const char *k = rail_block_meta_key(b, i);
		const char *v = rail_block_meta_value(b, i);
		const char *rv = rail_block_get(recmeta, k);

		if (strcmp(k, "store") == 0 || strcmp(k, "created") == 0)
			continue;
		if (rv != NULL && strcmp(rv, v) == 0)
			continue;
		if (rail_block_set(t, k, v) < 0)
			goto fail;
	}
	if (copy_columns(t, b) < 0)
		goto fail;
	return t;
fail:
	rail_block_free(t);
	return NULL;
}

/* A table or column name: one link name, UTF-8, no control character. */
static int
valid_h5name(const char *s)
{
	return *s != '\0' && strchr(s, '/') == NULL && strcmp(s, ".") != 0 &&
	    utf8_valid(s) && !has_control(s);
}

static int
write_table(hid_t loc, const rail_block *t)
{
	const char *tname = rail_block_table(t);
	size_t j, nc = rail_block_ncols(t);
	hsize_t n = rail_block_nrows(t);
	hid_t gcpl = gcpl_new(), lcpl = lcpl_new(0, ""), g, *ds;
	long fj = -1;
	int rc = -1;

	if (!valid_h5name(tname)) {
		H5Pclose(gcpl);
		H5Pclose(lcpl);
		return rail_fail("table name '%s' cannot be stored", tname);
	}
	g = H5Gcreate2(loc, tname, lcpl, gcpl, H5P_DEFAULT);
	H5Pclose(gcpl);
	if (g < 0) {
		H5Pclose(lcpl);
		return rail_fail("cannot create group %s", tname);
	}
	if ((ds = rail_calloc(nc ? nc : 1, sizeof *ds)) == NULL)
		goto out;
	for (j = 0; j < nc; j++)
		ds[j] = -1;
	if (attrs_write(g, t) < 0)
		goto out;
	{
		char hex[65];

		rail_table_digest(t, hex);
		if (attr_put_string(g, DIGEST_ATTR, hex) < 0)
			goto out;
	}
	for (j = 0; j < nc; j++) {
		const char *cn = rail_block_column_name(t, j);
		const char *u = rail_block_column_unit(t, j);
		hid_t s, dcpl = H5Pcreate(H5P_DATASET_CREATE);

		if (!valid_h5name(cn)) {
			H5Pclose(dcpl);
			rail_fail("column name '%s' cannot be stored", cn);
			goto out;
		}
		if (n >= CHUNK_MIN) {
			hsize_t ch = n < CHUNK_MAX ? n : CHUNK_MAX;

			H5Pset_chunk(dcpl, 1, &ch);
			H5Pset_shuffle(dcpl);
			/* Level 1: after the shuffle, doubles compress
			 * about as well as at 4, in half the time. */
			H5Pset_deflate(dcpl, 1);
		}
		s = H5Screate_simple(1, &n, NULL);
		ds[j] = H5Dcreate2(g, cn, H5T_IEEE_F64LE, s, lcpl, dcpl,
		    H5P_DEFAULT);
		H5Sclose(s);
		H5Pclose(dcpl);
		if (ds[j] < 0) {
			rail_fail("cannot create dataset %s/%s", tname, cn);
			goto out;
		}
		if (n > 0 && H5Dwrite(ds[j], H5T_NATIVE_DOUBLE, H5S_ALL,
		    H5S_ALL, H5P_DEFAULT, rail_block_column(t, j)) < 0) {
			rail_fail("cannot write dataset %s/%s", tname, cn);
			goto out;
		}
		if (attr_put_string(ds[j], "units",
		    u != NULL && *u ? u : "1") < 0)
			goto out;
		if (strcmp(cn, "freq_hz") == 0 && fj < 0)
			fj = (long)j;
	}
	/* The PSD's axis: freq_hz is a dimension scale of every column. */
	if (strcmp(tname, "psd") == 0 && fj >= 0) {
		if (H5DSset_scale(ds[fj], "freq_hz") < 0) {
			rail_fail("cannot make %s/freq_hz a dimension scale",
			    tname);
			goto out;
		}
		for (j = 0; j < nc; j++)
			if ((long)j != fj &&
			    H5DSattach_scale(ds[j], ds[fj], 0) < 0) {
				rail_fail("cannot attach freq_hz to %s/%s",
				    tname, rail_block_column_name(t, j));
				goto out;
			}
	}
	rc = 0;
out:
	if (ds != NULL)
		for (j = 0; j < nc; j++)
			if (ds[j] >= 0)
				H5Dclose(ds[j]);
	free(ds);
	H5Pclose(lcpl);
	H5Gclose(g);
	return rc;
}

static int
write_rec(hid_t loc, const struct rec *r)
{
	size_t i;

	if (attrs_write(loc, r->meta) < 0)
		return -1;
	for (i = 0; i < r->ntab; i++)
		if (write_table(loc, r->tab[i]) < 0)
			return -1;
	return 0;
}

static int
write_rec_file(const char *path, const struct rec *r)
{
	hid_t f = h5create(path);
	int rc;

	if (f < 0)
		return rail_fail("cannot create %s", path);
	rc = write_rec(f, r);
	if (H5Fclose(f) < 0 && rc == 0)
		rc = rail_fail("cannot write %s", path);
	return rc;
}

/*
 * Whether a dataset can hold the np doubles it declares, before they are
 * allocated: a hostile or damaged file of a few kilobytes may claim 2^28.
 * Its stored bytes must be in the file, and must be np doubles, or, when
 * compressed, at least what deflate's largest ratio (1032:1) makes of
 * them.
 */
static int
declared_ok(hid_t d, hssize_t np)
{
	hid_t fid = H5Iget_file_id(d), dcpl = H5Dget_create_plist(d);
	hsize_t fsize = 0, stored = H5Dget_storage_size(d);
	int nf = dcpl >= 0 ? H5Pget_nfilters(dcpl) : -1;
	double need = (double)np * sizeof(double);

	if (fid >= 0) {
		H5Fget_filesize(fid, &fsize);
		H5Fclose(fid);
	}
	if (dcpl >= 0)
		H5Pclose(dcpl);
	if (np == 0)
		return 0;
	if (nf < 0 || (double)stored > (double)fsize ||
	    (nf == 0 && (double)stored < need) ||
	    (nf > 0 && 1032.0 * (double)stored < need))
		return rail_fail("declares %lld values, but the file holds "
		    "%llu bytes of them (damaged, or not written by "
		    "railtools)", (long long)np, (unsigned long long)stored);
	return 0;
}

static rail_block *
read_table(hid_t g, const char *tname, const char *record)
{
	rail_block *b = NULL;
	struct strv names = { 0 };
	hid_t tg;
	double **data = NULL;
	char **units = NULL;
	size_t *lens = NULL, i, nd = 0, n = 0;

	if ((tg = H5Gopen2(g, tname, H5P_DEFAULT)) < 0) {
		rail_fail("cannot open %s", tname);
		return NULL;
	}
	if ((b = rail_block_new(tname, record)) == NULL ||
	    attrs_read(tg, b) < 0 || link_names(tg, &names, 0) < 0)
		goto fail;
	data = rail_calloc(names.n + 1, sizeof *data);
	units = rail_calloc(names.n + 1, sizeof *units);
	lens = rail_calloc(names.n + 1, sizeof *lens);
	if (data == NULL || units == NULL || lens == NULL)
		goto fail;
	for (i = 0; i < names.n; i++) {
		hid_t d, s;
		hssize_t np;

		if (object_type(tg, names.v[i]) != H5I_DATASET)
			continue;
		if ((d = H5Dopen2(tg, names.v[i], H5P_DEFAULT)) < 0)
			continue;
		s = H5Dget_space(d);
		np = H5Sget_simple_extent_npoints(s);
		if (H5Sget_simple_extent_ndims(s) != 1 || np < 0) {
			H5Sclose(s);
			H5Dclose(d);
			continue;
		}
		H5Sclose(s);
		if (declared_ok(d, np) < 0) {
			H5Dclose(d);
			rail_fail("%s/%s: %s", tname, names.v[i], rail_error());
			goto fail;
		}
		lens[i] = (size_t)np;
		data[i] = rail_malloc(((size_t)np ? (size_t)np : 1) *
		    sizeof(double));
		if (data[i] == NULL || (np > 0 && H5Dread(d,
		    H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
		    data[i]) < 0)) {
			H5Dclose(d);
			rail_fail("cannot read %s/%s", tname, names.v[i]);
			goto fail;
		}
		units[i] = attr_get(d, "units");
		H5Dclose(d);
		if (nd > 0 && lens[i] != n) {
			rail_fail("%s: columns of different lengths", tname);
			goto fail;
		}
		n = lens[i];
		nd++;
		if (rail_block_add_column(b, names.v[i],
		    units[i] ? units[i] : "") < 0)
			goto fail;
	}
	if (n > 0) {
		size_t j = 0;

		for (i = 0; i < names.n; i++)
			if (data[i] != NULL &&
			    rail_block_set_column(b, j++, data[i], n) < 0)
				goto fail;
	}
	goto done;
fail:
	rail_block_free(b);
	b = NULL;
done:
	for (i = 0; i < names.n; i++) {
		if (data)
			free(data[i]);
		if (units)
			free(units[i]);
	}
	free(data);
	free(units);
	free(lens);
	strv_free(&names);
	H5Gclose(tg);
	return b;
}

/*
 * A record from the group that holds it (a record file's root, or packed);
 * with only, the columns of that table alone (the others by name only,
 * empty), for a writer that needs no more; with digest, not even those
 * when the table's stored digest (DIGEST_ATTR) stands for them.
 */
/* The digest attribute of table group name under g, or NULL. */
static char *
table_digest_attr(hid_t g, const char *name)
{
	hid_t tg = H5Gopen2(g, name, H5P_DEFAULT);
	char *v;

	if (tg < 0)
		return NULL;
	v = attr_get(tg, DIGEST_ATTR);
	H5Gclose(tg);
	if (v != NULL && (strlen(v) != 64 || strspn(v, "0123456789abcdef") !=
	    64)) {
		free(v);
		v = NULL;
	}
	return v;
}

static struct rec *
read_rec_only(hid_t g, const char *record, const char *only, int digest)
{
	struct rec *r = rail_calloc(1, sizeof *r);
	struct strv names = { 0 };
	char *dg;
	size_t i;

	if (r == NULL || (r->meta = rail_block_new("record", record)) == NULL)
		goto fail;
	if (attrs_read(g, r->meta) < 0 || link_names(g, &names, 0) < 0)
		goto fail;
	for (i = 0; i < names.n; i++) {
		rail_block *t;

		if (object_type(g, names.v[i]) != H5I_GROUP)
			continue;
		if (only != NULL && strcmp(only, names.v[i]) != 0)
			t = rail_block_new(names.v[i], record);
		else if (digest && (dg = table_digest_attr(g,
		    names.v[i])) != NULL) {
			/* The parent's digest, as stored: no column read. */
			t = rail_block_new(names.v[i], record);
			if (t != NULL && rail_block_set(t, DIGEST_ATTR, dg) < 0) {
				rail_block_free(t);
				t = NULL;
			}
			free(dg);
		} else
			t = read_table(g, names.v[i], record);
		if (t == NULL || rec_set_table(r, t) < 0)
			goto fail;
	}
	strv_free(&names);
	return r;
fail:
	strv_free(&names);
	rec_free(r);
	return NULL;
}

static struct rec *
read_rec(hid_t g, const char *record)
{
	return read_rec_only(g, record, NULL, 0);
}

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
	if ((f = h5open(path, 0)) < 0)
		return rail_fail("%s: cannot open the HDF5 file", name);
	conv = attr_get(f, "conventions");
	layout = attr_get(f, "layout");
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

static int
probe_keep(const struct spath *sp, hid_t *keep)
{
	struct stat st;

	if (stat(sp->abs, &st) < 0) {
		if (errno == ENOENT)
			return ST_ABSENT;
		return rail_fail("%s: %s", sp->name, strerror(errno));
	}
	if (!S_ISREG(st.st_mode))
		return rail_fail("%s: not a regular file", sp->name);
	return probe_file(sp->name, sp->abs, keep);
}

static int
probe(const struct spath *sp)
{
	return probe_keep(sp, NULL);
}

static int
root_attrs(hid_t f, const char *layout)
{
	if (attr_put_string(f, "conventions", CONVENTIONS) < 0 ||
	    attr_put_string(f, "software", "railtools") < 0 ||
	    attr_put_string(f, "version", rail_version()) < 0 ||
	    attr_put_string(f, "layout", layout) < 0)
		return -1;
	return 0;
}

static char *
tmp_name(struct wctx *w)
{
	return strfmt("%s/%ld.%lu.h5", w->sp.tmp, (long)getpid(), ++w->seq);
}

static int
index_create(struct wctx *w)
{
	char *tmp = tmp_name(w);
	hid_t f, g, gcpl;
	int rc = -1;

	if (tmp == NULL)
		return -1;
	if ((f = h5create(tmp)) < 0) {
		rail_fail("%s: cannot create %s", w->sp.name, tmp);
		goto out;
	}
	gcpl = gcpl_new();
	g = H5Gcreate2(f, "records", H5P_DEFAULT, gcpl, H5P_DEFAULT);
	H5Pclose(gcpl);
	if (g < 0 || root_attrs(f, "index") < 0) {
		rail_error_prefix(w->sp.name);
		H5Fclose(f);
		goto out;
	}
	H5Gclose(g);
	if (H5Fclose(f) < 0) {
		rail_fail("%s: cannot write %s", w->sp.name, tmp);
		goto out;
	}
	if (commit_file(tmp, w->sp.abs) < 0) {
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
 * that file is absent and the link's folder is another STORE.d (the store
 * was renamed as a pair, mv a.h5 b.h5; mv a.h5.d b.h5.d), the same path in
 * this store's folder is the record's.  The next writer rewrites such
 * links (index_relink), so that HDF5 itself finds them again.
 */
static char *
link_target(const struct spath *sp, const char *fn)
{
	const char *sl = strchr(fn, '/');
	size_t n = strlen(sp->base);
	struct stat st;
	char *t;

	if (fn[0] == '/')
		return rail_strdup(fn);
	if ((t = strfmt("%s/%s", sp->top, fn)) == NULL)
		return NULL;
	if (sl != NULL && sl - fn > 2 && sl[-1] == 'd' && sl[-2] == '.' &&
	    !((size_t)(sl - fn) == n + 2 && strncmp(fn, sp->base, n) == 0) &&
	    stat(t, &st) < 0 && errno == ENOENT) {
		char *alt = strfmt("%s%s", sp->dir, sl);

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
static int
name_state(hid_t f, const struct spath *sp, const char *name, char **target)
{
	char *path = strfmt("/records/%s", name), *p;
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
					*target = link_target(sp, fn);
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
		    object_type(f, path) != H5I_GROUP) {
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
 * message names neither the store nor the record (load_record does).
 */
static struct rec *
load_record_only(hid_t f, const struct spath *sp, int layout,
    const char *name, const char *only)
{
	struct rec *r = NULL;
	char *target = NULL, *path;
	struct stat st;
	hid_t rf, g;
	int s;

	if (!valid_record(name)) {
		rail_fail("invalid record name");
		return NULL;
	}
	if (layout == ST_PACKED) {
		if ((path = strfmt("/records/%s", name)) == NULL)
			return NULL;
		if (H5Lexists(f, "/records", H5P_DEFAULT) > 0 &&
		    (g = H5Gopen2(f, path, H5P_DEFAULT)) >= 0) {
			if (H5Aexists(g, "created") > 0)
				r = read_rec_only(g, name, only, 0);
			else
				rail_fail("no such record");
			H5Gclose(g);
		} else
			rail_fail("no such record");
		free(path);
		return r;
	}
	if ((s = name_state(f, sp, name, &target)) < 0)
		return NULL;
	if (s != NAME_RECORD) {
		rail_fail("no such record");
		return NULL;
	}
	if ((rf = h5open(target, 0)) < 0) {
		if (stat(target, &st) < 0)
			rail_fail("cannot open %s: %s", target,
			    strerror(errno));
		else
			rail_fail("cannot open %s: damaged, or not an HDF5 "
			    "file", target);
		free(target);
		return NULL;
	}
	if ((r = read_rec_only(rf, name, only, 0)) == NULL)
		rail_error_prefix(target);
	H5Fclose(rf);
	free(target);
	return r;
}

static struct rec *
load_record_bare(hid_t f, const struct spath *sp, int layout, const char *name)
{
	return load_record_only(f, sp, layout, name, NULL);
}

static struct rec *
load_record(const char *sname, hid_t f, const struct spath *sp, int layout,
    const char *name)
{
	struct rec *r = load_record_bare(f, sp, layout, name);

	if (r == NULL)
		rail_fail("%s: record %s: %s", sname, name, rail_error());
	return r;
}

/* ------------------------------------------------------------- writing */

static int index_relink(struct wctx *w);
static int verify_link(const struct wctx *w, hid_t f, const char *name);

static void
end_write(struct wctx *w)
{
	if (w->fid >= 0)
		H5Fclose(w->fid);
	if (w->reclock >= 0)
		close(w->reclock);	/* releases the record's flock */
	if (w->lockfd >= 0)
		close(w->lockfd);	/* releases the flock */
	if (w->pre != NULL)
		unlink(w->pre);		/* written, not stored */
	free(w->pre);
	if (w->tmpfd >= 0)
		close(w->tmpfd);
	strv_free(&w->pending);
	strv_free(&w->pendtarget);
	sp_free(&w->sp);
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
 */
static int
begin_write_mode(struct wctx *w, const char *store, int create,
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
	w->tmpfd = -1;
	w->fast = fast;
	h5_quiet();
	if (sp_init(&w->sp, store) < 0)
		return -1;
	/*
	 * Refuse a foreign file before creating anything next to it; a store
	 * in use (its lock file exists) is probed once, under the lock.
	 */
	if ((lock = strfmt("%s/.lock", w->sp.dir)) == NULL)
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
	if (fast) {
		/*
		 * A table added to a record changes no link of the index:
		 * the index is read as a reader reads it, and the record is
		 * locked by itself (record_lock).  Anything else takes the
		 * store's lock (1: not for the fast path).
		 */
		if ((s = probe_keep(&w->sp, &w->fid)) != ST_INDEX ||
		    index_relink(w) < 0 || w->pending.n > 0) {
			end_write(w);
			rail_error_clear();
			return 1;
		}
		return 0;
	}
	if ((lock = strfmt("%s/.lock", w->sp.dir)) == NULL)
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
	if ((s = probe_keep(&w->sp, &w->fid)) < 0)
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
	if (w->fid < 0 && (w->fid = h5open(w->sp.abs, 0)) < 0) {
		rail_fail("%s: cannot open the index", store);
		goto fail;
	}
	if (index_relink(w) < 0)
		goto fail;
	return 0;
fail:
	end_write(w);
	return -1;
}

static int
begin_write(struct wctx *w, const char *store, int create,
    int (*pre)(struct wctx *, void *), void *arg)
{
	return begin_write_mode(w, store, create, pre, arg, 0);
}

/*
 * A record file is rewritten only by a writer that holds its record's lock:
 * one byte of STORE.d/.lock, at an offset hashed from the record's name
 * (FNV-1a), locked with an open file description lock (F_OFD_SETLKW),
 * which the kernel releases when its holder dies, as it does the store's
 * flock on the same file; on Linux the two kinds do not interact, and no
 * reader takes either (HDF5's own flock of the files it opens is not
 * disturbed).  Writers that add a table hold this lock alone; writers that
 * replace a record hold the store's lock first, so no two wait for each
 * other in the other order.  Two names on one byte only wait for each
 * other.  0 with w->reclock, 1 when the system has no such locks (then the
 * store's lock alone serialises writers), or -1.
 */
static int
record_lock(struct wctx *w, const char *name)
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
	if ((lock = strfmt("%s/.lock", w->sp.dir)) == NULL)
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
	fl.l_start = (off_t)(h >> 2);	/* below 2^62 */
	fl.l_len = 1;
	while (fcntl(fd, F_OFD_SETLKW, &fl) < 0) {
		if (errno == EINTR)
			continue;
		close(fd);
		if (errno == EINVAL)
			return 1;
		return rail_fail("cannot lock record %s: %s", name,
		    strerror(errno));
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
static char *
elink_file(hid_t f, const char *path)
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
		sub = strfmt("%s/%s", path, name);
		free(name);
		free(path);
		path = sub;
		if (path == NULL || H5Lget_info(w->fid, path, &li,
		    H5P_DEFAULT) < 0)
			break;
		if (li.type == H5L_TYPE_EXTERNAL) {
			fn = elink_file(w->fid, path);
			r = fn != NULL && fn[0] != '/' && !link_is_ours(&w->sp,
			    fn);
			free(fn);
			break;
		}
		if (li.type != H5L_TYPE_HARD ||
		    object_type(w->fid, path) != H5I_GROUP)
			break;
	}
	free(path);
	rail_error_clear();
	return r;
}

static int walk(hid_t f, const char *path, const char *prefix, int layout,
    struct strv *out);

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
	if (strv_has(&checked, w->sp.abs))
		return 0;
	if (!index_renamed(w)) {
		if (strv_add(&checked, w->sp.abs) < 0)
			rail_error_clear();
		return 0;
	}
	if (walk(w->fid, "/records", "", ST_INDEX, &names) < 0) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	for (i = 0; i < names.n && rc == 0; i++) {
		char *p = strfmt("/records/%s", names.v[i]), *fn, *nt;
		const char *sl;

		fn = p != NULL ? elink_file(w->fid, p) : NULL;
		free(p);
		if (fn == NULL || fn[0] == '/' || link_is_ours(&w->sp, fn) ||
		    (sl = strchr(fn, '/')) == NULL) {
			free(fn);
			continue;
		}
		nt = strfmt("%s.d%s", w->sp.base, sl);
		if (nt == NULL || strv_add(&w->pending, names.v[i]) < 0 ||
		    strv_add(&w->pendtarget, nt) < 0)
			rc = -1;
		free(nt);
		free(fn);
	}
	strv_free(&names);
	return rc;
}

/* Add external links for the names in w->pending: copy, edit, rename. */
static int
index_commit(struct wctx *w)
{
	char *tmp, *lname;
	hid_t f, lcpl;
	size_t i, j;
	int rc = -1;

	if (w->pending.n == 0)
		return 0;
	if ((tmp = tmp_name(w)) == NULL)
		return -1;
	if (copy_file(w->sp.abs, tmp) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	if ((f = h5open(tmp, 1)) < 0) {
		rail_fail("%s: cannot open a copy of the index", w->sp.name);
		goto out;
	}
	for (i = 0; i < w->pending.n; i++) {
		if ((lname = strfmt("/records/%s", w->pending.v[i])) == NULL)
			break;
		lcpl = lcpl_new(1, w->pending.v[i]);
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
		if (verify_link(w, f, w->pending.v[j]) < 0)
			i = 0;
	if (H5Fclose(f) < 0 && i == w->pending.n) {
		rail_fail("%s: cannot write the index", w->sp.name);
		goto out;
	}
	if (i < w->pending.n)
		goto out;
	H5Fclose(w->fid);
	w->fid = -1;
	if (commit_file(tmp, w->sp.abs) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	strv_free(&w->pending);
	strv_free(&w->pendtarget);
	rc = 0;
out:
	if (rc < 0)
		unlink(tmp);
	free(tmp);
	return rc;
}

/* Write a record's file (whole, then renamed) and note a new name. */
static int
store_rec(struct wctx *w, const char *name, const struct rec *r, int isnew)
{
	char *rel = record_relpath(name), *final = NULL, *d = NULL, *tmp;
	int rc = -1;

	if (rel == NULL || (final = strfmt("%s/%s", w->sp.dir, rel)) == NULL ||
	    (d = dirname_of(final)) == NULL || (tmp = tmp_name(w)) == NULL)
		goto out;
	if (mkdir_p(d) < 0) {
		rail_error_prefix(w->sp.name);
		free(tmp);
		goto out;
	}
	/* A file written before the lock (pre_psd) is this record's. */
	if (w->pre != NULL) {
		free(tmp);
		tmp = w->pre;
		w->pre = NULL;
	} else if (write_rec_file(tmp, r) < 0) {
		rail_error_prefix(w->sp.name);
		unlink(tmp);
		free(tmp);
		goto out;
	}
	if (commit_file(tmp, final) < 0) {
		rail_error_prefix(w->sp.name);
		unlink(tmp);
		free(tmp);
		goto out;
	}
	free(tmp);
	rc = 0;
	if (isnew) {
		char *target = strfmt("%s.d/%s", w->sp.base, rel);

		if (target == NULL || strv_add(&w->pending, name) < 0 ||
		    strv_add(&w->pendtarget, target) < 0)
			rc = -1;
		free(target);
	}
out:
	free(rel);
	free(final);
	free(d);
	return rc;
}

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
		if (has_control(rec)) {
			rail_fail("%s: the record name of a %s block has a "
			    "control character; not stored", sp->name,
			    rail_block_table(b));
			return NULL;
		}
		if (!utf8_valid(rec)) {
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
			return strfmt("stdin-%.8s/%s/ch%ld", sha, pas, ch);
		return strfmt("stdin-%.8s/ch%ld", sha, ch);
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
		name = strfmt("%s/%s/ch%ld", p, pas, ch);
	else
		name = strfmt("%s/ch%ld", p, ch);
	free(p);
	if (name != NULL && !valid_record(name)) {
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
	if ((st = name_state(w->fid, &w->sp, name, &target)) < 0)
		return rail_fail("%s: record %s: %s", w->sp.name, name,
		    rail_error());
	if (st == NAME_FREE)
		return 0;
	if (st == NAME_BLOCKED)
		return rail_fail("%s: record %s would lie inside another "
		    "record or contain one (a folder named like a record); "
		    "not stored", w->sp.name, name);
	*linked = 1;
	if ((st = record_lock(w, name)) < 0 || (st == 1 && w->fast)) {
		free(target);
		if (st == 1)
			rail_fail("%s: record %s: its file cannot be locked",
			    w->sp.name, name);
		return -1;
	}
	if ((rf = h5open(target, 0)) < 0) {
		free(target);		/* its file is gone: take the name */
		return 0;
	}
	r = read_rec_only(rf, name, only, 1);
	H5Fclose(rf);
	if (r == NULL) {
		free(target);
		rail_error_prefix(w->sp.name);
		return -1;
	}
	if (!same_source(r, canon, b)) {
		rp = rail_block_get(r->meta, "source_path");
		rail_fail("%s: record %s is the record of another source (%s);"
		    " not overwritten", w->sp.name, name,
		    rp != NULL ? rp : "no source file");
		rec_free(r);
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
	long rank = derived_rank(table), k;

	if (strict && old == NULL && *canon != '\0')
		return rail_fail("%s: no record %s; a stream adds only to the "
		    "records it came from (give -o to store it); not stored",
		    w->sp.name, name);
	if (rank < 1)
		return 0;
	snprintf(key, sizeof key, "%s_sha256", derivation[rank - 1]);
	given = rail_block_get(b, key);
	k = old != NULL ? rec_find(old, derivation[rank - 1]) : -1;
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
			    w->sp.name, name, derivation[rank - 1], table);
		return 0;
	}
	if (strict)
		return rail_fail("%s: record %s: %s", w->sp.name, name, k < 0 ?
		    "has no table to derive these from; not stored" :
		    "the block does not say which table it was made from "
		    "(no digest); not stored");
	return 0;
}

/*
 * A write reports success only for a record that reads back: the index's
 * link (in f, the index or its new copy), resolved as HDF5 resolves it
 * (an absolute name, or relative to the folder of the index file), leads
 * to the file just written (the same inode).
 */
static int
verify_link(const struct wctx *w, hid_t f, const char *name)
{
	char *rel = record_relpath(name), *final = NULL, *path = NULL;
	char *fn = NULL, *got = NULL;
	struct stat a, b;
	int ok = 0;

	if (rel == NULL || (final = strfmt("%s/%s", w->sp.dir, rel)) == NULL ||
	    (path = strfmt("/records/%s", name)) == NULL)
		goto out;
	if ((fn = elink_file(f, path)) != NULL &&
	    (got = fn[0] == '/' ? rail_strdup(fn) : strfmt("%s/%s", w->sp.top,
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

static int
verify_record(const struct wctx *w, const char *name)
{
	return verify_link(w, w->fid, name);
}

/*
 * Whether storing table into r only adds it: r has no table of that name
 * and none made from it (which it would drop).
 */
static int
appends(const struct rec *r, const char *table)
{
	long k = derived_rank(table);
	size_t i;

	if (rec_find(r, table) >= 0)
		return 0;
	for (i = 0; k >= 0 && i < r->ntab; i++)
		if (derived_rank(rail_block_table(r->tab[i])) > k)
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
	char *rel = record_relpath(name), *final = NULL, *tmp = NULL;
	hid_t f;
	int rc = -1;

	if (rel == NULL || (final = strfmt("%s/%s", w->sp.dir, rel)) == NULL ||
	    (tmp = tmp_name(w)) == NULL)
		goto out;
	if (copy_file(file, tmp) < 0) {
		rail_error_prefix(w->sp.name);
		goto out;
	}
	if ((f = h5open(tmp, 1)) < 0) {
		rail_fail("%s: record %s: cannot open a copy of %s", w->sp.name,
		    name, file);
		goto out;
	}
	rc = write_table(f, t);
	if (rc == 0 && t2 != NULL)
		rc = write_table(f, t2);
	if (H5Fclose(f) < 0 && rc == 0)
		rc = rail_fail("cannot write %s", tmp);
	if (rc == 0)
		rc = commit_file(tmp, final);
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
	char *rel = record_relpath(name), *p = NULL, *fn = NULL, *want = NULL;
	const char *sl;
	int rc = -1;

	*stale = NULL;
	if (rel == NULL || (p = strfmt("/records/%s", name)) == NULL ||
	    (want = strfmt("%s.d/%s", w->sp.base, rel)) == NULL)
		goto out;
	rc = 0;
	fn = elink_file(w->fid, p);
	/* (the rest of the path: a renamed store's links are relinked
	 * anyway, index_relink) */
	if (fn != NULL && fn[0] != '/' && (sl = strchr(fn, '/')) != NULL &&
	    strcmp(sl + 1, rel) != 0) {
		if (strv_add(&w->pending, name) < 0 ||
		    strv_add(&w->pendtarget, want) < 0 ||
		    (*stale = link_target(&w->sp, fn)) == NULL)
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
	if (sp_init(&o, s) < 0) {
		rail_error_clear();
		return 0;
	}
	r = strcmp(o.abs, sp->abs) == 0;
	sp_free(&o);
	return r;
}

/*
 * A psd block makes a new record from the block alone (a replacement
 * drops the old record's tables), so its file is written before the lock:
 * the name, the record and its file depend on the block, not on the
 * store.  The checks of the name against the store come under the lock.
 */
struct prepsd {
	const rail_block *b;
	char *canon, *final;
	struct rec *r;
};

static int
pre_psd(struct wctx *w, void *arg)
{
	struct prepsd *c = arg;
	rail_block *t;

	if ((c->canon = canonical_source(c->b)) == NULL ||
	    (c->final = source_name(&w->sp, c->b, c->canon)) == NULL ||
	    (c->r = rec_from_block(c->b, c->final, c->canon)) == NULL)
		return -1;
	if ((t = table_from_block(c->b, c->r->meta)) == NULL ||
	    rec_set_table(c->r, t) < 0 || (w->pre = tmp_name(w)) == NULL) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	if (write_rec_file(w->pre, c->r) < 0) {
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
	long rank = derived_rank(table);
	char key[64], hex[65];

	if (rank < 0 || derived_rank(rail_block_table(also)) != rank + 1)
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
	struct rec *r = NULL, *old = NULL;
	rail_block *t, *t2 = NULL;
	char *canon = NULL, *final = NULL;
	const char *proposed = rail_block_record(b), *bst, *only = "";
	char *oldfile = NULL, *stale = NULL;
	struct prepsd pc = { NULL, NULL, NULL, NULL };
	long rank = derived_rank(rail_block_table(b));
	int rc = -1, linked;

	if (!valid_record(proposed))
		return rail_fail("%s: invalid record name '%s'", store,
		    proposed);
	/* What a writer reads of the old record: the parent table alone
	 * (check_parent), or nothing but its attributes and table names. */
	if (istable && rank >= 1)
		only = derivation[rank - 1];
	pc.b = b;
	if ((rc = begin_write_mode(&w, store, !strict, istable ? NULL :
	    pre_psd, &pc, fast)) != 0) {
		rec_free(pc.r);
		free(pc.canon);
		free(pc.final);
		return rc > 0 ? 1 : -1;
	}
	rc = -1;
	canon = pc.canon;
	final = pc.final;
	if ((canon == NULL && (canon = canonical_source(b)) == NULL) ||
	    (final == NULL && (final = source_name(&w.sp, b, canon)) == NULL))
		goto out;
	/*
	 * A table whose stream names this store carries the name the store
	 * gave its record (railwelch -o): keep it when that record is its
	 * source's, even if the source's path reads otherwise from here.
	 */
	bst = rail_block_get(b, "store");
	if (istable && *canon && strcmp(final, proposed) != 0 &&
	    bst != NULL && same_store(bst, &w.sp)) {
		if (claim_name(&w, proposed, canon, b, only, &old, &linked,
		    &oldfile) == 0 &&
		    old != NULL) {
			free(final);
			if ((final = rail_strdup(proposed)) == NULL)
				goto out;
		} else {
			rail_error_clear();
			rec_free(old);
			old = NULL;
		}
	}
	if (old == NULL &&
	    claim_name(&w, final, canon, b, only, &old, &linked,
	    &oldfile) < 0)
		goto out;
	if (istable && check_parent(&w, b, old, final, canon, strict) < 0)
		goto out;
	if (also != NULL && (!istable || check_also(&w, b, also, final) < 0)) {
		if (!istable)
			rail_fail("%s: a psd is stored alone", store);
		goto out;
	}
	if (linked && link_moved(&w, final, &stale) < 0)
		goto out;
	if (w.fast && (old == NULL || w.pending.n > 0 ||
	    !appends(old, rail_block_table(b)))) {
		rc = 1;			/* not an addition: under the lock */
		goto out;
	}
	if (istable && old != NULL && appends(old, rail_block_table(b))) {
		/* The common case, a new table of the record (railpeaks after
		 * railwelch -o): the record file as it is, and the table. */
		if ((t = table_from_block(b, old->meta)) == NULL ||
		    (also != NULL &&
		    (t2 = table_from_block(also, old->meta)) == NULL)) {
			rail_block_free(t);
			rail_error_prefix(store);
			goto out;
		}
		rc = store_append(&w, final, oldfile, t, t2);
		rail_block_free(t);
		rail_block_free(t2);
		/* (index_commit: the links of a renamed store, if any) */
		if (rc < 0 || index_commit(&w) < 0 ||
		    (w.fid < 0 && (w.fid = h5open(w.sp.abs, 0)) < 0) ||
		    verify_record(&w, final) < 0) {
			if (w.fid < 0)
				rail_fail("%s: cannot open the index", store);
			rc = -1;
			goto out;
		}
		goto stored;
	}
	if (istable && old != NULL) {
		/* New peaks make the old matches stale (psd -> peaks ->
		 * matches); a new psd makes a new record, below.  The whole
		 * record is rewritten: read it all. */
		hid_t rf = h5open(oldfile, 0);

		rec_free(old);
		old = NULL;
		if (rf < 0) {
			rail_fail("%s: record %s: cannot open %s", store, final,
			    oldfile);
			goto out;
		}
		r = read_rec(rf, final);
		H5Fclose(rf);
		if (r == NULL) {
			rail_error_prefix(store);
			goto out;
		}
		rec_drop_derived(r, rail_block_table(b));
	} else if (pc.r != NULL) {
		r = pc.r;		/* written already, by pre_psd */
		pc.r = NULL;
	} else if ((r = rec_from_block(b, final, canon)) == NULL)
		goto out;
	if (w.pre == NULL && ((t = table_from_block(b, r->meta)) == NULL ||
	    rec_set_table(r, t) < 0 || (also != NULL &&
	    ((t2 = table_from_block(also, r->meta)) == NULL ||
	    rec_set_table(r, t2) < 0)))) {
		rail_error_prefix(store);
		goto out;
	}
	if (name != NULL && namesz > 0 && strlen(final) >= namesz) {
		rail_fail("%s: record name %s too long", store, final);
		goto out;
	}
	/* index_commit verifies the new links; an old one is here. */
	if (store_rec(&w, final, r, !linked) < 0 || index_commit(&w) < 0)
		goto out;
	if (linked && w.fid < 0 && (w.fid = h5open(w.sp.abs, 0)) < 0) {
		rail_fail("%s: cannot open the index", store);
		goto out;
	}
	if (linked && verify_record(&w, final) < 0)
		goto out;
stored:
	if (name != NULL && namesz > 0)
		strcpy(name, final);
	if (renamed != NULL && strcmp(final, rail_block_record(renamed)) != 0 &&
	    rail_block_set_record(renamed, final) < 0)
		goto out;
	if (renamed != NULL && also != NULL &&
	    strcmp(final, rail_block_record(also)) != 0 &&
	    rail_block_set_record(also, final) < 0)
		goto out;
	rc = 0;
out:
	if (w.fast && rc < 0) {
		rc = 1;			/* again, under the lock */
		rail_error_clear();
	}
	if (rc == 0)
		mark_dirty(w.sp.dir);
	/* The file the old link named, now named by none. */
	if (rc == 0 && stale != NULL && unlink(stale) == 0) {
		char *sd = dirname_of(stale);

		if (sd != NULL && strcmp(sd, w.sp.dir) != 0)
			rmdir(sd);	/* if now empty */
		free(sd);
	}
	free(stale);
	rec_free(r);
	rec_free(pc.r);
	rec_free(old);
	free(canon);
	free(final);
	free(oldfile);
	end_write(&w);
	if (rc == 0 && sync_due() < 0)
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

/* ------------------------------------------------------------- reading */

struct rctx {
	struct spath sp;
	hid_t fid;
	int layout;
};

static void
end_read(struct rctx *c)
{
	if (c->fid >= 0)
		H5Fclose(c->fid);
	sp_free(&c->sp);
}

static int
begin_read(struct rctx *c, const char *store)
{
	memset(c, 0, sizeof *c);
	c->fid = -1;
	h5_quiet();
	if (sp_init(&c->sp, store) < 0)
		return -1;
	/* The probe's handle is the one read (one open of the index). */
	if ((c->layout = probe_keep(&c->sp, &c->fid)) < 0)
		goto fail;
	if (c->layout == ST_ABSENT) {
		rail_fail("%s: %s", store, strerror(ENOENT));
		goto fail;
	}
	if (c->fid < 0 && (c->fid = h5open(c->sp.abs, 0)) < 0) {
		rail_fail("%s: cannot open the store", store);
		goto fail;
	}
	return 0;
fail:
	end_read(c);
	return -1;
}

/*
 * The groups a walk has entered, by their object's address (token), so
 * that each is entered once: an index whose groups hard-link to an
 * ancestor (a cycle) or to one another ends, as in h5dump.
 */
struct okey {
	unsigned char k[sizeof(haddr_t) > 16 ? sizeof(haddr_t) : 16];
	unsigned long fileno;
};

struct oset {
	struct okey *v;
	unsigned char *used;
	size_t n, cap;
};

static int
okey_of(hid_t loc, const char *name, struct okey *key)
{
	memset(key, 0, sizeof *key);
#if H5_VERSION_GE(1, 12, 0)
	H5O_info2_t oi;

	if (H5Oget_info_by_name3(loc, name, &oi, H5O_INFO_BASIC,
	    H5P_DEFAULT) < 0)
		return -1;
	memcpy(key->k, &oi.token, sizeof oi.token);
#else
	H5O_info_t oi;

	if (H5Oget_info_by_name2(loc, name, &oi, H5O_INFO_BASIC,
	    H5P_DEFAULT) < 0)
		return -1;
	memcpy(key->k, &oi.addr, sizeof oi.addr);
#endif
	key->fileno = (unsigned long)oi.fileno;
	return 0;
}

static size_t
okey_hash(const struct okey *key)
{
	const unsigned char *p = (const unsigned char *)key;
	uint64_t h = 14695981039346656037u;	/* FNV-1a */
	size_t i;

	for (i = 0; i < sizeof *key; i++)
		h = (h ^ p[i]) * 1099511628211u;
	return (size_t)h;
}

/* Add key; 1 if it was new, 0 if there already, -1 without memory. */
static int
oset_add(struct oset *s, const struct okey *key)
{
	size_t i;

	if (2 * (s->n + 1) > s->cap) {
		struct oset t = { NULL, NULL, 0, s->cap ? 2 * s->cap : 64 };

		t.v = rail_calloc(t.cap, sizeof *t.v);
		t.used = rail_calloc(t.cap, 1);
		if (t.v == NULL || t.used == NULL) {
			free(t.v);
			free(t.used);
			return -1;
		}
		for (i = 0; i < s->cap; i++)
			if (s->used[i])
				oset_add(&t, &s->v[i]);
		free(s->v);
		free(s->used);
		*s = t;
	}
	for (i = okey_hash(key) % s->cap; s->used[i]; i = (i + 1) % s->cap)
		if (memcmp(&s->v[i], key, sizeof *key) == 0)
			return 0;
	s->v[i] = *key;
	s->used[i] = 1;
	s->n++;
	return 1;
}

static int
walk_r(hid_t f, const char *path, const char *prefix, int layout,
    struct strv *out, struct oset *seen)
{
	struct strv names = { 0 };
	struct okey key;
	hid_t g;
	size_t i;
	int rc = 0;

	if ((g = H5Gopen2(f, path, H5P_DEFAULT)) < 0)
		return rail_fail("cannot open %s", path);
	if (link_names(g, &names, 1) < 0) {
		H5Gclose(g);
		return -1;
	}
	for (i = 0; i < names.n && rc == 0; i++) {
		H5L_info_t li;
		char *rn, *sub;

		if (H5Lget_info(g, names.v[i], &li, H5P_DEFAULT) < 0)
			continue;
		rn = *prefix ? strfmt("%s/%s", prefix, names.v[i]) :
		    rail_strdup(names.v[i]);
		if (rn == NULL) {
			rc = -1;
			break;
		}
		if (li.type == H5L_TYPE_EXTERNAL)
			rc = strv_add(out, rn);
		else if (li.type == H5L_TYPE_HARD &&
		    object_type(g, names.v[i]) == H5I_GROUP) {
			if (layout == ST_PACKED && H5Aexists_by_name(g,
			    names.v[i], "created", H5P_DEFAULT) > 0)
				rc = strv_add(out, rn);
			else if ((sub = strfmt("%s/%s", path,
			    names.v[i])) != NULL) {
				/* Each group once (a cycle, or two links). */
				if (okey_of(f, sub, &key) < 0)
					rc = 0;		/* unreadable */
				else if ((rc = oset_add(seen, &key)) == 1)
					rc = walk_r(f, sub, rn, layout, out,
					    seen);
				free(sub);
			} else
				rc = -1;
		}
		free(rn);
	}
	strv_free(&names);
	H5Gclose(g);
	return rc;
}

static int
walk(hid_t f, const char *path, const char *prefix, int layout,
    struct strv *out)
{
	struct oset seen = { 0 };
	struct okey key;
	int rc;

	if (okey_of(f, path, &key) == 0 && oset_add(&seen, &key) < 0)
		return -1;
	rc = walk_r(f, path, prefix, layout, out, &seen);
	free(seen.v);
	free(seen.used);
	return rc;
}

static int
list_records(struct rctx *c, struct strv *out)
{
	if (H5Lexists(c->fid, "/records", H5P_DEFAULT) <= 0)
		return 0;
	if (walk(c->fid, "/records", "", c->layout, out) < 0) {
		rail_error_prefix(c->sp.name);
		return -1;
	}
	if (out->n > 1)
		qsort(out->v, out->n, sizeof *out->v, cmpstr);
	return 0;
}

int
rail_store_records(const char *store, char ***names, size_t *n)
{
	struct rctx c;
	struct strv sv = { 0 };

	*names = NULL;
	*n = 0;
	if (begin_read(&c, store) < 0)
		return -1;
	if (list_records(&c, &sv) < 0) {
		strv_free(&sv);
		end_read(&c);
		return -1;
	}
	end_read(&c);
	*names = sv.v;
	*n = sv.n;
	return 0;
}

/* A record; with only, the columns of that table alone ("" none). */
int
rail_store_list(const char *store, int (*fn)(void *arg, const char *record,
    const rail_block *meta, const char *const *tables, size_t ntables),
    void *arg)
{
	struct rctx c;
	struct strv recs = { 0 };
	size_t i, j;
	int rc = 0;

	if (begin_read(&c, store) < 0)
		return -1;
	if (list_records(&c, &recs) < 0) {
		end_read(&c);
		return -1;
	}
	for (i = 0; i < recs.n && rc >= 0; i++) {
		/* Attributes and table names: no column is read. */
		struct rec *r = load_record_only(c.fid, &c.sp, c.layout,
		    recs.v[i], "");
		const char **tabs;

		if (r == NULL) {
			rail_fail("%s: record %s: %s", store, recs.v[i],
			    rail_error());
			rc = fn(arg, recs.v[i], NULL, NULL, 0) < 0 ? -1 : 1;
			continue;
		}
		if ((tabs = rail_calloc(r->ntab + 1, sizeof *tabs)) == NULL) {
			rec_free(r);
			rc = -1;
			break;
		}
		for (j = 0; j < r->ntab; j++)
			tabs[j] = rail_block_table(r->tab[j]);
		if (fn(arg, recs.v[i], r->meta, tabs, r->ntab) < 0)
			rc = -1;
		free(tabs);
		rec_free(r);
	}
	strv_free(&recs);
	end_read(&c);
	return rc < 0 ? -1 : 0;
}

static struct rec *
get_rec(const char *store, const char *record, const char *only)
{
	struct rctx c;
	struct rec *r;

	if (begin_read(&c, store) < 0)
		return NULL;
	r = load_record_only(c.fid, &c.sp, c.layout, record, only);
	if (r == NULL)
		rail_fail("%s: record %s: %s", store, record, rail_error());
	end_read(&c);
	return r;
}

/* The block that a table exports: record metadata, then its own. */
static rail_block *
export_table(const struct rec *r, const rail_block *t, const char *record)
{
	rail_block *b = rail_block_new(t ? rail_block_table(t) : "record",
	    record);

	if (b == NULL)
		return NULL;
	if (rail_block_inherit(b, r->meta) < 0 ||
	    (t != NULL && (rail_block_inherit(b, t) < 0 ||
	    copy_columns(b, t) < 0))) {
		rail_block_free(b);
		return NULL;
	}
	return b;
}

rail_block *
rail_store_get(const char *store, const char *record, const char *table)
{
	/* The record's metadata alone reads no column (railstore ls). */
	struct rec *r = get_rec(store, record, table ? table : "");
	rail_block *b;
	long i;

	if (r == NULL)
		return NULL;
	if (table == NULL)
		b = export_table(r, NULL, record);
	else if ((i = rec_find(r, table)) < 0) {
		rail_fail("%s: record %s has no table %s", store, record,
		    table);
		b = NULL;
	} else
		b = export_table(r, r->tab[i], record);
	rec_free(r);
	return b;
}

int
rail_store_get_record(const char *store, const char *record,
    rail_block ***tables, size_t *n)
{
	struct rec *r = get_rec(store, record, NULL);
	rail_block **v;
	size_t i;

	*tables = NULL;
	*n = 0;
	if (r == NULL)
		return -1;
	if ((v = rail_calloc(r->ntab + 1, sizeof *v)) == NULL) {
		rec_free(r);
		return -1;
	}
	for (i = 0; i < r->ntab; i++)
		if ((v[i] = export_table(r, r->tab[i], record)) == NULL) {
			while (i > 0)
				rail_block_free(v[--i]);
			free(v);
			rec_free(r);
			return -1;
		}
	*tables = v;
	*n = r->ntab;
	rec_free(r);
	return 0;
}

int
rail_store_tables(const char *store, const char *record, char ***names,
    size_t *n)
{
	struct rec *r = get_rec(store, record, "");
	struct strv sv = { 0 };
	size_t i;

	*names = NULL;
	*n = 0;
	if (r == NULL)
		return -1;
	for (i = 0; i < r->ntab; i++)
		if (strv_add(&sv, rail_block_table(r->tab[i])) < 0) {
			strv_free(&sv);
			rec_free(r);
			return -1;
		}
	rec_free(r);
	*names = sv.v;
	*n = sv.n;
	return 0;
}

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

	if (!meta_equal(a, b, 1) || rail_block_ncols(a) != rail_block_ncols(b) ||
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
 * NULL when equal, else why not.  With the same source_sha256, where the
 * source lay does not matter: shards of one campaign processed on two
 * machines, in the same layout under different folders, are equal.
 */
static const char *
rec_differs(const struct rec *a, const struct rec *b)
{
	const char *sa = rail_block_get(a->meta, "source_sha256");
	const char *sb = rail_block_get(b->meta, "source_sha256");
	size_t i;
	long k;

	if ((sa == NULL) != (sb == NULL) || (sa && strcmp(sa, sb) != 0))
		return "different source_sha256 (the source file changed)";
	if (!meta_equal(a->meta, b->meta, sa == NULL) || a->ntab != b->ntab)
		return "different content";
	for (i = 0; i < a->ntab; i++) {
		k = rec_find(b, rail_block_table(a->tab[i]));
		if (k < 0 || !table_equal(a->tab[i], b->tab[k]))
			return "different content";
	}
	return NULL;
}

/* The source_sha256 of each record of the index (NULL-free: "" if none). */
static int
index_shas(struct wctx *w, struct strv *names, struct strv *shas)
{
	size_t i;

	if (H5Lexists(w->fid, "/records", H5P_DEFAULT) <= 0)
		return 0;
	if (walk(w->fid, "/records", "", ST_INDEX, names) < 0) {
		rail_error_prefix(w->sp.name);
		return -1;
	}
	for (i = 0; i < names->n; i++) {
		char *target = NULL, *sha = NULL;
		hid_t rf;

		if (name_state(w->fid, &w->sp, names->v[i], &target) ==
		    NAME_RECORD && (rf = h5open(target, 0)) >= 0) {
			sha = attr_get(rf, "source_sha256");
			H5Fclose(rf);
		}
		free(target);
		rail_error_clear();
		if (strv_add(shas, sha ? sha : "") < 0) {
			free(sha);
			return -1;
		}
		free(sha);
	}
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
	size_t i, j;
	int rc = -1;

	*added = *skipped = 0;
	if (begin_read(&c, shard) < 0)
		return -1;
	if (list_records(&c, &recs) < 0) {
		end_read(&c);
		return -1;
	}
	if (begin_write(&w, out, 1, NULL, NULL) < 0) {
		strv_free(&recs);
		end_read(&c);
		return -1;
	}
	if (index_shas(&w, &onames, &oshas) < 0 ||
	    (todo = rail_calloc(recs.n + 1, 1)) == NULL)
		goto done;
	/*
	 * A record is its name.  First decide every record, so that a
	 * conflict leaves OUT as it was; the lock holds the decisions true
	 * until the end.  todo: 0 already there, 1 new, 2 relink (its file
	 * is gone).
	 */
	for (i = 0; i < recs.n; i++) {
		struct rec *r, *old = NULL;
		const char *why, *sha;
		char *target = NULL, *msg;
		hid_t rf;
		int st;

		r = load_record(shard, c.fid, &c.sp, c.layout, recs.v[i]);
		if (r == NULL)
			goto done;
		st = name_state(w.fid, &w.sp, recs.v[i], &target);
		if (st < 0) {
			rail_fail("%s: record %s: %s", out, recs.v[i],
			    rail_error());
			rec_free(r);
			goto done;
		}
		if (st == NAME_BLOCKED) {
			rail_fail("%s: record %s would lie inside a record of "
			    "%s or contain one; nothing merged", shard,
			    recs.v[i], out);
			rec_free(r);
			goto done;
		}
		todo[i] = 1;
		if (st == NAME_RECORD) {
			todo[i] = 2;
			if ((rf = h5open(target, 0)) >= 0) {
				old = read_rec(rf, recs.v[i]);
				H5Fclose(rf);
				if (old == NULL) {
					rail_error_prefix(target);
					free(target);
					rec_free(r);
					goto done;
				}
			}
		}
		free(target);
		if (old != NULL) {
			why = rec_differs(r, old);
			rec_free(old);
			if (why != NULL) {
				rail_fail("%s: record %s conflicts with record "
				    "%s of %s: %s; nothing merged", shard,
				    recs.v[i], recs.v[i], out, why);
				rec_free(r);
				goto done;
			}
			todo[i] = 0;
		}
		sha = rail_block_get(r->meta, "source_sha256");
		for (j = 0; todo[i] && sha != NULL && j < onames.n; j++) {
			if (strcmp(oshas.v[j], sha) != 0 ||
			    strcmp(onames.v[j], recs.v[i]) == 0)
				continue;
			msg = strfmt("same source_sha256 as record %s (the "
			    "same recording stored under two paths)",
			    onames.v[j]);
			if (msg == NULL || strv_add(&warns, msg) < 0 ||
			    strv_add(&wrecs, recs.v[i]) < 0) {
				free(msg);
				rec_free(r);
				goto done;
			}
			free(msg);
			break;
		}
		if (todo[i] && (strv_add(&onames, recs.v[i]) < 0 ||
		    strv_add(&oshas, sha ? sha : "") < 0)) {
			rec_free(r);
			goto done;
		}
		rec_free(r);
	}
	for (i = 0; i < recs.n; i++) {
		struct rec *r;

		if (!todo[i]) {
			(*skipped)++;
			continue;
		}
		r = load_record(shard, c.fid, &c.sp, c.layout, recs.v[i]);
		if (r == NULL)
			goto done;
		/* The record keeps its name and its creation time. */
		if (store_rec(&w, recs.v[i], r, todo[i] == 1) < 0) {
			rec_free(r);
			goto done;
		}
		rec_free(r);
		(*added)++;
	}
	if (index_commit(&w) < 0)
		goto done;
	mark_dirty(w.sp.dir);
	if (rail_store_sync() < 0)
		goto done;
	for (i = 0; warn != NULL && i < warns.n; i++)
		warn(arg, wrecs.v[i], warns.v[i]);
	rc = 0;
done:
	if (rc < 0)
		*added = *skipped = 0;
	free(todo);
	strv_free(&recs);
	strv_free(&onames);
	strv_free(&oshas);
	strv_free(&warns);
	strv_free(&wrecs);
	end_write(&w);
	end_read(&c);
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
	char *dir = dirname_of(out);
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

int
rail_store_pack(const char *store, const char *out)
{
	struct rctx c;
	struct strv recs = { 0 };
	char *tmp = NULL, *d = NULL;
	hid_t f = -1, gcpl = -1, lcpl = -1, g;
	size_t i;
	int rc = -1, tfd = -1;

	if (begin_read(&c, store) < 0)
		return -1;
	if (list_records(&c, &recs) < 0)
		goto done;
	if (access(out, F_OK) == 0) {
		rail_fail("%s: exists; pack writes a new file", out);
		goto done;
	}
	pack_clean(out);
	if ((tmp = strfmt("%s.tmp-%ld", out, (long)getpid())) == NULL)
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
	if ((f = h5create_drv(tmp, 0)) < 0) {
		rail_fail("%s: cannot create %s", out, tmp);
		goto done;
	}
	gcpl = gcpl_new();
	if (root_attrs(f, "packed") < 0 || (g = H5Gcreate2(f, "records",
	    H5P_DEFAULT, gcpl, H5P_DEFAULT)) < 0) {
		rail_error_prefix(out);
		goto done;
	}
	H5Gclose(g);
	for (i = 0; i < recs.n; i++) {
		struct rec *r = load_record(store, c.fid, &c.sp, c.layout,
		    recs.v[i]);
		char *p;

		if (r == NULL)
			goto done;
		p = strfmt("/records/%s", recs.v[i]);
		lcpl = lcpl_new(1, recs.v[i]);
		g = p ? H5Gcreate2(f, p, lcpl, gcpl, H5P_DEFAULT) : -1;
		H5Pclose(lcpl);
		lcpl = -1;
		free(p);
		if (g < 0 || write_rec(g, r) < 0) {
			if (g < 0)
				rail_fail("cannot create record %s", recs.v[i]);
			rail_error_prefix(out);
			if (g >= 0)
				H5Gclose(g);
			rec_free(r);
			goto done;
		}
		H5Gclose(g);
		rec_free(r);
	}
	if (H5Fclose(f) < 0) {
		f = -1;
		rail_fail("%s: cannot write %s", out, tmp);
		goto done;
	}
	f = -1;
	if (rail_file_fsync(tmp, 0) < 0) {
		rail_error_prefix(out);
		goto done;
	}
	/* link(2) does not replace: a file made meanwhile is not lost. */
	if (link(tmp, out) < 0) {
		rail_fail("%s: %s", out, strerror(errno));
		goto done;
	}
	if ((d = dirname_of(out)) != NULL)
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
	strv_free(&recs);
	end_read(&c);
	return rc;
}

/* Files under STORE.d that no record names: left by an interrupted writer. */
static int
orphans(const char *dir, const char *rel, const struct strv *known,
    void (*report)(void *, const char *, const char *, int), void *arg)
{
	char *path = *rel ? strfmt("%s/%s", dir, rel) : rail_strdup(dir);
	DIR *d;
	struct dirent *e;
	int n = 0;

	if (path == NULL || (d = opendir(path)) == NULL) {
		free(path);
		return 0;
	}
	while ((e = readdir(d)) != NULL) {
		char *sub, *full;
		struct stat st;

		if (e->d_name[0] == '.')
			continue;
		sub = *rel ? strfmt("%s/%s", rel, e->d_name) :
		    rail_strdup(e->d_name);
		full = sub ? strfmt("%s/%s", dir, sub) : NULL;
		if (full != NULL && lstat(full, &st) == 0) {
			if (S_ISDIR(st.st_mode))
				n += orphans(dir, sub, known, report, arg);
			else if (!strv_has(known, sub)) {
				report(arg, sub, "file not in the index "
				    "(left by an interrupted writer; harmless)",
				    0);
				n++;
			}
		}
		free(full);
		free(sub);
	}
	closedir(d);
	free(path);
	return n;
}

int
rail_store_check(const char *store,
    void (*report)(void *arg, const char *record, const char *msg, int bad),
    void *arg)
{
	struct rctx c;
	struct strv recs = { 0 }, known = { 0 };
	size_t i;
	int bad = 0;

	if (begin_read(&c, store) < 0)
		return -1;
	if (list_records(&c, &recs) < 0) {
		end_read(&c);
		return -1;
	}
	for (i = 0; i < recs.n; i++) {
		struct rec *r;
		char *rel;

		/* The file a link names is never a stray, even damaged. */
		if ((rel = record_relpath(recs.v[i])) != NULL) {
			strv_add(&known, rel);
			free(rel);
		}
		if ((r = load_record_bare(c.fid, &c.sp, c.layout,
		    recs.v[i])) == NULL) {
			report(arg, recs.v[i], rail_error(), 1);
			bad++;
			continue;
		}
		if (r->ntab == 0) {
			report(arg, recs.v[i], "no tables", 1);
			bad++;
		}
		rec_free(r);
	}
	if (c.layout == ST_INDEX)
		orphans(c.sp.dir, "", &known, report, arg);
	strv_free(&recs);
	strv_free(&known);
	end_read(&c);
	rail_error_clear();
	return bad;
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

	if (sp_init(&sp, store) < 0)
		return NULL;
	abs = rail_strdup(sp.abs);
	sp_free(&sp);
	return abs;
}

char *
rail_store_field(const char *s, int isname)
{
	return rail_escape(s, isname ? 0 : RAIL_ESC_PERCENT | RAIL_ESC_NOT_UTF8);
}
