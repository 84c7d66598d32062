/*
 * What every tool shares: its name in messages, err(3)-style reports
 * ("railwelch: runs/r1.wav: message"), usage errors (exit 2) and checked
 * numeric option arguments.  Only tools print; the library never does.
 */
#ifndef RAIL_CLI_H
#define RAIL_CLI_H

#include <stdio.h>
#include <stdnoreturn.h>

#include "match.h"
#include "model.h"
#include "rail.h"
#include "stream.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_DATA 1
#define CLI_EXIT_USAGE 2

extern const char *cli_progname;

void cli_init(const char *name);
/* "prog: file: message" (file may be NULL) on stderr. */
void cli_warn(const char *file, const char *fmt, ...) RAIL_PRINTF(2, 3);
/* "prog: message\nTry 'prog --help' for more information." and exit 2. */
noreturn void cli_usage_error(const char *fmt, ...) RAIL_PRINTF(1, 2);
/*
 * getopt_long's '?' or ':' (optstrings begin with ':'; cli_init turns
 * getopt's own messages off): "prog: unknown option '-x'" or "prog: option
 * '--freq' needs an argument", as a usage error.
 */
noreturn void cli_bad_option(char **argv, int ch);
/* "prog (railtools) VERSION" on stdout, exit 0. */
noreturn void cli_version(void);
/* Option arguments, checked; a bad one is a usage error naming the option. */
double cli_quantity(const char *opt, const char *arg, const char *unit);
/* A speed with its unit (rail_speed_parse). */
double cli_speed(const char *opt, const char *arg);
long cli_long(const char *opt, const char *arg, long lo, long hi);
/* Open a named input ("-" is stdin); NULL with a message in rail_error(). */
FILE *cli_open(const char *path);
void cli_close(FILE *f);
/* The exit status, after the store's group commit (rail_finish: what the store
 * registered when it wrote, rail_store_sync) and
 * the flush of stdout, either of which failing makes it CLI_EXIT_DATA. */
int cli_finish(int status);
/* "tool: stdout: msg" for a failed write to stdout, once a run (nothing
 * for EPIPE: the reader left); cli_finish then says no more. */
void cli_warn_stdout(const char *msg);
/*
 * A stream filter's loop: each block of the input stream f (named name in
 * messages) goes to fn, which returns 0, 1 (it failed and said so), or -1
 * with a message in rail_error(), reported as "prog: name: record R: msg".
 * A malformed stream ends the loop with the reader's message.  Returns 1
 * when anything failed, else 0.
 */
int cli_each_block(const char *name, FILE *f,
    int (*fn)(const char *name, const rail_block *in, void *arg), void *arg);
/*
 * The one output path of every tool: write a block to stdout and flush.
 * On failure exit 1: silently for a closed pipe (`| head`), else with the
 * message (a write error, or an earlier step that failed on the block,
 * which rail_block_write remembers).
 */
void cli_write_block(const rail_block *b);
/*
 * From now on, when stdout is a pipe, cli_write_block keeps what the pipe
 * does not take at once in memory (up to 64 MiB, then it waits) instead of
 * waiting for the reader: railwelch -o passes on a group of records at
 * once, when the group is stored, and would otherwise stop its analysis
 * until the next tool has read them all.  cli_spool_drain writes what the
 * pipe takes now; cli_finish, or exit, writes the rest.
 */
void cli_spool(void);
void cli_spool_drain(void);
/* Whether the reader of the spooled stdout has read everything written. */
int cli_reader_waiting(void);
/* "prog: out of memory" (or rail_error()'s message when it says so) and
 * exit 1, in every tool and wherever it happens. */
noreturn void cli_out_of_memory(void);

/*
 * The model's parameters from --track, --vehicle and the --set arguments
 * (rail_params_build), with one exit status per cause in every tool: an
 * assignment's fault is a usage error ("--set: message", exit 2); the
 * data's (a file, or files impossible together) is reported and -1
 * returned, for exit 1.
 */
int cli_params(rail_params *p, const char *track, const char *vehicle,
    const char *const *sets, size_t n);

/*
 * The model, train and tolerance options of railmatch and railfit (as
 * railmatch(1) gives them): -b, -s, -t and the long ones below, parsed and
 * checked alike in both.  A tool puts CLI_MODEL_OPTSTRING in its optstring
 * and CLI_MODEL_LONGOPTS in its table, hands every option to
 * cli_model_opt first, then calls cli_model_finish: the parameters
 * (cli_params) and the spacings (the --spacing list, else the train's,
 * train-metro3 by default).
 */
typedef struct {
	double speed;			/* 0: each block's */
	double band_lo, band_hi;	/* both 0: each block's */
	rail_tolerance tol;
	double min_eta;			/* 0.5 */
	double max_spacing;		/* 20 m */
	int all_spacings;
	double *spacing;		/* --spacing, or the train's */
	size_t nspacing;
	const char *track, *vehicle, *train;	/* train: NULL with --spacing */
	const char **sets;		/* the --set arguments, in order */
	size_t nsets;
	rail_params params;
} cli_model_opts;

enum {
	CLI_OPT_ALL_SPACINGS = 512, CLI_OPT_MAX_SPACING, CLI_OPT_MIN_ETA,
	CLI_OPT_SET, CLI_OPT_SPACING, CLI_OPT_TRACK, CLI_OPT_TRAIN,
	CLI_OPT_VEHICLE
};
#define CLI_MODEL_OPTSTRING "b:s:t:"
#define CLI_MODEL_LONGOPTS \
	{ "all-spacings", no_argument, NULL, CLI_OPT_ALL_SPACINGS }, \
	{ "band", required_argument, NULL, 'b' }, \
	{ "max-spacing", required_argument, NULL, CLI_OPT_MAX_SPACING }, \
	{ "min-eta", required_argument, NULL, CLI_OPT_MIN_ETA }, \
	{ "set", required_argument, NULL, CLI_OPT_SET }, \
	{ "spacing", required_argument, NULL, CLI_OPT_SPACING }, \
	{ "speed", required_argument, NULL, 's' }, \
	{ "tolerance", required_argument, NULL, 't' }, \
	{ "track", required_argument, NULL, CLI_OPT_TRACK }, \
	{ "train", required_argument, NULL, CLI_OPT_TRAIN }, \
	{ "vehicle", required_argument, NULL, CLI_OPT_VEHICLE }

/* The defaults, room for argc --set arguments; out of memory exits 1. */
void cli_model_init(cli_model_opts *m, int argc);
/* 1 when ch is one of these options (taken, or a usage error), else 0. */
int cli_model_opt(cli_model_opts *m, int ch, const char *arg);
/* After the options: 0, or -1 reported (exit 1); usage errors exit 2. */
int cli_model_finish(cli_model_opts *m);
void cli_model_free(cli_model_opts *m);
#endif
