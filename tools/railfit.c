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

#include "blockset.h"
#include "cli_model.h"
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
    "                          (only then: a stream's store is not written)\n"
    "      --output STORE      the same as --store\n"
    "  -s, --speed V           train speed (default: each block's speed_mps\n"
    "                          or speed)\n"
    "  -t, --tolerance T       HZ or PCT% (default: max(2 bins, 3%))\n"
    "      --all-spacings      every wheel pair of the train, not only neighbours\n"
    "      --max-spacing L     longest spacing of the train used (default 20m)\n"
    "      --min-eta E         smallest |eta_r| paired (default 0.5)\n"
    "      --no-store          no word of storing when the stream names a store\n"
    "      --set NAME=VALUE    a model parameter (repeatable; the start)\n"
    "      --spacing L         a wheel spacing instead of a train (repeatable)\n"
    "      --track FILE        track parameters (default: Table 1)\n"
    "      --train FILE|PRESET axle layout (default: train-metro3)\n"
    "      --vehicle FILE      vehicle parameters (default: Table 2)\n"
    "  -h, --help              this help\n"
    "  -V, --version           the version\n";

static struct {
	cli_model_opts m;	/* the model, train and tolerance */
	char *store;		/* -o, absolute */
	char *stream_store;	/* the first block's store */
	int no_store;
} opt;

/* The records read, with copies of their peaks; the blocks read, and how
 * many were another block of a name read before (then no fit). */
static rail_fit_record *recs;
static size_t nrecs, caprecs;
static rail_blockset *seen;
static size_t nconflicts;

/* The band as railmatch takes it (rail_block_band), within the range of
 * the predictions. */
static int
block_band(const rail_block *b, double *lo, double *hi)
{
	if (rail_block_band(b, opt.m.band_lo, opt.m.band_hi, lo, hi) < 0)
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

	(void)arg;
	if (strcmp(rail_block_table(in), "peaks") != 0)
		return rail_fail("table '%s' is not a peaks table",
		    rail_block_table(in));
	if (rail_block_rows_distinct(in, "freq_hz") < 0)
		return -1;
	memset(&R, 0, sizeof R);
	if (rail_block_speed(in, opt.m.speed, &R.speed) < 0 ||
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
		/* An uncertainty of the peaks' own is used as given: one
		 * that cannot be is refused, not replaced. */
		v = js >= 0 ? rail_block_column(in, (size_t)js)[i] : 1;
		if (!(v > 0) || !isfinite(v))
			return rail_fail("freq_sd_hz is %g at row %zu: not a "
			    "positive, finite uncertainty", v, i + 1);
	}
	/* A record is fitted once, and is one block: a valid one (one
	 * refused above is not in the set, so that the record's corrected
	 * block is taken). */
	switch (rail_blockset_add(seen, in)) {
	case 1:
		cli_warn(name, "record %s: its peaks block is given twice: "
		    "counted once", rail_block_record(in));
		return 0;
	case 2:
		nconflicts++;
		return -1;
	case -1:
		return -1;
	}
	if (n > 0 && ((f = rail_calloc(n, sizeof *f)) == NULL ||
	    (sd = rail_calloc(n, sizeof *sd)) == NULL)) {
		free(f);
		return -1;
	}
	if (n > 0)
		memcpy(f, rail_block_column(in, (size_t)jf), n * sizeof *f);
	/* Without an uncertainty of their own, railpeaks' peaks of a
	 * Welch PSD have the scatter of their vertex (railfit(1)). */
	if (js >= 0 && n > 0)
		memcpy(sd, rail_block_column(in, (size_t)js), n * sizeof *sd);
	else if (sd != NULL && rail_fit_peak_sd(in, R.df, sd, n) == 0) {
		free(sd);
		sd = NULL;
	}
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
	for (i = 0; (name = rail_params_entry(&opt.m.params, i, &unit, &v)) !=
	    NULL; i++) {
		char key[64];

		snprintf(key, sizeof key, "param_%s", name);
		if (rail_block_set_double(b, key, v) < 0)
			return -1;
	}
	return 0;
}

