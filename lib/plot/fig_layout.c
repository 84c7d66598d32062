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
log_ticks(fig_axis *a, int target)
{
	double l0 = floor(log10(a->lo)), l1 = ceil(log10(a->hi)), e, t, step;
	/* Not log10(hi / lo): 1e300 / 1e-300 overflows. */
	double span = log10(a->hi) - log10(a->lo);
	int few = span < 3, j, every, minor = span <= 6;

	/* More decades than labels: a label every few decades; more than
	 * ticks can hold: only those decades ticked (so that the ticks
	 * reach the axis' end). */
	every = target > 0 && span > target ? (int)ceil(span / target) : 1;
	step = l1 - l0 + 1 > FIG_MAX_TICKS ? every : 1;
	for (e = l0; e <= l1 && a->nticks < FIG_MAX_TICKS; e += step)
		for (j = 1; j <= 9 && a->nticks < FIG_MAX_TICKS; j++) {
			t = j * pow(10, e);
			if (t < a->lo * (1 - 1e-9) || t > a->hi * (1 + 1e-9) ||
			    (j > 1 && !minor))
				continue;
			a->tick[a->nticks] = t;
			if ((j == 1 && fmod(e - l0, every) == 0) ||
			    (few && (j == 2 || j == 5)))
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
		log_ticks(a, target);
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

/* The font px of panel p. */
static double
pfont(const fig_model *m, const fig_panel *p)
{
	return p->font > 0 ? p->font : m->font;
}

#define LEG_SCALE 0.85	/* the legend's text, of the panel's font */

/* The widest legend text at font px, each text shortened in its middle
 * with "..." to at most w px. */
static double
legend_texts(fig_panel *p, double w, double font)
{
	size_t i, n = p->nentry > FIG_LEGEND_MAX ? FIG_LEGEND_MAX : p->nentry;
	double widest = 0;

	for (i = 0; i < n; i++) {
		snprintf(p->legend_text[i], sizeof p->legend_text[i], "%s",
		    p->entry[i].text);
		fig_fit_text(p->legend_text[i], sizeof p->legend_text[i], w,
		    font);
		widest = fmax(widest, fig_text_width(p->legend_text[i], font));
	}
	return widest;
}

/* The legend under the box at font px: as many columns of entries as the
 * cell's width holds, their texts whole unless one alone is wider than
 * the cell; its height in p->legend_h. */
static void
legend_under(const fig_model *m, fig_panel *p, double font)
{
	double cw = (double)m->width / (double)m->nx - 8, colw, w;
	size_t n = p->nentry > FIG_LEGEND_MAX ? FIG_LEGEND_MAX : p->nentry;
	size_t rows;
	char more[32];

	w = legend_texts(p, cw - 3.2 * font, font);
	snprintf(more, sizeof more, "+%zu more", p->nentry);
	if (p->nentry > FIG_LEGEND_MAX)
		w = fmax(w, fig_text_width(more, font));
	colw = w + 4.2 * font;
	p->legend_cols = (size_t)fmax(1, floor((cw + font) / colw));
	if (p->legend_cols > n)
		p->legend_cols = n;
	rows = (n + p->legend_cols - 1) / p->legend_cols;
	p->legend_h = (double)rows * 1.5 * font + 0.5 * font;
	p->legend_font = font;
}

/* Whether a legend text was shortened (legend_texts). */
static int
legend_cut(const fig_panel *p)
{
	size_t i, n = p->nentry > FIG_LEGEND_MAX ? FIG_LEGEND_MAX : p->nentry;

	for (i = 0; i < n; i++)
		if (strcmp(p->legend_text[i], p->entry[i].text) != 0)
			return 1;
	return 0;
}

double
fig_legend_width(const fig_model *m, fig_panel *p)
{
	static const double scale[] = { LEG_SCALE, 0.72, 0.62 };
	double font = LEG_SCALE * pfont(m, p), cap, w = 0;
	int k;

	p->legend_under = 0;
	p->legend_cols = 1;
	p->legend_h = p->legend_font = 0;
	if (m->failed || p->legend_off || p->nentry == 0)
		return 0;
	if ((double)m->width / (double)m->nx < FIG_LEGEND_UNDER &&
	    (double)m->height / (double)m->ny >= FIG_LEGEND_UNDER_H) {
		double ch = (double)m->height / (double)m->ny;

		p->legend_under = 1;
		/* Smaller, down to 0.62 em, while it takes more than 30 % of
		 * the cell's height. */
		legend_under(m, p, font);
		if (p->legend_h > 0.3 * ch)
			legend_under(m, p, 0.72 * pfont(m, p));
		if (p->legend_h > 0.3 * ch)
			legend_under(m, p, 0.62 * pfont(m, p));
		return 0;
	}
	/* Right of the box, at most 40 % of the cell: smaller, down to 0.62
	 * em, before a text is shortened. */
	for (k = 0; k < 3; k++) {
		font = scale[k] * pfont(m, p);
		cap = 0.4 * (double)m->width / (double)m->nx - 1.5 * font -
		    p->right_extra;
		w = legend_texts(p, fmax(cap - 4.4 * font, 5 * font), font);
		if (p->nentry > 1) {
			/* A "+N more" the box's height may call for. */
			char more[32];

			snprintf(more, sizeof more, "+%zu more", p->nentry);
			w = fmax(w, fig_text_width(more, font));
		}
		if (!legend_cut(p))
			break;
	}
	p->legend_font = font;
	/* The gap, the swatch, the text and a margin (fig_legend_build). */
	return w + 4.4 * font;
}

void
fig_legend_build(fig_panel *p, double font)
{
	size_t i, n = p->nentry, show = n, fit, rows;
	double rowh = 1.5 * font, w = 0;

	p->nlegend = p->legend_more = 0;
	if (p->legend_off || n == 0)
		return;
	/* As many rows as the box's height holds, at most FIG_LEGEND_MAX;
	 * under the box, FIG_LEGEND_MAX. */
	fit = p->legend_under ? FIG_LEGEND_MAX :
	    (size_t)fmax(1, floor((p->h - 0.5 * font) / rowh));
	if (fit > FIG_LEGEND_MAX)
		fit = FIG_LEGEND_MAX;
	if (n > fit) {
		show = fit - 1;
		p->legend_more = n - show;
	}
	for (i = 0; i < show; i++) {
		p->legend[i] = p->entry[i];
		if (p->legend_text[i][0] == '\0')
			snprintf(p->legend_text[i], sizeof p->legend_text[i],
			    "%s", p->entry[i].text);
		p->legend[i].text = p->legend_text[i];
		w = fmax(w, fig_text_width(p->legend_text[i], font));
	}
	p->nlegend = show;
	if (p->legend_more > 0) {
		snprintf(p->legend_text[show], sizeof p->legend_text[show],
		    "+%zu more", p->legend_more);
		w = fmax(w, fig_text_width(p->legend_text[show], font));
	}
	rows = show + (p->legend_more > 0);
	if (p->legend_under && p->legend_cols > 1) {
		/* Under the box (its left and top set by fig_panel_box):
		 * columns of a swatch, the text and a gap. */
		rows = (rows + p->legend_cols - 1) / p->legend_cols;
		p->lx1 = p->lx0 + (double)p->legend_cols * (w + 4.2 * font) -
		    font;
	} else if (p->legend_under) {
		p->lx1 = p->lx0 + w + 3.2 * font;
	} else {
		/* Right of the box, outside it: a swatch of 2.2 em, the
		 * text. */
		p->lx0 = p->left + p->w + 0.8 * font;
		p->lx1 = p->lx0 + w + 3.2 * font;
		p->ly0 = p->top;
	}
	p->ly1 = p->ly0 + (double)rows * rowh + 0.5 * font;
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

double
fig_title_room(const fig_model *m, const fig_panel *p)
{
	double cw = (double)m->width / (double)m->nx;
	size_t i;
	double x0, cx = p->left + p->w / 2;

	for (i = 0; i < m->npanel && m->panel[i] != p; i++)
		;
	x0 = (double)(i % m->nx) * cw;
	return 2 * fmin(cx - x0, x0 + cw - cx) - 8;
}

void
fig_panel_box(const fig_model *m, size_t i, fig_panel *p, double extra)
{
	double cw = (double)m->width / (double)m->nx;
	double ch = (double)m->height / (double)m->ny;
	double cx = (double)(i % m->nx) * cw, cy = (double)(i / m->nx) * ch;
	double f = pfont(m, p), left, right, top, bottom;

	/* The tick labels' width is that of the labels of the range. */
	fig_axis_ticks(&p->y, ch < 350 ? 4 : 6);
	fig_axis_ticks(&p->x, cw < 500 ? 5 : 8);
	if (p->image != NULL)
		fig_axis_ticks(&p->image->bar, ch < 350 ? 4 : 6);
	left = ticks_width(&p->y, f) + 0.8 * f + (p->y.title ? 1.8 * f : 0) +
	    8;
	top = p->title != NULL ? 2.6 * f : f;
	bottom = 1.9 * f + (p->x.title ? 1.6 * f : 0) + 6;
	right = 0.9 * f + fig_text_width(
	    p->x.nticks ? p->x.tick_label[p->x.nticks - 1] : "", f) / 2;
	if (p->image != NULL)
		right = fmax(right, 1.5 * f + 14 + ticks_width(&p->image->bar,
		    f) + (p->image->bar_title ? 1.8 * f : 0));
	if (extra > 0)
		right = fmin(fmax(right, extra + 4), 0.45 * cw);
	if (p->legend_under)
		bottom += p->legend_h + 0.3 * f;
	p->left = cx + left;
	p->top = cy + top;
	p->w = fmax(cw - left - right, 10);
	p->h = fmax(ch - top - bottom, 10);
	p->boxed = 1;
	if (p->legend_under) {
		/* The legend's corner: under the axis title, from the cell's
		 * left margin. */
		p->lx0 = cx + 4;
		p->ly0 = p->top + p->h + 1.9 * f + (p->x.title ? 1.6 * f : 0) +
		    6;
	}
}

/* Whether two neighbouring labels of a, on an axis len px long, come
 * closer than a gap of half an em: side by side (across, x) by their
 * estimated widths, one above the other (y, the colour bar) by their
 * height. */
static int
ticks_crowded(const fig_axis *a, double len, double font, int across)
{
	double u0 = axis_u(a, a->lo), u1 = axis_u(a, a->hi), prev = NAN;
	double pw = 0, at, w;
	size_t i;

	for (i = 0; i < a->nticks; i++) {
		if (a->tick_label[i][0] == '\0')
			continue;
		at = (axis_u(a, a->tick[i]) - u0) / (u1 - u0) * len;
		w = across ? fig_text_width(a->tick_label[i], font) : 1.05 *
		    font;
		if (isfinite(prev) && fabs(at - prev) < (pw + w) / 2 +
		    0.5 * font)
			return 1;
		prev = at;
		pw = w;
	}
	return 0;
}

/* The labels of log axis a thinned to level: 1, none at 2 x 10^k; 2, none
 * at 5 x 10^k either; 3 and more, one every level - 2 decades. */
static void
log_thin(fig_axis *a, int level)
{
	double l0 = floor(log10(a->lo)), e;
	size_t i;
	long j;

	for (i = 0; i < a->nticks; i++) {
		e = floor(log10(a->tick[i]) + 1e-9);
		j = lround(a->tick[i] / pow(10, e));
		if ((j == 2 && level >= 1) || (j == 5 && level >= 2) ||
		    (j == 1 && level >= 3 && fmod(e - l0, level - 2) != 0))
			a->tick_label[i][0] = '\0';
		else if (j == 1 && level >= 3)
			snprintf(a->tick_label[i], sizeof a->tick_label[i],
			    "%.6g", a->tick[i]);
	}
}

/* The ticks of a, about target of them, fewer while their labels would
 * touch (ticks_crowded): a larger linear step; on a log axis the labels at
 * 2, then at 5 x 10^k left out, then a label every 2, 3, ... decades. */
static void
axis_fit(fig_axis *a, int target, double len, double font, int across)
{
	int level = 0;

	fig_axis_ticks(a, target);
	if (a->fixed || a->nticks == 0)
		return;
	if (a->log) {
		while (level < 3 + FIG_MAX_TICKS && ticks_crowded(a, len, font,
		    across))
			log_thin(a, ++level);
		return;
	}
	while (target > 1 && ticks_crowded(a, len, font, across))
		fig_axis_ticks(a, --target);
}

/* -1 with a message when axis a's range is wider than a double holds
 * (-1e308 to 1e308): its ticks and positions would be NaN. */
static int
too_wide(const fig_axis *a, const char *name)
{
	if (!isfinite(a->lo) || !isfinite(a->hi) || isfinite(a->hi - a->lo))
		return 0;
	return rail_fail("the %s axis from %g to %g is wider than a number "
	    "can hold", name, a->lo, a->hi);
}

int
fig_layout(fig_model *m)
{
	size_t i;

	if (m->failed)
		return rail_fail("out of memory");
	for (i = 0; i < m->npanel; i++)
		if (too_wide(&m->panel[i]->x, "x") < 0 ||
		    too_wide(&m->panel[i]->y, "y") < 0)
			return -1;
	for (i = 0; i < m->npanel; i++) {
		fig_panel *p = m->panel[i];
		int nx = m->width / (int)m->nx < 500 ? 5 : 8;
		int ny = m->height / (int)m->ny < 350 ? 4 : 6;

		if (p->image != NULL)
			fig_axis_ticks(&p->image->bar, ny);
		if (!p->boxed)
			fig_panel_box(m, i, p, fig_legend_width(m, p) +
			    p->right_extra);
		axis_fit(&p->x, nx, p->w, pfont(m, p), 1);
		axis_fit(&p->y, ny, p->h, pfont(m, p), 0);
		if (p->image != NULL)
			axis_fit(&p->image->bar, ny, p->h, pfont(m, p), 0);
		fig_legend_build(p, p->legend_font > 0 ? p->legend_font :
		    LEG_SCALE * pfont(m, p));
		fig_place_labels(p, LEG_SCALE * pfont(m, p));
	}
	return 0;
}
