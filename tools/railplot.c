/*
 * railplot: pictures of a survey store or of rail stream tables.  The
 * drawing is in lib/plot/plot.c; this file parses options and gathers blocks.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "files.h"
#include "plot.h"
#include "quantity.h"
#include "store.h"
#include "stream.h"

static void
usage(void)
{
	printf(
"usage: railplot [-hV] -o file [--band lo:hi|none] [--by column] [--grid]\n"
"                [--height pixels] [--log] [--logy] [--order key] [--title text]\n"
"                [--waterfall] [--width pixels] [-x column -y column[,column...]]\n"
"                [--xrange lo:hi] [--yrange lo:hi] [file ...]\n"
"       railplot [options] -o file store.h5 [record ...]\n"
"\n"
"  -o, --output FILE     picture to write: .png, .svg or .pdf\n"
"  -x, --x COLUMN        x-y mode: the x column\n"
"  -y, --y COLUMNS       x-y mode: the y columns, comma-separated\n"
"      --band LO:HI      shaded band (default: the peaks' band, or 400:1000)\n"
"      --by COLUMN       one curve per value of COLUMN (long format)\n"
"      --grid            one panel per record (default: overlaid)\n"
"      --height N        height of the picture (default 650, more in a grid)\n"
"      --log             logarithmic x axis\n"
"      --logy            logarithmic y axis (x-y mode)\n"
"      --order KEY       waterfall rows by this metadata (default speed_mps)\n"
"      --title TEXT      title (default: from the metadata)\n"
"      --waterfall       one row per record, the PSD in dB as colour\n"
"      --width N         width of the picture (default 1000, more in a grid)\n"
"      --xrange LO:HI    x range (default: the PSD, or to 1.5 x the peaks' band)\n"
"      --yrange LO:HI    y range (dB for PSD pictures)\n"
"  -h, --help            this help\n"
"  -V, --version         version\n");
	exit(cli_finish(CLI_EXIT_OK));
}

enum {
	OPT_BAND = 256, OPT_BY, OPT_GRID, OPT_HEIGHT, OPT_LOG, OPT_LOGY,
	OPT_ORDER, OPT_TITLE, OPT_WATERFALL, OPT_WIDTH, OPT_XRANGE, OPT_YRANGE
};

static const struct option longopts[] = {
	{ "band", required_argument, NULL, OPT_BAND },
	{ "by", required_argument, NULL, OPT_BY },
	{ "grid", no_argument, NULL, OPT_GRID },
	{ "height", required_argument, NULL, OPT_HEIGHT },
	{ "help", no_argument, NULL, 'h' },
	{ "log", no_argument, NULL, OPT_LOG },
	{ "logy", no_argument, NULL, OPT_LOGY },
	{ "order", required_argument, NULL, OPT_ORDER },
	{ "output", required_argument, NULL, 'o' },
	{ "title", required_argument, NULL, OPT_TITLE },
	{ "version", no_argument, NULL, 'V' },
	{ "waterfall", no_argument, NULL, OPT_WATERFALL },
	{ "width", required_argument, NULL, OPT_WIDTH },
	{ "x", required_argument, NULL, 'x' },
	{ "xrange", required_argument, NULL, OPT_XRANGE },
	{ "y", required_argument, NULL, 'y' },
	{ "yrange", required_argument, NULL, OPT_YRANGE },
	{ NULL, 0, NULL, 0 }
};

static int
read_stream(rail_figure *fig, const char *path)
{
	rail_reader *r;
	rail_block *b;
	FILE *f;
	int st, rc = 0;

	if ((f = cli_open(path)) == NULL) {
		cli_warn(path, "%s", rail_error());
		return -1;
	}
	if ((r = rail_reader_new(f, path)) == NULL) {
		cli_warn(path, "%s", rail_error());
		cli_close(f);
		return -1;
	}
	while ((st = rail_reader_next(r, &b)) == 1)
		if (rail_figure_add_from(fig, b, path) < 0) {
			cli_warn(path, "%s", rail_error());
			rc = -1;
			break;
		}
	if (st < 0) {
		cli_warn(NULL, "%s", rail_error());
		rc = -1;
	}
	rail_reader_free(r);
	cli_close(f);
	return rc;
}

/* The store's messages name the store; ours put it first already. */
static const char *
store_error(const char *store)
{
	const char *e = rail_error();
	size_t n = strlen(store);

	if (strncmp(e, store, n) == 0 && strncmp(e + n, ": ", 2) == 0)
		return e + n + 2;
	return e;
}

static int
has_table(char **t, size_t n, const char *name)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (strcmp(t[i], name) == 0)
			return 1;
	return 0;
}

/*
 * The campaign's summary (railmatch --summary: a record with a summary
 * table and no psd), when the store has one: its fixed wavelengths tell
 * which peaks of the named records lie on them (railplot(1)).
 */
