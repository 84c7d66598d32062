/*
 * store_base.c: what every room of the store shares (store_int.h): strings
 * and string lists, the HDF5 property lists and file opening (a file being
 * written is made in memory), a store's paths and record names, renaming a
 * finished file into place, copying one, and listing a group's links.
 */
#include "store.h"
#include "store_int.h"

#include <sys/stat.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>

#include "atomicfile.h"
#include "recname.h"
#include "utf8.h"

char *
rail_store_strfmt(const char *fmt, ...)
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

int
rail_store_strv_add(struct strv *sv, const char *s)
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

void
rail_store_strv_free(struct strv *sv)
{
	size_t i;

	for (i = 0; i < sv->n; i++)
		free(sv->v[i]);
	free(sv->v);
	memset(sv, 0, sizeof *sv);
}

int
rail_store_strv_has(const struct strv *sv, const char *s)
{
	size_t i;

	for (i = 0; i < sv->n; i++)
		if (strcmp(sv->v[i], s) == 0)
			return 1;
	return 0;
}

int
rail_store_utf8_valid(const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	size_t n = strlen(s), k;

	for (; n > 0; p += k, n -= k)
		if ((k = rail_utf8_seq(p, n)) == 0)
			return 0;
	return 1;
}

/* A control character, C0 or C1, DEL, or a bidirectional override
 * (rail_cp_unsafe): what a name made by the store's escaping never has. */
int
rail_store_has_control(const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	size_t k;

	for (; *p; p += k) {
		k = *p >= 0x80 ? rail_utf8_seq(p, strnlen((const char *)p,
		    4)) : 1;
		if (*p < 0x20 || *p == 0x7f || (k >= 2 &&
		    rail_cp_unsafe(rail_utf8_value(p, k))))
			return 1;
		if (k == 0)
			k = 1;
	}
	return 0;
}

int
rail_store_cmpstr(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* HDF5 prints its error stack by default; the library never prints. */
void
rail_store_h5_quiet(void)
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
	 * is made in memory and written in one piece by
	 * rail_store_h5close_write, instead of in HDF5's hundreds of small
	 * writes and reads.  Not by
	 * HDF5 at close (a backing store): when that write fails (a full
	 * disk), HDF5 1.10 keeps the file half closed and crashes closing it
	 * again at exit.
	 */
	if (writing) {
		H5Pset_libver_bounds(p, H5F_LIBVER_V18, H5F_LIBVER_V18);
		if (core)
			H5Pset_fapl_core(p, 1 << 16, 0);
	}
	return p;
}

static hid_t
fapl_new(int writing)
{
	return fapl_drv(writing, 1);
}

hid_t
rail_store_h5open(const char *path, int rdwr)
{
	hid_t p = fapl_new(rdwr), f;

	f = H5Fopen(path, rdwr ? H5F_ACC_RDWR : H5F_ACC_RDONLY, p);
	H5Pclose(p);
	return f;
}

/*
 * A copy of the file from, to be edited in memory and written to tmp (a
 * name that does not exist yet) by rail_store_h5close_write: from is read
 * once, in one piece, and given to HDF5 as a file image, instead of copied
 * on disk and read back (an index of 10,000 records is 2.6 MB).  -1 with a
 * message naming from.
 */
hid_t
rail_store_h5open_copy(const char *from, const char *tmp)
{
	struct stat st;
	char *buf = NULL;
	size_t got = 0;
	hid_t f = -1;
	int fd;

	if ((fd = open(from, O_RDONLY | O_CLOEXEC)) < 0) {
		rail_fail("%s: %s", from, strerror(errno));
		return -1;
	}
	if (fstat(fd, &st) < 0) {
		rail_fail("%s: %s", from, strerror(errno));
		goto out;
	}
	if (!S_ISREG(st.st_mode) || st.st_size <= 0) {
		rail_fail("%s: not an HDF5 file (%s)", from,
		    S_ISREG(st.st_mode) ? "empty" : "not a regular file");
		goto out;
	}
	if ((buf = rail_malloc((size_t)st.st_size)) == NULL)
		goto out;
	while (got < (size_t)st.st_size) {
		ssize_t n = read(fd, buf + got, (size_t)st.st_size - got);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0) {
			rail_fail("%s: %s", from, n < 0 ? strerror(errno) :
			    "shorter than it was");
			goto out;
		}
		got += (size_t)n;
	}
	if ((f = rail_store_h5open_image(buf, got, tmp)) < 0)
		rail_fail("%s: cannot open it as an HDF5 file", from);
out:
	free(buf);		/* HDF5 keeps a copy of its own */
	close(fd);
	return f;
}

