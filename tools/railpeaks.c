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
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railpeaks [-h] [-V] [-b lo:hi] [-d hz] [-n count] [-o store]\n"
    "                 [-p db] [-w hz] [--no-store] [file ...]\n"
    "  -b, --band LO:HI      search band (default 400:1000 Hz; units allowed)\n"
    "  -d, --distance HZ     minimal distance between peaks (higher first)\n"
    "  -n, --max N           keep the N most prominent peaks of the band\n"
    "  -o, --store STORE     store the peaks tables into STORE\n"
    "      --output STORE    the same as --store\n"
    "  -p, --prominence DB   minimal prominence in dB (default 3; 3 or 3dB)\n"
    "  -w, --wlen HZ         window of the prominence search (default: all)\n"
    "      --no-store        do not store, even when the stream names a store\n"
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
	if (!no_store && store != NULL && *store != '\0' &&
	    rail_store_put(store, out) < 0) {
		cli_warn(name, "record %s: storing the peaks: %s",
		    rail_block_record(out), rail_error());
		status = 1;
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
		{ "help", no_argument, NULL, 'h' },
		{ "max", required_argument, NULL, 'n' },
		{ "no-store", no_argument, NULL, 'N' },
		{ "output", required_argument, NULL, 'o' },
		{ "prominence", required_argument, NULL, 'p' },
		{ "store", required_argument, NULL, 'o' },
		{ "version", no_argument, NULL, 'V' },
		{ "wlen", required_argument, NULL, 'w' },
		{ NULL, 0, NULL, 0 }
	};
	rail_peaks_opts o;
	FILE *f;
	int ch, i, status = 0;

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
	if (argc == 0)
		status |= cli_each_block("-", stdin, one_block, &o);
	for (i = 0; i < argc; i++) {
		if ((f = cli_open(argv[i])) == NULL) {
			cli_warn(argv[i], "%s", rail_error());
			status = 1;
			continue;
		}
		status |= cli_each_block(argv[i], f, one_block, &o);
		cli_close(f);
	}
	free(store_opt);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
