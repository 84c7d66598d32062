/*
 * railreport's HTML: one file that a browser shows as it is -- no script,
 * no font, no image or style sheet fetched from anywhere -- with the
 * campaign summary, the campaign pictures (the median PSD with its 10-90 %
 * band, or each curve when there are a handful; peak frequency against
 * speed with the predicted frequencies as lines; a waterfall of the
 * records by speed) and, per record, its PSD with peaks, predictions and
 * confidence band, and its table.  The pictures are figure models
 * (report_fig*.c) drawn inline as SVG by the engine that draws railplot's
 * (lib/plot/figure.h); every name and value from the data goes through
 * rail_xml_escape.
 */
#include "report_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "xml.h"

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
    "svg{display:block;margin:.5em 0;max-width:100%;height:auto}\n";


static void
esc(FILE *f, const char *s)
{
	rail_xml_escape(f, s);
}

/*
 * A picture inline, as the engine writes it without its XML declaration.
 * A page holds many: each one's ids (its clip paths) begin with "fig<n>-"
 * so that no two pictures share one.  Frees m.
 */
static int
picture(FILE *f, fig_model *m, size_t n)
{
	char pre[32];
	int rc;

	if (m == NULL)
		return 0;
	snprintf(pre, sizeof pre, "fig%zu-", n);
	rc = fig_svg_inline(m, f, pre);
	fig_free(m);
	return rc;
}

/* The campaign's pictures, in the order of the page; *n counts them. */
static int
campaign_pictures(FILE *f, const rail_report *r, size_t *n)
{
	fig_model *m;

	if (rail_report_fig_campaign_psd(r, &m) < 0 ||
	    picture(f, m, (*n)++) < 0 ||
	    rail_report_fig_speed(r, &m) < 0 || picture(f, m, (*n)++) < 0 ||
	    rail_report_fig_waterfall(r, &m) < 0 || picture(f, m, (*n)++) < 0)
		return -1;
	return 0;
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
	size_t i, k, npk, nexp, nrec, npic = 0;
	char head[1024];
	fig_model *m;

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
	if (rail_report_campaign_unit(r) < 0)
		return -1;
	if (r->psd_note != NULL) {
		fputs("<p class=\"note\">Note: ", f);
		esc(f, r->psd_note);
		fputs(".</p>\n", f);
	}
	if (campaign_pictures(f, r, &npic) < 0)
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
		if (q->psd != NULL && (rail_report_fig_record(r, q, &m) < 0 ||
		    picture(f, m, npic++) < 0))
			return -1;
		record_table(f, r, q);
		fputs("</section>\n", f);
	}
	fputs("</body>\n</html>\n", f);
	if (ferror(f))
		return rail_fail("write error");
	return 0;
}
