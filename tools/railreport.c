/*
 * railreport: the campaign as an engineer reads it -- each measured peak
 * of each record and what explains it, then the campaign summary -- from a
 * store or from rail streams, as text or as one HTML file (-o FILE.html).
 */
#include <errno.h>
#include <fnmatch.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "atomicfile.h"
#include "cli.h"
#include "files.h"
#include "report.h"
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railreport [-hV] [-o file] [-r glob ...] [-t title] [store | file ...]\n"
    "  -o, --output FILE   write there: HTML when FILE ends in .html or .htm,\n"
    "                      else text (default: text on standard output)\n"
    "  -r, --record GLOB   only the records whose names match (repeatable)\n"
    "  -t, --title TEXT    the title of the HTML page\n"
    "  -h, --help          this help\n"
    "  -V, --version       the version\n";

static const char **globs;
static size_t nglobs;

static int
selected(const char *record)
{
	size_t i;

	if (nglobs == 0)
		return 1;
	for (i = 0; i < nglobs; i++)
		if (fnmatch(globs[i], record, 0) == 0)
			return 1;
	return 0;
}

/* The blocks of the input being read that were given before (counted
 * once), and the first of them, for one line per input. */
static size_t ndup;
static char dup_first[576];

static int
add_block(rail_report *rp, rail_block *b, const char *name)
{
	char t[64], rec[448];
	int rc;

	snprintf(t, sizeof t, "%s", rail_block_table(b));
	if (!selected(rail_block_record(b)) && strcmp(t, "fit") != 0 &&
	    strcmp(t, "summary") != 0) {
		rail_block_free(b);
		return 0;
	}
	snprintf(rec, sizeof rec, "%s", rail_block_record(b));
	if ((rc = rail_report_add(rp, b)) < 0) {
		cli_warn(name, "%s", rail_error());
		return 1;
	}
	if (rc == 1 && ndup++ == 0)
		snprintf(dup_first, sizeof dup_first, "record %s: its %s block",
		    rec, t);
	return 0;
}

/* One line for the blocks of input name given before. */
static void
dup_note(const char *name)
{
	if (ndup == 1)
		cli_warn(name, "%s is given twice: counted once", dup_first);
	else if (ndup > 1)
		cli_warn(name, "%s and %zu more are given twice: each counted "
		    "once", dup_first, ndup - 1);
	ndup = 0;
}

static int
read_store(rail_report *rp, const char *store)
{
	static const char *const want[] = { "psd", "peaks", "matches",
	    "predictions", "fit", "summary" };
	char **names, **tabs;
	size_t n, nt, i, j, k;
	int status = 0;

	if (rail_store_records(store, &names, &n) < 0) {
		cli_warn(store, "%s", rail_error());
		return 1;
	}
	for (i = 0; i < n; i++) {
		/* The campaign's fit and summary whatever --record says. */
		if (!selected(names[i]) && strcmp(names[i], "campaign") != 0)
			continue;
		if (rail_store_tables(store, names[i], &tabs, &nt) < 0) {
			cli_warn(store, "%s", rail_error());
			status = 1;
			continue;
		}
		for (j = 0; j < nt; j++)
			for (k = 0; k < sizeof want / sizeof want[0]; k++) {
				rail_block *b;

				if (strcmp(tabs[j], want[k]) != 0)
					continue;
				if ((b = rail_store_get(store, names[i],
				    tabs[j])) == NULL) {
					cli_warn(store, "%s", rail_error());
					status = 1;
					continue;
				}
				status |= add_block(rp, b, store);
			}
		for (j = 0; j < nt; j++)
			free(tabs[j]);
		free(tabs);
	}
	dup_note(store);
	for (i = 0; i < n; i++)
		free(names[i]);
	free(names);
	return status;
}

static int
read_stream(rail_report *rp, const char *name, FILE *f)
{
	rail_reader *r;
	rail_block *b;
	int rc, status = 0;

	if ((r = rail_reader_new(f, name)) == NULL) {
		cli_warn(name, "%s", rail_error());
		return 1;
	}
	while ((rc = rail_reader_next(r, &b)) > 0)
		status |= add_block(rp, b, name);
	dup_note(name);
	if (rc < 0) {
		/* The reader's message names the input and the line. */
		cli_warn(NULL, "%s", rail_error());
		status = 1;
	}
	rail_reader_free(r);
	return status;
}

static int
is_html(const char *path)
{
	const char *dot = strrchr(path, '.');

	return dot != NULL && strchr(dot, '/') == NULL &&
	    (strcasecmp(dot, ".html") == 0 || strcasecmp(dot, ".htm") == 0);
}

