#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <getopt.h>
#include <malloc.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "escape.h"
#include "finish.h"
#include "quantity.h"
#include "rail_config.h"
#include "store.h"

const char *cli_progname = "rail";

static void spool_whole(void);

/*
 * A tool run from its build folder, not installed, reads the source tree's
 * parameter files (data/) after those of $RAILTOOLS_DATA: the library itself
 * looks only there and in the installed folder.
 */
static void
build_tree_data(void)
{
	char exe[PATH_MAX], dir[PATH_MAX], *slash, *list;
	const char *old = getenv("RAILTOOLS_DATA");
	ssize_t n;

	n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (n <= 0)
		return;
	exe[n] = '\0';
	if ((slash = strrchr(exe, '/')) == NULL)
		return;
	*slash = '\0';
	if (realpath(RAIL_BUILD_TOOLDIR, dir) == NULL || strcmp(dir, exe) != 0)
		return;
	if (old == NULL || *old == '\0') {
		setenv("RAILTOOLS_DATA", RAIL_SRCDATADIR, 1);
		return;
	}
	list = rail_malloc(strlen(old) + strlen(RAIL_SRCDATADIR) + 2);
	if (list == NULL)
		return;
	sprintf(list, "%s:%s", old, RAIL_SRCDATADIR);
	setenv("RAILTOOLS_DATA", list, 1);
	free(list);
}

void
cli_init(const char *name)
{
	cli_progname = name;
	opterr = 0;
	build_tree_data();
#ifdef M_MMAP_THRESHOLD
	/*
	 * HDF5 allocates (and clears) over half a megabyte for each file it
	 * opens, its metadata cache, and frees it at close.  glibc serves
	 * that from fresh pages of its own mapping, so that a store write
	 * (several files opened) cost some 200 page faults: a third of
	 * railpeaks' time with a store.  Blocks under 2 MiB come from the
	 * heap, and up to 16 MiB of freed heap is kept for the next file.
	 */
	mallopt(M_MMAP_THRESHOLD, 2 << 20);
	mallopt(M_TRIM_THRESHOLD, 16 << 20);
#endif
}

noreturn void
cli_bad_option(char **argv, int ch)
{
	const char *arg = argv[optind - 1];
	char shortopt[3] = { '-', (char)optopt, '\0' };

	/* A short option in a bundle ("-qZ") is named alone. */
	if (optopt > 0 && optopt < 128 && strncmp(arg, "--", 2) != 0)
		arg = shortopt;
	if (ch == ':')
		cli_usage_error("option '%s' needs an argument", arg);
	cli_usage_error("unknown option '%s'", arg);
}

void
cli_warn(const char *file, const char *fmt, ...)
{
	va_list ap;
	char buf[1024], *msg = buf, *e = NULL;
	int n;

	fflush(stdout);
	spool_whole();
	/* One line whatever a name in the message holds: its control
	 * characters as %XX (rail-stream(5)).  The message is formatted
	 * first: an argument may be rail_error(), which escaping resets. */
	va_start(ap, fmt);
	n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n >= (int)sizeof buf && (msg = rail_malloc((size_t)n + 1)) != NULL) {
		va_start(ap, fmt);
		vsnprintf(msg, (size_t)n + 1, fmt, ap);
		va_end(ap);
	}
	if (msg == NULL)
		msg = buf;
	if (file != NULL && (e = rail_escape(file, 0)) != NULL)
		file = e;
	if (file != NULL)
		fprintf(stderr, "%s: %s: ", cli_progname, file);
	else
		fprintf(stderr, "%s: ", cli_progname);
	free(e);
	if (n >= 0 && (e = rail_escape(msg, 0)) != NULL) {
		fputs(e, stderr);
		free(e);
	} else
		fputs(msg, stderr);
	if (msg != buf)
		free(msg);
	fputc('\n', stderr);
}

noreturn void
cli_usage_error(const char *fmt, ...)
{
	va_list ap;

	char buf[1024], *e;

	/* An argument quoted back is escaped as in every message. */
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	e = rail_escape(buf, 0);
	fprintf(stderr, "%s: %s\nTry '%s --help' for more information.\n",
	    cli_progname, e != NULL ? e : buf, cli_progname);
	free(e);
	exit(CLI_EXIT_USAGE);
}

noreturn void
cli_version(void)
{
	printf("%s (railtools) %s\n", cli_progname, rail_version());
	exit(cli_finish(CLI_EXIT_OK));
}

double
cli_quantity(const char *opt, const char *arg, const char *unit)
{
	double v;

	if (rail_quantity_parse(arg, unit, &v) < 0)
		cli_usage_error("%s: %s", opt, rail_error());
	return v;
}

