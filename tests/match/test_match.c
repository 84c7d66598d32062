/*
 * The pairing rule, the tolerance, the matches block and the campaign
 * summary on hand-made predictions (no model involved).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "match.h"
#include "../blocks.h"
#include "../unit.h"

static void
tolerance(void)
{
	rail_tolerance t = { 0, 0 };
	char buf[64];

	CHECK_CLOSE(rail_tolerance_hz(&t, 5, 100), 10, 1e-15, 1,
	    "default at 100 Hz, df 5: 2 bins");
	CHECK_CLOSE(rail_tolerance_hz(&t, 5, 1000), 30, 1e-15, 1,
	    "default at 1000 Hz, df 5: 3 %%");
	CHECK_CLOSE(rail_tolerance_hz(&t, 0, 600), 18, 1e-15, 1,
	    "default with unknown df: 3 %%");
	rail_tolerance_format(&t, buf, sizeof buf);
	CHECK(strcmp(buf, "max(2 bins, 3%)") == 0, "default described: %s", buf);
	CHECK(rail_tolerance_parse("5Hz", &t) == 0 &&
	    rail_tolerance_hz(&t, 100, 1000) == 5, "5Hz: fixed");
	CHECK(rail_tolerance_parse("0.01kHz", &t) == 0 && t.abs_hz == 10,
	    "0.01kHz: 10 Hz");
	CHECK(rail_tolerance_parse("7", &t) == 0 && t.abs_hz == 7, "7: Hz");
	CHECK(rail_tolerance_parse("2.5%", &t) == 0 &&
	    fabs(rail_tolerance_hz(&t, 100, 800) - 20) < 1e-12,
	    "2.5%%: relative, ignores df");
	rail_tolerance_format(&t, buf, sizeof buf);
	CHECK(strcmp(buf, "2.5%") == 0, "2.5%% described: %s", buf);
	CHECK(rail_tolerance_parse("-1", &t) < 0, "negative refused");
	CHECK(rail_tolerance_parse("0%", &t) < 0, "0%% refused");
	CHECK(rail_tolerance_parse("100%", &t) < 0, "100%% refused");
	CHECK(rail_tolerance_parse("abc", &t) < 0, "garbage refused");
	CHECK(rail_tolerance_parse("3m", &t) < 0, "wrong unit refused");
	CHECK(rail_tolerance_parse("", &t) < 0, "empty refused");
}

static void
pairing(void)
{
	rail_tolerance t = { 10, 0 };
	rail_prediction pr[5];
	long m[8];

	pr[0] = P(1, 500, 2.5, 0.5);	/* amplification 2 */
	pr[1] = P(2, 506, 13.2, 0.2);	/* 1.25 */
	pr[2] = P(3, 700, 2.5, 0.5);
	pr[3] = P(4, 712, 6.0, 0.8);	/* stronger than pr[2] */
	pr[4] = P(5, 900, 2.5, 0.8);
	{
		const double f[] = { 505, 708, 705, 889.9, 890, 600, NAN, 910 };

		rail_match_pair(f, 8, pr, 5, &t, 1, m);
		CHECK(m[0] == 1, "505 Hz: the nearest, 506, though 500 is stronger "
		    "(SPEC 5)");
		CHECK(m[1] == 3, "708 Hz: the nearer 712");
		CHECK(m[2] == 2, "705 Hz: the nearer 700, though 712 is stronger");
		CHECK(m[3] == -1, "889.9 Hz: just out of reach");
		CHECK(m[4] == 4, "890 Hz: exactly at the tolerance is in reach");
		CHECK(m[5] == -1, "600 Hz: nothing in reach");
		CHECK(m[6] == -1, "nan: unmatched");
		CHECK(m[7] == 4, "910 Hz: above the prediction");
	}
	/* Equal amplification and distance: the lower frequency; equal
	 * distance only: the stronger. */
	{
		rail_prediction q[2] = { P(1, 110, 1, 0.5), P(2, 90, 2, 0.5) };
		const double f[] = { 100 };

		rail_match_pair(f, 1, q, 2, &t, 1, m);
		CHECK(m[0] == 1, "a perfect tie goes to the lower prediction");
		q[0] = P(1, 110, 1, 0.7);
		rail_match_pair(f, 1, q, 2, &t, 1, m);
		CHECK(m[0] == 0, "at equal distance, the stronger amplification");
	}
	/* The default tolerance grows with frequency. */
	{
		rail_tolerance d = { 0, 0 };
		rail_prediction q[2] = { P(1, 100, 1, 0.5), P(2, 1000, 2, 0.5) };
		const double f[] = { 109, 111, 1029, 1031 };

		rail_match_pair(f, 4, q, 2, &d, 5, m);
		CHECK(m[0] == 0 && m[1] == -1 && m[2] == 1 && m[3] == -1,
		    "default: 2 bins (10 Hz) at 100 Hz, 3 %% (30 Hz) at 1 kHz");
	}
	/* No predictions: everything unmatched. */
	{
		const double f[] = { 100, 200 };

		rail_match_pair(f, 2, NULL, 0, &t, 1, m);
		CHECK(m[0] == -1 && m[1] == -1, "no predictions");
	}
}

