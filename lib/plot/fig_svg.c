/*
 * The figure model drawn as SVG (figure.h): the one drawing of every
 * picture, inline in the HTML report, railplot's .svg, and rasterised to
 * PNG and PDF (fig_raster.c).  Every text is a <text> element (searchable,
 * selectable); the picture's <title> and <desc> say what it shows.
 * Colours are written as rgb(R%,G%,B%) in style attributes, each
 * percentage to six decimals without trailing zeros, so that a test can
 * find a colour by one spelling.  Curves are clipped to the plot box.
 */
#include "figure.h"
#include "fig_svg_private.h"
#include "rail.h"
#include "xml.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FONT_FAMILY "DejaVu Sans, WenQuanYi Micro Hei, sans-serif"
#define FG "rgb(0%,0%,0%)"
#define GRID "rgb(89.803922%,89.803922%,89.803922%)"

/* One channel as a percentage: 80%, 35.294118%. */
static void
pct(char *buf, size_t size, unsigned v)
{
	size_t n;

	snprintf(buf, size, "%f", 100.0 * v / 255.0);
	n = strlen(buf);
	while (n > 0 && buf[n - 1] == '0')
		buf[--n] = '\0';
	if (n > 0 && buf[n - 1] == '.')
		buf[--n] = '\0';
}

static void
colour(FILE *f, fig_rgb c)
{
	char r[16], g[16], b[16];

	pct(r, sizeof r, (c >> 16) & 255);
	pct(g, sizeof g, (c >> 8) & 255);
	pct(b, sizeof b, c & 255);
	fprintf(f, "rgb(%s%%,%s%%,%s%%)", r, g, b);
}

static const char *
dash_of(enum fig_dash d)
{
	return d == FIG_DASHED ? "stroke-dasharray:6,4;" :
	    d == FIG_DOTTED ? "stroke-dasharray:1.2,3.3;" : "";
}

static void
text(FILE *f, double x, double y, double size, const char *anchor, int rot,
    fig_rgb c, const char *s)
{
	fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.1f\" "
	    "text-anchor=\"%s\" style=\"fill:", x, y, size, anchor);
	colour(f, c);
	fputc('"', f);
	if (rot != 0)
		fprintf(f, " transform=\"rotate(%d %.2f %.2f)\"", -rot, x, y);
	fputc('>', f);
	rail_xml_escape(f, s);
	fputs("</text>\n", f);
}

/* A polyline through the finite points, one subpath per run. */
static void
path_d(FILE *f, const fig_panel *p, const double *x, const double *y,
    size_t n)
{
	size_t k;
	int pen = 0;

	for (k = 0; k < n; k++) {
		double px = fig_px_x(p, x[k]), py = fig_px_y(p, y[k]);

		if (!isfinite(px) || !isfinite(py) || !isfinite(y[k])) {
			pen = 0;
			continue;
		}
		fprintf(f, "%s%.2f %.2f", pen ? " L " : (k ? " M " : "M "), px,
		    py);
		pen = 1;
	}
}

static void
draw_bands(FILE *f, const fig_panel *p)
{
	size_t i, a, b, c;

	for (i = 0; i < p->nband; i++) {
		const fig_band *bd = &p->band[i];

		for (a = 0; a < bd->n; a = b) {
#define OK(k) (isfinite(fig_px_x(p, bd->x[k])) && isfinite(fig_px_y(p, \
	bd->lo[k])) && isfinite(fig_px_y(p, bd->hi[k])))
			for (; a < bd->n && !OK(a); a++)
				;
			for (b = a; b < bd->n && OK(b); b++)
				;
#undef OK
			if (b - a < 2) {
				b += b == a;
				continue;
			}
			fputs("<path style=\"stroke:none;fill:", f);
			colour(f, bd->colour);
			fprintf(f, ";fill-opacity:%g\" d=\"", bd->opacity);
			for (c = a; c < b; c++)
				fprintf(f, "%s%.2f %.2f", c == a ? "M " : " L ",
				    fig_px_x(p, bd->x[c]), fig_px_y(p,
				    bd->hi[c]));
			for (c = b; c-- > a;)
				fprintf(f, " L %.2f %.2f", fig_px_x(p, bd->x[c]),
				    fig_px_y(p, bd->lo[c]));
			fputs(" Z\"/>\n", f);
		}
	}
}

