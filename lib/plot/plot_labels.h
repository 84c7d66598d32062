/*
 * The labels of the predicted lines of a PSD panel (plot_labels.c): where
 * they go, reckoned from the box's size and the labels' character height,
 * without drawing (tests/plot/test_plot_labels.c).  Not installed.
 */
#ifndef RAIL_PLOT_LABELS_H
#define RAIL_PLOT_LABELS_H

#include <stddef.h>

/* A predicted line of a PSD panel. */
struct pred {
	double f, spacing;
	int order, kind;
	int faint;	/* predicted but not matched: unlabelled */
	int row;	/* label row, -1: no label */
	double lx;	/* label centre, px from the box's left */
};

/* The label's text ("n=3 2.50 m", as railreport writes a spacing). */
void rail_plot_pred_label(const struct pred *p, char *buf, size_t size);
/* By frequency, for qsort. */
int rail_plot_pred_cmp(const void *a, const void *b);
/*
 * Place the labels of pr[0..n): their row and centre.  x0, x1: the x
 * range (world, log10 of the frequency when logx); wmm: the box's width;
 * ht: the labels' character height (px); *len: the longest label (px).
 * The number of rows used, or -1.
 */
int rail_plot_place_labels(struct pred *pr, size_t n, int logx, double x0,
    double x1, double wmm, double ht, double *len);

#endif
