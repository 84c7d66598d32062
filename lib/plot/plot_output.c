/*
 * Where railplot's pictures go (the new file beside the picture, renamed
 * over it when whole, is atomicfile.c's): the SVG's text written back into
 * it as <title> and <desc> (cairo draws text as outlines, which nothing
 * can search).  PLplot is kept off the standard streams by plot_guard.c.
 */
#include "plot_output.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
