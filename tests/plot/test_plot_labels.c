/*
 * Where the labels of predicted lines go (lib/plot/plot_labels.c), without
 * drawing: hand-reckoned cases, then the rule of plot_labels.c's comment
 * checked on 3000 random panels.  A label is 1.2 ht across, written beside
 * its line at a gap of 0.25 ht (its centre 0.85 ht from the line), inside
 * the box; in its row it meets no other label and no labelled line (0.1 ht
 * either side of every line that may have a label); a line that may have
 * a label but has none found no such place in any row, on either side.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_labels.h"
#include "unit.h"

#define NROW 2		/* as plot_labels.c */

static struct pred
P(double f, int order, double spacing, int faint)
{
	struct pred p;

	memset(&p, 0, sizeof p);
	p.f = f;
	p.order = order;
	p.spacing = spacing;
	p.faint = faint;
	p.row = 7;
	return p;
}

static int
overlap(double a0, double a1, double b0, double b1)
{
	return a0 < b1 && b0 < a1;
}

/* The rule on one panel: 0 if it holds, else why (in why). */
static int
rule(const struct pred *p, size_t n, int logx, double x0, double x1,
    double wmm, double ht, int nrow, double len, char *why, size_t size)
{
	double w = 1.2 * ht, g = 0.1 * ht, want = 0, xm[64];
	int may[64], maxrow = -1;
	size_t i, j;
	char lab[64];

	for (i = 0; i < n; i++) {
		double x = logx ? log10(p[i].f) : p[i].f;

		xm[i] = (x - x0) / (x1 - x0) * wmm;
		may[i] = !p[i].faint && xm[i] >= 0 && xm[i] <= wmm;
		if (may[i]) {
			rail_plot_pred_label(&p[i], lab, sizeof lab);
			want = fmax(want, (0.8 * (double)strlen(lab) + 0.5) * ht);
		}
	}
	if (fabs(len - want) > 1e-12)
		return snprintf(why, size, "longest label %g mm, not %g", len,
		    want);
	for (i = 0; i < n; i++) {
		if (!may[i]) {
			if (p[i].row != -1)
				return snprintf(why, size, "line %zu may have no "
				    "label but has row %d", i, p[i].row);
			continue;
		}
		if (p[i].row < 0)
			continue;
		if (p[i].row >= NROW)
			return snprintf(why, size, "line %zu: row %d", i,
			    p[i].row);
		if (p[i].row > maxrow)
			maxrow = p[i].row;
		if (fabs(fabs(p[i].lx - xm[i]) - 0.85 * ht) > 1e-9)
			return snprintf(why, size, "line %zu: label at %g mm "
			    "from it", i, p[i].lx - xm[i]);
		if (p[i].lx - w / 2 < 0 || p[i].lx + w / 2 > wmm)
			return snprintf(why, size, "line %zu: label out of the "
			    "box", i);
		for (j = 0; j < n; j++) {
			if (j != i && may[j] && p[j].row == p[i].row &&
			    overlap(p[i].lx - w / 2, p[i].lx + w / 2,
			    p[j].lx - w / 2, p[j].lx + w / 2))
				return snprintf(why, size, "labels %zu and %zu "
				    "overlap", i, j);
			if (may[j] && overlap(p[i].lx - w / 2, p[i].lx + w / 2,
			    xm[j] - g, xm[j] + g))
				return snprintf(why, size, "label %zu on line "
				    "%zu", i, j);
		}
	}
	if (nrow != maxrow + 1)
		return snprintf(why, size, "%d rows said, %d used", nrow,
		    maxrow + 1);
	/* Unlabelled: every place taken (what was free at the end was free
	 * when the line's turn came, since places are only ever taken). */
	for (i = 0; i < n; i++) {
		int r, side;

		if (!may[i] || p[i].row >= 0)
			continue;
		for (r = 0; r < NROW; r++)
			for (side = -1; side <= 1; side += 2) {
				double a = side < 0 ? xm[i] - 0.25 * ht - w :
				    xm[i] + 0.25 * ht, hit = a < 0 || a + w > wmm;

				for (j = 0; j < n && !hit; j++)
					hit = may[j] && (overlap(a, a + w,
					    xm[j] - g, xm[j] + g) ||
					    (p[j].row == r && overlap(a, a + w,
					    p[j].lx - w / 2, p[j].lx + w / 2)));
				if (!hit)
					return snprintf(why, size, "line %zu "
					    "unlabelled, but row %d side %d is "
					    "free", i, r, side);
			}
	}
	return 0;
}

