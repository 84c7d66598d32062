/*
 * railplot's pictures, drawn with PLplot: the options and the picture's
 * size, the figure (the blocks given, sorted into records: psd, peaks,
 * matches, predictions; the notes of what a picture left out), and
 * rail_figure_render, which picks the panel and writes the file.
 *
 * PLplot keeps global state: one figure is drawn at a time (plinit ...
 * plend), under the guard of plot_guard.c, which keeps PLplot off the
 * standard streams and turns its fatal errors into a -1 return.  Where
 * the picture goes (a temporary file renamed into place, the SVG's
 * <desc>) is in plot_output.c and atomicfile.c.  The panels: plot_psd.c,
 * plot_xy.c, plot_scatter.c, plot_waterfall.c; what they share:
 * plot_private.h.
 */
#include "plot.h"
#include "plot_private.h"
#include "plot_guard.h"
#include "plot_output.h"
#include "atomicfile.h"

#include <stdarg.h>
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

rail_figure *
rail_figure_new(void)
{
	return rail_calloc(1, sizeof(rail_figure));
}

void
rail_figure_free(rail_figure *f)
{
	size_t i;

	if (f == NULL)
		return;
	for (i = 0; i < f->nb; i++) {
		rail_block_free(f->b[i]);
		free(f->src[i]);
	}
	for (i = 0; i < f->nr; i++)
		free(f->r[i].name);
	for (i = 0; i < f->nnote; i++)
		free(f->note[i]);
	free(f->note);
	free(f->note_src);
	free(f->src);
	free(f->b);
	free(f->r);
	free(f);
}

static struct rec *
find_rec(rail_figure *f, const char *name)
{
	struct rec *r;
	size_t i;

	for (i = 0; i < f->nr; i++)
		if (strcmp(f->r[i].name, name) == 0)
			return &f->r[i];
	if ((r = rail_realloc(f->r, (f->nr + 1) * sizeof *r)) == NULL)
		return NULL;
	f->r = r;
	r = &f->r[f->nr];
	memset(r, 0, sizeof *r);
	if ((r->name = rail_strdup(name)) == NULL)
		return NULL;
	f->nr++;
	return r;
}

int
rail_figure_add(rail_figure *f, rail_block *b)
{
	return rail_figure_add_from(f, b, NULL);
}

int
rail_figure_add_from(rail_figure *f, rail_block *b, const char *source)
{
	const char *t = rail_block_table(b);
	rail_block **nb;
	char **ns, *sc = NULL;
	struct rec *r;

	if ((nb = rail_realloc(f->b, (f->nb + 1) * sizeof *nb)) != NULL)
		f->b = nb;
	if ((ns = rail_realloc(f->src, (f->nb + 1) * sizeof *ns)) != NULL)
		f->src = ns;
	if (nb == NULL || ns == NULL ||
	    (source != NULL && (sc = rail_strdup(source)) == NULL)) {
		rail_block_free(b);
		return -1;
	}
	f->src[f->nb] = sc;
	f->b[f->nb++] = b;
	if (strcmp(t, "psd") != 0 && strcmp(t, "peaks") != 0 &&
	    strcmp(t, "matches") != 0 && strcmp(t, "predictions") != 0)
		return 0;
	if ((r = find_rec(f, rail_block_record(b))) == NULL)
		return -1;
	if (strcmp(t, "psd") == 0)
		r->psd = b;
	else if (strcmp(t, "peaks") == 0)
		r->peaks = b;
	else if (strcmp(t, "matches") == 0)
		r->matches = b;
	else
		r->pred = b;
	return 0;
}

size_t
rail_figure_nrecords(const rail_figure *f)
{
	size_t i, n = 0;

	for (i = 0; i < f->nr; i++)
		n += f->r[i].psd != NULL;
	return n;
}

size_t
rail_figure_nblocks(const rail_figure *f)
{
	return f->nb;
}

size_t
rail_figure_nnotes(const rail_figure *f)
{
	return f->nnote;
}

const char *
rail_figure_note(const rail_figure *f, size_t i, const char **source)
{
	if (i >= f->nnote) {
		*source = NULL;
		return NULL;
	}
	*source = f->note_src[i];
	return f->note[i];
}

