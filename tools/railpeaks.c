/*
 * railpeaks: the peaks of each psd block of a rail stream (SPEC §4), one
 * peaks block per psd block, stored too when the stream names a store.
 */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "peaks.h"
#include "quantity.h"
#include "digest.h"
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railpeaks [-h] [-V] [-b lo:hi] [-d hz] [-n count] [-o store]\n"
    "                 [-p db] [-w hz] [--height min[:max]] [--no-store]\n"
    "                 [--plateau-size min[:max]] [--rel-height r]\n"
    "                 [--threshold min[:max]] [--width min[:max]] [file ...]\n"
    "  -b, --band LO:HI      search band (default 400:1000 Hz; units allowed)\n"
    "  -d, --distance HZ     minimal distance between peaks (higher first)\n"
    "  -n, --max N           keep the N most prominent peaks of the band\n"
    "  -o, --store STORE     store the peaks tables into STORE\n"
    "      --output STORE    the same as --store\n"
    "  -p, --prominence DB   minimal prominence in dB (default 3; 3 or 3dB)\n"
    "  -w, --wlen HZ         window of the prominence search (default: all)\n"
    "      --height MIN[:MAX]       level of the peak in dB (either side may\n"
    "                               be empty)\n"
    "      --no-store        do not store, even when the stream names a store\n"
    "      --plateau-size MIN[:MAX] bins of a flat top\n"
    "      --rel-height R    height of the width, in prominences (default 0.5)\n"
    "      --threshold MIN[:MAX]    dB above both neighbouring bins\n"
    "      --width MIN[:MAX] width at --rel-height, in Hz\n"
    "  -h, --help            this help\n"
    "  -V, --version         the version\n";

static int no_store;
static char *store_opt;		/* absolute path of -o */

/* A number of decibels, "3" or "3dB" (a blank before dB allowed). */
static double
decibels(const char *opt, const char *arg)
{
	char buf[64];
	size_t len = strlen(arg);
	double v;

	if (len >= sizeof buf)
		cli_usage_error("%s: '%s' is too long", opt, arg);
	memcpy(buf, arg, len + 1);
	if (len > 2 && strcmp(buf + len - 2, "dB") == 0) {
		buf[len - 2] = '\0';
		while (len > 2 && buf[len - 3] == ' ')
			buf[--len - 2] = '\0';
	}
	if (rail_quantity_parse(buf, "1", &v) < 0)
		cli_usage_error("%s: '%s': expected decibels, a number such as "
		    "3 or 3dB", opt, arg);
	return v;
}

/*
 * A condition "MIN", "MIN:MAX", ":MAX" or "MIN:", each side parsed by
 * value(); a side may be empty (scipy's None), not both.
 */
static void
interval(const char *opt, const char *arg, rail_interval *r,
    double (*value)(const char *, const char *, const char *),
    const char *unit)
{
	char buf[128];
	const char *colon = strchr(arg, ':');
	size_t len = strlen(arg);

	memset(r, 0, sizeof *r);
	if (len >= sizeof buf)
		cli_usage_error("%s: '%s' is too long", opt, arg);
	memcpy(buf, arg, len + 1);
	if (colon != NULL) {
		buf[colon - arg] = '\0';
		if (strchr(colon + 1, ':') != NULL)
			cli_usage_error("%s: '%s': expected MIN[:MAX]", opt, arg);
	}
	if (buf[0] != '\0') {
		r->lo = value(opt, buf, unit);
		r->has_lo = 1;
	}
	if (colon != NULL && colon[1] != '\0') {
		r->hi = value(opt, colon + 1, unit);
		r->has_hi = 1;
	}
	if (!r->has_lo && !r->has_hi)
		cli_usage_error("%s: '%s': give MIN, MIN:MAX or :MAX", opt, arg);
	if (r->has_lo && r->has_hi && !(r->lo <= r->hi))
		cli_usage_error("%s: '%s': MIN is above MAX", opt, arg);
}

static double
db_value(const char *opt, const char *arg, const char *unit)
{
	double v = decibels(opt, arg);

	(void)unit;
	if (!isfinite(v))
		cli_usage_error("%s: '%s' is not a finite number of dB", opt,
		    arg);
	return v;
}

/* A non-negative quantity: a width in Hz, a size in bins. */
static double
nonneg_value(const char *opt, const char *arg, const char *unit)
{
	double v = cli_quantity(opt, arg, unit);

	if (!(v >= 0) || !isfinite(v))
		cli_usage_error("%s: '%s' is not a non-negative number", opt,
		    arg);
	return v;
}

