/*
 * railplot's pictures, drawn with PLplot.
 *
 * PLplot keeps global state: one figure is drawn at a time (plinit ...
 * plend), under the guard of plot_guard.c, which keeps PLplot off the
 * standard streams and turns its fatal errors into a -1 return.  Where
 * the picture goes (a temporary file renamed into place, the SVG's
 * <desc>) is in plot_output.c and atomicfile.c.
 */
#include "plot.h"
#include "files.h"
#include "names.h"
#include "quantile.h"
#include "track.h"
#include "utf8.h"
#include "plot_output.h"
#include "plot_guard.h"
#include "atomicfile.h"

#include <sys/stat.h>

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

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

/* Character height of the panels (smaller in grids). */
static double base_chr = 1;

/* Colour map 0 entries. */
enum {
	COL_BG, COL_FG, COL_BAND = 10, COL_CONF, COL_PEAK, COL_PRED, COL_GRID, COL_FAINT,
	COL_PEAK_KEY, COL_UNEXP, COL_UNEXP_KEY, COL_RAMP0, COL_CURVE0 = 2,
	NCURVE = 8, NRAMP = 5, COL_WL = 24, NCOL = 25
};

static const int curve_rgb[NCURVE][3] = {
	{ 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 148, 103, 189 },
	{ 140, 86, 75 }, { 23, 190, 207 }, { 127, 127, 127 }, { 188, 189, 34 }
};

/* The waterfall's colours, low to high (a perceptually even ramp from
 * dark blue-violet through teal and green to yellow, as viridis). */
static const int ramp_rgb[NRAMP][3] = {
	{ 68, 1, 84 }, { 59, 82, 139 }, { 33, 145, 140 }, { 94, 201, 98 },
	{ 253, 231, 37 }
};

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
static int
note_add(rail_figure *f, size_t i, const char *fmt, ...) RAIL_PRINTF(3, 4);

static int
note_add(rail_figure *f, size_t i, const char *fmt, ...)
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

/* The text of the picture, for SVG's <title> and <desc>. */
struct desc {
	char *s;
	size_t len, cap;
	int failed;	/* out of memory: the figure fails */
};

static void
desc_add(struct desc *d, const char *fmt, ...) RAIL_PRINTF(2, 3);

static void
desc_add(struct desc *d, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (d->failed)
		return;
	if (d->s == NULL) {
		if ((d->s = rail_malloc(256)) == NULL) {
			d->failed = 1;
			return;
		}
		d->cap = 256;
	}
	for (;;) {
		va_start(ap, fmt);
		n = vsnprintf(d->s + d->len, d->cap - d->len, fmt, ap);
		va_end(ap);
		if (n < 0)
			return;
		if (d->len + (size_t)n < d->cap)
			break;
		/* The capacity changes with the buffer only. */
		size_t cap = 2 * (d->len + (size_t)n) + 1;
		char *p = rail_realloc(d->s, cap);
		if (p == NULL) {
			d->failed = 1;
			return;
		}
		d->s = p;
		d->cap = cap;
	}
	d->len += (size_t)n;
}

static double
db(double v)
{
	return v > 0 ? 10 * log10(v) : NAN;
}

static double
wx(int logx, double x)
{
	return logx ? (x > 0 ? log10(x) : NAN) : x;
}

/* Draw the finite runs of a curve; a point alone, as a dot. */
static void
line_runs(const double *x, const double *y, size_t n)
{
	size_t i = 0, j;

	while (i < n) {
		while (i < n && !(isfinite(x[i]) && isfinite(y[i])))
			i++;
		for (j = i; j < n && isfinite(x[j]) && isfinite(y[j]); j++)
			;
		if (j - i >= 2)
			plline((PLINT)(j - i), (PLFLT *)&x[i], (PLFLT *)&y[i]);
		else if (j - i == 1)
			plpoin(1, (PLFLT *)&x[i], (PLFLT *)&y[i], 17);
		i = j;
	}
}

static void
set_colours(void)
{
	int i;

	plscmap0n(NCOL);
	plscol0(COL_BG, 255, 255, 255);
	plscol0(COL_FG, 0, 0, 0);
	for (i = 0; i < NCURVE; i++)
		plscol0(COL_CURVE0 + i, curve_rgb[i][0], curve_rgb[i][1],
		    curve_rgb[i][2]);
	plscol0(COL_BAND, 255, 244, 204);
	plscol0(COL_CONF, 200, 214, 235);
	plscol0(COL_PEAK, RAIL_PLOT_PEAK_RGB);
	plscol0(COL_PRED, 90, 90, 90);
	plscol0(COL_GRID, 225, 225, 225);
	plscol0(COL_FAINT, 185, 185, 185);
	plscol0(COL_WL, 44, 160, 44);	/* fixed wavelengths, as in HTML */
	/* The legend's sample of a peak: nearly the markers' colour, but not
	 * it, so that the markers can still be counted. */
	plscol0(COL_PEAK_KEY, 205, 0, 102);
	plscol0(COL_UNEXP, RAIL_PLOT_UNEXP_RGB);
	plscol0(COL_UNEXP_KEY, 225, 80, 0);
	for (i = 0; i < NRAMP; i++)
		plscol0(COL_RAMP0 + i, ramp_rgb[i][0], ramp_rgb[i][1],
		    ramp_rgb[i][2]);
}

static void
record_title(const struct rec *r, char *buf, size_t size)
{
	const rail_block *b = r->psd;
	const char *src = rail_block_get(b, "source");
	double v;
	size_t len;

	snprintf(buf, size, "%s", r->name);
	len = strlen(buf);
	if (src != NULL && strrchr(src, '/') != NULL)
		src = strrchr(src, '/') + 1;
	if (src != NULL)
		len += (size_t)snprintf(buf + len, size > len ? size - len : 0,
		    ", %s", src);
	if (len < size && rail_block_get_double(b, "speed_mps", &v) == 0 &&
	    isfinite(v))
		len += (size_t)snprintf(buf + len, size - len, ", %.4g km/h",
		    v * 3.6);
	rail_error_clear();
	if (len < size && rail_block_get_double(b, "fs_hz", &v) == 0)
		snprintf(buf + len, size - len, ", fs %g Hz", v);
	rail_error_clear();
}

/* Column j of b by name, or NULL. */
static const double *
col(const rail_block *b, const char *name)
{
	long j;

	if (b == NULL || (j = rail_block_find_column(b, name)) < 0)
		return NULL;
	return rail_block_column(b, (size_t)j);
}

struct range {
	double xlo, xhi, ylo, yhi;
};

/*
 * The x and y ranges of the PSD panel of records r[0..n), and the top of
 * the data in dB (*ytop).  Without --xrange, a linear axis goes from the
 * first frequency to the highest, or, when a record has peaks, to 1.5
 * times the upper edge of the band they were searched in, so that the band
 * is seen with what lies around it.
 */
static void
psd_range(const struct rec *const *r, size_t n, const rail_plot_opts *o,
    struct range *g, double *ytop)
{
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double cut = INFINITY, v;
	size_t i, k, m;

	for (i = 0; i < n && !isfinite(o->xhi); i++)
		if (r[i]->peaks != NULL && rail_block_get_double(r[i]->peaks,
		    "band_hi_hz", &v) == 0 && v > 0)
			cut = isfinite(cut) ? fmax(cut, 1.5 * v) : 1.5 * v;
	rail_error_clear();
	for (i = 0; i < n; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *hi = col(r[i]->psd, "psd_hi");
		const double *lo = col(r[i]->psd, "psd_lo");

		m = rail_block_nrows(r[i]->psd);
		for (k = 0; k < m; k++) {
			if (!isfinite(f[k]) || (o->logx && f[k] <= 0))
				continue;
			if ((isfinite(o->xlo) && f[k] < o->xlo) ||
			    (isfinite(o->xhi) && f[k] > o->xhi) || f[k] > cut)
				continue;
			xlo = fmin(xlo, f[k]);
			xhi = fmax(xhi, f[k]);
			if (isfinite(db(p[k]))) {
				ylo = fmin(ylo, db(p[k]));
				yhi = fmax(yhi, db(p[k]));
			}
			if (hi != NULL && isfinite(db(hi[k])))
				yhi = fmax(yhi, db(hi[k]));
			if (lo != NULL && isfinite(db(lo[k])))
				ylo = fmin(ylo, db(lo[k]));
		}
	}
	if (!isfinite(xlo)) {
		xlo = 1;
		xhi = 10;
	}
	if (xhi <= xlo)
		xhi = xlo + 1;
	if (!isfinite(ylo)) {
		ylo = -100;
		yhi = 0;
	}
	if (yhi <= ylo)
		yhi = ylo + 1;
	/* Whole 10 dB below; the top is set with the label rows. */
	*ytop = yhi + 1;
	ylo = 10 * floor((ylo - 3) / 10);
	g->xlo = isfinite(o->xlo) ? o->xlo : xlo;
	g->xhi = isfinite(o->xhi) ? o->xhi : xhi;
	g->ylo = isfinite(o->ylo) ? o->ylo : ylo;
	g->yhi = isfinite(o->yhi) ? o->yhi : NAN;
	if (isfinite(o->ylo) && *ytop <= g->ylo)
		*ytop = g->ylo + 1;
}

static void
band_of(const struct rec *const *r, size_t n, const rail_plot_opts *o,
    double *lo, double *hi)
{
	size_t i;

	*lo = o->band_lo;
	*hi = o->band_hi;
	if (isfinite(*lo))
		return;
	*lo = 400;
	*hi = 1000;
	for (i = 0; i < n; i++)
		if (r[i]->peaks != NULL &&
		    rail_block_get_double(r[i]->peaks, "band_lo_hz", lo) == 0 &&
		    rail_block_get_double(r[i]->peaks, "band_hi_hz", hi) == 0)
			break;
	rail_error_clear();
}