static void
notes_clear(rail_figure *f)
{
	size_t i;

	for (i = 0; i < f->nnote; i++)
		free(f->note[i]);
	free(f->note);
	free(f->note_src);
	f->note = NULL;
	f->note_src = NULL;
	f->nnote = 0;
}

/* A note about block i; -1 (out of memory) with a message. */
int
rail_plot_note_add(rail_figure *f, size_t i, const char *fmt, ...)
{
	va_list ap;
	char buf[512], **n, *s;
	const char **ns;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if ((n = rail_realloc(f->note, (f->nnote + 1) * sizeof *n)) != NULL)
		f->note = n;
	if ((ns = rail_realloc(f->note_src, (f->nnote + 1) * sizeof *ns)) !=
	    NULL)
		f->note_src = ns;
	if (n == NULL || ns == NULL || (s = rail_strdup(buf)) == NULL)
		return -1;
	f->note[f->nnote] = s;
	f->note_src[f->nnote++] = f->src[i];
	return 0;
}

const char *
rail_plot_device(const char *path)
{
	const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');

	if (dot != NULL && (slash == NULL || dot > slash)) {
		if (strcasecmp(dot, ".png") == 0)
			return "pngcairo";
		if (strcasecmp(dot, ".svg") == 0)
			return "svgcairo";
		if (strcasecmp(dot, ".pdf") == 0)
			return "pdfcairo";
	}
	rail_fail("%s: the file name must end in .png, .svg or .pdf", path);
	return NULL;
}

/* What rail_figure_render draws, for draw_figure under PLplot's guard;
 * what it allocates is here, so that a PLplot failure leaks nothing. */
struct job {
	rail_figure *fig;
	const rail_plot_opts *o;
	const char *dev, *tmp;
	const struct rec **recs;
	size_t n, nx, ny;
	int width, height, npeaks;
	struct desc d;
	const char **menu, **names;
};

static int
draw_figure(void *arg)
{
	struct job *j = arg;
	rail_figure *fig = j->fig;
	const rail_plot_opts *o = j->o;
	const struct rec **recs = j->recs;
	size_t i, n = j->n, nx = j->nx, ny = j->ny;
	int rc;

	/* A device PLplot does not have would make plinit ask for another
	 * on stdin. */
	{
		int nd = 64, k;

		j->menu = rail_calloc((size_t)nd, sizeof *j->menu);
		j->names = rail_calloc((size_t)nd, sizeof *j->names);
		if (j->menu == NULL || j->names == NULL)
			rail_plot_guard_fail("%s", rail_error());
		plgDevs(&j->menu, &j->names, &nd);
		for (k = 0; k < nd; k++)
			if (strcmp(j->names[k], j->dev) == 0)
				break;
		free(j->menu);
		free(j->names);
		j->menu = j->names = NULL;
		if (k == nd)
			rail_plot_guard_fail("PLplot has no %s driver (package "
			    "plplot-driver-cairo)", j->dev);
	}
	plsdev(j->dev);
	plsfnam(j->tmp);
	plspage(0, 0, j->width, j->height, 0, 0);
	rail_plot_set_colours();
	plinit();
	rail_plot_base_chr = nx > 1 ? 0.8 : 1;
	if (nx * ny > 1)
		plssub((PLINT)nx, (PLINT)ny);
	plschr(0, rail_plot_base_chr);
	if (o->xcol != NULL) {
		pladv(0);
		if (rail_plot_is_scatter(fig, o))
			rc = rail_plot_scatter_panel(fig, o, &j->d, &j->npeaks);
		else
			rc = rail_plot_xy_panel(fig, o, &j->d);
	} else if (o->waterfall) {
		const char *key = o->order ? o->order : "speed_mps";
		size_t nk = 0;
		double kv;

		/* A misspelt or text key orders nothing: say so. */
		for (i = 0; i < n; i++)
			nk += rail_plot_meta_num(recs[i]->psd, key, &kv);
		pladv(0);
		if (nk == 0 && n > 1 && rail_plot_note_add(fig, 0, "--order %s: "
		    "no record has a number for this key; the rows are by name",
		    key) < 0)
			rc = -1;
		else
			rc = rail_plot_waterfall_panel(recs, n, o, &j->d);
	} else if (o->grid) {
		/* One y range for every panel, so that levels compare at a
		 * glance: that of all records, with room above for the
		 * labels. */
		rail_plot_opts og = *o;
		struct range gr;
		double top;

		if (!isfinite(o->ylo)) {
			rail_plot_psd_range(recs, n, o, &gr, &top);
			og.ylo = gr.ylo;
			og.yhi = 5 * ceil((top + 0.25 * (top - gr.ylo)) / 5);
		}
		for (i = 0, rc = 0; i < n && rc == 0; i++) {
			pladv(0);
			rc = rail_plot_psd_panel(fig, &recs[i], 1, &og, &j->d,
			    &j->npeaks);
		}
	} else {
		pladv(0);
		rc = rail_plot_psd_panel(fig, recs, n, o, &j->d, &j->npeaks);
	}
	return rc;
}

