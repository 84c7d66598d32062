/*
 * store_read.c: reading a store: one open index (or packed file) per call,
 * its records found by walking /records (each group once, by address, so
 * that a hostile cycle ends), and the public listing and export functions.
 */
#include "store.h"
#include "store_int.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

/* ------------------------------------------------------------- reading */

void
rail_store_end_read(struct rctx *c)
{
	if (c->fid >= 0)
		H5Fclose(c->fid);
	rail_store_sp_free(&c->sp);
}

int
rail_store_begin_read(struct rctx *c, const char *store)
{
	memset(c, 0, sizeof *c);
	c->fid = -1;
	rail_store_h5_quiet();
	if (rail_store_sp_init(&c->sp, store) < 0)
		return -1;
	/* The probe's handle is the one read (one open of the index). */
	if ((c->layout = rail_store_probe_keep(&c->sp, &c->fid)) < 0)
		goto fail;
	if (c->layout == ST_ABSENT) {
		rail_fail("%s: %s", store, strerror(ENOENT));
		goto fail;
	}
	if (c->fid < 0 && (c->fid = rail_store_h5open(c->sp.abs, 0)) < 0) {
		rail_fail("%s: cannot open the store", store);
		goto fail;
	}
	return 0;
fail:
	rail_store_end_read(c);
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
	if (rail_store_link_names(g, &names, 1) < 0) {
		H5Gclose(g);
		return -1;
	}
	for (i = 0; i < names.n && rc == 0; i++) {
		H5L_info_t li;
		char *rn, *sub;

		if (H5Lget_info(g, names.v[i], &li, H5P_DEFAULT) < 0)
			continue;
		rn = *prefix ? rail_store_strfmt("%s/%s", prefix, names.v[i]) :
		    rail_strdup(names.v[i]);
		if (rn == NULL) {
			rc = -1;
			break;
		}
		if (li.type == H5L_TYPE_EXTERNAL)
			rc = rail_store_strv_add(out, rn);
		else if (li.type == H5L_TYPE_HARD &&
		    rail_store_object_type(g, names.v[i]) == H5I_GROUP) {
			if (layout == ST_PACKED && H5Aexists_by_name(g,
			    names.v[i], "created", H5P_DEFAULT) > 0)
				rc = rail_store_strv_add(out, rn);
			else if ((sub = rail_store_strfmt("%s/%s", path,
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
	rail_store_strv_free(&names);
	H5Gclose(g);
	return rc;
}

int
rail_store_walk(hid_t f, const char *path, const char *prefix, int layout,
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

int
rail_store_list_records(struct rctx *c, struct strv *out)
{
	if (H5Lexists(c->fid, "/records", H5P_DEFAULT) <= 0)
		return 0;
	if (rail_store_walk(c->fid, "/records", "", c->layout, out) < 0) {
		rail_error_prefix(c->sp.name);
		return -1;
	}
	if (out->n > 1)
		qsort(out->v, out->n, sizeof *out->v, rail_store_cmpstr);
	return 0;
}

int
rail_store_records(const char *store, char ***names, size_t *n)
{
	struct rctx c;
	struct strv sv = { 0 };

	*names = NULL;
	*n = 0;
	if (rail_store_begin_read(&c, store) < 0)
		return -1;
	if (rail_store_list_records(&c, &sv) < 0) {
		rail_store_strv_free(&sv);
		rail_store_end_read(&c);
		return -1;
	}
	rail_store_end_read(&c);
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

	if (rail_store_begin_read(&c, store) < 0)
		return -1;
	if (rail_store_list_records(&c, &recs) < 0) {
		rail_store_end_read(&c);
		return -1;
	}
	for (i = 0; i < recs.n && rc >= 0; i++) {
		/* Attributes and table names: no column is read. */
		struct rec *r = rail_store_load_record_only(c.fid, &c.sp,
		    c.layout,
		    recs.v[i], "");
		const char **tabs;

		if (r == NULL) {
			rail_fail("%s: record %s: %s", store, recs.v[i],
			    rail_error());
			rc = fn(arg, recs.v[i], NULL, NULL, 0) < 0 ? -1 : 1;
			continue;
		}
		if ((tabs = rail_calloc(r->ntab + 1, sizeof *tabs)) == NULL) {
			rail_store_rec_free(r);
			rc = -1;
			break;
		}
		for (j = 0; j < r->ntab; j++)
			tabs[j] = rail_block_table(r->tab[j]);
		if (fn(arg, recs.v[i], r->meta, tabs, r->ntab) < 0)
			rc = -1;
		free(tabs);
		rail_store_rec_free(r);
	}
	rail_store_strv_free(&recs);
	rail_store_end_read(&c);
	return rc < 0 ? -1 : 0;
}

static struct rec *
get_rec(const char *store, const char *record, const char *only)
{
	struct rctx c;
	struct rec *r;

	if (rail_store_begin_read(&c, store) < 0)
		return NULL;
	r = rail_store_load_record_only(c.fid, &c.sp, c.layout, record, only);
	if (r == NULL)
		rail_fail("%s: record %s: %s", store, record, rail_error());
	rail_store_end_read(&c);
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
	    rail_store_copy_columns(b, t) < 0))) {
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
	else if ((i = rail_store_rec_find(r, table)) < 0) {
		rail_fail("%s: record %s has no table %s", store, record,
		    table);
		b = NULL;
	} else
		b = export_table(r, r->tab[i], record);
	rail_store_rec_free(r);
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
		rail_store_rec_free(r);
		return -1;
	}
	for (i = 0; i < r->ntab; i++)
		if ((v[i] = export_table(r, r->tab[i], record)) == NULL) {
			while (i > 0)
				rail_block_free(v[--i]);
			free(v);
			rail_store_rec_free(r);
			return -1;
		}
	*tables = v;
	*n = r->ntab;
	rail_store_rec_free(r);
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
		if (rail_store_strv_add(&sv, rail_block_table(r->tab[i])) < 0) {
			rail_store_strv_free(&sv);
			rail_store_rec_free(r);
			return -1;
		}
	rail_store_rec_free(r);
	*names = sv.v;
	*n = sv.n;
	return 0;
}
