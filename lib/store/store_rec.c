/*
 * store_rec.c: a record file's content, read and written: the record in
 * memory (its attributes and tables, and the derivation psd -> peaks ->
 * matches -> predictions), one group per table with one dataset per column
 * (freq_hz the psd's dimension scale, long columns chunked and deflated,
 * each table's digest as an attribute), a whole record file made in memory,
 * and reading back with the declared sizes checked before allocating.
 */
#include "store.h"
#include "store_int.h"

#include <sys/stat.h>

#include <stdlib.h>
#include <string.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "digest.h"
#include "psdkeys.h"
#include "sha256.h"

/* ------------------------------------------------------------- records */

void
rail_store_rec_free(struct rec *r)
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

long
rail_store_rec_find(const struct rec *r, const char *table)
{
	size_t i;

	for (i = 0; i < r->ntab; i++)
		if (strcmp(rail_block_table(r->tab[i]), table) == 0)
			return (long)i;
	return -1;
}

/* Take t into r, replacing a table of the same name. */
int
rail_store_rec_set_table(struct rec *r, rail_block *t)
{
	long i = rail_store_rec_find(r, rail_block_table(t));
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
const char *const rail_store_derivation[] = { "psd", "peaks", "matches",
    "predictions", NULL };

long
rail_store_derived_rank(const char *table)
{
	long i;

	for (i = 0; rail_store_derivation[i] != NULL; i++)
		if (strcmp(rail_store_derivation[i], table) == 0)
			return i;
	return -1;
}

/* Drop the tables that were made from the old version of table. */
void
rail_store_rec_drop_derived(struct rec *r, const char *table)
{
	long k = rail_store_derived_rank(table), l;
	size_t i, j = 0;

	if (k < 0)
		return;
	for (i = 0; i < r->ntab; i++) {
		l = rail_store_derived_rank(rail_block_table(r->tab[i]));
		if (l > k)
			rail_block_free(r->tab[i]);
		else
			r->tab[j++] = r->tab[i];
	}
	r->ntab = j;
}

int
rail_store_copy_columns(rail_block *dst, const rail_block *src)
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
struct rec *
rail_store_rec_from_block(const rail_block *b, const char *name,
    const char *canon)
{
	struct rec *r = rail_calloc(1, sizeof *r);
	const char *v;
	char now[32], hex[65];
	size_t i;
	struct stat st;

	if (r == NULL || (r->meta = rail_block_new("record", name)) == NULL)
		goto fail;
	for (i = 0; rail_psd_record_key(i) != NULL; i++) {
		const char *k = rail_psd_record_key(i);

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
	rail_store_utc_now(now);
	if (rail_block_set(r->meta, "created", now) < 0)
		goto fail;
	rail_error_clear();
	return r;
fail:
	rail_store_rec_free(r);
	return NULL;
}

/*
 * A block as a stored table: its metadata without what the record group
 * already says (same key, same value), without "store" (where it was, not
 * what it is) and "created" (the store's own).
 */
rail_block *
rail_store_table_from_block(const rail_block *b, const rail_block *recmeta)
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
	if (rail_store_copy_columns(t, b) < 0)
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
	    rail_store_utf8_valid(s) && !rail_store_has_control(s);
}

int
rail_store_write_table(hid_t loc, const rail_block *t)
{
	const char *tname = rail_block_table(t);
	size_t j, nc = rail_block_ncols(t);
	hsize_t n = rail_block_nrows(t);
	hid_t gcpl = rail_store_gcpl_new(), lcpl = rail_store_lcpl_new(0, ""),
	    g, *ds = NULL;
	struct attrw aw = { -1, -1, -1 };
	long fj = -1;
	int rc = -1;

	if (!valid_h5name(tname)) {
		H5Pclose(gcpl);
		H5Pclose(lcpl);
		return rail_fail("table name '%s' cannot be stored", tname);
	}
	rail_store_gcpl_size(gcpl, rail_block_nmeta(t) + 1, nc);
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
	if (rail_store_attrw_open(&aw) < 0 ||
	    rail_store_attrw_block(&aw, g, t) < 0)
		goto out;
	{
		char hex[65];

		rail_table_digest(t, hex);
		if (rail_store_attrw_string(&aw, g, DIGEST_ATTR, hex) < 0)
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
		if (rail_store_attrw_string(&aw, ds[j], "units",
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
	rail_store_attrw_close(&aw);
	H5Pclose(lcpl);
	H5Gclose(g);
	return rc;
}

int
rail_store_write_rec(hid_t loc, const struct rec *r)
{
	size_t i;

	if (rail_store_attrs_write(loc, r->meta) < 0)
		return -1;
	for (i = 0; i < r->ntab; i++)
		if (rail_store_write_table(loc, r->tab[i]) < 0)
			return -1;
	return 0;
}

int
rail_store_write_rec_file(const char *path, const struct rec *r)
{
	hid_t f = rail_store_h5create(path);
	int rc;

	if (f < 0)
		return rail_fail("cannot create %s", path);
	if ((rc = rail_store_write_rec(f, r)) < 0)
		H5Fclose(f);
	else
		rc = rail_store_h5close_write(f, path);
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
	    rail_store_attrs_read(tg, b) < 0 || rail_store_link_names(tg,
	    &names, 0) < 0)
		goto fail;
	data = rail_calloc(names.n + 1, sizeof *data);
	units = rail_calloc(names.n + 1, sizeof *units);
	lens = rail_calloc(names.n + 1, sizeof *lens);
	if (data == NULL || units == NULL || lens == NULL)
		goto fail;
	for (i = 0; i < names.n; i++) {
		hid_t d, s;
		hssize_t np;

		if (rail_store_object_type(tg, names.v[i]) != H5I_DATASET)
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
		units[i] = rail_store_attr_get(d, "units");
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
	rail_store_strv_free(&names);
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
	v = rail_store_attr_get(tg, DIGEST_ATTR);
	H5Gclose(tg);
	if (v != NULL && (strlen(v) != 64 || strspn(v, "0123456789abcdef") !=
	    64)) {
		free(v);
		v = NULL;
	}
	return v;
}

struct rec *
rail_store_read_rec_only(hid_t g, const char *record, const char *only,
    int digest)
{
	struct rec *r = rail_calloc(1, sizeof *r);
	struct strv names = { 0 };
	char *dg;
	size_t i;

	if (r == NULL || (r->meta = rail_block_new("record", record)) == NULL)
		goto fail;
	if (rail_store_attrs_read(g, r->meta) < 0 || rail_store_link_names(g,
	    &names, 0) < 0)
		goto fail;
	for (i = 0; i < names.n; i++) {
		rail_block *t;

		if (rail_store_object_type(g, names.v[i]) != H5I_GROUP)
			continue;
		if (only != NULL && strcmp(only, names.v[i]) != 0)
			t = rail_block_new(names.v[i], record);
		else if (digest && (dg = table_digest_attr(g,
		    names.v[i])) != NULL) {
			/* The parent's digest, as stored: no column read. */
			t = rail_block_new(names.v[i], record);
			if (t != NULL && rail_block_set(t, DIGEST_ATTR,
			    dg) < 0) {
				rail_block_free(t);
				t = NULL;
			}
			free(dg);
		} else
			t = read_table(g, names.v[i], record);
		if (t == NULL || rail_store_rec_set_table(r, t) < 0)
			goto fail;
	}
	rail_store_strv_free(&names);
	return r;
fail:
	rail_store_strv_free(&names);
	rail_store_rec_free(r);
	return NULL;
}

struct rec *
rail_store_read_rec(hid_t g, const char *record)
{
	return rail_store_read_rec_only(g, record, NULL, 0);
}
