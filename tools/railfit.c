/*
 * railfit: fit named track (or vehicle) parameters so that the predicted
 * interference frequencies meet the measured peaks of a campaign; one fit
 * block, stored as record campaign when a store is named.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "fit.h"
#include "match.h"
#include "model.h"
#include "quantity.h"
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railfit [-hV] --fit name[,name...] [-b lo:hi] [-o store] [-s speed]\n"
    "               [-t tol] [--all-spacings] [--max-spacing L] [--min-eta E]\n"
    "               [--no-store] [--set name=value ...] [--spacing L ...]\n"
    "               [--track file] [--train file|preset] [--vehicle file]\n"
    "               [file ...]\n"
    "  -b, --band LO:HI        band of the predictions (default: the peaks')\n"
    "  -f, --fit NAMES         the parameters to fit, comma-separated (s,kc)\n"
    "  -o, --store STORE       store the fit into STORE as record campaign\n"
    "      --output STORE      the same as --store\n"
    "  -s, --speed V           train speed (default: each block's speed_mps\n"
    "                          or speed)\n"
    "  -t, --tolerance T       HZ or PCT% (default: max(2 bins, 3%))\n"
    "      --all-spacings      every wheel pair of the train, not only neighbours\n"
    "      --max-spacing L     longest spacing of the train used (default 20m)\n"
    "      --min-eta E         smallest |eta_r| paired (default 0.5)\n"
    "      --no-store          do not store, even when the stream names a store\n"
    "      --set NAME=VALUE    a model parameter (repeatable; the start)\n"
    "      --spacing L         a wheel spacing instead of a train (repeatable)\n"
    "      --track FILE        track parameters (default: Table 1)\n"
    "      --train FILE|PRESET axle layout (default: train-metro3)\n"
    "      --vehicle FILE      vehicle parameters (default: Table 2)\n"
    "  -h, --help              this help\n"
    "  -V, --version           the version\n";

static struct {
	double speed;
	double band_lo, band_hi;
	rail_params params;
	char *store;		/* -o, absolute */
	char *stream_store;	/* the first block's store */
	int no_store;
} opt;

/* The records read, with copies of their peaks. */
static rail_fit_record *recs;
static size_t nrecs, caprecs;

/* The band as railmatch takes it (rail_block_band), within the range of
 * the predictions. */
static int
block_band(const rail_block *b, double *lo, double *hi)
{
	if (rail_block_band(b, opt.band_lo, opt.band_hi, lo, hi) < 0)
		return -1;
	if (!(*hi <= RAIL_PREDICT_MAX_HZ))
		return rail_fail("band %g:%g Hz: predictions go up to %g Hz",
		    *lo, *hi, RAIL_PREDICT_MAX_HZ);
	return 0;
}

static int
one_block(const char *name, const rail_block *in, void *arg)
{
	rail_fit_record R;
	const char *store;
	double *f = NULL, *sd = NULL;
	long jf, js;
	size_t n, i;

	(void)name;
	(void)arg;
	if (strcmp(rail_block_table(in), "peaks") != 0)
		return rail_fail("table '%s' is not a peaks table",
		    rail_block_table(in));
	memset(&R, 0, sizeof R);
	if (rail_block_speed(in, opt.speed, &R.speed) < 0 ||
	    block_band(in, &R.band_lo, &R.band_hi) < 0)
		return -1;
	R.df = rail_block_df(in);
	if (rail_fit_record_welch(&R, in) < 0)
		return -1;
	if ((jf = rail_block_find_column(in, "freq_hz")) < 0)
		return rail_fail("no freq_hz column");
	js = rail_block_find_column(in, "freq_sd_hz");
	n = rail_block_nrows(in);
	for (i = 0; i < n; i++) {
		double v = rail_block_column(in, (size_t)jf)[i];

		if (!(v > 0) || !isfinite(v))
			return rail_fail("freq_hz is %g at row %zu: not a "
			    "positive frequency", v, i + 1);
	}
	if (n > 0 && ((f = rail_calloc(n, sizeof *f)) == NULL ||
	    (js >= 0 && (sd = rail_calloc(n, sizeof *sd)) == NULL))) {
		free(f);
		return -1;
	}
	if (n > 0)
		memcpy(f, rail_block_column(in, (size_t)jf), n * sizeof *f);
	if (sd != NULL)
		memcpy(sd, rail_block_column(in, (size_t)js), n * sizeof *sd);
	if (nrecs == caprecs) {
		size_t cap = caprecs ? 2 * caprecs : 64;
		rail_fit_record *q = rail_realloc(recs, cap * sizeof *q);

		if (q == NULL) {
			free(f);
			free(sd);
			return -1;
		}
		recs = q;
		caprecs = cap;
	}
	R.n = n;
	R.freq = f;
	R.sd = sd;
	recs[nrecs++] = R;
	store = rail_block_get(in, "store");
	if (opt.stream_store == NULL && store != NULL && *store != '\0' &&
	    (opt.stream_store = rail_strdup(store)) == NULL)
		return -1;
	return 0;
}