static rail_block *
peaks_block(const char *record, const double *f, const double *prom,
    size_t n)
{
	rail_block *b = peaks_table(record, f, prom, n);

	rail_block_set(b, "source", "runs/x.wav");
	return b;
}

static void
block(void)
{
	rail_tolerance t = { 10, 0 };
	rail_prediction pr[3] = { P(2, 500, 2.5, 0.5), P(3, 650, 2.5, 0.75),
	    P(4, 950, 2.5, 0.6) };
	const double f[] = { 503, 800, 648 }, pm[] = { 6, 4, 9 };
	rail_block *pk = peaks_block("r1/ch1", f, pm, 3), *b;
	long m[3];

	b = rail_match_block(pk, 20, pr, 3, &t, 5, m);
	CHECK(b != NULL, "matches block built");
	if (b == NULL)
		return;
	CHECK(strcmp(rail_block_table(b), "matches") == 0 &&
	    strcmp(rail_block_record(b), "r1/ch1") == 0, "table and record");
	CHECK(strcmp(rail_block_get(b, "source"), "runs/x.wav") == 0,
	    "metadata inherited");
	CHECK(strcmp(rail_block_get(b, "speed_mps"), "20") == 0 &&
	    strcmp(rail_block_get(b, "tolerance"), "10 Hz") == 0 &&
	    strcmp(rail_block_get(b, "n_predictions"), "3") == 0 &&
	    strcmp(rail_block_get(b, "n_matched"), "2") == 0,
	    "speed, tolerance, counts");
	CHECK(strcmp(rail_block_get(b, "prediction_1"), "freq_hz=500 order=2 "
	    "spacing_m=2.5 eta_r_mag=0.5 amplification=2 observed=1 kind=0") == 0,
	    "prediction_1: %s", rail_block_get(b, "prediction_1"));
	CHECK(strstr(rail_block_get(b, "prediction_3"), "observed=0") != NULL,
	    "prediction_3 expected but not observed");
	CHECK(rail_block_nrows(b) == 3 && m[0] == 0 && m[1] == -1 && m[2] == 1,
	    "one row per peak, in the peaks' order");
	CHECK(cell(b, "pred_hz", 0) == 500 && cell(b, "delta_hz", 0) == 3 &&
	    cell(b, "order", 0) == 2 && cell(b, "spacing_m", 0) == 2.5 &&
	    cell(b, "eta_r_mag", 0) == 0.5 && cell(b, "amplification", 0) == 2 &&
	    cell(b, "prominence_db", 0) == 6,
	    "matched row: prediction, difference, prominence");
	CHECK(isnan(cell(b, "pred_hz", 1)) && isnan(cell(b, "order", 1)) &&
	    isnan(cell(b, "delta_hz", 1)) && cell(b, "freq_hz", 1) == 800 &&
	    cell(b, "prominence_db", 1) == 4, "unmatched row: nan");
	CHECK_CLOSE(cell(b, "wavelength_m", 1), 20.0 / 800, 1e-15, 1,
	    "wavelength V/f");
	CHECK(isnan(cell(b, "level_db", 0)) && isnan(cell(b, "significant", 0)),
	    "columns missing upstream are nan");
	rail_block_free(b);
	rail_block_free(pk);
}

