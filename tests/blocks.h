/*
 * Hand-made inputs shared by the C unit tests of matching and reporting
 * (tests/match/test_match.c, tests/report/test_report.c): a prediction, a
 * peaks table, a cell of a table.
 */
#ifndef RAIL_TEST_BLOCKS_H
#define RAIL_TEST_BLOCKS_H

#include "match.h"
#include "stream.h"

/* An interference prediction of order n at f Hz for spacing L m, with
 * |eta_r| = eta (amplification 1 / (1 - eta)). */
static inline rail_prediction
P(int order, double f, double L, double eta)
{
	rail_prediction p;

	p.order = order;
	p.freq_hz = f;
	p.spacing_m = L;
	p.eta_r_mag = eta;
	p.amplification = 1 / (1 - eta);
	p.kind = RAIL_PRED_INTERFERENCE;
	return p;
}

/* A peaks table of record, 5 Hz bins, peaks at f[0..n) with prominences
 * prom (NULL: 6, 7, 8, ... dB). */
static inline rail_block *
peaks_table(const char *record, const double *f, const double *prom,
    size_t n)
{
	rail_block *b = rail_block_new("peaks", record);
	size_t i;

	rail_block_set(b, "df_hz", "5");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "prominence_db", "dB");
	for (i = 0; i < n; i++) {
		double row[2] = { f[i], prom ? prom[i] : 6 + (double)i };

		rail_block_append_row(b, row);
	}
	return b;
}

/* Column name of b at row i; -12345 when b has no such column. */
static inline double
cell(const rail_block *b, const char *name, size_t i)
{
	long j = rail_block_find_column(b, name);

	return j < 0 ? -12345 : rail_block_value(b, i, (size_t)j);
}

#endif
