/*
 * The record names of a run's sources (srcname.h), in a folder made here:
 * a stem is the file name without its extension, escaped as the store
 * escapes names ("50%.wav" is "50%25") and cut before an escape; two
 * sources of one stem in different folders are named by their paths from
 * the current directory ("a/run", "b/run"); one stem of two files in one
 * folder (run.wav, run.flac) leaves the later unnamed, saying which has
 * it, unless a store names them; one file under two names (a symbolic
 * link, a hard link, ./run.wav) is found as the same file, and is not two
 * sources of one stem.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rail.h"
#include "srcname.h"
#include "unit.h"

static void
touch(const char *path)
{
	FILE *f = fopen(path, "w");

	if (f == NULL) {
		printf("Bail out! cannot write %s\n", path);
		exit(1);
	}
	fputs("x\n", f);
	fclose(f);
}

static const char *
show(const char *s)
{
	return s != NULL ? s : "(null)";
}

int
main(void)
{
	char dir[] = "/tmp/rail-srcname.XXXXXX", buf[16];
	char *paths[] = { "a/run.wav", "b/run.wav", "c/run.wav", "c/run.flac",
		"-", "c/./run.wav", "c/link.wav", "c/hard.wav" };
	size_t n = sizeof paths / sizeof *paths;
	char **stems, **why;
	int *same;

	if (mkdtemp(dir) == NULL || chdir(dir) < 0 || mkdir("a", 0755) < 0 ||
	    mkdir("b", 0755) < 0 || mkdir("c", 0755) < 0) {
		printf("Bail out! %s\n", dir);
		return 1;
	}
	touch("a/run.wav");
	touch("b/run.wav");
	touch("c/run.wav");
	touch("c/run.flac");
	if (symlink("run.wav", "c/link.wav") < 0 ||
	    link("c/run.wav", "c/hard.wav") < 0) {
		printf("Bail out! links\n");
		return 1;
	}

	CHECK(rail_source_stem("/x/y/pass01.flac", buf, sizeof buf) == 0 &&
	    strcmp(buf, "pass01") == 0, "stem of /x/y/pass01.flac: %s", buf);
	CHECK(rail_source_stem("-", buf, sizeof buf) == 0 &&
	    strcmp(buf, "stdin") == 0, "stem of -: stdin");
	CHECK(rail_source_stem(".hidden", buf, sizeof buf) == 0 &&
	    strcmp(buf, ".hidden") == 0, "a leading dot is no extension (%s)",
	    buf);
	CHECK(rail_source_stem("50%.wav", buf, sizeof buf) == 0 &&
	    strcmp(buf, "50%25") == 0, "50%%.wav: 50%%25 (%s)", buf);
	/* 11 bytes and a NUL: "abcdefghij%" would end inside "%25". */
	CHECK(rail_source_stem("abcdefghij%z.wav", buf, 12) == 0 &&
	    strcmp(buf, "abcdefghij") == 0, "cut before an escape, never "
	    "inside one (%s)", buf);

	stems = rail_source_stems(paths, n, 0, &why);
	CHECK(stems != NULL, "stems of 8 sources (%s)", stems ? "" :
	    rail_error());
	if (stems == NULL)
		return unit_done();
	CHECK(strcmp(show(stems[0]), "a/run") == 0 &&
	    strcmp(show(stems[1]), "b/run") == 0 &&
	    strcmp(show(stems[2]), "c/run") == 0,
	    "run.wav in a, b, c: a/run, b/run, c/run (%s %s %s)",
	    show(stems[0]), show(stems[1]), show(stems[2]));
	CHECK(stems[3] == NULL && strcmp(show(why[3]), "a/run.wav") != 0 &&
	    strcmp(show(why[3]), "c/run.wav") == 0,
	    "c/run.flac: no stem, as c/run.wav has c/run (%s)", show(why[3]));
	CHECK(strcmp(show(stems[4]), "stdin") == 0 && why[4] == NULL,
	    "-: stdin");
	CHECK(stems[5] != NULL && strcmp(stems[5], "c/run") == 0 &&
	    why[5] == NULL, "c/./run.wav is c/run.wav: the same stem, no "
	    "refusal (%s)", show(stems[5]));
	CHECK(strcmp(show(stems[6]), "link") == 0 &&
	    strcmp(show(stems[7]), "hard") == 0, "the links' own stems: %s, "
	    "%s", show(stems[6]), show(stems[7]));
	rail_source_stems_free(stems, n);
	rail_source_stems_free(why, n);

	stems = rail_source_stems(paths, n, 1, &why);
	CHECK(stems != NULL && strcmp(show(stems[3]), "c/run") == 0 &&
	    why[3] == NULL, "with a store: c/run.flac keeps c/run, for the "
	    "store to refuse");
	if (stems != NULL) {
		rail_source_stems_free(stems, n);
		rail_source_stems_free(why, n);
	}

	same = rail_same_files(paths, n);
	CHECK(same != NULL && same[0] == -1 && same[1] == -1 &&
	    same[2] == -1 && same[3] == -1 && same[4] == -1,
	    "distinct files and stdin: none the same as another");
	CHECK(same != NULL && same[5] == 2 && same[6] == 2 && same[7] == 2,
	    "c/./run.wav, the symbolic and the hard link: source 3 again "
	    "(%d %d %d)", same ? same[5] : 0, same ? same[6] : 0,
	    same ? same[7] : 0);
	free(same);

	unlink("c/hard.wav");
	unlink("c/link.wav");
	unlink("c/run.flac");
	unlink("c/run.wav");
	unlink("b/run.wav");
	unlink("a/run.wav");
	rmdir("a");
	rmdir("b");
	rmdir("c");
	if (chdir("/") == 0)
		rmdir(dir);
	return unit_done();
}
