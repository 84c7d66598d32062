/*
 * Inside the store (rail-store(5)): the types and functions that its rooms
 * share.  Not installed; the names are rail_store_ as store.h's are, but
 * librail.so exports only what the public headers declare.
 *   store.c        storing a block: names, claims, parents, the put paths
 *   store_base.c   strings, HDF5 files, paths, renames, links
 *   store_attr.c   attribute typing
 *   store_rec.c    a record file's content, read and written
 *   store_sync.c   the disk commit (syncfs), below all the others
 *   store_walk.c   the records of an index: walking /records
 *   store_index.c  index transactions, locks, link checks
 *   store_read.c   reading: listing, export
 *   store_merge.c  merge, pack
 *   store_check.c  check: damaged, incomplete, what writers left
 *   store_queue.c  a group of new records stored together
 */
#ifndef RAIL_STORE_INT_H
#define RAIL_STORE_INT_H

#include <sys/types.h>

#include <stddef.h>
#include <stdint.h>

#include <hdf5.h>

#include "rail.h"
#include "stream.h"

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
	int reclock;		/* rail_store_record_lock's fd */
	hid_t fid;		/* the index, read-only */
	struct strv pending;	/* names given in this call, not yet indexed */
	struct strv pendtarget;
	int tmpfd;		/* STORE.d/.tmp, flock shared while writing */
	char *pre;		/* a record file written before the lock */
	hid_t recf;		/* a copy of a record's file, in memory */
	char *rectmp;		/* the name it will be written under */
};

struct rctx {
	struct spath sp;
	hid_t fid;
	int layout;
};

/* A psd's record and file, made before the store's lock (store.c). */
struct prepsd {
	const rail_block *b;
	char *canon, *final;
	struct rec *r;
};

/* One put between its steps: what it was given, and what it leaves. */
struct putop {
	const rail_block *b;
	int istable, strict;
	char *name;		/* the final name, namesz bytes, or NULL */
	size_t namesz;
	rail_block *renamed, *also;
	struct prepsd pc;	/* a psd's file, written before the lock */
	char *final;		/* its record's name in the store */
	char *stale;		/* a file to remove once the index is written */
	int verify;		/* a link that existed, to verify after that */
};

/* Record-level attributes (SPEC §6): rail_psd_record_key (psdkeys.h). */
/* Tables made from one another, in order: each from the one before it. */
extern const char *const rail_store_derivation[];

/* store_base.c */
char *rail_store_strfmt(const char *fmt, ...) RAIL_PRINTF(1, 2);
int rail_store_strv_add(struct strv *sv, const char *s);
void rail_store_strv_free(struct strv *sv);
int rail_store_strv_has(const struct strv *sv, const char *s);
int rail_store_utf8_valid(const char *s);
int rail_store_has_control(const char *s);
int rail_store_cmpstr(const void *a, const void *b);
void rail_store_h5_quiet(void);
hid_t rail_store_h5open(const char *path, int rdwr);
hid_t rail_store_h5open_copy(const char *from, const char *tmp);
/* The n bytes of img opened as a file in memory, for writing under name
 * (rail_store_h5close_write); HDF5 keeps a copy of img.  -1 on failure. */
hid_t rail_store_h5open_image(const void *img, size_t n, const char *name);
hid_t rail_store_gcpl_new(void);
void rail_store_gcpl_size(hid_t gcpl, size_t nattrs, size_t nlinks);
hid_t rail_store_h5create_drv(const char *path, int core);
hid_t rail_store_h5create(const char *path);
/*
 * Close f, a file made or opened for writing in memory (rail_store_h5create,
 * rail_store_h5open(path, 1)), and write its image to path in one piece; f is
 * closed whatever happens.  0, or -1 with a message naming path and the
 * system's reason ("No space left on device").
 */
int rail_store_h5close_write(hid_t f, const char *path);
/*
 * The image of f, a file in memory open for writing, as HDF5 would write it
 * at close (HDF5 1.10 leaves the superblock's sum of such an image stale:
 * it is summed again), into *size; f is closed.  Allocated; NULL with a
 * message.
 */
void *rail_store_h5image(hid_t f, size_t *size);
/* The lookup3 hash (B. Jenkins 2006, "hashlittle", initial value 0) with
 * which HDF5 sums its metadata. */
uint32_t rail_store_lookup3(const unsigned char *k, size_t n);
hid_t rail_store_lcpl_new(int intermediate, const char *name);
void rail_store_sp_free(struct spath *sp);
int rail_store_sp_init(struct spath *sp, const char *store);
char *rail_store_canonical_source(const rail_block *b);
int rail_store_valid_record(const char *name);
char *rail_store_record_relpath(const char *name);
int rail_store_mkdir_p(const char *path);
char *rail_store_dirname_of(const char *path);
int rail_store_commit_file(const char *tmp, const char *final);
void rail_store_utc_now(char buf[32]);
int rail_store_link_names(hid_t g, struct strv *sv, int byname);
int rail_store_object_type(hid_t loc, const char *name);

