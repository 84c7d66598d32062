/*
 * PNG and PDF from the one SVG drawing (figure.h fig_raster): librsvg
 * renders the document onto a cairo surface, an image surface written as
 * PNG or a PDF surface, each written through a callback into a FILE *.
 * Nothing process-wide: each call has its own handle, surface and
 * context, so that two threads may rasterise at once.  Fonts come through
 * fontconfig and pango (the CJK glyphs from fonts-wqy-microhei).
 *
 * fig_write_file puts a model into a file by its extension, through a
 * temporary file beside it renamed into place (atomicfile.c): a failure
 * never leaves a partial picture in a regular file, nor the temporary
 * file.  A device or FIFO (-o /dev/stdout into a pipe) is written into
 * once the picture is whole, and a write that fails there may have left a
 * part of it in the pipe or device.
 */
#include "figure.h"
#include "atomicfile.h"
#include "rail.h"

#include <cairo.h>
#include <cairo-pdf.h>
#include <errno.h>
#include <librsvg/rsvg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

static cairo_status_t
to_file(void *closure, const unsigned char *data, unsigned int len)
{
	return fwrite(data, 1, len, closure) == len ? CAIRO_STATUS_SUCCESS :
	    CAIRO_STATUS_WRITE_ERROR;
}

int
fig_format_of(const char *path)
{
	const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');

	if (dot != NULL && (slash == NULL || dot > slash)) {
		if (strcasecmp(dot, ".png") == 0)
			return FIG_PNG;
		if (strcasecmp(dot, ".svg") == 0)
			return FIG_SVG;
		if (strcasecmp(dot, ".pdf") == 0)
			return FIG_PDF;
	}
	return rail_fail("%s: the file name must end in .png, .svg or .pdf",
	    path);
}

static int
render(RsvgHandle *h, cairo_surface_t *s, int width, int height)
{
	RsvgRectangle vp = { 0, 0, width, height };
	GError *err = NULL;
	cairo_t *cr = cairo_create(s);
	int rc = 0;

	if (!rsvg_handle_render_document(h, cr, &vp, &err)) {
		rc = rail_fail("librsvg: %s", err != NULL ? err->message :
		    "cannot draw the picture");
		if (err != NULL)
			g_error_free(err);
	}
	if (rc == 0 && cairo_status(cr) != CAIRO_STATUS_SUCCESS)
		rc = rail_fail("cairo: %s", cairo_status_to_string(
		    cairo_status(cr)));
	cairo_destroy(cr);
	return rc;
}

int
fig_raster(const char *svg, size_t len, enum fig_format fmt, int width,
    int height, FILE *f)
{
	GError *err = NULL;
	RsvgHandle *h;
	cairo_surface_t *s;
	cairo_status_t st;
	int rc;

	if (fmt != FIG_PNG && fmt != FIG_PDF)
		return rail_fail("rasterise: PNG or PDF only");
	h = rsvg_handle_new_from_data((const guint8 *)svg, len, &err);
	if (h == NULL) {
		rc = rail_fail("librsvg: %s", err != NULL ? err->message :
		    "not an SVG document");
		if (err != NULL)
			g_error_free(err);
		return rc;
	}
	rsvg_handle_set_dpi(h, 96);
	if (fmt == FIG_PNG)
		s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width,
		    height);
	else
		s = cairo_pdf_surface_create_for_stream(to_file, f, width,
		    height);
	if ((st = cairo_surface_status(s)) != CAIRO_STATUS_SUCCESS) {
		cairo_surface_destroy(s);
		g_object_unref(h);
		return rail_fail("cairo: %s", cairo_status_to_string(st));
	}
	rc = render(h, s, width, height);
	if (rc == 0 && fmt == FIG_PNG &&
	    (st = cairo_surface_write_to_png_stream(s, to_file, f)) !=
	    CAIRO_STATUS_SUCCESS)
		rc = rail_fail("writing the PNG: %s",
		    cairo_status_to_string(st));
	cairo_surface_finish(s);
	if (rc == 0 && (st = cairo_surface_status(s)) != CAIRO_STATUS_SUCCESS)
		rc = rail_fail("writing the PDF: %s",
		    cairo_status_to_string(st));
	cairo_surface_destroy(s);
	g_object_unref(h);
	/* A write that failed in stdio's buffer, which cairo did not see. */
	if (rc == 0 && (fflush(f) != 0 || ferror(f)))
		rc = rail_fail("writing the picture: %s", strerror(errno));
	return rc;
}

int
fig_write_file(const fig_model *m, const char *path)
{
	char tmp[4096], *svg = NULL;
	size_t len = 0;
	int fmt, rc;
	FILE *f;

	if ((fmt = fig_format_of(path)) < 0 ||
	    rail_file_tmp_beside(path, tmp, sizeof tmp) < 0)
		return -1;
	if ((f = fopen(tmp, "wb")) == NULL) {
		rc = rail_fail("%s", strerror(errno));
		unlink(tmp);	/* made by rail_file_tmp_beside */
		return rc;
	}
	if (fmt == FIG_SVG)
		rc = fig_svg_write(m, f);
	else if ((svg = fig_svg_string(m, &len)) == NULL)
		rc = -1;
	else
		rc = fig_raster(svg, len, (enum fig_format)fmt, m->width,
		    m->height, f);
	free(svg);
	if (fclose(f) != 0 && rc == 0)
		rc = rail_fail("%s", strerror(errno));
	if (rc == 0)
		rc = rail_file_commit(tmp, path, RAIL_FILE_SYNC);
	if (rc != 0)
		unlink(tmp);
	return rc;
}