static void
draw_spans(FILE *f, const fig_panel *p)
{
	size_t i;

	for (i = 0; i < p->nspan; i++) {
		const fig_span *s = &p->span[i];
		double a, b, x, y, w, h;

		if (s->horizontal) {
			a = fig_px_y(p, s->hi);
			b = fig_px_y(p, s->lo);
			x = p->left;
			w = p->w;
			y = fmax(a, p->top);
			h = fmin(b, p->top + p->h) - y;
		} else {
			a = fig_px_x(p, s->lo);
			b = fig_px_x(p, s->hi);
			y = p->top;
			h = p->h;
			x = fmax(a, p->left);
			w = fmin(b, p->left + p->w) - x;
		}
		if (!(w > 0 && h > 0))
			continue;
		fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		    "height=\"%.2f\" style=\"stroke:none;fill:", x, y, w, h);
		colour(f, s->colour);
		fprintf(f, ";fill-opacity:%g\"/>\n", s->opacity);
	}
}

/* v rounded to the hundredth that %.2f writes: a tile's far edge, as
 * written, is then its neighbour's near one. */
static double
cent(double v)
{
	return round(v * 100) / 100;
}

void
fig_svg_tile(FILE *f, double x0, double y0, double x1, double y1,
    fig_rgb c)
{
	double a = cent(fmin(x0, x1)), b = cent(fmin(y0, y1));

	fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
	    "style=\"stroke:none;shape-rendering:crispEdges;fill:", a, b,
	    cent(fmax(x0, x1)) - a, cent(fmax(y0, y1)) - b);
	colour(f, c);
	fputs("\"/>\n", f);
}

static int
draw_image(FILE *f, const fig_panel *p)
{
	const fig_image *im = p->image;
	size_t i, j;

	if (im == NULL)
		return 0;
	if (im->nx * im->ny > FIG_IMAGE_CELLS)
		return fig_svg_image_png(f, p);
	for (j = 0; j < im->ny; j++) {
		double y0 = fig_px_y(p, im->ye[j + 1]), y1 = fig_px_y(p,
		    im->ye[j]);

		for (i = 0; i < im->nx; i++) {
			double v = im->v[j * im->nx + i];
			double x0 = fig_px_x(p, im->xe[i]);
			double x1 = fig_px_x(p, im->xe[i + 1]);

			if (!isfinite(v) || !isfinite(x0) || !isfinite(x1))
				continue;
			fig_svg_tile(f, x0, y0, x1, y1, fig_ramp((v - im->vlo) /
			    (im->vhi - im->vlo)));
		}
	}
	return 0;
}

static void
draw_grid(FILE *f, const fig_panel *p)
{
	size_t i;

	fputs("<g style=\"stroke:" GRID ";stroke-width:1;fill:none\">\n", f);
	for (i = 0; i < p->x.nticks; i++)
		if (p->x.tick_label[i][0] != '\0' && p->image == NULL)
			fprintf(f, "<path d=\"M %.2f %.2f L %.2f %.2f\"/>\n",
			    fig_px_x(p, p->x.tick[i]), p->top, fig_px_x(p,
			    p->x.tick[i]), p->top + p->h);
	for (i = 0; i < p->y.nticks; i++)
		if (p->y.tick_label[i][0] != '\0' && p->image == NULL &&
		    !p->y.fixed)
			fprintf(f, "<path d=\"M %.2f %.2f L %.2f %.2f\"/>\n",
			    p->left, fig_px_y(p, p->y.tick[i]), p->left + p->w,
			    fig_px_y(p, p->y.tick[i]));
	fputs("</g>\n", f);
}

/* A point of a curve alone between gaps, which a line cannot show: a
 * dot of the curve's colour. */
