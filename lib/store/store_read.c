/*
 * store_read.c: reading a store: one open index (or packed file) per call,
 * its records found by walking /records (store_walk.c), and the public
 * listing and export functions.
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
