/*
 * Small SVG charts written as text, for pages that carry their pictures
 * inline (railreport -o FILE.html): axes with round ticks, curves, bands,
 * markers and labels, every text a <text> element, escaped.  Colours and
 * line styles are CSS classes that the page defines.  Not installed.
 */
#ifndef RAIL_SVG_H
#define RAIL_SVG_H

#include <stdio.h>

/* The escaped form of s for HTML or XML text and attribute values. */
void rail_svg_escape(FILE *f, const char *s);

typedef struct {
	FILE *f;
	double x0, x1, y0, y1;	/* world ranges */
	double left, top, w, h;	/* the plot box, px */
	int width, height;	/* the picture, px */
	int no_yticks;		/* the y axis without tick labels */
	int leg_bottom;		/* legend entries counted up from the bottom */
} svg_chart;

/*
 * Open a picture of width x height px with a plot box leaving room for the
 * tick labels and axis labels; role="img" with label as its accessible
 * name and <title>.  The world ranges are set by rail_svg_axes.
 */
void rail_svg_begin(svg_chart *c, FILE *f, int width, int height, int right,
    const char *label);
void rail_svg_end(svg_chart *c);

/* Round ticks: the step of about n ticks over [lo, hi]. */
double rail_svg_tick_step(double lo, double hi, int n);
/* No axis draws more ticks than this, whatever its range. */
#define SVG_MAX_TICKS 100

/* World to px. */
double rail_svg_x(const svg_chart *c, double x);
double rail_svg_y(const svg_chart *c, double y);

/* The ranges, the grid, the frame, the ticks and their labels, the axis
 * labels and the title (shortened with an ellipsis to fit the width). */
void rail_svg_axes(svg_chart *c, double x0, double x1, double y0, double y1,
    const char *xlabel, const char *ylabel, const char *title);

/* A curve through the finite points (broken at nan); clipped to the box. */
void rail_svg_curve(svg_chart *c, const double *x, const double *y, size_t n,
    const char *cls);
/* The band between lo and hi (one polygon per finite run). */
void rail_svg_band(svg_chart *c, const double *x, const double *lo,
    const double *hi, size_t n, const char *cls);
/* A rectangle from x0 to x1 over the whole height (the band of interest). */
void rail_svg_xspan(svg_chart *c, double x0, double x1, const char *cls);
/* A vertical line at x from the bottom to y_top px (NAN: the top). */
void rail_svg_vline(svg_chart *c, double x, double ytop_px, const char *cls);
/* Markers: "tri" (a peak, pointing down at its top), "dot", "cross". */
void rail_svg_marker(svg_chart *c, double x, double y, const char *shape,
    const char *cls, const char *tip);
/* Text at px, rotated by rot degrees, anchored start|middle|end. */
void rail_svg_text(svg_chart *c, double x, double y, double rot,
    const char *anchor, const char *cls, const char *s);
/* Legend entries in a column right of the box: kind "line", "band",
 * "tri", "dot", "cross"; entry i of n. */
void rail_svg_legend(svg_chart *c, int i, const char *kind, const char *cls,
    const char *text);
/* An axis-aligned rectangle in px, with a fill colour (waterfalls). */
void rail_svg_rect_px(svg_chart *c, double x, double y, double w, double h,
    const char *fill);

#endif
