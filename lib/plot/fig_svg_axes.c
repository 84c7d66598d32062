/*
 * A panel's furniture in SVG (fig_svg_private.h): the frame with its ticks
 * inside and their labels outside, the axis titles, the panel's title
 * (shortened in its middle to fit), the labels placed by fig_labels.c, the
 * legend (its entries, then "+N more") and the colour bar of a waterfall.
 */
#include "fig_svg_private.h"
#include "rail.h"
#include "xml.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define BLACK FIG_RGB(0, 0, 0)

/* The length of a tick mark at px x on the bottom or top edge (across,
 * the edge at px y) or at px y on the left or right edge (the edge at px
 * x), going in by dir (+1 or -1) len px: cut short so that it stops 2 px
 * before a placed label's box. */
static double
tick_len(const fig_panel *p, double x, double y, double dir, int across,
    double len)
{
	double at = across ? x : y, from = across ? y : x, lo, hi, a0, a1;
	double b0, b1;
	size_t i;

	for (i = 0; i < p->nlabel; i++) {
		const fig_label *l = &p->label[i];

		a0 = across ? l->bx0 : l->by0;
		a1 = across ? l->bx1 : l->by1;
		b0 = across ? l->by0 : l->bx0;
		b1 = across ? l->by1 : l->bx1;
		lo = fmin(from, from + dir * len);
		hi = fmax(from, from + dir * len);
		if (!(l->placed || l->fixed) || at < a0 - 1 || at > a1 + 1 ||
		    !(lo < b1 + 1 && b0 - 1 < hi))
			continue;
		len = fmax((dir < 0 ? from - b1 : b0 - from) - 2, 0);
	}
	/* A stub is no mark. */
	return len < 2 ? 0 : len;
}

static void
ticks(FILE *f, const fig_model *m, const fig_panel *p)
{
	double fs = p->font > 0 ? p->font : m->font, x, y, len;
	size_t i;

	fputs("<g style=\"stroke:rgb(0%,0%,0%);stroke-width:1;fill:none\">\n",
	    f);
	/* Each mark stops short of a label's box (tick_len). */
	for (i = 0; i < p->x.nticks; i++) {
		x = fig_px_x(p, p->x.tick[i]);
		len = p->x.tick_label[i][0] ? 7 : 4;
		fprintf(f, "<path d=\"M %.2f %.2f v %.1f M %.2f %.2f v %.1f\"/>"
		    "\n", x, p->top + p->h, -tick_len(p, x, p->top + p->h, -1,
		    1, len), x, p->top, tick_len(p, x, p->top, 1, 1, len));
	}
	for (i = 0; i < p->y.nticks && !p->y.fixed; i++) {
		y = fig_px_y(p, p->y.tick[i]);
		len = p->y.tick_label[i][0] ? 7 : 4;
		fprintf(f, "<path d=\"M %.2f %.2f h %.1f M %.2f %.2f h %.1f\"/>"
		    "\n", p->left, y, tick_len(p, p->left, y, 1, 0, len),
		    p->left + p->w, y, -tick_len(p, p->left + p->w, y, -1, 0,
		    len));
	}
	fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\""
	    "/>\n</g>\n", p->left, p->top, p->w, p->h);
	for (i = 0; i < p->x.nticks; i++)
		if (p->x.tick_label[i][0] != '\0')
			fig_svg_text(f, fig_px_x(p, p->x.tick[i]), p->top +
			    p->h + 1.25 * fs, fs, "middle", 0, BLACK,
			    p->x.tick_label[i]);
	for (i = 0; i < p->y.nticks; i++)
		if (p->y.tick_label[i][0] != '\0')
			fig_svg_text(f, p->left - 0.5 * fs, fig_px_y(p,
			    p->y.tick[i]) + 0.35 * fs, fs, "end", 0, BLACK,
			    p->y.tick_label[i]);
}

static void
titles(FILE *f, const fig_model *m, const fig_panel *p)
{
	double fs = p->font > 0 ? p->font : m->font, yw = 0;
	char t[1024];
	size_t i;

	for (i = 0; i < p->y.nticks; i++)
		yw = fmax(yw, fig_text_width(p->y.tick_label[i], fs));
	/* The axis titles shortened in their middle to their axis's length
	 * (and a little more). */
	if (p->x.title != NULL) {
		snprintf(t, sizeof t, "%s", p->x.title);
		fig_fit_text(t, sizeof t, p->w + 2 * fs, 1.1 * fs);
		fig_svg_text(f, p->left + p->w / 2, p->top + p->h + 2.85 * fs,
		    1.1 * fs, "middle", 0, BLACK, t);
	}
	if (p->y.title != NULL) {
		snprintf(t, sizeof t, "%s", p->y.title);
		fig_fit_text(t, sizeof t, p->h + 2 * fs, 1.1 * fs);
		fig_svg_text(f, p->left - yw - 1.1 * fs, p->top + p->h / 2,
		    1.1 * fs, "middle", 90, BLACK, t);
	}
	if (p->title != NULL) {
		snprintf(t, sizeof t, "%s", p->title);
		fig_fit_text(t, sizeof t, fig_title_room(m, p), 1.15 * fs);
		/* Centred on the box, within the cell. */
		fig_svg_text(f, p->left + p->w / 2, p->top - 1.1 * fs,
		    1.15 * fs, "middle", 0, BLACK, t);
	}
}

