/*
 * store_attr.c: attribute typing.  Stream metadata is text; in the store a
 * value is an HDF5 number when nothing is lost (the vocabulary's numbers,
 * SI-suffixed keys, integers that read back the same), else a scalar
 * variable-length string, UTF-8 when it is (rail-store(5), Layout); and
 * back to text, in creation order.
 */
#include "store.h"
#include "store_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "psdkeys.h"

/* Besides the psd's keys, each of a kind in rail_psd_keys (psdkeys.c),
 * and the record's attributes among them: always numbers (doubles),
 * whatever the digits look like. */
static const char *const dblkeys[] = {
	"band_lo_hz", "band_hi_hz", "min_prominence_db", "df_hz", "tolerance",
	NULL
};
/* Always strings (a file may be called "2024"). */
static const char *const strkeys[] = {
	"interpolation", "created", NULL
};

static int
inlist(const char *const *l, const char *s)
{
	for (; *l != NULL; l++)
		if (strcmp(*l, s) == 0)
			return 1;
	return 0;
}

/* Whether k is a psd key of that kind. */
static int
psdkind(const char *k, rail_key_kind kind)
{
	const rail_psd_key *p = rail_psd_key_find(k);

	return p != NULL && p->kind == kind;
}

/* Doubles by name: the vocabulary's numbers, SI-suffixed keys, parameters. */
static int
dblkey(const char *k)
{
	static const char *const suf[] = { "_hz", "_s", "_m", "_mps", "_db",
	    NULL };
	size_t i, n = strlen(k), m;

	if (inlist(dblkeys, k) || psdkind(k, RAIL_KEY_NUMBER) ||
	    strncmp(k, "param_", 6) == 0)
		return 1;
	for (i = 0; suf[i] != NULL; i++) {
		m = strlen(suf[i]);
		if (n > m && strcmp(k + n - m, suf[i]) == 0)
			return 1;
	}
	return 0;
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

	if (inlist(strkeys, key) || psdkind(key, RAIL_KEY_TEXT))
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
 * What writing attributes needs, made once for a table rather than for each
 * of its attributes: the scalar dataspace and the two string types.
 */
int
rail_store_attrw_open(struct attrw *aw)
{
	aw->space = H5Screate(H5S_SCALAR);
	aw->utf8 = vlen_str(H5T_CSET_UTF8);
	aw->ascii = vlen_str(H5T_CSET_ASCII);
	if (aw->space < 0 || aw->utf8 < 0 || aw->ascii < 0) {
		rail_store_attrw_close(aw);
		return rail_fail("cannot make the attributes' types");
	}
	return 0;
}

void
rail_store_attrw_close(struct attrw *aw)
{
	if (aw->space >= 0)
		H5Sclose(aw->space);
	if (aw->utf8 >= 0)
		H5Tclose(aw->utf8);
	if (aw->ascii >= 0)
		H5Tclose(aw->ascii);
	aw->space = aw->utf8 = aw->ascii = -1;
}

/*
 * A scalar, variable-length string attribute: UTF-8, or, when the value
 * is not UTF-8 (a file name in another encoding), its bytes labelled ASCII
 * rather than mislabelled (rail-store(5), Layout).
 */
int
rail_store_attrw_string(const struct attrw *aw, hid_t loc, const char *key,
    const char *val)
{
	hid_t t = rail_store_utf8_valid(val) ? aw->utf8 : aw->ascii, a;
	int rc = -1;

	a = H5Acreate2(loc, key, t, aw->space, H5P_DEFAULT, H5P_DEFAULT);
	if (a >= 0) {
		rc = H5Awrite(a, t, &val) < 0 ? -1 : 0;
		H5Aclose(a);
	}
	if (rc < 0)
		return rail_fail("cannot write attribute %s", key);
	return 0;
}

int
rail_store_attr_put_string(hid_t loc, const char *key, const char *val)
{
	struct attrw aw;
	int rc;

	if (rail_store_attrw_open(&aw) < 0)
		return -1;
	rc = rail_store_attrw_string(&aw, loc, key, val);
	rail_store_attrw_close(&aw);
	return rc;
}

static int
attr_put(const struct attrw *aw, hid_t loc, const char *key,
    const char *val)
{
	long long ll;
	double d;
	hid_t a;
	int rc = -1, k = value_kind(key, val, &ll, &d);

	if (k == K_STR)
		return rail_store_attrw_string(aw, loc, key, val);
	if (k == K_INT) {
		a = H5Acreate2(loc, key, H5T_STD_I64LE, aw->space, H5P_DEFAULT,
		    H5P_DEFAULT);
		if (a >= 0)
			rc = H5Awrite(a, H5T_NATIVE_LLONG, &ll);
	} else {
		a = H5Acreate2(loc, key, H5T_IEEE_F64LE, aw->space,
		    H5P_DEFAULT, H5P_DEFAULT);
		if (a >= 0)
			rc = H5Awrite(a, H5T_NATIVE_DOUBLE, &d);
	}
	if (a >= 0)
		H5Aclose(a);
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

char *
rail_store_attr_get(hid_t loc, const char *name)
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
int
rail_store_attrs_read(hid_t loc, rail_block *b)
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

int
rail_store_attrw_block(const struct attrw *aw, hid_t loc,
    const rail_block *b)
{
	size_t i;

	for (i = 0; i < rail_block_nmeta(b); i++)
		if (attr_put(aw, loc, rail_block_meta_key(b, i),
		    rail_block_meta_value(b, i)) < 0)
			return -1;
	return 0;
}

int
rail_store_attrs_write(hid_t loc, const rail_block *b)
{
	struct attrw aw;
	int rc;

	if (rail_store_attrw_open(&aw) < 0)
		return -1;
	rc = rail_store_attrw_block(&aw, loc, b);
	rail_store_attrw_close(&aw);
	return rc;
}