struct pred {
	double f, spacing;
	int order, kind;
	int faint;	/* predicted but not matched: unlabelled */
	int row;	/* label row, -1: no label */
	double lx;	/* label centre, mm from the box's left */
};

static int
pred_add(struct pred **p, size_t *n, double f, int order, double spacing,
    int kind)
{
	struct pred *q;
	size_t i;

	if (!isfinite(f))
		return 0;
	/* One line per prediction (track.h); of one order too, since the
	 * lines of a PSD picture are labelled with it. */
	for (i = 0; i < *n; i++)
		if ((*p)[i].order == order && rail_same_track((*p)[i].kind,
		    (*p)[i].spacing, (*p)[i].f, kind, spacing, f))
			return 0;
	if ((q = rail_realloc(*p, (*n + 1) * sizeof *q)) == NULL)
		return -1;
	*p = q;
	q[*n].f = f;
	q[*n].order = order;
	q[*n].kind = kind;
	q[*n].spacing = spacing;
	q[*n].faint = 0;
	q[*n].row = -1;
	q[*n].lx = 0;
	(*n)++;
	return 0;
}

/* Predicted frequencies: the matches of the records, and predict tables. */
static int
predictions(const rail_figure *f, const struct rec *const *r, size_t n,
    struct pred **p, size_t *np)
{
	size_t i, k, m;

	*p = NULL;
	*np = 0;
	for (i = 0; i < n; i++) {
		const double *ph = col(r[i]->matches, "pred_hz");
		const double *on = col(r[i]->matches, "order");
		const double *sp = col(r[i]->matches, "spacing_m");
		const double *kd = col(r[i]->matches, "pred_kind");

		if (ph == NULL)
			continue;
		m = rail_block_nrows(r[i]->matches);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, ph[k], on ? rail_int_of(on[k]) : 0,
			    sp ? sp[k] : NAN, kd ? rail_int_of(kd[k]) : 0) < 0)
				return -1;
	}
	/* railmatch lists every prediction of the band in its metadata as
	 * "prediction_N: freq_hz=F order=N spacing_m=L ...". */
	for (i = 0; i < n; i++) {
		const rail_block *b = r[i]->matches;

		for (k = 0; b != NULL && k < rail_block_nmeta(b); k++) {
			const char *key = rail_block_meta_key(b, k);
			const char *v = rail_block_meta_value(b, k), *kk;
			double fr, sp;
			int on;

			if (strncmp(key, "prediction_", 11) != 0 ||
			    sscanf(v, "freq_hz=%lf order=%d spacing_m=%lf",
			    &fr, &on, &sp) != 3)
				continue;
			m = *np;
			kk = strstr(v, " kind=");
			if (pred_add(p, np, fr, on, sp, kk ?
			    rail_int_of(strtod(kk + 6, NULL)) : 0) < 0)
				return -1;
			if (*np > m)
				(*p)[m].faint = 1;
		}
	}
	for (i = 0; i < f->nb; i++) {
		const rail_block *b = f->b[i];
		const double *fr = col(b, "freq_hz");
		const double *on = col(b, "order");
		const double *sp = col(b, "spacing_m");
		const double *kd = col(b, "kind");

		if (strcmp(rail_block_table(b), "predict") != 0 || fr == NULL)
			continue;
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, fr[k], on ? rail_int_of(on[k]) : 0,
			    sp ? sp[k] : NAN, kd ? rail_int_of(kd[k]) : 0) < 0)
				return -1;
	}
	return 0;
}

static void
marker(double x, double y, const struct range *g, int logx)
{
	PLFLT tx[3], ty[3];
	double dx = (wx(logx, g->xhi) - wx(logx, g->xlo)) * 0.006;
	double dy = (g->yhi - g->ylo) * 0.025;

	x = wx(logx, x);
	tx[0] = x - dx;
	tx[1] = x + dx;
	tx[2] = x;
	ty[0] = ty[1] = y + 0.4 * dy + dy;
	ty[2] = y + 0.4 * dy;
	plfill(3, tx, ty);
}

/*
 * The legend (pllegend), outside the plot box on its right, where it
 * cannot hide a curve.  Its width is reserved before the box is set, from
 * the length of its texts.
 */
#define NLEG 24
#define LEG_MAXC 40	/* code points of a legend's text */

struct legend {
	int n;
	size_t maxlen;
	PLINT opt[NLEG], tcol[NLEG], bcol[NLEG], bpat[NLEG], lcol[NLEG];
	PLINT lsty[NLEG], scol[NLEG], snum[NLEG];
	PLFLT bscale[NLEG], bwidth[NLEG], lwidth[NLEG], sscale[NLEG];
	const char *text[NLEG], *sym[NLEG];
	char buf[NLEG][4 * LEG_MAXC + 1];
	char full[NLEG][256];	/* the texts whole, to shorten again */
};

static void
leg_add(struct legend *l, PLINT opt, int colour, int style, const char *text)
{
	int i = l->n;

	if (i >= NLEG)
		return;
	l->opt[i] = opt;
	l->tcol[i] = COL_FG;
	l->bcol[i] = l->lcol[i] = l->scol[i] = colour;
	l->bpat[i] = 0;
	l->bscale[i] = 0.8;
	l->bwidth[i] = 1;
	l->lsty[i] = style;
	l->lwidth[i] = style == 1 ? 1.5 : 1;
	l->snum[i] = 1;
	l->sscale[i] = 1;
	l->sym[i] = "\xe2\x96\xbc";	/* U+25BC, the peak marker's shape */
	/* A long name keeps its start and its end (what tells names of
	 * one campaign apart), in whole characters. */
	snprintf(l->full[i], sizeof l->full[i], "%s", text);
	rail_utf8_abbrev(l->buf[i], sizeof l->buf[i], text, LEG_MAXC, "~");
	l->text[i] = l->buf[i];
	if (rail_utf8_len(l->buf[i]) > l->maxlen)
		l->maxlen = rail_utf8_len(l->buf[i]);
	l->n++;
}

/* Character height (mm) at the current scale. */
static double
chr_mm(void)
{
	PLFLT def, ht;

	plgchr(&def, &ht);
	return ht;
}

/* Text extents, in character heights: along the text, per character, and
 * across it (measured on PLplot's cairo fonts, with a margin). */
#define CHR_W 0.8
#define CHR_ACROSS 1.2

#define LEG_SCALE 0.75	/* text of the legend, relative to base_chr */
#define LEG_SAMPLE 3.5	/* width of a legend's sample, in character heights */

/* The legend's width in mm (0 without one). */
static double
leg_width(const struct legend *l)
{
	double ht = chr_mm() * LEG_SCALE;

	if (l->n == 0)
		return 0;
	return ht * (LEG_SAMPLE + 2.5 + CHR_W * (double)l->maxlen);
}

/*
 * Set the plot box in the current subpage, with room for the tick labels
 * and axis labels (in character heights) and for a legend of lw mm on the
 * right; the box's size in mm.
 */
/* The narrower of the margins left and right of the last box set (mm):
 * a title centred on the box may reach that far past it either side. */
static double box_margin;

static void
set_box(double lw, double *wmm, double *hmm)
{
	PLFLT sx0, sx1, sy0, sy1;
	double ht = chr_mm(), w, h, l = 8.5 * ht, r = 2.5 * ht, b = 5.5 * ht,
	    t = 4 * ht;

	plgspa(&sx0, &sx1, &sy0, &sy1);
	w = sx1 - sx0;
	h = sy1 - sy0;
	if (lw > 0)
		r = fmin(lw + 1.5 * ht, 0.4 * w);
	box_margin = fmin(l, r);
	*wmm = fmax(w - l - r, 1);
	*hmm = fmax(h - b - t, 1);
	plsvpa(l, l + *wmm, b, b + *hmm);
}

static void
leg_draw(struct legend *l, double boxw_mm)
{
	PLFLT lw, lh;
	double ht = chr_mm() * LEG_SCALE;

	if (l->n == 0)
		return;
	pllegend(&lw, &lh, PL_LEGEND_BOUNDING_BOX,
	    PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_VIEWPORT,
	    0.012, 0, LEG_SAMPLE * ht / boxw_mm,
	    COL_BG, COL_FAINT, 1, 0, 0, l->n, l->opt, 1.0, LEG_SCALE, 2.0,
	    0, l->tcol, l->text, l->bcol, l->bpat, l->bscale, l->bwidth,
	    l->lcol, l->lsty, l->lwidth, l->scol, l->sscale, l->snum,
	    l->sym);
}

/* The legend's entries, for the SVG description. */
static void
leg_desc(const struct legend *l, struct desc *d)
{
	int i;

	if (l->n == 0)
		return;
	desc_add(d, "legend: ");
	for (i = 0; i < l->n; i++)
		desc_add(d, "%s%s", i > 0 ? ", " : "", l->text[i]);
	desc_add(d, "; ");
}

/*
 * Labels of the predicted lines: written upwards, beside their line (on
 * its left, else on its right), in rows under the top of the box.  A label
 * takes the first place where it meets neither another label nor a
 * labelled line (those run the whole height); predictions without a label
 * (unmatched ones, and any that find no room) stop under the rows.  Text
 * extents are reckoned from the character height: about 0.8 of it per
 * character along the text and 1.2 of it across.
 */
#define NROW 2

struct slot {
	double a, b;	/* mm from the box's left */
};

static int
slot_free(const struct slot *s, size_t n, double a, double b)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (a < s[i].b && b > s[i].a)
			return 0;
	return 1;
}

static void
pred_label(const struct pred *p, char *buf, size_t size)
{
	if (p->kind == 3)	/* RAIL_PRED_PINNED_PINNED: d, the fasteners' */
		snprintf(buf, size, "pinned-pinned  %.3g m", p->spacing);
	else if (isfinite(p->spacing))
		snprintf(buf, size, "n=%d  %.3g m", p->order, p->spacing);
	else
		snprintf(buf, size, "n=%d", p->order);
}

static int
pred_cmp(const void *a, const void *b)
{
	const struct pred *p = a, *q = b;

	return (p->f > q->f) - (p->f < q->f);
}

