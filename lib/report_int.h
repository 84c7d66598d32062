/*
 * Inside the report: its records and campaign summary, shared by the text
 * (report.c) and the HTML (report_html.c) writers.  Not installed.
 */
#ifndef RAIL_REPORT_INT_H
#define RAIL_REPORT_INT_H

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
	rail_block *summary;	/* computed by report_prepare */
};

/*
 * Sort the records and compute the campaign summary of those with matches
 * (rail_campaign over their matches and predictions).  0, or -1 with a
 * message (none has matches).
 */
int report_prepare(rail_report *r);

/* Column name of b, or NULL; its value at row i (nan when absent). */
const double *report_col(const rail_block *b, const char *name);
double report_val(const rail_block *b, const char *name, size_t i);
/* A metadata number, or nan. */
double report_meta(const rail_block *b, const char *key);

/* The predictions of a record: its predictions table, else the distinct
 * predictions its matches rows name.  *out allocated (free it). */
int report_predictions(const struct rrec *rec, rail_prediction **out,
    size_t *n);

/* "12.3 km/h" etc. of a record: source and speed, for its heading. */
void report_heading(const struct rrec *rec, char *buf, size_t size);

/* The name of a spacing: "2.50 m wheelbase" or "3.55 m spacing". */
void report_spacing_name(char *buf, size_t size, double spacing_m,
    double half_wheelbase);

#endif
