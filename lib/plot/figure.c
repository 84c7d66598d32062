/*
 * The figure model's builders (figure.h): a model, its panels and what
 * they hold, each a copy of what the caller gave, freed with the model.
 * An allocation that fails marks the model failed, so that a caller may
 * build a whole figure and check once (fig_layout fails).
 */
#include "figure.h"
#include "rail.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

fig_model *
fig_new(int width, int height)
{
	fig_model *m = rail_calloc(1, sizeof *m);

	if (m == NULL)
		return NULL;
	m->width = width;
	m->height = height;
	m->font = 15;
	m->nx = m->ny = 1;
	return m;
}

static void
panel_free(fig_panel *p)
{
	size_t i;

	for (i = 0; i < p->ncurve; i++) {
		free(p->curve[i].x);
		free(p->curve[i].y);
	}
	for (i = 0; i < p->nband; i++) {
		free(p->band[i].x);
		free(p->band[i].lo);
		free(p->band[i].hi);
	}
	if (p->image != NULL) {
		free(p->image->v);
		free(p->image->xe);
		free(p->image->ye);
		free(p->image);
	}
	free(p->curve);
	free(p->band);
	free(p->span);
	free(p->line);
	free(p->marker);
	free(p->label);
	free(p->entry);
	free(p);
}

void
fig_free(fig_model *m)
{
	size_t i;

	if (m == NULL)
		return;
	for (i = 0; i < m->npanel; i++)
		panel_free(m->panel[i]);
	for (i = 0; i < m->nstr; i++)
		free(m->str[i]);
	free(m->str);
	free(m->panel);
	free(m->desc);
	free(m);
}

void
fig_grid(fig_model *m, size_t nx, size_t ny)
{
	m->nx = nx > 0 ? nx : 1;
	m->ny = ny > 0 ? ny : 1;
}

/* Grow *v (of *n items of size sz) by one zeroed item; NULL and the model
 * failed when out of memory. */
static void *
grow(fig_model *m, void *vp, size_t *n, size_t sz)
{
	void **v = vp;
	char *q;

	if (m->failed)
		return NULL;
	if ((q = rail_realloc(*v, (*n + 1) * sz)) == NULL) {
		m->failed = 1;
		return NULL;
	}
	*v = q;
	memset(q + *n * sz, 0, sz);
	return q + (*n)++ * sz;
}

fig_panel *
fig_add_panel(fig_model *m)
{
	fig_panel *p, **slot;

	if (m->failed || (p = rail_calloc(1, sizeof *p)) == NULL) {
		m->failed = 1;
		return NULL;
	}
	if ((slot = grow(m, &m->panel, &m->npanel, sizeof *slot)) == NULL) {
		free(p);
		return NULL;
	}
	*slot = p;
	p->x.lo = p->y.lo = 0;
	p->x.hi = p->y.hi = 1;
	return p;
}

const char *
fig_strdup(fig_model *m, const char *s)
{
	char **slot, *c;

	if (s == NULL || m->failed)
		return NULL;
	if ((c = rail_strdup(s)) == NULL) {
		m->failed = 1;
		return NULL;
	}
	if ((slot = grow(m, &m->str, &m->nstr, sizeof *slot)) == NULL) {
		free(c);
		return NULL;
	}
	*slot = c;
	return c;
}

int
fig_desc_add(fig_model *m, const char *fmt, ...)
{
	va_list ap;
	size_t have = m->desc != NULL ? strlen(m->desc) : 0;
	int n;
	char *d;

	if (m->failed)
		return -1;
	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0 || (d = rail_realloc(m->desc, have + (size_t)n + 1)) ==
	    NULL) {
		m->failed = 1;
		return -1;
	}
	m->desc = d;
	va_start(ap, fmt);
	vsnprintf(d + have, (size_t)n + 1, fmt, ap);
	va_end(ap);
	return 0;
}

void
fig_panel_title(fig_model *m, fig_panel *p, const char *title)
{
	p->title = fig_strdup(m, title);
}