static void
labels(FILE *f, const fig_panel *p)
{
	size_t i;

	for (i = 0; i < p->nlabel; i++) {
		const fig_label *l = &p->label[i];

		if (l->placed || l->fixed)
			fig_svg_text(f, l->px, l->py, l->size, l->rot ? "start" :
			    "middle", l->rot, l->colour, l->text);
	}
}

static void
swatch(FILE *f, const fig_legend_entry *e, double x, double y, double fs)
{
	switch (e->kind) {
	case 'b':
		fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
		    "height=\"%.2f\" style=\"stroke:none;fill:", x, y - 0.4 * fs,
		    1.8 * fs, 0.8 * fs);
		fig_svg_colour(f, e->colour);
		fputs("\"/>\n", f);
		break;
	case 'm':
		fputs("<path style=\"stroke:none;fill:", f);
		fig_svg_colour(f, e->colour);
		fputs("\" d=\"", f);
		/* The marker as the panel draws it; a peak's, which stands
		 * above its point (fig_svg_mark), centred on the line. */
		fig_svg_mark(f, e->shape, x + 0.9 * fs, e->shape ==
		    FIG_TRI_DOWN ? y + 2 + 0.3 * fs : y, 0.75 * fs);
		fputs("\"/>\n", f);
		break;
	default:
		fputs("<path style=\"fill:none;stroke-width:1.5;stroke:", f);
		fig_svg_colour(f, e->colour);
		fprintf(f, ";%s\" d=\"M %.2f %.2f h %.2f\"/>\n",
		    fig_svg_dash(e->dash), x, y, 1.8 * fs);
		break;
	}
}

static void
legend(FILE *f, const fig_model *m, const fig_panel *p)
{
	double fs = 0.85 * (p->font > 0 ? p->font : m->font), x, y, colw;
	char more[32];
	size_t i, cols;

	if (p->nlegend == 0)
		return;
	if (p->legend_font > 0)
		fs = p->legend_font;
	fprintf(f, "<g class=\"legend\">\n<rect x=\"%.2f\" y=\"%.2f\" "
	    "width=\"%.2f\" height=\"%.2f\" style=\"fill:rgb(100%%,100%%,"
	    "100%%);fill-opacity:0.9;stroke:rgb(70%%,70%%,70%%);"
	    "stroke-width:1\"/>\n", p->lx0, p->ly0, p->lx1 - p->lx0,
	    p->ly1 - p->ly0);
	/* In columns when under the box (fig_legend_build). */
	cols = p->legend_cols > 1 ? p->legend_cols : 1;
	colw = (p->lx1 - p->lx0 + fs) / (double)cols;
	for (i = 0; i <= p->nlegend; i++) {
		if (i == p->nlegend && p->legend_more == 0)
			break;
		x = p->lx0 + (double)(i % cols) * colw;
		y = p->ly0 + (double)(i / cols + 1) * 1.5 * fs - 0.2 * fs;
		if (i == p->nlegend) {
			snprintf(more, sizeof more, "+%zu more",
			    p->legend_more);
			fig_svg_text(f, x + 2.7 * fs, y, fs, "start", 0, BLACK,
			    more);
			break;
		}
		swatch(f, &p->legend[i], x + 0.5 * fs, y - 0.35 * fs, fs);
		fig_svg_text(f, x + 2.7 * fs, y, fs, "start", 0, BLACK,
		    p->legend[i].text);
	}
	fputs("</g>\n", f);
}

static void
colour_bar(FILE *f, const fig_model *m, const fig_panel *p)
{
	const fig_image *im = p->image;
	double fs = p->font > 0 ? p->font : m->font;
	double x = p->left + p->w + 0.8 * fs, w = 0.9 * fs;
	double tw = 0, y;
	int k, n = 64;
	size_t i;

	if (im == NULL || !(im->vhi > im->vlo))
		return;
	fputs("<g class=\"colourbar\">\n", f);
	for (k = 0; k < n; k++)
		fig_svg_tile(f, x, p->top + p->h * (n - 1 - k) / n, x + w,
		    p->top + p->h * (n - k) / n, fig_ramp((k + 0.5) / n));
	fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
	    "style=\"fill:none;stroke:rgb(0%%,0%%,0%%);stroke-width:1\"/>\n",
	    x, p->top, w, p->h);
	for (i = 0; i < im->bar.nticks; i++) {
		if (im->bar.tick_label[i][0] == '\0')
			continue;
		y = p->top + p->h - (im->bar.tick[i] - im->vlo) /
		    (im->vhi - im->vlo) * p->h;
		fprintf(f, "<path style=\"stroke:rgb(0%%,0%%,0%%);"
		    "stroke-width:1\" d=\"M %.2f %.2f h 4\"/>\n", x + w, y);
		fig_svg_text(f, x + w + 6, y + 0.35 * fs, fs, "start", 0, BLACK,
		    im->bar.tick_label[i]);
		tw = fmax(tw, fig_text_width(im->bar.tick_label[i], fs));
	}
	if (im->bar_title != NULL)
		fig_svg_text(f, x + w + 10 + tw + 1.0 * fs, p->top + p->h / 2,
		    fs, "middle", 90, BLACK, im->bar_title);
	fputs("</g>\n", f);
}

void
fig_svg_axes(FILE *f, const fig_model *m, const fig_panel *p)
{
	ticks(f, m, p);
	titles(f, m, p);
	labels(f, p);
	legend(f, m, p);
	colour_bar(f, m, p);
}
