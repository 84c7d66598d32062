/*
 * railstore: list, export, fill, merge, pack and check HDF5 survey stores
 * (rail-store(5)).  Everything is done by the store functions of librail.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "store.h"
#include "stream.h"

static const char usage_text[] =
    "usage: railstore [-hV] command [argument ...]\n"
    "       railstore ls STORE\n"
    "       railstore export STORE RECORD [TABLE]\n"
    "       railstore export -a STORE [TABLE]\n"
    "       railstore export --format csv|tsv|stream [--with KEY,...] STORE TABLE\n"
    "                        [RECORD ...]\n"
    "       railstore put STORE [FILE ...]\n"
    "       railstore merge -o OUT SHARD ...\n"
    "       railstore pack -o OUT STORE\n"
    "       railstore check [--inputs LIST | --inputs0 LIST] STORE\n"
    "\n"
    "  -a, --all          export: every record\n"
    "      --format=F     export: one TABLE of the records as a tidy csv or tsv\n"
    "                     table (the record on every row), or as a stream\n"
    "      --with=KEYS    export --format csv|tsv: metadata columns (speed_mps,...)\n"
    "      --inputs=LIST  check: each recording named in LIST (a line each, - for\n"
    "                     stdin) has a record with psd, peaks and matches; those\n"
    "                     that have not are written to stdout\n"
    "      --inputs0=LIST check --inputs with names ended by NUL bytes\n"
    "  -o, --output=FILE  merge, pack: the store or file to write\n"
    "  -h, --help         show this help and exit\n"
    "  -V, --version      show the version and exit\n";

enum { OPT_FORMAT = 256, OPT_WITH, OPT_INPUTS, OPT_INPUTS0 };

static const struct option longopts[] = {
	{ "all", no_argument, NULL, 'a' },
	{ "format", required_argument, NULL, OPT_FORMAT },
	{ "with", required_argument, NULL, OPT_WITH },
	{ "help", no_argument, NULL, 'h' },
	{ "inputs", required_argument, NULL, OPT_INPUTS },
	{ "inputs0", required_argument, NULL, OPT_INPUTS0 },
	{ "output", required_argument, NULL, 'o' },
	{ "version", no_argument, NULL, 'V' },
	{ NULL, 0, NULL, 0 }
};

static void
free_names(char **v, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		free(v[i]);
	free(v);
}

/* One field of an ls line, escaped so that the line keeps its columns. */
static int
put_field(const char *sep, const char *s, int isname)
{
	char *e = rail_store_field(s, isname);

	if (e == NULL)
		return -1;
	printf("%s%s", sep, e);
	free(e);
	return 0;
}

struct ls_state {
	int status;
};

/* One line per record: name, source, channel, tables. */
static int
ls_one(void *arg, const char *record, const rail_block *m,
    const char *const *tabs, size_t nt)
{
	struct ls_state *st = arg;
	const char *src, *ch;
	size_t j;
	int rc;

	if (m == NULL) {
		cli_warn(NULL, "%s", rail_error());
		st->status = CLI_EXIT_DATA;
		return 0;
	}
	src = rail_block_get(m, "source");
	ch = rail_block_get(m, "channel");
	rc = put_field("", record, 1);
	rc |= put_field("\t", src ? src : "-", 0);
	rc |= put_field("\t", ch ? ch : "-", 0);
	putchar('\t');
	for (j = 0; j < nt; j++)
		rc |= put_field(j ? "," : "", tabs[j], 0);
	putchar('\n');
	if (rc != 0) {
		cli_warn(NULL, "%s", rail_error());
		st->status = CLI_EXIT_DATA;
	}
	/* A failed write (a full disk) ends the listing. */
	return ferror(stdout) ? -1 : 0;
}

