/*
 * What fig_svg.c and fig_svg_axes.c share: the SVG's text, colour, dash
 * and marker spellings, and the axes of a panel.  Not installed.
 */
#ifndef RAIL_FIG_SVG_PRIVATE_H
#define RAIL_FIG_SVG_PRIVATE_H

#include <stdio.h>

#include "figure.h"

/* rail_ names (figure.h). */
#define fig_svg_axes rail_fig_svg_axes
#define fig_svg_colour rail_fig_svg_colour
#define fig_svg_dash rail_fig_svg_dash
#define fig_svg_mark rail_fig_svg_mark
#define fig_svg_image_png rail_fig_svg_image_png
#define fig_svg_text rail_fig_svg_text
#define fig_svg_tile rail_fig_svg_tile

/* A <text> at (x, y) px, anchored start|middle|end, rotated rot degrees
 * counter-clockwise, filled with c, s escaped. */
void fig_svg_text(FILE *f, double x, double y, double size,
    const char *anchor, int rot, fig_rgb c, const char *s);
/* c as rgb(R%,G%,B%). */
void fig_svg_colour(FILE *f, fig_rgb c);
/* The stroke-dasharray of a dash, as a style property ("" when solid). */
const char *fig_svg_dash(enum fig_dash d);
/* A marker's path data centred at (x, y), s px across. */
void fig_svg_mark(FILE *f, enum fig_mark shape, double x, double y,
    double s);
/* A <rect> from (x0, y0) to (x1, y1) px filled with c, a tile of a
 * waterfall or of its colour bar: its edges unsmoothed and written as its
 * neighbours' are, so that two tiles that share an edge share its pixels
 * out with no blend of white (a seam) between them. */
void fig_svg_tile(FILE *f, double x0, double y0, double x1, double y1,
    fig_rgb c);
/* More cells than this in a waterfall: drawn as one PNG <image>
 * (fig_image.c) rather than a <rect> each. */
#define FIG_IMAGE_CELLS 20000
/* The panel's image sampled at its box's pixels, a PNG in a data: URL. */
int fig_svg_image_png(FILE *f, const fig_panel *p);
/* The frame, ticks and their labels, axis titles, the panel's title,
 * its labels, legend and colour bar. */
void fig_svg_axes(FILE *f, const fig_model *m, const fig_panel *p);

#endif
