/*
 * railplot's output handling (plot_output.c), for plot.c.  Not installed.
 */
#ifndef RAIL_PLOT_OUTPUT_H
#define RAIL_PLOT_OUTPUT_H

/* Put <title> and <desc> right after the <svg ...> tag (in place). */
int rail_plot_svg_annotate(const char *path, const char *title,
    const char *desc);

#endif
