/*
 * Where railplot's pictures go (the new file beside the picture, renamed
 * over it when whole, is atomicfile.c's): PLplot kept off the standard streams while it draws;
 * the SVG's text written back into it as <title> and <desc> (cairo draws
 * text as outlines, which nothing can search).
 */
#include "plot_output.h"

#include <sys/stat.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"
#include "xml.h"

int
rail_plot_svg_annotate(const char *path, const char *title, const char *desc)
{
	FILE *f;
	char *buf, *p;
	long len;
	int rc = 0;

	if ((f = fopen(path, "rb")) == NULL)
		return rail_fail("%s", strerror(errno));
	if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
	    fseek(f, 0, SEEK_SET) != 0) {
		fclose(f);
		return rail_fail("cannot read back the SVG file");
	}
	if (len == 0 || (buf = rail_malloc((size_t)len + 1)) == NULL) {
		fclose(f);
		return len == 0 ? rail_fail("the SVG file is empty") : -1;
	}
	if (fread(buf, 1, (size_t)len, f) != (size_t)len) {
		fclose(f);
		free(buf);
		return rail_fail("cannot read back the SVG file");
	}
	fclose(f);
	buf[len] = '\0';
	if ((p = strstr(buf, "<svg")) == NULL || (p = strchr(p, '>')) == NULL) {
		free(buf);
		return rail_fail("the SVG file has no <svg> element");
	}
	p++;
	if ((f = fopen(path, "wb")) == NULL) {
		free(buf);
		return rail_fail("%s", strerror(errno));
	}
	fwrite(buf, 1, (size_t)(p - buf), f);
	fputs("\n<title>", f);
	rail_xml_escape(f, title);
	fputs("</title>\n<desc>", f);
	rail_xml_escape(f, desc);
	fputs("</desc>", f);
	fputs(p, f);
	if (ferror(f))
		rc = rail_fail("%s", strerror(errno));
	if (fclose(f) != 0 && rc == 0)
		rc = rail_fail("%s", strerror(errno));
	free(buf);
	return rc;
}

/* The descriptors back, and the first line PLplot wrote into first. */
void
rail_plot_quiet_off(struct rail_plot_quiet *q, char *first, size_t size)
{
	char line[256];
	int i;

	fflush(stdout);
	fflush(stderr);
	for (i = 0; i < 3; i++) {
		if (q->fd[i] >= 0) {
			dup2(q->fd[i], i);
			close(q->fd[i]);
		} else if (q->fd[i] == -2)
			close(i);
		q->fd[i] = -1;
	}
	if (first != NULL && size > 0)
		first[0] = '\0';
	if (q->err == NULL)
		return;
	rewind(q->err);
	while (first != NULL && fgets(line, sizeof line, q->err) != NULL) {
		line[strcspn(line, "\n")] = '\0';
		if (line[0] != '\0' && line[0] != '*') {
			snprintf(first, size, "%s", line);
			break;
		}
	}
	fclose(q->err);
	q->err = NULL;
}

int
rail_plot_quiet_on(struct rail_plot_quiet *q)
{
	int i, nul;

	q->fd[0] = q->fd[1] = q->fd[2] = -1;
	fflush(stdout);
	fflush(stderr);
	if ((q->err = tmpfile()) == NULL)
		return rail_fail("cannot make a scratch file: %s",
		    strerror(errno));
	if ((nul = open("/dev/null", O_RDWR)) < 0) {
		fclose(q->err);
		q->err = NULL;
		return rail_fail("/dev/null: %s", strerror(errno));
	}
	for (i = 0; i < 3; i++)
		if ((q->fd[i] = fcntl(i, F_DUPFD_CLOEXEC, 3)) < 0) {
			if (errno != EBADF) {
				rail_fail("cannot save fd %d: %s", i,
				    strerror(errno));
				close(nul);
				rail_plot_quiet_off(q, NULL, 0);
				return -1;
			}
			q->fd[i] = -2;
		}
	dup2(nul, 0);
	dup2(nul, 1);
	dup2(fileno(q->err), 2);
	close(nul);
	return 0;
}
