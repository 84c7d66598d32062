/*
 * SVG charts as text.  Coordinates are written with one decimal (a tenth
 * of a pixel is below what a screen shows), points outside the box are
 * clamped to its edge so that a curve never draws over the labels, and
 * each text is measured by a fixed width per character (0.6 em, about
 * that of the sans-serif fonts at hand), enough to keep titles and
 * legends inside the picture.
 */
#include "svg.h"
#include "utf8.h"
#include "xml.h"

#include <math.h>
#include <string.h>

#define FONT 12.0		/* px, the labels' size */
#define CHAR_W (0.6 * FONT)	/* the width reckoned per character */

void
rail_svg_escape(FILE *f, const char *s)
{
	rail_xml_escape(f, s);
}

void
rail_svg_begin(svg_chart *c, FILE *f, int width, int height, int right,
    const char *label)
{
	memset(c, 0, sizeof *c);
	c->f = f;
	c->width = width;
	c->height = height;
	c->left = 64;
	c->top = 30;
	c->w = width - c->left - 16 - right;
	c->h = height - c->top - 46;
	if (c->w < 20)
		c->w = 20;
	if (c->h < 20)
		c->h = 20;
	fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
	    "height=\"%d\" viewBox=\"0 0 %d %d\" role=\"img\" aria-label=\"",
	    width, height, width, height);
	rail_svg_escape(f, label);
	fputs("\"><title>", f);
	rail_svg_escape(f, label);
	fputs("</title>\n", f);
	fprintf(f, "<rect class=\"bg\" x=\"0\" y=\"0\" width=\"%d\" "
	    "height=\"%d\"/>\n", width, height);
}

void
rail_svg_end(svg_chart *c)
{
	fputs("</svg>\n", c->f);
}

double
rail_svg_tick_step(double lo, double hi, int n)
{
	double r = (hi - lo) / (n > 0 ? n : 1), p, m;

	if (!(r > 0) || !isfinite(r))
		return 1;
	p = pow(10, floor(log10(r)));
	m = r / p;
	return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

double
rail_svg_x(const svg_chart *c, double x)
{
	double v = c->left + (x - c->x0) / (c->x1 - c->x0) * c->w;

	return fmin(fmax(v, c->left), c->left + c->w);
}

double
rail_svg_y(const svg_chart *c, double y)
{
	double v = c->top + (c->y1 - y) / (c->y1 - c->y0) * c->h;

	return fmin(fmax(v, c->top), c->top + c->h);
}

void
rail_svg_text(svg_chart *c, double x, double y, double rot, const char *anchor,
    const char *cls, const char *s)
{
	fprintf(c->f, "<text class=\"%s\" x=\"%.1f\" y=\"%.1f\" "
	    "text-anchor=\"%s\"", cls, x, y, anchor);
	if (rot != 0)
		fprintf(c->f, " transform=\"rotate(%g %.1f %.1f)\"", rot, x, y);
	fputc('>', c->f);
	rail_svg_escape(c->f, s);
	fputs("</text>\n", c->f);
}

/* A tick label: as few digits as the step needs. */
static void
tick_label(char *buf, size_t size, double v, double step)
{
	int d = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);

	if (fabs(v) < 1e-12 * step)
		v = 0;
	snprintf(buf, size, "%.*f", d > 6 ? 6 : d, v);
}

