/*
 * PLplot's guard (plot_guard.c), for plot.c: the one place where librail
 * touches process-wide state, and why.  Not installed.
 */
#ifndef RAIL_PLOT_GUARD_H
#define RAIL_PLOT_GUARD_H

#include "rail.h"

/*
 * Run draw(arg), which makes PLplot calls (plsdev ... plinit and the
 * drawing, not plend), then end PLplot's stream.  Returns draw's result
 * (0, or -1 with its message), or -1 with "plotting failed: WHY" when
 * PLplot gave up (its fatal error, an aborted operation) or draw called
 * rail_plot_guard_fail.  On every path, PLplot's stream is ended and the
 * caller's descriptors 0-2 are back as they were.  Not thread-safe and not
 * reentrant (PLplot is neither); see plot_guard.c for what it does to the
 * process while draw runs.
 */
int rail_plot_guarded(int (*draw)(void *arg), void *arg);

/* From inside draw: give up as PLplot's fatal errors do (does not return);
 * rail_plot_guarded returns -1 with "plotting failed: " and this. */
_Noreturn void rail_plot_guard_fail(const char *fmt, ...) RAIL_PRINTF(1, 2);

#endif
