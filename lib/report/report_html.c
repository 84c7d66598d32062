/*
 * railreport's HTML: one file that a browser shows as it is -- no script,
 * no font, no image or style sheet fetched from anywhere -- with the
 * campaign summary, the campaign pictures (the median PSD with its 10-90 %
 * band, or each curve when there are a handful; peak frequency against
 * speed with the predicted frequencies as lines; a waterfall of the
 * records by speed) and, per record, its PSD with peaks, predictions and
 * confidence band, and its table.  Pictures are inline SVG (svg.c); every
 * name and value from the data goes through rail_svg_escape.
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "quantile.h"
#include "svg.h"

#define HANDFUL 5	/* up to this many curves are drawn one by one */
#define PIC_W 960
#define PIC_H 380
#define LEG_W 200	/* the legend's column, right of the box */

static const char style[] =
    "body{font-family:sans-serif;margin:1.5em auto;max-width:1000px;"
    "color:#222;padding:0 1em}\n"
    "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}\n"
    "table{border-collapse:collapse;margin:.6em 0}\n"
    "th,td{padding:2px 10px;border-bottom:1px solid #e4e4e4;"
    "text-align:right}\n"
    "th{background:#f3f3f3}td.t,th.t{text-align:left}\n"
    "tr.un td{color:#b03000}\n"
    "tr.alt td,tr.assumes td{color:#555;padding-left:2em}\n"
    "section.record{margin-top:1.4em}\n"
    "svg{display:block;margin:.5em 0;max-width:100%;height:auto}\n"
    "svg .bg{fill:#fff}svg .grid{stroke:#e6e6e6}\n"
    "svg .frame{fill:none;stroke:#444}\n"
    "svg text{font-family:sans-serif;font-size:12px;fill:#222}\n"
    "svg .title{font-size:14px;font-weight:bold}\n"
    "svg .plab{font-size:11px;fill:#444}\n"
    "svg .band{fill:#fff4cc}svg .conf{fill:#c8d6eb}\n"
    "svg .q{fill:#c8d6eb}\n"
    "svg .psd{fill:none;stroke:#1f77b4;stroke-width:1.3}\n"
    "svg .median{fill:none;stroke:#1f3f8f;stroke-width:1.6}\n"
    "svg .pred{stroke:#555;stroke-dasharray:6 4;fill:none}\n"
    "svg .faint{stroke:#bbb;stroke-dasharray:2 3;fill:none}\n"
    "svg .wl{stroke:#2ca02c;stroke-dasharray:8 3 2 3;fill:none}\n"
    "svg .peak{fill:#cc0066;stroke:none}\n"
    "svg .wlpk{fill:#2ca02c;stroke:none}\n"
    "svg .unexp{fill:none;stroke:#e05000;stroke-width:2}\n"
    "svg .unexpl{stroke:#e05000;stroke-dasharray:2 3;fill:none}\n"
    "svg .c0{fill:none;stroke:#1f77b4}svg .c1{fill:none;stroke:#ff7f0e}\n"
    "svg .c2{fill:none;stroke:#2ca02c}svg .c3{fill:none;stroke:#9467bd}\n"
    "svg .c4{fill:none;stroke:#8c564b}\n";

/* Points of a fixed-wavelength line over the speed range. */
#define SPEED_STEPS 48

static void
esc(FILE *f, const char *s)
{
	rail_svg_escape(f, s);
}

static double
db(double v)
{
	return v > 0 ? 10 * log10(v) : NAN;
}

/* The upper x of a PSD picture: 1.5 times the top of the band the peaks
 * were searched in, else the highest frequency. */
static double
x_top(const struct rrec *q, double fmax)
{
	double hi = rail_report_meta(q->peaks ? q->peaks : q->matches,
	    "band_hi_hz");

	return hi > 0 && 1.5 * hi < fmax ? 1.5 * hi : fmax;
}

static void
band_of(const struct rrec *q, double *lo, double *hi)
{
	const rail_block *b = q->peaks ? q->peaks : q->matches;

	*lo = rail_report_meta(b, "band_lo_hz");
	*hi = rail_report_meta(b, "band_hi_hz");
	if (!(*hi > *lo)) {
		*lo = 400;
		*hi = 1000;
	}
}

struct plab {
	double f;
	char text[48];
	int seen;
	int row;	/* the label's row (0, 1), -1 unlabelled */
	int bottom;	/* the label at the box's bottom, not its top */
};

/* A label's length in px (11 px sans-serif: ~6.2 px a character). */
static double
label_len(const char *s)
{
	return 4 + 6.2 * (double)strlen(s);
}

/* x of a prediction's line in px from the box's left, w px wide. */
static double
label_px(const struct plab *p, double x0, double x1, double w)
{
	return (p->f - x0) / (x1 - x0) * w;
}

static int
plab_cmp(const void *a, const void *b)
{
	return rail_dbl_cmp(&((const struct plab *)a)->f,
	    &((const struct plab *)b)->f);
}

/*
 * Where each prediction's label goes: written upwards beside its line at
 * the top of the box, in the first of two rows where it meets no other
 * label; one that finds no room (or is unseen, or outside x0..x1) keeps
 * its line and its <title> only (row -1).  Sorts p by frequency.
 */
static void
label_rows(struct plab *p, size_t n, double x0, double x1, double w)
{
	double last[2] = { -1e9, -1e9 };
	size_t i;
	int r;

	qsort(p, n, sizeof *p, plab_cmp);
	for (i = 0; i < n; i++) {
		double px = label_px(&p[i], x0, x1, w);

		p[i].row = -1;
		if (!(p[i].f >= x0 && p[i].f <= x1) || !p[i].seen)
			continue;
		for (r = 0; r < 2; r++)
			if (px - last[r] >= 14)
				break;
		if (r == 2)
			continue;
		last[r] = px;
		p[i].row = r;
	}
}

/* Prediction lines with their labels (label_rows), each once.  Unseen
 * ones are dotted and unlabelled. */
static void
pred_lines(svg_chart *c, struct plab *p, size_t n, int *nlab)
{
	size_t i;

	for (i = 0; i < n; i++) {
		double px = rail_svg_x(c, p[i].f);

		if (!(p[i].f >= c->x0 && p[i].f <= c->x1))
			continue;
		fprintf(c->f, "<g><title>predicted %.1f Hz, %s%s</title>",
		    p[i].f, p[i].text, p[i].seen ? "" : " (no peak)");
		rail_svg_vline(c, p[i].f, NAN, p[i].seen ? "pred" : "faint");
		fputs("</g>\n", c->f);
		if (p[i].row < 0)
			continue;
		if (p[i].bottom)
			rail_svg_text(c, px - 3 + 13 * p[i].row,
			    c->top + c->h - 4, -90, "start", "plab", p[i].text);
		else
			rail_svg_text(c, px - 3 + 13 * p[i].row, c->top + 4,
			    -90, "end", "plab", p[i].text);
		(*nlab)++;
	}
}

/* The highest (hi) or lowest curve value in label p's column: its glyphs
 * left of the line's px - 3 + 13 row. */
static double
label_column(const struct plab *p, double x0, double x1, double w,
    const double *fr, const double *top, const double *top2, size_t n,
    int hi)
{
	double px = label_px(p, x0, x1, w), v = hi ? -INFINITY : INFINITY;
	size_t j;

	for (j = 0; j < n; j++) {
		double xj = (fr[j] - x0) / (x1 - x0) * w;

		if (!(xj >= px - 16 && xj <= px + 13 * p->row + 4))
			continue;
		if (top != NULL && isfinite(top[j]))
			v = hi ? fmax(v, top[j]) : fmin(v, top[j]);
		if (top2 != NULL && isfinite(top2[j]))
			v = hi ? fmax(v, top2[j]) : fmin(v, top2[j]);
	}
	return v;
}