int
main(void)
{
	struct pred p[64];
	char lab[64], why[200];
	double len;
	int nrow, k, bad = 0, labelled = 0, unlabelled = 0, tworows = 0;

	/* Text. */
	p[0] = P(600, 3, 2.5, 0);
	rail_plot_pred_label(&p[0], lab, sizeof lab);
	CHECK(strcmp(lab, "n=3 2.50 m") == 0, "label of n=3, 2.5 m as the "
	    "report writes it: %s", lab);
	p[0] = P(600, 2, NAN, 0);
	rail_plot_pred_label(&p[0], lab, sizeof lab);
	CHECK(strcmp(lab, "n=2") == 0, "label without a spacing: %s", lab);
	p[0] = P(1070, 1, 0.6, 0);
	p[0].kind = 3;
	rail_plot_pred_label(&p[0], lab, sizeof lab);
	CHECK(strcmp(lab, "pinned-pinned 0.60 m") == 0,
	    "label of a pinned-pinned line: %s", lab);

	/* By hand: box 100 mm for 0-100 Hz, ht 3 mm (a label 3.6 mm across,
	 * its gap 0.75 mm; every line keeps 49.7-50.3 and so on in both rows).
	 * 50, 51, 52 Hz: 50 takes [45.65, 49.25]; 51 meets the lines 50 and
	 * 52 on both sides in both rows: none; 52, right [52.75, 56.35]. */
	p[0] = P(50, 3, 2.5, 0);
	p[1] = P(51, 4, 3.55, 0);
	p[2] = P(52, 5, 2.5, 0);
	nrow = rail_plot_place_labels(p, 3, 0, 0, 100, 100, 3, &len);
	CHECK(nrow == 1 && p[0].row == 0 && p[1].row == -1 && p[2].row == 0 &&
	    fabs(p[0].lx - 47.45) < 1e-12 && fabs(p[2].lx - 54.55) < 1e-12,
	    "50, 51, 52 Hz: rows 0, none, 0 at 47.45 and 54.55 mm (got %d: "
	    "%d %d %d; %.17g %.17g)", nrow, p[0].row, p[1].row, p[2].row,
	    p[0].lx, p[2].lx);
	/* "n=4 3.55 m": 10 characters. */
	CHECK(fabs(len - (0.8 * 10 + 0.5) * 3) < 1e-12,
	    "longest label: 10 characters, %g mm", len);
	/* 50, 54.3, 66, then 60 Hz: 54.3's left meets line 50, so it goes
	 * right [55.05, 58.65]; 66 left [61.65, 65.25]; 60 then meets those
	 * two labels in row 0 and takes row 1, left [55.65, 59.25]. */
	p[0] = P(50, 3, 2.5, 0);
	p[1] = P(54.3, 4, 3.55, 0);
	p[2] = P(66, 5, 2.5, 0);
	p[3] = P(60, 6, 2.5, 0);
	nrow = rail_plot_place_labels(p, 4, 0, 0, 100, 100, 3, &len);
	CHECK(nrow == 2 && p[0].row == 0 && p[1].row == 0 && p[2].row == 0 &&
	    p[3].row == 1 && fabs(p[0].lx - 47.45) < 1e-12 &&
	    fabs(p[1].lx - 56.85) < 1e-12 && fabs(p[2].lx - 63.45) < 1e-12 &&
	    fabs(p[3].lx - 57.45) < 1e-12,
	    "a second row: rows 0 0 0 1 at 47.45, 56.85, 63.45, 57.45 mm "
	    "(got %d: %d %d %d %d)", nrow, p[0].row, p[1].row, p[2].row,
	    p[3].row);
	/* At the left edge the label goes right, over a faint line (which
	 * keeps no place); one beyond the x range gets none. */
	p[0] = P(1, 3, 2.5, 0);
	p[1] = P(4, 3, 2.5, 1);
	p[2] = P(150, 3, 2.5, 0);
	nrow = rail_plot_place_labels(p, 3, 0, 0, 100, 100, 3, &len);
	CHECK(nrow == 1 && p[0].row == 0 && fabs(p[0].lx - 3.55) < 1e-12 &&
	    p[1].row == -1 && p[2].row == -1,
	    "edge: right of the line at 3.55 mm, over a faint line; out of "
	    "range: none (got %d %.17g)", p[0].row, p[0].lx);
	/* Log axis: 10, 100, 1000 Hz over 1-10^4 Hz, 120 mm: 30, 60, 90. */
	p[0] = P(10, 1, 2.5, 0);
	p[1] = P(100, 1, 2.5, 0);
	p[2] = P(1000, 1, 2.5, 0);
	nrow = rail_plot_place_labels(p, 3, 1, 0, 4, 120, 3, &len);
	CHECK(nrow == 1 && fabs(p[0].lx - 27.45) < 1e-12 &&
	    fabs(p[1].lx - 57.45) < 1e-12 && fabs(p[2].lx - 87.45) < 1e-12,
	    "log axis: labels left of 30, 60, 90 mm");
	/* Too many for the room: five lines 1 mm apart. */
	for (k = 0; k < 5; k++)
		p[k] = P(50 + k, 3, 2.5, 0);
	nrow = rail_plot_place_labels(p, 5, 0, 0, 100, 100, 3, &len);
	CHECK(rule(p, 5, 0, 0, 100, 100, 3, nrow, len, why, sizeof why) == 0
	    && (p[1].row < 0 || p[2].row < 0 || p[3].row < 0),
	    "five lines 1 mm apart: some without a label, by the rule %s", why);

	/* The rule on random panels. */
	srand(11);
	for (k = 0; k < 3000; k++) {
		size_t n = 1 + (size_t)(rand() % 40), i;
		int logx = rand() % 4 == 0;
		double wmm = 40 + rand() % 300, ht = 1.5 + (rand() % 30) / 10.0;
		double x0 = logx ? 1 : 0, x1 = logx ? 4 : 1000;

		for (i = 0; i < n; i++) {
			double u = (double)rand() / RAND_MAX * 1.1 - 0.05;
			double f = logx ? pow(10, x0 + u * (x1 - x0)) :
			    x0 + u * (x1 - x0);

			p[i] = P(f, 1 + rand() % 9, rand() % 3 ? 0.5 +
			    (rand() % 300) / 100.0 : NAN, rand() % 5 == 0);
		}
		nrow = rail_plot_place_labels(p, n, logx, x0, x1, wmm, ht,
		    &len);
		if (nrow < 0 || rule(p, n, logx, x0, x1, wmm, ht, nrow, len,
		    why, sizeof why) != 0) {
			if (bad++ < 3)
				CHECK(0, "panel %d: %s", k, nrow < 0 ?
				    "failed" : why);
			continue;
		}
		for (i = 0; i < n; i++) {
			labelled += p[i].row >= 0;
			unlabelled += p[i].row < 0 && !p[i].faint &&
			    (logx ? log10(p[i].f) : p[i].f) >= x0 &&
			    (logx ? log10(p[i].f) : p[i].f) <= x1;
		}
		tworows += nrow == 2;
	}
	CHECK(bad == 0, "3000 random panels keep the rule (%d did not)", bad);
	CHECK(labelled > 10000 && unlabelled > 1000 && tworows > 300,
	    "and they try it: %d labels, %d lines without, %d panels of two "
	    "rows", labelled, unlabelled, tworows);
	return unit_done();
}