double
cli_speed(const char *opt, const char *arg)
{
	double v;

	if (rail_speed_parse(arg, &v) < 0)
		cli_usage_error("%s: %s", opt, rail_error());
	return v;
}

long
cli_long(const char *opt, const char *arg, long lo, long hi)
{
	char *end;
	long v;

	errno = 0;
	v = strtol(arg, &end, 10);
	if (end == arg || *end != '\0' || errno == ERANGE)
		cli_usage_error("%s: '%s' is not a whole number", opt, arg);
	if (v < lo || v > hi) {
		if (hi == LONG_MAX)
			cli_usage_error("%s: %ld is below %ld", opt, v, lo);
		cli_usage_error("%s: %ld is outside %ld to %ld", opt, v, lo, hi);
	}
	return v;
}

FILE *
cli_open(const char *path)
{
	FILE *f;

	if (strcmp(path, "-") == 0)
		return stdin;
	if ((f = fopen(path, "r")) == NULL) {
		rail_fail("%s", strerror(errno));
		return NULL;
	}
	return f;
}

void
cli_close(FILE *f)
{
	if (f != NULL && f != stdin)
		fclose(f);
}

/* Whether a failed write to stdout was reported (one message a run). */
static int stdout_reported;

void
cli_warn_stdout(const char *msg)
{
	if (!stdout_reported && errno != EPIPE)
		cli_warn("stdout", "%s", msg);
	stdout_reported = 1;
}

/*
 * The spool (cli_spool): blocks formatted and waiting for the reader of
 * stdout, oldest first.
 */
struct chunk {
	char *p;
	size_t n, off;
	struct chunk *next;
};
static struct chunk *spool_head, *spool_tail;
static size_t spool_bytes;
static int spool_on, spool_fifo, spool_shared;

/* Past this much output held, the writer waits until all is written. */
#define SPOOL_MAX ((size_t)64 << 20)

enum { SPOOL_NOW, SPOOL_ALL, SPOOL_BLOCK };

/*
 * Write what is spooled: what the pipe takes now (SPOOL_NOW), all of it
 * (SPOOL_ALL), or the rest of a block begun (SPOOL_BLOCK).  A pipe that
 * polls writable has a free page, so that a write of PIPE_BUF does not
 * block.  A stdout left non-blocking (EAGAIN) is waited for by poll.  -1
 * with errno on a write error.
 */
static int
spool_write(int how)
{
	while (spool_head != NULL) {
		struct chunk *c = spool_head;
		size_t k = c->n - c->off;
		struct pollfd pf = { STDOUT_FILENO, POLLOUT, 0 };
		ssize_t w;

		if (how == SPOOL_BLOCK && c->off == 0)
			return 0;
		if (how == SPOOL_NOW) {
			int r = poll(&pf, 1, 0);

			if (r < 0 && errno == EINTR)
				continue;
			if (r <= 0)
				return 0;
			if (k > PIPE_BUF)
				k = PIPE_BUF;
		}
		if ((w = write(STDOUT_FILENO, c->p + c->off, k)) < 0) {
			if (errno == EINTR)
				continue;
			if (errno != EAGAIN && errno != EWOULDBLOCK)
				return -1;
			if (how == SPOOL_NOW)
				return 0;
			if (poll(&pf, 1, -1) < 0 && errno != EINTR)
				return -1;
			continue;
		}
		c->off += (size_t)w;
		spool_bytes -= (size_t)w;
		if (c->off == c->n) {
			spool_head = c->next;
			if (spool_head == NULL)
				spool_tail = NULL;
			free(c->p);
			free(c);
			if (how == SPOOL_BLOCK)
				return 0;
		}
	}
	return 0;
}

static void
spool_fail(void)
{
	spool_on = 0;
	cli_warn_stdout(strerror(errno));
	exit(CLI_EXIT_DATA);
}

/*
 * A message to a stderr that is stdout's pipe (2>&1) lands between whole
 * blocks: the block begun is written first.
 */
static void
spool_whole(void)
{
	if (spool_on && spool_shared && spool_write(SPOOL_BLOCK) < 0)
		spool_fail();
}

/* Nothing spooled is lost on a path that exits without cli_finish. */
static void
spool_atexit(void)
{
	if (spool_on && spool_write(SPOOL_ALL) < 0) {
		spool_on = 0;
		cli_warn_stdout(strerror(errno));
	}
	spool_on = 0;
}

void
cli_spool(void)
{
	struct stat st, es;

	if (spool_on || fstat(STDOUT_FILENO, &st) < 0 ||
	    !(S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)))
		return;
	if (fflush(stdout) == EOF || atexit(spool_atexit) != 0)
		return;
	spool_on = 1;
	spool_fifo = S_ISFIFO(st.st_mode);
	spool_shared = fstat(STDERR_FILENO, &es) == 0 &&
	    es.st_dev == st.st_dev && es.st_ino == st.st_ino;
}