/*
 * The frame of a PSD chart titled title: frequency x0..x1 against dB
 * (ylab), the data's ylo..yhi, and the band of interest of record q
 * shaded; the band's edges in *blo, *bhi.  The y range is the data's with
 * a small margin; each prediction's label (pl, np: placed by label_rows)
 * goes at the top of the box or at its bottom, where the curves in its
 * column (the largest of top, top2 at the n frequencies fr; the lowest of
 * bot) leave it room, and the range grows only when neither end does, by
 * the least that clears it.
 */
static void
psd_frame(svg_chart *c, FILE *f, const struct rrec *q, const char *title,
    const char *ylab, double x0, double x1, double ylo, double yhi,
    const double *fr, const double *top, const double *top2,
    const double *bot, size_t n, struct plab *pl, size_t np, double *blo,
    double *bhi)
{
	double y0, y1;
	size_t i;
	int pass;

	rail_svg_begin(c, f, PIC_W, PIC_H, LEG_W, title);
	if (!isfinite(ylo) || !isfinite(yhi)) {
		ylo = -100;
		yhi = 0;
	}
	if (!(yhi > ylo))
		yhi = ylo + 1;
	y0 = ylo - fmax(1.5, 0.05 * (yhi - ylo));
	y1 = yhi + fmax(1.5, 0.05 * (yhi - ylo));
	/* Thrice: a range grown for one label makes every label longer in
	 * dB. */
	for (pass = 0; pass < 3 && x1 > x0; pass++)
		for (i = 0; i < np; i++) {
			double need, vh, vl, t1, t0;

			if (pl[i].row < 0)
				continue;
			/* The label's length and 8 px, as part of the box. */
			need = (label_len(pl[i].text) + 8) / c->h;
			vh = label_column(&pl[i], x0, x1, c->w, fr, top, top2,
			    n, 1);
			vl = label_column(&pl[i], x0, x1, c->w, fr, bot, NULL,
			    n, 0);
			if (need >= 0.9)
				continue;
			if (!(vh > y1 - need * (y1 - y0))) {
				pl[i].bottom = 0;
				continue;
			}
			if (!(vl < y0 + need * (y1 - y0))) {
				pl[i].bottom = 1;
				continue;
			}
			t1 = (vh - need * y0) / (1 - need) - y1;
			t0 = y0 - (vl - need * y1) / (1 - need);
			pl[i].bottom = t0 < t1;
			if (t0 < t1)
				y0 -= t0;
			else
				y1 += t1;
		}
	rail_svg_axes(c, x0, x1, y0, y1, "Frequency (Hz)", ylab, title);
	band_of(q, blo, bhi);
	rail_svg_xspan(c, fmax(*blo, x0), fmin(*bhi, x1), "band");
}

static void
pred_text(char *buf, size_t size, int kind, int order, double spacing)
{
	if (kind == RAIL_PRED_PINNED_PINNED)
		snprintf(buf, size, "pinned-pinned %.2f m", spacing);
	else
		snprintf(buf, size, "n=%d %.2f m", order, spacing);
}


/* What a peak's marker says: explained by a prediction, on a fixed
 * wavelength of the campaign (its summary's kind 2 rows, as the record's
 * table and the text say), or neither. */
enum { PK_EXPLAINED, PK_WL, PK_UNEXP };
static const char *const peak_cls[] = { "peak", "wlpk", "unexp" };

/* Peak k of record q's matches: its kind, and in why the words its
 * marker's tip ends with ("", ", fixed wavelength 0.0300 m",
 * ", unexplained"). */
static int
peak_kind(const rail_report *r, const struct rrec *q, size_t k, char *why,
    size_t size)
{
	char buf[512];
	int on;

	*why = '\0';
	if (rail_report_explained(q->matches, k))
		return PK_EXPLAINED;
	rail_report_record_explanation(r, q, k, buf, sizeof buf, &on);
	if (on) {
		/* "fixed wavelength 0.0300 m, in 6 of 6 records...": its
		 * first words. */
		snprintf(why, size, ", %.*s", (int)strcspn(buf, ","), buf);
		return PK_WL;
	}
	snprintf(why, size, ", unexplained");
	return PK_UNEXP;
}

/* One record's PSD: band, confidence band, curve, predictions, peaks.
 * -1 (out of memory) with a message. */
static int
record_svg(FILE *f, const rail_report *r, const struct rrec *q)
{
	const rail_block *p = q->psd;
	const double *fr = rail_report_col(p, "freq_hz"),
	    *ps = rail_report_col(p, "psd");
	const double *lo = rail_report_col(p, "psd_lo"),
	    *hi = rail_report_col(p, "psd_hi");
	size_t n = rail_block_nrows(p), i, np = 0;
	double x0 = INFINITY, x1 = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
	double *y = NULL, *yl = NULL, *yh = NULL, blo, bhi, conf;
	rail_prediction *pr = NULL;
	struct plab *pl = NULL;
	svg_chart c;
	char lab[128];
	int leg = 0, nl = 0, rc = -1, *seen = NULL, any_wl = 0;

	if (fr == NULL || ps == NULL)
		return 0;
	for (i = 0; i < n; i++)
		if (isfinite(fr[i])) {
			x0 = fmin(x0, fr[i]);
			x1 = fmax(x1, fr[i]);
		}
	if (!isfinite(x0))
		return 0;
	x1 = x_top(q, x1);
	if ((y = rail_calloc(n + 1, sizeof *y)) == NULL ||
	    (yl = rail_calloc(n + 1, sizeof *yl)) == NULL ||
	    (yh = rail_calloc(n + 1, sizeof *yh)) == NULL)
		goto out;
	for (i = 0; i < n; i++) {
		y[i] = db(ps[i]);
		yl[i] = lo ? db(lo[i]) : NAN;
		yh[i] = hi ? db(hi[i]) : NAN;
		if (!(fr[i] >= x0 && fr[i] <= x1))
			continue;
		if (isfinite(y[i])) {
			ylo = fmin(ylo, y[i]);
			yhi = fmax(yhi, y[i]);
		}
		if (isfinite(yl[i]))
			ylo = fmin(ylo, yl[i]);
		if (isfinite(yh[i]))
			yhi = fmax(yhi, yh[i]);
	}
	snprintf(lab, sizeof lab, "PSD (dB re 1 %s)",
	    rail_block_column_unit(p, (size_t)rail_block_find_column(p,
	    "psd")));
	if (rail_report_predictions(q, &pr, &seen, &np) < 0 ||
	    (np > 0 && (pl = rail_calloc(np, sizeof *pl)) == NULL))
		goto out;
	for (i = 0; i < np; i++) {
		pl[i].f = pr[i].freq_hz;
		pred_text(pl[i].text, sizeof pl[i].text, pr[i].kind,
		    pr[i].order, pr[i].spacing_m);
		pl[i].seen = seen[i];
	}
	label_rows(pl, np, x0, x1, PIC_W - 64 - 16 - LEG_W);
	psd_frame(&c, f, q, q->name, lab, x0, x1, ylo, yhi, fr, y, yh,
	    lo != NULL ? yl : y, n, pl, np, &blo, &bhi);
	if (lo != NULL && hi != NULL)
		rail_svg_band(&c, fr, yl, yh, n, "conf");
	rail_svg_curve(&c, fr, y, n, "psd");
	if (np > 0) {
		int anyseen = 0, anyfaint = 0;

		for (i = 0; i < np; i++) {
			anyseen |= pl[i].seen;
			anyfaint |= !pl[i].seen;
		}
		pred_lines(&c, pl, np, &nl);
		if (anyseen)
			rail_svg_legend(&c, leg++ + 4, "line", "pred",
			    "predicted");
		if (anyfaint)
			rail_svg_legend(&c, leg++ + 4, "line", "faint",
			    "predicted, no peak");
	}
	/* Peaks: magenta when explained, green on a fixed wavelength of the
	 * campaign, orange crosses when neither. */
	if (q->matches != NULL) {
		const rail_block *m = q->matches;
		size_t k, nm = rail_block_nrows(m);

		for (k = 0; k < nm; k++) {
			double fk = rail_report_val(m, "freq_hz", k);
			double lv = rail_report_val(m, "level_db", k);
			char tip[160], why[48];
			int kind = peak_kind(r, q, k, why, sizeof why);

			if (!isfinite(lv) && q->peaks != NULL)
				lv = rail_report_val(q->peaks, "level_db", k);
			snprintf(tip, sizeof tip, "peak %.1f Hz, %.1f dB%s",
			    fk, lv, why);
			any_wl |= kind == PK_WL;
			rail_svg_marker(&c, fk, lv, kind == PK_UNEXP ? "cross" :
			    "tri", peak_cls[kind], tip);
		}
	}
	rail_svg_legend(&c, 0, "line", "psd", "PSD");
	conf = rail_report_meta(p, "confidence");
	if (lo != NULL && hi != NULL) {
		if (conf > 0 && conf < 1)
			snprintf(lab, sizeof lab, "%g %% confidence", 100 * conf);
		else
			snprintf(lab, sizeof lab, "confidence band");
		rail_svg_legend(&c, 1, "band", "conf", lab);
	}
	rail_svg_legend(&c, 2, "tri", "peak", "peak, explained");
	rail_svg_legend(&c, 3, "cross", "unexp", "peak, unexplained");
	if (any_wl)
		rail_svg_legend(&c, 4 + leg++, "tri", "wlpk",
		    "peak, fixed wavelength");
	snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
	rail_svg_legend(&c, 4 + leg, "band", "band", lab);
	rail_svg_end(&c);
	rc = 0;
out:
	free(pl);
	free(pr);
	free(seen);
	free(y);
	free(yl);
	free(yh);
	return rc;
}

