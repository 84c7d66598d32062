/*
 * What the files of railplot's pictures share (plot.c, plot_figure.c,
 * plot_render.c, plot_draw.c,
 * plot_legend.c, plot_labels.c, plot_median.c and the panels plot_psd.c,
 * plot_xy.c, plot_scatter.c, plot_waterfall.c): the figure's records, the
 * colour map, the picture's text for SVG, and the helpers every panel
 * draws with.  Not installed.
 */
#ifndef RAIL_PLOT_PRIVATE_H
#define RAIL_PLOT_PRIVATE_H

#include <math.h>
#include <stddef.h>

#include "figure.h"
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
	int input_err;		/* the last picture failed on the inputs */
	struct rec *r;
	size_t nr;
};

/* The pictures' colours (rail_plot_rgb). */
enum {
	COL_BG, COL_FG, COL_BAND = 10, COL_CONF, COL_PEAK, COL_PRED, COL_GRID,
	COL_FAINT,
	COL_PEAK_KEY, COL_UNEXP, COL_UNEXP_KEY, COL_RAMP0, COL_CURVE0 = 2,
	NCURVE = 8, NRAMP = 5, COL_WL = 24, COL_WL_KEY, NCOL
};

/* The colour of entry c (COL_*). */
fig_rgb rail_plot_rgb(int c);

struct range {
	double xlo, xhi, ylo, yhi;
};

/* Text extents, in character heights: along the text, per character, and
 * across it (with a margin). */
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

/*
 * What a panel draws into: the figure and options, the model and its
 * panel (the i-th), the picture's text, and the panel's font (px; smaller
 * in grids) -- passed down, never kept in a global.  A panel reckons in
 * px of the box that rail_plot_set_box set.
 */
struct pctx {
	rail_figure *fig;
	const rail_plot_opts *o;
	const struct rec *const *r;	/* the records of the panel */
	size_t n;
	fig_model *m;
	fig_panel *p;
	size_t index;
	struct desc *d;
	double chr;		/* the panel's font, px */
	int npeaks;		/* markers drawn (peaks, points) */
};

/* The panel's font size at scale s of it (px). */
static inline double
chr_px(const struct pctx *c, double s)
{
	return s * c->chr;
}

/* plot_draw.c */
size_t rail_plot_record_title(const struct rec *r, char *buf, size_t size);
/* The box of the panel, with room on its right for its legend (the
 * entries added so far) and extra px; its size in px. */
void rail_plot_set_box(struct pctx *c, double extra, double *wpx,
    double *hpx);
void rail_plot_fit_title_keep(char *t, double wpx, double font,
    size_t head);
int rail_plot_meta_num(const rail_block *b, const char *key, double *v);
/* A curve of the panel with x, y in the axes' world (log10 on a log
 * axis, as wx gives), NAN for a gap. */
int rail_plot_curve(struct pctx *c, const double *x, const double *y,
    size_t n, int logx, int logy, int colour, enum fig_dash dash,
    double width);
/* The legend's entries, for the SVG description (after the layout). */
void rail_plot_leg_desc(const fig_panel *p, struct desc *d);

/* plot_figure.c: a note about block i of the figure (rail_figure_note);
 * the notes dropped (a new picture). */
int rail_plot_note_add(rail_figure *f, size_t i, const char *fmt, ...)
    RAIL_PRINTF(3, 4);
void rail_plot_notes_clear(rail_figure *f);

/*
 * plot_psd.c: 0 when the PSDs of r[0..n) are in one unit, else -1 with a
 * message that names the records of each unit: one axis in dB re 1 unit
 * cannot show them together (a record of a file processed without
 * --sensitivity, in V2 Hz-1, would sit 40 dB or so below the others
 * under their label).
 */
int rail_plot_psd_units(const struct rec *const *r, size_t n);

/* plot_units.c: unit u ("m2 s-4 Hz-1") as an axis writes it, exponents
 * as superscripts (m² s⁻⁴ Hz⁻¹), into buf; an axis's word for a column
 * or metadata key ("Speed", "Start", else the key); the unit it is drawn
 * in ("km/h" for a speed in m/s, "s", "Hz", "m", else "1"). */
void rail_plot_unit_text(const char *u, char *buf, size_t size);
const char *rail_plot_key_word(const char *k);
const char *rail_plot_key_unit(const char *k);
/* plot_range.c: the x and y ranges of the PSDs of records r[0..n) and
 * the top of their data (dB). */
void rail_plot_psd_range(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct range *g, double *ytop);

/*
 * plot_peakclass.c: the campaign's summary among fig's blocks (the first
 * with fixed wavelengths' columns), or NULL; and what the peak at f Hz of
 * row k of block b (matches: a pred_hz; peaks: none) is by summary s
 * (NULL: no fixed wavelengths), RAIL_PEAK_*, its words into why ("fixed
 * wavelength 0.0500 m", "n=3 2.50 m, or fixed wavelength 0.0500 m",
 * "unexplained").
 */
enum { RAIL_PEAK_UNEXPLAINED, RAIL_PEAK_EXPLAINED, RAIL_PEAK_WAVELENGTH };
const rail_block *rail_plot_summary(const rail_figure *fig);
int rail_plot_peak_class(const rail_block *s, const rail_block *b, size_t k,
    double f, char *why, size_t size);

/* The panels: one signature, one table (plot.c). */
int rail_plot_psd_panel(struct pctx *c);
int rail_plot_xy_panel(struct pctx *c);
int rail_plot_scatter_panel(struct pctx *c);
int rail_plot_waterfall_panel(struct pctx *c);

#endif
