/*
 * The legend of railplot's panels (plot_legend.c).  Not installed.
 */
#ifndef RAIL_PLOT_LEGEND_H
#define RAIL_PLOT_LEGEND_H

#include "plot_private.h"

/*
 * The legend (pllegend), outside the plot box on its right, where it
 * cannot hide a curve.  Its width is reserved before the box is set, from
 * the length of its texts.
 */
#define NLEG 24
/* A legend line's style for a dotted line (rail_plot_dotted): its sample
 * drawn as a row of dots, pllegend knowing only pllsty's dashes. */
#define LSTY_DOTTED (-3)
#define LEG_MAXC 40	/* code points of a legend's text */

struct legend {
	int n;
	size_t maxlen;
	double maxw;	/* the widest text, in character heights */
	PLINT opt[NLEG], tcol[NLEG], bcol[NLEG], bpat[NLEG], lcol[NLEG];
	PLINT lsty[NLEG], scol[NLEG], snum[NLEG];
	PLFLT bscale[NLEG], bwidth[NLEG], lwidth[NLEG], sscale[NLEG];
	const char *text[NLEG], *sym[NLEG];
	char buf[NLEG][4 * LEG_MAXC + 1];
	char full[NLEG][256];	/* the texts whole, to shorten again */
};

/* The legend's text, relative to rail_plot_base_chr. */
#define LEG_SCALE 0.75
#define LEG_SAMPLE 3.5	/* width of a legend's sample, in character heights */

void rail_plot_leg_add(struct legend *l, PLINT opt, int colour, int style,
    const char *text);
/* At most as many entries as a box hmm mm high holds. */
void rail_plot_leg_fit(struct legend *l, double hmm);
/* The width (mm) to reserve for the legend and extra mm beside it. */
double rail_plot_leg_room(struct legend *l, double extra);
void rail_plot_leg_draw(struct legend *l, double boxw_mm);
void rail_plot_leg_desc(const struct legend *l, struct desc *d);

#endif
