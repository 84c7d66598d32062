/* The rail stream reader and writer: exact round trip, metadata carried,
 * several blocks, and line-numbered rejection of malformed input. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "../unit.h"
#include "stream.h"

static rail_block *
read_one(const char *text, int *rc)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	rail_reader *r = rail_reader_new(f, "in");
	rail_block *b = NULL;

	*rc = rail_reader_next(r, &b);
	rail_reader_free(r);
	fclose(f);
	return b;
}

static void
expect_error(const char *text, const char *needle, const char *what)
{
	int rc;
	rail_block *b = read_one(text, &rc);

	CHECK(rc == -1 && strstr(rail_error(), needle) != NULL,
	    "rejects %s (%s)", what, rail_error());
	rail_block_free(b);
}

/*
 * Metadata values are %XX-escaped on their line (rail-stream(5)): any text
 * reads back as it was, and the written line is the documented one.
 */
static void
test_escaped_values(void)
{
	static const struct {
		const char *value, *line;
	} cases[] = {
		{ "a\nb.wav", "# source: a%0Ab.wav\n" },
		{ "x\r\n\ty", "# source: x%0D%0A%09y\n" },
		{ "50%", "# source: 50%25\n" },
		{ "%0A", "# source: %250A\n" },
		{ " edges ", "# source: %20edges%20\n" },
		{ "mesure_\xc3\xa9t\xc3\xa9 \xe9", "# source: mesure_\xc3\xa9t\xc3\xa9 \xe9\n" },
		{ "\x7f", "# source: %7F\n" },
		{ "", "# source: \n" },
	};
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		rail_block *b = rail_block_new("psd", "r/ch1"), *c;
		char *buf = NULL;
		size_t len = 0;
		FILE *f = open_memstream(&buf, &len);
		int rc;

		rail_block_set(b, "source", cases[i].value);
		rail_block_add_column(b, "x", "1");
		CHECK(rail_block_write(f, b) == 0, "value %zu written", i);
		fclose(f);
		CHECK(strstr(buf, cases[i].line) != NULL,
		    "value %zu: its line is '%.*s'", i,
		    (int)strlen(cases[i].line) - 1, cases[i].line);
		c = read_one(buf, &rc);
		CHECK(rc == 1 && rail_block_get(c, "source") != NULL &&
		    strcmp(rail_block_get(c, "source"), cases[i].value) == 0,
		    "value %zu reads back as it was", i);
		rail_block_free(b);
		rail_block_free(c);
		free(buf);
	}
}

static void
test_round_trip(void)
{
	static const double vals[] = { 0.1, 1.0 / 3, DBL_MIN, DBL_MAX,
	    -DBL_TRUE_MIN, 5e-324, 123456789.123456789, -0.0, 1e300, NAN,
	    INFINITY, -INFINITY };
	size_t n = sizeof vals / sizeof vals[0], i;
	rail_block *b = rail_block_new("psd", "run07/ch1"), *c;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	rail_reader *r;
	int rc, exact = 1;

	rail_block_set(b, "source", "runs/run07.wav");
	rail_block_set_double(b, "fs_hz", 10000);
	rail_block_add_column(b, "x", "1");
	rail_block_add_column(b, "y", "m2 s-4 Hz-1");
	for (i = 0; i < n; i++) {
		double row[2] = { vals[i], (double)i };
		rail_block_append_row(b, row);
	}
	CHECK(rail_block_write(f, b) == 0, "writes a block");
	CHECK(rail_block_write(f, b) == 0, "writes a second block");
	fclose(f);
	f = fmemopen(buf, len, "r");
	r = rail_reader_new(f, "mem");
	rc = rail_reader_next(r, &c);
	CHECK(rc == 1, "reads the block back");
	CHECK(strcmp(rail_block_table(c), "psd") == 0 &&
	    strcmp(rail_block_record(c), "run07/ch1") == 0, "table and record");
	CHECK(rail_block_get(c, "source") &&
	    strcmp(rail_block_get(c, "source"), "runs/run07.wav") == 0,
	    "metadata kept");
	CHECK(strcmp(rail_block_column_unit(c, 1), "m2 s-4 Hz-1") == 0,
	    "units kept");
	CHECK(rail_block_nrows(c) == n, "row count");
	for (i = 0; i < n; i++) {
		double a = rail_block_value(c, i, 0);
		if (isnan(vals[i]) ? !isnan(a) :
		    memcmp(&a, &vals[i], sizeof a) != 0)
			exact = 0;
	}
	CHECK(exact, "every double reads back bit for bit (incl. -0, subnormals)");
	rail_block_free(c);
	CHECK(rail_reader_next(r, &c) == 1, "second block of the stream");
	rail_block_free(c);
	CHECK(rail_reader_next(r, &c) == 0, "then the end");
	rail_reader_free(r);
	fclose(f);
	free(buf);
	rail_block_free(b);
}

