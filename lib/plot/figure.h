/*
 * The figure model: what a picture shows, built by pure functions and
 * drawn by one back-end.  A figure (fig_model) is a picture of width x
 * height px holding panels; a panel has two axes (linear or logarithmic,
 * their ticks and tick labels chosen once, by fig_axis_ticks), and the
 * things drawn in it, in world coordinates: curves, bands, spans (the band
 * of interest), straight lines (solid, dashed, dotted), markers (circle,
 * diamond, triangle, ...), labels with a placement that overlaps no curve,
 * no other label and no legend (fig_place_labels), a legend (at most
 * FIG_LEGEND_MAX entries, then "+N more"), a title, and an image (a
 * waterfall: a grid of values as colours) with its colour bar.
 *
 * Nothing here draws or keeps state outside the model: a model can be
 * built, laid out and inspected without writing a byte (tests/plot/
 * test_figure.c), and two threads may build and draw two models at once.
 *
 * How a caller makes a picture:
 *
 *	fig_model *m = fig_new(1000, 650);
 *	fig_panel *p = fig_add_panel(m);		   one panel, whole
 *	fig_panel_title(p, "run01/ch1 72.0 km/h");
 *	fig_axis_set(&p->x, "Frequency (Hz)", 20, 2000, 1);  log x
 *	fig_axis_set(&p->y, "PSD (dB re 1 m2 s-4 Hz-1)", -80, -20, 0);
 *	fig_add_band(p, f, lo, hi, n, FIG_RGB(200, 200, 230), NULL);
 *	fig_add_curve(p, f, db, n, FIG_RGB(0, 90, 180), FIG_SOLID, "run01");
 *	fig_add_marker(p, 512, -31, FIG_TRI_DOWN, FIG_PEAK_RGB, "512 Hz");
 *	fig_add_label(p, 512, -31, "512 Hz");
 *	fig_layout(m);		  boxes, ticks, label places, legend cut
 *				  (fig_panel_box first, to reckon in px)
 *	fig_svg_write(m, stdout) / fig_svg_string(m, &len) / fig_raster(...)
 *	fig_free(m);
 *
 * A PSD of records, a speed scatter, a waterfall and a campaign's median
 * are such models; rail_plot_model (plot_model.h, the panels' table in
 * plot.c) builds them from railplot's records and options, so that
 * railplot and railreport can ask for exactly the same figure.  Text widths are estimated
 * glyph by glyph (fig_text_width): a CJK glyph as about two Latin ones.
 *
 * The SVG is the one drawing (fig_svg.c): real <text> elements, with
 * <title> and <desc>.  PNG and PDF are that SVG rasterised by librsvg onto
 * cairo (fig_raster.c), so that every picture is drawn once.  Not
 * installed.
 */
#ifndef RAIL_FIGURE_H
#define RAIL_FIGURE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/*
 * Every global name of librail is rail_ (tests/lib/exports.py): the
 * functions are rail_fig_*, called by their short names.
 */
#define fig_add_band rail_fig_add_band
#define fig_add_curve rail_fig_add_curve
#define fig_add_label rail_fig_add_label
#define fig_add_legend rail_fig_add_legend
#define fig_add_line rail_fig_add_line
#define fig_add_marker rail_fig_add_marker
#define fig_add_panel rail_fig_add_panel
#define fig_add_span rail_fig_add_span
#define fig_axis_fixed_ticks rail_fig_axis_fixed_ticks
#define fig_axis_set rail_fig_axis_set
#define fig_axis_ticks rail_fig_axis_ticks
#define fig_desc_add rail_fig_desc_add
#define fig_fit_text rail_fig_fit_text
#define fig_format_of rail_fig_format_of
#define fig_free rail_fig_free
#define fig_grid rail_fig_grid
#define fig_last_label rail_fig_last_label
#define fig_layout rail_fig_layout
#define fig_legend_build rail_fig_legend_build
#define fig_legend_width rail_fig_legend_width
#define fig_new rail_fig_new
#define fig_panel_box rail_fig_panel_box
#define fig_panel_title rail_fig_panel_title
#define fig_place_labels rail_fig_place_labels
#define fig_px_x rail_fig_px_x
#define fig_px_y rail_fig_px_y
#define fig_ramp rail_fig_ramp
#define fig_raster rail_fig_raster
#define fig_set_image rail_fig_set_image
#define fig_strdup rail_fig_strdup
#define fig_svg_inline rail_fig_svg_inline
#define fig_svg_string rail_fig_svg_string
#define fig_svg_write rail_fig_svg_write
#define fig_text_width rail_fig_text_width
#define fig_tick_step rail_fig_tick_step
#define fig_title_room rail_fig_title_room
#define fig_write_file rail_fig_write_file

