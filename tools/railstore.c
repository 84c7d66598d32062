/*
 * railstore: list, export, fill, merge, pack and check HDF5 survey stores
 * (rail-store(5)).  Everything is done by the store functions of librail.
 */
#include <getopt.h>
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
    "       railstore put STORE [FILE ...]\n"
    "       railstore merge -o OUT SHARD ...\n"
    "       railstore pack -o OUT STORE\n"
    "       railstore check STORE\n"
    "\n"
    "  -a, --all          export: every record\n"
    "  -o, --output=FILE  merge, pack: the store or file to write\n"
    "  -h, --help         show this help and exit\n"
    "  -V, --version      show the version and exit\n";

static const struct option longopts[] = {
	{ "all", no_argument, NULL, 'a' },
	{ "help", no_argument, NULL, 'h' },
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

/* One line per record: name, source, channel, tables. */
static int
cmd_ls(int argc, char **argv)
{
	char **names, **tabs;
	size_t n, nt, i, j;
	int status = CLI_EXIT_OK, rc;

	if (argc != 1)
		cli_usage_error("ls: one store expected");
	if (rail_store_records(argv[0], &names, &n) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	for (i = 0; i < n; i++) {
		rail_block *m = rail_store_get(argv[0], names[i], NULL);
		const char *src, *ch;

		if (m == NULL || rail_store_tables(argv[0], names[i], &tabs,
		    &nt) < 0) {
			cli_warn(NULL, "%s", rail_error());
			rail_block_free(m);
			status = CLI_EXIT_DATA;
			continue;
		}
		src = rail_block_get(m, "source");
		ch = rail_block_get(m, "channel");
		rc = put_field("", names[i], 1);
		rc |= put_field("\t", src ? src : "-", 0);
		rc |= put_field("\t", ch ? ch : "-", 0);
		putchar('\t');
		for (j = 0; j < nt; j++)
			rc |= put_field(j ? "," : "", tabs[j], 0);
		putchar('\n');
		if (rc != 0) {
			cli_warn(NULL, "%s", rail_error());
			status = CLI_EXIT_DATA;
		}
		free_names(tabs, nt);
		rail_block_free(m);
	}
	free_names(names, n);
	return status;
}

static int
export_one(const char *store, const char *record, const char *table)
{
	char **tabs;
	size_t nt, j;
	int status = CLI_EXIT_OK;

	if (table != NULL) {
		rail_block *b = rail_store_get(store, record, table);

		if (b == NULL) {
			cli_warn(NULL, "%s", rail_error());
			return CLI_EXIT_DATA;
		}
		cli_write_block(b);
		rail_block_free(b);
		return status;
	}
	if (rail_store_tables(store, record, &tabs, &nt) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	for (j = 0; j < nt; j++)
		if (export_one(store, record, tabs[j]) != CLI_EXIT_OK)
			status = CLI_EXIT_DATA;
	free_names(tabs, nt);
	return status;
}

static int
cmd_export(int argc, char **argv)
{
	char **names;
	size_t n, i;
	int all = 0, c, status = CLI_EXIT_OK;
	const char *table;

	optind = 0;
	while ((c = getopt_long(argc, argv, "+:a", longopts, NULL)) != -1) {
		if (c == 'a')
			all = 1;
		else
			cli_bad_option(argv, c);
	}
	argc -= optind;
	argv += optind;
	if (!all) {
		if (argc < 2 || argc > 3)
			cli_usage_error("export: STORE RECORD [TABLE] expected");
		return export_one(argv[0], argv[1], argc == 3 ? argv[2] : NULL);
	}
	if (argc < 1 || argc > 2)
		cli_usage_error("export -a: STORE [TABLE] expected");
	table = argc == 2 ? argv[1] : NULL;
	if (rail_store_records(argv[0], &names, &n) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	for (i = 0; i < n; i++) {
		char **tabs;
		size_t nt, j;
		int has = table == NULL;

		/*
		 * With -a, a record without that table is no error; one that
		 * cannot be read is.
		 */
		if (table != NULL) {
			if (rail_store_tables(argv[0], names[i], &tabs,
			    &nt) < 0) {
				cli_warn(NULL, "%s", rail_error());
				status = CLI_EXIT_DATA;
				continue;
			}
			for (j = 0; j < nt; j++)
				has |= strcmp(tabs[j], table) == 0;
			free_names(tabs, nt);
		}
		if (has && export_one(argv[0], names[i], table) != CLI_EXIT_OK)
			status = CLI_EXIT_DATA;
	}
	free_names(names, n);
	return status;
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
	char abs[4096];
	int i, status = CLI_EXIT_OK;

	if (argc < 1)
		cli_usage_error("put: STORE expected");
	store = argv[0];
	if (rail_store_abspath(store, abs, sizeof abs) < 0) {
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
		while ((rc = rail_reader_next(r, &b)) == 1) {
			rc = rail_store_put(store, b);
			if (rc == 0)
				rc = rail_block_set(b, "store", abs);
			/* Store messages begin with the store's name. */
			if (rc < 0) {
				cli_warn(NULL, "%s", rail_error());
				status = CLI_EXIT_DATA;
			} else
				cli_write_block(b);
			rail_block_free(b);
		}
		if (rc < 0) {
			cli_warn(NULL, "%s", rail_error());
			status = CLI_EXIT_DATA;
		}
		rail_reader_free(r);
		cli_close(f);
	}
	return status;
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

/* A damaged record, or a file of STORE.d that no record names. */
static void
check_report(void *arg, const char *record, const char *msg, int bad)
{
	if (bad)
		cli_warn((const char *)arg, "record %s: %s", record, msg);
	else
		cli_warn((const char *)arg, "%s: note: %s", record, msg);
}

static int
cmd_check(int argc, char **argv)
{
	char **names;
	size_t n;
	int bad;

	if (argc != 1)
		cli_usage_error("check: one STORE expected");
	if ((bad = rail_store_check(argv[0], check_report, argv[0])) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (rail_store_records(argv[0], &names, &n) == 0) {
		printf("%s: %zu records, %d damaged\n", argv[0], n, bad);
		free_names(names, n);
	}
	return bad ? CLI_EXIT_DATA : CLI_EXIT_OK;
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
		return cli_finish(cmd_check(argc - 1, argv + 1));
	cli_usage_error("unknown command '%s'", cmd);
}
