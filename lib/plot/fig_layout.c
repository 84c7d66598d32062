/*
 * The figure model's layout (figure.h), pure: text widths, round ticks,
 * world to px, the legend and its "+N more", titles shortened in their
 * middle, and the boxes of the panels in their grid.  Label placement is
 * in fig_labels.c.
 */
#include "figure.h"
#include "rail.h"
#include "utf8.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

double
fig_text_width(const char *s, double size)
{
	const char *narrow = " .,:;'|!ijlI/()[]ft";
	double em = 0;
	size_t k;

	while (s != NULL && *s != '\0') {
		unsigned long c = rail_utf8_cp(s, &k);
		int cols = rail_cp_columns(c);

		if (cols == 2)
			em += 1.1;
		else if (cols == 0)
			;
		else if (c < 0x80 && strchr(narrow, (int)c) != NULL)
			em += 0.33;
		else if (c < 0x80 && strchr("mwMW@%", (int)c) != NULL)
			em += 0.9;
		else if (c >= 'A' && c <= 'Z')
			em += 0.72;
		else
			em += 0.62;
		s += k > 0 ? k : 1;
	}
	return em * size;
}

double
fig_tick_step(double lo, double hi, int n)
{
	double raw, mag, f;

	if (!(hi > lo) || n < 1)
		return 1;
	raw = (hi - lo) / n;
	mag = pow(10, floor(log10(raw)));
	f = raw / mag;
	return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

/* A tick's label: %g of the value, rounded to the step (no -0, no
 * 1e-17 for 0). */
static void
tick_text(char *buf, size_t size, double v, double step)
{
	if (fabs(v) < 1e-9 * step)
		v = 0;
	snprintf(buf, size, "%.6g", v);
}

static void
linear_ticks(fig_axis *a, int target)
{
	double step = fig_tick_step(a->lo, a->hi, target), t;
	long k, k0;

	while ((a->hi - a->lo) / step > FIG_MAX_TICKS - 1)
		step *= 2;
	k0 = (long)ceil(a->lo / step - 1e-9);
	for (k = k0; a->nticks < FIG_MAX_TICKS; k++) {
		t = (double)k * step;
		if (t > a->hi + 1e-9 * step)
			break;
		a->tick[a->nticks] = t;
		tick_text(a->tick_label[a->nticks], sizeof a->tick_label[0], t,
		    step);
		a->nticks++;
	}
}

static void
log_ticks(fig_axis *a)
{
	double l0 = floor(log10(a->lo)), l1 = ceil(log10(a->hi)), e, t;
	int few = log10(a->hi / a->lo) < 3, j;

	for (e = l0; e <= l1 && a->nticks < FIG_MAX_TICKS; e++)
		for (j = 1; j <= 9 && a->nticks < FIG_MAX_TICKS; j++) {
			t = j * pow(10, e);
			if (t < a->lo * (1 - 1e-9) || t > a->hi * (1 + 1e-9))
				continue;
			a->tick[a->nticks] = t;
			if (j == 1 || (few && (j == 2 || j == 5)))
				snprintf(a->tick_label[a->nticks],
				    sizeof a->tick_label[0], "%.6g", t);
			else
				a->tick_label[a->nticks][0] = '\0';
			a->nticks++;
		}
	a->minor = 1;
}

void
fig_axis_ticks(fig_axis *a, int target)
{
	if (a->fixed)
		return;
	a->nticks = 0;
	a->minor = 0;
	if (!(a->hi > a->lo) || !isfinite(a->lo) || !isfinite(a->hi))
		return;
	if (a->log && a->lo > 0)
		log_ticks(a);
	else
		linear_ticks(a, target);
}

/* The axis coordinate of v: log10 on a log axis. */
static double
axis_u(const fig_axis *a, double v)
{
	if (!a->log)
		return v;
	return v > 0 ? log10(v) : NAN;
}

double
fig_px_x(const fig_panel *p, double x)
{
	double u0 = axis_u(&p->x, p->x.lo), u1 = axis_u(&p->x, p->x.hi);

	return p->left + (axis_u(&p->x, x) - u0) / (u1 - u0) * p->w;
}

double
fig_px_y(const fig_panel *p, double y)
{
	double u0 = axis_u(&p->y, p->y.lo), u1 = axis_u(&p->y, p->y.hi);

	return p->top + p->h - (axis_u(&p->y, y) - u0) / (u1 - u0) * p->h;
}

void
fig_legend_build(fig_panel *p, double font)
{
	size_t i, n = p->nentry, show = n;
	double w = 0, rowh = 1.5 * font;

	p->nlegend = p->legend_more = 0;
	if (p->legend_off || n == 0)
		return;
	if (n > FIG_LEGEND_MAX) {
		show = FIG_LEGEND_MAX - 1;
		p->legend_more = n - show;
	}
	for (i = 0; i < show; i++) {
		p->legend[i] = p->entry[i];
		w = fmax(w, fig_text_width(p->entry[i].text, font));
	}
	p->nlegend = show;
	if (p->legend_more > 0) {
		char more[32];

		snprintf(more, sizeof more, "+%zu more", p->legend_more);
		w = fmax(w, fig_text_width(more, font));
	}
	/* A swatch of 2.2 em, the text, a margin each side. */
	p->lx1 = p->left + p->w - 6;
	p->lx0 = p->lx1 - (w + 3.2 * font);
	p->ly0 = p->top + 6;
	p->ly1 = p->ly0 + (double)(show + (p->legend_more > 0)) * rowh +
	    0.5 * font;
}

int
fig_fit_text(char *t, size_t size, double w, double font)
{
	char o[1024];
	size_t m;

	if (fig_text_width(t, font) <= w)
		return 0;
	for (m = rail_utf8_len(t); m-- > 4;) {
		rail_utf8_abbrev(o, sizeof o, t, m, "...");
		if (fig_text_width(o, font) <= w) {
			snprintf(t, size, "%s", o);
			return 1;
		}
	}
	rail_utf8_abbrev(o, sizeof o, t, 4, "...");
	snprintf(t, size, "%s", o);
	return 1;
}

/* The widest tick label of a. */
static double
ticks_width(const fig_axis *a, double font)
{
	double w = 0;
	size_t i;

	for (i = 0; i < a->nticks; i++)
		w = fmax(w, fig_text_width(a->tick_label[i], font));
	return w;
}

/* The box of panel i in its cell of the grid. */
static void
panel_box(const fig_model *m, size_t i, fig_panel *p)
{
	double cw = (double)m->width / (double)m->nx;
	double ch = (double)m->height / (double)m->ny;
	double cx = (double)(i % m->nx) * cw, cy = (double)(i / m->nx) * ch;
	double f = m->font, left, right, top, bottom;

	left = ticks_width(&p->y, f) + 0.8 * f + (p->y.title ? 1.8 * f : 0) +
	    8;
	top = p->title != NULL ? 2.6 * f : f;
	bottom = 1.9 * f + (p->x.title ? 1.6 * f : 0) + 6;
	right = 0.9 * f + fig_text_width(
	    p->x.nticks ? p->x.tick_label[p->x.nticks - 1] : "", f) / 2;
	if (p->image != NULL)
		right = fmax(right, 1.5 * f + 14 + ticks_width(&p->image->bar,
		    f) + (p->image->bar_title ? 1.8 * f : 0));
	p->left = cx + left;
	p->top = cy + top;
	p->w = fmax(cw - left - right, 10);
	p->h = fmax(ch - top - bottom, 10);
}

int
fig_layout(fig_model *m)
{
	size_t i;

	if (m->failed)
		return rail_fail("out of memory");
	for (i = 0; i < m->npanel; i++) {
		fig_panel *p = m->panel[i];
		int nx = m->width / (int)m->nx < 500 ? 5 : 8;
		int ny = m->height / (int)m->ny < 350 ? 4 : 6;

		fig_axis_ticks(&p->x, nx);
		fig_axis_ticks(&p->y, ny);
		if (p->image != NULL)
			fig_axis_ticks(&p->image->bar, ny);
		panel_box(m, i, p);
		fig_legend_build(p, 0.85 * m->font);
		fig_place_labels(p, 0.85 * m->font);
	}
	return 0;
}
