/*
 * The report's pictures are railplot's (lib/plot/plot_model.h): for each,
 * the report gives railplot's figure the blocks railplot would read from
 * the store (copies: the report keeps its own) and the options of the
 * railplot command that draws it, and gets the laid-out figure model that
 * railplot writes, to draw inline.  A record's PSD: railplot STORE
 * RECORD; the campaign's PSD: railplot STORE (the records of the
 * campaign's unit, rail_report_campaign_unit); the peaks against speed:
 * railplot -x speed_mps -y freq_hz STORE; the waterfall: railplot
 * --waterfall STORE; each at RAIL_REPORT_PIC_W x RAIL_REPORT_PIC_H
 * (--width, --height).  What the pictures show is railplot(1)'s.
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_model.h"

#define LEFT_NAMED 4	/* records left out named, then a count */

/* A copy of b; NULL (a message) when out of memory. */
static rail_block *
block_copy(const rail_block *b)
{
	rail_block *c = rail_block_new(rail_block_table(b),
	    rail_block_record(b));
	size_t j, n = rail_block_nrows(b);

	if (c == NULL)
		return NULL;
	rail_block_inherit(c, b);
	for (j = 0; j < rail_block_ncols(b); j++)
		rail_block_add_column(c, rail_block_column_name(b, j),
		    rail_block_column_unit(b, j));
	for (j = 0; j < rail_block_ncols(b) && n > 0; j++)
		rail_block_set_column(c, j, rail_block_column(b, j), n);
	if (rail_block_failed(c)) {
		rail_block_free(c);
		return NULL;
	}
	return c;
}

/* A copy of b into fig (nothing when b is NULL); -1 when out of memory. */
static int
add_copy(rail_figure *fig, const rail_block *b)
{
	rail_block *c;

	if (b == NULL)
		return 0;
	if ((c = block_copy(b)) == NULL)
		return -1;
	return rail_figure_add(fig, c);
}

/* A record's tables as railplot reads them from the store: its psd,
 * peaks, matches and predictions, in that order. */
static int
add_record(rail_figure *fig, const struct rrec *q)
{
	return add_copy(fig, q->psd) < 0 || add_copy(fig, q->peaks) < 0 ||
	    add_copy(fig, q->matches) < 0 || add_copy(fig, q->pred) < 0 ?
	    -1 : 0;
}

/*
 * railplot's figure of fig with options o (the report's size), into *out;
 * fig freed.  A figure railplot refuses to draw (a table of nan, peaks
 * without a speed) is no picture (0, *out NULL); -1 when out of memory.
 */
static int
railplot_figure(rail_figure *fig, rail_plot_opts *o, int failed,
    fig_model **out)
{
	*out = NULL;
	o->width = RAIL_REPORT_PIC_W;
	o->height = RAIL_REPORT_PIC_H;
	if (!failed)
		*out = rail_plot_model(fig, o);
	rail_figure_free(fig);
	if (failed || (*out == NULL && strstr(rail_error(), "out of memory") !=
	    NULL))
		return rail_fail("out of memory");
	return 0;
}

int
rail_report_fig_record(const rail_report *r, const struct rrec *q,
    fig_model **out)
{
	rail_figure *fig = rail_figure_new();
	rail_plot_opts o;

	rail_plot_opts_init(&o);
	if (fig == NULL)
		return rail_fail("out of memory");
	/* With the campaign's summary, as railplot reads it with a named
	 * record: the peaks on its fixed wavelengths drawn as such. */
	return railplot_figure(fig, &o, add_record(fig, q) < 0 ||
	    add_copy(fig, r->summary) < 0, out);
}

/* A record the campaign's pictures draw (of the unit r->psd_unit, once
 * rail_report_campaign_unit has chosen it). */
static int
in_campaign(const rail_report *r, const struct rrec *q)
{
	return q->psd != NULL && q->matches != NULL &&
	    rail_report_col(q->psd, "freq_hz") != NULL &&
	    rail_report_col(q->psd, "psd") != NULL &&
	    (r->psd_unit == NULL || strcmp(rail_plot_psd_unit(q->psd),
	    r->psd_unit) == 0);
}

/* The records left out of the campaign's pictures, named in r->psd_note
 * after its first len bytes. */