void
cli_spool_drain(void)
{
	if (spool_on && spool_write(SPOOL_NOW) < 0)
		spool_fail();
}

int
cli_reader_waiting(void)
{
	int n;

	/* (FIONREAD tells a pipe's unread bytes from either end; on a
	 * socket it would tell this end's.) */
	return spool_on && spool_fifo && spool_head == NULL &&
	    ioctl(STDOUT_FILENO, FIONREAD, &n) == 0 && n == 0;
}

/* b, formatted, at the end of the spool. */
static void
spool_block(const rail_block *b)
{
	struct chunk *c = rail_calloc(1, sizeof *c);
	FILE *m;
	int rc;

	if (c == NULL)
		cli_out_of_memory();
	if ((m = open_memstream(&c->p, &c->n)) == NULL) {
		free(c);
		cli_out_of_memory();
	}
	rc = rail_block_write(m, b);
	if (fclose(m) != 0 || rc < 0) {
		free(c->p);
		free(c);
		if (rc < 0) {
			cli_warn_stdout(rail_error());
			exit(CLI_EXIT_DATA);
		}
		cli_out_of_memory();
	}
	if (c->n == 0) {
		free(c->p);
		free(c);
		return;
	}
	if (spool_tail != NULL)
		spool_tail->next = c;
	else
		spool_head = c;
	spool_tail = c;
	spool_bytes += c->n;
	if (spool_write(spool_bytes > SPOOL_MAX ? SPOOL_ALL : SPOOL_NOW) < 0)
		spool_fail();
}

int
cli_finish(int status)
{
	int lost = 0;

	/* What the next tool waits for first, then the disk. */
	if (spool_on && spool_write(SPOOL_ALL) < 0) {
		spool_on = 0;
		cli_warn_stdout(strerror(errno));
		lost = 1;
	}
	spool_on = 0;
	/* The group commit of what this run stored (rail-store(5)), here so
	 * that no tool that stores can forget it: the store registers it
	 * when it first writes (rail_at_finish), so that a tool that never
	 * stores links no store. */
	if (rail_finish() < 0) {
		cli_warn(NULL, "%s", rail_error());
		if (status == CLI_EXIT_OK)
			status = CLI_EXIT_DATA;
	}
	if (lost)
		return CLI_EXIT_DATA;
	if (fflush(stdout) == EOF || ferror(stdout)) {
		cli_warn_stdout(strerror(errno));
		return CLI_EXIT_DATA;
	}
	return status;
}

int
cli_each_block(const char *name, FILE *f,
    int (*fn)(const char *name, const rail_block *in, void *arg), void *arg)
{
	rail_reader *r;
	rail_block *in;
	int rc, s, status = 0;

	if ((r = rail_reader_new(f, name)) == NULL) {
		cli_warn(name, "%s", rail_error());
		return 1;
	}
	while ((rc = rail_reader_next(r, &in)) > 0) {
		if ((s = fn(name, in, arg)) < 0) {
			cli_warn(name, "record %s: %s", rail_block_record(in),
			    rail_error());
			status = 1;
		} else if (s > 0)
			status = 1;
		rail_block_free(in);
	}
	if (rc < 0) {
		/* The reader's message already names the input and line
		 * (and may quote it: escaped as every message is). */
		cli_warn(NULL, "%s", rail_error());
		status = 1;
	}
	rail_reader_free(r);
	return status;
}

int
cli_each_input(int n, char **argv,
    int (*fn)(const char *name, const rail_block *in, void *arg), void *arg)
{
	FILE *f;
	int i, status = 0;

	if (n == 0)
		return cli_each_block("-", stdin, fn, arg);
	for (i = 0; i < n; i++) {
		if ((f = cli_open(argv[i])) == NULL) {
			cli_warn(argv[i], "%s", rail_error());
			status = 1;
			continue;
		}
		status |= cli_each_block(argv[i], f, fn, arg);
		cli_close(f);
	}
	return status;
}

void
cli_write_block(const rail_block *b)
{
	errno = 0;
	if (rail_block_failed(b)) {
		rail_block_write(stdout, b);
		cli_warn(NULL, "%s", rail_error());
		exit(cli_finish(CLI_EXIT_DATA));
	}
	if (spool_on) {
		spool_block(b);
		return;
	}
	if (rail_block_write(stdout, b) < 0 || fflush(stdout) == EOF) {
		cli_warn_stdout(rail_error());
		exit(CLI_EXIT_DATA);
	}
}

noreturn void
cli_out_of_memory(void)
{
	const char *m = rail_error();

	cli_warn(NULL, "%s", strncmp(m, "out of memory", 13) == 0 ? m :
	    "out of memory");
	exit(cli_finish(CLI_EXIT_DATA));
}