static void
test_meta(void)
{
	rail_block *a = rail_block_new("psd", "r"), *b = rail_block_new("peaks", "r");
	double v;

	rail_block_set(a, "speed_mps", "16.5");
	rail_block_set(a, "store", "s.h5");
	rail_block_set(b, "store", "other.h5");
	CHECK(rail_block_inherit(b, a) == 0, "inherit");
	CHECK(strcmp(rail_block_get(b, "store"), "s.h5") == 0, "inherit replaces");
	CHECK(rail_block_get_double(b, "speed_mps", &v) == 0 && v == 16.5,
	    "numeric metadata");
	CHECK(rail_block_get_double(b, "nothere", &v) == -1, "missing key");
	CHECK(rail_block_set(b, "bad key", "x") == -1, "key with a space refused");
	CHECK(rail_block_set_record(b, "two\nlines") == -1,
	    "multi-line record name refused");
	CHECK(rail_block_set(b, "columns", "x") == -1, "reserved key refused");
	rail_block_unset(b, "store");
	CHECK(rail_block_get(b, "store") == NULL, "unset");
	rail_block_free(a);
	rail_block_free(b);
}

static void
test_malformed(void)
{
	int rc;
	rail_block *b;

	expect_error("hello\n", "line 1: not a rail stream", "text that is not a stream");
	expect_error("# rail-stream 2\n", "line 1: unsupported", "another version");
	expect_error("# rail-stream 1\n# record: r\n# columns: a\n1\n",
	    "line 4: block without a '# table:'", "missing table");
	expect_error("# rail-stream 1\n# table: t\n# columns: a\n1\n",
	    "without a '# record:'", "missing record");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n1\n",
	    "without a '# columns:'", "missing columns");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\tb\n1\t2\n3\n",
	    "line 6: 1 value in a row of 2", "short row");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n1\n2\t3\n",
	    "line 6: more than 1", "long row");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n1\n1x\n",
	    "line 6: '1x' is not a number", "bad cell");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n0x10\n",
	    "line 5: '0x10' is not a number", "hexadecimal float");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\nnan(123)\n",
	    "line 5: 'nan(123)' is not a number", "nan with a payload");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n1\n# k: v\n",
	    "line 6: metadata after", "metadata after data");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\tb\n# units: x\ty\tz\n",
	    "3 units for 2 columns", "unit count");
	expect_error("# rail-stream 1\n# table: t\n# table: u\n",
	    "line 3: 'table' given twice", "duplicate table");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\ta\n1\t2\n",
	    "duplicate column", "duplicate column names");
	expect_error("\x7f" "ELF\x01\x02\x00\x00", "line 1", "binary junk");
	expect_error("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n1\n2.5",
	    "line 6: the stream ends inside a line", "a stream cut inside its last row");
	expect_error("# rail-stream 1\n# table: t\n# rec",
	    "line 3: the stream ends inside a line", "a stream cut inside its header");
	b = read_one("", &rc);
	CHECK(rc == 0 && b == NULL, "empty input is an empty stream");
	b = read_one("# rail-stream 1\n# table: peaks\n# record: r\n# columns: a\n", &rc);
	CHECK(rc == 1 && b && rail_block_nrows(b) == 0, "a block with no rows");
	rail_block_free(b);
	b = read_one("# rail-stream 1\r\n# table: t\r\n# record: r\r\n# columns: a\r\n"
	    "# a comment\r\n1\r\n\r\nnan\r\n", &rc);
	CHECK(rc == 1 && b && rail_block_nrows(b) == 2 &&
	    isnan(rail_block_value(b, 1, 0)), "CRLF, comments, blank lines, nan");
	rail_block_free(b);
	b = read_one("# rail-stream 1\n# table: t\n# record: r\n# columns: a\n"
	    "inf\n-Infinity\n+1.5e3\n-0\n", &rc);
	CHECK(rc == 1 && b && rail_block_nrows(b) == 4 &&
	    isinf(rail_block_value(b, 0, 0)) && rail_block_value(b, 1, 0) < 0 &&
	    rail_block_value(b, 2, 0) == 1500, "inf, -Infinity and a plus sign, as numpy reads them");
	rail_block_free(b);
}

