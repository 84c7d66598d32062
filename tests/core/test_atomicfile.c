/*
 * A file replaced whole (atomicfile.c): the temporary file is new, empty,
 * beside its final name and made with the umask's mode; the commit puts
 * the new content under the final name and leaves no temporary file; a
 * commit that cannot rename keeps the old file and reports the system's
 * reason; names that do not fit are refused.
 */
#include <sys/stat.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomicfile.h"
#include "rail.h"
#include "unit.h"

static char dir[] = "/tmp/test_atomicfileXXXXXX";

static int
put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	if (f == NULL)
		return -1;
	fputs(text, f);
	return fclose(f);
}

static int
has(const char *path, const char *text)
{
	char buf[256];
	size_t n;
	FILE *f = fopen(path, "r");

	if (f == NULL)
		return 0;
	n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = '\0';
	return strcmp(buf, text) == 0;
}

/* Entries of the folder (. and .. aside). */
static int
entries(void)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	while (d != NULL && (e = readdir(d)) != NULL)
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
			n++;
	if (d != NULL)
		closedir(d);
	return n;
}

int
main(void)
{
	char path[4096], tmp[4096], sub[4096], longp[8192];
	struct stat st;
	mode_t old;

	if (mkdtemp(dir) == NULL) {
		printf("Bail out! mkdtemp\n");
		return 1;
	}
	snprintf(path, sizeof path, "%s/out.txt", dir);
	CHECK(put(path, "old\n") == 0, "the old file");
	old = umask(027);
	CHECK(rail_file_tmp_beside(path, tmp, sizeof tmp) == 0,
	    "a temporary file: %s", rail_error());
	umask(old);
	CHECK(strncmp(tmp, dir, strlen(dir)) == 0 && tmp[strlen(dir)] == '/' &&
	    strncmp(tmp + strlen(dir) + 1, ".out.txt.", 9) == 0 &&
	    strchr(tmp + strlen(dir) + 1, '/') == NULL,
	    "beside the file, hidden, named for it (%s)", tmp);
	CHECK(stat(tmp, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0 &&
	    (st.st_mode & 0777) == (0666 & ~027),
	    "new, empty, mode 0666 less the umask (%o)",
	    (unsigned)(st.st_mode & 0777));
	CHECK(has(path, "old\n"), "the old file untouched meanwhile");
	CHECK(put(tmp, "new\n") == 0, "written");
	CHECK(rail_file_commit(tmp, path, RAIL_FILE_SYNC) == 0,
	    "committed with a flush: %s", rail_error());
	CHECK(has(path, "new\n") && access(tmp, F_OK) != 0 && entries() == 1,
	    "the new content under the name, no temporary file left");

	/* Two temporary files for one name are two files. */
	{
		char t2[4096];

		CHECK(rail_file_tmp_beside(path, tmp, sizeof tmp) == 0 &&
		    rail_file_tmp_beside(path, t2, sizeof t2) == 0 &&
		    strcmp(tmp, t2) != 0 && entries() == 3,
		    "two temporary files: two names");
		CHECK(put(tmp, "a\n") == 0 &&
		    rail_file_commit(tmp, path, 0) == 0 && has(path, "a\n"),
		    "committed without a flush");
		unlink(t2);
	}

	/* A folder under the final name: the rename fails, nothing lost. */
	snprintf(sub, sizeof sub, "%s/pic.svg", dir);
	CHECK(mkdir(sub, 0700) == 0, "a folder where the file would go");
	snprintf(path, sizeof path, "%s/pic.svg/x", dir);
	CHECK(put(path, "kept\n") == 0, "with a file in it");
	CHECK(rail_file_tmp_beside(sub, tmp, sizeof tmp) == 0 &&
	    put(tmp, "pic\n") == 0, "a picture to commit");
	CHECK(rail_file_commit(tmp, sub, RAIL_FILE_SYNC) < 0 &&
	    strstr(rail_error(), "directory") != NULL,
	    "over a folder: refused with the system's reason (%s)",
	    rail_error());
	CHECK(has(path, "kept\n") && has(tmp, "pic\n"),
	    "the folder's file kept; the temporary file left to the caller");
	unlink(tmp);
	unlink(path);
	rmdir(sub);

	/* Names that do not fit, folders that do not exist. */
	memset(longp, 'a', 5000);
	longp[5000] = '\0';
	CHECK(rail_file_tmp_beside(longp, tmp, sizeof tmp) < 0 &&
	    strstr(rail_error(), "too long") != NULL, "a name too long");
	snprintf(path, sizeof path, "%s/nosuch/out.txt", dir);
	CHECK(rail_file_tmp_beside(path, tmp, sizeof tmp) < 0 &&
	    strstr(rail_error(), "No such file") != NULL,
	    "a missing folder: %s", rail_error());
	CHECK(rail_file_fsync(dir, 1) == 0, "a folder's flush");
	CHECK(rail_file_fsync(path, 0) < 0 && strstr(rail_error(), path) != NULL,
	    "a missing file's flush names it");

	snprintf(path, sizeof path, "%s/out.txt", dir);
	unlink(path);
	CHECK(entries() == 0, "nothing else made");
	rmdir(dir);
	return unit_done();
}