/* The unit of a record's PSD, "" when it has none. */
static const char *
psd_unit(const struct rrec *q)
{
	long j = rail_block_find_column(q->psd, "psd");
	const char *u = j >= 0 ? rail_block_column_unit(q->psd, (size_t)j) :
	    NULL;

	return u != NULL ? u : "";
}

/* A record the campaign's pictures draw (of the unit r->psd_unit, once
 * campaign_unit has chosen it). */
static int
in_campaign(const rail_report *r, const struct rrec *q)
{
	return q->psd != NULL && q->matches != NULL &&
	    rail_report_col(q->psd, "freq_hz") != NULL &&
	    rail_report_col(q->psd, "psd") != NULL &&
	    (r->psd_unit == NULL || strcmp(psd_unit(q), r->psd_unit) == 0);
}

#define LEFT_NAMED 4	/* records left out named, then a count */

/*
 * The unit of the campaign's pictures: that of most records (on a tie,
 * that of the first in the report's order).  One axis in dB re 1 unit
 * cannot show two units (a recording processed without --sensitivity, in
 * V2 Hz-1, would sit tens of dB below the rest under their label): the
 * records of other units are left out of them, and r->psd_note names
 * them for the page and the tool.  -1 (out of memory) with a message.
 */
static int
campaign_unit(rail_report *r)
{
	char note[900];
	size_t i, k, best = 0, nbest = 0, cnt, nleft = 0, len;

	free(r->psd_note);
	r->psd_note = NULL;
	r->psd_unit = NULL;
	for (i = 0; i < r->n; i++) {
		if (!in_campaign(r, &r->r[i]))
			continue;
		for (k = i, cnt = 0; k < r->n; k++)
			cnt += in_campaign(r, &r->r[k]) && strcmp(psd_unit(
			    &r->r[k]), psd_unit(&r->r[i])) == 0;
		if (cnt > nbest) {
			nbest = cnt;
			best = i;
		}
	}
	if (nbest == 0)
		return 0;
	r->psd_unit = psd_unit(&r->r[best]);
	len = (size_t)snprintf(note, sizeof note, "the campaign's pictures "
	    "show the %zu records whose PSD is in %s; left out, in another "
	    "unit:", nbest, *r->psd_unit ? r->psd_unit : "no unit");
	for (i = 0; i < r->n; i++) {
		const struct rrec *q = &r->r[i];
		const char *u;

		if (q->psd == NULL || q->matches == NULL || in_campaign(r, q) ||
		    rail_report_col(q->psd, "freq_hz") == NULL ||
		    rail_report_col(q->psd, "psd") == NULL)
			continue;
		u = psd_unit(q);
		if (nleft++ >= LEFT_NAMED || len >= sizeof note)
			continue;
		len += (size_t)snprintf(note + len, sizeof note - len, "%s ",
		    nleft > 1 ? "," : "");
		if (len < sizeof note)
			len = rail_report_put_escaped(note, sizeof note, len,
			    q->name, 0);
		if (len < sizeof note)
			len += (size_t)snprintf(note + len, sizeof note - len,
			    " (%s)", *u ? u : "no unit");
	}
	if (nleft == 0)
		return 0;
	if (nleft > LEFT_NAMED && len < sizeof note)
		len += (size_t)snprintf(note + len, sizeof note - len,
		    " and %zu more", nleft - LEFT_NAMED);
	if (len < sizeof note)
		snprintf(note + len, sizeof note - len, " (a recording "
		    "processed without its --sensitivity or --scale?); each "
		    "record's own picture shows it in its unit");
	return (r->psd_note = rail_strdup(note)) == NULL ? -1 : 0;
}

/* The records with a PSD, each in dB on the first one's frequencies
 * (linear interpolation where another's differ).  *db_out: nrec x nf. */
static int
psd_matrix(const rail_report *r, const struct rrec ***recs, size_t *nrec,
    const double **freq, size_t *nf, double **m)
{
	const struct rrec **v;
	size_t i, j, k, n = 0, nb;
	const double *f0 = NULL;

	*m = NULL;
	*nrec = *nf = 0;
	if ((v = rail_calloc(r->n + 1, sizeof *v)) == NULL)
		return rail_fail("out of memory");
	for (i = 0; i < r->n; i++)
		if (in_campaign(r, &r->r[i]))
			v[n++] = &r->r[i];
	if (n == 0) {
		free(v);
		*recs = NULL;
		return 0;
	}
	f0 = rail_report_col(v[0]->psd, "freq_hz");
	nb = rail_block_nrows(v[0]->psd);
	if ((*m = rail_calloc(n * nb + 1, sizeof **m)) == NULL) {
		free(v);
		return rail_fail("out of memory");
	}
	for (i = 0; i < n; i++) {
		const double *f = rail_report_col(v[i]->psd, "freq_hz");
		const double *p = rail_report_col(v[i]->psd, "psd");
		size_t mi = rail_block_nrows(v[i]->psd);

		for (j = 0, k = 0; j < nb; j++) {
			double val = NAN;

			while (k + 1 < mi && f[k + 1] < f0[j])
				k++;
			if (mi == nb && f[j] == f0[j])
				val = db(p[j]);
			else if (k + 1 < mi && f[k] <= f0[j] &&
			    f[k + 1] >= f0[j] && f[k + 1] > f[k])
				val = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
				    (f0[j] - f[k]) / (f[k + 1] - f[k]);
			(*m)[i * nb + j] = val;
		}
	}
	*recs = v;
	*nrec = n;
	*freq = f0;
	*nf = nb;
	return 0;
}

