/*
 * fig_write_file when the temporary file beside the picture, which
 * rail_file_tmp_beside has just made, cannot be opened (fopen wrapped at
 * link time to fail with EMFILE, as when the process has no descriptor
 * left): -1 with the system's message, and the folder holds nothing, not
 * the empty .NAME.XXXXXX that was left there before.
 */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot_model.h"
#include "unit.h"

/* Both names: the library is built with large-file support
 * (_FILE_OFFSET_BITS=64), where fopen is fopen64. */
FILE *__real_fopen(const char *, const char *);
FILE *__wrap_fopen(const char *, const char *);
FILE *__real_fopen64(const char *, const char *);
FILE *__wrap_fopen64(const char *, const char *);

static int armed;

FILE *
__wrap_fopen(const char *path, const char *mode)
{
	if (armed) {
		errno = EMFILE;
		return NULL;
	}
	return __real_fopen(path, mode);
}

FILE *
__wrap_fopen64(const char *path, const char *mode)
{
	if (armed) {
		errno = EMFILE;
		return NULL;
	}
	return __real_fopen64(path, mode);
}

/* The names in folder d other than . and .. (into list), how many. */
static int
entries(const char *d, char *list, size_t size)
{
	DIR *dp = opendir(d);
	struct dirent *e;
	int n = 0;

	list[0] = '\0';
	if (dp == NULL)
		return -1;
	while ((e = readdir(dp)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		n++;
		if (strlen(list) + strlen(e->d_name) + 2 < size) {
			strcat(list, " ");
			strcat(list, e->d_name);
		}
	}
	closedir(dp);
	return n;
}

int
main(void)
{
	char dir[] = "/tmp/plot_tmpfile.XXXXXX", path[256], list[512];
	const char *ext[] = { "svg", "png" };
	fig_model *m;
	int i, rc, n;

	if (mkdtemp(dir) == NULL) {
		CHECK(0, "a temporary folder");
		return unit_done();
	}
	for (i = 0; i < 2; i++) {
		m = fig_new(400, 300);
		fig_add_panel(m);
		CHECK(m != NULL && fig_layout(m) == 0, "a model of one panel");
		snprintf(path, sizeof path, "%s/p.%s", dir, ext[i]);
		rail_error_clear();
		armed = 1;
		rc = fig_write_file(m, path);
		armed = 0;
		n = entries(dir, list, sizeof list);
		CHECK(rc == -1 && strstr(rail_error(), strerror(EMFILE)) != NULL,
		    "%s: fopen of the temporary file failing: -1, '%s'", ext[i],
		    rail_error());
		CHECK(n == 0, "%s: nothing left in the folder (%d:%s)", ext[i],
		    n, list);
		fig_free(m);
	}
	rmdir(dir);
	return unit_done();
}
