/*
 * store_walk.c: the records of an index or a packed file, found by walking
 * /records: external links are records, and so are a packed file's groups
 * that carry "created"; other groups are folders of names.  Below the
 * readers, the index commit and the merge, which all list records so.
 */
#include "store.h"
#include "store_int.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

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
