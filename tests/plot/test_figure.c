/*
 * The figure model's pure layout (lib/plot/figure.h), without drawing:
 * ticks against hand-worked cases, world to px against the closed form,
 * text widths by the glyph rule, the legend's "+N more", titles shortened
 * in their middle, and labels that never overlap a curve, a marker, the
 * legend or each other (checked on hand-made crowded panels and on 500
 * random ones against an independent overlap test).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure.h"
#include "rail.h"
#include "unit.h"

static int
has_tick(const fig_axis *a, double v, const char *label)
{
	size_t i;

	for (i = 0; i < a->nticks; i++)
		if (fabs(a->tick[i] - v) <= 1e-9 * fmax(1, fabs(v)) &&
		    strcmp(a->tick_label[i], label) == 0)
			return 1;
	return 0;
}

static void
ticks(void)
{
	fig_axis a;
	size_t i, labelled = 0;

	/* 0..1500 in about 8: a step of 200 (1500/8 = 187.5 -> 2 x 10^2). */
	memset(&a, 0, sizeof a);
	a.lo = 0;
	a.hi = 1500;
	fig_axis_ticks(&a, 8);
	CHECK(a.nticks == 8 && has_tick(&a, 0, "0") && has_tick(&a, 1400,
	    "1400") && !has_tick(&a, 1600, "1600"),
	    "0-1500: ticks 0, 200, ..., 1400 (%zu)", a.nticks);
	/* -47.3..12 in 6: 59.3/6 = 9.9 -> 10; from -40 to 10. */
	memset(&a, 0, sizeof a);
	a.lo = -47.3;
	a.hi = 12;
	fig_axis_ticks(&a, 6);
	CHECK(a.nticks == 6 && a.tick[0] == -40 && a.tick[5] == 10 &&
	    has_tick(&a, 0, "0"), "-47.3-12: -40 to 10 by 10, 0 as \"0\"");
	/* 0.1..0.7: steps of 0.1 give 0.3 as "0.3", not 0.30000000000000004 */
	memset(&a, 0, sizeof a);
	a.lo = 0.1;
	a.hi = 0.7;
	fig_axis_ticks(&a, 6);
	CHECK(has_tick(&a, 0.3, "0.3") && a.nticks == 7,
	    "0.1-0.7: 0.3 labelled 0.3 (%zu ticks)", a.nticks);
	/* Log 20..2000, two decades: 100 and 1000 labelled and, fewer than
	 * three decades, 2 and 5 x 10^k too: 20, 50, 200, 500, 2000; the
	 * rest (30, 40, ..., 900) unlabelled: 8 + 9 + 2 = 19 ticks. */
	memset(&a, 0, sizeof a);
	a.lo = 20;
	a.hi = 2000;
	a.log = 1;
	fig_axis_ticks(&a, 8);
	for (i = 0; i < a.nticks; i++)
		labelled += a.tick_label[i][0] != '\0';
	CHECK(has_tick(&a, 100, "100") && has_tick(&a, 1000, "1000") &&
	    has_tick(&a, 50, "50") && has_tick(&a, 30, "") && labelled == 7 &&
	    a.nticks == 19, "log 20-2000: 19 ticks, 7 labelled (%zu, %zu)",
	    a.nticks, labelled);
	/* Log 1..1e6: six decades, only powers of ten labelled. */
	memset(&a, 0, sizeof a);
	a.lo = 1;
	a.hi = 1e6;
	a.log = 1;
	fig_axis_ticks(&a, 8);
	for (i = 0, labelled = 0; i < a.nticks; i++)
		labelled += a.tick_label[i][0] != '\0';
	CHECK(labelled == 7 && has_tick(&a, 1e6, "1e+06"),
	    "log 1-1e6: 7 labelled ticks (%zu)", labelled);
	/* Twelve decades in 4 labels: every third (1e-12, 1e-9, 1e-6,
	 * 1e-3, 1) labelled, no minor ticks: 13 ticks. */
	memset(&a, 0, sizeof a);
	a.lo = 1e-12;
	a.hi = 1;
	a.log = 1;
	fig_axis_ticks(&a, 4);
	for (i = 0, labelled = 0; i < a.nticks; i++)
		labelled += a.tick_label[i][0] != '\0';
	CHECK(labelled == 5 && a.nticks == 13 && has_tick(&a, 1e-9, "1e-09") &&
	    has_tick(&a, 1e-10, ""), "log 1e-12-1 in 4: every third decade "
	    "labelled (%zu of %zu)", labelled, a.nticks);
	/* A huge range is capped. */
	memset(&a, 0, sizeof a);
	a.lo = 0;
	a.hi = 1e6;
	fig_axis_ticks(&a, 1000000);
	CHECK(a.nticks <= FIG_MAX_TICKS && a.nticks >= 2,
	    "a million asked: at most %d ticks (%zu)", FIG_MAX_TICKS, a.nticks);
	/* raw step 0.2, 10, 3.3 (< 3.5: 2), 4 (5), 8 (10), 0.0013 (0.001) */
	CHECK(fig_tick_step(0, 1, 5) == 0.2 && fig_tick_step(0, 70, 7) == 10 &&
	    fig_tick_step(0, 3.3, 1) == 2 && fig_tick_step(0, 4, 1) == 5 &&
	    fig_tick_step(0, 8, 1) == 10 && fabs(fig_tick_step(0, 0.0013, 1) -
	    0.001) < 1e-15, "steps of 1, 2, 5 x 10^k");
}