/* The campaign's predictions as labels: the summary's rows of kind 0
 * and 3.  The number of labels, or -1 (out of memory). */
static long
summary_labels(const rail_report *r, struct plab **out)
{
	const rail_block *s = r->summary;
	size_t i, n = rail_block_nrows(s), k = 0;
	struct plab *p = rail_calloc(n + 1, sizeof *p);

	*out = p;
	if (p == NULL)
		return -1;
	for (i = 0; i < n; i++) {
		int kind = rail_report_int(rail_report_val(s, "kind", i));

		if (kind != RAIL_PRED_INTERFERENCE &&
		    kind != RAIL_PRED_PINNED_PINNED)
			continue;
		p[k].f = rail_report_val(s, "pred_hz", i);
		pred_text(p[k].text, sizeof p[k].text, kind,
		    rail_report_int(rail_report_val(s, "order", i)),
		    rail_report_val(s, "spacing_m",
		    i));
		p[k].seen = rail_report_val(s, "n_observed", i) > 0;
		k++;
	}
	return (long)k;
}

/* The median PSD of the campaign with its 10-90 % band; each curve when
 * there are a handful. */
static int
campaign_psd_svg(FILE *f, const rail_report *r)
{
	const struct rrec **v;
	const double *fr;
	double *m, *med = NULL, *q10 = NULL, *q90 = NULL, *col = NULL;
	double *top = NULL, *bot = NULL;
	double x0, x1, ylo = INFINITY, yhi = -INFINITY, blo, bhi;
	size_t nrec, nf, i, j, k, nl, nleg = 0, maxleg;
	struct plab *pl = NULL;
	svg_chart c;
	char lab[160], ylab[160];
	int nlab = 0, rc = -1;

	if (psd_matrix(r, &v, &nrec, &fr, &nf, &m) < 0)
		return -1;
	if (nrec == 0)
		return 0;
	if ((med = rail_calloc(nf, sizeof *med)) == NULL ||
	    (q10 = rail_calloc(nf, sizeof *q10)) == NULL ||
	    (q90 = rail_calloc(nf, sizeof *q90)) == NULL ||
	    (col = rail_calloc(nrec, sizeof *col)) == NULL ||
	    (top = rail_calloc(nf, sizeof *top)) == NULL ||
	    (bot = rail_calloc(nf, sizeof *bot)) == NULL)
		goto out;
	x0 = fr[0];
	x1 = x_top(v[0], fr[nf - 1]);
	for (j = 0; j < nf; j++) {
		for (i = k = 0; i < nrec; i++)
			if (isfinite(m[i * nf + j]))
				col[k++] = m[i * nf + j];
		qsort(col, k, sizeof *col, rail_dbl_cmp);
		med[j] = rail_quantile(col, k, 0.5);
		q10[j] = rail_quantile(col, k, 0.1);
		q90[j] = rail_quantile(col, k, 0.9);
		top[j] = k == 0 ? NAN : nrec <= HANDFUL ? col[k - 1] : q90[j];
		bot[j] = k == 0 ? NAN : nrec <= HANDFUL ? col[0] : q10[j];
		if (!(fr[j] >= x0 && fr[j] <= x1))
			continue;
		if (nrec <= HANDFUL && k > 0) {
			ylo = fmin(ylo, col[0]);
			yhi = fmax(yhi, col[k - 1]);
		} else if (k > 0) {
			ylo = fmin(ylo, q10[j]);
			yhi = fmax(yhi, q90[j]);
		}
	}
	if (nrec == 1)
		snprintf(lab, sizeof lab, "PSD of the record");
	else if (nrec <= HANDFUL)
		snprintf(lab, sizeof lab, "PSD of the %zu records", nrec);
	else
		snprintf(lab, sizeof lab, "Median PSD of %zu records, 10-90 %% "
		    "band", nrec);
	if ((nlab = (int)summary_labels(r, &pl)) < 0)
		goto out;
	nl = (size_t)nlab;
	nlab = 0;
	label_rows(pl, nl, x0, x1, PIC_W - 64 - 16 - LEG_W);
	snprintf(ylab, sizeof ylab, "PSD (dB re 1 %s)", r->psd_unit != NULL &&
	    *r->psd_unit ? r->psd_unit : "unit2 Hz-1");
	psd_frame(&c, f, v[0], lab, ylab, x0, x1, ylo, yhi, fr, top,
	    NULL, bot, nf, pl, nl, &blo, &bhi);
	/* As many legend rows as fit under the box's top, the rest said. */
	maxleg = (size_t)((c.h - 8) / 18);
	if (nrec <= HANDFUL) {
		for (i = 0; i < nrec; i++) {
			char cls[24];

			snprintf(cls, sizeof cls, "c%zu", i);
			rail_svg_curve(&c, fr, m + i * nf, nf, cls);
			rail_svg_legend(&c, (int)nleg++, "line", cls,
			    v[i]->name);
		}
	} else {
		rail_svg_band(&c, fr, q10, q90, nf, "q");
		rail_svg_curve(&c, fr, med, nf, "median");
		rail_svg_legend(&c, (int)nleg++, "line", "median", "median");
		rail_svg_legend(&c, (int)nleg++, "band", "q",
		    "10-90 % of records");
	}
	pred_lines(&c, pl, nl, &nlab);
	for (i = k = 0; i < nl; i++)
		k += pl[i].seen;
	if (k > 0 && nleg + 1 < maxleg)
		rail_svg_legend(&c, (int)nleg++, "line", "pred", "predicted");
	if (k < nl && nleg + 1 < maxleg)
		rail_svg_legend(&c, (int)nleg++, "line", "faint",
		    "predicted, no peak");
	for (i = 0; i < rail_block_nrows(r->summary); i++) {
		double fu = rail_report_val(r->summary, "freq_mean_hz", i);

		if (rail_report_val(r->summary, "kind", i) != 1)
			continue;
		fprintf(f, "<g><title>recurring unexplained peak %.1f Hz"
		    "</title>", fu);
		rail_svg_vline(&c, fu, NAN, "unexpl");
		fputs("</g>\n", f);
		if (nleg + 1 < maxleg) {
			rail_svg_legend(&c, (int)nleg++, "line", "unexpl",
			    "recurring unexplained");
			maxleg = nleg;	/* once */
		}
	}
	if (nleg + 1 < (size_t)((c.h - 8) / 18)) {
		snprintf(lab, sizeof lab, "band %g-%g Hz", blo, bhi);
		rail_svg_legend(&c, (int)nleg++, "band", "band", lab);
	}
	rail_svg_end(&c);
	rc = 0;
out:
	if (rc < 0)
		rail_fail("out of memory");
	free(pl);
	free(med);
	free(q10);
	free(q90);
	free(col);
	free(top);
	free(bot);
	free(m);
	free(v);
	return rc;
}

