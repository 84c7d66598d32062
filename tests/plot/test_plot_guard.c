/*
 * PLplot's guard (lib/plot/plot_guard.c): after a picture, on success and on
 * every failure (draw's own, a PLplot fatal error through its exit
 * handler, an aborted operation, rail_plot_guard_fail), the caller's
 * descriptors 0-2 are the same open files at the same offsets with the
 * same status and descriptor flags, a closed one is still closed, stdin's
 * stdio state is as it was, nothing PLplot or draw wrote reached the
 * caller's files, and the guard leaves no descriptor open.
 *
 * While the cases run, descriptors 0-2 are the test's files, so the
 * results are kept and printed (TAP) once the real stdout is back.
 */
#include <sys/stat.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot.h"
#include "plot_guard.h"
#include "stream.h"
#include "unit.h"

#define MAXR 64
static int res_ok[MAXR];
static char res_what[MAXR][200];
static int nres;

static void
keep(int ok, const char *what, const char *detail)
{
	if (nres < MAXR) {
		res_ok[nres] = ok;
		snprintf(res_what[nres], sizeof res_what[nres], "%s%s%s", what,
		    detail ? ": " : "", detail ? detail : "");
		nres++;
	}
}

struct fdstate {
	int open;
	dev_t dev;
	ino_t ino;
	off_t off;
	int fl, fd;
};

struct snap {
	struct fdstate s[3];
	int nfd;
};

static int
count_fds(void)
{
	DIR *d = opendir("/proc/self/fd");
	struct dirent *e;
	int n = 0;

	if (d == NULL)
		return -1;
	while ((e = readdir(d)) != NULL)
		n += e->d_name[0] != '.';
	closedir(d);
	return n - 1;	/* the directory's own */
}

static void
take(struct snap *p)
{
	struct stat st;
	int i;

	memset(p, 0, sizeof *p);
	for (i = 0; i < 3; i++) {
		if (fstat(i, &st) != 0)
			continue;
		p->s[i].open = 1;
		p->s[i].dev = st.st_dev;
		p->s[i].ino = st.st_ino;
		p->s[i].off = lseek(i, 0, SEEK_CUR);
		p->s[i].fl = fcntl(i, F_GETFL);
		p->s[i].fd = fcntl(i, F_GETFD);
	}
	p->nfd = count_fds();
}

/* Descriptors 0-2 and the number open as in a. */
static void
same(const struct snap *a, const char *what)
{
	struct snap b;
	char why[160] = "";
	int i;

	take(&b);
	for (i = 2; i >= 0; i--) {
		const struct fdstate *x = &a->s[i], *y = &b.s[i];

		if (x->open != y->open)
			snprintf(why, sizeof why, "fd %d %s", i,
			    y->open ? "open" : "closed");
		else if (x->open && (x->dev != y->dev || x->ino != y->ino))
			snprintf(why, sizeof why, "fd %d another file", i);
		else if (x->open && x->off != y->off)
			snprintf(why, sizeof why, "fd %d offset %lld, was %lld",
			    i, (long long)y->off, (long long)x->off);
		else if (x->open && x->fl != y->fl)
			snprintf(why, sizeof why, "fd %d status flags %#x, "
			    "were %#x", i, y->fl, x->fl);
		else if (x->open && x->fd != y->fd)
			snprintf(why, sizeof why, "fd %d descriptor flags %#x, "
			    "were %#x", i, y->fd, x->fd);
	}
	if (why[0] == '\0' && a->nfd != b.nfd)
		snprintf(why, sizeof why, "%d descriptors open, were %d",
		    b.nfd, a->nfd);
	keep(why[0] == '\0', what, why[0] ? why : NULL);
}

static char dir[] = "/tmp/test_plot_guard.XXXXXX";

static char *
slurp(const char *name)
{
	static char buf[4096];
	char path[256];
	FILE *f;
	size_t n;

	snprintf(path, sizeof path, "%s/%s", dir, name);
	buf[0] = '\0';
	if ((f = fopen(path, "rb")) == NULL)
		return buf;
	n = fread(buf, 1, sizeof buf - 1, f);
	buf[n] = '\0';
	fclose(f);
	return buf;
}

