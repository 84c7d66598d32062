/*
 * railplot's pictures: the options and the picture's size, and the table
 * of panels from which rail_plot_model builds the figure model
 * (figure.h) of a figure's records (plot_figure.c).  The file is written
 * by plot_render.c (SVG by librail, PNG and PDF from that SVG by librsvg,
 * fig_raster.c).  No state outside the figure and the model: two threads
 * may draw two figures at once.  The panels: plot_psd.c, plot_xy.c,
 * plot_scatter.c, plot_waterfall.c, one signature (struct pctx); what
 * they share: plot_private.h.
 */
#include "plot.h"
#include "plot_model.h"
#include "plot_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

void
rail_plot_opts_init(rail_plot_opts *o)
{
	memset(o, 0, sizeof *o);
	o->xlo = o->xhi = o->ylo = o->yhi = NAN;
	o->band_lo = o->band_hi = NAN;
}

/* The cells of a grid of n panels: nx columns, ny rows. */
static void
grid_shape(size_t n, size_t *nx, size_t *ny)
{
	*nx = *ny = 1;
	if (n > 1) {
		*nx = (size_t)ceil(sqrt((double)n));
		*ny = (n + *nx - 1) / *nx;
	}
}

static int
grown(int asked, int unit, size_t cells)
{
	double v;

	if (asked > 0)
		return asked;
	v = cells > 1 ? unit * (0.7 * (double)cells + 0.3) : unit;
	return v < RAIL_PLOT_MAX ? (int)lround(v) : RAIL_PLOT_MAX;
}

int
rail_plot_size(const rail_plot_opts *o, size_t ncells, int *width,
    int *height)
{
	size_t nx, ny;

	grid_shape(ncells, &nx, &ny);
	*width = grown(o->width, RAIL_PLOT_WIDTH, nx);
	*height = grown(o->height, RAIL_PLOT_HEIGHT, ny);
	if ((double)*width / (double)nx < RAIL_PLOT_MIN_CELL_W ||
	    (double)*height / (double)ny < RAIL_PLOT_MIN_CELL_H)
		return rail_fail("%zu panels in a grid of %zu x %zu need a "
		    "picture of at least %zu x %zu (panels of %d x %d), not "
		    "%d x %d", ncells, nx, ny, nx * RAIL_PLOT_MIN_CELL_W,
		    ny * RAIL_PLOT_MIN_CELL_H, RAIL_PLOT_MIN_CELL_W,
		    RAIL_PLOT_MIN_CELL_H, *width, *height);
	return 0;
}

/* What a figure's panels are drawn from: its records with a PSD. */
struct job {
	rail_figure *fig;
	const rail_plot_opts *o;
	const struct rec **recs;
	size_t n;
};

static int
is_scatter(const struct job *j)
{
	return j->o->xcol != NULL && rail_plot_is_scatter(j->fig, j->o);
}

static int
is_xy(const struct job *j)
{
	return j->o->xcol != NULL;
}

static int
is_waterfall(const struct job *j)
{
	return j->o->waterfall;
}

static int
is_grid(const struct job *j)
{
	return j->o->grid;
}

static int
is_psd(const struct job *j)
{
	(void)j;
	return 1;
}

/* The waterfall, saying when its order key orders nothing. */
static int
waterfall(struct pctx *c)
{
	const char *key = c->o->order ? c->o->order : "speed_mps";
	size_t i, nk = 0;
	double kv;

	/* A misspelt or text key orders nothing: say so. */
	for (i = 0; i < c->n; i++)
		nk += rail_plot_meta_num(c->r[i]->psd, key, &kv);
	if (nk == 0 && c->n > 1 && rail_plot_note_add(c->fig, 0, "--order %s: "
	    "no record has a number for this key; the rows are by name",
	    key) < 0)
		return -1;
	return rail_plot_waterfall_panel(c);
}

/*
 * The panels: the first that applies draws the figure (cells: how many
 * panels; 0 for one per record).  A new panel is one function, one line
 * here and its option.
 */
static const struct panel_kind {
	const char *name;
	int (*applies)(const struct job *);
	int (*draw)(struct pctx *);
	int percell;		/* one panel per record (a grid) */
	int records;		/* drawn from the records' PSDs */
} panel_kinds[] = {
	{ "scatter", is_scatter, rail_plot_scatter_panel, 0, 0 },
	{ "xy", is_xy, rail_plot_xy_panel, 0, 0 },
	{ "waterfall", is_waterfall, waterfall, 0, 1 },
	{ "grid", is_grid, rail_plot_psd_panel, 1, 1 },
	{ "psd", is_psd, rail_plot_psd_panel, 0, 1 },
};

