/*
 * Where a panel's labels go (figure.h fig_place_labels): each near the
 * point it names, in the first of its candidate places that lies inside
 * the plot box (a margin in from its frame) and overlaps no curve, line, band edge, marker, legend or
 * label placed before it.  A label with no such place is not drawn (its
 * placed flag says so, for the picture's <desc>).  Pure: boxes in px.
 */
#include "figure.h"

#include <math.h>
#include <stddef.h>

struct box {
	double x0, y0, x1, y1;
};

static int
boxes_meet(const struct box *a, const struct box *b)
{
	return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 &&
	    b->y0 < a->y1;
}

/* Does the segment (x0,y0)-(x1,y1) cross box b (Liang-Barsky)? */
static int
segment_meets(double x0, double y0, double x1, double y1,
    const struct box *b)
{
	double t0 = 0, t1 = 1, dx = x1 - x0, dy = y1 - y0;
	double p[4] = { -dx, dx, -dy, dy };
	double q[4] = { x0 - b->x0, b->x1 - x0, y0 - b->y0, b->y1 - y0 };
	int i;

	if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
		return 0;
	for (i = 0; i < 4; i++) {
		double r;

		if (p[i] == 0) {
			if (q[i] < 0)
				return 0;
			continue;
		}
		r = q[i] / p[i];
		if (p[i] < 0 && r > t0)
			t0 = r;
		else if (p[i] > 0 && r < t1)
			t1 = r;
		if (t0 > t1)
			return 0;
	}
	return 1;
}

/* A polyline of world points (NAN breaks it) across b? */
static int
polyline_meets(const fig_panel *p, const double *x, const double *y,
    size_t n, const struct box *b)
{
	size_t k;

	for (k = 1; k < n; k++)
		if (segment_meets(fig_px_x(p, x[k - 1]), fig_px_y(p, y[k - 1]),
		    fig_px_x(p, x[k]), fig_px_y(p, y[k]), b))
			return 1;
	return 0;
}

/* The y of a line's end in px: NAN is the box's edge. */
static double
line_y(const fig_panel *p, double y, int top)
{
	return isfinite(y) ? fig_px_y(p, y) : top ? p->top : p->top + p->h;
}

/* A label's margin inside the plot box, in its character heights: its
 * text clear of the frame, not touching it. */
#define FRAME_MARGIN 0.4

static int
free_place(const fig_panel *p, size_t self, const struct box *b)
{
	struct box leg = { p->lx0, p->ly0, p->lx1, p->ly1 };
	double m = FRAME_MARGIN * p->label[self].size;
	size_t i;

	if (b->x0 < p->left + m || b->x1 > p->left + p->w - m ||
	    b->y0 < p->top + m || b->y1 > p->top + p->h - m)
		return 0;
	if (p->nlegend > 0 && boxes_meet(b, &leg))
		return 0;
	for (i = 0; i < p->ncurve; i++)
		if (polyline_meets(p, p->curve[i].x, p->curve[i].y,
		    p->curve[i].n, b))
			return 0;
	for (i = 0; i < p->nband; i++)
		if (polyline_meets(p, p->band[i].x, p->band[i].lo,
		    p->band[i].n, b) || polyline_meets(p, p->band[i].x,
		    p->band[i].hi, p->band[i].n, b))
			return 0;
	for (i = 0; i < p->nline; i++) {
		const fig_line *l = &p->line[i];

		if (segment_meets(fig_px_x(p, l->x0), line_y(p, l->y0, 0),
		    fig_px_x(p, l->x1), line_y(p, l->y1, 1), b))
			return 0;
	}
	for (i = 0; i < p->nmarker; i++) {
		const fig_marker *k = &p->marker[i];
		double mx = fig_px_x(p, k->x), my = fig_px_y(p, k->y);
		struct box mb = { mx - k->size / 2 - 1, my - k->size / 2 - 1,
		    mx + k->size / 2 + 1, my + k->size / 2 + 1 };

		if (boxes_meet(b, &mb))
			return 0;
	}
	for (i = 0; i < p->nlabel; i++) {
		const fig_label *o = &p->label[i];
		struct box ob = { o->bx0, o->by0, o->bx1, o->by1 };

		if (i != self && (o->placed || o->fixed) && boxes_meet(b, &ob))
			return 0;
	}
	return 1;
}