/* Colours: 0xRRGGBB. */
typedef uint32_t fig_rgb;
#define FIG_RGB(r, g, b) ((fig_rgb)(((r) << 16) | ((g) << 8) | (b)))
/* The peaks' fill, drawn with nothing else (a picture's peaks can be
 * counted): RAIL_PLOT_PEAK_RGB; the unexplained peaks of a scatter. */
#define FIG_PEAK_RGB FIG_RGB(204, 0, 102)
#define FIG_UNEXP_RGB FIG_RGB(224, 80, 0)

enum fig_dash { FIG_SOLID, FIG_DASHED, FIG_DOTTED };
enum fig_mark {
	FIG_CIRCLE, FIG_DIAMOND, FIG_TRIANGLE, FIG_TRI_DOWN, FIG_SQUARE,
	FIG_CROSS
};

/* No axis has more ticks than this. */
#define FIG_MAX_TICKS 64
/* A legend shows at most this many entries, then "+N more". */
#define FIG_LEGEND_MAX 12
/* A cell narrower than this (px), and at least FIG_LEGEND_UNDER_H high,
 * has its legend under the box. */
#define FIG_LEGEND_UNDER 600
#define FIG_LEGEND_UNDER_H 250

typedef struct {
	const char *title;	/* the axis label (borrowed; may be NULL) */
	double lo, hi;		/* the world range shown */
	int log;		/* logarithmic (lo > 0) */
	/* Set by fig_axis_ticks: */
	size_t nticks;
	double tick[FIG_MAX_TICKS];	/* world values, lo <= t <= hi */
	char tick_label[FIG_MAX_TICKS][24];
	int minor;		/* log: tick at 2..9 x 10^k as well (unlabelled
				 * ones have an empty label) */
	int fixed;		/* ticks given (fig_axis_fixed_ticks) */
} fig_axis;

typedef struct {
	double *x, *y;		/* owned copies; NAN breaks the line */
	size_t n;
	fig_rgb colour;
	double width;		/* px */
	enum fig_dash dash;
	const char *legend;	/* NULL: not in the legend (copied) */
} fig_curve;

typedef struct {
	double *x, *lo, *hi;	/* owned copies; a non-finite point breaks it */
	size_t n;
	fig_rgb colour;
	double opacity;
	const char *legend;
} fig_band;

/* A vertical strip x0..x1 over the whole height (the band of interest),
 * or (horizontal) y0..y1 over the whole width. */
typedef struct {
	double lo, hi;
	int horizontal;
	fig_rgb colour;
	double opacity;
	const char *legend;
} fig_span;

/* A straight line between two world points (NAN y: the box's edge). */
typedef struct {
	double x0, y0, x1, y1;
	fig_rgb colour;
	double width;
	enum fig_dash dash;
	const char *legend;
} fig_line;

typedef struct {
	double x, y;
	enum fig_mark shape;
	double size;		/* px across */
	fig_rgb colour;
	const char *tip;	/* <title> of the marker, or NULL */
	const char *legend;	/* entry text for the first of a kind */
} fig_marker;

/* A label attached to a world point; fig_place_labels sets where it is
 * drawn (px, its box) so that it overlaps nothing. */
typedef struct {
	double x, y;		/* the point it names (world) */
	const char *text;
	fig_rgb colour;
	double size;		/* font px */
	int rot;		/* 0, or 90: reading upwards (a line's label) */
	int fixed;		/* placed by the caller (px, py, box set) */
	/* Set by fig_place_labels: */
	int placed;		/* 0: no room anywhere (not drawn) */
	double px, py;		/* the text's anchor (middle, baseline) */
	double bx0, by0, bx1, by1;	/* its box, px */
} fig_label;

/* A waterfall: nx x ny values (row-major, row j at y edges ye[j]..
 * ye[j+1], column i at xe[i]..xe[i+1]) shown as colours from the
 * viridis-like ramp over vlo..vhi, with a colour bar titled bar_title. */
typedef struct {
	double *v, *xe, *ye;	/* owned */
	size_t nx, ny;
	double vlo, vhi;
	const char *bar_title;
	fig_axis bar;		/* the colour bar's axis (ticks by layout) */
	const char *const *row_label; /* ny labels, or NULL (copied) */
} fig_image;

typedef struct {
	char kind;		/* 'l' line, 'b' band, 'm' marker */
	fig_rgb colour;
	enum fig_dash dash;
	enum fig_mark shape;
	const char *text;
} fig_legend_entry;