/* Peak frequency against speed: every peak, the predictions as lines
 * (interference and pinned-pinned: each record's own frequency), the fixed
 * wavelengths of the summary's kind 2 rows as the lines f = V / lambda.
 * Only finite values set the ranges (a table of nan draws nothing). */
/* A peak of the speed chart: row k of record i's matches, at speed v
 * (km/h) and frequency fq, both finite. */
struct point {
	size_t i, k;
	double v, fq;
	int started;
};

/* The next point after p (all zero: the first); 0 when none is left. */
static int
next_point(const rail_report *r, struct point *p)
{
	if (p->started)
		p->k++;
	p->started = 1;
	for (; p->i < r->n; p->i++, p->k = 0) {
		const rail_block *m = r->r[p->i].matches;

		p->v = rail_report_meta(m, "speed_mps") * 3.6;
		if (m == NULL || !isfinite(p->v))
			continue;
		for (; p->k < rail_block_nrows(m); p->k++)
			if (isfinite(p->fq = rail_report_val(m, "freq_hz",
			    p->k)))
				return 1;
	}
	return 0;
}

/* The speed picture's legend: its entries (predicted, then those of the
 * lines and peaks drawn), counted before the labels are placed so that
 * no label goes over it. */
static size_t
speed_legend_rows(const rail_report *r)
{
	const rail_block *s = r->summary;
	size_t k, rows = 1;
	int has[3] = { 0, 0, 0 }, faint = 0, wl = 0;
	struct point pt;
	char why[48];

	for (k = 0; k < rail_block_nrows(s); k++) {
		int kind = rail_report_int(rail_report_val(s, "kind", k));

		wl |= kind == 2 && rail_report_val(s, "wavelength_mean_m", k) >
		    0;
		faint |= (kind == RAIL_PRED_INTERFERENCE ||
		    kind == RAIL_PRED_PINNED_PINNED) &&
		    !(rail_report_val(s, "n_observed", k) > 0);
	}
	for (memset(&pt, 0, sizeof pt); next_point(r, &pt); )
		has[peak_kind(r, &r->r[pt.i], pt.k, why, sizeof why)] = 1;
	return rows + (size_t)(faint + wl + has[0] + has[1] + has[2]);
}

static int
speed_svg(FILE *f, const rail_report *r)
{
	const rail_block *s = r->summary;
	double v0 = INFINITY, v1 = -INFINITY, f0 = INFINITY, f1 = -INFINITY;
	double *xs = NULL, *ys = NULL, lastlab = -1e9, tmp, y0, y1, legtop;
	size_t i, k, ns = rail_block_nrows(s), npts = 0;
	svg_chart c;
	struct point pt;
	int any_un = 0, any_ex = 0, any_faint = 0, any_wl = 0, leg = 0;
	int any_wlpk = 0;
	int rc = -1;

	for (memset(&pt, 0, sizeof pt); next_point(r, &pt); npts++) {
		f0 = fmin(f0, pt.fq);
		f1 = fmax(f1, pt.fq);
		v0 = fmin(v0, pt.v);
		v1 = fmax(v1, pt.v);
	}
	/* The predictions of the records on the chart. */
	for (i = 0; i < r->n; i++) {
		if (r->r[i].matches == NULL || !isfinite(rail_report_meta(
		    r->r[i].matches, "speed_mps") * 3.6))
			continue;
		for (k = 0; r->r[i].pred && k < rail_block_nrows(r->r[i].pred);
		    k++) {
			double fk = rail_report_val(r->r[i].pred, "freq_hz", k);

			if (!isfinite(fk))
				continue;
			f0 = fmin(f0, fk);
			f1 = fmax(f1, fk);
		}
	}
	if (npts == 0)
		return 0;
	if (v1 - v0 < 10) {
		v0 -= 5;
		v1 += 5;
	} else {
		double pad = 0.05 * (v1 - v0);

		v0 -= pad;
		v1 += pad;
	}
	y0 = f0 - 0.05 * (f1 - f0 > 1 ? f1 - f0 : 100);
	y1 = f1 + 0.05 * (f1 - f0 > 1 ? f1 - f0 : 100);
	if ((xs = rail_calloc(r->n + SPEED_STEPS + 2, sizeof *xs)) == NULL ||
	    (ys = rail_calloc(r->n + SPEED_STEPS + 2, sizeof *ys)) == NULL)
		goto out;
	rail_svg_begin(&c, f, PIC_W, PIC_H, LEG_W,
	    "Peak frequency against speed");
	/* The lines' labels at their right ends; the legend under them,
	 * its top (the first entry's sample 5 px over its text's middle)
	 * where the labels stop. */
	c.leg_bottom = 1;
	legtop = c.top + c.h - 8 - 18 * ((double)speed_legend_rows(r) - 1) -
	    7;
	rail_svg_axes(&c, v0, v1, y0, y1, "Speed (km/h)", "Frequency (Hz)",
	    "Peak frequency against speed");
	/* Each prediction of the summary as a line through the speeds of
	 * the records that predicted it (its frequency at each speed). */
	for (k = 0; k < ns; k++) {
		double sp = rail_report_val(s, "spacing_m", k);
		double ph = rail_report_val(s, "pred_hz", k);
		int kind = rail_report_int(rail_report_val(s, "kind", k)), seen;
		size_t n = 0, a, b;
		char lab[64];

		if (kind == 2) {
			double lam = rail_report_val(s, "wavelength_mean_m", k);

			if (!(lam > 0))
				continue;
			/* f = V / lambda, V in m/s, drawn where it is in
			 * the picture. */
			for (a = 0; a <= SPEED_STEPS; a++) {
				xs[a] = v0 + (v1 - v0) * (double)a / SPEED_STEPS;
				ys[a] = xs[a] / 3.6 / lam;
				if (!(ys[a] >= y0 && ys[a] <= y1))
					ys[a] = NAN;
			}
			fprintf(f, "<g class=\"wavelength\"><title>fixed "
			    "wavelength %.4g m: f = V / %.4g m</title>", lam,
			    lam);
			rail_svg_curve(&c, xs, ys, SPEED_STEPS + 1, "wl");
			fputs("</g>\n", f);
			any_wl = 1;
			continue;
		}
		if (kind != RAIL_PRED_INTERFERENCE &&
		    kind != RAIL_PRED_PINNED_PINNED)
			continue;
		for (i = 0; i < r->n; i++) {
			rail_prediction *p;
			size_t np, j, best = (size_t)-1;
			double v = rail_report_meta(r->r[i].matches,
			    "speed_mps") *
			    3.6;

			if (r->r[i].matches == NULL || !isfinite(v))
				continue;
			if (rail_report_predictions(&r->r[i], &p, NULL,
			    &np) < 0)
				goto out;
			for (j = 0; j < np; j++)
				if (rail_report_same_track(&p[j], kind, sp,
				    ph) && (best == (size_t)-1 ||
				    fabs(p[j].freq_hz - ph) <
				    fabs(p[best].freq_hz - ph)))
					best = j;
			if (best != (size_t)-1) {
				xs[n] = v;
				ys[n++] = p[best].freq_hz;
			}
			free(p);
		}
		/* By speed (insertion sort: few records per speed). */
		for (a = 1; a < n; a++)
			for (b = a; b > 0 && xs[b - 1] > xs[b]; b--) {
				tmp = xs[b];
				xs[b] = xs[b - 1];
				xs[b - 1] = tmp;
				tmp = ys[b];
				ys[b] = ys[b - 1];
				ys[b - 1] = tmp;
			}
		if (n > 0 && xs[n - 1] == xs[0]) {
			/* One speed: the frequency over the whole range
			 * (it hardly moves with speed). */
			for (a = 1, tmp = ys[0]; a < n; a++)
				tmp += ys[a];
			ys[0] = ys[1] = tmp / (double)n;
			xs[0] = v0;
			xs[1] = v1;
			n = 2;
		}
		seen = rail_report_val(s, "n_observed", k) > 0;
		any_faint |= !seen;
		pred_text(lab, sizeof lab, kind,
		    rail_report_int(rail_report_val(s, "order", k)),
		    sp);
		fprintf(f, "<g><title>predicted: %.1f Hz, %s</title>", ph, lab);
		rail_svg_curve(&c, xs, ys, n, seen ? "pred" : "faint");
		fputs("</g>\n", f);
		/* Its baseline 4 px under the line's end, its glyphs 9 px
		 * over that: above the legend, or lifted to just above it. */
		if (n > 0 && seen && (tmp = fmin(rail_svg_y(&c, ys[n - 1]),
		    legtop - 6)) >= c.top && fabs(tmp - lastlab) >= 13) {
			lastlab = tmp;
			rail_svg_text(&c, c.left + c.w + 6, lastlab + 4, 0,
			    "start",
			    "plab", lab);
		}
	}
	for (memset(&pt, 0, sizeof pt); next_point(r, &pt); ) {
		char tip[256], why[48];
		int kind = peak_kind(r, &r->r[pt.i], pt.k, why, sizeof why);

		snprintf(tip, sizeof tip, "%s: %.1f Hz at %.1f km/h%s",
		    r->r[pt.i].name, pt.fq, pt.v, why);
		rail_svg_marker(&c, pt.v, pt.fq, kind == PK_UNEXP ? "cross" :
		    "dot", peak_cls[kind], tip);
		any_ex |= kind == PK_EXPLAINED;
		any_un |= kind == PK_UNEXP;
		any_wlpk |= kind == PK_WL;
	}
	rail_svg_legend(&c, leg++, "line", "pred", "predicted");
	if (any_faint)
		rail_svg_legend(&c, leg++, "line", "faint",
		    "predicted, no peak");
	if (any_wl)
		rail_svg_legend(&c, leg++, "line", "wl", "fixed wavelength");
	if (any_un)
		rail_svg_legend(&c, leg++, "cross", "unexp",
		    "peak, unexplained");
	if (any_wlpk)
		rail_svg_legend(&c, leg++, "dot", "wlpk",
		    "peak, fixed wavelength");
	if (any_ex)
		rail_svg_legend(&c, leg++, "dot", "peak", "peak, explained");
	rail_svg_end(&c);
	rc = 0;
out:
	free(xs);
	free(ys);
	return rc;
}