/*
 * Place the labels of pr[0..n): their row and centre.  x0, x1: the x
 * range (world); wmm: the box's width; ht: the labels' character height
 * (mm); *len: the longest label (mm).  The number of rows used, or -1.
 */
static int
place_labels(struct pred *pr, size_t n, int logx, double x0, double x1,
    double wmm, double ht, double *len)
{
	struct slot *s[NROW];
	size_t ns[NROW] = { 0 }, i;
	double g = 0.1 * ht, gap = 0.25 * ht, w = CHR_ACROSS * ht, *xm;
	int r, side, nrow = 0, ok = -1;
	char lab[64];

	*len = 0;
	for (r = 0; r < NROW; r++)
		s[r] = NULL;
	if ((xm = rail_calloc(n + 1, sizeof *xm)) == NULL)
		return -1;
	for (r = 0; r < NROW; r++)
		if ((s[r] = rail_calloc(2 * n + 1, sizeof *s[r])) == NULL)
			goto out;
	for (i = 0; i < n; i++) {
		pr[i].row = -1;
		xm[i] = (wx(logx, pr[i].f) - x0) / (x1 - x0) * wmm;
		if (pr[i].faint || !(xm[i] >= 0 && xm[i] <= wmm)) {
			xm[i] = NAN;
			continue;
		}
		pred_label(&pr[i], lab, sizeof lab);
		*len = fmax(*len, (CHR_W * (double)strlen(lab) + 0.5) * ht);
		for (r = 0; r < NROW; r++) {
			s[r][ns[r]].a = xm[i] - g;
			s[r][ns[r]++].b = xm[i] + g;
		}
	}
	for (i = 0; i < n; i++) {
		if (isnan(xm[i]))
			continue;
		for (r = 0; r < NROW && pr[i].row < 0; r++)
			for (side = -1; side <= 1 && pr[i].row < 0; side += 2) {
				double a = side < 0 ? xm[i] - gap - w :
				    xm[i] + gap;

				if (a < 0 || a + w > wmm ||
				    !slot_free(s[r], ns[r], a, a + w))
					continue;
				pr[i].row = r;
				pr[i].lx = a + w / 2;
				s[r][ns[r]].a = a;
				s[r][ns[r]++].b = a + w;
				if (r + 1 > nrow)
					nrow = r + 1;
			}
	}
	ok = nrow;
out:
	for (r = 0; r < NROW; r++)
		free(s[r]);
	free(xm);
	return ok;
}

/* Units as PLplot text: "m2 s-4 Hz-1" with superscript exponents. */
static void
unit_text(const char *u, char *buf, size_t size)
{
	size_t len = 0;
	const char *p;

	buf[0] = '\0';
	while (*u != '\0' && len + 16 < size) {
		if (*u == ' ') {
			buf[len++] = *u++;
			continue;
		}
		for (p = u; *p != '\0' && *p != ' ' && !(*p == '-' ||
		    (*p >= '0' && *p <= '9')); p++)
			buf[len++] = *p;
		if (p > u && (*p == '-' || (*p >= '0' && *p <= '9'))) {
			len += (size_t)snprintf(buf + len, size - len, "#u");
			for (; *p == '-' || (*p >= '0' && *p <= '9'); p++)
				if (len + 8 < size)
					buf[len++] = *p;
			len += (size_t)snprintf(buf + len, size - len, "#d");
		}
		for (; *p != '\0' && *p != ' '; p++)
			if (len + 8 < size)
				buf[len++] = *p;
		u = p;
	}
	buf[len] = '\0';
}

/*
 * A campaign: more than a handful of records overlaid are drawn as their
 * median PSD with the band where 10 to 90 % of them lie (dB, bin by bin,
 * on the first record's frequencies; another's are interpolated linearly
 * in dB), not as curves nobody can tell apart.
 */
#define HANDFUL 5

struct mband {
	const double *f;
	size_t n;
	double *med, *q10, *q90;
};

static void
mband_free(struct mband *m)
{
	free(m->med);
	free(m->q10);
	free(m->q90);
	memset(m, 0, sizeof *m);
}

static int
mband_make(const struct rec *const *r, size_t n, struct mband *m)
{
	const double *f0 = col(r[0]->psd, "freq_hz");
	size_t nb = rail_block_nrows(r[0]->psd), i, j, k, *at;
	double *v;

	memset(m, 0, sizeof *m);
	m->f = f0;
	m->n = nb;
	m->med = rail_calloc(nb + 1, sizeof *m->med);
	m->q10 = rail_calloc(nb + 1, sizeof *m->q10);
	m->q90 = rail_calloc(nb + 1, sizeof *m->q90);
	v = rail_calloc(n + 1, sizeof *v);
	at = rail_calloc(n + 1, sizeof *at);
	if (m->med == NULL || m->q10 == NULL || m->q90 == NULL || v == NULL ||
	    at == NULL) {
		free(v);
		free(at);
		mband_free(m);
		return -1;
	}
	for (j = 0; j < nb; j++) {
		size_t q = 0;

		for (i = 0; i < n; i++) {
			const double *f = col(r[i]->psd, "freq_hz");
			const double *p = col(r[i]->psd, "psd");
			size_t mi = rail_block_nrows(r[i]->psd);
			double y = NAN;

			k = at[i];
			while (k + 1 < mi && f[k + 1] <= f0[j])
				k++;
			at[i] = k;
			if (k < mi && f[k] == f0[j])
				y = db(p[k]);
			else if (k + 1 < mi && f[k] < f0[j] && f[k + 1] > f0[j])
				y = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
				    (f0[j] - f[k]) / (f[k + 1] - f[k]);
			if (isfinite(y))
				v[q++] = y;
		}
		qsort(v, q, sizeof *v, rail_dbl_cmp);
		m->med[j] = rail_quantile(v, q, 0.5);
		m->q10[j] = rail_quantile(v, q, 0.1);
		m->q90[j] = rail_quantile(v, q, 0.9);
	}
	free(v);
	free(at);
	return 0;
}

/*
 * At most as many legend entries as the box's height holds (pllegend
 * centres the legend on the box: one taller would lose its top); the
 * last then says how many more there were.
 */
static void
leg_fit(struct legend *l, double hmm)
{
	double pitch = 2.0 * chr_mm() * LEG_SCALE;
	int max = (int)floor(hmm / pitch) - 1;

	if (max < 1)
		max = 1;
	if (l->n <= max)
		return;
	snprintf(l->buf[max - 1], sizeof l->buf[max - 1], "+%d more",
	    l->n - max + 1);
	l->opt[max - 1] = PL_LEGEND_NONE;
	l->n = max;
}

/* A title shortened with "..." to fit w mm at the current size: in its
 * middle, so that its end (the pass, the speed, the rate) stays.  t holds
 * 512 bytes. */
static void
fit_title(char *t, double wmm)
{
	size_t max = (size_t)(wmm / (CHR_W * chr_mm()));
	char s[512];

	if (rail_utf8_len(t) <= max || max < 8)
		return;
	snprintf(s, sizeof s, "%s", t);
	/* "..." is three characters where the abbreviation reckons one. */
	rail_utf8_abbrev(t, 512, s, max - 2, "...");
}

/*
 * The legend's width (mm), its texts shortened (start and end kept) until
 * the legend and extra mm take at most the 40 % of the subpage's width
 * that set_box gives them: a legend never runs off the picture.
 */
static double
leg_room(struct legend *l, double extra)
{
	PLFLT sx0, sx1, sy0, sy1;
	double cap, ht = chr_mm();
	int i;

	plgspa(&sx0, &sx1, &sy0, &sy1);
	cap = 0.4 * (sx1 - sx0) - 1.5 * ht - extra;
	while (l->n > 0 && leg_width(l) > cap && l->maxlen > 8) {
		size_t m = l->maxlen - 1;

		l->maxlen = 0;
		for (i = 0; i < l->n; i++) {
			if (rail_utf8_len(l->buf[i]) > m)
				rail_utf8_abbrev(l->buf[i], sizeof l->buf[i],
				    l->full[i], m, "~");
			if (rail_utf8_len(l->buf[i]) > l->maxlen)
				l->maxlen = rail_utf8_len(l->buf[i]);
		}
	}
	return leg_width(l) + extra;
}

/* The lowest value drawn (dB) between world x a and b: the 10 % curve of
 * a campaign, else each record's PSD and lower bound. */
static double
column_min(const struct rec *const *r, size_t n, const struct mband *mb,
    double a, double b, int logx)
{
	double lo = INFINITY, x;
	size_t i, k, m;

	if (mb != NULL) {
		for (k = 0; k < mb->n; k++)
			if ((x = wx(logx, mb->f[k])) >= a && x <= b &&
			    isfinite(mb->q10[k]))
				lo = fmin(lo, mb->q10[k]);
		return lo;
	}
	for (i = 0; i < n; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *pl = col(r[i]->psd, "psd_lo");

		m = rail_block_nrows(r[i]->psd);
		for (k = 0; k < m; k++) {
			if (!((x = wx(logx, f[k])) >= a && x <= b))
				continue;
			if (isfinite(db(p[k])))
				lo = fmin(lo, db(p[k]));
			if (pl != NULL && n == 1 && isfinite(db(pl[k])))
				lo = fmin(lo, db(pl[k]));
		}
	}
	return lo;
}