static void
mapping(void)
{
	fig_panel p;

	memset(&p, 0, sizeof p);
	p.left = 100;
	p.top = 50;
	p.w = 800;
	p.h = 400;
	p.x.lo = 10;
	p.x.hi = 1000;
	p.x.log = 1;
	p.y.lo = -60;
	p.y.hi = 0;
	/* 100 Hz is half way in log10 between 10 and 1000. */
	CHECK_CLOSE(fig_px_x(&p, 100), 500, 1e-12, 1, "log x: 100 Hz at 500");
	CHECK(isnan(fig_px_x(&p, 0)) && isnan(fig_px_x(&p, -3)),
	    "log x: 0 and -3 Hz cannot be shown (NAN)");
	CHECK_CLOSE(fig_px_y(&p, -15), 50 + 400 * 0.25, 1e-12, 1,
	    "linear y: -15 dB a quarter down");
}

static void
widths(void)
{
	double latin = fig_text_width("ab", 10), cjk = fig_text_width(
	    "\xe6\xb5\x8b\xe8\xaf\x95", 10);

	CHECK_CLOSE(latin, 12.4, 1e-12, 1, "two Latin letters: 2 x 0.62 em");
	CHECK_CLOSE(cjk, 22, 1e-12, 1, "two CJK glyphs: 2 x 1.1 em");
	CHECK(cjk > 1.7 * latin, "a CJK glyph about twice a Latin letter");
	CHECK_CLOSE(fig_text_width("e\xcc\x81", 10), 6.2, 1e-12, 1,
	    "a combining accent adds nothing");
}

static void
fit(void)
{
	char t[128];

	snprintf(t, sizeof t, "short");
	CHECK(fig_fit_text(t, sizeof t, 1000, 10) == 0 && strcmp(t, "short")
	    == 0, "a title that fits is kept");
	snprintf(t, sizeof t, "runs/campaign-2026-spring/pass0017/ch1 "
	    "72.0 km/h");
	CHECK(fig_fit_text(t, sizeof t, 150, 10) == 1 &&
	    fig_text_width(t, 10) <= 150 && strstr(t, "...") != NULL &&
	    strncmp(t, "runs", 4) == 0 && strcmp(t + strlen(t) - 1, "h") == 0,
	    "a long title shortened in its middle: '%s'", t);
}