void
fig_axis_set(fig_model *m, fig_axis *a, const char *title, double lo,
    double hi, int log)
{
	a->title = fig_strdup(m, title);
	a->lo = lo;
	a->hi = hi;
	a->log = log;
}

int
fig_axis_fixed_ticks(fig_model *m, fig_axis *a, const double *v,
    const char *const *label, size_t n)
{
	size_t i;

	if (n > FIG_MAX_TICKS)
		n = FIG_MAX_TICKS;
	for (i = 0; i < n; i++) {
		a->tick[i] = v[i];
		snprintf(a->tick_label[i], sizeof a->tick_label[i], "%s",
		    label != NULL && label[i] != NULL ? label[i] : "");
	}
	a->nticks = n;
	a->fixed = 1;
	(void)m;
	return 0;
}

/* A malloc'd copy of v[0..n), or NULL with the model failed. */
static double *
copy(fig_model *m, const double *v, size_t n)
{
	double *c;

	if (m->failed || (c = rail_calloc(n + 1, sizeof *c)) == NULL) {
		m->failed = 1;
		return NULL;
	}
	if (n > 0)
		memcpy(c, v, n * sizeof *c);
	return c;
}

int
fig_add_curve(fig_model *m, fig_panel *p, const double *x, const double *y,
    size_t n, fig_rgb c, enum fig_dash dash, const char *legend)
{
	fig_curve *k;
	double *cx = copy(m, x, n), *cy = copy(m, y, n);

	if (cx == NULL || cy == NULL ||
	    (k = grow(m, &p->curve, &p->ncurve, sizeof *k)) == NULL) {
		free(cx);
		free(cy);
		return -1;
	}
	k->x = cx;
	k->y = cy;
	k->n = n;
	k->colour = c;
	k->width = 1.5;
	k->dash = dash;
	k->legend = fig_strdup(m, legend);
	return fig_add_legend(m, p, 'l', c, dash, FIG_CIRCLE, k->legend);
}

int
fig_add_band(fig_model *m, fig_panel *p, const double *x, const double *lo,
    const double *hi, size_t n, fig_rgb c, const char *legend)
{
	fig_band *b;
	double *cx = copy(m, x, n), *cl = copy(m, lo, n), *ch = copy(m, hi, n);

	if (cx == NULL || cl == NULL || ch == NULL ||
	    (b = grow(m, &p->band, &p->nband, sizeof *b)) == NULL) {
		free(cx);
		free(cl);
		free(ch);
		return -1;
	}
	b->x = cx;
	b->lo = cl;
	b->hi = ch;
	b->n = n;
	b->colour = c;
	b->opacity = 1;
	b->legend = fig_strdup(m, legend);
	return fig_add_legend(m, p, 'b', c, FIG_SOLID, FIG_CIRCLE, b->legend);
}

int
fig_add_span(fig_model *m, fig_panel *p, double lo, double hi,
    int horizontal, fig_rgb c, const char *legend)
{
	fig_span *s;

	if ((s = grow(m, &p->span, &p->nspan, sizeof *s)) == NULL)
		return -1;
	s->lo = lo;
	s->hi = hi;
	s->horizontal = horizontal;
	s->colour = c;
	s->opacity = 1;
	s->legend = fig_strdup(m, legend);
	return fig_add_legend(m, p, 'b', c, FIG_SOLID, FIG_CIRCLE, s->legend);
}

int
fig_add_line(fig_model *m, fig_panel *p, double x0, double y0, double x1,
    double y1, fig_rgb c, enum fig_dash dash, const char *legend)
{
	fig_line *l;

	if ((l = grow(m, &p->line, &p->nline, sizeof *l)) == NULL)
		return -1;
	l->x0 = x0;
	l->y0 = y0;
	l->x1 = x1;
	l->y1 = y1;
	l->colour = c;
	l->width = 1;
	l->dash = dash;
	l->legend = fig_strdup(m, legend);
	return fig_add_legend(m, p, 'l', c, dash, FIG_CIRCLE, l->legend);
}