static int
read_summary(rail_figure *fig, const char *store)
{
	char **all = NULL, **tabs;
	size_t nall = 0, ntab, i, t;
	int rc = 0, done = 0;
	rail_block *b;

	if (rail_store_records(store, &all, &nall) < 0) {
		cli_warn(store, "%s", store_error(store));
		return -1;
	}
	for (i = 0; i < nall; i++) {
		if (!done && rail_store_tables(store, all[i], &tabs,
		    &ntab) == 0) {
			if (has_table(tabs, ntab, "summary") &&
			    !has_table(tabs, ntab, "psd")) {
				done = 1;
				if ((b = rail_store_get(store, all[i],
				    "summary")) == NULL ||
				    rail_figure_add_from(fig, b, store) < 0) {
					cli_warn(store, "%s", store_error(store));
					rc = -1;
				}
			}
			for (t = 0; t < ntab; t++)
				free(tabs[t]);
			free(tabs);
		}
		free(all[i]);
	}
	free(all);
	return rc;
}

/*
 * The psd, peaks and matches tables of the named records, or of every
 * record that has a psd (records without one, such as railmatch's
 * campaign summary, are not pictures and are passed over), and the
 * campaign's summary; a record named that has no psd is refused, unless
 * summary (a scatter) and it is the summary.
 */
/* The inputs, for a message about what they hold: "-" for standard input,
 * a store (its record names are not files), or the files joined by ", ". */
static void
inputs_name(char *buf, size_t size, int argc, char **argv, int store)
{
	size_t len = 0;
	int i, n = store ? 1 : argc;

	snprintf(buf, size, "%s", argc == 0 ? "-" : "");
	for (i = 0; i < n && len < size; i++)
		len += (size_t)snprintf(buf + len, size - len, "%s%s",
		    i > 0 ? ", " : "", argv[i]);
	if (len >= size && size > 4)
		memcpy(buf + size - 4, "...", 4);
}

/* Draw fig into out, with the notes of what was left out; an error on
 * what the inputs hold names the inputs, any other the picture. */
static int
render(rail_figure *fig, const char *out, const rail_plot_opts *o,
    int argc, char **argv)
{
	const char *note, *src;
	char names[1024];
	size_t k;
	int rc;

	rc = rail_figure_render(fig, out, o);
	for (k = 0; k < rail_figure_nnotes(fig); k++) {
		note = rail_figure_note(fig, k, &src);
		cli_warn(src, "%s", note);
	}
	if (rc < 0 && rail_figure_input_error(fig)) {
		inputs_name(names, sizeof names, argc, argv,
		    argc > 0 && rail_is_store(argv[0]));
		cli_warn(names, "%s", rail_error());
	} else if (rc < 0)
		cli_warn(out, "%s", rail_error());
	return rc;
}

static int
read_store(rail_figure *fig, const char *store, char **names, size_t n,
    int summary)
{
	static const char *const tables[] = { "psd", "peaks", "matches",
	    "predictions" };
	char **all = NULL, **tabs;
	size_t nall = 0, ntab, i, t, ndrawn = 0;
	int named = n > 0, rc = 0, got = 0;
	rail_block *b;

	if (!named) {
		if (rail_store_records(store, &all, &nall) < 0) {
			cli_warn(store, "%s", store_error(store));
			return -1;
		}
		names = all;
		n = nall;
	}
	for (i = 0; i < n; i++) {
		if (rail_store_tables(store, names[i], &tabs, &ntab) < 0) {
			cli_warn(store, "%s", store_error(store));
			rc = -1;
			continue;
		}
		if ((summary || !named) && has_table(tabs, ntab, "summary") &&
		    !has_table(tabs, ntab, "psd")) {
			/* The campaign's fixed wavelengths, for the lines of
			 * a speed scatter and the peaks on them. */
			got = 1;
			if ((b = rail_store_get(store, names[i], "summary")) ==
			    NULL || rail_figure_add_from(fig, b, store) < 0) {
				cli_warn(store, "%s", store_error(store));
				rc = -1;
			}
		} else if (!has_table(tabs, ntab, "psd")) {
			if (named) {
				cli_warn(store, "%s: no psd table", names[i]);
				rc = -1;
			}
		} else {
			for (t = 0; t < 4; t++) {
				if (!has_table(tabs, ntab, tables[t]))
					continue;
				if ((b = rail_store_get(store, names[i],
				    tables[t])) == NULL ||
				    rail_figure_add_from(fig, b, store) < 0) {
					cli_warn(store, "%s", store_error(store));
					rc = -1;
				}
			}
			ndrawn++;
		}
		for (t = 0; t < ntab; t++)
			free(tabs[t]);
		free(tabs);
	}
	if (named && !got && rc == 0 && read_summary(fig, store) < 0)
		rc = -1;
	if (!named && ndrawn == 0) {
		cli_warn(store, nall == 0 ? "no records" :
		    "no record has a psd table");
		rc = -1;
	}
	for (i = 0; i < nall; i++)
		free(all[i]);
	free(all);
	return rc;
}