typedef struct fig_panel {
	const char *title;
	fig_axis x, y;
	/* the plot box, px (fig_layout) */
	double left, top, w, h;
	fig_curve *curve;	size_t ncurve;
	fig_band *band;		size_t nband;
	fig_span *span;		size_t nspan;
	fig_line *line;		size_t nline;
	fig_marker *marker;	size_t nmarker;
	fig_label *label;	size_t nlabel;
	fig_image *image;	/* or NULL */
	/* Every legend entry, in the order the things were added (an
	 * element's legend text, each text once). */
	fig_legend_entry *entry;
	size_t nentry;
	/* The legend as drawn (fig_layout): at most FIG_LEGEND_MAX entries
	 * and, when more, a last "+N more". */
	fig_legend_entry legend[FIG_LEGEND_MAX + 1];
	size_t nlegend, legend_more;
	double lx0, ly0, lx1, ly1;	/* the legend's box, px */
	int legend_off;		/* no legend */
	/* The legend's texts as drawn: shortened (start and end kept, "..."
	 * between) so that the legend takes at most 40 % of the cell, or,
	 * under the box, the cell's width. */
	char legend_text[FIG_LEGEND_MAX + 1][160];
	int boxed;		/* the box was set by fig_panel_box: kept */
	double font;		/* font px of this panel (0: the model's) */
	double right_extra;	/* px kept free right of the legend */
	/* In a cell narrower than FIG_LEGEND_UNDER px and at least
	 * FIG_LEGEND_UNDER_H high the legend is under the box (its texts
	 * whole), in legend_cols columns, legend_h px high, its font smaller
	 * (to 0.62 em) while it would take more than 30 % of the cell's
	 * height (fig_legend_width). */
	int legend_under;
	size_t legend_cols;
	double legend_h;
	double legend_font;	/* its font px (fig_legend_width; 0: 0.85 of
				 * the panel's) */
} fig_panel;

typedef struct fig_model {
	int width, height;	/* px (points in PDF) */
	double font;		/* font px of tick labels (titles scale) */
	const char *title;	/* <title> of the SVG, or NULL: the first
				 * panel's */
	char *desc;		/* <desc>: the picture's text, for search */
	fig_panel **panel;
	size_t npanel;
	size_t nx, ny;		/* the grid of panels */
	/* Everything the builders copied, freed with the model. */
	char **str;
	size_t nstr;
	int failed;		/* an allocation failed: fig_layout fails */
} fig_model;

/* A new empty model of width x height px; NULL (rail_error) when out of
 * memory.  Panels are laid in a grid of nx x ny (fig_grid). */
fig_model *fig_new(int width, int height);
void fig_free(fig_model *m);
void fig_grid(fig_model *m, size_t nx, size_t ny);
/* The builders copy what they are given; they return NULL or -1 when out
 * of memory (and mark the model failed). */
