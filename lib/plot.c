/*
 * railplot's pictures, drawn with PLplot.
 *
 * PLplot keeps global state: one figure is drawn at a time (plinit ...
 * plend), and its fatal errors, which would call exit(), are turned into a
 * -1 return by an exit handler that jumps back to rail_figure_render.
 */
#include "plot.h"

#include <sys/stat.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

struct rec {
	char *name;
	rail_block *psd, *peaks, *matches;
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
	COL_PEAK_KEY, COL_CURVE0 = 2, NCURVE = 8, NCOL = 17
};

static const int curve_rgb[NCURVE][3] = {
	{ 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 148, 103, 189 },
	{ 140, 86, 75 }, { 23, 190, 207 }, { 127, 127, 127 }, { 188, 189, 34 }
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
	    strcmp(t, "matches") != 0)
		return 0;
	if ((r = find_rec(f, rail_block_record(b))) == NULL)
		return -1;
	if (strcmp(t, "psd") == 0)
		r->psd = b;
	else if (strcmp(t, "peaks") == 0)
		r->peaks = b;
	else
		r->matches = b;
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

/* PLplot's fatal errors. */
static jmp_buf pl_jmp;
static char pl_msg[256];

static int
pl_exit(const char *msg)
{
	snprintf(pl_msg, sizeof pl_msg, "%s", msg);
	longjmp(pl_jmp, 1);
}

static void
pl_abort(const char *msg)
{
	if (pl_msg[0] == '\0')
		snprintf(pl_msg, sizeof pl_msg, "%s", msg);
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
	/* The legend's sample of a peak: nearly the markers' colour, but not
	 * it, so that the markers can still be counted. */
	plscol0(COL_PEAK_KEY, 205, 0, 102);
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
	int order;
	int faint;	/* predicted but not matched: unlabelled */
	int row;	/* label row, -1: no label */
	double lx;	/* label centre, mm from the box's left */
};