static void
campaign(void)
{
	rail_tolerance t = { 10, 0 };
	rail_prediction pr[2] = { P(3, 650, 2.5, 0.75), P(4, 950, 2.5, 0.6) };
	rail_prediction pr2[2] = { P(3, 660, 2.5, 0.75), P(4, 960, 2.5, 0.6) };
	const double f1[] = { 648, 800, 300 }, p1[] = { 9, 4, 5 };
	const double f2[] = { 652, 806, 803, 955 }, p2[] = { 11, 3, 7, 5 };
	const double f3[] = { 655, 500 }, p3[] = { 10, 6 };
	rail_campaign *c = rail_campaign_new(&t);
	rail_block *pk, *b, *s;
	size_t i;

	pk = peaks_block("r1/ch1", f1, p1, 3);
	b = rail_match_block(pk, 20, pr, 2, &t, 5, NULL);
	rail_block_set(b, "store", "/tmp/s.h5");
	CHECK(rail_campaign_add(c, b, pr, 2, 5) == 0, "record 1 added");
	rail_block_free(pk);
	rail_block_free(b);
	pk = peaks_block("r2/ch1", f2, p2, 4);
	b = rail_match_block(pk, 20, pr, 2, &t, 5, NULL);
	rail_campaign_add(c, b, pr, 2, 5);
	rail_block_free(pk);
	rail_block_free(b);
	/* Another speed: the same (spacing, order), other frequencies. */
	pk = peaks_block("r3/ch1", f3, p3, 2);
	b = rail_match_block(pk, 21, pr2, 2, &t, 5, NULL);
	rail_campaign_add(c, b, pr2, 2, 5);
	rail_block_free(pk);
	rail_block_free(b);
	CHECK(rail_campaign_add(c, pk = peaks_block("x", f3, p3, 2), pr, 2, 5)
	    < 0, "a peaks block is not a matches block");
	rail_block_free(pk);

	s = rail_campaign_summary(c);
	CHECK(s != NULL && strcmp(rail_block_table(s), "summary") == 0 &&
	    strcmp(rail_block_record(s), "campaign") == 0,
	    "summary block, record campaign");
	if (s == NULL)
		return;
	CHECK(strcmp(rail_block_get(s, "n_records"), "3") == 0 &&
	    strcmp(rail_block_get(s, "n_unexplained"), "1") == 0 &&
	    strcmp(rail_block_get(s, "store"), "/tmp/s.h5") == 0,
	    "n_records 3, one recurring unexplained cluster, store carried");
	CHECK(rail_block_nrows(s) == 3, "2 predictions + 1 cluster: %zu rows",
	    rail_block_nrows(s));
	/* Row 0: n=3 at 650/650/660 Hz, matched in all three records. */
	CHECK(cell(s, "kind", 0) == 0 && cell(s, "order", 0) == 3 &&
	    cell(s, "spacing_m", 0) == 2.5 && cell(s, "n_records", 0) == 3 &&
	    cell(s, "n_observed", 0) == 3, "n=3: predicted 3 times, seen 3");
	CHECK_CLOSE(cell(s, "pred_hz", 0), (650 + 650 + 660) / 3.0, 1e-14, 1,
	    "n=3: mean predicted frequency");
	CHECK_CLOSE(cell(s, "freq_mean_hz", 0), (648 + 652 + 655) / 3.0, 1e-14,
	    1, "n=3: mean measured frequency");
	{
		double m = (648 + 652 + 655) / 3.0, v;

		v = ((648 - m) * (648 - m) + (652 - m) * (652 - m) +
		    (655 - m) * (655 - m)) / 2;
		CHECK_CLOSE(cell(s, "freq_std_hz", 0), sqrt(v), 1e-12, 1,
		    "n=3: sample std of the frequency");
	}
	CHECK_CLOSE(cell(s, "prominence_mean_db", 0), 10, 1e-14, 1,
	    "n=3: mean prominence");
	CHECK_CLOSE(cell(s, "prominence_std_db", 0), 1, 1e-14, 1,
	    "n=3: prominence std");
	/* Row 1: n=4, observed once (955 Hz in record 2). */
	CHECK(cell(s, "order", 1) == 4 && cell(s, "n_observed", 1) == 1 &&
	    cell(s, "freq_mean_hz", 1) == 955 && isnan(cell(s, "freq_std_hz", 1)),
	    "n=4: seen once, std nan");
	/* Row 2: 800 (r1) and 803/806 (r2, the more prominent 803 counts). */
	CHECK(cell(s, "kind", 2) == 1 && isnan(cell(s, "order", 2)) &&
	    isnan(cell(s, "pred_hz", 2)) && cell(s, "n_observed", 2) == 2 &&
	    cell(s, "n_records", 2) == 3, "cluster at 800 Hz in 2 of 3 records");
	CHECK_CLOSE(cell(s, "freq_mean_hz", 2), (800 + 803) / 2.0, 1e-14, 1,
	    "cluster mean: one peak per record, the most prominent");
	CHECK_CLOSE(cell(s, "prominence_mean_db", 2), (4 + 7) / 2.0, 1e-14, 1,
	    "cluster prominence");
	for (i = 0; i < rail_block_nrows(s); i++)
		CHECK(cell(s, "freq_mean_hz", i) != 300 &&
		    cell(s, "freq_mean_hz", i) != 500,
		    "row %zu: peaks seen in one record only are not listed", i);
	rail_block_free(s);
	rail_campaign_free(c);
}