/* The parameters --fit names (fitlist, split in place) into fo. */
static void
fit_names(char *fitlist, rail_fit_opts *fo)
{
	char *tok, *save;
	size_t i;

	for (tok = strtok_r(fitlist, ",", &save); tok != NULL;
	    tok = strtok_r(NULL, ",", &save)) {
		rail_params probe;

		if (fo->nnames == RAIL_FIT_MAX)
			cli_usage_error("--fit: at most %d parameters",
			    RAIL_FIT_MAX);
		if (rail_params_field(&probe, tok) == NULL)
			cli_usage_error("--fit: '%s' is not a model parameter",
			    tok);
		for (i = 0; i < fo->nnames; i++)
			if (strcmp(fo->names[i], tok) == 0)
				cli_usage_error("--fit: %s named twice", tok);
		fo->names[fo->nnames++] = tok;
	}
	if (fo->nnames == 0)
		cli_usage_error("--fit: no parameter named");
}

/* The peaks blocks of the files (stdin when there are none) into recs;
 * 1 when one could not be read. */
static int
read_inputs(int argc, char **argv)
{
	return cli_each_input(argc, argv, one_block, NULL);
}

/* The name of the whole input, which the fit's messages give: "-", or
 * the files as given, blank-separated.  NULL with a message. */
static char *
input_name(int argc, char **argv)
{
	size_t len;
	char *input;
	int i;

	for (i = 0, len = 0; i < argc; i++)
		len += strlen(argv[i]) + 1;
	if ((input = rail_calloc(len + 2, 1)) == NULL)
		return NULL;
	strcpy(input, argc == 0 ? "-" : "");
	for (i = 0; i < argc; i++) {
		if (i > 0)
			strcat(input, " ");
		strcat(input, argv[i]);
	}
	return input;
}

/*
 * A parameter the peaks do not pin down (status weak or undetermined: an
 * interval of more than a factor of 2 either way, or 0 to inf) said on
 * stderr too, so that a value in the block is not quoted as an estimate
 * by one who reads only the exit status and the number.
 */
static void
warn_weak(const rail_block *b, const char *input)
{
	size_t i, n = rail_block_nmeta(b), len;
	const char *k, *v;

	for (i = 0; i < n; i++) {
		k = rail_block_meta_key(b, i);
		v = rail_block_meta_value(b, i);
		len = strlen(k);
		if (strncmp(k, "fit_", 4) != 0 || len < 12 ||
		    strcmp(k + len - 7, "_status") != 0)
			continue;
		if (strcmp(v, "weak") == 0 || strcmp(v, "undetermined") == 0)
			cli_warn(input, "%.*s is %s: these peaks do not pin it "
			    "down (its interval, fit_%.*s_lo to _hi, spans more "
			    "than a factor of 2); not an estimate to quote",
			    (int)(len - 11), k + 4, v, (int)(len - 11), k + 4);
	}
}

/*
 * The fit b of input: what it is worth said (not converged, does not
 * fit, ambiguous), described, stored with -o, written.  1 when it is not
 * an estimate or could not be described or stored.
 */