hid_t
rail_store_h5open_image(const void *img, size_t n, const char *name)
{
	hid_t p = fapl_new(1), f = -1;

	if (p >= 0 && H5Pset_file_image(p, (void *)img, n) >= 0)
		f = H5Fopen(name, H5F_ACC_RDWR, p);
	if (p >= 0)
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
hid_t
rail_store_gcpl_new(void)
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

/*
 * A group's header made, at once, large enough for its nattrs attributes
 * and nlinks links.  HDF5 otherwise grows it a message at a time, and each
 * growth searches the whole header: for a table of 60 attributes and a
 * dozen columns that search was a quarter of the cost of storing it
 * (bench/store).  The size is HDF5's estimate for links (H5Pset_est_link_info);
 * an attribute of ours takes about the room of one and a half links of a
 * 24-byte name.
 */
void
rail_store_gcpl_size(hid_t gcpl, size_t nattrs, size_t nlinks)
{
	size_t est;

	/* More than ATTR_COMPACT go to dense storage, out of the header. */
	if (nattrs > ATTR_COMPACT)
		nattrs = 0;
	if (nlinks > ATTR_COMPACT)
		nlinks = 0;
	est = nlinks + nattrs + nattrs / 2 + 2;

	H5Pset_est_link_info(gcpl, (unsigned)(est < 400 ? est : 400), 24);
}

/* All n bytes of p to fd; 0, or -1 with errno set. */
static int
write_all(int fd, const char *p, size_t n)
{
	while (n > 0) {
		ssize_t w = write(fd, p, n);

		if (w < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		p += w;
		n -= (size_t)w;
	}
	return 0;
}

static uint32_t
rot32(uint32_t x, int k)
{
	return x << k | x >> (32 - k);
}

static uint32_t
le32(const unsigned char *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
	    (uint32_t)p[3] << 24;
}

/*
 * The lookup3 hash of B. Jenkins (2006, "hashlittle" on bytes, initial
 * value 0), with which HDF5 checksums its metadata (the file format
 * specification, section II.A).
 */
uint32_t
rail_store_lookup3(const unsigned char *k, size_t n)
{
	unsigned char tail[12] = { 0 };
	uint32_t a, b, c;

	a = b = c = 0xdeadbeefu + (uint32_t)n;
	for (; n > 12; n -= 12, k += 12) {
		a += le32(k);
		b += le32(k + 4);
		c += le32(k + 8);
		a -= c; a ^= rot32(c, 4); c += b;
		b -= a; b ^= rot32(a, 6); a += c;
		c -= b; c ^= rot32(b, 8); b += a;
		a -= c; a ^= rot32(c, 16); c += b;
		b -= a; b ^= rot32(a, 19); a += c;
		c -= b; c ^= rot32(b, 4); b += a;
	}
	if (n == 0)
		return c;
	memcpy(tail, k, n);
	a += le32(tail);
	b += le32(tail + 4);
	c += le32(tail + 8);
	c ^= b; c -= rot32(b, 14);
	a ^= c; a -= rot32(c, 11);
	b ^= a; b -= rot32(a, 25);
	c ^= b; c -= rot32(b, 16);
	a ^= c; a -= rot32(c, 4);
	b ^= a; b -= rot32(a, 14);
	c ^= b; c -= rot32(b, 24);
	return c;
}

/*
 * The image of a file still open for writing has a version 2 or 3
 * superblock whose consistency flags HDF5 1.10 clears for the image
 * without summing it again, so that HDF5 itself refuses to open what it
 * gave ("incorrect metadata checksum").  The sum of the superblock's
 * fields -- 12 bytes, then four addresses of img[9] bytes each -- is
 * written again after them, as HDF5 writes it at close (the format
 * specification, II.A, version 2).  Versions 0 and 1 carry no sum.  0, or
 * -1 for an image this does not know, which is then not written.
 */
static int
superblock_sum(unsigned char *img, size_t n)
{
	static const unsigned char sig[8] = { 0x89, 'H', 'D', 'F', '\r', '\n',
	    0x1a, '\n' };
	size_t len;
	uint32_t sum;
	int i;

	if (n < 12 || memcmp(img, sig, 8) != 0)
		return -1;
	if (img[8] == 0 || img[8] == 1)
		return 0;
	if ((img[8] != 2 && img[8] != 3) || (img[9] != 2 && img[9] != 4 &&
	    img[9] != 8))
		return -1;
	len = 12 + 4 * (size_t)img[9];
	if (n < len + 4)
		return -1;
	sum = rail_store_lookup3(img, len);
	for (i = 0; i < 4; i++)
		img[len + (size_t)i] = (unsigned char)(sum >> 8 * i);
	return 0;
}

void *
rail_store_h5image(hid_t f, size_t *size)
{
	ssize_t n;
	char *img = NULL;

	if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0 ||
	    (n = H5Fget_file_image(f, NULL, 0)) <= 0) {
		H5Fclose(f);
		rail_fail("no file image");
		return NULL;
	}
	if ((img = rail_malloc((size_t)n)) == NULL) {
		H5Fclose(f);
		return NULL;
	}
	if (H5Fget_file_image(f, img, (size_t)n) != n) {
		H5Fclose(f);
		free(img);
		rail_fail("no file image");
		return NULL;
	}
	/* In memory only: nothing of this close can fail on the disk. */
	H5Fclose(f);
	if (superblock_sum((unsigned char *)img, (size_t)n) < 0) {
		free(img);
		rail_fail("HDF5 gave a file image of an unknown layout");
		return NULL;
	}
	*size = (size_t)n;
	return img;
}

int
rail_store_h5close_write(hid_t f, const char *path)
{
	size_t n;
	char *img;
	int fd = -1, rc = -1, e = 0;

	if ((img = rail_store_h5image(f, &n)) == NULL)
		return rail_fail("cannot write %s: %s", path, rail_error());
	fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
	    0666);
	if (fd < 0 || write_all(fd, img, n) < 0)
		e = errno;
	if (fd >= 0 && close(fd) < 0 && e == 0)
		e = errno;
	if (e != 0)
		rail_fail("cannot write %s: %s", path, strerror(e));
	else
		rc = 0;
	free(img);
	return rc;
}