static void
test_long_line(void)
{
	size_t n = RAIL_STREAM_MAX_LINE + 100;
	char *text = malloc(n + 64);
	int rc;
	rail_block *b;

	strcpy(text, "# rail-stream 1\n# table: t\n# record: r\n# columns: a\n");
	size_t off = strlen(text);
	memset(text + off, '1', n);
	text[off + n] = '\0';
	b = read_one(text, &rc);
	CHECK(rc == -1 && strstr(rail_error(), "line 5: line longer") != NULL,
	    "a line beyond the limit is refused (%s)", rail_error());
	rail_block_free(b);
	free(text);
}

/* Blocks of many keys or columns: read up to the limit, refused past it
 * with the line number; writers are held to the same limits, so that no
 * tool writes a block its readers refuse.  Keys are indexed: every key of
 * a full block is found, a replaced value stays one key, and an unset key
 * is gone while the others are still found. */
static void
test_wide(void)
{
	size_t cap = 32 * ((size_t)RAIL_STREAM_MAX_KEYS + 2) + 256, off;
	char *text = malloc(cap), key[32], want[64];
	int rc, i, k, found;
	rail_block *b;

	for (k = 0; k < 2; k++) {
		int n = k ? RAIL_STREAM_MAX_KEYS + 1 : RAIL_STREAM_MAX_KEYS;

		off = (size_t)sprintf(text, "# rail-stream 1\n# table: t\n# record: r\n");
		for (i = 0; i < n; i++)
			off += (size_t)sprintf(text + off, "# k%d: %d\n", i, i);
		sprintf(text + off, "# columns: a\n1\n");
		b = read_one(text, &rc);
		snprintf(want, sizeof want, "line %d: more than %d metadata keys",
		    RAIL_STREAM_MAX_KEYS + 4, RAIL_STREAM_MAX_KEYS);
		if (k)
			CHECK(rc == -1 && strstr(rail_error(), want) != NULL,
			    "%d metadata keys refused (%s)", n, rail_error());
		else {
			for (i = 0, found = 0; b != NULL && i < n; i++) {
				const char *v;

				snprintf(key, sizeof key, "k%d", i);
				v = rail_block_get(b, key);
				found += v != NULL && atoi(v) == i;
			}
			CHECK(rc == 1 && b != NULL && rail_block_nmeta(b) ==
			    (size_t)n && found == n, "%d metadata keys read, "
			    "each found", n);
			CHECK(b != NULL && rail_block_set(b, "another", "1") < 0 &&
			    strstr(rail_error(), "at most") != NULL,
			    "a writer cannot add a key past the limit (%s)",
			    rail_error());
			CHECK(b != NULL && rail_block_set(b, "k7", "seven") == 0 &&
			    strcmp(rail_block_get(b, "k7"), "seven") == 0 &&
			    rail_block_nmeta(b) == (size_t)n,
			    "replacing a value keeps one key");
			if (b != NULL)
				rail_block_unset(b, "k100");
			for (i = 0, found = 0; b != NULL && i < n; i++) {
				snprintf(key, sizeof key, "k%d", i);
				found += rail_block_get(b, key) != NULL;
			}
			CHECK(b != NULL && rail_block_get(b, "k100") == NULL &&
			    found == n - 1 && strcmp(rail_block_get(b, "k101"),
			    "101") == 0, "an unset key is gone, the others found");
		}
		rail_block_free(b);
	}
	for (k = 0; k < 2; k++) {
		int n = k ? RAIL_STREAM_MAX_COLUMNS + 1 : RAIL_STREAM_MAX_COLUMNS;

		off = (size_t)sprintf(text, "# rail-stream 1\n# table: t\n# record: r\n# columns: ");
		for (i = 0; i < n; i++)
			off += (size_t)sprintf(text + off, "%sc%d", i ? "\t" : "", i);
		sprintf(text + off, "\n");
		b = read_one(text, &rc);
		snprintf(want, sizeof want, "%d columns", n);
		if (k)
			CHECK(rc == -1 && strstr(rail_error(), want) != NULL,
			    "%d columns refused (%s)", n, rail_error());
		else {
			CHECK(rc == 1 && b != NULL && rail_block_ncols(b) ==
			    (size_t)n, "%d columns read", n);
			CHECK(b != NULL && rail_block_add_column(b, "more", "") < 0,
			    "a writer cannot add a column past the limit");
		}
		rail_block_free(b);
	}
	free(text);
}