static int
write_fit(rail_block *b, const char *input, const rail_fit_opts *fo)
{
	const char *conv = rail_block_get(b, "converged");
	const char *vd = rail_block_get(b, "verdict");
	const char *store;
	int status = 0;

	/* Written, but not as an estimate. */
	if (conv != NULL && strcmp(conv, "yes") != 0) {
		cli_warn(input, "the fit did not converge: its values are not "
		    "estimates");
		status = 1;
	}
	if (vd != NULL && strcmp(vd, "does not fit") == 0) {
		cli_warn(input, "the model does not fit these peaks "
		    "(residual_chi2_dof %s, above %s): its values are not "
		    "estimates", rail_block_get(b, "residual_chi2_dof"),
		    rail_block_get(b, "chi2_dof_limit"));
		status = 1;
	} else if (vd != NULL && strcmp(vd, "ambiguous") == 0)
		/* Both are written, with that status: an answer, not an
		 * error of the data. */
		cli_warn(input, "ambiguous: another fit (alt_*) is comparably "
		    "good; the peaks cannot tell them apart");
	warn_weak(b, input);
	if (describe(b, opt.m.train, opt.m.spacing, opt.m.nspacing,
	    opt.m.max_spacing, fo->min_eta, &fo->tol) < 0) {
		cli_warn(NULL, "%s", rail_error());
		status = 1;
	}
	store = opt.store != NULL ? opt.store : opt.stream_store;
	if (store != NULL && rail_block_set(b, "store", store) < 0)
		status = 1;
	/* Only -o stores: a trial fit does not replace the fit a store
	 * holds because its stream names the store. */
	if (opt.store != NULL && rail_store_put(opt.store, b) < 0) {
		cli_warn(NULL, "record campaign: storing the fit: %s",
		    rail_error());
		status = 1;
	} else if (opt.store == NULL && store != NULL && !opt.no_store)
		cli_warn(input, "the fit is not stored (to keep it as the "
		    "campaign's fit: -o %s)", store);
	cli_write_block(b);
	return status;
}

enum { OPT_NO_STORE = 256 };

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_MODEL_LONGOPTS,
		{ "fit", required_argument, NULL, 'f' },
		{ "help", no_argument, NULL, 'h' },
		{ "no-store", no_argument, NULL, OPT_NO_STORE },
		{ "output", required_argument, NULL, 'o' },
		{ "store", required_argument, NULL, 'o' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	char *fitlist = NULL, *input;
	size_t i;
	rail_fit_opts fo;
	rail_block *b;
	int ch, status = 0;

	cli_init("railfit");
	rail_fit_opts_init(&fo);
	cli_model_init(&opt.m, argc);
	while ((ch = getopt_long(argc, argv, ":" CLI_MODEL_OPTSTRING "f:ho:V",
	    longopts, NULL)) != -1) {
		if (cli_model_opt(&opt.m, ch, optarg))
			continue;
		switch (ch) {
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
		case 'V':
			cli_version();
		case OPT_NO_STORE:
			opt.no_store = 1;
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
	fit_names(fitlist, &fo);

	/* The model, as every tool loads it (cli_params), and the spacings. */
	if (cli_model_finish(&opt.m) < 0)
		return CLI_EXIT_DATA;
	fo.min_eta = opt.m.min_eta;
	fo.tol = opt.m.tol;
	fo.spacing = opt.m.spacing;
	fo.nspacing = opt.m.nspacing;

	if ((seen = rail_blockset_new()) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	status |= read_inputs(argc, argv);
	/* The fit is of the whole input: its messages name it. */
	if ((input = input_name(argc, argv)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (nconflicts > 0) {
		/* Which of two blocks is the record, the fit cannot tell. */
		cli_warn(input, "no fit: %zu peaks block%s of a record name "
		    "read before, with other content", nconflicts,
		    nconflicts == 1 ? "" : "s");
		status = 1;
	} else if (nrecs == 0) {
		cli_warn(input, "no peaks blocks to fit");
		status = 1;
	} else if ((b = rail_fit(&opt.m.params, &fo, recs, nrecs)) == NULL) {
		cli_warn(input, "%s", rail_error());
		status = 1;
	} else {
		status |= write_fit(b, input, &fo);
		rail_block_free(b);
	}
	for (i = 0; i < nrecs; i++) {
		free((void *)recs[i].freq);
		free((void *)recs[i].sd);
	}
	free(recs);
	rail_blockset_free(seen);
	cli_model_free(&opt.m);
	free(fitlist);
	free(input);
	free(opt.store);
	free(opt.stream_store);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
