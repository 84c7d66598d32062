/*
 * Inside the report: its records and campaign summary, shared by the text
 * (report.c) and the HTML (report_html.c) writers.  Not installed.
 */
#ifndef RAIL_REPORT_INT_H
#define RAIL_REPORT_INT_H

#include "figure.h"
#include "match.h"
#include "report.h"

struct rrec {
	char *name;
	rail_block *psd, *peaks, *matches, *pred;
};

struct rail_report {
	struct rrec *r;
	size_t n;
	int sorted;
	rail_block *summary;	/* computed by rail_report_prepare */
	rail_block *fit;	/* railfit's fit block, or NULL */
	double wheel_d;		/* a stored summary's wheel_diameter_m, or 0 */
	rail_tolerance tol;	/* the campaign's (rail_report_prepare) */
	struct rail_blockset *seen;	/* the blocks added (blockset.h) */
	size_t nconflicts;	/* two different blocks of one name */
	const char *psd_unit;	/* the campaign pictures' (report_html.c) */
	char *psd_note;		/* the records they leave out, or NULL */
};

/*
 * Sort the records and compute the campaign summary of those with matches
 * (rail_campaign over their matches and predictions).  0, or -1 with a
 * message (none has matches).
 */
int rail_report_prepare(rail_report *r);

/* Column name of b, or NULL; its value at row i (nan when absent). */
const double *rail_report_col(const rail_block *b, const char *name);
double rail_report_val(const rail_block *b, const char *name, size_t i);
/* A metadata number, or nan. */
double rail_report_meta(const rail_block *b, const char *key);

/* The distinct predictions of a record (any kind, RAIL_PRED_*), by
 * rail_prediction_cmp: its predictions table, else its matches'
 * prediction_N strings, else the predictions its matches rows name.
 * *out, and *seen (may be NULL: 1 where a peak of the record was paired
 * with the prediction) allocated, free them. */
int rail_report_predictions(const struct rrec *rec, rail_prediction **out,
    int **seen, size_t *n);

/* The explanation of peak i of a matches block, by its pred_kind: "n=3
 * interference of the 2.50 m wheelbase, ...", "pinned-pinned resonance,
 * d = 0.60 m, predicted 1070.1 Hz" or "unexplained". */
void rail_report_peak_explanation(char *buf, size_t size, const rail_block *m,
    size_t i, double half_wheelbase);

/*
 * The explanation of peak i of record q as the campaign gives it: its
 * own (rail_report_peak_explanation) and, when it lies on a fixed
 * wavelength of the summary (V/f within the campaign's tolerance of the
 * row's mean wavelength), "fixed wavelength 0.0500 m, in 16 of 22
 * records" and the polygon order with a wheel diameter; a peak that
 * both an interference prediction and a fixed wavelength explain gets
 * both, the one seen in the larger share of the campaign's records first
 * (the interference on a tie).  *wl: 1 when on a fixed wavelength.
 * After rail_report_prepare.
 */
void rail_report_record_explanation(const rail_report *r,
    const struct rrec *q, size_t i, char *buf, size_t size, int *wl);

/* The peaks of record q on a fixed wavelength of the campaign. */
size_t rail_report_nwavelength(const rail_report *r, const struct rrec *q);

/* What a summary row of kind 0 or 3 is: "2.50 m wheelbase", "pinned-pinned
 * 0.60 m" (the fastener spacing). */
void rail_report_row_name(char *buf, size_t size, const rail_block *s, size_t i,
    double half_wheelbase);

/* The half wheelbase of the campaign's vehicle (the first record's
 * param_b), or nan. */
double rail_report_campaign_b(const rail_report *r);

/* Is peak i of a matches block explained (paired with a prediction)?  The
 * number of its explained peaks. */
int rail_report_explained(const rail_block *m, size_t i);
size_t rail_report_nexplained(const rail_block *m);

/* The records with matches, their peaks and the peaks explained. */
void rail_report_counts(const rail_report *r, size_t *nrec, size_t *npeaks,
    size_t *nexplained);