/* A colour of the viridis-like ramp for t in [0, 1]. */
static void
ramp(double t, char *buf, size_t size)
{
	static const double st[5][3] = { { 68, 1, 84 }, { 59, 82, 139 },
	    { 33, 145, 140 }, { 94, 201, 98 }, { 253, 231, 37 } };
	double u;
	int i;

	t = fmin(fmax(isfinite(t) ? t : 0, 0), 1);
	u = t * 4;
	i = (int)floor(u);
	if (i > 3)
		i = 3;
	u -= i;
	snprintf(buf, size, "#%02x%02x%02x",
	    (int)lround(st[i][0] + u * (st[i + 1][0] - st[i][0])),
	    (int)lround(st[i][1] + u * (st[i + 1][1] - st[i][1])),
	    (int)lround(st[i][2] + u * (st[i + 1][2] - st[i][2])));
}

struct wrow {
	double speed;
	size_t i;
	const char *name;
};

static int
wrow_cmp(const void *a, const void *b)
{
	const struct wrow *x = a, *y = b;

	if (isfinite(x->speed) != isfinite(y->speed))
		return isfinite(x->speed) ? -1 : 1;
	if (x->speed != y->speed && isfinite(x->speed))
		return x->speed < y->speed ? -1 : 1;
	return rail_report_namecmp(x->name, y->name);
}

/* Records x frequency, dB as colour, the records ordered by speed. */
static int
waterfall_svg(FILE *f, const rail_report *r)
{
	const struct rrec **v;
	const double *fr;
	double *m, x0, x1, lo, hi, *all = NULL, rowh, cw;
	size_t nrec, nf, i, j, k, na = 0, ncell, a, b;
	struct wrow *rows = NULL;
	svg_chart c;
	char fill[16], runfill[16] = "", lab[96];
	int rc = -1;

	if (psd_matrix(r, &v, &nrec, &fr, &nf, &m) < 0)
		return -1;
	if (nrec < 2) {
		free(m);
		free(v);
		return 0;
	}
	x0 = fr[0];
	x1 = x_top(v[0], fr[nf - 1]);
	if ((rows = rail_calloc(nrec, sizeof *rows)) == NULL ||
	    (all = rail_calloc(nrec * nf + 1, sizeof *all)) == NULL)
		goto out;
	for (i = 0; i < nrec; i++) {
		rows[i].speed = rail_report_meta(v[i]->matches,
		    "speed_mps") * 3.6;
		rows[i].i = i;
		rows[i].name = v[i]->name;
		for (j = 0; j < nf; j++)
			if (fr[j] >= x0 && fr[j] <= x1 &&
			    isfinite(m[i * nf + j]))
				all[na++] = m[i * nf + j];
	}
	qsort(rows, nrec, sizeof *rows, wrow_cmp);
	qsort(all, na, sizeof *all, rail_dbl_cmp);
	/* The colours span the 2nd to the 99.5th percentile, so that a
	 * few deep notches do not wash out the rest. */
	lo = rail_quantile(all, na, 0.02);
	hi = rail_quantile(all, na, 0.995);
	if (!(hi > lo))
		hi = lo + 1;
	rail_svg_begin(&c, f, PIC_W, PIC_H, LEG_W,
	    "Waterfall: records by speed");
	c.no_yticks = 1;
	rail_svg_axes(&c, x0, x1, 0, (double)nrec, "Frequency (Hz)",
	    "record (by speed)", "Waterfall: records by speed, PSD in dB");
	ncell = (size_t)c.w / 3;
	rowh = c.h / (double)nrec;
	cw = c.w / (double)ncell;
	for (i = 0; i < nrec; i++) {
		const double *row = m + rows[i].i * nf;
		size_t k0 = (size_t)-1;

		for (k = 0; k < ncell; k++) {
			double fa = x0 + (x1 - x0) * (double)k / (double)ncell;
			double fb = x0 + (x1 - x0) * (double)(k + 1) /
			    (double)ncell, s = 0;
			size_t cnt = 0;

			/* The mean dB of the bins in the cell; else the
			 * nearest bin. */
			for (a = 0; a < nf && fr[a] < fa; a++)
				;
			for (b = a; b < nf && fr[b] < fb; b++)
				if (isfinite(row[b])) {
					s += row[b];
					cnt++;
				}
			if (cnt == 0 && a < nf && isfinite(row[a])) {
				s = row[a];
				cnt = 1;
			}
			if (cnt > 0)
				ramp((s / (double)cnt - lo) / (hi - lo), fill,
				    sizeof fill);
			/* One <rect> per run of cells of one colour. */
			if (k0 != (size_t)-1 && (cnt == 0 ||
			    strcmp(fill, runfill) != 0)) {
				rail_svg_rect_px(&c, c.left + cw * (double)k0,
				    c.top + c.h - rowh * (double)(i + 1),
				    cw * (double)(k - k0) + 0.3, rowh + 0.3,
				    runfill);
				k0 = (size_t)-1;
			}
			if (cnt > 0 && k0 == (size_t)-1) {
				k0 = k;
				snprintf(runfill, sizeof runfill, "%s", fill);
			}
		}
		if (k0 != (size_t)-1)
			rail_svg_rect_px(&c, c.left + cw * (double)k0,
			    c.top + c.h - rowh * (double)(i + 1),
			    cw * (double)(ncell - k0) + 0.3, rowh + 0.3, runfill);
	}
	fprintf(f, "<rect class=\"frame\" x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" "
	    "height=\"%.1f\"/>\n", c.left, c.top, c.w, c.h);
	/* Speeds at the right of the rows, as many as fit. */
	for (i = 0; i < nrec; i += (size_t)ceil(14 / rowh)) {
		if (isfinite(rows[i].speed))
			snprintf(lab, sizeof lab, "%.0f km/h", rows[i].speed);
		else
			snprintf(lab, sizeof lab, "no speed");
		rail_svg_text(&c, c.left + c.w + 6, c.top + c.h - rowh *
		    ((double)i + 0.5) + 4, 0, "start", "tick", lab);
	}
	/* The colour scale. */
	for (k = 0; k <= 4; k++) {
		ramp((double)k / 4, fill, sizeof fill);
		rail_svg_rect_px(&c, c.left + c.w + 90,
		    c.top + 8 + 20 * (double)(4 - k),
		    16, 18, fill);
		/* + 0.0: no "-0 dB". */
		snprintf(lab, sizeof lab, "%.0f dB", round(lo + (hi - lo) *
		    (double)k / 4) + 0.0);
		rail_svg_text(&c, c.left + c.w + 112, c.top + 21 + 20 *
		    (double)(4 - k), 0, "start", "tick", lab);
	}
	rail_svg_end(&c);
	rc = 0;
out:
	if (rc < 0)
		rail_fail("out of memory");
	free(rows);
	free(all);
	free(m);
	free(v);
	return rc;
}