/* The records with a PSD drawable, one unit on one axis. */
static int
job_records(struct job *j)
{
	rail_figure *fig = j->fig;
	size_t i;

	if ((j->recs = rail_calloc(fig->nr + 1, sizeof *j->recs)) == NULL)
		return -1;
	for (i = 0; i < fig->nr; i++)
		if (fig->r[i].psd != NULL && col(fig->r[i].psd, "freq_hz") !=
		    NULL && col(fig->r[i].psd, "psd") != NULL)
			j->recs[j->n++] = &fig->r[i];
	if (j->n == 0)
		return rail_fail("no psd table with freq_hz and psd columns "
		    "(use -x and -y for other tables)");
	/* One axis (an overlay, the median, the waterfall's colour scale)
	 * shows one unit; a grid gives each record its own. */
	if (!j->o->grid && rail_plot_psd_units(j->recs, j->n) < 0)
		return -1;
	return 0;
}

/* The panels of kind k into model m. */
static int
draw_panels(const struct panel_kind *k, struct job *j, fig_model *m,
    struct desc *d, int *npeaks)
{
	rail_plot_opts og = *j->o;
	size_t i, cells = k->percell ? j->n : 1;
	int rc = 0;

	/* A grid's panels each by the rule of a record drawn alone: each its
	 * own axis in its record's unit, its top the data's (railplot(1)). */
	for (i = 0; i < cells && rc == 0; i++) {
		struct pctx c;

		memset(&c, 0, sizeof c);
		c.fig = j->fig;
		c.o = &og;
		c.r = k->percell ? &j->recs[i] : j->recs;
		c.n = k->percell ? 1 : j->n;
		c.m = m;
		c.index = i;
		c.d = d;
		c.chr = m->nx > 1 ? 0.8 * m->font : m->font;
		if ((c.p = fig_add_panel(m)) == NULL)
			return -1;
		rc = k->draw(&c);
		*npeaks += c.npeaks;
	}
	return rc;
}

fig_model *
rail_plot_model(rail_figure *fig, const rail_plot_opts *o)
{
	const struct panel_kind *k = panel_kinds;
	struct job j;
	struct desc d;
	fig_model *m = NULL;
	size_t nx, ny, i;
	int width, height, npeaks = 0, rc = -1;

	memset(&j, 0, sizeof j);
	memset(&d, 0, sizeof d);
	j.fig = fig;
	j.o = o;
	rail_plot_notes_clear(fig);
	fig->input_err = 0;
	while (!k->applies(&j))
		k++;
	if (k->records && job_records(&j) < 0)
		goto out;
	/* The whole picture is width x height; a grid's cells share it. */
	grid_shape(k->percell ? j.n : 1, &nx, &ny);
	if (rail_plot_size(o, k->percell ? j.n : 1, &width, &height) < 0 ||
	    (m = fig_new(width, height)) == NULL)
		goto out;
	fig_grid(m, nx, ny);
	if (draw_panels(k, &j, m, &d, &npeaks) < 0 || fig_layout(m) < 0) {
		/* The panel's own message may since have been cleared (a
		 * metadata look-up that found nothing). */
		if (m->failed || d.failed)
			rail_fail("out of memory");
		goto out;
	}
	for (i = 0; i < m->npanel; i++)
		rail_plot_leg_desc(m->panel[i], &d);
	if (k->percell)
		m->title = fig_strdup(m, j.n == 1 ? m->panel[0]->title :
		    o->title);
	if (k->percell && j.n > 1 && o->title == NULL) {
		char t[64];

		snprintf(t, sizeof t, "%zu records", j.n);
		m->title = fig_strdup(m, t);
	}
	/* The <title> holds --title whole (the drawn one may be shortened). */
	if (o->title != NULL)
		m->title = fig_strdup(m, o->title);
	rail_plot_desc_add(&d, "peaks: %d", npeaks);
	if (d.failed || m->failed) {
		rail_fail("out of memory");
		goto out;
	}
	m->desc = d.s;
	d.s = NULL;
	rc = 0;
out:
	free(j.recs);
	free(d.s);
	if (rc != 0) {
		fig_free(m);
		m = NULL;
	}
	return m;
}