/* The exponent of f ~ V^p and its verdict, on hand-made cases whose
 * answers are worked out here. */
static void
speed(void)
{
	const double V[5] = { 10, 12, 15, 20, 25 };
	double f[5], df[5], sxx = 0, m = 0;
	rail_speed_fit fit;
	size_t i;

	for (i = 0; i < 5; i++)
		m += log(V[i]) / 5;
	for (i = 0; i < 5; i++)
		sxx += (log(V[i]) - m) * (log(V[i]) - m);
	/* A fixed wavelength, exactly: p = 1, the interval from the bin
	 * floor alone, t(3) sqrt(max (df/f)^2 / 12 / Sxx). */
	for (i = 0; i < 5; i++) {
		f[i] = V[i] / 0.025;
		df[i] = 5;
	}
	rail_speed_slope(V, f, df, 5, &fit);
	CHECK_CLOSE(fit.slope, 1, 1e-12, 1, "f = V/lambda: slope 1 (%.15g)",
	    fit.slope);
	CHECK_CLOSE(fit.halfwidth, 3.182 * sqrt(pow(5 / 400.0, 2) / 12 / sxx),
	    1e-12, 1, "interval from the bin floor: %.6g", fit.halfwidth);
	CHECK(fit.n == 5 && fit.vmin == 10 && fit.vmax == 25,
	    "n and speed range");
	CHECK(rail_speed_verdict(&fit, 0, 0.003) == RAIL_SPEED_FIXED_WAVELENGTH,
	    "verdict: fixed wavelength");
	/* A fixed frequency, a little drift of the model's size. */
	for (i = 0; i < 5; i++)
		f[i] = 800 * pow(V[i], 0.002);
	rail_speed_slope(V, f, df, 5, &fit);
	CHECK_CLOSE(fit.slope, 0.002, 1e-9, 1, "f ~ V^0.002: slope 0.002");
	CHECK(rail_speed_verdict(&fit, 0, 0.003) == RAIL_SPEED_FIXED_FREQUENCY,
	    "verdict: fixed frequency");
	/* Neither: f ~ sqrt(V), tightly. */
	for (i = 0; i < 5; i++)
		f[i] = 200 * sqrt(V[i]);
	rail_speed_slope(V, f, NULL, 5, &fit);
	CHECK(rail_speed_verdict(&fit, 0, 0.003) == RAIL_SPEED_NEITHER &&
	    fabs(fit.slope - 0.5) < 1e-12, "f ~ V^0.5: neither");
	/* A scatter that allows both: cannot tell. */
	f[0] = 500, f[1] = 900, f[2] = 400, f[3] = 1000, f[4] = 700;
	rail_speed_slope(V, f, NULL, 5, &fit);
	CHECK(rail_speed_verdict(&fit, 0, 0.003) == RAIL_SPEED_CANNOT_TELL &&
	    fit.halfwidth > 1, "wild scatter: cannot tell (+-%.3g)",
	    fit.halfwidth);
	/* Too few records, too narrow a range: no fit. */
	rail_speed_slope(V, f, NULL, 2, &fit);
	CHECK(isnan(fit.slope) && rail_speed_verdict(&fit, 0, 0) ==
	    RAIL_SPEED_CANNOT_TELL, "two records: cannot tell");
	{
		const double W[3] = { 20, 21, 23.9 };

		rail_speed_slope(W, f, NULL, 3, &fit);
		CHECK(isnan(fit.slope), "20 to 23.9 m/s (< 1.2:1): no fit");
	}
	CHECK(rail_t975(1) == 12.706 && rail_t975(30) == 2.042 &&
	    fabs(rail_t975(1000) - 1.962) < 1e-3 && isinf(rail_t975(0)),
	    "t quantiles");
}

int
main(void)
{
	tolerance();
	pairing();
	block();
	campaign();
	speed();
	return unit_done();
}
