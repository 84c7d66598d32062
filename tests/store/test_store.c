/*
 * The store through its C interface: blocks built in memory go in and come
 * back bit for bit; names, replacement, refusals, merge, pack and check.
 */
#include <sys/stat.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "digest.h"
#include "sha256.h"
#include "store.h"
#include "store_int.h"
#include "../unit.h"

static char tmpdir[] = "/tmp/test_store.XXXXXX";

static char *
path(const char *rel)
{
	static char buf[8][PATH_MAX];
	static int k;

	k = (k + 1) % 8;
	snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, rel);
	return buf[k];
}

static void
touch(const char *p, const char *content)
{
	FILE *f = fopen(p, "w");

	if (f != NULL) {
		fputs(content, f);
		fclose(f);
	}
}

/* A psd block whose values are awkward doubles (subnormal, nan, -0, huge). */
static rail_block *
make_psd(const char *record, const char *source, size_t n, double seed)
{
	rail_block *b = rail_block_new("psd", record);
	size_t i;

	rail_block_set(b, "source", source);
	rail_block_set(b, "channel", "1");
	rail_block_set(b, "fs_hz", "10000");
	rail_block_set(b, "n_samples", "300000");
	rail_block_set(b, "start_s", "0.5");
	rail_block_set(b, "end_s", "29.75");
	rail_block_set(b, "unit", "m s-2");
	rail_block_set(b, "window", "tukey:0.25");
	rail_block_set(b, "nperseg", "2048");
	rail_block_set(b, "noverlap", "1024");
	rail_block_set(b, "nfft", "2048");
	rail_block_set(b, "detrend", "constant");
	rail_block_set(b, "average", "mean");
	rail_block_set(b, "n_segments", "292");
	rail_block_set_double(b, "enbw_hz", 7.32421875 * (1 + 1e-15));
	rail_block_set_double(b, "dof", 0.1 * 5493);
	rail_block_set(b, "speed", "60km/h");
	rail_block_set(b, "note", "0.1");
	rail_block_set(b, "label", "007");
	rail_block_set(b, "comment", "Strecke Köln–Bonn");
	rail_block_set_double(b, "speed_mps", 60 / 3.6);
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "psd", "m2 s-4 Hz-1");
	rail_block_add_column(b, "psd_lo", "m2 s-4 Hz-1");
	rail_block_add_column(b, "psd_hi", "m2 s-4 Hz-1");
	for (i = 0; i < n; i++) {
		double f = (double)i * 10000.0 / 2048.0, p = seed / (1 + f * f);
		double row[4] = { f, p, p * 0.3, p * 3.1 };

		if (i == 1)
			row[1] = 4.9406564584124654e-324;
		if (i == 2)
			row[2] = NAN;
		if (i == 3)
			row[3] = -0.0;
		if (i == 4)
			row[3] = 1.7976931348623157e308;
		rail_block_append_row(b, row);
	}
	return b;
}

static rail_block *
make_peaks(const char *record, const char *source, size_t n)
{
	rail_block *b = rail_block_new("peaks", record);
	size_t i;

	rail_block_set(b, "source", source);
	rail_block_set(b, "channel", "1");
	rail_block_set(b, "band_lo_hz", "400");
	rail_block_set(b, "n_peaks", "3");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "bin", "1");
	rail_block_add_column(b, "level_db", "dB");
	for (i = 0; i < n; i++) {
		double row[3] = { 400 + 33.3 * (double)i, (double)(80 + i),
		    -3.25 * (double)i };

		rail_block_append_row(b, row);
	}
	return b;
}

static int
same_bits(const rail_block *a, const rail_block *b)
{
	size_t j, n = rail_block_nrows(a);

	if (rail_block_ncols(a) != rail_block_ncols(b) ||
	    n != rail_block_nrows(b))
		return 0;
	for (j = 0; j < rail_block_ncols(a); j++) {
		if (strcmp(rail_block_column_name(a, j),
		    rail_block_column_name(b, j)) != 0 ||
		    strcmp(rail_block_column_unit(a, j),
		    rail_block_column_unit(b, j)) != 0)
			return 0;
		if (n && memcmp(rail_block_column(a, j),
		    rail_block_column(b, j), n * sizeof(double)) != 0)
			return 0;
	}
	return 1;
}

/* Every metadata entry of a is in b with the same text or the same double. */
static int
meta_kept(const rail_block *a, const rail_block *b, const char **bad)
{
	size_t i;

	for (i = 0; i < rail_block_nmeta(a); i++) {
		const char *k = rail_block_meta_key(a, i);
		const char *va = rail_block_meta_value(a, i);
		const char *vb = rail_block_get(b, k);
		double x, y;

		if (strcmp(k, "store") == 0)
			continue;
		*bad = k;
		if (vb == NULL)
			return 0;
		if (strcmp(va, vb) == 0)
			continue;
		if (rail_parse_double(va, &x) < 0 ||
		    rail_parse_double(vb, &y) < 0 || memcmp(&x, &y, sizeof x))
			return 0;
	}
	return 1;
}

