/*
 * PLplot's guard: the one place in librail that touches process-wide
 * state, because PLplot (5.15) leaves no other way.
 *
 * What PLplot does, and what it forces:
 * - A fatal error (no driver, a file it cannot open, out of memory) ends
 *   in plexit(), which calls exit() unless the handler set by plsexit()
 *   does not return.  Ours longjmp()s back into rail_plot_guarded, so the
 *   jmp_buf and the message below are static: the handler has no argument
 *   to find anything else by.  An aborted operation (plabort) goes to the
 *   handler set by plsabort(), which keeps the first message.
 * - Warnings (plwarn), aborted operations and "Can't open FILE" are
 *   printed on stderr, with no option to silence them (plsError catches
 *   plabort's text only), and fontconfig and cairo print on stderr too.
 * - When the device or the file is not there, PLplot prints a menu or a
 *   prompt on stdout and reads the answer from stdin, up to ten times
 *   (plSelectDev, plOpenFile).  rail_figure_render always names the file
 *   and checks the device first, but a prompt must never reach a pipe.
 * So while draw runs, descriptor 0 reads /dev/null, 1 writes to /dev/null
 * and 2 to an unlinked scratch file, whose first line of text becomes the
 * message of a failure.
 *
 * What a caller of the library must know:
 * - Not thread-safe, not reentrant: PLplot draws one stream at a time and
 *   its handlers are global.  While a picture is drawn, whatever any
 *   thread writes on descriptors 1 and 2 is lost, and reads of 0 see end
 *   of file.
 * - Before and after, stdout and stderr are flushed.  After, on every path
 *   (draw's failure, PLplot's fatal error, a failure to set the guard up),
 *   descriptors 0-2 are the caller's again: the same open files (offsets
 *   and status flags are theirs, shared), the close-on-exec flag as it was,
 *   a closed one closed; stdin's end-of-file and error flags as they were.
 *   The guard's own descriptors are close-on-exec and closed after.
 * - PLplot's stream is ended (plend) on every path, and the handlers
 *   unset.  What draw had allocated when PLplot gave up is not freed:
 *   keep it where the caller can free it.
 */
#include "plot_guard.h"

#include <errno.h>
#include <fcntl.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static jmp_buf guard_jmp;
static char guard_msg[256];

static int
on_fatal(const char *msg)
{
	snprintf(guard_msg, sizeof guard_msg, "%s", msg);
	longjmp(guard_jmp, 1);
}

static void
on_abort(const char *msg)
{
	if (guard_msg[0] == '\0')
		snprintf(guard_msg, sizeof guard_msg, "%s", msg);
}

void
rail_plot_guard_fail(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(guard_msg, sizeof guard_msg, fmt, ap);
	va_end(ap);
	longjmp(guard_jmp, 1);
}

/* The caller's descriptors 0-2, and the guard's own. */
struct saved {
	int fd[3];	/* a copy of descriptor i (>= 3); -1: i was closed */
	int fdflags[3];	/* its descriptor flags, which dup2 clears */
	int nul, scratch;
	int in_eof, in_err;
};

/* fd, or a copy of it above 2 when it took the place of a closed 0-2. */
static int
above_std(int fd)
{
	int n;

	if (fd < 0 || fd > 2)
		return fd;
	n = fcntl(fd, F_DUPFD_CLOEXEC, 3);
	close(fd);
	return n;
}

static void
std_back(struct saved *s)
{
	int i;

	fflush(stdout);
	fflush(stderr);
	for (i = 0; i < 3; i++) {
		if (s->fd[i] >= 0) {
			dup2(s->fd[i], i);
			if (s->fdflags[i] & FD_CLOEXEC)
				fcntl(i, F_SETFD, s->fdflags[i]);
			close(s->fd[i]);
		} else
			close(i);
		s->fd[i] = -1;
	}
	if (!s->in_eof && !s->in_err)
		clearerr(stdin);
	if (s->nul >= 0)
		close(s->nul);
	s->nul = -1;
}

static int
std_away(struct saved *s)
{
	FILE *f;
	int i;

	s->nul = s->scratch = -1;
	s->in_eof = feof(stdin);
	s->in_err = ferror(stdin);
	fflush(stdout);
	fflush(stderr);
	/* The copies first, before anything opened takes a closed 0-2. */
	for (i = 0; i < 3; i++) {
		s->fdflags[i] = 0;
		if ((s->fd[i] = fcntl(i, F_DUPFD_CLOEXEC, 3)) >= 0)
			s->fdflags[i] = fcntl(i, F_GETFD);
		else if (errno != EBADF) {
			rail_fail("cannot save fd %d: %s", i, strerror(errno));
			while (i-- > 0)
				close(s->fd[i]);
			return -1;
		}
	}
	if ((f = tmpfile()) == NULL) {
		rail_fail("cannot make a scratch file: %s", strerror(errno));
		goto fail;
	}
	s->scratch = fcntl(fileno(f), F_DUPFD_CLOEXEC, 3);
	fclose(f);
	if (s->scratch < 0) {
		rail_fail("cannot make a scratch file: %s", strerror(errno));
		goto fail;
	}
	if ((s->nul = above_std(open("/dev/null", O_RDWR | O_CLOEXEC))) < 0) {
		rail_fail("/dev/null: %s", strerror(errno));
		goto fail;
	}
	if (dup2(s->nul, 0) < 0 || dup2(s->nul, 1) < 0 ||
	    dup2(s->scratch, 2) < 0) {
		rail_fail("cannot redirect PLplot's output: %s",
		    strerror(errno));
		goto fail;
	}
	return 0;
fail:
	std_back(s);
	if (s->scratch >= 0)
		close(s->scratch);
	s->scratch = -1;
	return -1;
}

/* The first line of text PLplot wrote (not blank, not its "*** ..."). */
static void
first_line(int fd, char *first, size_t size)
{
	char buf[4096];
	ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
	char *p, *e;

	first[0] = '\0';
	if (n <= 0)
		return;
	buf[n] = '\0';
	for (p = buf; *p != '\0'; p = *e != '\0' ? e + 1 : e) {
		e = p + strcspn(p, "\n");
		if (e > p && *p != '*') {
			snprintf(first, size, "%.*s", (int)(e - p), p);
			return;
		}
	}
}

int
rail_plot_guarded(int (*draw)(void *arg), void *arg)
{
	struct saved s;
	char why[256];
	volatile int ended = 0;
	int rc;

	if (std_away(&s) < 0)
		return -1;
	guard_msg[0] = '\0';
	if (setjmp(guard_jmp) != 0) {
		/* PLplot's stream is still open: end it (once; a fatal error
		 * inside plend comes back here again). */
		if (!ended) {
			ended = 1;
			plend();
		}
		plsexit(NULL);
		plsabort(NULL);
		std_back(&s);
		first_line(s.scratch, why, sizeof why);
		close(s.scratch);
		return rail_fail("plotting failed: %s",
		    why[0] != '\0' ? why : guard_msg);
	}
	plsexit(on_fatal);
	plsabort(on_abort);
	rc = draw(arg);
	ended = 1;
	plend();
	plsexit(NULL);
	plsabort(NULL);
	std_back(&s);
	close(s.scratch);
	if (rc == 0 && guard_msg[0] != '\0')
		rc = rail_fail("plotting failed: %s", guard_msg);
	return rc;
}