/* One PSD panel with records r[0..n). */
static int
psd_panel(const rail_figure *fig, const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct desc *d, int *npeaks)
{
	struct range g;
	struct pred *pr = NULL;
	struct legend leg;
	size_t i, k, m, npr = 0;
	double blo, bhi, *xs = NULL, *ys = NULL, wmm, hmm, lht, rowh, top;
	double ytop, x0, x1;
	char title[512], lab[64], ylab[128], ytext[192];
	const char *u;
	int logx = o->logx, rc = -1, nrow, any_conf = 0, any_faint = 0;
	int any_pred = 0, any_peak = 0, campaign;
	struct mband mb;
	PLFLT bx[4], by[4];

	memset(&leg, 0, sizeof leg);
	memset(&mb, 0, sizeof mb);
	band_of(r, n, o, &blo, &bhi);
	psd_range(r, n, o, &g, &ytop);
	campaign = n > HANDFUL && !o->grid;
	if (campaign) {
		double lo = INFINITY, hi = -INFINITY;

		if (mband_make(r, n, &mb) < 0)
			return -1;
		/* The y range of what is drawn: the band, not the deepest
		 * notch or highest bound of any one record. */
		for (k = 0; k < mb.n; k++)
			if (mb.f[k] >= g.xlo && mb.f[k] <= g.xhi &&
			    isfinite(mb.q10[k]) && isfinite(mb.q90[k])) {
				lo = fmin(lo, mb.q10[k]);
				hi = fmax(hi, mb.q90[k]);
			}
		if (isfinite(lo)) {
			ytop = hi + 1;
			if (!isfinite(o->ylo))
				g.ylo = 10 * floor((lo - 3) / 10);
		}
	}
	if (predictions(fig, r, n, &pr, &npr) < 0)
		return -1;
	if (npr > 0)
		qsort(pr, npr, sizeof *pr, pred_cmp);
	for (i = 0; i < npr; i++) {
		if (pr[i].f < g.xlo || pr[i].f > g.xhi)
			continue;
		any_faint |= pr[i].faint;
		any_pred |= !pr[i].faint;
	}
	for (i = 0; i < n; i++) {
		any_conf |= col(r[i]->psd, "psd_lo") != NULL &&
		    col(r[i]->psd, "psd_hi") != NULL;
		any_peak |= r[i]->peaks != NULL &&
		    rail_block_nrows(r[i]->peaks) > 0;
	}
	/* The legend, unless one panel of a grid. */
	if (campaign) {
		snprintf(lab, sizeof lab, "median of %zu records", n);
		leg_add(&leg, PL_LEGEND_LINE, COL_CURVE0, 1, lab);
		leg_add(&leg, PL_LEGEND_COLOR_BOX, COL_CONF, 1,
		    "10-90 % of records");
		any_peak = 0;
	}
	if (!o->grid) {
		for (i = 0; i < n && n > 1 && !campaign; i++)
			leg_add(&leg, PL_LEGEND_LINE, COL_CURVE0 +
			    (int)(i % NCURVE), 1, r[i]->name);
		if (n == 1)
			leg_add(&leg, PL_LEGEND_LINE, COL_CURVE0, 1, "PSD");
		if (any_conf && n == 1) {
			const char *c = rail_block_get(r[0]->psd, "confidence");
			double cv;

			if (c != NULL && sscanf(c, "%lf", &cv) == 1 && cv > 0 &&
			    cv < 1)
				snprintf(lab, sizeof lab, "%g%% confidence",
				    100 * cv);
			else
				snprintf(lab, sizeof lab, "confidence band");
			leg_add(&leg, PL_LEGEND_COLOR_BOX, COL_CONF, 1, lab);
		}
		if (any_peak)
			leg_add(&leg, PL_LEGEND_SYMBOL, COL_PEAK_KEY, 1,
			    "peak");
		if (any_pred)
			leg_add(&leg, PL_LEGEND_LINE, COL_PRED, 2, "predicted");
		if (any_faint)
			leg_add(&leg, PL_LEGEND_LINE, COL_FAINT, 3,
			    "predicted, no peak");
		if (bhi > blo && bhi > g.xlo && blo < g.xhi) {
			snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
			leg_add(&leg, PL_LEGEND_COLOR_BOX, COL_BAND, 1, lab);
		}
	}
	set_box(leg_room(&leg, 0), &wmm, &hmm);
	leg_fit(&leg, hmm);
	x0 = wx(logx, g.xlo);
	x1 = wx(logx, g.xhi);
	plschr(0, 0.7 * base_chr);
	lht = chr_mm();
	plschr(0, base_chr);
	if ((nrow = place_labels(pr, npr, logx, x0, x1, wmm, lht, &rowh)) < 0)
		goto out;
	rowh += 0.5 * lht;	/* the pitch of the rows */
	/*
	 * The y range is the data's: room above them for the peak markers
	 * only, in whole 5 dB.  The labels stand at the foot of their lines,
	 * where a predicted line's own column of data is low (a matched
	 * line runs through its peak, so a label at the top would need room
	 * above the highest peak); the bottom goes down only as far as the
	 * lowest column under a label needs (lam: the rows' share of the
	 * box's height).
	 */
	if (!isfinite(o->yhi)) {
		g.yhi = ytop + 0.08 * (ytop - g.ylo);
		g.yhi = 5 * ceil(g.yhi / 5) + 0.0;	/* not -0 */
	}
	if (!isfinite(o->ylo) && nrow > 0) {
		double lam = (nrow * rowh + 0.6 * lht) / hmm, lo = g.ylo;

		if (lam > 0.6)
			lam = 0.6;
		for (i = 0; i < npr; i++) {
			double c, hw = 1.5 * CHR_ACROSS * lht / wmm * (x1 - x0);

			if (pr[i].row < 0)
				continue;
			c = column_min(r, n, campaign ? &mb : NULL,
			    wx(logx, pr[i].f) - hw, wx(logx, pr[i].f) + hw,
			    logx);
			if (isfinite(c))
				lo = fmin(lo, (c - 1 - lam * g.yhi) /
				    (1 - lam));
		}
		g.ylo = 10 * floor(lo / 10);
	}
	plwind(x0, x1, g.ylo, g.yhi);
	desc_add(d, "x range: %g-%g Hz; ", g.xlo, g.xhi);
	desc_add(d, "y range: %g-%g dB; ", g.ylo, g.yhi);
	/* The top of the label rows, in dB. */
	top = g.ylo + (nrow * rowh + 0.3 * lht) / hmm * (g.yhi - g.ylo);
	/* The band of interest, shaded, under everything. */
	if (bhi > blo && bhi > g.xlo && blo < g.xhi) {
		plcol0(COL_BAND);
		bx[0] = bx[3] = wx(logx, fmax(blo, g.xlo));
		bx[1] = bx[2] = wx(logx, fmin(bhi, g.xhi));
		by[0] = by[1] = g.ylo;
		by[2] = by[3] = g.yhi;
		plfill(4, bx, by);
		desc_add(d, "band: %g-%g Hz; ", blo, bhi);
	}
	plcol0(COL_GRID);
	plbox(logx ? "glh" : "g", 0, 0, "g", 0, 0);
	if (campaign && (xs = rail_calloc(2 * mb.n + 1, sizeof *xs)) != NULL &&
	    (ys = rail_calloc(2 * mb.n + 1, sizeof *ys)) != NULL) {
		size_t a = 0, b, c, q;

		/* The 10-90 % band, one polygon per finite run, then the
		 * median over it. */
		while (a < mb.n) {
			for (; a < mb.n; a++)
				if (isfinite(wx(logx, mb.f[a])) &&
				    mb.f[a] >= g.xlo && mb.f[a] <= g.xhi &&
				    isfinite(mb.q10[a]) && isfinite(mb.q90[a]))
					break;
			for (b = a; b < mb.n; b++)
				if (!(isfinite(wx(logx, mb.f[b])) &&
				    mb.f[b] >= g.xlo && mb.f[b] <= g.xhi &&
				    isfinite(mb.q10[b]) && isfinite(mb.q90[b])))
					break;
			if (b - a >= 2) {
				for (q = 0, c = a; c < b; c++, q++) {
					xs[q] = wx(logx, mb.f[c]);
					ys[q] = fmin(fmax(mb.q90[c], g.ylo),
					    g.yhi);
				}
				for (c = b; c-- > a; q++) {
					xs[q] = wx(logx, mb.f[c]);
					ys[q] = fmin(fmax(mb.q10[c], g.ylo),
					    g.yhi);
				}
				plcol0(COL_CONF);
				plfill((PLINT)q, xs, ys);
			}
			a = b;
		}
		for (k = 0; k < mb.n; k++) {
			int in = mb.f[k] >= g.xlo && mb.f[k] <= g.xhi;

			xs[k] = in ? wx(logx, mb.f[k]) : NAN;
			ys[k] = in ? fmin(fmax(mb.med[k], g.ylo), g.yhi) : NAN;
		}
		plcol0(COL_CURVE0);
		plwidth(1.6);
		line_runs(xs, ys, mb.n);
		plwidth(1);
		desc_add(d, "median of %zu records; 10-90%% band; ", n);
	}
	for (i = 0; i < n && !campaign; i++) {
		const double *f = col(r[i]->psd, "freq_hz");
		const double *p = col(r[i]->psd, "psd");
		const double *lo = col(r[i]->psd, "psd_lo");
		const double *hi = col(r[i]->psd, "psd_hi");

		m = rail_block_nrows(r[i]->psd);
		free(xs);
		free(ys);
		xs = rail_calloc(2 * m + 1, sizeof *xs);
		ys = rail_calloc(2 * m + 1, sizeof *ys);
		if (xs == NULL || ys == NULL)
			goto out;
		/* Confidence band: psd_hi forward, psd_lo back, one polygon
		 * per run of finite values within the x range. */
		if (lo != NULL && hi != NULL && n == 1) {
			size_t a = 0, b, c, q;

			while (a < m) {
				for (; a < m; a++)
					if (isfinite(wx(logx, f[a])) &&
					    f[a] >= g.xlo && f[a] <= g.xhi &&
					    hi[a] > 0 && lo[a] > 0)
						break;
				for (b = a; b < m; b++)
					if (!(isfinite(wx(logx, f[b])) &&
					    f[b] >= g.xlo && f[b] <= g.xhi &&
					    hi[b] > 0 && lo[b] > 0))
						break;
				if (b - a >= 2) {
					for (q = 0, c = a; c < b; c++, q++) {
						xs[q] = wx(logx, f[c]);
						ys[q] = fmin(fmax(db(hi[c]),
						    g.ylo), g.yhi);
					}
					for (c = b; c-- > a; q++) {
						xs[q] = wx(logx, f[c]);
						ys[q] = fmin(fmax(db(lo[c]),
						    g.ylo), g.yhi);
					}
					plcol0(COL_CONF);
					plfill((PLINT)q, xs, ys);
				}
				a = b;
			}
			desc_add(d, "confidence band; ");
		}
		for (k = 0; k < m; k++) {
			int in = f[k] >= g.xlo && f[k] <= g.xhi;

			xs[k] = in ? wx(logx, f[k]) : NAN;
			ys[k] = in ? fmin(fmax(db(p[k]), g.ylo), g.yhi) : NAN;
		}
		plcol0(n == 1 ? COL_CURVE0 : COL_CURVE0 + (int)(i % NCURVE));
		plwidth(1.2);
		line_runs(xs, ys, m);
		plwidth(1);
		desc_add(d, "record: %s; ", r[i]->name);
	}
	/* Predicted interference frequencies: dashed lines from their
	 * label up; dotted, unlabelled and above the labels when no peak
	 * matched them. */
	plschr(0, 0.7 * base_chr);
	for (i = 0; i < npr; i++) {
		PLFLT lx[2], ly[2];

		if (pr[i].f < g.xlo || pr[i].f > g.xhi)
			continue;
		lx[0] = lx[1] = wx(logx, pr[i].f);
		ly[0] = pr[i].row >= 0 ? g.ylo : top;
		ly[1] = g.yhi;
		plcol0(pr[i].faint ? COL_FAINT : COL_PRED);
		pllsty(pr[i].faint ? 3 : 2);
		plline(2, lx, ly);
		pllsty(1);
		if (pr[i].faint) {
			desc_add(d, "predicted (not observed): %.6g Hz n=%d "
			    "%.3g m; ", pr[i].f, pr[i].order, pr[i].spacing);
			continue;
		}
		pred_label(&pr[i], lab, sizeof lab);
		if (pr[i].row < 0) {
			desc_add(d, "predicted: %.6g Hz %s (no room for the "
			    "label); ", pr[i].f, lab);
			continue;
		}
		/* Rotated text: the reference point is at the middle of its
		 * height, at its start for justification 0. */
		plptex(x0 + pr[i].lx / wmm * (x1 - x0),
		    g.ylo + (pr[i].row * rowh + 0.3 * lht) / hmm *
		    (g.yhi - g.ylo), 0, 1, 0, lab);
		desc_add(d, "predicted: %.6g Hz %s; ", pr[i].f, lab);
	}
	plschr(0, base_chr);
	/* Peaks: filled triangles of a colour used for nothing else. */
	plcol0(COL_PEAK);
	for (i = 0; i < n && !campaign; i++) {
		const double *pf = col(r[i]->peaks, "freq_hz");
		const double *pp = col(r[i]->peaks, "psd");
		const double *pl = col(r[i]->peaks, "level_db");

		if (pf == NULL || (pp == NULL && pl == NULL))
			continue;
		m = rail_block_nrows(r[i]->peaks);
		for (k = 0; k < m; k++) {
			double y = pl != NULL ? pl[k] : db(pp[k]);

			if (!isfinite(y) || !(pf[k] >= g.xlo && pf[k] <= g.xhi))
				continue;
			if (logx && pf[k] <= 0)
				continue;
			marker(pf[k], y, &g, logx);
			(*npeaks)++;
			desc_add(d, "peak: %.6g Hz %.4g dB; ", pf[k], y);
		}
	}
	plcol0(COL_FG);
	plbox(logx ? "bcnstl" : "bcnst", 0, 0, "bcnstv", 0, 0);
	if (o->title != NULL)
		snprintf(title, sizeof title, "%s", o->title);
	else if (n == 1)
		record_title(r[0], title, sizeof title);
	else
		snprintf(title, sizeof title, "%zu records", n);
	u = rail_block_column_unit(r[0]->psd,
	    (size_t)rail_block_find_column(r[0]->psd, "psd"));
	if (u == NULL || *u == '\0')
		u = "unit2 Hz-1";
	snprintf(ylab, sizeof ylab, "PSD (dB re 1 %s)", u);
	unit_text(u, lab, sizeof lab);
	snprintf(ytext, sizeof ytext, "PSD (dB re 1 %s)", lab);
	fit_title(title, wmm + 2 * fmax(box_margin - chr_mm(), 0));
	pllab("Frequency (Hz)", ytext, title);
	desc_add(d, "title: %s; x: Frequency (Hz); y: %s; ", title, ylab);
	leg_draw(&leg, wmm);
	leg_desc(&leg, d);
	rc = 0;
out:
	mband_free(&mb);
	free(xs);
	free(ys);
	free(pr);
	return rc;
}

