/*
 * Record names on disk (lib/store/recname.c), without HDF5: which bytes stay,
 * which are escaped, that the mapping tells names apart, and that a long
 * name is cut to a component every file system takes (issue 12, 15).
 */
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "recname.h"
#include "../unit.h"

static int
is(const char *name, const char *want)
{
	char *got = rail_record_file(name);
	int ok = got != NULL && strcmp(got, want) == 0;

	if (!ok)
		printf("#   %s -> %s, expected %s\n", name, got ? got : "NULL",
		    want);
	free(got);
	return ok;
}

/* The longest '/'-separated component of s. */
static size_t
longest(const char *s)
{
	size_t m = 0, n;
	const char *e;

	for (;;) {
		e = strchr(s, '/');
		n = e ? (size_t)(e - s) : strlen(s);
		if (n > m)
			m = n;
		if (e == NULL)
			return m;
		s = e + 1;
	}
}

int
main(void)
{
	char cjk[3 * 90 + 8], lat[256], a[400], b[400], *fa, *fb;
	int i;

	CHECK(is("runs/run07/ch1", "runs/run07/ch1.h5"), "ASCII as it is");
	CHECK(is("a/50%.x/ch1", "a/50%25.x/ch1.h5"), "'%%' escaped");
	CHECK(is(".hidden/ch1", "%2Ehidden/ch1.h5"),
	    "a leading dot escaped, inner dots kept");
	CHECK(is("mesure_\xc3\xa9t\xc3\xa9/ch1", "mesure_\xc3\xa9t\xc3\xa9/ch1.h5"),
	    "UTF-8 kept as it is on disk");
	CHECK(is("mesure_%E9t%E9/ch1", "mesure_%25E9t%25E9/ch1.h5"),
	    "a name's own %%XX escaped again");
	CHECK(is("x\xe9y/ch1", "x%E9y/ch1.h5"),
	    "a byte that is not UTF-8 escaped");
	CHECK(is("a\xc0\xaf" "b/ch1", "a%C0%AF" "b/ch1.h5"),
	    "an overlong form is not UTF-8");
	CHECK(is("a b\tc/ch1", "a%20b%09c/ch1.h5"),
	    "space and control characters escaped");
	/* 30 CJK characters (90 bytes), which escaped as bytes (270) were
	 * "File name too long". */
	cjk[0] = '\0';
	for (i = 0; i < 30; i++)
		strcat(cjk, "\xe6\xb8\xac");
	strcat(cjk, "/ch1");
	fa = rail_record_file(cjk);
	CHECK(fa != NULL && strncmp(fa, cjk, 90) == 0 &&
	    strcmp(fa + 90, "/ch1.h5") == 0,
	    "30 CJK characters: the 90 bytes as they are");
	free(fa);
	/* 90 of them (270 bytes): cut at a character, ~ and a digest. */
	cjk[0] = '\0';
	for (i = 0; i < 90; i++)
		strcat(cjk, "\xe6\xb8\xac");
	fa = rail_record_file(cjk);
	CHECK(fa != NULL && strlen(fa) <= RAIL_RECNAME_COMPONENT_MAX &&
	    strlen(fa) > 150 && strcmp(fa + strlen(fa) - 3, ".h5") == 0 &&
	    fa[strlen(fa) - 20] == '~' && (strlen(fa) - 20) % 3 == 0 &&
	    strncmp(fa, cjk, strlen(fa) - 20) == 0,
	    "a 270-byte name: cut at a character boundary, then ~digest");
	free(fa);
	/* Long Latin-1 (every byte escaped): the cut never splits a %XX. */
	for (i = 0; i < 200; i++)
		lat[i] = (char)0xe9;
	lat[200] = '\0';
	fa = rail_record_file(lat);
	CHECK(fa != NULL && strlen(fa) <= RAIL_RECNAME_COMPONENT_MAX &&
	    (strlen(fa) - 20) % 3 == 0 && fa[strlen(fa) - 20] == '~',
	    "200 Latin-1 bytes: whole escapes, then ~digest (%s)", fa);
	free(fa);
	/* Two long names that differ only at the end differ on disk. */
	memset(a, 'x', 300);
	a[300] = '\0';
	strcpy(b, a);
	b[299] = 'y';
	strcat(a, "/ch1");
	strcat(b, "/ch1");
	fa = rail_record_file(a);
	fb = rail_record_file(b);
	CHECK(fa != NULL && fb != NULL && strcmp(fa, fb) != 0 &&
	    longest(fa) <= RAIL_RECNAME_COMPONENT_MAX &&
	    strcmp(fa + strlen(fa) - 7, "/ch1.h5") == 0,
	    "long folders that differ at the end differ on disk");
	free(fa);
	free(fb);

	/* What would reorder or control what is shown (issue 26.12): every
	 * byte of a C1 control, a bidirectional formatting character or a
	 * line separator, in names and values alike; a joiner stays. */
	fa = rail_escape("a\xe2\x80\xae" "b\xc2\x9b" "c\xe2\x81\xa9"
	    "d\xd8\x9c" "e\xe2\x80\xa8" "f\xe2\x80\x8d" "g\xc2\xa0", 0);
	CHECK(fa != NULL && strcmp(fa, "a%E2%80%AE" "b%C2%9B" "c%E2%81%A9"
	    "d%D8%9C" "e%E2%80%A8" "f\xe2\x80\x8d" "g\xc2\xa0") == 0,
	    "U+202E, U+009B, U+2069, U+061C, U+2028 escaped, U+200D and "
	    "U+00A0 kept: %s", fa ? fa : "NULL");
	if (fa != NULL) {
		rail_unescape(fa);
		CHECK(strcmp(fa, "a\xe2\x80\xae" "b\xc2\x9b" "c\xe2\x81\xa9"
		    "d\xd8\x9c" "e\xe2\x80\xa8" "f\xe2\x80\x8d"
		    "g\xc2\xa0") == 0, "and unescaped back exactly");
	}
	free(fa);
	/* A record file keeps its name's bytes, so that an older store's
	 * record of such a name is still found. */
	CHECK(is("a\xe2\x80\xae" "b/ch1", "a\xe2\x80\xae" "b/ch1.h5"),
	    "on disk, as before");
	return unit_done();
}
