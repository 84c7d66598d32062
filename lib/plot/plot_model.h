/*
 * railplot's figure as a figure model (figure.h), for a caller that draws
 * it itself: the HTML report asks for exactly the figure railplot draws
 * (the same function, the same rail_plot_opts).  Not installed.
 */
#ifndef RAIL_PLOT_MODEL_H
#define RAIL_PLOT_MODEL_H

#include "figure.h"
#include "plot.h"

/*
 * The figure model of fig drawn with options o, laid out (fig_layout
 * done): its <title> the title drawn, its <desc> what it shows.  The
 * notes of what it left out are fig's (rail_figure_note).  NULL with a
 * message (rail_error) when there is nothing to draw or out of memory;
 * fig_free frees it.
 */
fig_model *rail_plot_model(rail_figure *fig, const rail_plot_opts *o);
/* The unit of a PSD block's psd column, "" when it has none: one axis
 * shows one unit (plot_psd.c; the report's campaign pictures choose
 * theirs by it). */
const char *rail_plot_psd_unit(const rail_block *psd);

#endif