/*
 * Why curve b of block i cannot be drawn on the logarithmic axes, as a
 * note: anypx tells whether any of its values had a positive x.
 */
static int
note_undrawn(rail_figure *fig, size_t i, const rail_plot_opts *o,
    const char *y, const char *what, int anypx)
{
	if (o->logx && !anypx)
		return note_add(fig, i, "curve %s (%s): no positive x values, "
		    "not drawn on a log x axis", y, what);
	if (o->logx)
		return note_add(fig, i, "curve %s (%s): no positive values "
		    "where x is positive, not drawn on log axes", y, what);
	return note_add(fig, i, "curve %s (%s): no positive values, not drawn "
	    "on a log axis", y, what);
}

/*
 * x-y curves of columns of every block that has them.  The data of a curve
 * are its rows with finite x and y (within --xrange); the x range is the
 * data's, the y range that of the values drawn.  On a logarithmic axis the
 * values <= 0 are not drawn (a gap in the line); a curve with no value
 * left is not drawn, not in the legend, and noted (rail_figure_note).
 */
static int
xy_panel(rail_figure *fig, const rail_plot_opts *o, struct desc *d)
{
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	size_t i, j, k, m, ncurve = 0, nfound = 0, ndata = 0;
	double *xs = NULL, *ys = NULL, *vals = NULL, wmm, hmm;
	struct legend lg;
	const char *xunit = NULL, *yunit = NULL, *title = NULL;
	char xl[128], yl[256], leg[128], what[128], tbuf[512];
	int pass, rc = -1;

	memset(&lg, 0, sizeof lg);
	for (pass = 0; pass < 2; pass++) {
		ncurve = nfound = ndata = 0;
		for (i = 0; i < fig->nb; i++) {
			const rail_block *b = fig->b[i];
			long jx = rail_block_find_column(b, o->xcol);
			long jb = o->by ? rail_block_find_column(b, o->by) : -1;
			const double *x, *bycol;
			size_t nv = 0, v;

			if (jx < 0 || (o->by != NULL && jb < 0))
				continue;
			x = rail_block_column(b, (size_t)jx);
			bycol = jb >= 0 ? rail_block_column(b, (size_t)jb) : NULL;
			m = rail_block_nrows(b);
			free(vals);
			if ((vals = rail_calloc(m + 1, sizeof *vals)) == NULL)
				goto out;
			/* The distinct values of the --by column, in order. */
			if (bycol != NULL) {
				for (k = 0; k < m; k++) {
					for (v = 0; v < nv; v++)
						if (vals[v] == bycol[k])
							break;
					if (v == nv)
						vals[nv++] = bycol[k];
				}
			} else
				nv = 1;
			for (j = 0; j < o->nycols; j++) {
				long jy = rail_block_find_column(b, o->ycols[j]);
				const double *y;

				if (jy < 0)
					continue;
				y = rail_block_column(b, (size_t)jy);
				if (xunit == NULL) {
					xunit = rail_block_column_unit(b,
					    (size_t)jx);
					yunit = rail_block_column_unit(b,
					    (size_t)jy);
					title = rail_block_table(b);
				}
				for (v = 0; v < nv; v++) {
					size_t q = 0, nd = 0, ns = 0;
					int anypx = 0;

					nfound++;
					free(xs);
					free(ys);
					xs = rail_calloc(m + 1, sizeof *xs);
					ys = rail_calloc(m + 1, sizeof *ys);
					if (xs == NULL || ys == NULL)
						goto out;
					for (k = 0; k < m; k++) {
						int in;

						if (bycol != NULL &&
						    bycol[k] != vals[v])
							continue;
						in = isfinite(x[k]) &&
						    isfinite(y[k]) &&
						    !(isfinite(o->xlo) &&
						    x[k] < o->xlo) &&
						    !(isfinite(o->xhi) &&
						    x[k] > o->xhi);
						xs[q] = in ? wx(o->logx, x[k]) :
						    NAN;
						ys[q] = in ? wx(o->logy, y[k]) :
						    NAN;
						nd += in;
						if (isfinite(xs[q])) {
							anypx = 1;
							if (pass == 0) {
								xlo = fmin(xlo,
								    xs[q]);
								xhi = fmax(xhi,
								    xs[q]);
							}
						}
						if (isfinite(xs[q]) &&
						    isfinite(ys[q])) {
							ns++;
							if (pass == 0) {
								ylo = fmin(ylo,
								    ys[q]);
								yhi = fmax(yhi,
								    ys[q]);
							}
						}
						q++;
					}
					if (bycol != NULL) {
						snprintf(leg, sizeof leg, "%s %s=%g",
						    o->ycols[j], o->by, vals[v]);
						snprintf(what, sizeof what,
						    "%s %g", o->by, vals[v]);
					} else {
						snprintf(leg, sizeof leg, "%s %s",
						    rail_block_record(b),
						    o->ycols[j]);
						snprintf(what, sizeof what, "%s",
						    rail_block_record(b));
					}
					ndata += nd > 0;
					if (ns == 0) {
						if (nd == 0)
							continue;
						if (pass == 0 && note_undrawn(fig,
						    i, o, o->ycols[j], what,
						    anypx) < 0)
							goto out;
						if (pass == 1)
							desc_add(d, "not drawn "
							    "(no value for the "
							    "log axis): %s; ",
							    leg);
						continue;
					}
					if (pass == 0)
						leg_add(&lg, PL_LEGEND_LINE,
						    COL_CURVE0 +
						    (int)(ncurve % NCURVE), 1, leg);
					if (pass == 1) {
						plcol0(COL_CURVE0 +
						    (int)(ncurve % NCURVE));
						line_runs(xs, ys, q);
						desc_add(d, "curve: %s", leg);
						if (ns < nd)
							desc_add(d, " (%zu of "
							    "%zu values <= 0 not "
							    "drawn)", nd - ns,
							    nd);
						desc_add(d, "; ");
					}
					ncurve++;
				}
			}
		}
		if (pass == 0) {
			if (nfound == 0) {
				/* x may be a metadata key (speed_mps) that
				 * the tables lack: say that too. */
				rc = rail_fail("no table has the columns %s and "
				    "%s%s%s%s%s%s", o->xcol, o->ycols[0],
				    o->by ? " and " : "", o->by ? o->by : "",
				    o->by ? "" : ", nor a metadata entry ",
				    o->by ? "" : o->xcol, o->by ? "" :
				    strcmp(o->xcol, "speed_mps") == 0 ?
				    " (no speed: railwelch --meta speed=...)" :
				    "");
				goto out;
			}
			if (ndata == 0) {
				rc = rail_fail("no finite values of %s and %s%s",
				    o->xcol, o->ycols[0], isfinite(o->xlo) ?
				    " within --xrange" : "");
				goto out;
			}
			if (ncurve == 0) {
				rc = rail_fail("no curve has a value that the "
				    "logarithmic axis can show");
				goto out;
			}
			if (xhi <= xlo) {
				xlo -= 0.5;
				xhi = xlo + 1;
			}
			if (yhi <= ylo) {
				yhi = ylo + 1;
				ylo -= 1;
			}
			if (isfinite(o->ylo)) {
				ylo = wx(o->logy, o->ylo);
				yhi = wx(o->logy, o->yhi);
			} else {
				double pad = 0.05 * (yhi - ylo);

				ylo -= pad;
				yhi += pad;
			}
			if (isfinite(o->xlo)) {
				xlo = wx(o->logx, o->xlo);
				xhi = wx(o->logx, o->xhi);
			}
			if (ndata < 2)
				lg.n = 0;
			set_box(leg_room(&lg, 0), &wmm, &hmm);
			leg_fit(&lg, hmm);
			plwind(xlo, xhi, ylo, yhi);
			plcol0(COL_GRID);
			plbox(o->logx ? "glh" : "g", 0, 0, o->logy ? "glh" :
			    "g", 0, 0);
		}
	}
	plcol0(COL_FG);
	plbox(o->logx ? "bcnstl" : "bcnst", 0, 0,
	    o->logy ? "bcnstvl" : "bcnstv", 0, 0);
	snprintf(xl, sizeof xl, "%s (%s)", o->xcol, xunit && *xunit ?
	    xunit : "1");
	if (o->nycols == 1)
		snprintf(yl, sizeof yl, "%s (%s)", o->ycols[0], yunit &&
		    *yunit ? yunit : "1");
	else
		snprintf(yl, sizeof yl, "(%s)", yunit && *yunit ? yunit : "1");
	if (o->title != NULL)
		title = o->title;
	snprintf(tbuf, sizeof tbuf, "%s", title ? title : "");
	fit_title(tbuf, wmm + 2 * fmax(box_margin - chr_mm(), 0));
	pllab(xl, yl, tbuf);
	leg_draw(&lg, wmm);
	leg_desc(&lg, d);
	desc_add(d, "x range: %g-%g; title: %s; x: %s; y: %s; ",
	    o->logx ? pow(10, xlo) : xlo, o->logx ? pow(10, xhi) : xhi, title,
	    xl, yl);
	rc = 0;
out:
	free(xs);
	free(ys);
	free(vals);
	return rc;
}

