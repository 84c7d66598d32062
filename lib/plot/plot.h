/*
 * Pictures of rail streams (railplot): the PSD of a record in dB with its
 * confidence band, detected peaks, predicted interference frequencies and
 * the band of interest; or x-y curves of any columns.  Drawn once as SVG
 * (lib/plot/figure.h); PNG and PDF are that SVG rendered by librsvg; the
 * format follows the output file's extension.  Nothing process-wide: two
 * threads may draw two figures at once.
 */
#ifndef RAIL_PLOT_H
#define RAIL_PLOT_H

#include <stddef.h>

#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rail_figure rail_figure;

typedef struct {
	int logx, logy;		/* logarithmic axes */
	int grid;		/* one panel per record (else overlaid) */
	double xlo, xhi;	/* x range; NAN for automatic */
	double ylo, yhi;	/* y range; NAN for automatic */
	double band_lo, band_hi; /* shaded band (Hz); NAN: from the peaks
				 * metadata, else 400-1000 Hz; 0 0: none */
	const char *title;	/* NULL: from the metadata */
	const char *xcol;	/* x-y mode when not NULL */
	const char *const *ycols;
	size_t nycols;
	const char *by;		/* long format: one curve per value */
	int width, height;	/* pixels (points for SVG and PDF); 0: the
				 * default (see rail_plot_size) */
	int waterfall;		/* records x frequency, dB as colour */
	const char *order;	/* the waterfall's row order: a metadata
				 * key (NULL: speed_mps); then by name */
} rail_plot_opts;

/* Picture sizes (pixels, or points for SVG and PDF). */
#define RAIL_PLOT_WIDTH 1000	/* default width of one panel */
#define RAIL_PLOT_HEIGHT 650	/* default height of one panel */
#define RAIL_PLOT_MIN 100	/* smallest --width or --height */
#define RAIL_PLOT_MAX 20000	/* largest, and the cap of a grown default */
#define RAIL_PLOT_MIN_CELL_W 200 /* smallest cell of a grid */
#define RAIL_PLOT_MIN_CELL_H 150

void rail_plot_opts_init(rail_plot_opts *o);

rail_figure *rail_figure_new(void);
void rail_figure_free(rail_figure *f);
/*
 * Add a block; the figure takes it over (and frees it).  psd, peaks and
 * matches blocks of the same record make one record; "predict" tables
 * (railmodel predict) add predicted lines to every record.
 */
int rail_figure_add(rail_figure *f, rail_block *b);
/* The same, naming where the block came from (a file name, for notes). */
int rail_figure_add_from(rail_figure *f, rail_block *b, const char *source);
/* Number of records with a psd, and of blocks. */
size_t rail_figure_nrecords(const rail_figure *f);
size_t rail_figure_nblocks(const rail_figure *f);

/* The format of a file name (by extension): "png", "svg" or "pdf"; NULL
 * with a message when unknown. */
const char *rail_plot_device(const char *path);
/* Draw the figure into path (through a temporary file renamed into
 * place).  An SVG's texts are <text> elements; its <title> is the title
 * drawn and its <desc> lists what it shows. */
int rail_figure_render(rail_figure *f, const char *path,
    const rail_plot_opts *o);

/*
 * The size of the picture of a figure of ncells panels (1 unless a grid):
 * each side as asked (> 0), else the default of one panel, grown in a
 * grid of nx x ny cells to RAIL_PLOT_WIDTH (0.7 nx + 0.3) by
 * RAIL_PLOT_HEIGHT (0.7 ny + 0.3), at most RAIL_PLOT_MAX.  Fails when a
 * cell would be smaller than RAIL_PLOT_MIN_CELL_W x RAIL_PLOT_MIN_CELL_H.
 */
int rail_plot_size(const rail_plot_opts *o, size_t ncells, int *width,
    int *height);

/*
 * What the last rail_figure_render left out and why (a curve without a
 * value that its logarithmic axis can show): note i, and in *source the
 * name given to rail_figure_add_from for the curve's block (NULL if none).
 */
size_t rail_figure_nnotes(const rail_figure *f);
const char *rail_figure_note(const rail_figure *f, size_t i,
    const char **source);

/*
 * Did the last rail_figure_render fail on what the inputs hold (no table
 * with the columns asked for, no value to draw) rather than on the output
 * file?  The caller then names the inputs with the message.
 */
int rail_figure_input_error(const rail_figure *f);

/* The fill colour of the peak markers (R, G, B), drawn with nothing else,
 * so that a picture's peaks can be counted. */
#define RAIL_PLOT_PEAK_RGB 204, 0, 102
/* The fill colour of the unexplained peaks of a scatter (-x KEY where KEY
 * is metadata), likewise. */
#define RAIL_PLOT_UNEXP_RGB 224, 80, 0

/* Is -x a metadata key rather than a column (a scatter of -y against
 * it, one point per row, predictions as lines)? */
int rail_plot_is_scatter(const rail_figure *f, const rail_plot_opts *o);

#ifdef __cplusplus
}
#endif

#endif
