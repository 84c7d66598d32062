/*
 * The psd block built by the library (rail_psd_block): the metadata of
 * rail-stream(5)'s psd table from the options and the accumulator, with
 * values known here (boxcar windows: ENBW fs/nperseg, 2 nseg degrees of
 * freedom without overlap), the psd unit as the square of the samples'
 * (per Hz for a density), the optional keys only when given, and refusals
 * with a message.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "psdblock.h"
#include "psdkeys.h"
#include "rail.h"
#include "unit.h"

#define NPERSEG 64
#define NSEG 8

static const char *
get(const rail_block *b, const char *key)
{
	const char *v = rail_block_get(b, key);

	return v != NULL ? v : "(none)";
}

static double
num(const rail_block *b, const char *key)
{
	double v;

	return rail_block_get_double(b, key, &v) == 0 ? v : NAN;
}

int
main(void)
{
	rail_welch_opts wo;
	rail_psd_opts po;
	rail_welch *w;
	rail_block *b;
	double x[NPERSEG * NSEG], freq[NPERSEG / 2 + 1], psd[NPERSEG / 2 + 1];
	double lo[NPERSEG / 2 + 1], hi[NPERSEG / 2 + 1];
	size_t i, nb;

	for (i = 0; i < NPERSEG * NSEG; i++)
		x[i] = sin(0.3 * (double)i) + 0.01 * (double)(i % 7);
	rail_welch_opts_init(&wo);
	wo.nperseg = NPERSEG;
	wo.noverlap = 0;
	wo.nfft = NPERSEG;
	wo.window_name = "boxcar";
	if ((w = rail_welch_new(&wo)) == NULL ||
	    rail_welch_feed(w, x, NPERSEG * NSEG) < 0 ||
	    rail_welch_result(w, 1000, freq, psd) < 0 ||
	    rail_welch_interval(w, 0.9, psd, lo, hi) < 0) {
		printf("Bail out! %s\n", rail_error());
		return 1;
	}
	nb = rail_welch_nbins(w);

	rail_psd_opts_init(&po);
	CHECK(po.channel == 1 && strcmp(po.unit, "1") == 0 && po.scale == 1 &&
	    po.confidence == 0.95 && po.store == NULL && po.passage == NULL,
	    "rail_psd_opts_init: channel 1, unit 1, scale 1, confidence 0.95");
	po.source = "-";
	po.channel = 2;
	po.fs_hz = 1000;
	po.n_samples = NPERSEG * NSEG;
	po.start_s = 0.5;
	po.end_s = 0.5 + NPERSEG * NSEG / 1000.0;
	po.unit = "m s-2";
	po.scale = 9.80665;
	po.confidence = 0.9;
	b = rail_psd_block("r/ch2", &po, &wo, w, freq, psd, lo, hi, nb);
	if (b == NULL) {
		printf("Bail out! %s\n", rail_error());
		return 1;
	}
	CHECK(strcmp(rail_block_table(b), "psd") == 0 &&
	    strcmp(rail_block_record(b), "r/ch2") == 0, "table psd, record");
	CHECK(strcmp(get(b, "source"), "-") == 0 &&
	    rail_block_get(b, "source_path") == NULL,
	    "stdin: source -, no source_path");
	CHECK(strcmp(get(b, "channel"), "2") == 0 &&
	    num(b, "fs_hz") == 1000 && strcmp(get(b, "n_samples"), "512") == 0 &&
	    num(b, "start_s") == 0.5 && num(b, "end_s") == 1.012,
	    "channel, rate, samples, span");
	CHECK(strcmp(get(b, "unit"), "m s-2") == 0 &&
	    num(b, "scale") == 9.80665 && strcmp(get(b, "window"), "boxcar") == 0,
	    "unit, scale, window");
	CHECK(strcmp(get(b, "nperseg"), "64") == 0 &&
	    strcmp(get(b, "noverlap"), "0") == 0 &&
	    strcmp(get(b, "nfft"), "64") == 0 &&
	    strcmp(get(b, "detrend"), "constant") == 0 &&
	    strcmp(get(b, "scaling"), "density") == 0 &&
	    strcmp(get(b, "average"), "mean") == 0,
	    "Welch parameters (scipy's defaults)");
	CHECK(strcmp(get(b, "n_segments"), "8") == 0, "8 segments");
	CHECK_CLOSE(num(b, "enbw_hz"), 1000.0 / NPERSEG, 1e-12, 0,
	    "boxcar ENBW = fs / nperseg");
	CHECK_CLOSE(num(b, "dof"), 2.0 * NSEG, 1e-12, 0,
	    "boxcar, no overlap: 2 nseg degrees of freedom");
	CHECK(num(b, "confidence") == 0.9, "confidence");
	CHECK(rail_block_get(b, "store") == NULL &&
	    rail_block_get(b, "passage") == NULL &&
	    rail_block_get(b, "channel_name") == NULL &&
	    rail_block_get(b, "source_sha256") == NULL &&
	    rail_block_nmeta(b) == 19, "no optional key unless given (%zu keys)",
	    rail_block_nmeta(b));
	CHECK(rail_block_ncols(b) == 4 &&
	    strcmp(rail_block_column_name(b, 0), "freq_hz") == 0 &&
	    strcmp(rail_block_column_unit(b, 0), "Hz") == 0 &&
	    strcmp(rail_block_column_name(b, 3), "psd_hi") == 0,
	    "columns freq_hz psd psd_lo psd_hi");
	CHECK(strcmp(rail_block_column_unit(b, 1), "m2 s-4 Hz-1") == 0 &&
	    strcmp(rail_block_column_unit(b, 2), "m2 s-4 Hz-1") == 0,
	    "density of m s-2: m2 s-4 Hz-1 (got %s)",
	    rail_block_column_unit(b, 1));
	CHECK(rail_block_nrows(b) == nb && rail_block_value(b, 5, 0) == freq[5] &&
	    rail_block_value(b, 5, 1) == psd[5] &&
	    rail_block_value(b, 5, 2) == lo[5] &&
	    rail_block_value(b, 5, 3) == hi[5], "rows are the estimate's");
	rail_block_free(b);

	/* The optional keys, a unitless spectrum, a named file. */
	po.source = "/";
	po.unit = "1";
	po.passage = "p2";
	po.store = "/data/s.h5";
	po.channel_name = "AI 1";
	wo.scaling = RAIL_SCALING_SPECTRUM;
	b = rail_psd_block("r/p2/ch2", &po, &wo, w, freq, psd, lo, hi, nb);
	CHECK(b != NULL && strcmp(get(b, "passage"), "p2") == 0 &&
	    strcmp(get(b, "store"), "/data/s.h5") == 0 &&
	    strcmp(get(b, "channel_name"), "AI 1") == 0 &&
	    strcmp(get(b, "source_path"), "/") == 0 &&
	    strcmp(get(b, "scaling"), "spectrum") == 0,
	    "passage, store, channel name, source_path of a named source");
	CHECK(b != NULL && strcmp(rail_block_column_unit(b, 1), "1") == 0,
	    "spectrum of unitless samples: 1");
	rail_block_free(b);

	/* Every key: the block's are the list's (psdkeys.h), in its order,
	 * but for railwelch's own speed_mps at its end. */
	po.source_sha256 = "0123";
	po.channel_unit = "V";
	po.time_origin = "2024-05-14T08:00:00";
	b = rail_psd_block("r/p2/ch2", &po, &wo, w, freq, psd, lo, hi, nb);
	for (i = 0; b != NULL && rail_psd_keys[i].key != NULL &&
	    strcmp(rail_psd_keys[i].key, "speed_mps") != 0 &&
	    i < rail_block_nmeta(b) && strcmp(rail_block_meta_key(b, i),
	    rail_psd_keys[i].key) == 0; i++)
		;
	CHECK(b != NULL && i == rail_block_nmeta(b) &&
	    strcmp(rail_psd_keys[i].key, "speed_mps") == 0 &&
	    rail_psd_keys[i + 1].key == NULL, "the block's keys are "
	    "rail_psd_keys, in order, but for speed_mps (%zu alike; the "
	    "block's next: %s)", i, b != NULL && i < rail_block_nmeta(b) ?
	    rail_block_meta_key(b, i) : "none");
	rail_block_free(b);
	po.source_sha256 = po.channel_unit = po.time_origin = NULL;
	wo.scaling = RAIL_SCALING_DENSITY;
	b = rail_psd_block("r", &po, &wo, w, freq, psd, lo, hi, nb);
	CHECK(b != NULL && strcmp(rail_block_column_unit(b, 1), "Hz-1") == 0,
	    "density of unitless samples: Hz-1");
	rail_block_free(b);

	/* Refusals. */
	wo.window_name = NULL;
	b = rail_psd_block("r", &po, &wo, w, freq, psd, lo, hi, nb);
	CHECK(b == NULL && strstr(rail_error(), "window") != NULL,
	    "no window name: NULL with a message (%s)", rail_error());
	wo.window_name = "boxcar";
	po.source = NULL;
	b = rail_psd_block("r", &po, &wo, w, freq, psd, lo, hi, nb);
	CHECK(b == NULL && strstr(rail_error(), "source") != NULL,
	    "no source: NULL with a message");
	po.source = "-";
	po.unit = "m s-2 garbage!";
	b = rail_psd_block("r", &po, &wo, w, freq, psd, lo, hi, nb);
	CHECK(b == NULL && rail_error()[0] != '\0',
	    "a unit that is not one: NULL with a message (%s)", rail_error());
	rail_welch_free(w);
	return unit_done();
}