/* What PLplot does to the standard streams, by hand. */
static int
draw_noisy(void *arg)
{
	char line[64];

	(void)arg;
	printf("Enter graphics output file name: ");
	fflush(stdout);
	fprintf(stderr, "\n*** PLPLOT WARNING ***\nplwind: invalid\n");
	if (write(1, "raw\n", 4) != 4 || write(2, "raw\n", 4) != 4)
		return rail_fail("write failed");
	if (fgets(line, sizeof line, stdin) != NULL)
		return rail_fail("read %s from the caller's stdin", line);
	printf("unflushed");
	return 0;
}

static int
draw_fails(void *arg)
{
	(void)arg;
	fprintf(stderr, "said before failing\n");
	return rail_fail("draw's own message");
}

static int
draw_gives_up(void *arg)
{
	(void)arg;
	if (arg != NULL)
		fprintf(stderr, "\n*** PLPLOT ERROR ***\nthe first line\nmore\n");
	rail_plot_guard_fail("given up: %d", 42);
}

/* PLplot's own fatal error: a file it cannot open (plOpenFile tries
 * eleven times, then plexit). */
static int
draw_fatal(void *arg)
{
	plsdev("pngcairo");
	plsfnam((const char *)arg);
	plinit();
	return rail_fail("plinit came back");
}

/* An aborted operation: plcol0 before plinit. */
static int
draw_aborts(void *arg)
{
	(void)arg;
	plcol0(1);
	return 0;
}

static void
setup_fds(void)
{
	char path[256];
	int fd;

	snprintf(path, sizeof path, "%s/in.txt", dir);
	fd = open(path, O_RDWR | O_CREAT | O_TRUNC, 0600);
	if (fd < 0 || write(fd, "0123456789\n", 11) != 11 || dup2(fd, 0) < 0)
		exit(99);
	close(fd);
	lseek(0, 4, SEEK_SET);
	snprintf(path, sizeof path, "%s/out.txt", dir);
	fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0600);
	if (fd < 0 || write(fd, "abc", 3) != 3 || dup2(fd, 1) < 0)
		exit(99);
	close(fd);
	fcntl(1, F_SETFD, FD_CLOEXEC);
	snprintf(path, sizeof path, "%s/err.txt", dir);
	fd = open(path, O_RDWR | O_CREAT | O_TRUNC | O_NONBLOCK, 0600);
	if (fd < 0 || write(fd, "xy", 2) != 2 || dup2(fd, 2) < 0)
		exit(99);
	close(fd);
	fcntl(2, F_SETFD, FD_CLOEXEC);
}

static rail_block *
psd_block(void)
{
	rail_block *b = rail_block_new("psd", "r1");
	double row[2];
	int i;

	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "psd", "m2 s-4 Hz-1");
	for (i = 0; i <= 200; i++) {
		row[0] = 5.0 * i;
		row[1] = 1e-6 * (1 + 100 * exp(-(row[0] - 650) *
		    (row[0] - 650) / 200.0));
		rail_block_append_row(b, row);
	}
	return b;
}