static int
left_out_note(rail_report *r, char *note, size_t size, size_t len)
{
	size_t i, nleft = 0;

	for (i = 0; i < r->n; i++) {
		const struct rrec *q = &r->r[i];
		const char *u;

		if (q->psd == NULL || q->matches == NULL || in_campaign(r, q) ||
		    rail_report_col(q->psd, "freq_hz") == NULL ||
		    rail_report_col(q->psd, "psd") == NULL)
			continue;
		u = rail_plot_psd_unit(q->psd);
		if (nleft++ >= LEFT_NAMED || len >= size)
			continue;
		len += (size_t)snprintf(note + len, size - len, "%s ",
		    nleft > 1 ? "," : "");
		if (len < size)
			len = rail_report_put_escaped(note, size, len, q->name,
			    0);
		if (len < size)
			len += (size_t)snprintf(note + len, size - len,
			    " (%s)", *u ? u : "no unit");
	}
	if (nleft == 0)
		return 0;
	if (nleft > LEFT_NAMED && len < size)
		len += (size_t)snprintf(note + len, size - len,
		    " and %zu more", nleft - LEFT_NAMED);
	if (len < size)
		snprintf(note + len, size - len, " (a recording "
		    "processed without its --sensitivity or --scale?); each "
		    "record's own picture shows it in its unit");
	return (r->psd_note = rail_strdup(note)) == NULL ? -1 : 0;
}

int
rail_report_campaign_unit(rail_report *r)
{
	char note[900];
	size_t i, k, best = 0, nbest = 0, cnt, len;

	free(r->psd_note);
	r->psd_note = NULL;
	r->psd_unit = NULL;
	for (i = 0; i < r->n; i++) {
		if (!in_campaign(r, &r->r[i]))
			continue;
		for (k = i, cnt = 0; k < r->n; k++)
			cnt += in_campaign(r, &r->r[k]) && strcmp(
			    rail_plot_psd_unit(r->r[k].psd),
			    rail_plot_psd_unit(r->r[i].psd)) == 0;
		if (cnt > nbest) {
			nbest = cnt;
			best = i;
		}
	}
	if (nbest == 0)
		return 0;
	r->psd_unit = rail_plot_psd_unit(r->r[best].psd);
	len = (size_t)snprintf(note, sizeof note, "the campaign's pictures "
	    "show the %zu records whose PSD is in %s; left out, in another "
	    "unit:", nbest, *r->psd_unit ? r->psd_unit : "no unit");
	return left_out_note(r, note, sizeof note, len);
}

/* The records of the campaign's pictures into fig; their number, or -1
 * when out of memory. */
static long
campaign_records(const rail_report *r, rail_figure *fig)
{
	size_t i;
	long n = 0;

	for (i = 0; i < r->n; i++)
		if (in_campaign(r, &r->r[i])) {
			if (add_record(fig, &r->r[i]) < 0)
				return -1;
			n++;
		}
	return n;
}

/* railplot's figure of the campaign's records with options o, when they
 * are at least least. */
static int
campaign_figure(const rail_report *r, rail_plot_opts *o, long least,
    fig_model **out)
{
	rail_figure *fig = rail_figure_new();
	long n;

	*out = NULL;
	if (fig == NULL)
		return rail_fail("out of memory");
	if ((n = campaign_records(r, fig)) >= 0 && n < least) {
		rail_figure_free(fig);
		return 0;
	}
	return railplot_figure(fig, o, n < 0, out);
}

int
rail_report_fig_campaign_psd(const rail_report *r, fig_model **out)
{
	rail_plot_opts o;

	rail_plot_opts_init(&o);
	return campaign_figure(r, &o, 1, out);
}

int
rail_report_fig_waterfall(const rail_report *r, fig_model **out)
{
	rail_plot_opts o;

	rail_plot_opts_init(&o);
	o.waterfall = 1;
	return campaign_figure(r, &o, 2, out);
}

int
rail_report_fig_speed(const rail_report *r, fig_model **out)
{
	static const char *const ycol[] = { "freq_hz" };
	rail_figure *fig = rail_figure_new();
	rail_plot_opts o;
	size_t i, k, npts = 0;
	int failed = 0;

	*out = NULL;
	rail_plot_opts_init(&o);
	o.xcol = "speed_mps";
	o.ycols = ycol;
	o.nycols = 1;
	if (fig == NULL)
		return rail_fail("out of memory");
	/* Every record's tables and the campaign's summary (its fixed
	 * wavelengths), as railplot reads a store for a scatter, or the
	 * streams given (a record of matches without its psd too). */
	for (i = 0; i < r->n; i++) {
		const rail_block *m = r->r[i].matches;

		for (k = 0; m != NULL && isfinite(rail_report_meta(m,
		    "speed_mps")) && k < rail_block_nrows(m); k++)
			npts += isfinite(rail_report_val(m, "freq_hz", k));
		if (m != NULL)
			failed |= add_record(fig, &r->r[i]) < 0;
	}
	failed |= add_copy(fig, r->summary) < 0;
	if (npts == 0 && !failed) {
		rail_figure_free(fig);
		return 0;
	}
	return railplot_figure(fig, &o, failed, out);
}
