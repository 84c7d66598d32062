/*
 * The report's picture of every peak's frequency against the train's
 * speed (km/h, as the page and railplot(1) say speeds), a figure model of
 * the one engine (figure.h): each prediction of the campaign's summary as
 * a line through the speeds of the records that predicted it (its
 * frequency at each), the fixed wavelengths of its kind 2 rows as the
 * lines f = V / lambda, and the peaks -- explained, on a fixed wavelength,
 * or unexplained -- each with its tip.  Only finite values set the ranges
 * (a table of nan draws nothing).
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SPEED_STEPS 48	/* points of a fixed-wavelength line */

/* A peak of the picture: row k of record i's matches, at speed v (km/h)
 * and frequency fq, both finite. */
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

/* The ranges: the peaks' speeds and frequencies and the predictions of
 * their records, with a margin.  0 when there is no point. */
static int
speed_ranges(const rail_report *r, double *v0, double *v1, double *f0,
    double *f1)
{
	struct point pt;
	size_t i, k, npts = 0;
	double span;

	*v0 = *f0 = INFINITY;
	*v1 = *f1 = -INFINITY;
	for (memset(&pt, 0, sizeof pt); next_point(r, &pt); npts++) {
		*f0 = fmin(*f0, pt.fq);
		*f1 = fmax(*f1, pt.fq);
		*v0 = fmin(*v0, pt.v);
		*v1 = fmax(*v1, pt.v);
	}
	for (i = 0; i < r->n; i++) {
		const rail_block *p = r->r[i].pred;

		if (r->r[i].matches == NULL || !isfinite(rail_report_meta(
		    r->r[i].matches, "speed_mps")))
			continue;
		for (k = 0; p != NULL && k < rail_block_nrows(p); k++) {
			double fk = rail_report_val(p, "freq_hz", k);

			if (isfinite(fk)) {
				*f0 = fmin(*f0, fk);
				*f1 = fmax(*f1, fk);
			}
		}
	}
	if (npts == 0)
		return 0;
	if (*v1 - *v0 < 10) {
		*v0 -= 5;
		*v1 += 5;
	} else {
		double pad = 0.05 * (*v1 - *v0);

		*v0 -= pad;
		*v1 += pad;
	}
	span = *f1 - *f0 > 1 ? *f1 - *f0 : 100;
	*f0 -= 0.05 * span;
	*f1 += 0.05 * span;
	return 1;
}

/* Summary row k of kind 2 as the line f = V / lambda over the picture's
 * speeds, V in m/s. */
static void
wavelength_line(fig_model *m, fig_panel *p, const rail_block *s, size_t k,
    double *xs, double *ys)
{
	double lam = rail_report_val(s, "wavelength_mean_m", k);
	size_t a;

	if (!(lam > 0))
		return;
	for (a = 0; a <= SPEED_STEPS; a++) {
		xs[a] = p->x.lo + (p->x.hi - p->x.lo) * (double)a / SPEED_STEPS;
		ys[a] = xs[a] / 3.6 / lam;
		if (!(ys[a] >= p->y.lo && ys[a] <= p->y.hi))
			ys[a] = NAN;
	}
	fig_add_curve(m, p, xs, ys, SPEED_STEPS + 1, C_WL, FIG_DASHED,
	    "fixed wavelength");
	fig_desc_add(m, "fixed wavelength %.4g m: f = V / %.4g m; ", lam, lam);
}

/* The frequency of summary row k (kind, spacing sp, mean ph) at the speed
 * of each record that predicted it, in xs (km/h), ys, by speed; their
 * number, or -1 when out of memory. */