fig_panel *fig_add_panel(fig_model *m);
const char *fig_strdup(fig_model *m, const char *s);
int fig_desc_add(fig_model *m, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void fig_panel_title(fig_model *m, fig_panel *p, const char *title);
void fig_axis_set(fig_model *m, fig_axis *a, const char *title, double lo,
    double hi, int log);
int fig_add_curve(fig_model *m, fig_panel *p, const double *x,
    const double *y, size_t n, fig_rgb c, enum fig_dash dash,
    const char *legend);
int fig_add_band(fig_model *m, fig_panel *p, const double *x,
    const double *lo, const double *hi, size_t n, fig_rgb c,
    const char *legend);
int fig_add_span(fig_model *m, fig_panel *p, double lo, double hi,
    int horizontal, fig_rgb c, const char *legend);
int fig_add_line(fig_model *m, fig_panel *p, double x0, double y0,
    double x1, double y1, fig_rgb c, enum fig_dash dash,
    const char *legend);
int fig_add_marker(fig_model *m, fig_panel *p, double x, double y,
    enum fig_mark shape, fig_rgb c, const char *tip, const char *legend);
int fig_add_label(fig_model *m, fig_panel *p, double x, double y,
    const char *text, fig_rgb c);
/* The last label added, or NULL (to set rot, size or a fixed place). */
fig_label *fig_last_label(fig_panel *p);
/* Ticks given by the caller (the waterfall's rows): n values with their
 * labels (copied); fig_layout keeps them. */
int fig_axis_fixed_ticks(fig_model *m, fig_axis *a, const double *v,
    const char *const *label, size_t n);
/* A legend entry of its own (an element added with a legend text makes
 * one too). */
int fig_add_legend(fig_model *m, fig_panel *p, char kind, fig_rgb c,
    enum fig_dash dash, enum fig_mark shape, const char *text);
/* Take over v (nx*ny values), xe (nx+1) and ye (ny+1), malloc'd. */
int fig_set_image(fig_model *m, fig_panel *p, double *v, double *xe,
    double *ye, size_t nx, size_t ny, double vlo, double vhi,
    const char *bar_title);

/* --- pure layout (figure.c, fig_ticks.c, fig_labels.c) ---------------- */

/* Width in px of s at font px size: glyph by glyph, a wide (CJK) glyph
 * as 1.1 em, narrow Latin letters 0.33 em, others 0.62 em (capitals
 * 0.72, m/w/M/W/@/% 0.9), a combining mark nothing. */
double fig_text_width(const char *s, double size);
/* Round ticks of a: linear, a step of 1, 2 or 5 x 10^k giving about
 * target ticks; logarithmic, one per decade (with 2 and 5 when fewer than
 * three decades show; a label every few decades when more than target
 * show, and no minor ticks beyond six); labels in %g of the value. */
void fig_axis_ticks(fig_axis *a, int target);
/* The step of about n ticks over [lo, hi] (1, 2 or 5 x 10^k). */
double fig_tick_step(double lo, double hi, int n);
/* World to px in panel p (log axes by log10); NAN for a value that the
 * axis cannot show. */
double fig_px_x(const fig_panel *p, double x);
double fig_px_y(const fig_panel *p, double y);
/* The legend of p: its entries in order of adding, the first
 * FIG_LEGEND_MAX - 1 and "+N more" when they are more than
 * FIG_LEGEND_MAX (or than the box's height holds); its box right of the
 * plot box, outside it, where it hides no curve. */
void fig_legend_build(fig_panel *p, double font);
/* The legend's width in px right of the box (0 without one, or when it
 * is under the box: p->legend_under, p->legend_h), its texts shortened
 * to fit; call after the entries are added. */
double fig_legend_width(const fig_model *m, fig_panel *p);
/* Set the box of panel p (the i-th) in its cell now, with room on its
 * right for the legend and extra px, so that a builder can reckon in px
 * (label rows, a y range that leaves them room) before the layout;
 * fig_layout keeps it. */
void fig_panel_box(const fig_model *m, size_t i, fig_panel *p, double extra);
/* Place p's labels: above their point, else higher rows, never over a
 * curve, a marker, another label or the legend, and inside the box. */
void fig_place_labels(fig_panel *p, double font);
/* Boxes, ticks, legend and labels of every panel; -1 when the model
 * failed (out of memory).  An axis's ticks (and the colour bar's) get
 * fewer while neighbouring labels, by fig_text_width across and their
 * height up the axis, would come closer than half an em: a larger linear
 * step; on a log axis no labels at 2, then at 5 x 10^k, then one every
 * few decades. */
int fig_layout(fig_model *m);
/* The width a title centred on p's box may take without leaving p's cell
 * (a margin of 4 px each side); at 1.15 times the panel's font. */
double fig_title_room(const fig_model *m, const fig_panel *p);
/* Shorten t (in place, size bytes) in its middle with "..." so that it is
 * at most w px wide at font size; 1 if it was shortened. */
int fig_fit_text(char *t, size_t size, double w, double font);
/* The viridis-like ramp at u in [0, 1]. */
fig_rgb fig_ramp(double u);

/* --- the back-ends ----------------------------------------------------- */

/* The laid-out model as an SVG document (fig_svg.c). */
int fig_svg_write(const fig_model *m, FILE *f);
/* The same into a malloc'd, NUL-terminated buffer; NULL on failure. */
char *fig_svg_string(const fig_model *m, size_t *len);
/* The SVG inline in a page: the same document without the XML
 * declaration, every id in it (and every reference to one) beginning
 * with id_prefix (NULL: none), so that the pictures of one page share
 * none; -1 (rail_error) for a prefix of other than letters, digits, '-',
 * '_' and '.'. */
int fig_svg_inline(const fig_model *m, FILE *f, const char *id_prefix);

enum fig_format { FIG_SVG, FIG_PNG, FIG_PDF };
/* The format of a file name by its extension; -1 (rail_error) when it is
 * not .svg, .png or .pdf. */
int fig_format_of(const char *path);
/* An SVG document rasterised by librsvg into f as PNG or PDF of width x
 * height (fig_raster.c); -1 with librsvg's or cairo's message. */
int fig_raster(const char *svg, size_t len, enum fig_format fmt, int width,
    int height, FILE *f);
/* The model written to path in the format of its name, through a
 * temporary file renamed into place (atomicfile.c). */
int fig_write_file(const fig_model *m, const char *path);

#endif