/* store_attr.c */
/* Made once for many attributes (a table's): their dataspace and types. */
struct attrw {
	hid_t space, utf8, ascii;
};
int rail_store_attrw_open(struct attrw *aw);
void rail_store_attrw_close(struct attrw *aw);
int rail_store_attrw_string(const struct attrw *aw, hid_t loc,
    const char *key, const char *val);
int rail_store_attrw_block(const struct attrw *aw, hid_t loc,
    const rail_block *b);
int rail_store_attr_put_string(hid_t loc, const char *key, const char *val);
char *rail_store_attr_get(hid_t loc, const char *name);
int rail_store_attrs_read(hid_t loc, rail_block *b);
int rail_store_attrs_write(hid_t loc, const rail_block *b);

/* store_rec.c */
void rail_store_rec_free(struct rec *r);
long rail_store_rec_find(const struct rec *r, const char *table);
int rail_store_rec_set_table(struct rec *r, rail_block *t);
long rail_store_derived_rank(const char *table);
void rail_store_rec_drop_derived(struct rec *r, const char *table);
int rail_store_copy_columns(rail_block *dst, const rail_block *src);
struct rec *rail_store_rec_from_block(const rail_block *b, const char *name,
    const
    char *canon);
rail_block *rail_store_table_from_block(const rail_block *b, const rail_block
    *recmeta);
int rail_store_write_table(hid_t loc, const rail_block *t);
int rail_store_write_rec(hid_t loc, const struct rec *r);
int rail_store_write_rec_file(const char *path, const struct rec *r);
struct rec *rail_store_read_rec_only(hid_t g, const char *record,
    const char *only,
    int digest);
struct rec *rail_store_read_rec(hid_t g, const char *record);

/* store_sync.c: the disk commit */
double rail_store_mono_now(void);
/* A flush failure for the next rail_store_disk_sync to return. */
void rail_store_sync_keep(const char *msg);
void rail_store_mark_dirty(const char *dir);
/* syncfs(2) of every folder marked: 0, or -1 with the first failure. */
int rail_store_disk_sync(void);
/* The same when the oldest unflushed write is due. */
int rail_store_disk_sync_due(void);

/* store_index.c */
int rail_store_probe_keep(const struct spath *sp, hid_t *keep);
int rail_store_root_attrs(hid_t f, const char *layout);
char *rail_store_tmp_name(struct wctx *w);
char *rail_store_link_target(const struct spath *sp, const char *fn);
int rail_store_name_state(hid_t f, const struct spath *sp, const char *name,
    char
    **target);
struct rec *rail_store_load_record_only(hid_t f, const struct spath *sp,
    int layout,
    const char *name, const char *only);
struct rec *rail_store_load_record_bare(hid_t f, const struct spath *sp,
    int layout,
    const char *name);
struct rec *rail_store_load_record(const char *sname, hid_t f,
    const struct spath
    *sp, int layout, const char *name);
void rail_store_end_write(struct wctx *w);
int rail_store_begin_write_mode(struct wctx *w, const char *store, int create,
    int
    (*pre)(struct wctx *, void *), void *arg, int fast);
int rail_store_begin_write(struct wctx *w, const char *store, int create, int
    (*pre)(struct wctx *, void *), void *arg);
int rail_store_record_lock(struct wctx *w, const char *name);
char *rail_store_elink_file(hid_t f, const char *path);
int rail_store_index_commit(struct wctx *w);
/* The index's link of record name (in f) leads to the file just written:
 * 0, or -1 with a message. */
int rail_store_verify_link(const struct wctx *w, hid_t f, const char *name);
int rail_store_rec(struct wctx *w, const char *name, const struct rec *r, int
    isnew);

/* store_walk.c */
int rail_store_walk(hid_t f, const char *path, const char *prefix, int layout,
    struct strv *out);

/* store_read.c */
void rail_store_end_read(struct rctx *c);
int rail_store_begin_read(struct rctx *c, const char *store);
int rail_store_list_records(struct rctx *c, struct strv *out);

/* store.c */
int rail_store_refuse_other(const struct wctx *w, const char *name,
    const char *src);
int rail_store_refuse_nested(const struct wctx *w, const char *name);
/* pre for rail_store_begin_write_mode: writes a psd's record file (arg: a
 * struct prepsd) into w->pre. */
int rail_store_pre_psd(struct wctx *w, void *arg);
int rail_store_put_one(struct wctx *w, const char *store, struct putop *op,
    int defer);
void rail_store_put_done(const struct wctx *w, struct putop *op, int ok);

#endif