int
main(void)
{
	struct snap before;
	char path[512], bad[300];
	int real_out, rc, i, fd;
	rail_figure *fig;
	rail_plot_opts o;
	struct stat st;
	char line[64];

	if (mkdtemp(dir) == NULL)
		return 99;
	fflush(stdout);
	if ((real_out = fcntl(1, F_DUPFD_CLOEXEC, 10)) < 0)
		return 99;
	setup_fds();
	take(&before);

	rc = rail_plot_guarded(draw_noisy, NULL);
	keep(rc == 0, "success: draw's result", rc ? rail_error() : NULL);
	same(&before, "success: fds 0-2 as they were, no descriptor left");
	keep(strcmp(slurp("out.txt"), "abc") == 0 &&
	    strcmp(slurp("err.txt"), "xy") == 0,
	    "success: nothing written reached the caller's stdout or stderr",
	    NULL);
	keep(!feof(stdin) && !ferror(stdin), "success: stdin's flags clear",
	    NULL);

	rc = rail_plot_guarded(draw_fails, NULL);
	keep(rc == -1 && strcmp(rail_error(), "draw's own message") == 0,
	    "draw fails: its own message", rail_error());
	same(&before, "draw fails: fds 0-2 as they were");

	rc = rail_plot_guarded(draw_gives_up, "");
	keep(rc == -1 && strcmp(rail_error(),
	    "plotting failed: the first line") == 0,
	    "rail_plot_guard_fail: the first line of text on stderr",
	    rail_error());
	same(&before, "rail_plot_guard_fail: fds 0-2 as they were");
	rc = rail_plot_guarded(draw_gives_up, NULL);
	keep(rc == -1 && strcmp(rail_error(),
	    "plotting failed: given up: 42") == 0,
	    "rail_plot_guard_fail, stderr silent: its message", rail_error());

	snprintf(bad, sizeof bad, "%s/no/such/dir/x.png", dir);
	rc = rail_plot_guarded(draw_fatal, bad);
	snprintf(path, sizeof path, "plotting failed: Can't open %s.", bad);
	keep(rc == -1 && strcmp(rail_error(), path) == 0,
	    "PLplot's fatal error: exit 1 turned into -1, its first line",
	    rail_error());
	same(&before, "PLplot's fatal error: fds 0-2 as they were");
	rc = rail_plot_guarded(draw_aborts, NULL);
	keep(rc == -1 && strncmp(rail_error(), "plotting failed: plcol0",
	    23) == 0, "PLplot's aborted operation: -1 with its message",
	    rail_error());
	same(&before, "PLplot's aborted operation: fds 0-2 as they were");
	keep(strcmp(slurp("out.txt"), "abc") == 0 &&
	    strcmp(slurp("err.txt"), "xy") == 0,
	    "failures: nothing written reached the caller's stdout or stderr",
	    NULL);

	/* A whole picture, then one that fails inside PLplot. */
	fig = rail_figure_new();
	rail_plot_opts_init(&o);
	rail_figure_add(fig, psd_block());
	snprintf(path, sizeof path, "%s/psd.png", dir);
	rc = rail_figure_render(fig, path, &o);
	keep(rc == 0 && stat(path, &st) == 0 && st.st_size > 1000,
	    "rail_figure_render: a PNG", rc ? rail_error() : NULL);
	same(&before, "rail_figure_render: fds 0-2 as they were");
	snprintf(path, sizeof path, "%s/psd.svg", dir);
	rc = rail_figure_render(fig, path, &o);
	keep(rc == 0, "rail_figure_render: an SVG (annotated after the guard)",
	    rc ? rail_error() : NULL);
	same(&before, "rail_figure_render SVG: fds 0-2 as they were");

	/* Closed descriptors stay closed; nothing else takes their place. */
	fd = fcntl(0, F_DUPFD_CLOEXEC, 3);
	close(0);
	take(&before);
	rc = rail_plot_guarded(draw_noisy, NULL);
	same(&before, "fd 0 closed: still closed after success");
	rc = rail_plot_guarded(draw_fatal, bad);
	same(&before, "fd 0 closed: still closed after a fatal error");
	dup2(fd, 0);
	close(fd);
	fd = fcntl(2, F_DUPFD_CLOEXEC, 3);
	close(2);
	take(&before);
	rc = rail_plot_guarded(draw_gives_up, "");
	keep(rc == -1 && strcmp(rail_error(),
	    "plotting failed: the first line") == 0,
	    "fd 2 closed: the scratch file still read", rail_error());
	same(&before, "fd 2 closed: still closed after a failure");
	dup2(fd, 2);
	fcntl(2, F_SETFD, FD_CLOEXEC);
	close(fd);

	/* The caller's stdin still reads on where it was. */
	clearerr(stdin);
	keep(fgets(line, sizeof line, stdin) != NULL &&
	    strcmp(line, "456789\n") == 0,
	    "stdin reads on from offset 4", NULL);
	rail_figure_free(fig);

	fflush(stdout);
	dup2(real_out, 1);
	close(real_out);
	for (i = 0; i < nres; i++)
		CHECK(res_ok[i], "%s", res_what[i]);
	CHECK(strcmp(slurp("out.txt"), "abc") == 0 &&
	    strcmp(slurp("err.txt"), "xy") == 0,
	    "at the end: the caller's files hold what the caller wrote only");
	snprintf(path, sizeof path, "rm -rf %s", dir);
	if (system(path) != 0)
		CHECK(0, "clean up %s", dir);
	rc = unit_done();
	fflush(stdout);		/* before LeakSanitizer's check at exit */
	return rc;
}
