/*
 * railmatch: pair the peaks of each peaks block with the interference
 * frequencies the model predicts for the train's wheel spacings (SPEC §5);
 * --summary adds one campaign block.
 */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_model.h"
#include "match.h"
#include "model.h"
#include "quantity.h"
#include "digest.h"
#include "blockset.h"
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railmatch [-hV] [-b lo:hi] [-o store] [-s speed] [-t tol]\n"
    "                 [--all-spacings] [--max-spacing L] [--min-eta E] [--no-store]\n"
    "                 [--set name=value ...] [--spacing L ...] [--summary]\n"
    "                 [--track file] [--train file|preset] [--vehicle file]\n"
    "                 [--wheel-diameter D] [file ...]\n"
    "  -b, --band LO:HI        band of the predictions (default: the peaks')\n"
    "  -o, --store STORE       store the matches (and summary) into STORE\n"
    "      --output STORE      the same as --store\n"
    "  -s, --speed V           train speed (default: the stream's speed_mps\n"
    "                          or speed)\n"
    "  -t, --tolerance T       HZ or PCT% (default: max(2 bins, 3%))\n"
    "      --all-spacings      every wheel pair of the train, not only neighbours\n"
    "      --max-spacing L     longest spacing of the train used (default 20m)\n"
    "      --min-eta E         smallest |eta_r| predicted (default 0.5)\n"
    "      --no-store          do not store, even when the stream names a store\n"
    "      --set NAME=VALUE    override a model parameter (repeatable)\n"
    "      --spacing L         a wheel spacing instead of a train (repeatable)\n"
    "      --summary           add a campaign summary block at the end\n"
    "      --track FILE        track parameters (default: Table 1)\n"
    "      --train FILE|PRESET axle layout (default: train-metro3)\n"
    "      --vehicle FILE      vehicle parameters (default: Table 2)\n"
    "      --wheel-diameter D  polygon order pi D / wavelength in the summary\n"
    "  -h, --help              this help\n"
    "  -V, --version           the version\n";

static struct {
	cli_model_opts m;		/* the model, train and tolerance */
	int summary;
	double wheel_d;			/* 0: none */
	int no_store;
	char *store;
	rail_params params;
} opt;

/* The predictions of the last block, reused while speed, band and df stay
 * the same (they do across a campaign at one speed). */
static struct {
	double speed, lo, hi, df;
	rail_prediction *pred;
	size_t n;
	int valid;
} cache;

static rail_campaign *campaign;
/* The peaks blocks read, and how many were another block of a name read
 * before (then no summary is written). */
static rail_blockset *seen;
static size_t nconflicts;
/* The names of the records the summary covers, as the store knows them. */
static char **covered;
static size_t ncovered, capcovered;

static int
predictions(double speed, double lo, double hi, double df)
{
	if (cache.valid && cache.speed == speed && cache.lo == lo &&
	    cache.hi == hi && cache.df == df)
		return 0;
	free(cache.pred);
	cache.pred = NULL;
	cache.valid = 0;
	if (rail_match_predictions(&opt.m.params, speed, opt.m.spacing,
	    opt.m.nspacing, lo, hi, &opt.m.tol, df, opt.m.min_eta, &cache.pred,
	    &cache.n) < 0)
		return -1;
	cache.speed = speed;
	cache.lo = lo;
	cache.hi = hi;
	cache.df = df;
	cache.valid = 1;
	return 0;
}

/* The model behind the predictions, in the metadata: the spacings and
 * their source, the limits, and every parameter (SI). */
static int
describe(rail_block *b)
{
	char buf[8192], num[40];
	size_t i, len = 0;
	const char *name, *unit;
	double v;

	buf[0] = '\0';
	for (i = 0; i < opt.m.nspacing && len + 48 < sizeof buf; i++)
		len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%s",
		    i ? "," : "", rail_format_double(num, sizeof num,
		    opt.m.spacing[i]));
	if (rail_block_set(b, "train", opt.m.train ? opt.m.train : "spacings") < 0 ||
	    rail_block_set(b, "spacings_m", buf) < 0 ||
	    rail_block_set_double(b, "max_spacing_m", opt.m.max_spacing) < 0 ||
	    rail_block_set_double(b, "min_eta", opt.m.min_eta) < 0)
		return -1;
	for (i = 0; (name = rail_params_entry(&opt.m.params, i, &unit, &v)) !=
	    NULL; i++) {
		char key[64];

		snprintf(key, sizeof key, "param_%s", name);
		if (rail_block_set_double(b, key, v) < 0)
			return -1;
	}
	return 0;
}

/*
 * Store b when it names a store, with p (its predictions, when b is the
 * matches) in one step, both or neither, and give both the record's name
 * there, as railwelch -o does, so that the stream and the store agree.
 */