static long
track_points(const rail_report *r, int kind, double sp, double ph,
    double *xs, double *ys)
{
	size_t i, j, n = 0, np, a, b;
	double tmp;

	for (i = 0; i < r->n; i++) {
		double v = rail_report_meta(r->r[i].matches, "speed_mps") * 3.6;
		size_t best = (size_t)-1;
		rail_prediction *p;

		if (r->r[i].matches == NULL || !isfinite(v))
			continue;
		if (rail_report_predictions(&r->r[i], &p, NULL, &np) < 0)
			return -1;
		for (j = 0; j < np; j++)
			if (rail_report_same_track(&p[j], kind, sp, ph) &&
			    (best == (size_t)-1 || fabs(p[j].freq_hz - ph) <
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
	return (long)n;
}

/* Summary row k of kind 0 or 3 as its line, labelled near its right end
 * when seen. */
static int
prediction_line(fig_model *m, fig_panel *p, const rail_report *r, size_t k,
    double *xs, double *ys)
{
	const rail_block *s = r->summary;
	int kind = rail_report_int(rail_report_val(s, "kind", k));
	int seen = rail_report_val(s, "n_observed", k) > 0;
	double sp = rail_report_val(s, "spacing_m", k);
	double ph = rail_report_val(s, "pred_hz", k), sum;
	long n = track_points(r, kind, sp, ph, xs, ys), a;
	char lab[64];

	if (n < 0)
		return -1;
	if (n > 0 && xs[n - 1] == xs[0]) {
		/* One speed: the frequency over the whole range (it hardly
		 * moves with speed). */
		for (a = 0, sum = 0; a < n; a++)
			sum += ys[a];
		ys[0] = ys[1] = sum / (double)n;
		xs[0] = p->x.lo;
		xs[1] = p->x.hi;
		n = 2;
	}
	rail_report_pred_text(lab, sizeof lab, kind, rail_report_int(rail_report_val(s,
	    "order", k)), sp);
	fig_add_curve(m, p, xs, ys, (size_t)n, seen ? C_PRED : C_FAINT,
	    seen ? FIG_DASHED : FIG_DOTTED, seen ? "predicted" :
	    "predicted, no peak");
	fig_desc_add(m, "predicted: %.1f Hz, %s; ", ph, lab);
	/* Its label over the middle of its last stretch, clear of the
	 * peaks at the stretch's ends. */
	if (n > 1 && seen)
		fig_add_label(m, p, (xs[n - 2] + xs[n - 1]) / 2,
		    (ys[n - 2] + ys[n - 1]) / 2, lab, C_LABEL);
	else if (n > 0 && seen)
		fig_add_label(m, p, xs[0], ys[0], lab, C_LABEL);
	return 0;
}

/* The peaks as markers: explained dots, fixed-wavelength dots, diamonds
 * for the unexplained. */
static void
speed_points(fig_model *m, fig_panel *p, const rail_report *r)
{
	static const enum fig_mark shape[] = { FIG_CIRCLE, FIG_CIRCLE,
	    FIG_DIAMOND };
	struct point pt;

	for (memset(&pt, 0, sizeof pt); next_point(r, &pt); ) {
		char tip[256], why[48];
		int kind = rail_report_peak_kind(r, &r->r[pt.i], pt.k, why,
		    sizeof why);

		snprintf(tip, sizeof tip, "%s: %.1f Hz at %.1f km/h%s",
		    r->r[pt.i].name, pt.fq, pt.v, why);
		fig_add_marker(m, p, pt.v, pt.fq, shape[kind],
		    rail_report_peak_rgb[kind], tip,
		    rail_report_peak_legend[kind]);
	}
}

int
rail_report_fig_speed(const rail_report *r, fig_model **out)
{
	const rail_block *s = r->summary;
	double v0, v1, f0, f1, *xs = NULL, *ys = NULL;
	size_t k, ns = rail_block_nrows(s);
	fig_model *m = NULL;
	fig_panel *p;
	const char *title = "Peak frequency against speed";
	int rc = -1;

	*out = NULL;
	if (!speed_ranges(r, &v0, &v1, &f0, &f1))
		return 0;
	if ((xs = rail_calloc(r->n + SPEED_STEPS + 2, sizeof *xs)) == NULL ||
	    (ys = rail_calloc(r->n + SPEED_STEPS + 2, sizeof *ys)) == NULL ||
	    (m = fig_new(RAIL_REPORT_PIC_W, RAIL_REPORT_PIC_H)) == NULL ||
	    (p = fig_add_panel(m)) == NULL)
		goto out;
	m->title = fig_strdup(m, title);
	fig_panel_title(m, p, title);
	fig_axis_set(m, &p->x, "Speed (km/h)", v0, v1, 0);
	fig_axis_set(m, &p->y, "Frequency (Hz)", f0, f1, 0);
	for (k = 0; k < ns; k++) {
		int kind = rail_report_int(rail_report_val(s, "kind", k));

		if (kind == 2)
			wavelength_line(m, p, s, k, xs, ys);
		else if ((kind == RAIL_PRED_INTERFERENCE ||
		    kind == RAIL_PRED_PINNED_PINNED) &&
		    prediction_line(m, p, r, k, xs, ys) < 0)
			goto out;
	}
	speed_points(m, p, r);
	rc = rail_report_fig_layout(m);
out:
	free(xs);
	free(ys);
	if (rc < 0) {
		fig_free(m);
		return rail_fail("out of memory");
	}
	*out = m;
	return 0;
}
