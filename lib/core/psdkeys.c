/*
 * The keys of a psd block (psdkeys.h).  tests/welch/test_psdblock.c
 * checks the list against the block lib/signal/psdblock.c makes.
 */
#include "psdkeys.h"

#include <string.h>

#define A RAIL_KEY_AUTO
#define T RAIL_KEY_TEXT
#define N RAIL_KEY_NUMBER

const rail_psd_key rail_psd_keys[] = {
	/* The recording and its calibration. */
	{ "source", T, 1 }, { "source_path", T, 2 }, { "channel", A, 4 },
	{ "fs_hz", N, 5 }, { "n_samples", A, 6 }, { "start_s", N, 7 },
	{ "end_s", N, 8 }, { "unit", T, 0 }, { "scale", N, 0 },
	{ "window", T, 0 },
	/* The Welch parameters and the statistics of the estimate. */
	{ "nperseg", A, 0 }, { "noverlap", A, 0 }, { "nfft", A, 0 },
	{ "detrend", T, 0 }, { "scaling", T, 0 }, { "average", T, 0 },
	{ "n_segments", A, 0 }, { "enbw_hz", N, 0 }, { "dof", N, 0 },
	{ "confidence", N, 0 },
	/* What is known of the source beyond its samples, when known. */
	{ "source_sha256", T, 3 }, { "passage", A, 0 },
	{ "channel_name", A, 0 }, { "channel_unit", A, 0 },
	{ "time_origin", A, 0 }, { "store", A, 0 },
	/* railwelch's, from --meta or a meta-file's speed. */
	{ "speed_mps", N, 9 },
	{ NULL, A, 0 }
};

const rail_psd_key *
rail_psd_key_find(const char *key)
{
	size_t i;

	for (i = 0; rail_psd_keys[i].key != NULL; i++)
		if (strcmp(rail_psd_keys[i].key, key) == 0)
			return &rail_psd_keys[i];
	return NULL;
}

const char *
rail_psd_record_key(size_t i)
{
	size_t k;

	for (k = 0; rail_psd_keys[k].key != NULL; k++)
		if (rail_psd_keys[k].record == (int)i + 1)
			return rail_psd_keys[k].key;
	return NULL;
}