/* Candidate k of label l at (ax, ay) px: its anchor and box.  Horizontal
 * text: above the point, below it, then left and right, each farther out
 * row by row; upward text (rot 90): beside the point, higher and higher. */
static int
candidate(const fig_label *l, double ax, double ay, int k, double *px,
    double *py, struct box *b)
{
	/* A tenth more than the rule reckons: a margin for the font's own
	 * advances (digits and "=" run wider than 0.62 em). */
	double tw = 1.1 * fig_text_width(l->text, l->size), th = 1.2 * l->size;
	double gap = 0.5 * l->size, step = th;
	int row = k / 6, side = k % 6;

	if (k >= 6 * 24)
		return 0;
	if (l->rot == 90) {
		/* The baseline runs upward at px; the text from py up. */
		*px = ax + (side % 2 ? -gap : gap + 0.8 * th);
		*py = ay - gap - (double)(row * 6 + side / 2) * step;
		b->x0 = *px - 0.8 * th;
		b->x1 = *px + 0.2 * th;
		b->y0 = *py - tw;
		b->y1 = *py;
		return 1;
	}
	*px = ax;
	switch (side) {
	case 0:	*py = ay - gap - row * step; break;
	case 1:	*py = ay + gap + th + row * step; break;
	case 2:	*px = ax - tw / 2 - gap; *py = ay - gap - row * step; break;
	case 3:	*px = ax + tw / 2 + gap; *py = ay - gap - row * step; break;
	case 4:	*px = ax - tw / 2 - gap; *py = ay + gap + th + row * step;
		break;
	default: *px = ax + tw / 2 + gap; *py = ay + gap + th + row * step;
		break;
	}
	b->x0 = *px - tw / 2;
	b->x1 = *px + tw / 2;
	b->y0 = *py - 0.9 * th;
	b->y1 = *py + 0.25 * th;
	return 1;
}

/*
 * Is a horizontal label of point y, its box's middle at c (px), nearer
 * its own point than every other horizontal line and labelled point, so
 * that it names its own line?  Else it names another: the speed
 * picture's "n=4 2.50 m" drifted 170 Hz, beside the 817 Hz line.  Upward
 * labels run along their own line and are not asked.
 */
static int
names_own(const fig_panel *p, size_t self, double y, double c)
{
	double own = fabs(c - y), o;
	size_t i;

	for (i = 0; i < p->nline; i++)
		if (p->line[i].y0 == p->line[i].y1) {
			o = fig_px_y(p, p->line[i].y0);
			if (fabs(o - y) > 0.5 && fabs(c - o) <= own)
				return 0;
		}
	for (i = 0; i < p->nlabel; i++)
		if (i != self && p->label[i].rot != 90) {
			o = fig_px_y(p, p->label[i].y);
			if (fabs(o - y) > 0.5 && fabs(c - o) <= own)
				return 0;
		}
	return 1;
}

void
fig_place_labels(fig_panel *p, double font)
{
	size_t i;
	int k;

	(void)font;
	for (i = 0; i < p->nlabel; i++) {
		fig_label *l = &p->label[i];
		double ax = fig_px_x(p, l->x), ay = fig_px_y(p, l->y), px, py;
		struct box b;

		if (l->fixed)
			continue;
		l->placed = 0;
		if (!isfinite(ax) || !isfinite(ay) || l->text == NULL)
			continue;
		for (k = 0; candidate(l, ax, ay, k, &px, &py, &b); k++)
			if ((l->rot == 90 ||
			    names_own(p, i, ay, 0.5 * (b.y0 + b.y1))) &&
			    free_place(p, i, &b)) {
				l->placed = 1;
				l->px = px;
				l->py = py;
				l->bx0 = b.x0;
				l->by0 = b.y0;
				l->bx1 = b.x1;
				l->by1 = b.y1;
				break;
			}
	}
}