void
rail_svg_axes(svg_chart *c, double x0, double x1, double y0, double y1,
    const char *xlabel, const char *ylabel, const char *title)
{
	double s, v, px, k0;
	char buf[64], t[512];
	size_t maxc;
	int kt;

	/* A range of nan or infinities (a table of nan) is [0, 1]; an empty
	 * one or one too narrow for its own magnitude gets a width. */
	if (!isfinite(x0) || !isfinite(x1))
		x0 = 0, x1 = 1;
	if (!isfinite(y0) || !isfinite(y1))
		y0 = 0, y1 = 1;
	if (!(x1 - x0 > 1e-9 * fmax(fabs(x0), fabs(x1))))
		x1 = x0 + fmax(1, 1e-6 * fabs(x0));
	if (!(y1 - y0 > 1e-9 * fmax(fabs(y0), fabs(y1))))
		y1 = y0 + fmax(1, 1e-6 * fabs(y0));
	c->x0 = x0;
	c->x1 = x1;
	c->y0 = y0;
	c->y1 = y1;
	s = rail_svg_tick_step(x0, x1, (int)(c->w / 90) + 1);
	for (kt = 0, k0 = ceil(x0 / s); kt < SVG_MAX_TICKS &&
	    (v = (k0 + kt) * s) <= x1 + 1e-9 * s; kt++) {
		px = rail_svg_x(c, v);
		fprintf(c->f, "<line class=\"grid\" x1=\"%.1f\" y1=\"%.1f\" "
		    "x2=\"%.1f\" y2=\"%.1f\"/>\n", px, c->top, px, c->top + c->h);
		tick_label(buf, sizeof buf, v, s);
		rail_svg_text(c, px, c->top + c->h + 16, 0, "middle", "tick",
		    buf);
	}
	s = rail_svg_tick_step(y0, y1, (int)(c->h / 50) + 1);
	for (kt = 0, k0 = ceil(y0 / s); kt < SVG_MAX_TICKS &&
	    (v = (k0 + kt) * s) <= y1 + 1e-9 * s; kt++) {
		px = rail_svg_y(c, v);
		fprintf(c->f, "<line class=\"grid\" x1=\"%.1f\" y1=\"%.1f\" "
		    "x2=\"%.1f\" y2=\"%.1f\"/>\n", c->left, px, c->left + c->w,
		    px);
		tick_label(buf, sizeof buf, v, s);
		if (!c->no_yticks)
			rail_svg_text(c, c->left - 6, px + 4, 0, "end", "tick",
			    buf);
	}
	fprintf(c->f, "<rect class=\"frame\" x=\"%.1f\" y=\"%.1f\" "
	    "width=\"%.1f\" height=\"%.1f\"/>\n", c->left, c->top, c->w, c->h);
	rail_svg_text(c, c->left + c->w / 2, c->top + c->h + 36, 0, "middle",
	    "label", xlabel);
	rail_svg_text(c, 16, c->top + c->h / 2, -90, "middle", "label", ylabel);
	/* The title fits the picture's width, or ends in an ellipsis. */
	maxc = (size_t)((c->width - 8) / (CHAR_W * 1.1));
	snprintf(t, sizeof t, "%s", title);
	if (rail_utf8_len(t) > maxc && maxc > 4)
		/* In whole characters. */
		memcpy(t + rail_utf8_prefix(t, maxc - 1), "\xe2\x80\xa6", 4);
	rail_svg_text(c, c->width / 2.0, 19, 0, "middle", "title", t);
}

void
rail_svg_curve(svg_chart *c, const double *x, const double *y, size_t n,
    const char *cls)
{
	size_t i;
	int open = 0;

	for (i = 0; i < n; i++) {
		if (!isfinite(x[i]) || !isfinite(y[i]) || x[i] < c->x0 ||
		    x[i] > c->x1) {
			if (open)
				fputs("\"/>\n", c->f);
			open = 0;
			continue;
		}
		if (!open)
			fprintf(c->f, "<polyline class=\"%s\" points=\"", cls);
		fprintf(c->f, "%s%.1f,%.1f", open ? " " : "", rail_svg_x(c,
		    x[i]),
		    rail_svg_y(c, y[i]));
		open = 1;
	}
	if (open)
		fputs("\"/>\n", c->f);
}

void
rail_svg_band(svg_chart *c, const double *x, const double *lo, const double *hi,
    size_t n, const char *cls)
{
	size_t a = 0, b, k;

#define OK(i) (isfinite(x[i]) && isfinite(lo[i]) && isfinite(hi[i]) && \
    x[i] >= c->x0 && x[i] <= c->x1)
	while (a < n) {
		while (a < n && !OK(a))
			a++;
		for (b = a; b < n && OK(b); b++)
			;
		if (b - a >= 2) {
			fprintf(c->f, "<polygon class=\"%s\" points=\"", cls);
			for (k = a; k < b; k++)
				fprintf(c->f, "%.1f,%.1f ", rail_svg_x(c, x[k]),
				    rail_svg_y(c, hi[k]));
			for (k = b; k-- > a;)
				fprintf(c->f, "%.1f,%.1f%s", rail_svg_x(c,
				    x[k]),
				    rail_svg_y(c, lo[k]), k > a ? " " : "");
			fputs("\"/>\n", c->f);
		}
		a = b;
	}
#undef OK
}