/* Writing to a memory stream: the return of rail_block_write and the
 * bytes written (freed by the caller). */
static int
write_mem(const rail_block *b, char **out, size_t *len)
{
	FILE *f = open_memstream(out, len);
	int rc = rail_block_write(f, b);

	fclose(f);
	return rc;
}

/*
 * A block remembers its first failure, as ferror does for a stream: a
 * setter refused (a bad key), a row without columns, a column of the
 * wrong length; later steps that succeed do not clear it, and the block
 * is not written, with the first message.
 */
static void
test_first_failure(void)
{
	static const struct {
		const char *what, *msg;
		int step;
	} cases[] = {
		{ "a key with a space", "bad key", 0 },
		{ "a row in a block without columns", "without columns", 1 },
		{ "a column of the wrong length", "2 values for 3 rows", 2 },
		{ "a record name with a line break", "invalid record name", 3 },
	};
	double row[2] = { 1, 2 }, col[2] = { 5, 6 };

	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		rail_block *b = rail_block_new("psd", "a/ch1");
		char *out = NULL;
		size_t len = 0;
		int failed, rc;

		switch (cases[i].step) {
		case 0:
			rc = rail_block_set(b, "bad key", "1");
			break;
		case 1:
			rc = rail_block_append_row(b, row);
			break;
		case 2:
			rail_block_add_column(b, "x", "");
			rail_block_add_column(b, "y", "");
			for (int k = 0; k < 3; k++)
				rail_block_append_row(b, row);
			rc = rail_block_set_column(b, 1, col, 2);
			break;
		default:
			rc = rail_block_set_record(b, "two\nlines");
		}
		failed = rail_block_failed(b);
		/* Everything after succeeds. */
		if (rail_block_ncols(b) == 0) {
			rail_block_add_column(b, "x", "");
			rail_block_add_column(b, "y", "");
		}
		rail_block_append_row(b, row);
		rail_block_set(b, "good_key", "ok");
		rc = rc < 0 && failed && rail_block_failed(b) &&
		    write_mem(b, &out, &len) < 0;
		CHECK(rc && len == 0 && strstr(rail_error(), "not written: an "
		    "earlier step failed") != NULL && strstr(rail_error(),
		    cases[i].msg) != NULL, "%s: remembered, the block is not "
		    "written (%s)", cases[i].what, rail_error());
		free(out);
		rail_block_free(b);
	}
	{
		rail_block *b = rail_block_new("psd", "a/ch1");
		char *out = NULL;
		size_t len = 0;

		rail_block_add_column(b, "x", "");
		rail_block_append_row(b, row);
		CHECK(!rail_block_failed(b) && write_mem(b, &out, &len) == 0 &&
		    strstr(out, "\n1\n") != NULL, "a block without failures "
		    "is written");
		free(out);
		rail_block_free(b);
	}
}

