/*
 * What the files of railplot's pictures share (plot.c, plot_draw.c,
 * plot_legend.c, plot_labels.c, plot_median.c and the panels plot_psd.c,
 * plot_xy.c, plot_scatter.c, plot_waterfall.c): the figure's records, the
 * colour map, the picture's text for SVG, and the helpers every panel
 * draws with.  Not installed.
 */
#ifndef RAIL_PLOT_PRIVATE_H
#define RAIL_PLOT_PRIVATE_H

#include <math.h>
#include <plplot.h>
#include <stddef.h>

#include "plot.h"
#include "rail.h"
#include "stream.h"

/* A record's tables, as rail_figure_add_from sorted them. */
struct rec {
	char *name;
	rail_block *psd, *peaks, *matches, *pred;
};

struct rail_figure {
	rail_block **b;		/* every block, in input order (owned) */
	char **src;		/* where each came from, or NULL (owned) */
	size_t nb;
	char **note;		/* what the last picture left out (owned) */
	const char **note_src;	/* the note's block's source, or NULL */
	size_t nnote;
	struct rec *r;
	size_t nr;
};

/* Colour map 0 entries. */
enum {
	COL_BG, COL_FG, COL_BAND = 10, COL_CONF, COL_PEAK, COL_PRED, COL_GRID,
	COL_FAINT,
	COL_PEAK_KEY, COL_UNEXP, COL_UNEXP_KEY, COL_RAMP0, COL_CURVE0 = 2,
	NCURVE = 8, NRAMP = 5, COL_WL = 24, NCOL = 25
};

/* The waterfall's colours, low to high (a perceptually even ramp from
 * dark blue-violet through teal and green to yellow, as viridis). */
static const int ramp_rgb[NRAMP][3] = {
	{ 68, 1, 84 }, { 59, 82, 139 }, { 33, 145, 140 }, { 94, 201, 98 },
	{ 253, 231, 37 }
};

struct range {
	double xlo, xhi, ylo, yhi;
};

/* Text extents, in character heights: along the text, per character, and
 * across it (measured on PLplot's cairo fonts, with a margin). */
#define CHR_W 0.8
#define CHR_ACROSS 1.2

/* The text of the picture, for SVG's <title> and <desc>. */
struct desc {
	char *s;
	size_t len, cap;
	int failed;	/* out of memory: the figure fails */
};

void rail_plot_desc_add(struct desc *d, const char *fmt, ...) RAIL_PRINTF(2, 3);

static inline double
db(double v)
{
	return v > 0 ? 10 * log10(v) : NAN;
}

static inline double
wx(int logx, double x)
{
	return logx ? (x > 0 ? log10(x) : NAN) : x;
}

/* Column j of b by name, or NULL. */
static inline const double *
col(const rail_block *b, const char *name)
{
	long j;

	if (b == NULL || (j = rail_block_find_column(b, name)) < 0)
		return NULL;
	return rail_block_column(b, (size_t)j);
}

/* Character height (mm) at the current scale. */
static inline double
chr_mm(void)
{
	PLFLT def, ht;

	plgchr(&def, &ht);
	return ht;
}

/* Character height of the panels (smaller in grids), set per figure. */
extern double rail_plot_base_chr;
/* The narrower of the margins left and right of the last box set (mm). */
extern double rail_plot_box_margin;

/* plot_draw.c */
void rail_plot_set_colours(void);
void rail_plot_line_runs(const double *x, const double *y, size_t n);
size_t rail_plot_record_title(const struct rec *r, char *buf, size_t size);
void rail_plot_set_box(double lw, double *wmm, double *hmm);
void rail_plot_fit_title(char *t, double wmm);
void rail_plot_fit_title_keep(char *t, double wmm, size_t head);
double rail_plot_title_room(double wmm);
double rail_plot_text_w(const char *s);
/* The line style of a dotted line (railplot(1): predicted, no peak);
 * pllsty(1) ends it. */
void rail_plot_dotted(void);
int rail_plot_meta_num(const rail_block *b, const char *key, double *v);

/* plot.c: a note about block i of the figure (rail_figure_note). */
int rail_plot_note_add(rail_figure *f, size_t i, const char *fmt, ...)
    RAIL_PRINTF(3, 4);

/*
 * plot_psd.c: 0 when the PSDs of r[0..n) are in one unit, else -1 with a
 * message that names the records of each unit: one axis in dB re 1 unit
 * cannot show them together (a record of a file processed without
 * --sensitivity, in V2 Hz-1, would sit 40 dB or so below the others
 * under their label).
 */
int rail_plot_psd_units(const struct rec *const *r, size_t n);

/* The panels, each drawn in the current subpage. */
void rail_plot_psd_range(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct range *g, double *ytop);
int rail_plot_psd_panel(const rail_figure *fig, const struct rec *const *r,
    size_t n, const rail_plot_opts *o, struct desc *d, int *npeaks);
int rail_plot_xy_panel(rail_figure *fig, const rail_plot_opts *o,
    struct desc *d);
int rail_plot_scatter_panel(rail_figure *fig, const rail_plot_opts *o,
    struct desc *d, int *npoints);
int rail_plot_waterfall_panel(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct desc *d);

#endif