static int
put(const char *name, rail_block *b, rail_block *p, const char *what)
{
	const char *store = rail_block_get(b, "store");

	if (opt.no_store || store == NULL || *store == '\0')
		return 0;
	/* A store that only the stream names takes only what it can show
	 * to be the record's (rail_store_add). */
	if ((p != NULL ? (opt.store != NULL ? rail_store_put_pair(store, b,
	    p) : rail_store_add_pair(store, b, p)) : (opt.store != NULL ?
	    rail_store_put(store, b) : rail_store_add(store, b))) < 0) {
		cli_warn(name, "record %s: storing the %s: %s",
		    rail_block_record(b), what, rail_error());
		return 1;
	}
	return 0;
}

/*
 * The digest of b's parent table as b's metadata key, which a store checks
 * against the parent it holds: only when b goes to a store (the digest of
 * a long table costs time for nothing otherwise).
 */
static int
parent_digest(rail_block *b, const rail_block *parent, const char *key)
{
	char hex[65];

	if (opt.no_store || rail_block_get(b, "store") == NULL)
		return 0;
	rail_table_digest(parent, hex);
	return rail_block_set(b, key, hex);
}

/* The predictions of the record as a table of their own, with the digest
 * of the matches they belong to (rail-store(5)). */
static rail_block *
predictions_table(const rail_block *matches)
{
	rail_block *p = rail_predictions_block(matches, cache.pred, cache.n);

	if (p == NULL)
		return NULL;
	if (parent_digest(p, matches, "matches_sha256") < 0) {
		rail_block_free(p);
		return NULL;
	}
	return p;
}

static int
cover(const char *record)
{
	if (ncovered == capcovered) {
		size_t cap = capcovered ? 2 * capcovered : 64;
		char **q = rail_realloc(covered, cap * sizeof *q);

		if (q == NULL)
			return -1;
		covered = q;
		capcovered = cap;
	}
	if ((covered[ncovered] = rail_strdup(record)) == NULL)
		return -1;
	ncovered++;
	return 0;
}