static void
legend(void)
{
	fig_model *m = fig_new(1000, 650);
	fig_panel *p = fig_add_panel(m);
	double x[2] = { 0, 1 }, y[2] = { 0, 1 };
	char name[32];
	int i;

	fig_axis_set(m, &p->x, "x", 0, 1, 0);
	fig_axis_set(m, &p->y, "y", 0, 1, 0);
	for (i = 0; i < 20; i++) {
		snprintf(name, sizeof name, "run%02d", i);
		fig_add_curve(m, p, x, y, 2, FIG_RGB(0, 0, 0), FIG_SOLID, name);
	}
	/* The same text twice is one entry. */
	fig_add_curve(m, p, x, y, 2, FIG_RGB(0, 0, 0), FIG_SOLID, "run03");
	CHECK(fig_layout(m) == 0, "layout");
	CHECK(p->nentry == 20, "20 entries, a repeated text once (%zu)",
	    p->nentry);
	CHECK(p->nlegend == FIG_LEGEND_MAX - 1 && p->legend_more == 20 -
	    (FIG_LEGEND_MAX - 1) && strcmp(p->legend[0].text, "run00") == 0,
	    "20 entries: the first %d and +%d more (%zu, +%zu)",
	    FIG_LEGEND_MAX - 1, 20 - (FIG_LEGEND_MAX - 1), p->nlegend,
	    p->legend_more);
	CHECK(p->lx0 >= p->left + p->w && p->lx1 <= 1000 && p->ly0 >= p->top &&
	    p->ly1 <= p->top + p->h, "the legend right of the box, in the "
	    "picture (%.0f-%.0f of 1000)", p->lx0, p->lx1);
	fig_free(m);
	m = fig_new(1000, 650);
	p = fig_add_panel(m);
	for (i = 0; i < FIG_LEGEND_MAX; i++) {
		snprintf(name, sizeof name, "run%02d", i);
		fig_add_curve(m, p, x, y, 2, FIG_RGB(0, 0, 0), FIG_SOLID, name);
	}
	fig_layout(m);
	CHECK(p->nlegend == FIG_LEGEND_MAX && p->legend_more == 0,
	    "exactly %d entries: all, no +N more", FIG_LEGEND_MAX);
	fig_free(m);
}

/* --- labels --------------------------------------------------------- */

/* Independent of fig_labels.c: does the segment a-b meet the box (sampled
 * finely, the box grown by nothing)? */
static int
seg_hits(double ax, double ay, double bx, double by, double x0, double y0,
    double x1, double y1)
{
	int k;

	for (k = 0; k <= 400; k++) {
		double t = k / 400.0, x = ax + t * (bx - ax), y = ay + t *
		    (by - ay);

		if (x > x0 + 1e-6 && x < x1 - 1e-6 && y > y0 + 1e-6 &&
		    y < y1 - 1e-6)
			return 1;
	}
	return 0;
}

/* Every placed label against every curve, marker, label and the legend:
 * the number of overlaps found. */
static int
overlaps(const fig_panel *p)
{
	size_t i, j, k;
	int bad = 0;

	for (i = 0; i < p->nlabel; i++) {
		const fig_label *l = &p->label[i];

		if (!l->placed)
			continue;
		if (l->bx0 < p->left || l->bx1 > p->left + p->w ||
		    l->by0 < p->top || l->by1 > p->top + p->h)
			bad++;
		for (j = 0; j < p->ncurve; j++)
			for (k = 1; k < p->curve[j].n; k++)
				bad += seg_hits(fig_px_x(p, p->curve[j].x[k - 1]),
				    fig_px_y(p, p->curve[j].y[k - 1]),
				    fig_px_x(p, p->curve[j].x[k]),
				    fig_px_y(p, p->curve[j].y[k]), l->bx0,
				    l->by0, l->bx1, l->by1);
		for (j = 0; j < p->nmarker; j++) {
			double mx = fig_px_x(p, p->marker[j].x);
			double my = fig_px_y(p, p->marker[j].y);
			double r = p->marker[j].size / 2;

			bad += mx + r > l->bx0 && mx - r < l->bx1 &&
			    my + r > l->by0 && my - r < l->by1;
		}
		for (j = 0; j < p->nlabel; j++)
			bad += j != i && p->label[j].placed &&
			    l->bx0 < p->label[j].bx1 && p->label[j].bx0 <
			    l->bx1 && l->by0 < p->label[j].by1 &&
			    p->label[j].by0 < l->by1;
		bad += p->nlegend > 0 && l->bx0 < p->lx1 && p->lx0 < l->bx1 &&
		    l->by0 < p->ly1 && p->ly0 < l->by1;
	}
	return bad;
}