/*
 * Scatter against a metadata value: -x KEY names no column but a number
 * every table of a record carries (speed_mps, start_s, ...); each row of
 * the record's most derived table with the y column (matches, else peaks,
 * else any but psd and predictions) is a point at that value.  With y
 * freq_hz, the predictions of the records are lines over the x range: one
 * per prediction (spacing within 1 mm and frequency within 3 % of the
 * line's first), through its frequency at each record's x; explained
 * peaks (a pred_hz) and unexplained ones are marked apart.
 */
static int
meta_num(const rail_block *b, const char *key, double *v)
{
	const char *s = rail_block_get(b, key);

	return s != NULL && rail_parse_double(s, v) == 0 && isfinite(*v);
}

int
rail_plot_is_scatter(const rail_figure *fig, const rail_plot_opts *o)
{
	size_t i;
	double v;
	int meta = 0;

	if (o->xcol == NULL || o->by != NULL || o->nycols != 1)
		return 0;
	for (i = 0; i < fig->nb; i++) {
		if (rail_block_find_column(fig->b[i], o->xcol) >= 0)
			return 0;
		meta |= rail_block_find_column(fig->b[i], o->ycols[0]) >= 0 &&
		    meta_num(fig->b[i], o->xcol, &v);
	}
	return meta;
}

/* The table of block b's record that gives the points, or NULL. */
static int
scatter_source(const rail_figure *fig, const rail_block *b, const char *y)
{
	const char *t = rail_block_table(b);
	size_t i;

	if (rail_block_find_column(b, y) < 0 || strcmp(t, "predictions") == 0)
		return 0;
	if (strcmp(t, "matches") == 0)
		return 1;
	for (i = 0; i < fig->nr; i++) {
		const struct rec *r = &fig->r[i];

		if (strcmp(r->name, rail_block_record(b)) != 0)
			continue;
		if (r->matches != NULL &&
		    rail_block_find_column(r->matches, y) >= 0)
			return 0;
		if (strcmp(t, "psd") == 0 && r->peaks != NULL &&
		    rail_block_find_column(r->peaks, y) >= 0)
			return 0;
	}
	return strcmp(t, "psd") != 0;
}

struct sline {
	double spacing, f0;
	int order, seen, kind;
	double *x, *y;
	size_t n;
};

static void
sline_free(struct sline *l, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++) {
		free(l[i].x);
		free(l[i].y);
	}
	free(l);
}

/* Add the prediction (x, f) to its line, or start one. */
static int
sline_add(struct sline **l, size_t *n, double x, double f, double spacing,
    int order, int seen, int kind)
{
	struct sline *q;
	double *a, *b;
	size_t i;

	for (i = 0; i < *n; i++)
		if (rail_same_track((*l)[i].kind, (*l)[i].spacing, (*l)[i].f0,
		    kind, spacing, f))
			break;
	if (i == *n) {
		if ((q = rail_realloc(*l, (*n + 1) * sizeof *q)) == NULL)
			return -1;
		*l = q;
		memset(&q[i], 0, sizeof q[i]);
		q[i].spacing = spacing;
		q[i].f0 = f;
		q[i].order = order;
		q[i].kind = kind;
		(*n)++;
	}
	q = &(*l)[i];
	if ((a = rail_realloc(q->x, (q->n + 1) * sizeof *a)) == NULL)
		return -1;
	q->x = a;
	if ((b = rail_realloc(q->y, (q->n + 1) * sizeof *b)) == NULL)
		return -1;
	q->y = b;
	q->x[q->n] = x;
	q->y[q->n++] = f;
	q->seen |= seen;
	return 0;
}

/* A filled marker of radius rad mm: a circle (12-gon), or a diamond. */
static void
dot(double x, double y, double rx, double ry, int diamond)
{
	PLFLT px[12], py[12];
	int k, m = diamond ? 4 : 12;

	for (k = 0; k < m; k++) {
		double a = 2 * M_PI * k / m;

		px[k] = x + (diamond ? 1.3 : 1) * rx * cos(a);
		py[k] = y + (diamond ? 1.3 : 1) * ry * sin(a);
	}
	plfill(m, px, py);
}

/* A unit for a metadata key from its suffix (SPEC: SI everywhere). */
static const char *
key_unit(const char *k)
{
	size_t n = strlen(k);

	if (n > 4 && strcmp(k + n - 4, "_mps") == 0)
		return "m/s";
	if (n > 3 && strcmp(k + n - 3, "_hz") == 0)
		return "Hz";
	if (n > 2 && strcmp(k + n - 2, "_s") == 0)
		return "s";
	if (n > 2 && strcmp(k + n - 2, "_m") == 0)
		return "m";
	return "1";
}

/*
 * The wavelengths (m) of the kind 2 rows ("fixed wavelength") of the
 * summary tables among the figure's blocks, into lam (at most max); the
 * number of them.  Only against a speed in m/s (x = speed_mps), where the
 * line f = V / lambda means something.
 */
static size_t
wavelengths(const rail_figure *fig, const rail_plot_opts *o, double *lam,
    size_t max)
{
	size_t i, k, n = 0;

	if (strcmp(o->xcol, "speed_mps") != 0)
		return 0;
	for (i = 0; i < fig->nb; i++) {
		const rail_block *b = fig->b[i];
		const double *kd = col(b, "kind"), *wl = col(b,
		    "wavelength_mean_m");

		if (strcmp(rail_block_table(b), "summary") != 0 || kd == NULL ||
		    wl == NULL)
			continue;
		for (k = 0; k < rail_block_nrows(b); k++)
			if (kd[k] == 2 && wl[k] > 0 && isfinite(wl[k])) {
				if (lam != NULL && n < max)
					lam[n] = wl[k];
				n++;
			}
	}
	return lam != NULL && n > max ? max : n;
}