static void
lone_points(FILE *f, const fig_panel *p, const fig_curve *c)
{
	size_t k;

#define IN(j) (isfinite(fig_px_x(p, c->x[j])) && isfinite(c->y[j]) && \
	isfinite(fig_px_y(p, c->y[j])))
	for (k = 0; k < c->n; k++) {
		if (!IN(k) || (k > 0 && IN(k - 1)) || (k + 1 < c->n &&
		    IN(k + 1)))
			continue;
		fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%g\" "
		    "style=\"stroke:none;fill:", fig_px_x(p, c->x[k]),
		    fig_px_y(p, c->y[k]), c->width + 0.5);
		colour(f, c->colour);
		fputs("\"/>\n", f);
	}
#undef IN
}

static void
draw_curves(FILE *f, const fig_panel *p, const char *pre, size_t id)
{
	size_t i;

	fprintf(f, "<g clip-path=\"url(#%sbox%zu)\">\n", pre, id);
	for (i = 0; i < p->ncurve; i++) {
		const fig_curve *c = &p->curve[i];

		fputs("<path style=\"fill:none;stroke:", f);
		colour(f, c->colour);
		fprintf(f, ";stroke-width:%g;stroke-linejoin:round;%s\" d=\"",
		    c->width, dash_of(c->dash));
		path_d(f, p, c->x, c->y, c->n);
		fputs("\"/>\n", f);
		lone_points(f, p, c);
	}
	for (i = 0; i < p->nline; i++) {
		const fig_line *l = &p->line[i];
		double y0 = isfinite(l->y0) ? fig_px_y(p, l->y0) : p->top + p->h;
		double y1 = isfinite(l->y1) ? fig_px_y(p, l->y1) : p->top;

		fputs("<path style=\"fill:none;stroke:", f);
		colour(f, l->colour);
		fprintf(f, ";stroke-width:%g;%s\" d=\"M %.2f %.2f L %.2f "
		    "%.2f\"/>\n", l->width, dash_of(l->dash), fig_px_x(p,
		    l->x0), y0, fig_px_x(p, l->x1), y1);
	}
	fputs("</g>\n", f);
}

void
fig_svg_mark(FILE *f, enum fig_mark shape, double x, double y, double s)
{
	double r = s / 2;

	switch (shape) {
	case FIG_CIRCLE:
		fprintf(f, "M %.2f %.2f A %.2f %.2f 0 1 0 %.2f %.2f A %.2f "
		    "%.2f 0 1 0 %.2f %.2f Z", x - r, y, r, r, x + r, y, r, r,
		    x - r, y);
		break;
	case FIG_DIAMOND:
		fprintf(f, "M %.2f %.2f L %.2f %.2f L %.2f %.2f L %.2f %.2f Z",
		    x, y - r * 1.2, x + r, y, x, y + r * 1.2, x - r, y);
		break;
	case FIG_TRIANGLE:
		fprintf(f, "M %.2f %.2f L %.2f %.2f L %.2f %.2f Z", x, y - r,
		    x + r, y + r, x - r, y + r);
		break;
	case FIG_TRI_DOWN:
		/* A peak: pointing down at its top, standing above it. */
		fprintf(f, "M %.2f %.2f L %.2f %.2f L %.2f %.2f Z", x, y - 2,
		    x + r * 0.8, y - 2 - 1.6 * r, x - r * 0.8,
		    y - 2 - 1.6 * r);
		break;
	case FIG_SQUARE:
		fprintf(f, "M %.2f %.2f h %.2f v %.2f h %.2f Z", x - r, y - r,
		    s, s, -s);
		break;
	default:
		fprintf(f, "M %.2f %.2f L %.2f %.2f M %.2f %.2f L %.2f %.2f",
		    x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r);
		break;
	}
}

static void
draw_markers(FILE *f, const fig_panel *p)
{
	size_t i;

	for (i = 0; i < p->nmarker; i++) {
		const fig_marker *k = &p->marker[i];
		double x = fig_px_x(p, k->x), y = fig_px_y(p, k->y);

		if (!isfinite(x) || !isfinite(y))
			continue;
		if (k->shape == FIG_CIRCLE) {
			fprintf(f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" "
			    "style=\"stroke:none;fill:", x, y, k->size / 2);
			colour(f, k->colour);
			fputs("\">", f);
		} else {
			fputs("<path style=\"stroke:none;fill:", f);
			colour(f, k->colour);
			if (k->shape == FIG_CROSS) {
				fputs(";stroke-width:1.5;stroke:", f);
				colour(f, k->colour);
			}
			fputs("\" d=\"", f);
			fig_svg_mark(f, k->shape, x, y, k->size);
			fputs("\">", f);
		}
		if (k->tip != NULL) {
			fputs("<title>", f);
			rail_xml_escape(f, k->tip);
			fputs("</title>", f);
		}
		fputs(k->shape == FIG_CIRCLE ? "</circle>\n" : "</path>\n", f);
	}
}