static void
range(const char *opt, const char *arg, const char *unit, double *lo,
    double *hi)
{
	if (rail_band_parse(arg, unit, lo, hi) < 0)
		cli_usage_error("%s: %s", opt, rail_error());
	/* An axis of -1e308 to 1e308 is as wide as no number. */
	if (!isfinite(*hi - *lo))
		cli_usage_error("%s: %s is wider than a number can hold", opt,
		    arg);
}

int
main(int argc, char **argv)
{
	rail_plot_opts o;
	rail_figure *fig;
	const char *out = NULL;
	char *ylist = NULL, *p, **ycols = NULL;
	size_t ny = 0;
	int ch, i, status = CLI_EXIT_OK;

	cli_init("railplot");
	rail_plot_opts_init(&o);
	while ((ch = getopt_long(argc, argv, ":ho:Vx:y:", longopts, NULL)) !=
	    -1) {
		switch (ch) {
		case 'h':
			usage();
			break;
		case 'o':
			out = optarg;
			break;
		case 'V':
			cli_version();
			break;
		case 'x':
			o.xcol = optarg;
			break;
		case 'y':
			ylist = optarg;
			break;
		case OPT_BAND:
			if (strcmp(optarg, "none") == 0)
				o.band_lo = o.band_hi = 0;
			else
				range("--band", optarg, "Hz", &o.band_lo,
				    &o.band_hi);
			break;
		case OPT_BY:
			o.by = optarg;
			break;
		case OPT_GRID:
			o.grid = 1;
			break;
		case OPT_HEIGHT:
			o.height = (int)cli_long("--height", optarg,
			    RAIL_PLOT_MIN, RAIL_PLOT_MAX);
			break;
		case OPT_LOG:
			o.logx = 1;
			break;
		case OPT_LOGY:
			o.logy = 1;
			break;
		case OPT_ORDER:
			o.order = optarg;
			break;
		case OPT_TITLE:
			o.title = optarg;
			break;
		case OPT_WATERFALL:
			o.waterfall = 1;
			break;
		case OPT_WIDTH:
			o.width = (int)cli_long("--width", optarg,
			    RAIL_PLOT_MIN, RAIL_PLOT_MAX);
			break;
		case OPT_XRANGE:
			range("--xrange", optarg, "", &o.xlo, &o.xhi);
			break;
		case OPT_YRANGE:
			range("--yrange", optarg, "", &o.ylo, &o.yhi);
			break;
		default:
			cli_bad_option(argv, ch);
		}
	}
	argc -= optind;
	argv += optind;
	if (out == NULL)
		cli_usage_error("no output named (-o FILE.png|.svg|.pdf)");
	if (rail_plot_device(out) == NULL)
		cli_usage_error("-o: %s", rail_error());
	if ((o.xcol == NULL) != (ylist == NULL))
		cli_usage_error("-x and -y go together");
	if (o.by != NULL && o.xcol == NULL)
		cli_usage_error("--by needs -x and -y");
	if (o.logy && o.xcol == NULL)
		cli_usage_error("--logy needs -x and -y (a PSD picture is in "
		    "dB already)");
	if (o.waterfall && (o.xcol != NULL || o.grid || o.logx))
		cli_usage_error("--waterfall excludes -x, --grid and --log");
	if (o.order != NULL && !o.waterfall)
		cli_usage_error("--order needs --waterfall");
	if (o.logx && isfinite(o.xlo) && o.xlo <= 0)
		cli_usage_error("--xrange: a logarithmic axis needs LO > 0");
	if (o.logy && isfinite(o.ylo) && o.ylo <= 0)
		cli_usage_error("--yrange: a logarithmic axis needs LO > 0");
	if (ylist != NULL) {
		for (p = strtok(ylist, ","); p != NULL; p = strtok(NULL, ",")) {
			if ((ycols = rail_realloc(ycols, (ny + 1) *
			    sizeof *ycols)) == NULL)
				cli_out_of_memory();
			ycols[ny++] = p;
		}
		if (ny == 0)
			cli_usage_error("-y: no column named");
		o.ycols = (const char *const *)ycols;
		o.nycols = ny;
	}

	if ((fig = rail_figure_new()) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (argc > 0 && rail_is_store(argv[0])) {
		if (read_store(fig, argv[0], argv + 1, (size_t)(argc - 1),
		    o.xcol != NULL) < 0)
			status = CLI_EXIT_DATA;
	} else if (argc == 0) {
		if (read_stream(fig, "-") < 0)
			status = CLI_EXIT_DATA;
	} else {
		for (i = 0; i < argc; i++)
			if (read_stream(fig, argv[i]) < 0)
				status = CLI_EXIT_DATA;
	}
	if (rail_figure_nblocks(fig) == 0) {
		if (status == CLI_EXIT_OK)
			cli_warn(NULL, "no tables to plot");
		status = CLI_EXIT_DATA;
	} else if (render(fig, out, &o, argc, argv) < 0)
		status = CLI_EXIT_DATA;
	rail_figure_free(fig);
	free(ycols);
	return cli_finish(status);
}