static int
name_cmp(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/*
 * Does the summary cover every record of store (but its own, campaign)?
 * The stored summary is the campaign's, which h5py and pandas read: a
 * summary of one batch of several (xargs -P) must not replace it.  0 when
 * it does, 1 with a message when not, -1 when the store cannot be read.
 */
static int
covers_store(const char *store)
{
	char **names;
	size_t n, i, nmiss = 0, nrec = 0;
	const char *miss = NULL;

	if (rail_store_records(store, &names, &n) < 0)
		return -1;
	/* (covered is NULL when no record was summarised: not a list for
	 * qsort and bsearch.) */
	if (ncovered > 0)
		qsort(covered, ncovered, sizeof *covered, name_cmp);
	for (i = 0; i < n; i++) {
		if (strcmp(names[i], "campaign") == 0)
			continue;
		nrec++;
		if ((ncovered == 0 || bsearch(&names[i], covered, ncovered,
		    sizeof *covered, name_cmp) == NULL) && nmiss++ == 0)
			miss = names[i];
	}
	if (nmiss > 0)
		rail_fail("it covers %zu of the %zu records of %s (not %s%s); "
		    "summarise the whole store once its records are in: "
		    "railstore export -a STORE peaks | railmatch --summary -o "
		    "STORE", nrec - nmiss, nrec, store, miss, nmiss > 1 ?
		    ", ..." : "");
	for (i = 0; i < n; i++)
		free(names[i]);
	free(names);
	return nmiss > 0;
}

static int
one_block(const char *name, const rail_block *in, void *arg)
{
	rail_block *out, *pred;
	double speed, lo, hi, df;
	int status = 0;

	if (strcmp(rail_block_table(in), "peaks") != 0)
		return rail_fail("table '%s' is not a peaks table",
		    rail_block_table(in));
	if (rail_block_rows_distinct(in, "freq_hz") < 0)
		return -1;
	if (rail_block_speed(in, opt.m.speed, &speed) < 0 ||
	    rail_block_band(in, opt.m.band_lo, opt.m.band_hi, &lo, &hi) < 0)
		return -1;
	/* A record counts once in the campaign, and is one block; without
	 * --summary another block of a name is matched too (nothing is
	 * lost) and said.  Only a valid block is in the set: one refused
	 * above leaves the place to its record's corrected block. */
	switch (rail_blockset_add(seen, in)) {
	case 1:
		cli_warn(name, "record %s: its peaks block is given twice: "
		    "counted once", rail_block_record(in));
		return 0;
	case 2:
		nconflicts++;
		if (campaign != NULL)
			return -1;
		cli_warn(name, "record %s: %s", rail_block_record(in),
		    rail_error());
		status = 1;
		break;
	case -1:
		return -1;
	}
	df = rail_block_df(in);
	if (predictions(speed, lo, hi, df) < 0)
		return -1;
	if ((out = rail_match_block(in, speed, cache.pred, cache.n, &opt.m.tol,
	    df, NULL)) == NULL)
		return -1;
	if (describe(out) < 0 ||
	    (opt.store != NULL && rail_block_set(out, "store", opt.store) < 0)) {
		rail_block_free(out);
		return -1;
	}
	/* The peaks these matches come from (rail-store(5)). */
	if (parent_digest(out, in, "peaks_sha256") < 0) {
		rail_block_free(out);
		return -1;
	}
	if ((pred = predictions_table(out)) == NULL) {
		rail_block_free(out);
		return -1;
	}
	status |= put(name, out, pred, "matches");
	cli_write_block(out);
	cli_write_block(pred);
	rail_block_free(pred);
	if (campaign != NULL && rail_campaign_add(campaign, out, cache.pred,
	    cache.n, df) < 0) {
		rail_block_free(out);
		return -1;
	}
	if (campaign != NULL && cover(rail_block_record(out)) < 0) {
		rail_block_free(out);
		return -1;
	}
	rail_block_free(out);
	return status;
}

enum {
	OPT_NO_STORE = 256, OPT_SUMMARY, OPT_WHEEL_DIAMETER
};

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_MODEL_LONGOPTS,
		{ "help", no_argument, NULL, 'h' },
		{ "no-store", no_argument, NULL, OPT_NO_STORE },
		{ "output", required_argument, NULL, 'o' },
		{ "store", required_argument, NULL, 'o' },
		{ "summary", no_argument, NULL, OPT_SUMMARY },
		{ "version", no_argument, NULL, 'V' },
		{ "wheel-diameter", required_argument, NULL, OPT_WHEEL_DIAMETER },
		{ NULL, 0, NULL, 0 }
	};
	size_t i;
	int ch, status = 0;

	cli_init("railmatch");
	cli_model_init(&opt.m, argc);
	while ((ch = getopt_long(argc, argv, ":" CLI_MODEL_OPTSTRING "ho:V",
	    longopts, NULL)) != -1) {
		if (cli_model_opt(&opt.m, ch, optarg))
			continue;
		switch (ch) {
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
		case 'V':
			cli_version();
		case OPT_NO_STORE:
			opt.no_store = 1;
			break;
		case OPT_SUMMARY:
			opt.summary = 1;
			break;
		case OPT_WHEEL_DIAMETER: {
			double bare;

			/* A bare 840 is more likely mm than m: a unit, as
			 * for speeds. */
			if (rail_quantity_parse(optarg, "1", &bare) == 0)
				cli_usage_error("--wheel-diameter: '%s' has no "
				    "unit: give a unit: %gmm or %gm", optarg,
				    bare, bare);
			opt.wheel_d = cli_quantity("--wheel-diameter", optarg,
			    "m");
			if (!(opt.wheel_d > 0) || !isfinite(opt.wheel_d))
				cli_usage_error("--wheel-diameter: %s is not a "
				    "positive length", optarg);
			break;
		}
		default:
			cli_bad_option(argv, ch);
		}
	}
	argc -= optind;
	argv += optind;
	if (opt.no_store && opt.store != NULL)
		cli_usage_error("--store and --no-store exclude each other");
	/* The model: defaults, files, the overrides, then the spacings. */
	if (cli_model_finish(&opt.m) < 0)
		return CLI_EXIT_DATA;
	if (opt.wheel_d > 0 && !opt.summary)
		cli_usage_error("--wheel-diameter: only with --summary");
	if (opt.summary && (campaign = rail_campaign_new(&opt.m.tol)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (campaign != NULL)
		rail_campaign_set_wheel_diameter(campaign, opt.wheel_d);
	if ((seen = rail_blockset_new()) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}

	status |= cli_each_input(argc, argv, one_block, NULL);
	if (campaign != NULL && nconflicts > 0) {
		/* Which of two blocks is the record, the summary cannot tell. */
		cli_warn(NULL, "summary: not written: %zu peaks block%s of a "
		    "record name read before, with other content", nconflicts,
		    nconflicts == 1 ? "" : "s");
		status = 1;
	} else if (campaign != NULL) {
		rail_block *s = rail_campaign_summary(campaign);

		if (s == NULL) {
			cli_warn(NULL, "summary: %s", rail_error());
			status = 1;
		} else {
			const char *st;

			if (opt.store != NULL)
				rail_block_set(s, "store", opt.store);
			st = rail_block_get(s, "store");
			if (!opt.no_store && st != NULL && *st != '\0' &&
			    covers_store(st) != 0) {
				cli_warn(NULL, "summary: not stored: %s",
				    rail_error());
				status = 1;
			} else
				status |= put("summary", s, NULL, "summary");
			cli_write_block(s);
			rail_block_free(s);
		}
	}
	rail_campaign_free(campaign);
	rail_blockset_free(seen);
	for (i = 0; i < ncovered; i++)
		free(covered[i]);
	free(covered);
	free(cache.pred);
	cli_model_free(&opt.m);
	free(opt.store);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