/* A number cell, "-" when it is not finite. */
static void
num_cell(FILE *f, const char *fmt, double v)
{
	fputs("<td>", f);
	if (isfinite(v))
		fprintf(f, fmt, v);
	else
		fputc('-', f);
	fputs("</td>", f);
}

/* A prominence cell, as the text shows it (rail_report_db). */
static void
db_cell(FILE *f, double v)
{
	char db[32];

	fprintf(f, "<td>%s</td>", rail_report_db(db, sizeof db, v));
}

/* The summary's rows of kind 2: peaks of a fixed wavelength. */
static void
wavelength_table(FILE *f, const rail_block *s)
{
	size_t i, n = rail_block_nrows(s), k = 0;
	char sd[32];

	for (i = 0; i < n; i++) {
		if (rail_report_val(s, "kind", i) != 2)
			continue;
		if (k++ == 0)
			fputs("<h3>Fixed wavelengths</h3>\n<p>Peaks whose "
			    "frequency follows the speed, f = V / &#955; "
			    "(corrugation, wheel polygons).</p>\n"
			    "<table class=\"wavelengths\"><thead><tr>"
			    "<th>wavelength (m)</th><th>sd</th>"
			    "<th>polygon order</th><th>records</th>"
			    "<th>frequency, mean (Hz)</th>"
			    "<th>prominence (dB)</th></tr></thead>\n<tbody>\n",
			    f);
		fputs("<tr>", f);
		num_cell(f, "%.4f", rail_report_val(s, "wavelength_mean_m", i));
		fputs("<td>", f);
		esc(f, rail_report_length_sd(sd, sizeof sd,
		    rail_report_val(s, "wavelength_std_m", i)));
		fputs("</td>", f);
		num_cell(f, "%.1f", rail_report_val(s, "polygon_order", i));
		fprintf(f, "<td>%.0f of %.0f</td>", rail_report_val(s,
		    "n_observed", i), rail_report_val(s, "n_records", i));
		num_cell(f, "%.1f", rail_report_val(s, "freq_mean_hz", i));
		db_cell(f, rail_report_val(s, "prominence_mean_db",
		    i));
		fputs("</tr>\n", f);
	}
	if (k > 0)
		fputs("</tbody></table>\n", f);
}

/* Under a parameter's row, the lines the text report prints under it:
 * its other fit when ambiguous, the held parameters it depends on most. */
static void
fit_notes(FILE *f, const rail_block *fit, const char *name)
{
	char line[512];
	size_t k;

	if (rail_report_fit_alt(fit, name, line, sizeof line)) {
		fputs("<tr class=\"alt\"><td class=\"t\" colspan=\"6\">", f);
		esc(f, line);
		fputs("</td></tr>\n", f);
	}
	for (k = 0; rail_report_fit_assumes(fit, name, k, line, sizeof line);
	    k++) {
		fputs("<tr class=\"assumes\"><td class=\"t\" colspan=\"6\">",
		    f);
		esc(f, line);
		fputs("</td></tr>\n", f);
	}
}

/* railfit's fit: the parameters with their intervals, the residuals. */
static void
fit_table(FILE *f, const rail_block *fit)
{
	const char *name, *st;
	size_t i = 0;
	double v, lo, hi, k, nout;

	if (fit == NULL)
		return;
	fputs("<h3>Fit</h3>\n<p class=\"fit\">", f);
	nout = rail_report_meta(fit, "n_outliers");
	fprintf(f, "railfit: %.0f peaks used of %.0f paired, %.0f outlier%s; "
	    "residual rms %.2f Hz.</p>\n", rail_report_meta(fit, "n_used"),
	    rail_report_meta(fit, "n_paired"), nout, nout == 1 ? "" : "s",
	    rail_report_meta(fit, "residual_rms_hz"));
	fputs("<table class=\"fit\"><thead><tr><th class=\"t\">parameter</th>"
	    "<th>fitted</th><th>95 % from</th><th>to</th><th class=\"t\">"
	    "unit</th><th class=\"t\">status</th></tr></thead>\n<tbody>\n",
	    f);
	while ((name = rail_report_fit_param(fit, &i)) != NULL) {
		const char *u = rail_report_param_unit(name, &k);

		fputs("<tr><td class=\"t\">", f);
		esc(f, name);
		fputs("</td>", f);
		rail_report_fit_entry(fit, name, &v, &lo, &hi, &st);
		num_cell(f, "%.4g", v / k);
		num_cell(f, "%.4g", lo / k);
		num_cell(f, "%.4g", hi / k);
		fputs("<td class=\"t\">", f);
		esc(f, *u ? u : "-");
		fputs("</td>", f);
		fputs("<td class=\"t\">", f);
		esc(f, st != NULL ? st : "-");
		fputs("</td></tr>\n", f);
		fit_notes(f, fit, name);
	}
	fputs("</tbody></table>\n", f);
}