static int
cmd_ls(int argc, char **argv)
{
	struct ls_state st = { CLI_EXIT_OK };

	if (argc != 1)
		cli_usage_error("ls: one store expected");
	if (rail_store_list(argv[0], ls_one, &st) < 0) {
		if (!ferror(stdout))
			cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	return st.status;
}

/* export_one's result when standard output fails: nothing more to do. */
#define EXPORT_WRITE_FAILED (-1)

/*
 * The tables of one record (or the one named table), all read from one
 * open file (rail_store_get_record), so that a writer replacing the record
 * meanwhile cannot mix two versions.  With skip_missing (export -a TABLE),
 * a record without the table is no error.
 */
static int
export_one(const char *store, const char *record, const char *table,
    int skip_missing)
{
	rail_block **tabs;
	size_t nt, j;
	int status = CLI_EXIT_OK, found = 0;

	if (rail_store_get_record(store, record, &tabs, &nt) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	for (j = 0; j < nt; j++) {
		if (table != NULL && strcmp(rail_block_table(tabs[j]),
		    table) != 0)
			continue;
		found = 1;
		if (status != EXPORT_WRITE_FAILED &&
		    rail_block_write(stdout, tabs[j]) < 0) {
			cli_warn_stdout(rail_error());
			status = EXPORT_WRITE_FAILED;
		}
	}
	for (j = 0; j < nt; j++)
		rail_block_free(tabs[j]);
	free(tabs);
	if (table != NULL && !found && !skip_missing) {
		cli_warn(NULL, "%s: record %s has no table %s", store, record,
		    table);
		return CLI_EXIT_DATA;
	}
	return status;
}

/*
 * export --format: one table of many records as one tidy table.  csv
 * quotes a field as RFC 4180 says (in double quotes, a quote doubled) when
 * it holds a comma, a quote or a line break; tsv cannot quote, so a field
 * is written as railstore ls writes it (control bytes as %XX; '%' and bytes
 * not UTF-8 as %XX but in record names, which are escaped already) and
 * '#' as %23.  In both, a text cell a spreadsheet would run as a formula
 * is neutralised (formula_like).  The header
 * is record, the --with keys, then the columns of the first record's table;
 * numbers in the stream's shortest exact form, nan as nan.
 */
enum { FMT_CSV, FMT_TSV, FMT_STREAM };

struct tidy {
	int fmt;
	char **with;		/* the metadata keys */
	size_t nwith;
	char **cols;		/* the header's columns, from the first table */
	size_t ncols;
	long *map;		/* column of the current table for each, or -1 */
	const char *store;	/* for the messages */
	long kind;		/* the header's column kind, or -1 */
	size_t *found;		/* records with each --with key */
};

/*
 * A text cell that a spreadsheet would take for a formula (OWASP, "CSV
 * Injection": one that begins with '=', '+', '-', '@', a tab or a
 * carriage return) gets a '\'' before it, and so does one that begins
 * with '\'' already, so that removing one leading '\'' from every text
 * cell that has one gives the text back exactly.  A cell that reads
 * whole as a decimal number (rail_parse_double: "-3.5", "+1e3", "-inf")
 * is a number, and stays one.
 */
static int
formula_like(const char *s)
{
	double v;

	return *s != '\0' && strchr("=+-@\t\r'", *s) != NULL &&
	    rail_parse_double(s, &v) < 0;
}

static void
tidy_field(const struct tidy *t, const char *s, int isname)
{
	char *e;

	if (t->fmt == FMT_TSV) {
		/* A record name is escaped already (rail-store(5)): not
		 * again. */
		if ((e = rail_store_field(s, isname)) != NULL) {
			if (formula_like(e))
				putchar('\'');
			/* '#' as %23 too, so that no field starts a comment
			 * for numpy.genfromtxt ('%' is an escape already). */
			for (s = e; *s != '\0'; s++)
				if (*s == '#')
					fputs("%23", stdout);
				else
					putchar(*s);
			free(e);
		}
		return;
	}
	if (strpbrk(s, ",\"\r\n") == NULL) {
		if (formula_like(s))
			putchar('\'');
		fputs(s, stdout);
		return;
	}
	putchar('"');
	if (formula_like(s))
		putchar('\'');
	for (; *s != '\0'; s++) {
		if (*s == '"')
			putchar('"');
		putchar(*s);
	}
	putchar('"');
}

/* Split "a,b,c" into t->with; an empty key is a usage error. */
static int
tidy_with(struct tidy *t, const char *list)
{
	const char *p = list, *q;

	if (list == NULL)
		return 0;
	if ((t->with = rail_calloc(strlen(list) + 1, sizeof *t->with)) ==
	    NULL)
		return -1;
	for (;;) {
		q = strchr(p, ',');
		if (q == NULL)
			q = p + strlen(p);
		if (q == p)
			cli_usage_error("--with: '%s': an empty key", list);
		if ((t->with[t->nwith] = rail_malloc((size_t)(q - p) + 1)) ==
		    NULL)
			return -1;
		memcpy(t->with[t->nwith], p, (size_t)(q - p));
		t->with[t->nwith][q - p] = '\0';
		/* A header names each column once (pandas renames a second
		 * one, and reads the wrong column by the name). */
		if (strcmp(t->with[t->nwith], "record") == 0)
			cli_usage_error("--with: 'record' is a column already");
		for (size_t j = 0; j < t->nwith; j++)
			if (strcmp(t->with[j], t->with[t->nwith]) == 0)
				cli_usage_error("--with: '%s' given twice",
				    t->with[j]);
		t->nwith++;
		if (*q == '\0')
			return 0;
		p = q + 1;
	}
}

/* A --with key that is a column of the table (or its kind_name) is a
 * usage error, said before the header is written. */
static void
with_clash(const struct tidy *t, const rail_block *b)
{
	size_t i;

	for (i = 0; i < t->nwith; i++)
		if (rail_block_find_column(b, t->with[i]) >= 0 ||
		    (strcmp(t->with[i], "kind_name") == 0 &&
		    rail_block_find_column(b, "kind") >= 0))
			cli_usage_error("--with: '%s' is a column of table %s "
			    "already", t->with[i], rail_block_table(b));
}

/* The header, from the first table written. */
static int
tidy_header(struct tidy *t, const rail_block *b)
{
	char sep = t->fmt == FMT_CSV ? ',' : '\t';
	size_t j;

	t->ncols = rail_block_ncols(b);
	if ((t->cols = rail_calloc(t->ncols + 1, sizeof *t->cols)) == NULL ||
	    (t->map = rail_calloc(t->ncols + 1, sizeof *t->map)) == NULL)
		return -1;
	for (j = 0; j < t->ncols; j++)
		if ((t->cols[j] = rail_strdup(rail_block_column_name(b, j))) ==
		    NULL)
			return -1;
	with_clash(t, b);
	tidy_field(t, "record", 0);
	for (j = 0; j < t->nwith; j++) {
		putchar(sep);
		tidy_field(t, t->with[j], 0);
	}
	t->kind = -1;
	for (j = 0; j < t->ncols; j++) {
		putchar(sep);
		tidy_field(t, t->cols[j], 0);
		if (strcmp(t->cols[j], "kind") == 0)
			t->kind = (long)j;
	}
	/* A kind code's name (the table's kind_N metadata) in words. */
	if (t->kind >= 0) {
		putchar(sep);
		tidy_field(t, "kind_name", 0);
	}
	putchar('\n');
	return 0;
}

/* The rows of one record's table; a column the header lacks is left out
 * (said once per record), one it has and the table lacks is nan. */
static int
tidy_rows(struct tidy *t, const char *record, const rail_block *b)
{
	char sep = t->fmt == FMT_CSV ? ',' : '\t', num[40];
	size_t i, j, n = rail_block_nrows(b), used = 0;
	const char **val;

	for (j = 0; j < t->ncols; j++) {
		t->map[j] = rail_block_find_column(b, t->cols[j]);
		used += t->map[j] >= 0;
	}
	if (used < rail_block_ncols(b))
		cli_warn(t->store, "record %s: table %s has columns the first "
		    "record's has not; left out", record, rail_block_table(b));
	if ((val = rail_calloc(t->nwith + 1, sizeof *val)) == NULL)
		return -1;
	for (j = 0; j < t->nwith; j++) {
		val[j] = rail_block_get(b, t->with[j]);
		if (val[j] == NULL)
			val[j] = "";
		else
			t->found[j]++;
	}
	for (i = 0; i < n; i++) {
		tidy_field(t, record, 1);
		for (j = 0; j < t->nwith; j++) {
			putchar(sep);
			tidy_field(t, val[j], 0);
		}
		for (j = 0; j < t->ncols; j++) {
			putchar(sep);
			fputs(t->map[j] < 0 ? "nan" : rail_format_double(num,
			    sizeof num, rail_block_value(b, i,
			    (size_t)t->map[j])), stdout);
		}
		if (t->kind >= 0) {
			double k = t->map[t->kind] < 0 ? NAN :
			    rail_block_value(b, i, (size_t)t->map[t->kind]);
			const char *name = NULL;
			char key[40];

			if (isfinite(k) && fabs(k) < 1e9) {
				snprintf(key, sizeof key, "kind_%.0f", k);
				name = rail_block_get(b, key);
			}
			putchar(sep);
			tidy_field(t, name != NULL ? name : "", 0);
		}
		putchar('\n');
	}
	free(val);
	return 0;
}

static void
tidy_free(struct tidy *t)
{
	free_names(t->with, t->nwith);
	free_names(t->cols, t->ncols);
	free(t->map);
	free(t->found);
}

/* Does record have table?  -1 when the record cannot be read. */
static int
has_table(const char *store, const char *record, const char *table)
{
	char **tabs;
	size_t nt, j;
	int has = 0;

	if (rail_store_tables(store, record, &tabs, &nt) < 0)
		return -1;
	for (j = 0; j < nt; j++)
		has |= strcmp(tabs[j], table) == 0;
	free_names(tabs, nt);
	return has;
}

static int
export_tidy(int argc, char **argv, int all, const char *format,
    const char *with)
{
	struct tidy t;
	const char *store, *table;
	char **names = NULL, **recs;
	size_t n = 0, i, nout = 0;
	int status = CLI_EXIT_OK, given, has;

	memset(&t, 0, sizeof t);
	if (format == NULL)
		cli_usage_error("export: --with needs --format csv or tsv");
	if (strcmp(format, "csv") == 0)
		t.fmt = FMT_CSV;
	else if (strcmp(format, "tsv") == 0)
		t.fmt = FMT_TSV;
	else if (strcmp(format, "stream") == 0)
		t.fmt = FMT_STREAM;
	else
		cli_usage_error("--format: '%s': csv, tsv or stream expected",
		    format);
	if (all)
		cli_usage_error("export --format: -a is implied; name records "
		    "after TABLE to choose them");
	if (with != NULL && t.fmt == FMT_STREAM)
		cli_usage_error("--with: a stream carries all metadata; it is "
		    "for csv and tsv");
	if (argc < 2)
		cli_usage_error("export --format: STORE TABLE [RECORD ...] "
		    "expected");
	if (tidy_with(&t, with) < 0 || (t.found = rail_calloc(t.nwith + 1,
	    sizeof *t.found)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		tidy_free(&t);
		return CLI_EXIT_DATA;
	}
	store = argv[0];
	t.store = store;
	table = argv[1];
	given = argc > 2;
	if (given) {
		recs = argv + 2;
		n = (size_t)argc - 2;
	} else {
		if (rail_store_records(store, &names, &n) < 0) {
			cli_warn(NULL, "%s", rail_error());
			tidy_free(&t);
			return CLI_EXIT_DATA;
		}
		recs = names;
	}
	for (i = 0; i < n; i++) {
		rail_block *b;

		/* Every record named must have the table; of all records,
		 * those that have it. */
		if (!given && (has = has_table(store, recs[i], table)) <= 0) {
			if (has < 0) {
				cli_warn(NULL, "%s", rail_error());
				status = CLI_EXIT_DATA;
			}
			continue;
		}
		if ((b = rail_store_get(store, recs[i], table)) == NULL) {
			cli_warn(NULL, "%s", rail_error());
			status = CLI_EXIT_DATA;
			continue;
		}
		if (t.fmt == FMT_STREAM) {
			if (rail_block_write(stdout, b) < 0) {
				cli_warn_stdout(rail_error());
				status = CLI_EXIT_DATA;
			}
		} else if ((nout == 0 && tidy_header(&t, b) < 0) ||
		    tidy_rows(&t, recs[i], b) < 0) {
			cli_warn(NULL, "%s", rail_error());
			rail_block_free(b);
			status = CLI_EXIT_DATA;
			break;
		}
		nout++;
		rail_block_free(b);
	}
	if (nout == 0 && !given && status == CLI_EXIT_OK) {
		cli_warn(store, "no record has a table %s", table);
		status = CLI_EXIT_DATA;
	}
	/* A misspelt key is an empty column: say so. */
	for (i = 0; nout > 0 && t.fmt != FMT_STREAM && i < t.nwith; i++)
		if (t.found[i] == 0)
			cli_warn(store, "--with %s: no %s table exported has this "
			    "metadata (an empty column)", t.with[i], table);
	if (names != NULL)
		free_names(names, n);
	tidy_free(&t);
	return status;
}

static int
cmd_export(int argc, char **argv)
{
	char **names;
	size_t n, i;
	int all = 0, c, status = CLI_EXIT_OK, rc;
	const char *table, *format = NULL, *with = NULL;

	optind = 0;
	while ((c = getopt_long(argc, argv, "+:a", longopts, NULL)) != -1) {
		if (c == 'a')
			all = 1;
		else if (c == OPT_FORMAT)
			format = optarg;
		else if (c == OPT_WITH)
			with = optarg;
		else
			cli_bad_option(argv, c);
	}
	argc -= optind;
	argv += optind;
	if (format != NULL || with != NULL)
		return export_tidy(argc, argv, all, format, with);
	if (!all) {
		if (argc < 2 || argc > 3)
			cli_usage_error("export: STORE RECORD [TABLE] expected");
		rc = export_one(argv[0], argv[1], argc == 3 ? argv[2] : NULL,
		    0);
		return rc == EXPORT_WRITE_FAILED ? CLI_EXIT_DATA : rc;
	}
	if (argc < 1 || argc > 2)
		cli_usage_error("export -a: STORE [TABLE] expected");
	table = argc == 2 ? argv[1] : NULL;
	if (rail_store_records(argv[0], &names, &n) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	/*
	 * With -a, a record without that table is no error; one that cannot
	 * be read is.  A failed write (a full disk) stops everything, as in
	 * the other tools.
	 */
	for (i = 0; i < n; i++) {
		rc = export_one(argv[0], names[i], table, 1);
		if (rc == EXPORT_WRITE_FAILED) {
			status = CLI_EXIT_DATA;
			break;
		}
		if (rc != CLI_EXIT_OK)
			status = CLI_EXIT_DATA;
	}
	free_names(names, n);
	return status;
}

static char put_abs[4096];
static int put_status = CLI_EXIT_OK;

/* A block whose storing ended (rail_store_put_queued): passed on, or the
 * reason told (store messages begin with the store's name). */
static void
put_done(void *arg, rail_block *b, int rc)
{
	(void)arg;
	if (rc == 0 && rail_block_set(b, "store", put_abs) < 0)
		rc = -1;
	if (rc < 0) {
		cli_warn(NULL, "%s", rail_error());
		put_status = CLI_EXIT_DATA;
	} else
		cli_write_block(b);
	rail_block_free(b);
}

/*
 * Store the blocks of rail streams (psd blocks as records, other tables
 * under their record) and pass them on with the store's record names and
 * the store path, as railwelch -o does.
 */
static int
cmd_put(int argc, char **argv)
{
	const char *store;
	int i, status = CLI_EXIT_OK;

	if (argc < 1)
		cli_usage_error("put: STORE expected");
	store = argv[0];
	if (rail_store_abspath(store, put_abs, sizeof put_abs) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	for (i = 1; i < argc || (i == 1 && argc == 1); i++) {
		const char *path = i < argc ? argv[i] : "-";
		FILE *f = cli_open(path);
		rail_reader *r;
		rail_block *b;
		int rc;

		if (f == NULL) {
			cli_warn(path, "%s", rail_error());
			status = CLI_EXIT_DATA;
			continue;
		}
		if ((r = rail_reader_new(f, path)) == NULL) {
			cli_warn(path, "%s", rail_error());
			cli_close(f);
			status = CLI_EXIT_DATA;
			continue;
		}
		/* psd blocks are stored in groups (one index update for
		 * many records), the rest at once, all passed on in order. */
		while ((rc = rail_reader_next(r, &b)) == 1)
			rail_store_put_queued(store, b, put_done, NULL);
		if (rc < 0) {
			char *why = rail_strdup(rail_error());

			rail_store_flush();
			cli_warn(NULL, "%s", why != NULL ? why : rail_error());
			free(why);
			status = CLI_EXIT_DATA;
		}
		rail_reader_free(r);
		cli_close(f);
	}
	rail_store_flush();
	return put_status != CLI_EXIT_OK ? put_status : status;
}

static const char *
output_opt(int *argc, char ***argv, const char *cmd)
{
	const char *out = NULL;
	int c;

	optind = 0;
	while ((c = getopt_long(*argc, *argv, "+:o:", longopts, NULL)) != -1) {
		if (c == 'o')
			out = optarg;
		else
			cli_bad_option(*argv, c);
	}
	if (out == NULL)
		cli_usage_error("%s: -o OUT is required", cmd);
	*argc -= optind;
	*argv += optind;
	return out;
}

static void
merge_warn(void *arg, const char *record, const char *msg)
{
	cli_warn((const char *)arg, "record %s: warning: %s", record, msg);
}

static int
cmd_merge(int argc, char **argv)
{
	const char *out = output_opt(&argc, &argv, "merge");
	size_t added, skipped;
	int i, status = CLI_EXIT_OK;

	if (argc < 1)
		cli_usage_error("merge: at least one SHARD expected");
	for (i = 0; i < argc; i++) {
		if (rail_store_merge(out, argv[i], &added, &skipped,
		    merge_warn, argv[i]) < 0) {
			cli_warn(NULL, "%s", rail_error());
			status = CLI_EXIT_DATA;
			continue;
		}
		fprintf(stderr, "railstore: %s: %zu records added, %zu "
		    "already there\n", argv[i], added, skipped);
	}
	return status;
}

static int
cmd_pack(int argc, char **argv)
{
	const char *out = output_opt(&argc, &argv, "pack");

	if (argc != 1)
		cli_usage_error("pack: one STORE expected");
	if (rail_store_pack(argv[0], out) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	return CLI_EXIT_OK;
}

struct check_state {
	const char *store;
	char sep;		/* what ends a name of the inputs' list */
};

/* One finding; an input without a complete record is also written, as
 * given, to standard output (a list to run again). */
static void
check_report(void *arg, int kind, const char *what, const char *msg)
{
	const struct check_state *st = arg;

	switch (kind) {
	case RAIL_CHECK_DAMAGED:
	case RAIL_CHECK_INCOMPLETE:
		cli_warn(st->store, "%s%s: %s", what[0] == '.' ? "" :
		    "record ", what, msg);
		break;
	case RAIL_CHECK_INPUT:
		cli_warn(st->store, "input %s: %s", what, msg);
		fputs(what, stdout);
		putchar(st->sep);
		break;
	case RAIL_CHECK_BUSY:
		cli_warn(st->store, "note: %s", msg);
		break;
	default:
		cli_warn(st->store, "%s: note: %s", what, msg);
	}
}

/*
 * The names of the inputs' list: one a line (a carriage return before
 * the line feed dropped, empty lines skipped), or with sep '\0' ended by
 * NUL bytes; '-' is standard input.
 */
static char **
read_inputs(const char *list, char sep, size_t *n)
{
	FILE *f = cli_open(list);
	char *buf = NULL, **v = NULL, **nv;
	size_t cap = 0, len, nv_cap = 0;
	ssize_t got;

	*n = 0;
	if (f == NULL) {
		cli_warn(list, "%s", rail_error());
		return NULL;
	}
	while ((got = getdelim(&buf, &cap, sep, f)) > 0) {
		len = (size_t)got;
		if (len > 0 && buf[len - 1] == sep)
			buf[--len] = '\0';
		if (sep == '\n' && len > 0 && buf[len - 1] == '\r')
			buf[--len] = '\0';
		if (len == 0)
			continue;
		if (strlen(buf) != len) {
			cli_warn(list, "a NUL byte in a name (give --inputs0 "
			    "for a list of NUL-terminated names)");
			break;
		}
		if (*n + 1 >= nv_cap) {
			nv_cap = nv_cap ? 2 * nv_cap : 64;
			if ((nv = rail_realloc(v, nv_cap * sizeof *v)) == NULL) {
				cli_warn(list, "%s", rail_error());
				break;
			}
			v = nv;
		}
		if ((v[*n] = rail_strdup(buf)) == NULL) {
			cli_warn(list, "%s", rail_error());
			break;
		}
		v[++*n] = NULL;
	}
	if (ferror(f) || !feof(f)) {
		if (ferror(f))
			cli_warn(list, "%s", strerror(errno));
		free_names(v, *n);
		v = NULL;
	} else if (v == NULL)
		v = rail_calloc(1, sizeof *v);
	free(buf);
	cli_close(f);
	return v;
}

static int
cmd_check(int argc, char **argv)
{
	struct rail_check_counts n;
	struct check_state st = { NULL, '\n' };
	const char *list = NULL;
	char **inputs = NULL;
	size_t ni = 0;
	int c, rc;

	optind = 0;
	while ((c = getopt_long(argc, argv, "+:", longopts, NULL)) != -1) {
		if (c == OPT_INPUTS || c == OPT_INPUTS0) {
			if (list != NULL)
				cli_usage_error("check: one list of inputs "
				    "(--inputs or --inputs0, once)");
			list = optarg;
			st.sep = c == OPT_INPUTS0 ? '\0' : '\n';
		} else if (c == '?' || c == ':')
			cli_bad_option(argv, c);
		else	/* another command's option */
			cli_usage_error("check: its options are --inputs and "
			    "--inputs0");
	}
	argc -= optind;
	argv += optind;
	if (argc != 1)
		cli_usage_error("check: one STORE expected");
	st.store = argv[0];
	if (list != NULL && (inputs = read_inputs(list, st.sep, &ni)) == NULL)
		return CLI_EXIT_DATA;
	rc = rail_store_check_complete(argv[0], (const char *const *)inputs,
	    ni, check_report, &st, &n);
	if (rc < 0) {
		size_t i;

		/* A store that cannot be read (not made yet: every task
		 * failed) has no complete record of any input. */
		cli_warn(NULL, "%s", rail_error());
		for (i = 0; i < ni; i++) {
			fputs(inputs[i], stdout);
			putchar(st.sep);
		}
		free_names(inputs, ni);
		return CLI_EXIT_DATA;
	}
	free_names(inputs, ni);
	/* With a list, standard output is the inputs to run again alone. */
	if (list != NULL)
		cli_warn(argv[0], "%zu records, %zu damaged, %zu incomplete; "
		    "%zu of %zu inputs without a complete record", n.records,
		    n.damaged, n.incomplete, n.inputs_incomplete, ni);
	else
		printf("%s: %zu records, %zu damaged, %zu incomplete\n",
		    argv[0], n.records, n.damaged, n.incomplete);
	if (fflush(stdout) != 0 || ferror(stdout)) {
		cli_warn_stdout(strerror(errno));
		return CLI_EXIT_DATA;
	}
	return n.damaged > 0 || n.inputs_incomplete > 0 ? CLI_EXIT_DATA :
	    CLI_EXIT_OK;
}

int
main(int argc, char **argv)
{
	int c;
	const char *cmd;

	cli_init("railstore");
	while ((c = getopt_long(argc, argv, "+:hV", longopts, NULL)) != -1) {
		switch (c) {
		case 'h':
			fputs(usage_text, stdout);
			return cli_finish(CLI_EXIT_OK);
		case 'V':
			cli_version();
		default:
			cli_bad_option(argv, c);
		}
	}
	argc -= optind;
	argv += optind;
	if (argc < 1)
		cli_usage_error("a command is required (ls, export, put, "
		    "merge, pack, check)");
	cmd = argv[0];
	if (strcmp(cmd, "ls") == 0)
		return cli_finish(cmd_ls(argc - 1, argv + 1));
	if (strcmp(cmd, "export") == 0)
		return cli_finish(cmd_export(argc, argv));
	if (strcmp(cmd, "put") == 0)
		return cli_finish(cmd_put(argc - 1, argv + 1));
	if (strcmp(cmd, "merge") == 0)
		return cli_finish(cmd_merge(argc, argv));
	if (strcmp(cmd, "pack") == 0)
		return cli_finish(cmd_pack(argc, argv));
	if (strcmp(cmd, "check") == 0)
		return cli_finish(cmd_check(argc, argv));
	cli_usage_error("unknown command '%s'", cmd);
}