static void
labels_crowded(void)
{
	fig_model *m = fig_new(1000, 650);
	fig_panel *p = fig_add_panel(m);
	double x[2] = { 10, 30 }, y[2] = { 650, 650 };
	size_t i, placed = 0;

	/* As the speed picture of issue 25: labels of horizontal lines at
	 * their right end, a legend in the corner they would run into. */
	fig_axis_set(m, &p->x, "Speed (km/h)", 10, 30, 0);
	fig_axis_set(m, &p->y, "Frequency (Hz)", 380, 1000, 0);
	for (i = 0; i < 4; i++) {
		char lab[32];

		y[0] = y[1] = 600 + 110.0 * (double)i;
		fig_add_line(m, p, x[0], y[0], x[1], y[1], FIG_RGB(90, 90, 90),
		    FIG_DASHED, i == 0 ? "predicted" : NULL);
		snprintf(lab, sizeof lab, "n=%zu 2.50 m", i + 2);
		fig_add_label(m, p, 28, y[0], lab, FIG_RGB(90, 90, 90));
	}
	for (i = 0; i < 30; i++)
		fig_add_marker(m, p, 10 + 20 * (double)i / 29, 600 + 11.0 *
		    (double)(i % 30) * 1.2, FIG_CIRCLE, FIG_PEAK_RGB, NULL,
		    "peak, explained");
	fig_add_curve(m, p, x, (double[]){ 400, 990 }, 2, FIG_RGB(0, 160, 0),
	    FIG_DASHED, "fixed wavelength");
	CHECK(fig_layout(m) == 0, "crowded: layout");
	for (i = 0; i < p->nlabel; i++)
		placed += p->label[i].placed;
	CHECK(overlaps(p) == 0, "crowded: no label over a curve, a line, a "
	    "marker, the legend or a label (%zu of %zu placed)", placed,
	    p->nlabel);
	CHECK(placed == p->nlabel, "crowded: room found for all four");
	fig_free(m);
}

/* Is label i's middle as near another horizontal label's point as its
 * own, in y? */
static int
nearer_other(const fig_panel *p, size_t i)
{
	const fig_label *l = &p->label[i];
	double mid = 0.5 * (l->by0 + l->by1), own = fabs(mid - fig_px_y(p, l->y));
	size_t j;

	for (j = 0; j < p->nlabel; j++)
		if (j != i && p->label[j].rot != 90 &&
		    fabs(fig_px_y(p, p->label[j].y) - fig_px_y(p, l->y)) > 0.5 &&
		    fabs(mid - fig_px_y(p, p->label[j].y)) <= own)
			return 1;
	return 0;
}