/* The document, with its XML declaration when decl; every id (the panels'
 * clip paths) begins with pre. */
static int
write_doc(const fig_model *m, FILE *f, int decl, const char *pre)
{
	const char *title = m->title;
	size_t i;

	if (title == NULL && m->npanel > 0)
		title = m->panel[0]->title;
	if (decl)
		fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
	fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" "
	    "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"%d\" "
	    "height=\"%d\" viewBox=\"0 0 %d %d\" role=\"img\" "
	    "font-family=\"" FONT_FAMILY "\" aria-label=\"", m->width,
	    m->height, m->width, m->height);
	rail_xml_escape(f, title != NULL ? title : "");
	fputs("\">\n<title>", f);
	rail_xml_escape(f, title != NULL ? title : "");
	fputs("</title>\n<desc>", f);
	rail_xml_escape(f, m->desc != NULL ? m->desc : "");
	fputs("</desc>\n", f);
	fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" "
	    "style=\"fill:rgb(100%%,100%%,100%%);stroke:none\"/>\n", m->width,
	    m->height);
	for (i = 0; i < m->npanel; i++) {
		const fig_panel *p = m->panel[i];

		fprintf(f, "<g class=\"panel\">\n<clipPath id=\"%sbox%zu\">"
		    "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		    "height=\"%.2f\"/></clipPath>\n", pre, i, p->left, p->top,
		    p->w, p->h);
		draw_spans(f, p);
		if (draw_image(f, p) < 0)
			return -1;
		draw_grid(f, p);
		fprintf(f, "<g clip-path=\"url(#%sbox%zu)\">\n", pre, i);
		draw_bands(f, p);
		fputs("</g>\n", f);
		draw_curves(f, p, pre, i);
		fprintf(f, "<g clip-path=\"url(#%sbox%zu)\">\n", pre, i);
		draw_markers(f, p);
		fputs("</g>\n", f);
		fig_svg_axes(f, m, p);
		fputs("</g>\n", f);
	}
	fputs("</svg>\n", f);
	if (fflush(f) != 0 || ferror(f))
		return rail_fail("writing the picture: %s", strerror(errno));
	return 0;
}

int
fig_svg_write(const fig_model *m, FILE *f)
{
	return write_doc(m, f, 1, "");
}

int
fig_svg_inline(const fig_model *m, FILE *f, const char *id_prefix)
{
	const char *s;

	/* An id's characters only (XML names), nothing to escape. */
	for (s = id_prefix; s != NULL && *s != '\0'; s++)
		if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') ||
		    (*s >= '0' && *s <= '9') || *s == '-' || *s == '_' ||
		    *s == '.'))
			return rail_fail("id prefix \"%s\": letters, digits, "
			    "'-', '_' and '.' only", id_prefix);
	return write_doc(m, f, 0, id_prefix != NULL ? id_prefix : "");
}

char *
fig_svg_string(const fig_model *m, size_t *len)
{
	char *buf = NULL;
	size_t n = 0;
	FILE *f = open_memstream(&buf, &n);
	int rc;

	if (f == NULL) {
		rail_fail("out of memory");
		return NULL;
	}
	rc = write_doc(m, f, 1, "");
	if (fclose(f) != 0 || rc != 0) {
		free(buf);
		if (rc == 0)
			rail_fail("out of memory");
		return NULL;
	}
	if (len != NULL)
		*len = n;
	return buf;
}

void
fig_svg_text(FILE *f, double x, double y, double size, const char *anchor,
    int rot, fig_rgb c, const char *s)
{
	text(f, x, y, size, anchor, rot, c, s);
}

void
fig_svg_colour(FILE *f, fig_rgb c)
{
	colour(f, c);
}

const char *
fig_svg_dash(enum fig_dash d)
{
	return dash_of(d);
}
