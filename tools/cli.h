/*
 * What every tool shares: its name in messages, err(3)-style reports
 * ("railwelch: runs/r1.wav: message"), usage errors (exit 2) and checked
 * numeric option arguments.  Only tools print; the library never does.
 */
#ifndef RAIL_CLI_H
#define RAIL_CLI_H

#include <stdio.h>
#include <stdnoreturn.h>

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
 * cli_each_block over the operands: each file of argv (n of them) in turn,
 * "-" the standard input, or the standard input when there are none.  A
 * file that cannot be opened is reported and passed over.  1 when
 * anything failed, else 0.
 */
int cli_each_input(int n, char **argv,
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
#endif