static int
scatter_panel(rail_figure *fig, const rail_plot_opts *o, struct desc *d,
    int *npoints)
{
	const char *y = o->ycols[0], *yunit = NULL;
	double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double wmm = 1, hmm = 1, rx = 0, ry = 0, v, lastlab = -INFINITY;
	struct sline *ln = NULL;
	struct legend lg;
	size_t i, k, m, nln = 0, nex = 0, nun = 0;
	char xl[160], yl[160], tbuf[512], lab[64];
	int pass, rc = -1, freq = strcmp(y, "freq_hz") == 0, paired = 0;

	memset(&lg, 0, sizeof lg);
	for (i = 0; i < fig->nb; i++) {
		const rail_block *b = fig->b[i];
		const double *yc;

		if (!meta_num(b, o->xcol, &v) || !scatter_source(fig, b, y))
			continue;
		yc = col(b, y);
		if (yunit == NULL)
			yunit = rail_block_column_unit(b,
			    (size_t)rail_block_find_column(b, y));
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++)
			if (isfinite(yc[k])) {
				xlo = fmin(xlo, v);
				xhi = fmax(xhi, v);
				ylo = fmin(ylo, yc[k]);
				yhi = fmax(yhi, yc[k]);
			}
	}
	if (!isfinite(xlo))
		return rail_fail("no finite values of %s in the tables with a "
		    "%s value", y, o->xcol);
	/* The predicted lines, from the predictions tables (else the
	 * predictions the matches name). */
	for (i = 0; freq && i < fig->nr; i++) {
		const struct rec *r = &fig->r[i];
		const rail_block *pb = r->pred ? r->pred : r->matches;
		const double *pf, *ps, *po, *ob, *kd;

		if (pb == NULL || !meta_num(pb, o->xcol, &v))
			continue;
		kd = col(pb, r->pred ? "kind" : "pred_kind");
		pf = col(pb, r->pred ? "freq_hz" : "pred_hz");
		ps = col(pb, "spacing_m");
		po = col(pb, "order");
		ob = r->pred ? col(pb, "observed") : NULL;
		if (pf == NULL || ps == NULL)
			continue;
		m = rail_block_nrows(pb);
		for (k = 0; k < m; k++) {
			if (!isfinite(pf[k]) || (isfinite(o->ylo) &&
			    (pf[k] < o->ylo || pf[k] > o->yhi)))
				continue;
			if (sline_add(&ln, &nln, v, pf[k], ps[k], po ?
			    rail_int_of(po[k]) : 0, ob ? ob[k] != 0 : 1, kd ?
			    rail_int_of(kd[k]) : 0) < 0)
				goto out;
			ylo = fmin(ylo, pf[k]);
			yhi = fmax(yhi, pf[k]);
		}
	}
	if (xhi - xlo < 1e-9 * fmax(fabs(xlo), 1)) {
		double h = fmax(0.1 * fabs(xlo), 1);

		xlo -= h;
		xhi += h;
	} else {
		double pad = 0.05 * (xhi - xlo);

		xlo -= pad;
		/* Room on the right for the lines' labels, past the last
		 * points. */
		xhi += nln > 0 ? 4 * pad : pad;
	}
	if (!(yhi > ylo)) {
		ylo -= 1;
		yhi += 1;
	} else {
		double pad = 0.06 * (yhi - ylo);

		ylo -= pad;
		yhi += pad;
	}
	if (isfinite(o->xlo)) {
		xlo = o->xlo;
		xhi = o->xhi;
	}
	if (isfinite(o->ylo)) {
		ylo = o->ylo;
		yhi = o->yhi;
	}
	/* The legend: what was drawn. */
	for (pass = 0; pass < 2; pass++) {
		for (i = 0; i < fig->nb; i++) {
			const rail_block *b = fig->b[i];
			const double *yc = col(b, y), *ph = col(b, "pred_hz");

			if (!meta_num(b, o->xcol, &v) ||
			    !scatter_source(fig, b, y))
				continue;
			m = rail_block_nrows(b);
			for (k = 0; k < m; k++) {
				int un = ph != NULL && isnan(ph[k]);

				if (!isfinite(yc[k]) || yc[k] < ylo ||
				    yc[k] > yhi || v < xlo || v > xhi)
					continue;
				if (pass == 0) {
					nun += un;
					nex += !un;
					paired |= ph != NULL;
					continue;
				}
				plcol0(un ? COL_UNEXP : COL_PEAK);
				dot(v, yc[k], rx, ry, un);
				(*npoints)++;
				desc_add(d, "%s: %g %g; ", un ? "unexplained" :
				    "point", v, yc[k]);
			}
		}
		if (pass == 1)
			break;
		if (nex > 0)
			leg_add(&lg, PL_LEGEND_COLOR_BOX, COL_PEAK_KEY, 1,
			    paired ? "peak, explained" : freq ? "peak" : y);
		if (nun > 0)
			leg_add(&lg, PL_LEGEND_COLOR_BOX, COL_UNEXP_KEY, 1,
			    "peak, unexplained");
		for (k = 0, v = 0; k < nln; k++)
			v += ln[k].seen ? 1 : 0;
		if (v > 0)
			leg_add(&lg, PL_LEGEND_LINE, COL_PRED, 2, "predicted");
		if (v < (double)nln)
			leg_add(&lg, PL_LEGEND_LINE, COL_FAINT, 3,
			    "predicted, no peak");
		if (wavelengths(fig, o, NULL, 0) > 0)
			leg_add(&lg, PL_LEGEND_LINE, COL_WL, 4,
			    "fixed wavelength");
		set_box(leg_room(&lg, 0), &wmm, &hmm);
		leg_fit(&lg, hmm);
		plwind(xlo, xhi, ylo, yhi);
		plcol0(COL_GRID);
		plbox("g", 0, 0, "g", 0, 0);
		rx = 0.9 * chr_mm() * 0.45 / wmm * (xhi - xlo);
		ry = 0.9 * chr_mm() * 0.45 / hmm * (yhi - ylo);
		/* The lines under the points, each labelled once at its
		 * right end when there is room. */
		plschr(0, 0.7 * base_chr);
		for (k = 0; k < nln; k++) {
			struct sline *q = &ln[k];
			size_t a, b;
			PLFLT lx[2], ly[2];
			double t;

			for (a = 1; a < q->n; a++)
				for (b = a; b > 0 && q->x[b - 1] > q->x[b]; b--) {
					t = q->x[b];
					q->x[b] = q->x[b - 1];
					q->x[b - 1] = t;
					t = q->y[b];
					q->y[b] = q->y[b - 1];
					q->y[b - 1] = t;
				}
			plcol0(q->seen ? COL_PRED : COL_FAINT);
			pllsty(q->seen ? 2 : 3);
			if (q->x[q->n - 1] == q->x[0]) {
				/* One x: its frequency across the range. */
				for (a = 1, t = q->y[0]; a < q->n; a++)
					t += q->y[a];
				lx[0] = xlo;
				lx[1] = xhi;
				ly[0] = ly[1] = t / (double)q->n;
				plline(2, lx, ly);
			} else
				line_runs(q->x, q->y, q->n);
			pllsty(1);
			pred_label(&(struct pred){ .order = q->order,
			    .spacing = q->spacing, .kind = q->kind }, lab,
			    sizeof lab);
			desc_add(d, "predicted%s: %s; ", q->seen ? "" :
			    " (not observed)", lab);
			t = (q->x[q->n - 1] == q->x[0] ? ly[0] : q->y[q->n - 1]);
			if (q->seen && t > ylo && t < yhi &&
			    fabs(t - lastlab) / (yhi - ylo) * hmm > 1.3 *
			    chr_mm()) {
				plcol0(COL_PRED);
				plptex(xhi - 0.01 * (xhi - xlo), t + 0.012 *
				    (yhi - ylo), 1, 0, 1, lab);
				desc_add(d, "label: %s; ", lab);
				lastlab = t;
			}
		}
		plschr(0, base_chr);
		/* The summary's fixed wavelengths: f = V / lambda. */
		{
			double lam[NLEG];
			size_t nw = wavelengths(fig, o, lam, NLEG), j;
			PLFLT lx[2], ly[2];

			plcol0(COL_WL);
			pllsty(4);
			for (j = 0; j < nw; j++) {
				/* The part of the line inside the box. */
				lx[0] = fmax(xlo, ylo * lam[j]);
				lx[1] = fmin(xhi, yhi * lam[j]);
				if (!(lx[1] > lx[0]))
					continue;
				ly[0] = lx[0] / lam[j];
				ly[1] = lx[1] / lam[j];
				plline(2, lx, ly);
				desc_add(d, "fixed wavelength: %g m; ", lam[j]);
			}
			pllsty(1);
		}
	}
	plcol0(COL_FG);
	plbox("bcnst", 0, 0, "bcnstv", 0, 0);
	snprintf(xl, sizeof xl, "%s (%s)", o->xcol, key_unit(o->xcol));
	snprintf(yl, sizeof yl, "%s (%s)", y, yunit && *yunit ? yunit : "1");
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : freq ?
	    "Peak frequency against speed" : "");
	if (o->title == NULL && !freq)
		snprintf(tbuf, sizeof tbuf, "%s against %s", y, o->xcol);
	fit_title(tbuf, wmm + 2 * fmax(box_margin - chr_mm(), 0));
	pllab(xl, yl, tbuf);
	leg_draw(&lg, wmm);
	leg_desc(&lg, d);
	desc_add(d, "x range: %g-%g; title: %s; x: %s; y: %s; points: %zu "
	    "explained, %zu unexplained; lines: %zu; ", xlo, xhi, tbuf, xl, yl,
	    nex, nun, nln);
	rc = 0;
out:
	sline_free(ln, nln);
	return rc;
}

/*
 * A waterfall: one row per record, ordered by a metadata value (speed, or
 * time with --order start_s), the PSD in dB as colour over the x range,
 * on the first record's frequencies (others interpolated, as the median).
 * The colours span the 2nd to the 99.5th percentile of the values shown,
 * so that a few deep notches do not wash out the rest.
 */
struct wrow {
	double key;
	const struct rec *r;
};

