/*
 * railplot's output handling (plot_output.c), for plot.c.  Not installed.
 */
#ifndef RAIL_PLOT_OUTPUT_H
#define RAIL_PLOT_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

/* Put <title> and <desc> right after the <svg ...> tag (in place). */
int rail_plot_svg_annotate(const char *path, const char *title,
    const char *desc);

/*
 * PLplot prints warnings on stderr and, when it cannot go on, device menus
 * and prompts on stdout, and may read an answer from stdin.  While it
 * draws (between quiet_on and quiet_off), fd 0 reads /dev/null, fd 1
 * writes to /dev/null and fd 2 to a scratch file, whose first line
 * (quiet_off's first) explains a failure.
 */
struct rail_plot_quiet {
	int fd[3];	/* the saved descriptors; -2: was closed */
	FILE *err;
};

int rail_plot_quiet_on(struct rail_plot_quiet *q);
void rail_plot_quiet_off(struct rail_plot_quiet *q, char *first,
    size_t size);

#endif