static size_t
nrecords(const char *store)
{
	char **v;
	size_t n, i;

	if (rail_store_records(store, &v, &n) < 0)
		return (size_t)-1;
	for (i = 0; i < n; i++)
		free(v[i]);
	free(v);
	return n;
}

static int
has_table(const char *store, const char *rec, const char *table)
{
	char **v;
	size_t n, i;
	int has = 0;

	if (rail_store_tables(store, rec, &v, &n) < 0)
		return -1;
	for (i = 0; i < n; i++) {
		has |= strcmp(v[i], table) == 0;
		free(v[i]);
	}
	free(v);
	return has;
}

static void
report_count(void *arg, const char *rec, const char *msg, int bad)
{
	(void)rec;
	(void)msg;
	if (bad)
		(*(int *)arg)++;
}

static char *
slurp(const char *p, size_t *n)
{
	FILE *f = fopen(p, "rb");
	char *buf;

	if (f == NULL)
		return NULL;
	fseek(f, 0, SEEK_END);
	*n = (size_t)ftell(f);
	rewind(f);
	buf = malloc(*n + 1);
	if (buf != NULL && fread(buf, 1, *n, f) != *n) {
		free(buf);
		buf = NULL;
	}
	fclose(f);
	return buf;
}

static void
warn_count(void *arg, const char *rec, const char *msg)
{
	(void)rec;
	if (strstr(msg, "same source_sha256") != NULL)
		(*(int *)arg)++;
}

/* put_record of a fresh block for source, or -1; the name in name. */
static int
put_src(const char *store, const char *source, const char *sha, char *name,
    size_t namesz)
{
	rail_block *b = make_psd("x/ch1", source, 9, 1.0);
	int rc;

	if (sha != NULL)
		rail_block_set(b, "source_sha256", sha);
	rc = rail_store_put_record(store, b, name, namesz);
	rail_block_free(b);
	return rc;
}

static void
report_notes(void *arg, const char *rec, const char *msg, int bad)
{
	(void)rec;
	(void)msg;
	if (!bad)
		(*(int *)arg)++;
}

/* The check's message for a damaged record: why, without the names. */
static char check_msg[1024];

static void
report_msg(void *arg, const char *rec, const char *msg, int bad)
{
	(void)arg;
	(void)rec;
	if (bad)
		snprintf(check_msg, sizeof check_msg, "%s", msg);
}