void
rail_svg_xspan(svg_chart *c, double x0, double x1, const char *cls)
{
	double a = rail_svg_x(c, x0), b = rail_svg_x(c, x1);

	if (b > a)
		fprintf(c->f, "<rect class=\"%s\" x=\"%.1f\" y=\"%.1f\" "
		    "width=\"%.1f\" height=\"%.1f\"/>\n", cls, a, c->top, b - a,
		    c->h);
}

void
rail_svg_vline(svg_chart *c, double x, double ytop_px, const char *cls)
{
	double px;

	if (!(x >= c->x0 && x <= c->x1))
		return;
	px = rail_svg_x(c, x);
	fprintf(c->f, "<line class=\"%s\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" "
	    "y2=\"%.1f\"/>\n", cls, px, c->top + c->h, px,
	    isfinite(ytop_px) ? ytop_px : c->top);
}

static void
shape(FILE *f, double px, double py, const char *kind, const char *cls)
{
	if (strcmp(kind, "tri") == 0)
		fprintf(f, "<path class=\"%s\" d=\"M%.1f %.1fh10l-5 8z\"/>", cls,
		    px - 5, py - 11);
	else if (strcmp(kind, "cross") == 0)
		fprintf(f, "<path class=\"%s\" d=\"M%.1f %.1fl8 8m0 -8l-8 8\"/>",
		    cls, px - 4, py - 4);
	else
		fprintf(f, "<circle class=\"%s\" cx=\"%.1f\" cy=\"%.1f\" "
		    "r=\"3.5\"/>", cls, px, py);
}

void
rail_svg_marker(svg_chart *c, double x, double y, const char *kind,
    const char *cls, const char *tip)
{
	if (!isfinite(x) || !isfinite(y) || x < c->x0 || x > c->x1 ||
	    y < c->y0 || y > c->y1)
		return;
	fputs("<g>", c->f);
	if (tip != NULL) {
		fputs("<title>", c->f);
		rail_svg_escape(c->f, tip);
		fputs("</title>", c->f);
	}
	shape(c->f, rail_svg_x(c, x), rail_svg_y(c, y), kind, cls);
	fputs("</g>\n", c->f);
}

void
rail_svg_legend(svg_chart *c, int i, const char *kind, const char *cls,
    const char *text)
{
	double x = c->left + c->w + 14, y = c->leg_bottom ?
	    c->top + c->h - 8 - 18 * i : c->top + 8 + 18 * i;

	char key[64], t[256];
	size_t maxc;

	/* The sample carries the class "key" too, so that a picture's
	 * markers and lines can be counted apart from the legend's. */
	snprintf(key, sizeof key, "%s key", cls);
	cls = key;
	fprintf(c->f, "<g class=\"legend\">");
	if (strcmp(kind, "line") == 0)
		fprintf(c->f, "<line class=\"%s\" x1=\"%.1f\" y1=\"%.1f\" "
		    "x2=\"%.1f\" y2=\"%.1f\"/>", cls, x, y, x + 22, y);
	else if (strcmp(kind, "band") == 0)
		fprintf(c->f, "<rect class=\"%s\" x=\"%.1f\" y=\"%.1f\" "
		    "width=\"22\" height=\"10\"/>", cls, x, y - 5);
	else
		shape(c->f, x + 11, strcmp(kind, "tri") == 0 ? y + 4 : y, kind,
		    cls);
	fprintf(c->f, "<text class=\"tick\" x=\"%.1f\" y=\"%.1f\">", x + 28,
	    y + 4);
	/* Never past the picture's right edge: a longer text ends in an
	 * ellipsis (its whole in a <title>). */
	maxc = (size_t)((c->width - x - 30) / CHAR_W);
	if (rail_utf8_len(text) > maxc && maxc > 4) {
		/* Its start and its end: names of a campaign differ at
		 * their ends (pass10/ch2, pass10/ch3). */
		rail_utf8_abbrev(t, sizeof t, text, maxc, "\xe2\x80\xa6");
		rail_svg_escape(c->f, t);
		fputs("<title>", c->f);
		rail_svg_escape(c->f, text);
		fputs("</title>", c->f);
	} else
		rail_svg_escape(c->f, text);
	fputs("</text></g>\n", c->f);
}

void
rail_svg_rect_px(svg_chart *c, double x, double y, double w, double h,
    const char *fill)
{
	fprintf(c->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
	    "height=\"%.1f\" fill=\"%s\"/>\n", x, y, w, h, fill);
}