static int
pred_add(struct pred **p, size_t *n, double f, int order, double spacing)
{
	struct pred *q;
	size_t i;

	if (!isfinite(f))
		return 0;
	for (i = 0; i < *n; i++)
		if (fabs((*p)[i].f - f) < 1e-9 * f && (*p)[i].order == order)
			return 0;
	if ((q = rail_realloc(*p, (*n + 1) * sizeof *q)) == NULL)
		return -1;
	*p = q;
	q[*n].f = f;
	q[*n].order = order;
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

		if (ph == NULL)
			continue;
		m = rail_block_nrows(r[i]->matches);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, ph[k], on ? (int)on[k] : 0,
			    sp ? sp[k] : NAN) < 0)
				return -1;
	}
	/* railmatch lists every prediction of the band in its metadata as
	 * "prediction_N: freq_hz=F order=N spacing_m=L ...". */
	for (i = 0; i < n; i++) {
		const rail_block *b = r[i]->matches;

		for (k = 0; b != NULL && k < rail_block_nmeta(b); k++) {
			const char *key = rail_block_meta_key(b, k);
			const char *v = rail_block_meta_value(b, k);
			double fr, sp;
			int on;

			if (strncmp(key, "prediction_", 11) != 0 ||
			    sscanf(v, "freq_hz=%lf order=%d spacing_m=%lf",
			    &fr, &on, &sp) != 3)
				continue;
			m = *np;
			if (pred_add(p, np, fr, on, sp) < 0)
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

		if (strcmp(rail_block_table(b), "predict") != 0 || fr == NULL)
			continue;
		m = rail_block_nrows(b);
		for (k = 0; k < m; k++)
			if (pred_add(p, np, fr[k], on ? (int)on[k] : 0,
			    sp ? sp[k] : NAN) < 0)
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

struct legend {
	int n;
	size_t maxlen;
	PLINT opt[NLEG], tcol[NLEG], bcol[NLEG], bpat[NLEG], lcol[NLEG];
	PLINT lsty[NLEG], scol[NLEG], snum[NLEG];
	PLFLT bscale[NLEG], bwidth[NLEG], lwidth[NLEG], sscale[NLEG];
	const char *text[NLEG], *sym[NLEG];
	char buf[NLEG][48];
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
	snprintf(l->buf[i], sizeof l->buf[i], "%s", text);
	l->text[i] = l->buf[i];
	if (strlen(l->buf[i]) > l->maxlen)
		l->maxlen = strlen(l->buf[i]);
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
	if (isfinite(p->spacing))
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
	int any_pred = 0, any_peak = 0;
	PLFLT bx[4], by[4];

	memset(&leg, 0, sizeof leg);
	band_of(r, n, o, &blo, &bhi);
	psd_range(r, n, o, &g, &ytop);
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
	if (!o->grid) {
		for (i = 0; i < n && n > 1 && i < 16; i++)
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
	set_box(leg_width(&leg), &wmm, &hmm);
	x0 = wx(logx, g.xlo);
	x1 = wx(logx, g.xhi);
	plschr(0, 0.7 * base_chr);
	lht = chr_mm();
	plschr(0, base_chr);
	if ((nrow = place_labels(pr, npr, logx, x0, x1, wmm, lht, &rowh)) < 0)
		goto out;
	rowh += 0.5 * lht;	/* the pitch of the rows */
	/* Room above the data for the markers (4% of the box) and the label
	 * rows, in whole 5 dB. */
	if (!isfinite(o->yhi)) {
		double used = hmm - nrow * rowh - 0.06 * hmm - 0.5 * lht;

		if (used < 0.4 * hmm)
			used = 0.4 * hmm;
		g.yhi = g.ylo + (ytop - g.ylo) * hmm / used;
		g.yhi = 5 * ceil(g.yhi / 5);
	}
	plwind(x0, x1, g.ylo, g.yhi);
	desc_add(d, "x range: %g-%g Hz; ", g.xlo, g.xhi);
	/* The bottom of the label rows, in dB. */
	top = g.yhi - (nrow * rowh + 0.3 * lht) / hmm * (g.yhi - g.ylo);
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
	for (i = 0; i < n; i++) {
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
	/* Predicted interference frequencies: dashed lines up to their
	 * label; dotted, unlabelled and under the labels when no peak
	 * matched them. */
	plschr(0, 0.7 * base_chr);
	for (i = 0; i < npr; i++) {
		PLFLT lx[2], ly[2];

		if (pr[i].f < g.xlo || pr[i].f > g.xhi)
			continue;
		lx[0] = lx[1] = wx(logx, pr[i].f);
		ly[0] = g.ylo;
		ly[1] = pr[i].row >= 0 ? g.yhi : top;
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
		 * height, at its end for justification 1. */
		plptex(x0 + pr[i].lx / wmm * (x1 - x0),
		    g.yhi - (pr[i].row * rowh + 0.3 * lht) / hmm *
		    (g.yhi - g.ylo), 0, 1, 1, lab);
		desc_add(d, "predicted: %.6g Hz %s; ", pr[i].f, lab);
	}
	plschr(0, base_chr);
	/* Peaks: filled triangles of a colour used for nothing else. */
	plcol0(COL_PEAK);
	for (i = 0; i < n; i++) {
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
	pllab("Frequency (Hz)", ytext, title);
	desc_add(d, "title: %s; x: Frequency (Hz); y: %s; ", title, ylab);
	leg_draw(&leg, wmm);
	leg_desc(&leg, d);
	rc = 0;
out:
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
	char xl[128], yl[256], leg[128], what[128];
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
				rc = rail_fail("no table has the columns %s and "
				    "%s%s%s", o->xcol, o->ycols[0],
				    o->by ? " and " : "", o->by ? o->by : "");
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
			set_box(leg_width(&lg), &wmm, &hmm);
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
	pllab(xl, yl, title);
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

static void
xml_escaped(FILE *f, const char *s)
{
	for (; *s; s++) {
		if (*s == '<')
			fputs("&lt;", f);
		else if (*s == '>')
			fputs("&gt;", f);
		else if (*s == '&')
			fputs("&amp;", f);
		else
			fputc(*s, f);
	}
}

/* Put <title> and <desc> right after the <svg ...> tag (in place). */
static int
svg_annotate(const char *path, const char *title, const char *desc)
{
	FILE *f;
	char *buf, *p;
	long len;
	int rc = 0;

	if ((f = fopen(path, "rb")) == NULL)
		return rail_fail("%s", strerror(errno));
	if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
	    fseek(f, 0, SEEK_SET) != 0) {
		fclose(f);
		return rail_fail("cannot read back the SVG file");
	}
	if (len == 0 || (buf = rail_malloc((size_t)len + 1)) == NULL) {
		fclose(f);
		return len == 0 ? rail_fail("the SVG file is empty") : -1;
	}
	if (fread(buf, 1, (size_t)len, f) != (size_t)len) {
		fclose(f);
		free(buf);
		return rail_fail("cannot read back the SVG file");
	}
	fclose(f);
	buf[len] = '\0';
	if ((p = strstr(buf, "<svg")) == NULL || (p = strchr(p, '>')) == NULL) {
		free(buf);
		return rail_fail("the SVG file has no <svg> element");
	}
	p++;
	if ((f = fopen(path, "wb")) == NULL) {
		free(buf);
		return rail_fail("%s", strerror(errno));
	}
	fwrite(buf, 1, (size_t)(p - buf), f);
	fputs("\n<title>", f);
	xml_escaped(f, title);
	fputs("</title>\n<desc>", f);
	xml_escaped(f, desc);
	fputs("</desc>", f);
	fputs(p, f);
	if (ferror(f))
		rc = rail_fail("%s", strerror(errno));
	if (fclose(f) != 0 && rc == 0)
		rc = rail_fail("%s", strerror(errno));
	free(buf);
	return rc;
}

/*
 * PLplot prints warnings on stderr and, when it cannot go on, device menus
 * and prompts on stdout, and may read an answer from stdin.  While it
 * draws, fd 0 reads /dev/null, fd 1 writes to /dev/null and fd 2 to a
 * scratch file, whose first line explains a failure.
 */
struct quiet {
	int fd[3];	/* the saved descriptors; -2: was closed */
	FILE *err;
};

static void
quiet_off(struct quiet *q, char *first, size_t size)
{
	char line[256];
	int i;

	fflush(stdout);
	fflush(stderr);
	for (i = 0; i < 3; i++) {
		if (q->fd[i] >= 0) {
			dup2(q->fd[i], i);
			close(q->fd[i]);
		} else if (q->fd[i] == -2)
			close(i);
		q->fd[i] = -1;
	}
	if (first != NULL && size > 0)
		first[0] = '\0';
	if (q->err == NULL)
		return;
	rewind(q->err);
	while (first != NULL && fgets(line, sizeof line, q->err) != NULL) {
		line[strcspn(line, "\n")] = '\0';
		if (line[0] != '\0' && line[0] != '*') {
			snprintf(first, size, "%s", line);
			break;
		}
	}
	fclose(q->err);
	q->err = NULL;
}

static int
quiet_on(struct quiet *q)
{
	int i, nul;

	q->fd[0] = q->fd[1] = q->fd[2] = -1;
	fflush(stdout);
	fflush(stderr);
	if ((q->err = tmpfile()) == NULL)
		return rail_fail("cannot make a scratch file: %s",
		    strerror(errno));
	if ((nul = open("/dev/null", O_RDWR)) < 0) {
		fclose(q->err);
		q->err = NULL;
		return rail_fail("/dev/null: %s", strerror(errno));
	}
	for (i = 0; i < 3; i++)
		if ((q->fd[i] = fcntl(i, F_DUPFD_CLOEXEC, 3)) < 0) {
			if (errno != EBADF) {
				rail_fail("cannot save fd %d: %s", i,
				    strerror(errno));
				close(nul);
				quiet_off(q, NULL, 0);
				return -1;
			}
			q->fd[i] = -2;
		}
	dup2(nul, 0);
	dup2(nul, 1);
	dup2(fileno(q->err), 2);
	close(nul);
	return 0;
}

/* A new empty file next to path (same folder, so that rename is atomic),
 * with the mode a new file would get: created 0666, the kernel applies the
 * process's umask (which the library neither reads nor changes). */
static int
tmp_create(const char *path, char *tmp, size_t size)
{
	static atomic_ulong seq;
	const char *slash = strrchr(path, '/');
	int fd, len, tries;

	for (tries = 0; tries < 100; tries++) {
		unsigned long tag = (unsigned long)getpid() * 1000003UL ^
		    (atomic_fetch_add(&seq, 1) + 1) * 2654435761UL ^
		    (unsigned long)tries;

		if (slash != NULL)
			len = snprintf(tmp, size, "%.*s/.%s.%06lx",
			    (int)(slash - path), path, slash + 1, tag & 0xffffff);
		else
			len = snprintf(tmp, size, ".%s.%06lx", path,
			    tag & 0xffffff);
		if (len < 0 || (size_t)len >= size)
			return rail_fail("file name too long");
		fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd >= 0) {
			if (close(fd) != 0) {
				rail_fail("%s", strerror(errno));
				unlink(tmp);
				return -1;
			}
			return 0;
		}
		if (errno != EEXIST)
			return rail_fail("%s", strerror(errno));
	}
	return rail_fail("cannot make a temporary file next to it");
}

int
rail_figure_render(rail_figure *fig, const char *path,
    const rail_plot_opts *o)
{
	/* Static: they must survive the longjmp of a PLplot failure. */
	static const char *dev;
	static struct desc d;
	static const struct rec **recs;
	static struct quiet q;
	static char tmp[4096], why[256];
	static size_t n;
	static int npeaks, rc, ended;
	static const char **menu, **names;
	size_t i, nx, ny;
	int width, height;
	char title[512];

	memset(&d, 0, sizeof d);
	recs = NULL;
	n = 0;
	npeaks = 0;
	rc = -1;
	ended = 0;
	menu = names = NULL;
	notes_clear(fig);
	if ((dev = rail_plot_device(path)) == NULL)
		return -1;
	if (o->xcol == NULL) {
		if ((recs = rail_calloc(fig->nr + 1, sizeof *recs)) == NULL)
			return -1;
		for (i = 0; i < fig->nr; i++)
			if (fig->r[i].psd != NULL &&
			    col(fig->r[i].psd, "freq_hz") != NULL &&
			    col(fig->r[i].psd, "psd") != NULL)
				recs[n++] = &fig->r[i];
		if (n == 0) {
			free(recs);
			return rail_fail("no psd table with freq_hz and psd "
			    "columns (use -x and -y for other tables)");
		}
	}
	/* The whole picture is width x height; a grid's cells share it. */
	grid_shape(o->grid ? n : 1, &nx, &ny);
	if (rail_plot_size(o, o->grid ? n : 1, &width, &height) < 0) {
		free(recs);
		return -1;
	}
	/* Draw into a new file beside path, renamed over it on success:
	 * a failure never leaves a partial picture (nor PLplot a prompt
	 * for another file name). */
	if (tmp_create(path, tmp, sizeof tmp) < 0) {
		free(recs);
		return -1;
	}
	if (quiet_on(&q) < 0) {
		unlink(tmp);
		free(recs);
		return -1;
	}
	pl_msg[0] = '\0';
	if (setjmp(pl_jmp) != 0) {
		/* PLplot's exit handler came back here, its stream still
		 * open: end it (once; a failure inside plend jumps here
		 * again). */
		if (!ended) {
			ended = 1;
			plend();
		}
		plsexit(NULL);
		plsabort(NULL);
		quiet_off(&q, why, sizeof why);
		unlink(tmp);
		rail_fail("plotting failed: %s", why[0] ? why : pl_msg);
		free(menu);
		free(names);
		free(recs);
		free(d.s);
		return -1;
	}
	plsexit(pl_exit);
	plsabort(pl_abort);
	/* A device PLplot does not have would make plinit ask for another
	 * on stdin. */
	{
		int nd = 64, k;

		menu = rail_calloc((size_t)nd, sizeof *menu);
		names = rail_calloc((size_t)nd, sizeof *names);
		if (menu == NULL || names == NULL) {
			snprintf(pl_msg, sizeof pl_msg, "%s", rail_error());
			longjmp(pl_jmp, 1);
		}
		plgDevs(&menu, &names, &nd);
		for (k = 0; k < nd; k++)
			if (strcmp(names[k], dev) == 0)
				break;
		free(menu);
		free(names);
		menu = names = NULL;
		if (k == nd) {
			snprintf(pl_msg, sizeof pl_msg, "PLplot has no %s "
			    "driver (package plplot-driver-cairo)", dev);
			longjmp(pl_jmp, 1);
		}
	}
	plsdev(dev);
	plsfnam(tmp);
	plspage(0, 0, width, height, 0, 0);
	set_colours();
	plinit();
	base_chr = nx > 1 ? 0.8 : 1;
	if (nx * ny > 1)
		plssub((PLINT)nx, (PLINT)ny);
	plschr(0, base_chr);
	if (o->xcol != NULL) {
		pladv(0);
		rc = xy_panel(fig, o, &d);
	} else if (o->grid) {
		for (i = 0, rc = 0; i < n && rc == 0; i++) {
			pladv(0);
			rc = psd_panel(fig, &recs[i], 1, o, &d, &npeaks);
		}
	} else {
		pladv(0);
		rc = psd_panel(fig, recs, n, o, &d, &npeaks);
	}
	ended = 1;
	plend();
	plsexit(NULL);
	plsabort(NULL);
	quiet_off(&q, why, sizeof why);
	if (rc == 0 && pl_msg[0] != '\0')
		rc = rail_fail("plotting failed: %s", pl_msg);
	if (rc == 0 && strcmp(dev, "svgcairo") == 0) {
		if (o->title != NULL)
			snprintf(title, sizeof title, "%s", o->title);
		else if (recs != NULL && n == 1)
			record_title(recs[0], title, sizeof title);
		else if (recs != NULL)
			snprintf(title, sizeof title, "%zu records", n);
		else
			snprintf(title, sizeof title, "%s against %s",
			    o->ycols[0], o->xcol);
		desc_add(&d, "peaks: %d", npeaks);
		rc = d.failed ? rail_fail("out of memory") :
		    svg_annotate(tmp, title, d.s != NULL ? d.s : "");
	}
	if (rc == 0 && rename(tmp, path) != 0)
		rc = rail_fail("%s", strerror(errno));
	if (rc != 0)
		unlink(tmp);
	free(recs);
	free(d.s);
	return rc;
}