/*
 * No metadata line beyond what a reader takes (issue 26.10): a value that
 * makes "# key: value" longer than RAIL_STREAM_MAX_LINE, escapes counted,
 * is refused by the setter, and the longest that fits is written and read
 * back whole.
 */
static void
test_long_value(void)
{
	size_t fits = RAIL_STREAM_MAX_LINE - strlen("# note: ");
	char *v = malloc(fits + 2), *buf = NULL;
	size_t size = 0;
	rail_block *b, *got = NULL;
	rail_reader *r;
	FILE *f;
	double row[1] = { 1 };

	if (v == NULL)
		return;
	memset(v, 'x', fits + 1);
	v[fits + 1] = '\0';
	b = rail_block_new("psd", "r/ch1");
	CHECK(rail_block_set(b, "note", v) < 0 &&
	    strstr(rail_error(), "longer than 16777216 bytes") != NULL,
	    "a value one byte too long: refused (%s)", rail_error());
	/* Escapes count: a '%' is written %25; fits / 3 of them fit. */
	memset(v, '%', fits / 3 + 1);
	v[fits / 3] = '\0';
	CHECK(rail_block_set(b, "note", v) == 0,
	    "%zu bytes of '%%' (three times as many written): set", fits / 3);
	v[fits / 3] = '%';
	v[fits / 3 + 1] = '\0';
	CHECK(rail_block_set(b, "note", v) < 0,
	    "%zu bytes of '%%': refused", fits / 3 + 1);
	/* So do C1 and bidirectional controls, escaped byte by byte: U+202E
	 * (3 bytes) is written in 9, U+0085 (2 bytes) in 6. */
	{
		static const char *const cps[] = { "\xe2\x80\xae", "\xc2\x85" };
		size_t c, i, len;

		for (c = 0; c < 2; c++) {
			len = strlen(cps[c]);
			for (i = 0; i < fits / (3 * len); i++)
				memcpy(v + i * len, cps[c], len);
			v[i * len] = '\0';
			CHECK(rail_block_set(b, "note", v) == 0,
			    "%zu of U+%s (written 3 bytes a byte): set", i,
			    c ? "0085" : "202E");
			memcpy(v + i * len, cps[c], len);
			v[(i + 1) * len] = '\0';
			CHECK(rail_block_set(b, "note", v) < 0,
			    "%zu of them: refused", i + 1);
		}
	}
	rail_block_free(b);
	memset(v, 'x', fits);
	v[fits] = '\0';
	b = rail_block_new("psd", "r/ch1");
	CHECK(rail_block_set(b, "note", v) == 0 &&
	    rail_block_add_column(b, "freq_hz", "Hz") == 0 &&
	    rail_block_append_row(b, row) == 0, "the longest value that fits");
	f = open_memstream(&buf, &size);
	CHECK(f != NULL && rail_block_write(f, b) == 0 && fflush(f) == 0,
	    "written");
	if (f != NULL) {
		fclose(f);
		f = fmemopen(buf, size, "r");
		r = rail_reader_new(f, "mem");
		CHECK(r != NULL && rail_reader_next(r, &got) == 1 &&
		    strlen(rail_block_get(got, "note")) == fits,
		    "read back whole, %zu bytes", fits);
		rail_block_free(got);
		rail_reader_free(r);
		fclose(f);
	}
	free(buf);
	rail_block_free(b);
	free(v);
}

int
main(void)
{
	test_first_failure();
	test_round_trip();
	test_escaped_values();
	test_meta();
	test_malformed();
	test_long_line();
	test_wide();
	test_long_value();
	return unit_done();
}