static void
summary_tables(FILE *f, const rail_report *r)
{
	const rail_block *s = r->summary;
	size_t i, n = rail_block_nrows(s), nun = 0;
	double b = rail_report_campaign_b(r);
	char sp[64];

	fputs("<h2 id=\"summary\">Summary</h2>\n<table class=\"predictions\">"
	    "<thead><tr><th>predicted (Hz)</th><th>n</th><th class=\"t\">"
	    "spacing</th><th>seen</th><th>measured (Hz)</th><th>sd (Hz)</th>"
	    "<th>prominence (dB)</th></tr></thead>\n<tbody>\n", f);
	for (i = 0; i < n; i++) {
		double no = rail_report_val(s, "n_observed", i);
		double kind = rail_report_val(s, "kind", i);

		nun += kind == 1;
		if (kind != RAIL_PRED_INTERFERENCE &&
		    kind != RAIL_PRED_PINNED_PINNED)
			continue;
		rail_report_row_name(sp, sizeof sp, s, i, b);
		fprintf(f, "<tr class=\"kind%d\"><td>%.1f</td><td>%d</td>"
		    "<td class=\"t\">", rail_report_int(kind),
		    rail_report_val(s,
		    "pred_hz", i), rail_report_int(rail_report_val(s, "order",
		    i)));
		esc(f, sp);
		fprintf(f, "</td><td>%.0f of %.0f</td>", no,
		    rail_report_val(s, "n_records", i));
		num_cell(f, "%.1f", no > 0 ? rail_report_val(s, "freq_mean_hz",
		    i) :
		    NAN);
		num_cell(f, "%.1f", rail_report_val(s, "freq_std_hz", i));
		db_cell(f, no > 0 ? rail_report_val(s, "prominence_mean_db", i) :
		    NAN);
		fputs("</tr>\n", f);
	}
	fputs("</tbody></table>\n", f);
	wavelength_table(f, s);
	fputs("<h3>Recurring unexplained peaks</h3>\n", f);
	if (nun == 0)
		fputs("<p>None: no unexplained peak recurs in two records or "
		    "more.</p>\n", f);
	else {
		fputs("<table class=\"unexplained\"><thead><tr>"
		    "<th>frequency (Hz)</th><th>sd (Hz)</th><th>records</th>"
		    "<th>prominence (dB)</th></tr></thead>\n<tbody>\n", f);
		for (i = 0; i < n; i++) {
			if (rail_report_val(s, "kind", i) != 1)
				continue;
			fprintf(f, "<tr class=\"un\"><td>%.1f</td>",
			    rail_report_val(s, "freq_mean_hz", i));
			num_cell(f, "%.1f", rail_report_val(s, "freq_std_hz",
			    i));
			fprintf(f, "<td>%.0f of %.0f</td>",
			    rail_report_val(s, "n_observed", i),
			    rail_report_val(s, "n_records", i));
			db_cell(f, rail_report_val(s, "prominence_mean_db", i));
			fputs("</tr>\n", f);
		}
		fputs("</tbody></table>\n", f);
	}
	fit_table(f, r->fit);
}

static void
record_table(FILE *f, const rail_report *r, const struct rrec *q)
{
	const rail_block *m = q->matches;
	size_t i, n = rail_block_nrows(m);
	char what[512];
	int on;

	if (n == 0) {
		fputs("<p>No peak in the band.</p>\n", f);
		return;
	}
	fputs("<table class=\"peaks\"><thead><tr><th>frequency (Hz)</th>"
	    "<th>prominence (dB)</th><th>significant</th><th class=\"t\">"
	    "explanation</th></tr></thead>\n<tbody>\n", f);
	for (i = 0; i < n; i++) {
		double ph = rail_report_val(m, "pred_hz", i);
		double sg = rail_report_val(m, "significant", i);

		rail_report_record_explanation(r, q, i, what, sizeof what, &on);
		fprintf(f, "<tr%s><td>%.1f</td>", isfinite(ph) || on ? "" :
		    " class=\"un\"", rail_report_val(m, "freq_hz", i));
		db_cell(f, rail_report_val(m, "prominence_db", i));
		fprintf(f, "<td>%s</td><td class=\"t\">", isnan(sg) ? "-" :
		    sg != 0 ? "yes" : "no");
		esc(f, what);
		fputs("</td></tr>\n", f);
	}
	fputs("</tbody></table>\n", f);
}

/* Text from the data in a <bdi>: its own direction, whatever its letters,
 * never that of the page's text around it (HTML, "The bdi element"). */
static void
isolated(FILE *f, const char *s)
{
	fputs("<bdi>", f);
	esc(f, s);
	fputs("</bdi>", f);
}

/* A record's source, channel and speed, as its heading in the text report
 * (rail_report_heading), each name isolated. */
static void
record_meta(FILE *f, const struct rrec *q)
{
	const char *src, *ch, *sep = "";
	char buf[3 * 1024 + 1];
	double v;

	rail_report_heading_parts(q, &src, &ch, &v);
	if (src == NULL && ch == NULL && !isfinite(v))
		return;
	fputs("<p class=\"meta\">", f);
	if (src != NULL) {
		rail_report_put_escaped(buf, sizeof buf, 0, src,
		    RAIL_ESC_PERCENT);
		isolated(f, buf);
		sep = ", ";
	}
	if (ch != NULL) {
		fprintf(f, "%schannel ", sep);
		rail_report_put_escaped(buf, sizeof buf, 0, ch,
		    RAIL_ESC_PERCENT);
		isolated(f, buf);
		sep = ", ";
	}
	if (isfinite(v))
		fprintf(f, "%s%.1f km/h", sep, v * 3.6);
	fputs("</p>\n", f);
}

int
rail_report_html(rail_report *r, FILE *f, const char *title)
{
	size_t i, k, npk, nexp, nrec;
	char head[1024];

	if (rail_report_prepare(r) < 0)
		return -1;
	if (title == NULL)
		title = "railreport";
	rail_report_counts(r, &nrec, &npk, &nexp);
	fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset="
	    "\"utf-8\">\n<meta name=\"generator\" content=\"railreport\">\n"
	    "<title>", f);
	esc(f, title);
	fprintf(f, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<h1>",
	    style);
	isolated(f, title);
	fprintf(f, "</h1>\n<p class=\"counts\">%zu record%s, %zu peak%s, %zu "
	    "explained by the predicted interference frequencies.</p>\n", nrec,
	    nrec == 1 ? "" : "s", npk, npk == 1 ? "" : "s", nexp);
	summary_tables(f, r);
	fputs("<h2 id=\"campaign\">Campaign</h2>\n", f);
	if (campaign_unit(r) < 0)
		return -1;
	if (r->psd_note != NULL) {
		fputs("<p class=\"note\">Note: ", f);
		esc(f, r->psd_note);
		fputs(".</p>\n", f);
	}
	if (campaign_psd_svg(f, r) < 0 || speed_svg(f, r) < 0 ||
	    waterfall_svg(f, r) < 0)
		return -1;
	fputs("<h2 id=\"records\">Records</h2>\n", f);
	for (i = 0, k = 0; i < r->n; i++) {
		const struct rrec *q = &r->r[i];

		if (q->matches == NULL)
			continue;
		fprintf(f, "<section class=\"record\" id=\"record-%zu\">\n<h3>",
		    ++k);
		rail_report_put_escaped(head, sizeof head, 0, q->name, 0);
		isolated(f, head);
		fputs("</h3>\n", f);
		record_meta(f, q);
		if (q->psd != NULL && record_svg(f, r, q) < 0)
			return -1;
		record_table(f, r, q);
		fputs("</section>\n", f);
	}
	fputs("</body>\n</html>\n", f);
	if (ferror(f))
		return rail_fail("write error");
	return 0;
}
