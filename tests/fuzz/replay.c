/*
 * Replays inputs through a fuzz target without libFuzzer, so that the seed
 * corpus and every input that once broke a parser (regress/) run in the
 * normal unit suite, under gcc, ASan and valgrind alike.  Arguments are
 * files or directories; one TAP line per input.  A broken property aborts.
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz.h"

static int n;

static void
replay_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	unsigned char *buf = NULL;
	size_t len = 0, cap = 0, got;

	if (f == NULL) {
		printf("not ok %d - %s: cannot open\n", ++n, path);
		exit(1);
	}
	do {
		if (len == cap) {
			cap = cap ? 2 * cap : 65536;
			if ((buf = realloc(buf, cap)) == NULL)
				abort();
		}
		got = fread(buf + len, 1, cap - len, f);
		len += got;
	} while (got > 0);
	fclose(f);
	LLVMFuzzerTestOneInput(buf, len);
	free(buf);
	printf("ok %d - %s (%zu bytes)\n", ++n, path, len);
	fflush(stdout);
}

static int
cmp(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static void
replay(const char *path)
{
	struct stat st;
	DIR *d;
	struct dirent *e;
	char **names = NULL;
	size_t k = 0, cap = 0, i;

	if (stat(path, &st) < 0)
		return;		/* an empty regress/ is not in git */
	if (!S_ISDIR(st.st_mode)) {
		replay_file(path);
		return;
	}
	if ((d = opendir(path)) == NULL)
		return;
	while ((e = readdir(d)) != NULL) {
		char *p;

		if (e->d_name[0] == '.')
			continue;
		if (k == cap) {
			cap = cap ? 2 * cap : 64;
			if ((names = realloc(names, cap * sizeof *names)) == NULL)
				abort();
		}
		if ((p = malloc(strlen(path) + strlen(e->d_name) + 2)) == NULL)
			abort();
		sprintf(p, "%s/%s", path, e->d_name);
		names[k++] = p;
	}
	closedir(d);
	qsort(names, k, sizeof *names, cmp);
	for (i = 0; i < k; i++) {
		replay(names[i]);
		free(names[i]);
	}
	free(names);
}

int
main(int argc, char **argv)
{
	int i;

	for (i = 1; i < argc; i++)
		replay(argv[i]);
	if (n == 0)
		printf("ok 1 - # SKIP no inputs\n"), n = 1;
	printf("1..%d\n", n);
	return 0;
}
