/*
 * The legend of railplot's panels (pllegend), outside the plot box on its
 * right, where it cannot hide a curve: its entries, its width reserved
 * before the box is set (texts shortened in their middle until it fits),
 * as many entries as the box's height holds, and its text for the SVG.
 */
#include "plot_legend.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "utf8.h"

void
rail_plot_leg_add(struct legend *l, PLINT opt, int colour, int style,
    const char *text)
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
	if (style == LSTY_DOTTED) {
		/* Dots across the sample, as the dotted line is drawn. */
		l->opt[i] = PL_LEGEND_SYMBOL;
		l->lsty[i] = 1;
		l->sym[i] = "\xc2\xb7";	/* U+00B7 middle dot */
		l->snum[i] = 6;
		l->sscale[i] = 1.4;
	}
	/* A long name keeps its start and its end (what tells names of
	 * one campaign apart), in whole characters. */
	snprintf(l->full[i], sizeof l->full[i], "%s", text);
	rail_utf8_abbrev(l->buf[i], sizeof l->buf[i], text, LEG_MAXC, "~");
	l->text[i] = l->buf[i];
	if (rail_utf8_len(l->buf[i]) > l->maxlen)
		l->maxlen = rail_utf8_len(l->buf[i]);
	l->maxw = fmax(l->maxw, rail_plot_text_w(l->buf[i]));
	l->n++;
}

/* The legend's width in mm (0 without one). */
static double
leg_width(const struct legend *l)
{
	double ht = chr_mm() * LEG_SCALE;

	if (l->n == 0)
		return 0;
	/* Measured glyph by glyph (a wide, CJK, character about twice a
	 * Latin one), and a tenth more: pllegend's box, from its own
	 * measure, is up to that much wider than the text cairo draws. */
	return ht * (LEG_SAMPLE + 2.5 + 1.1 * l->maxw);
}

void
rail_plot_leg_draw(struct legend *l, double boxw_mm)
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
void
rail_plot_leg_desc(const struct legend *l, struct desc *d)
{
	int i;

	if (l->n == 0)
		return;
	rail_plot_desc_add(d, "legend: ");
	for (i = 0; i < l->n; i++)
		rail_plot_desc_add(d, "%s%s", i > 0 ? ", " : "", l->text[i]);
	rail_plot_desc_add(d, "; ");
}

/*
 * At most as many legend entries as the box's height holds (pllegend
 * centres the legend on the box: one taller would lose its top); the
 * last then says how many more there were.
 */
void
rail_plot_leg_fit(struct legend *l, double hmm)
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

/*
 * The legend's width (mm), its texts shortened (start and end kept) until
 * the legend and extra mm take at most the 40 % of the subpage's width
 * that rail_plot_set_box gives them: a legend never runs off the picture.
 */
double
rail_plot_leg_room(struct legend *l, double extra)
{
	PLFLT sx0, sx1, sy0, sy1;
	double cap, ht = chr_mm();
	int i;

	plgspa(&sx0, &sx1, &sy0, &sy1);
	cap = 0.4 * (sx1 - sx0) - 1.5 * ht - extra;
	while (l->n > 0 && leg_width(l) > cap && l->maxlen > 8) {
		size_t m = l->maxlen - 1;

		l->maxlen = 0;
		l->maxw = 0;
		for (i = 0; i < l->n; i++) {
			if (rail_utf8_len(l->buf[i]) > m)
				rail_utf8_abbrev(l->buf[i], sizeof l->buf[i],
				    l->full[i], m, "~");
			if (rail_utf8_len(l->buf[i]) > l->maxlen)
				l->maxlen = rail_utf8_len(l->buf[i]);
			l->maxw = fmax(l->maxw, rail_plot_text_w(l->buf[i]));
		}
	}
	return leg_width(l) + extra;
}