/* A new file; core: made in memory (a record, an index), else on disk (a
 * packed store, which may be large). */
hid_t
rail_store_h5create_drv(const char *path, int core)
{
	hid_t fc = H5Pcreate(H5P_FILE_CREATE), fa = fapl_drv(1, core), f;

	H5Pset_link_creation_order(fc, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_creation_order(fc, H5P_CRT_ORDER_TRACKED |
	    H5P_CRT_ORDER_INDEXED);
	H5Pset_attr_phase_change(fc, ATTR_COMPACT, ATTR_COMPACT - 16);
	/* The root of a record: its dozen attributes and four tables. */
	rail_store_gcpl_size(fc, 12, 4);
	f = H5Fcreate(path, H5F_ACC_TRUNC, fc, fa);
	H5Pclose(fc);
	H5Pclose(fa);
	return f;
}

hid_t
rail_store_h5create(const char *path)
{
	return rail_store_h5create_drv(path, 1);
}

/* Links named by name: labelled UTF-8 when the name is, else ASCII. */
hid_t
rail_store_lcpl_new(int intermediate, const char *name)
{
	hid_t p = H5Pcreate(H5P_LINK_CREATE);

	H5Pset_char_encoding(p, rail_store_utf8_valid(name) ? H5T_CSET_UTF8 :
	    H5T_CSET_ASCII);
	if (intermediate)
		H5Pset_create_intermediate_group(p, 1);
	return p;
}

/* ---------------------------------------------------------------- paths */

void
rail_store_sp_free(struct spath *sp)
{
	free(sp->abs);
	free(sp->top);
	free(sp->base);
	free(sp->dir);
	free(sp->tmp);
	memset(sp, 0, sizeof *sp);
}

int
rail_store_sp_init(struct spath *sp, const char *store)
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
	sp->abs = rail_store_strfmt("%s%s%s", top, strcmp(top, "/") ? "/" : "",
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
	if ((sp->dir = rail_store_strfmt("%s.d", sp->abs)) == NULL ||
	    (sp->tmp = rail_store_strfmt("%s/.tmp", sp->dir)) == NULL)
		goto fail;
	return 0;
fail:
	rail_store_sp_free(sp);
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
char *
rail_store_canonical_source(const rail_block *b)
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
	if ((j = rail_store_strfmt("%s/%s", cwd, s)) == NULL)
		return NULL;
	r = path_clean(j);
	free(j);
	return r;
}

/* Record names: components separated by '/', none empty, "." or "..". */
int
rail_store_valid_record(const char *name)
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
char *
rail_store_record_relpath(const char *name)
{
	return rail_record_file(name);
}

int
rail_store_mkdir_p(const char *path)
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

char *
rail_store_dirname_of(const char *path)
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

/* Rename a finished temporary file over its final name (flushed with the
 * group, above). */
int
rail_store_commit_file(const char *tmp, const char *final)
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

void
rail_store_utc_now(char buf[32])
{
	time_t t = time(NULL);
	struct tm tm;

	gmtime_r(&t, &tm);
	strftime(buf, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* ------------------------------------------------------- links, groups */

static herr_t
names_cb(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
	(void)g;
	(void)info;
	return rail_store_strv_add(data, name) < 0 ? -1 : 0;
}

/* The link names of a group, in creation order when it is tracked. */
int
rail_store_link_names(hid_t g, struct strv *sv, int byname)
{
	hsize_t idx = 0;

	if (!byname && H5Literate(g, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx,
	    names_cb, sv) >= 0)
		return 0;
	rail_store_strv_free(sv);
	idx = 0;
	if (H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, names_cb, sv) < 0)
		return rail_fail("cannot list a group");
	return 0;
}

/* H5I_GROUP, H5I_DATASET, ... of a hard link's object; -1 if none. */
int
rail_store_object_type(hid_t loc, const char *name)
{
	hid_t o = H5Oopen(loc, name, H5P_DEFAULT);
	int t;

	if (o < 0)
		return -1;
	t = (int)H5Iget_type(o);
	H5Oclose(o);
	return t;
}