static int
wrow_cmp(const void *a, const void *b)
{
	const struct wrow *x = a, *y = b;

	if (isfinite(x->key) != isfinite(y->key))
		return isfinite(x->key) ? -1 : 1;
	if (isfinite(x->key) && x->key != y->key)
		return x->key < y->key ? -1 : 1;
	return rail_namecmp(x->r->name, y->r->name);
}

static int
waterfall_panel(const struct rec *const *r, size_t n,
    const rail_plot_opts *o, struct desc *d)
{
	const char *key = o->order ? o->order : "speed_mps";
	const double *f0 = col(r[0]->psd, "freq_hz");
	size_t nb = rail_block_nrows(r[0]->psd), i, j, k, nx = 0, j0, nall = 0;
	struct wrow *w = NULL;
	struct range g;
	double ytop, **z = NULL, *all = NULL, lo, hi, wmm, hmm, v;
	struct legend lg;
	char lab[64], tbuf[512];
	int rc = -1, step;

	memset(&lg, 0, sizeof lg);
	psd_range(r, n, o, &g, &ytop);
	for (j0 = 0; j0 < nb && !(f0[j0] >= g.xlo); j0++)
		;
	for (j = j0; j < nb && f0[j] <= g.xhi; j++)
		nx++;
	if (nx < 2)
		return rail_fail("fewer than two frequencies in the x range");
	if ((w = rail_calloc(n, sizeof *w)) == NULL ||
	    (z = rail_calloc(nx, sizeof *z)) == NULL ||
	    (all = rail_calloc(nx * n + 1, sizeof *all)) == NULL)
		goto out;
	for (i = 0; i < n; i++) {
		w[i].r = r[i];
		w[i].key = meta_num(r[i]->psd, key, &v) ? v : NAN;
	}
	qsort(w, n, sizeof *w, wrow_cmp);
	/* n + 1 values a column: plimage colours the cell between two
	 * samples by the first, so that n rows need n + 1 samples (the last
	 * repeats the top row). */
	for (j = 0; j < nx; j++)
		if ((z[j] = rail_calloc(n + 1, sizeof **z)) == NULL)
			goto out;
	for (i = 0; i < n; i++) {
		const double *f = col(w[i].r->psd, "freq_hz");
		const double *p = col(w[i].r->psd, "psd");
		size_t m = rail_block_nrows(w[i].r->psd);

		for (j = 0, k = 0; j < nx; j++) {
			double x = f0[j0 + j], y = NAN;

			while (k + 1 < m && f[k + 1] <= x)
				k++;
			if (k < m && f[k] == x)
				y = db(p[k]);
			else if (k + 1 < m && f[k] < x && f[k + 1] > x)
				y = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
				    (x - f[k]) / (f[k + 1] - f[k]);
			z[j][i] = y;
			if (isfinite(y))
				all[nall++] = y;
		}
	}
	qsort(all, nall, sizeof *all, rail_dbl_cmp);
	lo = rail_quantile(all, nall, 0.02);
	hi = rail_quantile(all, nall, 0.995);
	if (!(hi > lo))
		hi = lo + 1;
	/* plimage leaves values outside [lo, hi] blank: clamp them. */
	for (j = 0; j < nx; j++) {
		for (i = 0; i < n; i++)
			z[j][i] = isfinite(z[j][i]) ? fmin(fmax(z[j][i], lo), hi) :
			    lo;
		z[j][n] = z[j][n - 1];
	}
	for (k = 0; k < NRAMP; k++) {
		snprintf(lab, sizeof lab, "%.0f dB", round(lo + (hi - lo) *
		    (double)(NRAMP - 1 - k) / (NRAMP - 1)) + 0.0);
		leg_add(&lg, PL_LEGEND_COLOR_BOX, COL_RAMP0 + NRAMP - 1 -
		    (int)k, 1, lab);
	}
	set_box(leg_room(&lg, 8 * chr_mm()), &wmm, &hmm);
	plwind(g.xlo, g.xhi, 0, (double)n);
	{
		PLFLT pos[NRAMP], rr[NRAMP], gg[NRAMP], bb[NRAMP];

		for (k = 0; k < NRAMP; k++) {
			pos[k] = (double)k / (NRAMP - 1);
			rr[k] = ramp_rgb[k][0] / 255.0;
			gg[k] = ramp_rgb[k][1] / 255.0;
			bb[k] = ramp_rgb[k][2] / 255.0;
		}
		plscmap1l(1, NRAMP, pos, rr, gg, bb, NULL);
	}
	plimage((const PLFLT *const *)z, (PLINT)nx, (PLINT)n + 1, f0[j0],
	    f0[j0 + nx - 1], 0, (double)n, lo, hi, f0[j0], f0[j0 + nx - 1],
	    0, (double)n);
	plcol0(COL_FG);
	plbox("bcnst", 0, 0, "bc", 0, 0);
	/* The order's values beside the rows, as many as fit. */
	plschr(0, 0.7 * base_chr);
	step = (int)ceil(1.3 * chr_mm() / (hmm / (double)n));
	if (step < 1)
		step = 1;
	for (i = 0; i < n; i += (size_t)step) {
		if (!isfinite(w[i].key))
			snprintf(lab, sizeof lab, "-");
		else if (strcmp(key, "speed_mps") == 0)
			snprintf(lab, sizeof lab, "%.0f km/h", 3.6 * w[i].key);
		else
			snprintf(lab, sizeof lab, "%.4g", w[i].key);
		plmtex("rv", 0.6, ((double)i + 0.5) / (double)n, 0, lab);
		desc_add(d, "row %zu: %s %s; ", i + 1, w[i].r->name, lab);
	}
	plschr(0, base_chr);
	snprintf(tbuf, sizeof tbuf, "%s", o->title ? o->title : "");
	if (o->title == NULL)
		snprintf(tbuf, sizeof tbuf, "%zu records by %s, PSD in dB", n,
		    strcmp(key, "speed_mps") == 0 ? "speed" : key);
	fit_title(tbuf, wmm + 2 * fmax(box_margin - chr_mm(), 0));
	snprintf(lab, sizeof lab, "records by %s", strcmp(key, "speed_mps") ==
	    0 ? "speed" : key);
	pllab("Frequency (Hz)", lab, tbuf);
	leg_fit(&lg, hmm);
	{
		/* The colour scale right of the row labels. */
		PLFLT lw, lh;
		double ht = chr_mm() * LEG_SCALE;

		pllegend(&lw, &lh, PL_LEGEND_BOUNDING_BOX,
		    PL_POSITION_OUTSIDE | PL_POSITION_RIGHT |
		    PL_POSITION_VIEWPORT, 8 * chr_mm() / wmm, 0,
		    LEG_SAMPLE * ht / wmm, COL_BG, COL_FAINT, 1, 0, 0, lg.n,
		    lg.opt, 1.0, LEG_SCALE, 2.0, 0, lg.tcol, lg.text, lg.bcol,
		    lg.bpat, lg.bscale, lg.bwidth, lg.lcol, lg.lsty, lg.lwidth,
		    lg.scol, lg.sscale, lg.snum, lg.sym);
	}
	leg_desc(&lg, d);
	desc_add(d, "waterfall: %zu records ordered by %s; x range: %g-%g Hz; "
	    "title: %s; ", n, key, g.xlo, g.xhi, tbuf);
	rc = 0;
out:
	for (j = 0; z != NULL && j < nx; j++)
		free(z[j]);
	free(z);
	free(w);
	free(all);
	return rc;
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
	set_colours();
	plinit();
	base_chr = nx > 1 ? 0.8 : 1;
	if (nx * ny > 1)
		plssub((PLINT)nx, (PLINT)ny);
	plschr(0, base_chr);
	if (o->xcol != NULL) {
		pladv(0);
		rc = rail_plot_is_scatter(fig, o) ? scatter_panel(fig, o, &j->d,
		    &j->npeaks) : xy_panel(fig, o, &j->d);
	} else if (o->waterfall) {
		const char *key = o->order ? o->order : "speed_mps";
		size_t nk = 0;
		double kv;

		/* A misspelt or text key orders nothing: say so. */
		for (i = 0; i < n; i++)
			nk += meta_num(recs[i]->psd, key, &kv);
		pladv(0);
		if (nk == 0 && n > 1 && note_add(fig, 0, "--order %s: no record "
		    "has a number for this key; the rows are by name", key) < 0)
			rc = -1;
		else
			rc = waterfall_panel(recs, n, o, &j->d);
	} else if (o->grid) {
		/* One y range for every panel, so that levels compare at a
		 * glance: that of all records, with room above for the
		 * labels. */
		rail_plot_opts og = *o;
		struct range gr;
		double top;

		if (!isfinite(o->ylo)) {
			psd_range(recs, n, o, &gr, &top);
			og.ylo = gr.ylo;
			og.yhi = 5 * ceil((top + 0.25 * (top - gr.ylo)) / 5);
		}
		for (i = 0, rc = 0; i < n && rc == 0; i++) {
			pladv(0);
			rc = psd_panel(fig, &recs[i], 1, &og, &j->d, &j->npeaks);
		}
	} else {
		pladv(0);
		rc = psd_panel(fig, recs, n, o, &j->d, &j->npeaks);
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
		else if (j.recs != NULL && j.n == 1)
			record_title(j.recs[0], title, sizeof title);
		else if (j.recs != NULL)
			snprintf(title, sizeof title, "%zu records", j.n);
		else
			snprintf(title, sizeof title, "%s against %s",
			    o->ycols[0], o->xcol);
		desc_add(&j.d, "peaks: %d", j.npeaks);
		rc = j.d.failed ? rail_fail("out of memory") :
		    rail_plot_svg_annotate(tmp, title, j.d.s != NULL ? j.d.s : "");
	}
	if (rc == 0)
		rc = rail_file_commit(tmp, path, RAIL_FILE_SYNC);
	if (rc != 0)
		unlink(tmp);
	free(j.recs);
	free(j.d.s);
	return rc;
}
