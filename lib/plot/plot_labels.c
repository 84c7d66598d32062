/*
 * Where the labels of predicted lines go in a PSD panel: pure reckoning
 * on the box's size in px, no drawing (plot_psd.c adds them to the figure
 * model).
 *
 * Labels of the predicted lines: written upwards, beside their line (on
 * its left, else on its right), in rows under the top of the box.  A label
 * takes the first place where it meets neither another label nor a
 * labelled line (those run the whole height); predictions without a label
 * (unmatched ones, and any that find no room) stop under the rows.  Text
 * extents are reckoned from the character height: about 0.8 of it per
 * character along the text and 1.2 of it across.
 */
#include "plot_labels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_private.h"

#define NROW 2

struct slot {
	double a, b;	/* px from the box's left */
};

static int
slot_free(const struct slot *s, size_t n, double a, double b)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (a < s[i].b && b > s[i].a)
			return 0;
	return 1;
}

void
rail_plot_pred_label(const struct pred *p, char *buf, size_t size)
{
	if (p->kind == 3)	/* RAIL_PRED_PINNED_PINNED: d, the fasteners' */
		snprintf(buf, size, "pinned-pinned %.2f m", p->spacing);
	else if (isfinite(p->spacing))
		snprintf(buf, size, "n=%d %.2f m", p->order, p->spacing);
	else
		snprintf(buf, size, "n=%d", p->order);
}

int
rail_plot_pred_cmp(const void *a, const void *b)
{
	const struct pred *p = a, *q = b;

	return (p->f > q->f) - (p->f < q->f);
}

/*
 * Place the labels of pr[0..n): their row and centre.  x0, x1: the x
 * range (world); wmm: the box's width; ht: the labels' character height
 * (px); *len: the longest label (px).  The number of rows used, or -1.
 */
int
rail_plot_place_labels(struct pred *pr, size_t n, int logx, double x0,
    double x1, double wmm, double ht, double *len)
{
	struct slot *s[NROW];
	size_t ns[NROW] = { 0 }, i;
	double g = 0.1 * ht, gap = 0.25 * ht, w = CHR_ACROSS * ht, *xm;
	int r, side, nrow = 0, ok = -1;
	char lab[64];

	*len = 0;
	for (r = 0; r < NROW; r++)
		s[r] = NULL;
	if ((xm = rail_calloc(n + 1, sizeof *xm)) == NULL)
		return -1;
	for (r = 0; r < NROW; r++)
		if ((s[r] = rail_calloc(2 * n + 1, sizeof *s[r])) == NULL)
			goto out;
	for (i = 0; i < n; i++) {
		pr[i].row = -1;
		xm[i] = (wx(logx, pr[i].f) - x0) / (x1 - x0) * wmm;
		if (pr[i].faint || !(xm[i] >= 0 && xm[i] <= wmm)) {
			xm[i] = NAN;
			continue;
		}
		rail_plot_pred_label(&pr[i], lab, sizeof lab);
		*len = fmax(*len, (CHR_W * (double)strlen(lab) + 0.5) * ht);
		for (r = 0; r < NROW; r++) {
			s[r][ns[r]].a = xm[i] - g;
			s[r][ns[r]++].b = xm[i] + g;
		}
	}
	for (i = 0; i < n; i++) {
		if (isnan(xm[i]))
			continue;
		for (r = 0; r < NROW && pr[i].row < 0; r++)
			for (side = -1; side <= 1 && pr[i].row < 0; side += 2) {
				double a = side < 0 ? xm[i] - gap - w :
				    xm[i] + gap;

				if (a < 0 || a + w > wmm ||
				    !slot_free(s[r], ns[r], a, a + w))
					continue;
				pr[i].row = r;
				pr[i].lx = a + w / 2;
				s[r][ns[r]].a = a;
				s[r][ns[r]++].b = a + w;
				if (r + 1 > nrow)
					nrow = r + 1;
			}
	}
	ok = nrow;
out:
	for (r = 0; r < NROW; r++)
		free(s[r]);
	free(xm);
	return ok;
}