static int
one_block(const char *name, const rail_block *in, void *arg)
{
	const rail_peaks_opts *o = arg;
	rail_block *out;
	const char *store;
	int status = 0;

	if (strcmp(rail_block_table(in), "psd") != 0)
		return rail_fail("table '%s' is not a psd table",
		    rail_block_table(in));
	if ((out = rail_peaks_block(in, o)) == NULL)
		return -1;
	if (store_opt != NULL && rail_block_set(out, "store", store_opt) < 0) {
		cli_warn(name, "%s", rail_error());
		status = 1;
	}
	/* Stored first, so that the stream gives the record's name in the
	 * store, as railwelch -o does. */
	store = rail_block_get(out, "store");
	if (!no_store && store != NULL && *store != '\0') {
		char hex[65];

		/* The psd these peaks come from, which the store checks
		 * against the one it holds (rail-store(5)). */
		rail_table_digest(in, hex);
		if (rail_block_set(out, "psd_sha256", hex) < 0 ||
		    (store_opt != NULL ? rail_store_put(store, out) :
		    rail_store_add(store, out)) < 0) {
			cli_warn(name, "record %s: storing the peaks: %s",
			    rail_block_record(out), rail_error());
			status = 1;
		}
	}
	cli_write_block(out);
	rail_block_free(out);
	return status;
}

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "band", required_argument, NULL, 'b' },
		{ "distance", required_argument, NULL, 'd' },
		{ "height", required_argument, NULL, 'H' },
		{ "help", no_argument, NULL, 'h' },
		{ "max", required_argument, NULL, 'n' },
		{ "no-store", no_argument, NULL, 'N' },
		{ "output", required_argument, NULL, 'o' },
		{ "plateau-size", required_argument, NULL, 'P' },
		{ "prominence", required_argument, NULL, 'p' },
		{ "rel-height", required_argument, NULL, 'R' },
		{ "store", required_argument, NULL, 'o' },
		{ "threshold", required_argument, NULL, 'T' },
		{ "version", no_argument, NULL, 'V' },
		{ "width", required_argument, NULL, 'W' },
		{ "wlen", required_argument, NULL, 'w' },
		{ NULL, 0, NULL, 0 }
	};
	rail_peaks_opts o;
	int ch, status = 0;

	cli_init("railpeaks");
	rail_peaks_opts_init(&o);
	while ((ch = getopt_long(argc, argv, ":b:d:hn:o:p:Vw:", longopts,
	    NULL)) != -1) {
		switch (ch) {
		case 'b':
			if (rail_band_parse(optarg, "Hz", &o.band_lo,
			    &o.band_hi) < 0)
				cli_usage_error("--band: %s", rail_error());
			if (o.band_lo < 0)
				cli_usage_error("--band: %s: negative frequency",
				    optarg);
			break;
		case 'd':
			o.distance_hz = cli_quantity("--distance", optarg, "Hz");
			if (o.distance_hz < 0)
				cli_usage_error("--distance: %s is negative",
				    optarg);
			break;
		case 'H':
			interval("--height", optarg, &o.height_db, db_value,
			    NULL);
			break;
		case 'P':
			interval("--plateau-size", optarg, &o.plateau_bins,
			    nonneg_value, "1");
			break;
		case 'R':
			o.rel_height = cli_quantity("--rel-height", optarg, "1");
			if (!(o.rel_height >= 0) || !isfinite(o.rel_height))
				cli_usage_error("--rel-height: %s is not a "
				    "non-negative number", optarg);
			break;
		case 'T':
			interval("--threshold", optarg, &o.threshold_db,
			    db_value, NULL);
			if ((o.threshold_db.has_lo && o.threshold_db.lo < 0) ||
			    (o.threshold_db.has_hi && o.threshold_db.hi < 0))
				cli_usage_error("--threshold: %s: a threshold is "
				    "not negative", optarg);
			break;
		case 'W':
			interval("--width", optarg, &o.width_hz, nonneg_value,
			    "Hz");
			break;
		case 'h':
			fputs(usage_text, stdout);
			return cli_finish(CLI_EXIT_OK);
		case 'n':
			o.max_peaks = (size_t)cli_long("--max", optarg, 1,
			    LONG_MAX);
			break;
		case 'N':
			no_store = 1;
			break;
		case 'o':
			free(store_opt);
			if ((store_opt = rail_store_abspath_dup(optarg)) ==
			    NULL) {
				cli_warn(NULL, "%s", rail_error());
				return CLI_EXIT_DATA;
			}
			break;
		case 'p':
			o.min_prominence_db = decibels("--prominence", optarg);
			if (!(o.min_prominence_db >= 0) ||
			    !isfinite(o.min_prominence_db))
				cli_usage_error("--prominence: %s is not a "
				    "non-negative number of dB",
				    optarg);
			break;
		case 'V':
			cli_version();
		case 'w':
			o.wlen_hz = cli_quantity("--wlen", optarg, "Hz");
			if (!(o.wlen_hz > 0))
				cli_usage_error("--wlen: %s is not positive",
				    optarg);
			break;
		default:
			cli_bad_option(argv, ch);
		}
	}
	if (no_store && store_opt != NULL)
		cli_usage_error("--store and --no-store exclude each other");
	argc -= optind;
	argv += optind;
	status |= cli_each_input(argc, argv, one_block, &o);
	free(store_opt);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