int
rail_figure_render(rail_figure *fig, const char *path,
    const rail_plot_opts *o)
{
	struct job j;
	char tmp[4096], title[512];
	size_t i;
	int rc;

	memset(&j, 0, sizeof j);
	j.fig = fig;
	j.o = o;
	j.tmp = tmp;
	notes_clear(fig);
	if ((j.dev = rail_plot_device(path)) == NULL)
		return -1;
	if (o->xcol == NULL) {
		if ((j.recs = rail_calloc(fig->nr + 1, sizeof *j.recs)) == NULL)
			return -1;
		for (i = 0; i < fig->nr; i++)
			if (fig->r[i].psd != NULL &&
			    col(fig->r[i].psd, "freq_hz") != NULL &&
			    col(fig->r[i].psd, "psd") != NULL)
				j.recs[j.n++] = &fig->r[i];
		if (j.n == 0) {
			free(j.recs);
			return rail_fail("no psd table with freq_hz and psd "
			    "columns (use -x and -y for other tables)");
		}
		/* One axis (an overlay, the median, the waterfall's colour
		 * scale) shows one unit; a grid gives each record its own. */
		if (!o->grid && rail_plot_psd_units(j.recs, j.n) < 0) {
			free(j.recs);
			return -1;
		}
	}
	/* The whole picture is width x height; a grid's cells share it. */
	grid_shape(o->grid ? j.n : 1, &j.nx, &j.ny);
	if (rail_plot_size(o, o->grid ? j.n : 1, &j.width, &j.height) < 0) {
		free(j.recs);
		return -1;
	}
	/* Draw into a new file beside path, renamed over it on success:
	 * a failure never leaves a partial picture (nor PLplot a prompt
	 * for another file name). */
	if (rail_file_tmp_beside(path, tmp, sizeof tmp) < 0) {
		free(j.recs);
		return -1;
	}
	rc = rail_plot_guarded(draw_figure, &j);
	free(j.menu);
	free(j.names);
	if (rc == 0 && strcmp(j.dev, "svgcairo") == 0) {
		if (o->title != NULL)
			snprintf(title, sizeof title, "%s", o->title);
		else if (j.recs != NULL && o->waterfall) {
			const char *key = o->order ? o->order : "speed_mps";

			/* The title drawn (plot_waterfall.c). */
			snprintf(title, sizeof title, "%zu records by %s, PSD "
			    "in dB", j.n, strcmp(key, "speed_mps") == 0 ?
			    "speed" : key);
		} else if (j.recs != NULL && j.n == 1)
			rail_plot_record_title(j.recs[0], title, sizeof title);
		else if (j.recs != NULL)
			snprintf(title, sizeof title, "%zu records", j.n);
		else
			snprintf(title, sizeof title, "%s against %s",
			    o->ycols[0], o->xcol);
		rail_plot_desc_add(&j.d, "peaks: %d", j.npeaks);
		rc = j.d.failed ? rail_fail("out of memory") :
		    rail_plot_svg_annotate(tmp, title, j.d.s != NULL ? j.d.s :
		    "");
	}
	if (rc == 0)
		rc = rail_file_commit(tmp, path, RAIL_FILE_SYNC);
	if (rc != 0)
		unlink(tmp);
	free(j.recs);
	free(j.d.s);
	return rc;
}