/* The model behind the fit, as railmatch writes it: the spacings and
 * every parameter at the start (SI). */
static int
describe(rail_block *b, const char *train, const double *sp, size_t nsp,
    double max_spacing, double min_eta, const rail_tolerance *tol)
{
	char buf[8192], num[40], t[64];
	size_t i, len = 0;
	const char *name, *unit;
	double v;

	buf[0] = '\0';
	for (i = 0; i < nsp && len + 48 < sizeof buf; i++)
		len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%s",
		    i ? "," : "", rail_format_double(num, sizeof num, sp[i]));
	rail_tolerance_format(tol, t, sizeof t);
	if (rail_block_set(b, "train", train ? train : "spacings") < 0 ||
	    rail_block_set(b, "spacings_m", buf) < 0 ||
	    rail_block_set_double(b, "max_spacing_m", max_spacing) < 0 ||
	    rail_block_set_double(b, "min_eta", min_eta) < 0 ||
	    rail_block_set(b, "tolerance", t) < 0)
		return -1;
	for (i = 0; (name = rail_params_entry(&opt.params, i, &unit, &v)) !=
	    NULL; i++) {
		char key[64];

		snprintf(key, sizeof key, "param_%s", name);
		if (rail_block_set_double(b, key, v) < 0)
			return -1;
	}
	return 0;
}

enum {
	OPT_ALL_SPACINGS = 256, OPT_MAX_SPACING, OPT_MIN_ETA, OPT_NO_STORE,
	OPT_SET, OPT_SPACING, OPT_TRACK, OPT_TRAIN, OPT_VEHICLE
};

