/*
 * The report's small rules on hand-made tables: the record order, the
 * wording of an explanation, the predictions table of a matches block and
 * the summary a report computes (no model, no files).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "match.h"
#include "report.h"
#include "../blocks.h"
#include "../unit.h"

static void
order(void)
{
	static const char *const sorted[] = {
		"a/ch1", "pass2/ch1", "pass02/ch2", "pass10/ch1", "pass10/ch10",
		"pass100", "x9y", "x10y",
	};
	size_t i, j, n = sizeof sorted / sizeof sorted[0];
	int ok = 1;

	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			int c = rail_report_namecmp(sorted[i], sorted[j]);

			if ((i < j && c >= 0) || (i > j && c <= 0) ||
			    (i == j && c != 0)) {
				ok = 0;
				printf("# %s vs %s: %d\n", sorted[i], sorted[j], c);
			}
		}
	CHECK(ok, "names: runs of digits compare as numbers, a total order");
	CHECK(rail_report_namecmp("r01", "r1") != 0 &&
	    rail_report_namecmp("r01", "r1") == -rail_report_namecmp("r1",
	    "r01"), "r01 and r1 differ, antisymmetric");
}

static void
explain(void)
{
	char buf[160];

	rail_report_explain(buf, sizeof buf, 3, 2.5, 1.25, 656.0312, 5.826);
	CHECK(strcmp(buf, "n=3 interference of the 2.50 m wheelbase, predicted "
	    "656.0 Hz, x5.8") == 0, "wheelbase: %s", buf);
	rail_report_explain(buf, sizeof buf, 4, 3.55, 1.25, 597.92, 3.94);
	CHECK(strcmp(buf, "n=4 interference of the 3.55 m spacing, predicted "
	    "597.9 Hz, x3.9") == 0, "another spacing: %s", buf);
	rail_report_explain(buf, sizeof buf, 4, 2.5, NAN, 966, 3.36);
	CHECK(strstr(buf, "2.50 m spacing") != NULL,
	    "no vehicle b known: a spacing: %s", buf);
}

static rail_block *
peaks(const char *rec, const double *f, size_t n, double speed)
{
	rail_block *b = peaks_table(rec, f, NULL, n);

	rail_block_set_double(b, "speed_mps", speed);
	rail_block_set(b, "param_b", "1.25");
	return b;
}

static void
predictions(void)
{
	rail_tolerance t = { 10, 0 };
	rail_prediction pr[3] = { P(2, 500, 2.5, 0.5), P(3, 650, 2.5, 0.75),
	    P(5, 820, 3.55, 0.6) };
	const double f[] = { 503, 700 };
	rail_block *pk = peaks("r/ch1", f, 2, 20), *m, *p;

	m = rail_match_block(pk, 20, pr, 3, &t, 5, NULL);
	p = m ? rail_predictions_block(m, pr, 3) : NULL;
	CHECK(p != NULL && strcmp(rail_block_table(p), "predictions") == 0 &&
	    strcmp(rail_block_record(p), "r/ch1") == 0 &&
	    rail_block_nrows(p) == 3 && rail_block_ncols(p) == 7,
	    "predictions: one row per prediction, seven columns");
	if (p != NULL) {
		CHECK(cell(p, "observed", 0) == 1 && cell(p, "observed", 1) == 0 &&
		    cell(p, "observed", 2) == 0,
		    "observed: the 503 Hz peak took the 500 Hz prediction only");
		CHECK(cell(p, "kind", 0) == RAIL_PRED_INTERFERENCE &&
		    strcmp(rail_block_get(p, "kind_0"), "interference") == 0 &&
		    cell(p, "freq_hz", 2) == 820 && cell(p, "order", 2) == 5 &&
		    cell(p, "spacing_m", 2) == 3.55 &&
		    cell(p, "amplification", 1) == 4 &&
		    cell(p, "eta_r_mag", 1) == 0.75,
		    "kind, frequency, order, spacing, |eta_r|, amplification");
		CHECK(rail_block_get(p, "prediction_1") == NULL &&
		    rail_block_get(p, "n_matched") == NULL &&
		    strcmp(rail_block_get(p, "n_predictions"), "3") == 0 &&
		    strcmp(rail_block_get(p, "df_hz"), "5") == 0,
		    "metadata: the matches' but the prediction_N strings");
	}
	rail_block_free(p);
	rail_block_free(m);
	rail_block_free(pk);
}

/* A report of two records, the summary of it and of one alone. */
static void
report(void)
{
	rail_tolerance t = { 10, 0 };
	rail_prediction pr[2] = { P(3, 650, 2.5, 0.75), P(4, 950, 2.5, 0.6) };
	const double f1[] = { 520, 652 }, f2[] = { 523, 648, 951 };
	rail_report *r = rail_report_new();
	rail_block *pk, *m;
	char *buf = NULL;
	size_t len = 0;
	FILE *out;
	int i;

	for (i = 0; i < 2; i++) {
		pk = i ? peaks("pass10/ch1", f2, 3, 20) :
		    peaks("pass9/ch1", f1, 2, 25);
		m = rail_match_block(pk, i ? 20 : 25, pr, 2, &t, 5, NULL);
		rail_report_add(r, rail_predictions_block(m, pr, 2));
		rail_report_add(r, m);
		rail_report_add(r, pk);
	}
	CHECK(rail_report_nmatched(r) == 2 && rail_report_nrecords(r) == 2,
	    "two records, both matched");
	out = open_memstream(&buf, &len);
	CHECK(rail_report_text(r, out) == 0, "text written");
	fclose(out);
	CHECK(buf != NULL && strstr(buf, "pass9/ch1") != NULL &&
	    strstr(buf, "pass10/ch1") != NULL && strstr(buf, "pass9/ch1") <
	    strstr(buf, "pass10/ch1"), "pass9 before pass10");
	CHECK(buf != NULL && strstr(buf, "Campaign: 2 records, 5 peaks, 3 "
	    "explained") != NULL, "summary counts");
	CHECK(buf != NULL && strstr(buf, "  650.0 Hz  n=3  2.50 m wheelbase "
	    "      2 of 2    650.0 Hz, sd 2.8 Hz; 7.0 dB") != NULL,
	    "the 650 Hz prediction: 2 of 2, mean (652 + 648) / 2, sd sqrt(8), "
	    "prominence 7 (the second peak of each record)");
	CHECK(buf != NULL && strstr(buf, "  950.0 Hz  n=4  2.50 m wheelbase "
	    "      1 of 2    951.0 Hz; 8.0 dB") != NULL,
	    "the 950 Hz prediction: 1 of 2, no sd of one value");
	CHECK(buf != NULL && strstr(buf, "  521.5 Hz, sd 2.1 Hz in 2 of 2 "
	    "records, prominence 6.0 dB") != NULL,
	    "520 and 523 Hz: one recurring unexplained peak");
	free(buf);
	rail_report_free(r);
	/* No matches: an error, not an empty report. */
	r = rail_report_new();
	rail_report_add(r, peaks("x", f1, 2, 20));
	out = open_memstream(&buf, &len);
	CHECK(rail_report_text(r, out) < 0 && strstr(rail_error(),
	    "no matches") != NULL, "no matches table: -1 and a message");
	fclose(out);
	free(buf);
	rail_report_free(r);
}

int
main(void)
{
	order();
	explain();
	predictions();
	report();
	return unit_done();
}