int
fig_add_marker(fig_model *m, fig_panel *p, double x, double y,
    enum fig_mark shape, fig_rgb c, const char *tip, const char *legend)
{
	fig_marker *k;

	if ((k = grow(m, &p->marker, &p->nmarker, sizeof *k)) == NULL)
		return -1;
	k->x = x;
	k->y = y;
	k->shape = shape;
	k->size = 9;
	k->colour = c;
	k->tip = fig_strdup(m, tip);
	k->legend = fig_strdup(m, legend);
	return fig_add_legend(m, p, 'm', c, FIG_SOLID, shape, k->legend);
}

int
fig_add_label(fig_model *m, fig_panel *p, double x, double y,
    const char *text, fig_rgb c)
{
	fig_label *l;

	if ((l = grow(m, &p->label, &p->nlabel, sizeof *l)) == NULL)
		return -1;
	l->x = x;
	l->y = y;
	if ((l->text = fig_strdup(m, text)) == NULL && text != NULL) {
		p->nlabel--;
		return -1;
	}
	l->colour = c;
	l->size = 0.8 * m->font;
	return m->failed ? -1 : 0;
}

int
fig_add_legend(fig_model *m, fig_panel *p, char kind, fig_rgb c,
    enum fig_dash dash, enum fig_mark shape, const char *text)
{
	fig_legend_entry *e;
	size_t i;

	if (m->failed)
		return -1;
	if (text == NULL)
		return 0;
	for (i = 0; i < p->nentry; i++)
		if (strcmp(p->entry[i].text, text) == 0)
			return 0;
	if ((e = grow(m, &p->entry, &p->nentry, sizeof *e)) == NULL)
		return -1;
	e->kind = kind;
	e->colour = c;
	e->dash = dash;
	e->shape = shape;
	/* Kept by the model (the element's copy, or a new one); an entry
	 * without its text is dropped, never left for the layout to read. */
	if ((e->text = fig_strdup(m, text)) == NULL) {
		p->nentry--;
		return -1;
	}
	return 0;
}

fig_label *
fig_last_label(fig_panel *p)
{
	return p->nlabel > 0 ? &p->label[p->nlabel - 1] : NULL;
}

int
fig_set_image(fig_model *m, fig_panel *p, double *v, double *xe, double *ye,
    size_t nx, size_t ny, double vlo, double vhi, const char *bar_title)
{
	fig_image *im;

	if (m->failed || p->image != NULL ||
	    (im = rail_calloc(1, sizeof *im)) == NULL) {
		m->failed = 1;
		free(v);
		free(xe);
		free(ye);
		return -1;
	}
	im->v = v;
	im->xe = xe;
	im->ye = ye;
	im->nx = nx;
	im->ny = ny;
	im->vlo = vlo;
	im->vhi = vhi;
	im->bar_title = fig_strdup(m, bar_title);
	im->bar.lo = vlo;
	im->bar.hi = vhi;
	p->image = im;
	return m->failed ? -1 : 0;
}

/* The waterfall's colours, low to high: a perceptually even ramp from
 * dark blue-violet through teal and green to yellow, as viridis. */
fig_rgb
fig_ramp(double u)
{
	static const int stop[5][3] = {
		{ 68, 1, 84 }, { 59, 82, 139 }, { 33, 145, 140 },
		{ 94, 201, 98 }, { 253, 231, 37 }
	};
	double t;
	int k, c[3], j;

	if (!(u > 0))
		u = 0;
	if (u > 1)
		u = 1;
	t = u * 4;
	k = t >= 4 ? 3 : (int)t;
	t -= k;
	for (j = 0; j < 3; j++)
		c[j] = (int)lround(stop[k][j] + t * (stop[k + 1][j] -
		    stop[k][j]));
	return FIG_RGB(c[0], c[1], c[2]);
}