/* The --set arguments, in order (reachable until exit, as in railmatch). */
static char **sets;

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "all-spacings", no_argument, NULL, OPT_ALL_SPACINGS },
		{ "band", required_argument, NULL, 'b' },
		{ "fit", required_argument, NULL, 'f' },
		{ "help", no_argument, NULL, 'h' },
		{ "max-spacing", required_argument, NULL, OPT_MAX_SPACING },
		{ "min-eta", required_argument, NULL, OPT_MIN_ETA },
		{ "no-store", no_argument, NULL, OPT_NO_STORE },
		{ "output", required_argument, NULL, 'o' },
		{ "set", required_argument, NULL, OPT_SET },
		{ "spacing", required_argument, NULL, OPT_SPACING },
		{ "speed", required_argument, NULL, 's' },
		{ "store", required_argument, NULL, 'o' },
		{ "tolerance", required_argument, NULL, 't' },
		{ "track", required_argument, NULL, OPT_TRACK },
		{ "train", required_argument, NULL, OPT_TRAIN },
		{ "vehicle", required_argument, NULL, OPT_VEHICLE },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	const char *track = NULL, *vehicle = NULL, *train = NULL;
	char *fitlist = NULL, *tok, *save, *input;
	size_t nsets = 0, nsp = 0, i, len;
	double *sp = NULL, max_spacing = 20;
	rail_fit_opts fo;
	rail_block *b;
	const char *store;
	FILE *f;
	int ch, status = 0, all_spacings = 0;

	cli_init("railfit");
	memset(&fo, 0, sizeof fo);
	fo.min_eta = 0.5;
	if ((sets = rail_calloc((size_t)argc + 1, sizeof *sets)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	while ((ch = getopt_long(argc, argv, ":b:f:ho:s:t:V", longopts,
	    NULL)) != -1) {
		switch (ch) {
		case 'b':
			if (rail_band_parse(optarg, "Hz", &opt.band_lo,
			    &opt.band_hi) < 0)
				cli_usage_error("--band: %s", rail_error());
			if (opt.band_lo < 0 || opt.band_hi > RAIL_PREDICT_MAX_HZ)
				cli_usage_error("--band: %s: from 0 to %g Hz",
				    optarg, RAIL_PREDICT_MAX_HZ);
			break;
		case 'f':
			if (fitlist != NULL)
				cli_usage_error("--fit given twice; name the "
				    "parameters in one comma list");
			if ((fitlist = rail_strdup(optarg)) == NULL) {
				cli_warn(NULL, "%s", rail_error());
				return CLI_EXIT_DATA;
			}
			break;
		case 'h':
			fputs(usage_text, stdout);
			return cli_finish(CLI_EXIT_OK);
		case 'o':
			free(opt.store);
			if ((opt.store = rail_store_abspath_dup(optarg)) ==
			    NULL) {
				cli_warn(NULL, "%s", rail_error());
				return CLI_EXIT_DATA;
			}
			break;
		case 's':
			opt.speed = cli_speed("--speed", optarg);
			if (!(opt.speed > 0))
				cli_usage_error("--speed: %s is not positive",
				    optarg);
			break;
		case 't':
			if (rail_tolerance_parse(optarg, &fo.tol) < 0)
				cli_usage_error("--tolerance: %s", rail_error());
			break;
		case 'V':
			cli_version();
		case OPT_ALL_SPACINGS:
			all_spacings = 1;
			break;
		case OPT_MAX_SPACING:
			max_spacing = cli_quantity("--max-spacing", optarg, "m");
			if (!(max_spacing > 0))
				cli_usage_error("--max-spacing: %s is not "
				    "positive", optarg);
			break;
		case OPT_MIN_ETA:
			fo.min_eta = cli_quantity("--min-eta", optarg, "1");
			if (!(fo.min_eta >= 0 && fo.min_eta < 1))
				cli_usage_error("--min-eta: %s is not in [0, 1)",
				    optarg);
			break;
		case OPT_NO_STORE:
			opt.no_store = 1;
			break;
		case OPT_SET:
			sets[nsets++] = optarg;
			break;
		case OPT_SPACING: {
			double *v, *q;
			size_t n, j;

			if (rail_list_parse(optarg, "m", &v, &n) < 0)
				cli_usage_error("--spacing: %s", rail_error());
			for (j = 0; j < n; j++)
				if (!(v[j] > 0))
					cli_usage_error("--spacing: %s: spacings "
					    "must be positive", optarg);
			if ((q = rail_realloc(sp, (nsp + n) * sizeof *q)) ==
			    NULL) {
				cli_warn(NULL, "%s", rail_error());
				return CLI_EXIT_DATA;
			}
			sp = q;
			memcpy(sp + nsp, v, n * sizeof *v);
			nsp += n;
			free(v);
			break;
		}
		case OPT_TRACK:
			if (track != NULL)
				cli_usage_error("--track given twice");
			track = optarg;
			break;
		case OPT_TRAIN:
			if (train != NULL)
				cli_usage_error("--train given twice");
			train = optarg;
			break;
		case OPT_VEHICLE:
			if (vehicle != NULL)
				cli_usage_error("--vehicle given twice");
			vehicle = optarg;
			break;
		default:
			cli_bad_option(argv, ch);
		}
	}
	argc -= optind;
	argv += optind;
	if (fitlist == NULL)
		cli_usage_error("--fit: name the parameters to fit (--fit s,kc)");
	if (opt.no_store && opt.store != NULL)
		cli_usage_error("--store and --no-store exclude each other");
	if (nsp > 0 && train != NULL)
		cli_usage_error("--spacing and --train exclude each other");
	for (tok = strtok_r(fitlist, ",", &save); tok != NULL;
	    tok = strtok_r(NULL, ",", &save)) {
		rail_params probe;

		if (fo.nnames == RAIL_FIT_MAX)
			cli_usage_error("--fit: at most %d parameters",
			    RAIL_FIT_MAX);
		if (rail_params_field(&probe, tok) == NULL)
			cli_usage_error("--fit: '%s' is not a model parameter",
			    tok);
		for (i = 0; i < fo.nnames; i++)
			if (strcmp(fo.names[i], tok) == 0)
				cli_usage_error("--fit: %s named twice", tok);
		fo.names[fo.nnames++] = tok;
	}
	if (fo.nnames == 0)
		cli_usage_error("--fit: no parameter named");

	/* The model, as every tool loads it (cli_params). */
	if (cli_params(&opt.params, track, vehicle, (const char *const *)sets,
	    nsets) < 0)
		return CLI_EXIT_DATA;
	free(sets);
	sets = NULL;
	if (nsp == 0) {
		if (train == NULL)
			train = "train-metro3";
		if (rail_match_spacings(train, all_spacings, max_spacing, &sp,
		    &nsp) < 0) {
			cli_warn(NULL, "%s", rail_error());
			return CLI_EXIT_DATA;
		}
	}
	fo.spacing = sp;
	fo.nspacing = nsp;

	if (argc == 0)
		status |= cli_each_block("-", stdin, one_block, NULL);
	for (i = 0; i < (size_t)argc; i++) {
		if ((f = cli_open(argv[i])) == NULL) {
			cli_warn(argv[i], "%s", rail_error());
			status = 1;
			continue;
		}
		status |= cli_each_block(argv[i], f, one_block, NULL);
		cli_close(f);
	}
	/* The fit is of the whole input: its messages name it ("-", or
	 * the files, as given). */
	for (i = 0, len = 0; i < (size_t)argc; i++)
		len += strlen(argv[i]) + 1;
	if ((input = rail_calloc(len + 2, 1)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	strcpy(input, argc == 0 ? "-" : "");
	for (i = 0; i < (size_t)argc; i++) {
		if (i > 0)
			strcat(input, " ");
		strcat(input, argv[i]);
	}
	if (nrecs == 0) {
		cli_warn(input, "no peaks blocks to fit");
		status = 1;
	} else if ((b = rail_fit(&opt.params, &fo, recs, nrecs)) == NULL) {
		cli_warn(input, "%s", rail_error());
		status = 1;
	} else {
		if (describe(b, nsp > 0 && train == NULL ? NULL : train, sp,
		    nsp, max_spacing, fo.min_eta, &fo.tol) < 0) {
			cli_warn(NULL, "%s", rail_error());
			status = 1;
		}
		store = opt.store != NULL ? opt.store : opt.stream_store;
		if (store != NULL && rail_block_set(b, "store", store) < 0)
			status = 1;
		if (!opt.no_store && store != NULL &&
		    rail_store_put(store, b) < 0) {
			cli_warn(NULL, "record campaign: storing the fit: %s",
			    rail_error());
			status = 1;
		}
		cli_write_block(b);
		rail_block_free(b);
	}
	for (i = 0; i < nrecs; i++) {
		free((void *)recs[i].freq);
		free((void *)recs[i].sd);
	}
	free(recs);
	free(sp);
	free(fitlist);
	free(input);
	free(opt.store);
	free(opt.stream_store);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