static void
labels_random(void)
{
	int t, bad = 0, placed = 0, total = 0, edge = 0, far = 0;
	size_t i;

	srand(25);
	for (t = 0; t < 500; t++) {
		fig_model *m = fig_new(400 + rand() % 800, 300 + rand() % 500);
		fig_panel *p = fig_add_panel(m);
		double cx[40], cy[40];
		int k, nl = 1 + rand() % 12;

		fig_axis_set(m, &p->x, "x", 0, 100, 0);
		fig_axis_set(m, &p->y, "y", 0, 100, 0);
		for (k = 0; k < 40; k++) {
			cx[k] = k * 100.0 / 39;
			cy[k] = 50 + 40 * sin(k * 0.3 + t);
		}
		fig_add_curve(m, p, cx, cy, 40, 0, FIG_SOLID, "curve");
		for (k = 0; k < 10; k++)
			fig_add_marker(m, p, rand() % 100, rand() % 100,
			    FIG_DIAMOND, 0, NULL, "marker");
		for (k = 0; k < nl; k++)
			fig_add_label(m, p, rand() % 100, rand() % 100,
			    k % 2 ? "n=3 2.50 m" : "label", 0);
		if (rand() % 3 == 0)
			fig_last_label(p)->rot = 90;
		fig_layout(m);
		bad += overlaps(p);
		for (i = 0; i < p->nlabel; i++) {
			const fig_label *l = &p->label[i];
			double e = 0.4 * l->size - 1e-9;

			placed += l->placed;
			/* A horizontal label nearer its own point than
			 * any other label's: else it names another. */
			far += l->placed && l->rot != 90 &&
			    nearer_other(p, i);
			/* Clear of the frame by 0.4 em, not touching it. */
			edge += l->placed && (l->bx0 < p->left + e ||
			    l->bx1 > p->left + p->w - e || l->by0 < p->top + e ||
			    l->by1 > p->top + p->h - e);
		}
		total += nl;
		fig_free(m);
	}
	CHECK(bad == 0, "500 random panels: no overlap (%d found)", bad);
	CHECK(edge == 0, "every placed label 0.4 em inside the plot box (%d "
	    "not)", edge);
	CHECK(placed > total / 2, "and most labels placed (%d of %d)", placed,
	    total);
	CHECK(far == 0, "every placed horizontal label nearer its own point "
	    "than another's (%d not)", far);
}

/* Count of the occurrences of needle in hay. */
static int
count(const char *hay, const char *needle)
{
	int n = 0;

	for (; (hay = strstr(hay, needle)) != NULL; hay++)
		n++;
	return n;
}

/* fig_svg_inline's id prefix: every id and every reference to one carry
 * it, none without; a prefix that would need escaping is refused. */
static void
inline_ids(void)
{
	fig_model *m = fig_new(400, 300);
	fig_panel *p[2];
	char *buf = NULL;
	size_t len = 0;
	FILE *f;
	int k, rc;

	for (k = 0; k < 2; k++) {
		p[k] = fig_add_panel(m);
		fig_axis_set(m, &p[k]->x, "x", 0, 1, 0);
		fig_axis_set(m, &p[k]->y, "y", 0, 1, 0);
	}
	fig_layout(m);
	if ((f = open_memstream(&buf, &len)) == NULL)
		abort();
	rc = fig_svg_inline(m, f, "fig7-");
	fclose(f);
	CHECK(rc == 0 && count(buf, " id=\"") == 2 &&
	    count(buf, " id=\"fig7-box") == 2 &&
	    count(buf, "url(#") == count(buf, "url(#fig7-box") &&
	    count(buf, "url(#") >= 6 && strstr(buf, "<?xml") == NULL,
	    "inline: 2 ids, each and each reference prefixed fig7-");
	free(buf);
	buf = NULL;
	if ((f = open_memstream(&buf, &len)) == NULL)
		abort();
	rc = fig_svg_inline(m, f, "a\"b");
	fclose(f);
	CHECK(rc == -1 && strstr(rail_error(), "id prefix") != NULL &&
	    len == 0, "inline: a prefix with a quote refused, nothing "
	    "written (%s)", rail_error());
	free(buf);
	fig_free(m);
}

int
main(void)
{
	ticks();
	mapping();
	widths();
	fit();
	legend();
	labels_crowded();
	labels_random();
	inline_ids();
	return unit_done();
}