/* The character set of a string attribute of a record's group, or -1. */
static int
attr_cset(const char *store, const char *record, const char *attr)
{
	char p[PATH_MAX];
	hid_t f, a, t;
	int cs = -1;

	snprintf(p, sizeof p, "records/%s", record);
	if ((f = H5Fopen(store, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0)
		return -1;
	if ((a = H5Aopen_by_name(f, p, attr, H5P_DEFAULT, H5P_DEFAULT)) >= 0) {
		t = H5Aget_type(a);
		if (H5Tget_class(t) == H5T_STRING)
			cs = (int)H5Tget_cset(t);
		H5Tclose(t);
		H5Aclose(a);
	}
	H5Fclose(f);
	return cs;
}

/* The name put_src gives the file rel (created), or "" on failure. */
static const char *
name_of(const char *store, const char *rel)
{
	static char name[512];

	touch(path(rel), rel);
	if (put_src(store, path(rel), NULL, name, sizeof name) < 0)
		snprintf(name, sizeof name, "(%s)", rail_error());
	return name;
}

/* Findings of the acceptance review (store_integrity.py has the CLI side). */
static void
review(void)
{
	char name[256], *st = strdup(path("rv.h5")), *src;
	rail_block *psd, *pk, *mt, *b;
	const char *v;
	int n;
	double row[1] = { 600 };

	/* New peaks drop the matches made from the old ones. */
	touch(path("rv.wav"), "review recording");
	src = path("rv.wav");
	psd = make_psd("x/ch1", src, 9, 1.0);
	pk = make_peaks("x/ch1", src, 3);
	mt = rail_block_new("matches", "x/ch1");
	rail_block_set(mt, "source", src);
	rail_block_set(mt, "channel", "1");
	rail_block_add_column(mt, "freq_hz", "Hz");
	rail_block_append_row(mt, row);
	b = rail_block_new("notes", "x/ch1");
	rail_block_set(b, "source", src);
	rail_block_set(b, "channel", "1");
	rail_block_add_column(b, "x", "1");
	rail_block_append_row(b, row);
	CHECK(rail_store_put_record(st, psd, name, sizeof name) == 0 &&
	    rail_store_put_table(st, pk) == 0 &&
	    rail_store_put_table(st, mt) == 0 &&
	    rail_store_put_table(st, b) == 0 &&
	    has_table(st, "rv/ch1", "matches") == 1,
	    "psd, peaks, matches and notes stored (%s)", rail_error());
	CHECK(rail_store_put_table(st, pk) == 0 &&
	    has_table(st, "rv/ch1", "matches") == 0 &&
	    has_table(st, "rv/ch1", "peaks") == 1 &&
	    has_table(st, "rv/ch1", "psd") == 1,
	    "new peaks drop the matches, keep the psd");
	CHECK(has_table(st, "rv/ch1", "notes") == 1,
	    "a table outside psd -> peaks -> matches is kept");
	CHECK(rail_store_put_table(st, mt) == 0 &&
	    rail_store_put_table(st, mt) == 0 &&
	    has_table(st, "rv/ch1", "peaks") == 1,
	    "new matches keep the peaks");
	rail_block_set_table(psd, "psd");
	CHECK(rail_store_put_table(st, psd) == 0 &&
	    has_table(st, "rv/ch1", "peaks") == 0 &&
	    has_table(st, "rv/ch1", "matches") == 0,
	    "a psd through put_table drops peaks and matches");
	rail_block_free(pk);
	rail_block_free(mt);
	rail_block_free(b);

	/* Names: bytes that are not UTF-8 as %XX, UTF-8 kept as it is. */
	v = name_of(st, "mesure_\xe9t\xe9.wav");
	CHECK(strcmp(v, "mesure_%E9t%E9/ch1") == 0, "Latin-1 name: %s", v);
	CHECK(attr_cset(st, "mesure_%E9t%E9/ch1", "source") ==
	    H5T_CSET_ASCII && attr_cset(st, "mesure_%E9t%E9/ch1",
	    "source_path") == H5T_CSET_ASCII,
	    "its source and source_path: ASCII, not UTF-8");
	CHECK(attr_cset(st, "mesure_%E9t%E9/ch1", "created") ==
	    H5T_CSET_UTF8, "its created: UTF-8");
	b = rail_store_get(st, "mesure_%E9t%E9/ch1", "psd");
	v = b ? rail_block_get(b, "source") : NULL;
	CHECK(v != NULL && strcmp(v, path("mesure_\xe9t\xe9.wav")) == 0,
	    "the source's bytes come back");
	rail_block_free(b);
	v = name_of(st, "mesure_\xc3\xa9t\xc3\xa9.wav");
	CHECK(strcmp(v, "mesure_\xc3\xa9t\xc3\xa9/ch1") == 0 &&
	    attr_cset(st, v, "source") == H5T_CSET_UTF8,
	    "UTF-8 name kept, source UTF-8: %s", v);
	v = name_of(st, "train\xf0\x9f\x9a\x86.wav");
	CHECK(strcmp(v, "train\xf0\x9f\x9a\x86/ch1") == 0,
	    "4-byte UTF-8 kept: %s", v);
	v = name_of(st, "over\xc0\xaf.wav");
	CHECK(strcmp(v, "over%C0%AF/ch1") == 0, "overlong form: %s", v);
	v = name_of(st, "sur\xed\xa0\x80.wav");
	CHECK(strcmp(v, "sur%ED%A0%80/ch1") == 0, "surrogate: %s", v);
	v = name_of(st, "cut\xe2\x82");
	CHECK(strcmp(v, "cut%E2%82/ch1") == 0, "cut sequence: %s", v);
	v = name_of(st, "big\xf4\x90\x80\x80.wav");
	CHECK(strcmp(v, "big%F4%90%80%80/ch1") == 0, "above U+10FFFF: %s",
	    v);
	v = name_of(st, "tab\there.wav");
	CHECK(strcmp(v, "tab%09here/ch1") == 0, "a tab: %s", v);
	v = name_of(st, "del\x7f.wav");
	CHECK(strcmp(v, "del%7F/ch1") == 0, "DEL: %s", v);

	/* Names kept from a stream, and table names: UTF-8, no controls. */
	b = rail_block_new("summary", "camp\taign");
	rail_block_add_column(b, "x", "1");
	rail_block_append_row(b, row);
	CHECK(rail_store_put_table(st, b) < 0 &&
	    strstr(rail_error(), "control") != NULL,
	    "no-source name with a tab refused: %s", rail_error());
	rail_block_set_record(b, "camp\xe9");
	CHECK(rail_store_put_table(st, b) < 0 &&
	    strstr(rail_error(), "UTF-8") != NULL,
	    "no-source name not UTF-8 refused: %s", rail_error());
	rail_block_set_record(b, "camp\xc3\xa9");
	CHECK(rail_store_put_table(st, b) == 0 &&
	    has_table(st, "camp\xc3\xa9", "summary") == 1,
	    "no-source UTF-8 name stored (%s)", rail_error());
	rail_block_set_table(b, "sum\xe9");
	CHECK(rail_store_put_table(st, b) < 0 &&
	    strstr(rail_error(), "table") != NULL,
	    "table name not UTF-8 refused: %s", rail_error());
	rail_block_free(b);

	/* ls fields. */
	src = rail_store_field("a\tb\n%\xe9\xc3\xa9", 0);
	CHECK(src != NULL && strcmp(src, "a%09b%0A%25%E9\xc3\xa9") == 0,
	    "field: %s", src);
	free(src);
	src = rail_store_field("a%25\tb\xc3\xa9", 1);
	CHECK(src != NULL && strcmp(src, "a%25%09b\xc3\xa9") == 0,
	    "name field: %s", src);
	free(src);

	/* Check: the file of a damaged record is never a stray. */
	n = 0;
	CHECK(rail_store_check(st, report_notes, &n) == 0 && n == 0,
	    "check: sound, no notes");
	truncate(path("rv.h5.d/rv/ch1.h5"), 100);
	check_msg[0] = '\0';
	CHECK(rail_store_check(st, report_notes, &n) == 1 && n == 0,
	    "check of a truncated record file: damaged, no note (%d)", n);
	rail_store_check(st, report_msg, NULL);
	CHECK(strncmp(check_msg, "cannot open ", 12) == 0 &&
	    strstr(check_msg, "damaged") != NULL &&
	    strstr(check_msg, "record") == NULL,
	    "its message, without store or record name: %s", check_msg);
	unlink(path("rv.h5.d/rv/ch1.h5"));
	n = 0;
	CHECK(rail_store_check(st, report_notes, &n) == 1 && n == 0,
	    "check of a missing record file: damaged, no note");
	rail_store_check(st, report_msg, NULL);
	CHECK(strstr(check_msg, strerror(ENOENT)) != NULL,
	    "its message says why: %s", check_msg);
	CHECK(rail_store_get(st, "rv/ch1", "psd") == NULL &&
	    strncmp(rail_error(), st, strlen(st)) == 0 &&
	    strstr(rail_error(), ": record rv/ch1: cannot open ") != NULL,
	    "get names the store and the record once: %s", rail_error());
	touch(path("rv.h5.d/stray.h5"), "x");
	n = 0;
	CHECK(rail_store_check(st, report_notes, &n) == 1 && n == 1,
	    "a real stray is a note");
	rail_block_free(psd);
	free(st);
}

/* A small table of one column, for a record made from source. */
static rail_block *
small_table(const char *table, const char *record, const char *source,
    double v)
{
	rail_block *b = rail_block_new(table, record);
	double row[1];

	row[0] = v;
	rail_block_set(b, "source", source);
	rail_block_set(b, "channel", "1");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_append_row(b, row);
	return b;
}

/* The digest stored with a table (its table_sha256 attribute). */
static int
stored_digest(const char *store, const char *rec, const char *table,
    char hex[65])
{
	rail_block *b = rail_store_get(store, rec, table);

	if (b == NULL)
		return -1;
	rail_table_digest(b, hex);
	rail_block_free(b);
	return 0;
}

/* Matches and their predictions stored in one step (railmatch): both or
 * neither. */
static void
pairs(void)
{
	char name[256], hex[65], got[65], *st = strdup(path("pair.h5"));
	rail_block *psd, *pk, *mt, *pr, *b;
	const char *src = path("pair.wav");

	touch(src, "pair recording");
	psd = make_psd("p/ch1", src, 9, 2.0);
	pk = make_peaks("p/ch1", src, 3);
	mt = small_table("matches", "p/ch1", src, 661.5);
	pr = small_table("predictions", "p/ch1", src, 666.25);
	CHECK(rail_store_put_record(st, psd, name, sizeof name) == 0 &&
	    rail_store_put_table(st, pk) == 0, "psd and peaks stored (%s)",
	    rail_error());
	rail_table_digest(mt, hex);
	rail_block_set(pr, "matches_sha256", "0123");
	CHECK(rail_store_put_pair(st, mt, pr) < 0 &&
	    strstr(rail_error(), "not made from these matches") != NULL,
	    "predictions of other matches refused: %s", rail_error());
	CHECK(has_table(st, "pair/ch1", "matches") == 0 &&
	    has_table(st, "pair/ch1", "predictions") == 0,
	    "and neither table stored");
	CHECK(rail_store_put_pair(st, pk, pr) < 0 &&
	    has_table(st, "pair/ch1", "predictions") == 0,
	    "predictions are not made from peaks: refused (%s)", rail_error());
	rail_block_set(pr, "matches_sha256", hex);
	CHECK(rail_store_put_pair(st, mt, pr) == 0,
	    "matches and predictions in one step (%s)", rail_error());
	CHECK(strcmp(rail_block_record(mt), "pair/ch1") == 0 &&
	    strcmp(rail_block_record(pr), "pair/ch1") == 0,
	    "both take the record's name in the store: %s, %s",
	    rail_block_record(mt), rail_block_record(pr));
	b = rail_store_get(st, "pair/ch1", "predictions");
	CHECK(b != NULL && same_bits(pr, b) && rail_block_get(b,
	    "matches_sha256") != NULL && stored_digest(st, "pair/ch1",
	    "matches", got) == 0 && strcmp(got, rail_block_get(b,
	    "matches_sha256")) == 0,
	    "the predictions come back, naming the stored matches' digest");
	rail_block_free(b);
	CHECK(has_table(st, "pair/ch1", "peaks") == 1 &&
	    has_table(st, "pair/ch1", "psd") == 1, "psd and peaks kept");
	/* Again, replacing both (the record is rewritten, not appended). */
	rail_block_free(mt);
	rail_block_free(pr);
	mt = small_table("matches", "p/ch1", src, 700.0);
	pr = small_table("predictions", "p/ch1", src, 705.0);
	rail_table_digest(mt, hex);
	rail_block_set(pr, "matches_sha256", hex);
	CHECK(rail_store_put_pair(st, mt, pr) == 0 &&
	    stored_digest(st, "pair/ch1", "matches", got) == 0 &&
	    strcmp(got, hex) == 0, "a second pair replaces the matches (%s)",
	    rail_error());
	b = rail_store_get(st, "pair/ch1", "predictions");
	CHECK(b != NULL && same_bits(pr, b), "and the predictions");
	rail_block_free(b);
	/* From a stream that names the store: the matches' parent checked. */
	rail_block_set(mt, "peaks_sha256", "fedc");
	CHECK(rail_store_add_pair(st, mt, pr) < 0 &&
	    strstr(rail_error(), "not the one these matches were made from") !=
	    NULL, "add_pair checks the matches' peaks: %s", rail_error());
	rail_block_free(psd);
	rail_block_free(pk);
	rail_block_free(mt);
	rail_block_free(pr);
	free(st);
}

int
main(void)
{
	char name[256], name2[256], real[PATH_MAX], hex[65], want[PATH_MAX + 16];
	char *st, *before, *after, **names;
	rail_block *psd, *got, *pk;
	size_t n1, n2, added, skipped;
	const char *bad = "";
	int nbad, nwarn;
	struct stat sb;

	if (mkdtemp(tmpdir) == NULL)
		return 1;
	/* The superblock's sum (rail_store_h5close_write): lookup3's published
	 * answers (B. Jenkins, lookup3.c, 2006). */
	CHECK(rail_store_lookup3((const unsigned char *)"", 0) == 0xdeadbeefu &&
	    rail_store_lookup3((const unsigned char *)
	    "Four score and seven years ago", 30) == 0x17770551u,
	    "lookup3: the published answers");
	pairs();
	mkdir(path("a"), 0777);
	mkdir(path("b"), 0777);
	mkdir(path("c"), 0777);
	mkdir(path("sub"), 0777);
	mkdir(path("a/run07"), 0777);
	touch(path("a/run07.wav"), "first recording");
	touch(path("b/run07.wav"), "second recording");
	touch(path("c/run07.wav"), "first recording");	/* a copy of a's */
	touch(path("a/run07.flac"), "third recording");
	touch(path("a/run07/ch1.wav"), "fourth recording");
	touch(path("a/ch3.wav"), "fifth recording");
	touch(path("a/50%.x.wav"), "sixth recording");
	st = strdup(path("s.h5"));

	/* A record goes in and comes back bit for bit. */
	psd = make_psd("run07/ch1", path("a/run07.wav"), 1025, 3.0);
	CHECK(rail_store_put_record(st, psd, name, sizeof name) == 0,
	    "put_record into a new store (%s)", rail_error());
	CHECK(strcmp(name, "a/run07/ch1") == 0,
	    "name: path from the store's folder, no extension, channel: %s",
	    name);
	got = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL, "get psd (%s)", rail_error());
	if (got != NULL) {
		CHECK(same_bits(psd, got), "psd columns, units, bits equal");
		CHECK(meta_kept(psd, got, &bad), "every metadata kept (%s)",
		    bad);
		CHECK(strcmp(rail_block_get(got, "label"), "007") == 0,
		    "'007' stays text");
		CHECK(rail_block_get(got, "created") != NULL &&
		    strlen(rail_block_get(got, "created")) == 20,
		    "created is UTC ISO 8601");
		CHECK(rail_block_get(got, "source_sha256") != NULL,
		    "source_sha256 computed from the file");
		rail_sha256_file(path("a/run07.wav"), hex);
		CHECK(strcmp(rail_block_get(got, "source_sha256"), hex) == 0,
		    "source_sha256 is the file's");
		CHECK(strcmp(rail_block_table(got), "psd") == 0 &&
		    strcmp(rail_block_record(got), "a/run07/ch1") == 0,
		    "table and record of the export");
	}
	rail_block_free(got);

	/* A derived table joins the record (named by its source, not by the
	 * name in its stream); a re-run of psd drops it. */
	pk = make_peaks("run07/ch1", path("a/run07.wav"), 3);
	CHECK(rail_store_put_table(st, pk) == 0, "put_table peaks (%s)",
	    rail_error());
	got = rail_store_get(st, "a/run07/ch1", "peaks");
	CHECK(got != NULL && same_bits(pk, got), "peaks back bit for bit");
	CHECK(got != NULL && meta_kept(pk, got, &bad), "peaks metadata (%s)",
	    bad);
	rail_block_free(got);
	CHECK(nrecords(st) == 1, "the table went to its source's record");
	CHECK(has_table(st, "a/run07/ch1", "psd") == 1,
	    "psd kept by put_table");
	CHECK(rail_store_put_record(st, psd, name, sizeof name) == 0 &&
	    strcmp(name, "a/run07/ch1") == 0, "same source: same name");
	CHECK(nrecords(st) == 1, "re-run replaces: one record");
	CHECK(has_table(st, "a/run07/ch1", "peaks") == 0,
	    "re-run drops the old derived tables");
	rail_block_free(pk);

	/* Same file name in another folder: another record, by construction;
	 * names do not depend on the order nor on the store's contents. */
	rail_block_free(psd);
	psd = make_psd("run07/ch1", path("b/run07.wav"), 1025, 5.0);
	CHECK(rail_store_put_record(st, psd, name, sizeof name) == 0 &&
	    strcmp(name, "b/run07/ch1") == 0, "second source: %s (%s)", name,
	    rail_error());
	CHECK(nrecords(st) == 2, "two records");
	CHECK(rail_store_put_record(st, psd, name2, sizeof name2) == 0 &&
	    strcmp(name, name2) == 0 && nrecords(st) == 2,
	    "second source again: same name, replaced");
	got = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL && rail_block_value(got, 0, 1) == 3.0,
	    "first source's record untouched");
	rail_block_free(got);
	CHECK(rail_store_put_record(path("s2.h5"), psd, name2, sizeof name2)
	    == 0 && strcmp(name2, "b/run07/ch1") == 0,
	    "b first into another store: the same name %s", name2);
	CHECK(put_src(path("s2.h5"), path("a/run07.wav"), NULL, name2,
	    sizeof name2) == 0 && strcmp(name2, "a/run07/ch1") == 0,
	    "then a: the same name %s", name2);
	CHECK(put_src(path("s3.h5"), path("b/../a/./run07.wav"), NULL, name2,
	    sizeof name2) == 0 && strcmp(name2, "a/run07/ch1") == 0,
	    "the canonical path decides: %s", name2);

	/* Two sources whose names would be the same: refused, not mixed. */
	CHECK(put_src(st, path("a/run07.flac"), NULL, name2, sizeof name2) < 0
	    && strstr(rail_error(), "another source") != NULL &&
	    strstr(rail_error(), "a/run07/ch1") != NULL,
	    "another extension, same name: refused: %s", rail_error());
	got = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL && rail_block_value(got, 0, 1) == 3.0,
	    "and the record is untouched");
	rail_block_free(got);
	/* A folder or file named like a channel group is escaped, so that no
	 * name begins with another record's. */
	CHECK(put_src(st, path("a/run07/ch1.wav"), NULL, name2, sizeof name2)
	    == 0 && strcmp(name2, "a/run07/%63h1/ch1") == 0,
	    "a/run07/ch1.wav: %s (%s)", name2, rail_error());
	CHECK(put_src(st, path("a/ch3.wav"), NULL, name2, sizeof name2) == 0
	    && strcmp(name2, "a/%63h3/ch1") == 0, "a/ch3.wav: %s", name2);
	CHECK(put_src(st, path("a/50%.x.wav"), NULL, name2, sizeof name2) == 0
	    && strcmp(name2, "a/50%25.x/ch1") == 0, "a/50%%.x.wav: %s", name2);
	CHECK(stat(path("s.h5.d/a/50%2525.x/ch1.h5"), &sb) == 0,
	    "its file name escaped again");
	nbad = 0;
	CHECK(rail_store_check(st, report_count, &nbad) == 0 && nbad == 0,
	    "the store is sound");
	CHECK(nrecords(st) == 5, "five records");
	/* A block without a source keeps its name; inside a record: refused. */
	pk = make_peaks("a/run07", "", 1);
	rail_block_set(pk, "source", "");
	CHECK(rail_store_put_table(st, pk) < 0 &&
	    strstr(rail_error(), "inside") != NULL,
	    "a name holding records refused: %s", rail_error());
	rail_block_set_record(pk, "campaign");
	CHECK(rail_store_put_table(st, pk) == 0 &&
	    has_table(st, "campaign", "peaks") == 1,
	    "a sourceless block keeps its name (%s)", rail_error());
	rail_block_free(pk);

	/* A source outside the store's folder: its absolute path. */
	realpath(path("a"), real);
	snprintf(want, sizeof want, "%s/run07/ch1", real + 1);
	CHECK(put_src(path("sub/t.h5"), path("a/run07.wav"), NULL, name2,
	    sizeof name2) == 0 && strcmp(name2, want) == 0 &&
	    strstr(name2, "..") == NULL, "outside the store's folder: %s",
	    name2);
	CHECK(put_src(path("sub/t.h5"), path("a/run07.wav"), NULL, name,
	    sizeof name) == 0 && strcmp(name, name2) == 0 &&
	    nrecords(path("sub/t.h5")) == 1, "and again: replaced");

	/* A store moved with its recordings: the same names, replaced. */
	mkdir(path("m"), 0777);
	touch(path("m/x.wav"), "moved recording");
	CHECK(put_src(path("m/s.h5"), path("m/x.wav"), NULL, name2,
	    sizeof name2) == 0 && strcmp(name2, "x/ch1") == 0,
	    "a source in the store's folder: %s", name2);
	rename(path("m"), path("m2"));
	touch(path("m2/x.wav"), "moved recording, changed");
	CHECK(put_src(path("m2/s.h5"), path("m2/x.wav"), NULL, name2,
	    sizeof name2) == 0 && strcmp(name2, "x/ch1") == 0 &&
	    nrecords(path("m2/s.h5")) == 1, "after the move: replaced (%s)",
	    rail_error());

	/* Standard input: named by its content. */
	CHECK(put_src(st, "-", NULL, name2, sizeof name2) < 0 &&
	    strstr(rail_error(), "source_sha256") != NULL,
	    "stdin without a hash refused: %s", rail_error());
	CHECK(put_src(st, "-", "0123456789abcdef0123456789abcdef0123456789abc"
	    "def0123456789abcdef", name2, sizeof name2) == 0 &&
	    strcmp(name2, "stdin-01234567/ch1") == 0, "stdin: %s (%s)", name2,
	    rail_error());
	CHECK(put_src(st, "-", "0123456789abcdef0123456789abcdef0123456789abc"
	    "def0123456789abcdef", name2, sizeof name2) == 0 &&
	    nrecords(st) == 7, "the same content again: replaced");
	CHECK(put_src(st, "-", "fedcba9876543210fedcba9876543210fedcba9876543"
	    "210fedcba9876543210", name2, sizeof name2) == 0 &&
	    strcmp(name2, "stdin-fedcba98/ch1") == 0 && nrecords(st) == 8,
	    "other content: another record, %s", name2);

	/* A table whose record is absent creates it from its metadata. */
	pk = make_peaks("lone/ch2", path("a/lone.wav"), 0);
	rail_block_set(pk, "channel", "2");
	CHECK(rail_store_put_table(st, pk) == 0, "put_table on a new record");
	got = rail_store_get(st, "a/lone/ch2", NULL);
	CHECK(got != NULL && strcmp(rail_block_get(got, "channel"), "2") == 0,
	    "record made from the table's metadata");
	rail_block_free(got);
	got = rail_store_get(st, "a/lone/ch2", "peaks");
	CHECK(got != NULL && rail_block_nrows(got) == 0 &&
	    rail_block_ncols(got) == 3, "a table with no rows round trips");
	rail_block_free(got);
	rail_block_free(pk);

	/* Bad names, missing things. */
	rail_block_set_record(psd, "a//b");
	CHECK(rail_store_put_record(st, psd, name, sizeof name) < 0,
	    "empty component refused: %s", rail_error());
	rail_block_set_record(psd, "../x");
	CHECK(rail_store_put_record(st, psd, name, sizeof name) < 0,
	    "'..' refused: %s", rail_error());
	rail_block_set_record(psd, "run07/ch1");
	CHECK(rail_store_get(st, "nope/ch1", "psd") == NULL &&
	    strstr(rail_error(), "nope/ch1") != NULL, "missing record: %s",
	    rail_error());
	CHECK(rail_store_get(st, "a/run07/ch1", "matches") == NULL &&
	    strstr(rail_error(), "matches") != NULL, "missing table: %s",
	    rail_error());

	/* Not a store: refused and left byte for byte. */
	touch(path("notes.h5"), "not hdf5 at all\n");
	before = slurp(path("notes.h5"), &n1);
	CHECK(rail_store_put_record(path("notes.h5"), psd, name, sizeof name)
	    < 0 && strstr(rail_error(), "notes.h5") != NULL,
	    "non-HDF5 refused: %s", rail_error());
	after = slurp(path("notes.h5"), &n2);
	CHECK(before && after && n1 == n2 && memcmp(before, after, n1) == 0,
	    "non-HDF5 file untouched");
	CHECK(stat(path("notes.h5.d"), &sb) < 0 && errno == ENOENT,
	    "nothing created next to it");
	free(before);
	free(after);
	{
		hid_t f;

		H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
		f = H5Fcreate(path("other.h5"), H5F_ACC_TRUNC, H5P_DEFAULT,
		    H5P_DEFAULT);
		H5Fclose(f);
	}
	before = slurp(path("other.h5"), &n1);
	CHECK(rail_store_put_table(path("other.h5"), psd) < 0 &&
	    strstr(rail_error(), "not a railtools store") != NULL,
	    "HDF5 without conventions refused: %s", rail_error());
	after = slurp(path("other.h5"), &n2);
	CHECK(before && after && n1 == n2 && memcmp(before, after, n1) == 0,
	    "foreign HDF5 file untouched");
	free(before);
	free(after);
	CHECK(rail_store_put_record(path("notes.h5/s.h5"), psd, name,
	    sizeof name) < 0 && strstr(rail_error(), "notes.h5") != NULL,
	    "unwritable path: %s", rail_error());
	CHECK(rail_store_records(path("absent.h5"), &names, &n1) < 0
	    && strstr(rail_error(), "absent.h5") != NULL,
	    "reading an absent store: %s", rail_error());

	/* Merge: shards combine, a repeat adds nothing, conflicts refused. */
	n1 = nrecords(st);
	CHECK(n1 == 9, "nine records in the store");
	CHECK(rail_store_merge(path("all.h5"), st, &added, &skipped, NULL,
	    NULL) == 0 && added == n1 && skipped == 0,
	    "merge into a new store (%s) %zu %zu", rail_error(), added,
	    skipped);
	CHECK(rail_store_merge(path("all.h5"), st, &added, &skipped, NULL,
	    NULL) == 0 && added == 0 && skipped == n1,
	    "merge again: idempotent");
	got = rail_store_get(path("all.h5"), "a/run07/ch1", "psd");
	pk = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL && pk != NULL && same_bits(pk, got) &&
	    meta_kept(pk, got, &bad), "merged record equal to the shard's");
	rail_block_free(got);
	rail_block_free(pk);
	rail_block_set(psd, "nperseg", "4096");
	CHECK(rail_store_put_record(path("shard2.h5"), psd, name, sizeof name)
	    == 0, "a shard with other parameters");
	CHECK(rail_store_merge(path("all.h5"), path("shard2.h5"), &added,
	    &skipped, NULL, NULL) < 0 &&
	    strstr(rail_error(), "conflict") != NULL &&
	    strstr(rail_error(), "b/run07/ch1") != NULL,
	    "conflicting record refused: %s", rail_error());
	CHECK(nrecords(path("all.h5")) == n1, "refused merge changed nothing");
	rail_block_set(psd, "nperseg", "2048");
	/* Two shards that stored a and b in opposite orders: two records. */
	CHECK(put_src(path("o3.h5"), path("a/run07.wav"), NULL, name,
	    sizeof name) == 0 && put_src(path("o3.h5"), path("b/run07.wav"),
	    NULL, name, sizeof name) == 0 && put_src(path("o4.h5"),
	    path("b/run07.wav"), NULL, name, sizeof name) == 0 &&
	    put_src(path("o4.h5"), path("a/run07.wav"), NULL, name,
	    sizeof name) == 0, "two shards, two orders");
	nwarn = 0;
	CHECK(rail_store_merge(path("m.h5"), path("o3.h5"), &added, &skipped,
	    warn_count, &nwarn) == 0 && added == 2 && skipped == 0,
	    "first shard: 2 added (%zu %zu)", added, skipped);
	CHECK(rail_store_merge(path("m.h5"), path("o4.h5"), &added, &skipped,
	    warn_count, &nwarn) == 0 && added == 0 && skipped == 2,
	    "second shard: 2 already there (%zu %zu)", added, skipped);
	CHECK(nrecords(path("m.h5")) == 2 && nwarn == 0,
	    "exactly two records, no warning");
	/* The same recording under two paths: merged, with a warning. */
	CHECK(put_src(path("o5.h5"), path("c/run07.wav"), NULL, name,
	    sizeof name) == 0 && strcmp(name, "c/run07/ch1") == 0,
	    "a copy of a/run07.wav in c/");
	CHECK(rail_store_merge(path("m.h5"), path("o5.h5"), &added, &skipped,
	    warn_count, &nwarn) == 0 && added == 1 && nwarn == 1 &&
	    nrecords(path("m.h5")) == 3, "merged, and one warning (%d)",
	    nwarn);
	/* A shard's name inside a record of the survey: refused. */
	pk = make_peaks("a/run07/ch1/x", "", 1);
	rail_block_set(pk, "source", "");
	CHECK(rail_store_put_table(path("o6.h5"), pk) == 0 &&
	    rail_store_merge(path("m.h5"), path("o6.h5"), &added, &skipped,
	    NULL, NULL) < 0 && strstr(rail_error(), "inside") != NULL &&
	    nrecords(path("m.h5")) == 3, "nested name refused: %s",
	    rail_error());
	rail_block_free(pk);

	/* Pack: one self-contained file, readable, read-only. */
	CHECK(rail_store_pack(st, path("packed.h5")) == 0, "pack (%s)",
	    rail_error());
	CHECK(nrecords(path("packed.h5")) == n1, "packed file lists them all");
	got = rail_store_get(path("packed.h5"), "a/run07/ch1", "psd");
	pk = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL && pk != NULL && same_bits(pk, got) &&
	    meta_kept(pk, got, &bad), "packed psd equal to the store's");
	rail_block_free(got);
	rail_block_free(pk);
	CHECK(rail_store_put_record(path("packed.h5"), psd, name, sizeof name)
	    < 0 && strstr(rail_error(), "read-only") != NULL,
	    "packed store refuses writes: %s", rail_error());
	CHECK(rail_store_pack(st, path("packed.h5")) < 0,
	    "pack never overwrites");
	CHECK(rail_store_merge(path("frompack.h5"), path("packed.h5"), &added,
	    &skipped, NULL, NULL) == 0 && added == n1,
	    "merge from a packed store");

	/* Check: a good store is clean; a damaged record file is found. */
	nbad = 0;
	CHECK(rail_store_check(st, report_count, &nbad) == 0 && nbad == 0,
	    "check: clean");
	truncate(path("s.h5.d/a/lone/ch2.h5"), 100);
	nbad = 0;
	CHECK(rail_store_check(st, report_count, &nbad) == 1 && nbad == 1,
	    "check finds the damaged record");
	got = rail_store_get(st, "a/run07/ch1", "psd");
	CHECK(got != NULL, "the other records still readable");
	rail_block_free(got);

	rail_block_free(psd);
	free(st);
	review();
	return unit_done();
}