/* Write into a new file beside path, renamed over it when whole. */
static int
write_output(rail_report *rp, const char *path, const char *title)
{
	char tmp[4096];
	FILE *f;
	int rc;

	if (rail_file_tmp_beside(path, tmp, sizeof tmp) < 0) {
		cli_warn(path, "%s", rail_error());
		return 1;
	}
	if ((f = fopen(tmp, "w")) == NULL) {
		cli_warn(path, "%s", strerror(errno));
		remove(tmp);
		return 1;
	}
	rc = is_html(path) ? rail_report_html(rp, f, title) :
	    rail_report_text(rp, f);
	if (fclose(f) != 0 && rc == 0)
		rc = rail_fail("%s", strerror(errno));
	if (rc == 0)
		rc = rail_file_commit(tmp, path, RAIL_FILE_SYNC);
	if (rc != 0) {
		remove(tmp);
		cli_warn(path, "%s", rail_error());
		return 1;
	}
	/* Said on the page too. */
	if (rail_report_psd_note(rp) != NULL)
		cli_warn(path, "%s", rail_report_psd_note(rp));
	return 0;
}

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "output", required_argument, NULL, 'o' },
		{ "record", required_argument, NULL, 'r' },
		{ "title", required_argument, NULL, 't' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	const char *out = NULL, *title = NULL;
	rail_report *rp;
	int ch, i, rc, nread = 0, status = 0;
	FILE *f;

	cli_init("railreport");
	if ((globs = rail_calloc((size_t)argc + 1, sizeof *globs)) == NULL)
		cli_out_of_memory();
	while ((ch = getopt_long(argc, argv, ":ho:r:t:V", longopts, NULL)) !=
	    -1) {
		switch (ch) {
		case 'h':
			fputs(usage_text, stdout);
			return cli_finish(CLI_EXIT_OK);
		case 'o':
			out = optarg;
			break;
		case 'r':
			globs[nglobs++] = optarg;
			break;
		case 't':
			title = optarg;
			break;
		case 'V':
			cli_version();
		default:
			cli_bad_option(argv, ch);
		}
	}
	argc -= optind;
	argv += optind;
	if (title != NULL && (out == NULL || !is_html(out)))
		cli_usage_error("--title: for an HTML report (-o FILE.html)");
	if ((rp = rail_report_new()) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (argc == 0) {
		rc = read_stream(rp, "-", stdin);
		status |= rc;
		nread += rc == 0;
	}
	for (i = 0; i < argc; i++) {
		if (rail_is_store(argv[i])) {
			rc = read_store(rp, argv[i]);
			status |= rc;
			nread += rc == 0;
			continue;
		}
		if ((f = cli_open(argv[i])) == NULL) {
			cli_warn(argv[i], "%s", rail_error());
			status = 1;
			continue;
		}
		rc = read_stream(rp, argv[i], f);
		status |= rc;
		nread += rc == 0;
		cli_close(f);
	}
	if (rail_report_nconflicts(rp) > 0) {
		/* Which of two blocks is the record, the report cannot tell. */
		cli_warn(NULL, "no report: %zu block%s of a record name given "
		    "before, with other content", rail_report_nconflicts(rp),
		    rail_report_nconflicts(rp) == 1 ? "" : "s");
		rail_report_free(rp);
		free(globs);
		return cli_finish(CLI_EXIT_DATA);
	}
	if (rail_report_nmatched(rp) == 0) {
		if (nglobs > 0 && rail_report_nrecords(rp) == 0) {
			/* The inputs and the patterns, to see the typo. */
			for (i = 0; i < argc; i++)
				cli_warn(argv[i], "no record matches --record "
				    "'%s'%s", globs[0], nglobs > 1 ? " (nor the "
				    "other patterns)" : "");
			if (argc == 0)
				cli_warn("-", "no record matches --record "
				    "'%s'%s", globs[0], nglobs > 1 ? " (nor the "
				    "other patterns)" : "");
		}
		else if (nread > 0 || status == 0)
			/* Not when no input could be read: its error said it. */
			cli_warn(NULL, "no matches table in the input (run "
			    "railpeaks | railmatch first)");
		rail_report_free(rp);
		free(globs);
		return cli_finish(CLI_EXIT_DATA);
	}
	if (out != NULL)
		status |= write_output(rp, out, title);
	else if (rail_report_text(rp, stdout) < 0) {
		cli_warn("stdout", "%s", rail_error());
		status = 1;
	}
	rail_report_free(rp);
	free(globs);
	return cli_finish(status ? CLI_EXIT_DATA : CLI_EXIT_OK);
}
