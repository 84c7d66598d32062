/*
 * The campaign as an engineer reads it (railreport): for each record each
 * measured peak and what explains it, then the campaign summary -- as text
 * for a terminal, or as one self-contained HTML file with pictures.
 */
#ifndef RAIL_REPORT_H
#define RAIL_REPORT_H

#include <stdio.h>

#include "stream.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rail_report rail_report;

rail_report *rail_report_new(void);
void rail_report_free(rail_report *r);

/*
 * Add a block; the report takes it over (and frees it).  The psd, peaks,
 * matches and predictions tables of a record make one record of the
 * report; a fit table (railfit) is the campaign's fit (a later one replaces
 * it); of a summary table only its wheel_diameter_m is kept: the summary is
 * computed from the records given, so that a selection of records has its
 * own.  Other tables are ignored.  A block given again (the same table of
 * the same record, the same numbers and source: rail_blockset_add) is
 * dropped and 1 returned; another block of a record's table already given
 * is refused (-1 with a message naming both sources, and counted by
 * rail_report_nconflicts: the report of such an input is not to be
 * written), as is a peaks or matches block with two rows of one freq_hz.
 */
int rail_report_add(rail_report *r, rail_block *b);

/* The blocks refused by rail_report_add as another of a name given. */
size_t rail_report_nconflicts(const rail_report *r);

/* Records with a matches table (the ones reported), and all records. */
size_t rail_report_nmatched(const rail_report *r);
size_t rail_report_nrecords(const rail_report *r);

/*
 * The order of record names in the report: like strcmp, except that runs
 * of digits compare as numbers (pass2 before pass10).
 */
int rail_report_namecmp(const char *a, const char *b);

/*
 * The explanation of a peak paired with a prediction, as the report words
 * it: "n=3 interference of the 2.50 m wheelbase, predicted 656.0 Hz, x5.8"
 * (the wheelbase when the spacing is twice the vehicle's b, within 1 mm;
 * else "the L m spacing").  half_wheelbase: b (m), or nan when unknown.
 */
void rail_report_explain(char *buf, size_t size, int order, double spacing_m,
    double half_wheelbase, double pred_hz, double amplification);

/*
 * The explanation of a peak paired with a pinned-pinned prediction:
 * "pinned-pinned resonance, d = 0.60 m, predicted 1070.1 Hz" (d the
 * fastener spacing).
 */
void rail_report_explain_pinned(char *buf, size_t size, double span_m,
    double pred_hz);

/*
 * The report as text: lines of at most RAIL_REPORT_COLUMNS columns (a
 * longer record name is broken over lines), numbers rounded for reading,
 * records in rail_report_namecmp order.  -1 with a message when no record
 * has a matches table, or on a write error.
 */
#define RAIL_REPORT_COLUMNS 100
int rail_report_text(rail_report *r, FILE *out);

/*
 * The report as one HTML file: no script, no external resource; the
 * pictures are inline SVG with their text as <text>; every name is
 * escaped.  title: the page's title (NULL: "railreport").
 */
int rail_report_html(rail_report *r, FILE *out, const char *title);

/*
 * After rail_report_html: the records its campaign pictures left out, as
 * their PSDs are in another unit than most records' (one axis cannot show
 * two units), named with their units; NULL when none was.
 */
const char *rail_report_psd_note(const rail_report *r);

#ifdef __cplusplus
}
#endif

#endif