/* A prominence (dB) as the text and the page show it, to 0.1 dB: "inf"
 * for a peak over a PSD of zero (no finite floor), "-" when unknown
 * (nan), so that a record's line and the campaign agree.  buf. */
char *rail_report_db(char *buf, size_t size, double v);

/* The unit a fitted parameter is read in (railmodel(1)'s names): "MN/m²"
 * for s, "GN/m" for kc, ...; *factor the SI value of one of it.  The SI
 * unit (factor 1) for a name without one, "" for a pure number. */
const char *rail_report_param_unit(const char *name, double *factor);

/* A wavelength's standard deviation (m) for reading: "0.8 mm", "< 0.1
 * mm" below 0.05 mm, "0.120 m" from 0.1 m on. */
char *rail_report_length_sd(char *buf, size_t size, double sd_m);

/* A table's integer (order, kind): 0 when it is not a number. */
int rail_report_int(double v);

/* The parameters of the fit block: the names N of its fit_N entries, in
 * order, through *name (NULL when no more); i from 0. */
const char *rail_report_fit_param(const rail_block *fit, size_t *i);

/* The other fit of an ambiguous parameter (railfit's alt_NAME): "or s =
 * ... (95 %: ... to ...): the peaks cannot tell which" in buf; 0 when
 * there is none.  What it assumes (assumes_NAME, sens_NAME_HELD): line k
 * (from 0, at most 3) "assumes rhoA = 60: 1 % more rhoA moves s by +22 %";
 * 0 when no more.  As the text report prints them (names escaped as
 * there); the HTML report shows the same lines. */
int rail_report_fit_alt(const rail_block *fit, const char *name, char *buf,
    size_t size);
int rail_report_fit_assumes(const rail_block *fit, const char *name, size_t k,
    char *buf, size_t size);

/* Fit parameter name's value, its 95 % interval and status (NULL: none). */
void rail_report_fit_entry(const rail_block *fit, const char *name, double *v,
    double *lo, double *hi, const char **status);

/* s %XX-escaped (escape.h's how, and bytes not UTF-8) at buf + len,
 * cut to the room left: the new length. */
size_t rail_report_put_escaped(char *buf, size_t size, size_t len,
    const char *s,
    unsigned how);

/* "12.3 km/h" etc. of a record: source (escaped) and speed, for its
 * heading. */
void rail_report_heading(const struct rrec *rec, char *buf, size_t size);
/* What that heading is made of: source and channel as stored (NULL when
 * absent), the speed in m/s (nan). */
void rail_report_heading_parts(const struct rrec *rec, const char **src,
    const char **ch, double *speed_mps);

/* The name of a spacing: "2.50 m wheelbase" or "3.55 m spacing". */
void rail_report_spacing_name(char *buf, size_t size, double spacing_m,
    double half_wheelbase);

/* --- the pictures (report_fig.c): railplot's figures ------------------ */

/* The size of the report's pictures, px (railplot --width, --height). */
#define RAIL_REPORT_PIC_W 960
#define RAIL_REPORT_PIC_H 380

/*
 * The pictures, laid out, as railplot draws them from the same tables
 * (rail_plot_model): a record's PSD (railplot STORE RECORD); the
 * campaign's PSD (railplot STORE); every peak against speed (railplot -x
 * speed_mps -y freq_hz STORE); the waterfall (railplot --waterfall
 * STORE).  0 with *out NULL when there is nothing to draw, -1 (out of
 * memory) with a message.  The campaign's follow rail_report_campaign_unit.
 */
int rail_report_fig_record(const rail_report *r, const struct rrec *q,
    fig_model **out);
int rail_report_fig_campaign_psd(const rail_report *r, fig_model **out);
int rail_report_fig_speed(const rail_report *r, fig_model **out);
int rail_report_fig_waterfall(const rail_report *r, fig_model **out);

/* The unit of the campaign's pictures: that of most records (on a tie,
 * that of the first in the report's order); r->psd_note names the records
 * left out.  -1 (out of memory) with a message. */
int rail_report_campaign_unit(rail_report *r);

#endif
