/*
 * The metadata keys the tools write themselves (SPEC §6: keys a user
 * brings never collide with the tools' own).  A key a user brings with
 * --meta or a meta-file's column rides in the same blocks as these, from
 * the psd through the peaks, matches and predictions into the store: one
 * of the same name would be replaced on the way (railmatch's "train", the
 * store's "created") or would break the record ("table_sha256").  So a
 * user's key that is one of these is refused where it enters.
 *
 * The list covers every table that carries a user's keys (psd, peaks,
 * matches, predictions) and the campaign's blocks (summary, fit); not
 * railmodel's tables, which are made from its options alone.
 * tests/welch/welch_ownkeys.py checks it against what the tools write.
 */
#include "stream.h"

#include <string.h>

#include "psdkeys.h"

struct own {
	const char *key, *writer;
};

#define WELCH "railwelch"
#define PEAKS "railpeaks"
#define MATCH "railmatch"
#define FIT "railfit"
#define STORE "the store"

static const struct own exact[] = {
	/* The stream's own lines (rail-stream(5)). */
	{ "table", "the stream" }, { "record", "the stream" },
	{ "columns", "the stream" }, { "units", "the stream" },
	/* railwelch's, the psd's: rail_psd_keys (psdkeys.c). */
	/* railpeaks (lib/signal/peaks.c). */
	{ "band_lo_hz", PEAKS }, { "band_hi_hz", PEAKS },
	{ "min_prominence_db", PEAKS }, { "wlen_hz", PEAKS },
	{ "distance_hz", PEAKS }, { "max_peaks", PEAKS },
	{ "rel_height", PEAKS }, { "height_db", PEAKS },
	{ "threshold_db", PEAKS }, { "plateau_size", PEAKS },
	{ "width_hz", PEAKS }, { "df_hz", PEAKS }, { "interpolation", PEAKS },
	{ "n_peaks", PEAKS },
	/* railmatch: matches, predictions, the summary (lib/model/match.c). */
	{ "train", MATCH }, { "spacings_m", MATCH }, { "max_spacing_m", MATCH },
	{ "min_eta", MATCH }, { "tolerance", MATCH },
	{ "n_predictions", MATCH }, { "n_matched", MATCH },
	{ "n_records", MATCH }, { "min_recurrence", MATCH },
	{ "wheel_diameter_m", MATCH }, { "speed_dependence", MATCH },
	{ "speed_range_mps", MATCH }, { "model_slope_lo", MATCH },
	{ "model_slope_hi", MATCH }, { "speed_min_records", MATCH },
	{ "speed_min_ratio", MATCH }, { "n_unexplained", MATCH },
	{ "n_fixed_wavelength", MATCH },
	/* railfit (lib/model/fit.c). */
	{ "converged", FIT }, { "iterations", FIT }, { "n_outliers", FIT },
	{ "n_paired", FIT }, { "n_used", FIT }, { "residual_chi2_dof", FIT },
	{ "residual_rms_hz", FIT }, { "robust_scale", FIT },
	{ "speed_nodes", FIT }, { "verdict", FIT }, { "grid_points", FIT },
	{ "local_fits", FIT }, { "chi2_dof_limit", FIT },
	/* The store (lib/store/store_rec.c). */
	{ "created", STORE },
	{ NULL, NULL }
};

/* Families: a key that begins so. */
static const struct own prefix[] = {
	{ "param_", "railmatch and railfit (a model parameter)" },
	{ "prediction_", MATCH }, { "kind_", MATCH },
	{ "fit_", FIT }, { "corr_", FIT }, { "alt_", FIT },
	{ "sens_", FIT }, { "assumes_", FIT },
	{ NULL, NULL }
};

/* Digests: psd_sha256 (railpeaks), peaks_sha256, matches_sha256
 * (railmatch), source_sha256 (railwelch), table_sha256 (the store). */
#define DIGEST_SUFFIX "_sha256"

const char *
rail_stream_own_key(const char *key)
{
	size_t i, n = strlen(key), m = strlen(DIGEST_SUFFIX);

	for (i = 0; exact[i].key != NULL; i++)
		if (strcmp(key, exact[i].key) == 0)
			return exact[i].writer;
	for (i = 0; prefix[i].key != NULL; i++)
		if (strncmp(key, prefix[i].key, strlen(prefix[i].key)) == 0)
			return prefix[i].writer;
	if (n >= m && strcmp(key + n - m, DIGEST_SUFFIX) == 0)
		return "the tools (a digest)";
	if (rail_psd_key_find(key) != NULL)
		return WELCH;
	return NULL;
}
