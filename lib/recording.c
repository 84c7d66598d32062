/*
 * Readers for recordings: libsndfile for sound files, a strict parser for
 * text tables.  Both produce interleaved frames of every channel in a
 * bounded buffer; rail_recording_read then selects, calibrates, checks and
 * takes statistics of the channels wanted.
 */
#include "recording.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <sndfile.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "rail.h"
#include "sha256.h"
#include "stream.h"

enum { K_SOUND, K_TEXT };

/* Interleaved values held at a time, whatever the number of channels. */
#define RAW_VALUES 65536u
#define SNIFF 4096

/*
 * The statistics of one channel: sums for the mean and spread, and the two
 * largest and two smallest distinct raw values with their counts (the
 * clipping rule, see rail_recording_stats), and the first NaN/Inf.
 */
struct cstat {
	int64_t n;
	double shift, s1, s2;
	double hi1, hi2, lo1, lo2;
	int64_t nhi1, nhi2, nlo1, nlo2, fhi, flo;
	int64_t bad;
	int badnan;
};

struct rail_recording {
	int kind;
	int fd;			/* sound: owned by sf; text: by f */
	SNDFILE *sf;
	SF_INFO info;
	FILE *f;
	char fmt[160];
	int nch;
	double fs;
	int64_t frames;
	int full_scale;
	int has_sha;
	char sha[65];
	off_t fsize;

	int *sel;
	double *scale;
	size_t nsel;
	struct cstat *st;

	int64_t g0, g1, pos;
	double native_fs;	/* the file's own rate (0: none) */
	int tolerant;		/* NaN/Inf delivered as 0, not an error */
	int dirty;		/* frames were read since the open */
	double *ibuf;
	size_t icap;		/* frames */
	float *fbuf;		/* icap frames of a float file, or NULL */

	/* text */
	char delim;		/* ',', ';', '\t', or ' ' for any blanks */
	int ncols, tcol;
	char *line;
	long lineno, data_lineno;
	off_t data_off;
	double dt, tprev;	/* the column's step (INFINITY: no check) */
	int tres;		/* resolution of the cell read: 10^tres s */
	int tres_prev;		/* of the previous time cell */
	int pow_k;		/* pow_v = 10^pow_k, the last one computed */
	double pow_v;
};

static void
cstat_reset(struct cstat *st)
{
	memset(st, 0, sizeof *st);
	st->hi1 = st->hi2 = -INFINITY;
	st->lo1 = st->lo2 = INFINITY;
	st->fhi = st->flo = st->bad = -1;
}

static int
is_text(const unsigned char *b, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (b[i] < 0x20 && b[i] != '\t' && b[i] != '\n' &&
		    b[i] != '\r' && b[i] != '\f')
			return 0;
	return 1;
}

/* Copy stdin to an unlinked temporary file, hashing it on the way. */
static int
spool_stdin(rail_recording *r)
{
	FILE *tmp;
	rail_sha256 c;
	char buf[65536];
	size_t n;
	int fd;

	if ((tmp = tmpfile()) == NULL)
		return rail_fail("cannot make a temporary file for stdin: %s",
		    strerror(errno));
	rail_sha256_init(&c);
	while ((n = fread(buf, 1, sizeof buf, stdin)) > 0) {
		rail_sha256_update(&c, buf, n);
		if (fwrite(buf, 1, n, tmp) != n) {
			fclose(tmp);
			return rail_fail("cannot copy stdin to a temporary "
			    "file: %s", strerror(errno));
		}
	}
	if (ferror(stdin)) {
		fclose(tmp);
		return rail_fail("read error: %s", strerror(errno));
	}
	if (fflush(tmp) == EOF || (fd = dup(fileno(tmp))) < 0) {
		fclose(tmp);
		return rail_fail("temporary file: %s", strerror(errno));
	}
	fclose(tmp);
	/* The descriptor shares the copy's offset, now at its end. */
	if (lseek(fd, 0, SEEK_SET) != 0) {
		close(fd);
		return rail_fail("temporary file: %s", strerror(errno));
	}
	rail_sha256_hex(&c, r->sha);
	r->has_sha = 1;
	r->fd = fd;
	return 0;
}

/* ---- text ---- */

/* Next line into r->line without its end of line: 1, 0 at EOF, or -1. */
static int
text_line(rail_recording *r)
{
	size_t n;

	if (fgets(r->line, RAIL_TEXT_MAX_LINE + 2, r->f) == NULL) {
		if (ferror(r->f))
			return rail_fail("read error: %s", strerror(errno));
		return 0;
	}
	r->lineno++;
	n = strlen(r->line);
	if (n > 0 && r->line[n - 1] == '\n')
		r->line[--n] = '\0';
	else if (!feof(r->f))
		return rail_fail("line %ld: longer than %u bytes", r->lineno,
		    RAIL_TEXT_MAX_LINE);
	if (n > 0 && r->line[n - 1] == '\r')
		r->line[--n] = '\0';
	if (r->lineno == 1 && strncmp(r->line, "\xef\xbb\xbf", 3) == 0)
		memmove(r->line, r->line + 3, n - 2);
	return 1;
}

static int
blank_or_comment(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return *s == '\0' || *s == '#';
}

/* Split s in place into at most max fields; the count, or -1 if more. */
static int
split(char *s, char delim, char **fld, int max)
{
	int n = 0;
	char *p = s, *e;

	if (delim == ' ') {
		for (;;) {
			while (*p == ' ' || *p == '\t')
				p++;
			if (*p == '\0')
				return n;
			if (n == max)
				return -1;
			fld[n++] = p;
			while (*p != '\0' && *p != ' ' && *p != '\t')
				p++;
			if (*p != '\0')
				*p++ = '\0';
		}
	}
	for (;;) {
		if (n == max)
			return -1;
		fld[n++] = p;
		e = strchr(p, delim);
		if (e != NULL)
			*e = '\0';
		/* Trim blanks around the cell. */
		while (*fld[n - 1] == ' ' || *fld[n - 1] == '\t')
			fld[n - 1]++;
		p = fld[n - 1] + strlen(fld[n - 1]);
		while (p > fld[n - 1] && (p[-1] == ' ' || p[-1] == '\t'))
			*--p = '\0';
		if (e == NULL)
			return n;
		p = e + 1;
	}
}

static int
count_fields(const char *line, char delim)
{
	int n = 0;
	const char *p = line;

	if (delim == ' ') {
		for (;;) {
			while (*p == ' ' || *p == '\t')
				p++;
			if (*p == '\0')
				return n;
			n++;
			while (*p != '\0' && *p != ' ' && *p != '\t')
				p++;
		}
	}
	for (n = 1; *p != '\0'; p++)
		if (*p == delim)
			n++;
	return n;
}

static int
time_name(const char *s)
{
	char b[32];
	size_t i, n;

	while (*s == '"' || *s == '\'')
		s++;
	n = strcspn(s, "\"'");
	if (n >= sizeof b)
		return 0;
	for (i = 0; i < n; i++)
		b[i] = (char)tolower((unsigned char)s[i]);
	b[n] = '\0';
	if (strcmp(b, "t") == 0 || strcmp(b, "time") == 0)
		return 1;
	/* "time_s", "t [s]", "time(s)": the name and then a unit. */
	if ((strncmp(b, "time", 4) == 0 && strchr(" _[(", b[4]) != NULL &&
	    b[4] != '\0') ||
	    (b[0] == 't' && b[1] != '\0' && strchr(" _[(", b[1]) != NULL))
		return 1;
	return 0;
}

/*
 * The resolution of a printed number, one unit of its last digit, as a
 * power of ten: "0.039062" -6, "3.90625e-05" -10, "12" 0.
 */
static int
resolution(const char *s)
{
	const char *p = s;
	long e = 0;
	int d = 0;
	char *end;

	while (*p == '+' || *p == '-')
		p++;
	while (isdigit((unsigned char)*p))
		p++;
	if (*p == '.')
		for (p++; isdigit((unsigned char)*p); p++)
			d++;
	if (*p == 'e' || *p == 'E') {
		e = strtol(p + 1, &end, 10);
		if (e < -400)
			e = -400;
		if (e > 400)
			e = 400;
	}
	return (int)e - d;
}

/* 10^k, remembering the last one (a column keeps its resolution). */
static double
tenpow(rail_recording *r, int k)
{
	if (k != r->pow_k) {
		r->pow_k = k;
		r->pow_v = pow(10, k);
	}
	return r->pow_v;
}

/*
 * Parse the data row in r->line: channel values into out[0..nch-1] and the
 * time into *t.  Every cell must be a finite number.
 */
static int
text_row(rail_recording *r, double *out, double *t)
{
	char *fld[4096], **fp = fld, **big = NULL;
	int n, j, c;
	double v;

	if (r->ncols > 4096) {
		if ((big = rail_malloc((size_t)r->ncols * sizeof *big)) == NULL)
			return -1;
		fp = big;
	}
	n = split(r->line, r->delim, fp, r->ncols);
	if (n != r->ncols) {
		free(big);
		if (n < 0)
			return rail_fail("line %ld: more than %d cells", r->lineno,
			    r->ncols);
		return rail_fail("line %ld: %d cells, expected %d", r->lineno,
		    n, r->ncols);
	}
	for (j = 0, c = 0; j < n; j++) {
		if (rail_parse_double(fp[j], &v) < 0) {
			rail_fail("line %ld, column %d: '%.40s' is not a number",
			    r->lineno, j + 1, fp[j]);
			free(big);
			return -1;
		}
		if (!isfinite(v)) {
			rail_fail("line %ld, column %d: %s sample", r->lineno,
			    j + 1, isnan(v) ? "NaN" : "infinite");
			free(big);
			return -1;
		}
		if (j == r->tcol) {
			*t = v;
			r->tres = resolution(fp[j]);
		}
		else
			out[c++] = v;
	}
	free(big);
	return 0;
}

/* The next data row (skipping blanks and comments): 1, 0 at EOF, -1. */
static int
text_next(rail_recording *r, double *out)
{
	double t = 0, step, dev, tol;
	int k;

	do {
		if ((k = text_line(r)) <= 0)
			return k;
	} while (blank_or_comment(r->line));
	if (text_row(r, out, &t) < 0)
		return -1;
	if (r->tcol >= 0) {
		if (r->pos > 0 && isfinite(r->dt)) {
			/* The rule: see RAIL_TIME_STEP_TOL in recording.h. */
			step = t - r->tprev;
			dev = fabs(step - r->dt);
			tol = tenpow(r, r->tres > r->tres_prev ? r->tres :
			    r->tres_prev) + RAIL_TIME_STEP_TOL * r->dt;
			if (tol > 0.5 * r->dt)
				tol = 0.5 * r->dt;
			if (!(dev <= tol) || !(dev < 0.5 * r->dt))
				return rail_fail("line %ld: time column not evenly "
				    "spaced (step %.9g s, expected %.9g s +- %.3g s)",
				    r->lineno, step, r->dt, tol);
		}
		r->tprev = t;
		r->tres_prev = r->tres;
	}
	return 1;
}

static int
text_rewind(rail_recording *r)
{
	if (fseeko(r->f, r->data_off, SEEK_SET) < 0)
		return rail_fail("cannot rewind: %s", strerror(errno));
	r->lineno = r->data_lineno;
	r->pos = 0;
	return 0;
}

/* One unit of the last printed digit of a time cell of value t and
 * resolution 10^k; a printed 0 is exact. */
static double
cell_unit(int k, double t)
{
	if (t == 0)
		return 0;
	return pow(10, k < 400 ? k : 400);
}

/*
 * The uncertainty (Hz) of the rate of rows time stamps spanning span s,
 * whose end cells are known to u0 and ul: (rows - 1) (u0 + ul) / span^2.
 * Not the finest resolution of the column: with %g times (awk's output)
 * an early 2.26757e-05 has 1e-10, a later 0.0226757 only 1e-7.
 */
static double
rate_unc(long rows, double span, double u0, double ul)
{
	return (double)(rows - 1) * (u0 + ul) / (span * span);
}

static int
text_open(rail_recording *r, const rail_recording_opts *o)
{
	char *fld[4096];
	off_t off;
	int k, n, j, header = 0, found;
	double v, t0 = 0, tl = 0, u0 = 0, ul = 0, unc, *row;
	long rows;
	const char *dn;

	if ((r->f = fdopen(r->fd, "r")) == NULL)
		return rail_fail("%s", strerror(errno));
	r->fd = -1;
	if ((r->line = rail_malloc(RAIL_TEXT_MAX_LINE + 2)) == NULL)
		return -1;
	r->tcol = -1;
	for (;;) {
		off = ftello(r->f);
		if ((k = text_line(r)) < 0)
			return -1;
		if (k == 0)
			return rail_fail("no data rows");
		if (!blank_or_comment(r->line))
			break;
	}
	if (strchr(r->line, '\t') != NULL)
		r->delim = '\t';
	else if (strchr(r->line, ',') != NULL)
		r->delim = ',';
	else if (strchr(r->line, ';') != NULL)
		r->delim = ';';
	else
		r->delim = ' ';
	r->ncols = count_fields(r->line, r->delim);
	if (r->ncols > 4096)
		return rail_fail("line %ld: more than 4096 columns", r->lineno);
	n = split(r->line, r->delim, fld, r->ncols);
	for (j = 0; j < n; j++)
		if (rail_parse_double(fld[j], &v) < 0)
			header = 1;
	if (header) {
		for (j = 0; j < n && o->time_column == 0; j++)
			if (time_name(fld[j])) {
				r->tcol = j;
				break;
			}
		r->data_off = ftello(r->f);
		r->data_lineno = r->lineno;
	} else {
		r->data_off = off;
		r->data_lineno = r->lineno - 1;
	}
	if (o->time_column > 0) {
		if (o->time_column > r->ncols)
			return rail_fail("--time-column %ld: the table has %d "
			    "columns", o->time_column, r->ncols);
		r->tcol = (int)o->time_column - 1;
	}
	r->nch = r->ncols - (r->tcol >= 0);
	if (r->nch < 1)
		return rail_fail("no data column besides the time column");
	if ((row = rail_malloc((size_t)r->nch * sizeof *row)) == NULL)
		return -1;
	if (text_rewind(r) < 0) {
		free(row);
		return -1;
	}
	/*
	 * The rate of a time column: its mean step over the first rows, as
	 * many as it takes to know the rate to RAIL_TIME_RATE_UNC (the span
	 * of the printed times is known to one unit of their resolution).
	 */
	if (r->tcol >= 0) {
		r->dt = INFINITY;	/* no spacing check during the scan */
		r->pow_k = INT_MIN;
		for (rows = 0, found = 1; rows < RAIL_TIME_SCAN_MAX; rows++) {
			if (rows >= RAIL_TIME_SCAN_MIN && tl > t0 &&
			    rate_unc(rows, tl - t0, u0, ul) < RAIL_TIME_RATE_UNC)
				break;
			if ((found = text_next(r, row)) < 0) {
				free(row);
				return -1;
			}
			if (found == 0)
				break;
			if (rows == 0) {
				t0 = r->tprev;
				u0 = cell_unit(r->tres, t0);
			}
			tl = r->tprev;
			ul = cell_unit(r->tres, tl);
			r->pos++;
		}
		if (rows < 2) {
			free(row);
			return rail_fail("the time column needs two rows or more");
		}
		if (!(tl > t0)) {
			free(row);
			return rail_fail("the time column does not increase");
		}
		r->native_fs = (double)(rows - 1) / (tl - t0);
		/* A whole rate within the uncertainty is the rate, when no
		 * other whole rate is. */
		unc = rate_unc(rows, tl - t0, u0, ul);
		if (unc < 0.5 && fabs(r->native_fs - round(r->native_fs)) <= unc)
			r->native_fs = round(r->native_fs);
		r->dt = 1 / r->native_fs;
		if (text_rewind(r) < 0) {
			free(row);
			return -1;
		}
	}
	free(row);
	/* --rate replaces the column's rate; the column is still checked
	 * against its own step. */
	if (o->rate > 0)
		r->fs = o->rate;
	else if (r->tcol >= 0)
		r->fs = r->native_fs;
	else
		return rail_fail("no sample rate: give --rate, or a time column "
		    "(named t or time, or --time-column)");
	r->frames = -1;
	dn = r->delim == '\t' ? "tab" : r->delim == ',' ? "comma" :
	    r->delim == ';' ? "semicolon" : "blank";
	snprintf(r->fmt, sizeof r->fmt, "text (%s-separated%s%s)", dn,
	    header ? ", header" : "", r->tcol >= 0 ? ", time column" : "");
	return 0;
}

/* ---- sound files ---- */

/*
 * libsndfile shortens the data of a truncated file silently, but notes in
 * its log "data : DECLARED (should be ACTUAL)".  Placeholder sizes of
 * streamed writers (0 or all ones) are not truncation.
 */
static int
truncated(rail_recording *r)
{
	char log[8192], *p;
	long long declared, actual;

	log[0] = '\0';
	sf_command(r->sf, SFC_GET_LOG_INFO, log, sizeof log);
	for (p = log; p != NULL && *p != '\0'; p = strchr(p, '\n'), p = p ? p + 1 : p) {
		if (sscanf(p, "data : %lld (should be %lld)", &declared,
		    &actual) != 2)
			continue;
		if (declared == 0 || declared == 0xffffffffLL ||
		    declared == 0x7fffffffLL || declared == -1 ||
		    actual >= declared)
			continue;
		return rail_fail("truncated: the header announces %lld bytes of "
		    "data, the file holds %lld", declared, actual);
	}
	return 0;
}

/* What the probe child reports. */
struct probe_msg {
	int ok;
	SF_INFO info;
	char err[256];
};

/*
 * libsndfile reads the header in a child first: some malformed headers
 * make sf_open loop for ever (libsndfile issue #1118), and its MPEG
 * decoder prints notes on stderr.  The child's stderr is /dev/null; it
 * reports the format or libsndfile's error through a pipe and is killed
 * after RAIL_PROBE_TIMEOUT_S.  The child shares the descriptor's offset,
 * so the parent rewinds it afterwards.
 */
static int
probe(rail_recording *r, struct probe_msg *m)
{
	struct pollfd pfd;
	struct timespec t0, t1;
	size_t got = 0;
	ssize_t k;
	int p[2], status, left, dn, timed_out = 0;
	pid_t pid;

	memset(m, 0, sizeof *m);
	if (pipe(p) < 0)
		return rail_fail("pipe: %s", strerror(errno));
	if ((pid = fork()) < 0) {
		close(p[0]);
		close(p[1]);
		return rail_fail("fork: %s", strerror(errno));
	}
	if (pid == 0) {
		SNDFILE *sf;

		close(p[0]);
		if ((dn = open("/dev/null", O_WRONLY)) >= 0)
			dup2(dn, STDERR_FILENO);
		sf = sf_open_fd(r->fd, SFM_READ, &m->info, 0);
		if (sf == NULL)
			snprintf(m->err, sizeof m->err, "%s", sf_strerror(NULL));
		else {
			m->ok = 1;
			sf_close(sf);
		}
		k = write(p[1], m, sizeof *m);
		_exit(k == (ssize_t)sizeof *m ? 0 : 1);
	}
	close(p[1]);
	clock_gettime(CLOCK_MONOTONIC, &t0);
	pfd.fd = p[0];
	pfd.events = POLLIN;
	while (got < sizeof *m) {
		clock_gettime(CLOCK_MONOTONIC, &t1);
		left = (int)(1000 * RAIL_PROBE_TIMEOUT_S -
		    1000 * (double)(t1.tv_sec - t0.tv_sec) -
		    1e-6 * (double)(t1.tv_nsec - t0.tv_nsec));
		if (left <= 0) {
			timed_out = 1;
			break;
		}
		if ((k = poll(&pfd, 1, left)) < 0 && errno != EINTR)
			break;
		if (k <= 0)
			continue;
		if ((k = read(p[0], (char *)m + got, sizeof *m - got)) < 0 &&
		    errno == EINTR)
			continue;
		if (k <= 0)
			break;
		got += (size_t)k;
	}
	close(p[0]);
	if (got < sizeof *m)
		kill(pid, SIGKILL);
	while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
		;
	if (lseek(r->fd, 0, SEEK_SET) != 0)
		return rail_fail("cannot rewind: %s", strerror(errno));
	if (timed_out)
		return rail_fail("libsndfile did not finish reading the header "
		    "(malformed file?)");
	if (got < sizeof *m)
		return rail_fail("libsndfile failed reading the header "
		    "(malformed file?)");
	m->err[sizeof m->err - 1] = '\0';
	return 0;
}

/*
 * The lossy encodings libsndfile decodes: perceptual coders, speech
 * codecs, ADPCM and G.711 companding all change the spectrum (their error
 * depends on the signal), so none is a measurement format.  NULL: not
 * lossy.
 */
static const char *
lossy(int format)
{
	static const struct { int sub; const char *name; } t[] = {
		{ SF_FORMAT_VORBIS, "Vorbis" },
		{ SF_FORMAT_OPUS, "Opus" },
		{ SF_FORMAT_MPEG_LAYER_I, "MPEG Layer I" },
		{ SF_FORMAT_MPEG_LAYER_II, "MPEG Layer II" },
		{ SF_FORMAT_MPEG_LAYER_III, "MPEG Layer III (MP3)" },
		{ SF_FORMAT_GSM610, "GSM 6.10" },
		{ SF_FORMAT_IMA_ADPCM, "IMA ADPCM" },
		{ SF_FORMAT_MS_ADPCM, "Microsoft ADPCM" },
		{ SF_FORMAT_VOX_ADPCM, "OKI/Dialogic ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_16, "NMS ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_24, "NMS ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_32, "NMS ADPCM" },
		{ SF_FORMAT_G721_32, "G.721 ADPCM" },
		{ SF_FORMAT_G723_24, "G.723 ADPCM" },
		{ SF_FORMAT_G723_40, "G.723 ADPCM" },
		{ SF_FORMAT_ULAW, "u-law" },
		{ SF_FORMAT_ALAW, "A-law" },
	};
	size_t i;

	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if ((format & SF_FORMAT_SUBMASK) == t[i].sub)
			return t[i].name;
	if ((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG)
		return "MPEG";
	return NULL;
}

static int
sound_open(rail_recording *r)
{
	SF_FORMAT_INFO fi;
	struct probe_msg m;
	char major[64] = "?", sub[64] = "?";
	const char *codec;

	if (probe(r, &m) < 0)
		return -1;
	if (!m.ok)
		return rail_fail("not a sound file or a text table "
		    "(libsndfile: %s)", m.err);
	if ((codec = lossy(m.info.format)) != NULL)
		return rail_fail("%s audio is lossy, not a measurement "
		    "format: convert the recording to WAV or FLAC", codec);
	memset(&r->info, 0, sizeof r->info);
	r->sf = sf_open_fd(r->fd, SFM_READ, &r->info, 1);
	if (r->sf == NULL) {
		r->fd = -1;	/* libsndfile closed it */
		return rail_fail("not a sound file or a text table "
		    "(libsndfile: %s)", sf_strerror(NULL));
	}
	r->fd = -1;
	if (truncated(r) < 0)
		return -1;
	if (r->info.channels < 1 || r->info.samplerate < 1)
		return rail_fail("%d channels at %d Hz", r->info.channels,
		    r->info.samplerate);
	r->nch = r->info.channels;
	r->fs = r->native_fs = r->info.samplerate;
	r->frames = r->info.frames;
	r->full_scale = 1;
	fi.format = r->info.format & SF_FORMAT_TYPEMASK;
	if (sf_command(NULL, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0)
		snprintf(major, sizeof major, "%s", fi.name);
	fi.format = r->info.format & SF_FORMAT_SUBMASK;
	if (sf_command(NULL, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0)
		snprintf(sub, sizeof sub, "%s", fi.name);
	snprintf(r->fmt, sizeof r->fmt, "%s, %s", major, sub);
	return 0;
}

/* ---- common ---- */

void
rail_recording_opts_init(rail_recording_opts *o)
{
	memset(o, 0, sizeof *o);
}

rail_recording *
rail_recording_open(const char *path, const rail_recording_opts *o)
{
	rail_recording *r;
	unsigned char head[SNIFF];
	struct stat sb;
	ssize_t n;

	if ((r = rail_calloc(1, sizeof *r)) == NULL)
		return NULL;
	r->fd = -1;
	r->g1 = -1;
	if (strcmp(path, "-") == 0) {
		if (spool_stdin(r) < 0)
			goto fail;
	} else if ((r->fd = open(path, O_RDONLY)) < 0) {
		rail_fail("%s", strerror(errno));
		goto fail;
	}
	if (fstat(r->fd, &sb) == 0)
		r->fsize = sb.st_size;
	if (S_ISDIR(sb.st_mode)) {
		rail_fail("is a directory");
		goto fail;
	}
	if ((n = pread(r->fd, head, sizeof head, 0)) < 0) {
		rail_fail("%s", strerror(errno));
		goto fail;
	}
	if (n == 0) {
		rail_fail("empty %s", strcmp(path, "-") == 0 ? "input" : "file");
		goto fail;
	}
	if (is_text(head, (size_t)n)) {
		r->kind = K_TEXT;
		if (text_open(r, o) < 0)
			goto fail;
	} else {
		r->kind = K_SOUND;
		if (sound_open(r) < 0)
			goto fail;
		if (o->rate > 0)
			r->fs = o->rate;
	}
	r->icap = RAW_VALUES / (size_t)r->nch;
	if (r->icap == 0)
		r->icap = 1;
	if ((r->ibuf = rail_malloc(r->icap * (size_t)r->nch *
	    sizeof *r->ibuf)) == NULL)
		goto fail;
	/*
	 * Float samples are read as they are stored and widened here: the
	 * same values as sf_readf_double gives (float to double is exact),
	 * without libsndfile's small bounce buffer.
	 */
	if (r->kind == K_SOUND &&
	    (r->info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_FLOAT &&
	    (r->fbuf = rail_malloc(r->icap * (size_t)r->nch *
	    sizeof *r->fbuf)) == NULL)
		goto fail;
	if (rail_recording_select(r, NULL, 0, NULL, 0) < 0)
		goto fail;
	return r;
fail:
	rail_recording_close(r);
	return NULL;
}

void
rail_recording_close(rail_recording *r)
{
	if (r == NULL)
		return;
	if (r->sf != NULL)
		sf_close(r->sf);
	if (r->f != NULL)
		fclose(r->f);
	if (r->fd >= 0)
		close(r->fd);
	free(r->line);
	free(r->ibuf);
	free(r->fbuf);
	free(r->sel);
	free(r->scale);
	free(r->st);
	free(r);
}

int
rail_recording_channels(const rail_recording *r)
{
	return r->nch;
}

double
rail_recording_rate(const rail_recording *r)
{
	return r->fs;
}

int64_t
rail_recording_frames(const rail_recording *r)
{
	return r->frames;
}

const char *
rail_recording_format(const rail_recording *r)
{
	return r->fmt;
}

int
rail_recording_full_scale(const rail_recording *r)
{
	return r->full_scale;
}

const char *
rail_recording_sha256(const rail_recording *r)
{
	return r->has_sha ? r->sha : NULL;
}

int
rail_recording_select(rail_recording *r, const int *ch, size_t nch,
    const double *scale, size_t nscale)
{
	int *sel;
	double *sc;
	struct cstat *st;
	size_t j, n = ch != NULL ? nch : (size_t)r->nch;

	if (n == 0)
		return rail_fail("no channel selected");
	if (nscale > 1 && nscale != n)
		return rail_fail("%zu scale factors for %zu channels", nscale, n);
	for (j = 0; ch != NULL && j < n; j++)
		if (ch[j] < 1 || ch[j] > r->nch)
			return rail_fail("no channel %d (the recording has %d)",
			    ch[j], r->nch);
	sel = rail_malloc(n * sizeof *sel);
	sc = rail_malloc(n * sizeof *sc);
	st = rail_calloc(n, sizeof *st);
	if (sel == NULL || sc == NULL || st == NULL) {
		free(sel);
		free(sc);
		free(st);
		return -1;
	}
	for (j = 0; j < n; j++) {
		sel[j] = ch != NULL ? ch[j] : (int)j + 1;
		sc[j] = nscale == 0 ? 1 : scale[nscale == 1 ? 0 : j];
		cstat_reset(&st[j]);
	}
	free(r->sel);
	free(r->scale);
	free(r->st);
	r->sel = sel;
	r->scale = sc;
	r->st = st;
	r->nsel = n;
	return 0;
}

size_t
rail_recording_nselected(const rail_recording *r)
{
	return r->nsel;
}

int
rail_recording_selected(const rail_recording *r, size_t j)
{
	return r->sel[j];
}

/* d[i] = f[i], exactly. */
static void
widen(double *restrict d, const float *restrict f, size_t n)
{
	size_t i = 0;

#ifdef __SSE2__
	for (; i + 4 <= n; i += 4) {
		__m128 v = _mm_loadu_ps(f + i);

		_mm_storeu_pd(d + i, _mm_cvtps_pd(v));
		_mm_storeu_pd(d + i + 2, _mm_cvtps_pd(_mm_movehl_ps(v, v)));
	}
#endif
	for (; i < n; i++)
		d[i] = f[i];
}

/* Raw interleaved frames into dst: the count, 0 at the end, or -1. */
static long
fill_raw(rail_recording *r, double *dst, size_t want)
{
	sf_count_t got;
	size_t i;
	int k;

	if (r->kind == K_SOUND) {
		r->dirty = 1;
		if (r->fbuf != NULL) {
			got = sf_readf_float(r->sf, r->fbuf, (sf_count_t)want);
			if (got > 0)
				widen(dst, r->fbuf, (size_t)got * (size_t)r->nch);
		} else
			got = sf_readf_double(r->sf, dst, (sf_count_t)want);
		if (got < 0 || sf_error(r->sf) != SF_ERR_NO_ERROR)
			return rail_fail("read error (damaged file?): %s",
			    sf_strerror(r->sf));
		if (got == 0 && r->frames >= 0 && r->pos < r->frames)
			return rail_fail("truncated: the header announces %lld "
			    "frames, the data end after %lld",
			    (long long)r->frames, (long long)r->pos);
		return (long)got;
	}
	for (i = 0; i < want; i++) {
		k = text_next(r, dst + i * (size_t)r->nch);
		if (k < 0)
			return -1;
		if (k == 0)
			break;
		r->pos++;
	}
	r->pos -= (int64_t)i;	/* the caller advances pos */
	return (long)i;
}

int
rail_recording_gate(rail_recording *r, int64_t first, int64_t last)
{
	size_t j;
	int64_t skip;
	long got;

	if (first < 0)
		first = 0;
	for (j = 0; j < r->nsel; j++)
		cstat_reset(&r->st[j]);
	r->g0 = first;
	r->g1 = last;
	if (r->kind == K_SOUND) {
		if (r->frames >= 0 && first > r->frames)
			first = r->frames;
		if (first == r->pos && !r->dirty)
			return 0;
		r->dirty = 1;
		if (sf_seek(r->sf, first, SEEK_SET) == first) {
			r->pos = first;
			return 0;
		}
		if (sf_seek(r->sf, 0, SEEK_SET) != 0)
			return rail_fail("cannot seek (damaged file?): %s",
			    sf_strerror(r->sf));
		r->pos = 0;
	} else if (text_rewind(r) < 0)
		return -1;
	while (r->pos < first) {
		skip = first - r->pos;
		if (skip > (int64_t)r->icap)
			skip = (int64_t)r->icap;
		if ((got = fill_raw(r, r->ibuf, (size_t)skip)) < 0)
			return -1;
		if (got == 0)
			break;
		r->pos += got;
	}
	return 0;
}

/*
 * The statistics of one channel's block: sums of d = v k - shift and of
 * d^2 over the n raw samples v = in[i * stride], in four running sums each
 * (so that no add waits for the last) combined as (0 + 1) + (2 + 3), and
 * the largest and smallest v (NaN shows in the sums, not there).  The caller adds the
 * block's sums to the channel's, so the block lengths matter to the last
 * bit of the mean.
 */
struct bsums {
	double s1, s2, vmax, vmin;
};

/* Interleaved input: also writes the calibrated out[i] = v k. */
static void
sums_strided(const double *in, size_t stride, size_t n, double k,
    double sh, double *out, struct bsums *bs)
{
	double s1, s2, a1, a2, b1, b2, c1, c2, amax, bmax, amin, bmin, v, d;
	size_t i;

	s1 = s2 = a1 = a2 = b1 = b2 = c1 = c2 = 0;
	amax = bmax = -INFINITY;
	amin = bmin = INFINITY;
	for (i = 0; i + 4 <= n; i += 4) {
		double v0 = in[i * stride], v1 = in[(i + 1) * stride];
		double v2 = in[(i + 2) * stride], v3 = in[(i + 3) * stride];
		double d0, d1, d2, d3;

		amax = v0 > amax ? v0 : amax;
		amax = v1 > amax ? v1 : amax;
		bmax = v2 > bmax ? v2 : bmax;
		bmax = v3 > bmax ? v3 : bmax;
		amin = v0 < amin ? v0 : amin;
		amin = v1 < amin ? v1 : amin;
		bmin = v2 < bmin ? v2 : bmin;
		bmin = v3 < bmin ? v3 : bmin;
		out[i] = v0 *= k;
		out[i + 1] = v1 *= k;
		out[i + 2] = v2 *= k;
		out[i + 3] = v3 *= k;
		d0 = v0 - sh;
		d1 = v1 - sh;
		d2 = v2 - sh;
		d3 = v3 - sh;
		s1 += d0;
		s2 += d0 * d0;
		a1 += d1;
		a2 += d1 * d1;
		b1 += d2;
		b2 += d2 * d2;
		c1 += d3;
		c2 += d3 * d3;
	}
	for (; i < n; i++) {
		v = in[i * stride];
		amax = v > amax ? v : amax;
		amin = v < amin ? v : amin;
		out[i] = v *= k;
		d = v - sh;
		s1 += d;
		s2 += d * d;
	}
	bs->s1 = (s1 + a1) + (b1 + c1);
	bs->s2 = (s2 + a2) + (b2 + c2);
	bs->vmax = bmax > amax ? bmax : amax;
	bs->vmin = bmin < amin ? bmin : amin;
}

/*
 * Contiguous input, read only: the same sums lane for lane, and one
 * maximum and minimum per lane (the extremes of finite values do not
 * depend on the order).  With SSE2 lanes 0-1 and 2-3 are each one
 * register: the same operations on each lane, so the same bits, in half
 * the instructions.
 */
static void
sums_contig(const double *restrict in, size_t n, double k, double sh,
    struct bsums *bs)
{
	double s[4] = { 0, 0, 0, 0 }, q[4] = { 0, 0, 0, 0 };
	double mx[4] = { -INFINITY, -INFINITY, -INFINITY, -INFINITY };
	double mn[4] = { INFINITY, INFINITY, INFINITY, INFINITY }, d;
	size_t i = 0;
#ifdef __SSE2__
	__m128d vk = _mm_set1_pd(k), vsh = _mm_set1_pd(sh);
	__m128d z = _mm_setzero_pd(), hi = _mm_set1_pd(-INFINITY);
	__m128d lo = _mm_set1_pd(INFINITY);
	__m128d s01 = z, s23 = z, q01 = z, q23 = z;
	__m128d x01 = hi, x23 = hi, n01 = lo, n23 = lo;
	__m128d v01, v23, d01, d23;

	for (; i + 4 <= n; i += 4) {
		v01 = _mm_loadu_pd(in + i);
		v23 = _mm_loadu_pd(in + i + 2);
		/* x = v > x ? v : x, n = v < n ? v : n */
		x01 = _mm_max_pd(v01, x01);
		x23 = _mm_max_pd(v23, x23);
		n01 = _mm_min_pd(v01, n01);
		n23 = _mm_min_pd(v23, n23);
		d01 = _mm_sub_pd(_mm_mul_pd(v01, vk), vsh);
		d23 = _mm_sub_pd(_mm_mul_pd(v23, vk), vsh);
		s01 = _mm_add_pd(s01, d01);
		s23 = _mm_add_pd(s23, d23);
		q01 = _mm_add_pd(q01, _mm_mul_pd(d01, d01));
		q23 = _mm_add_pd(q23, _mm_mul_pd(d23, d23));
	}
	_mm_storeu_pd(s, s01);
	_mm_storeu_pd(s + 2, s23);
	_mm_storeu_pd(q, q01);
	_mm_storeu_pd(q + 2, q23);
	_mm_storeu_pd(mx, x01);
	_mm_storeu_pd(mx + 2, x23);
	_mm_storeu_pd(mn, n01);
	_mm_storeu_pd(mn + 2, n23);
#else
	size_t l;

	for (; i + 4 <= n; i += 4)
		for (l = 0; l < 4; l++) {
			mx[l] = in[i + l] > mx[l] ? in[i + l] : mx[l];
			mn[l] = in[i + l] < mn[l] ? in[i + l] : mn[l];
			d = in[i + l] * k - sh;
			s[l] += d;
			q[l] += d * d;
		}
#endif
	for (; i < n; i++) {
		mx[0] = in[i] > mx[0] ? in[i] : mx[0];
		mn[0] = in[i] < mn[0] ? in[i] : mn[0];
		d = in[i] * k - sh;
		s[0] += d;
		q[0] += d * d;
	}
	bs->s1 = (s[0] + s[1]) + (s[2] + s[3]);
	bs->s2 = (q[0] + q[1]) + (q[2] + q[3]);
	mx[0] = mx[1] > mx[0] ? mx[1] : mx[0];
	mx[2] = mx[3] > mx[2] ? mx[3] : mx[2];
	bs->vmax = mx[2] > mx[0] ? mx[2] : mx[0];
	mn[0] = mn[1] < mn[0] ? mn[1] : mn[0];
	mn[2] = mn[3] < mn[2] ? mn[3] : mn[2];
	bs->vmin = mn[2] < mn[0] ? mn[2] : mn[0];
}

/*
 * The two largest and two smallest distinct raw values with their counts,
 * over n samples in[i * stride] starting at frame pos.  The extremes are
 * exact; the second values are levels: values within tol of the first one
 * seen count as the same (rounding must not split a level of a periodic
 * signal into many values seen once).  Called only for a block that
 * reaches the second value on a side, which after the first blocks of a
 * clean signal is rare.
 */
static void
extremes(struct cstat *st, const double *in, size_t stride, size_t n,
    int64_t pos, double tol)
{
	double v;
	size_t i;

	for (i = 0; i < n; i++) {
		v = in[i * stride];
		if (v >= st->hi2 - tol) {
			if (v > st->hi1) {
				st->hi2 = st->hi1;
				st->nhi2 = st->nhi1;
				st->hi1 = v;
				st->nhi1 = 1;
				st->fhi = pos + (int64_t)i;
			} else if (v == st->hi1)
				st->nhi1++;
			else if (v > st->hi2 + tol) {
				st->hi2 = v;
				st->nhi2 = 1;
			} else
				st->nhi2++;
		}
		if (v <= st->lo2 + tol) {
			if (v < st->lo1) {
				st->lo2 = st->lo1;
				st->nlo2 = st->nlo1;
				st->lo1 = v;
				st->nlo1 = 1;
				st->flo = pos + (int64_t)i;
			} else if (v == st->lo1)
				st->nlo1++;
			else if (v < st->lo2 - tol) {
				st->lo2 = v;
				st->nlo2 = 1;
			} else
				st->nlo2++;
		}
	}
}

/*
 * A NaN or Inf among the n samples of selected channel j (raw values
 * in[i * stride], delivered values out[i]): an error (-1), or when
 * tolerant the first one is noted and the channel's non-finite values are
 * delivered as 0 (1).  0: none (finite sums that overflowed).
 */
static int
nonfinite(rail_recording *r, size_t j, const double *in, size_t stride,
    double *out, size_t n)
{
	struct cstat *st = &r->st[j];
	size_t i;
	double v;
	int found = 0;

	for (i = 0; i < n; i++) {
		v = in[i * stride];
		if (isfinite(v))
			continue;
		if (!r->tolerant)
			return rail_fail("channel %d: %s at sample %lld "
			    "(t = %.6f s)", r->sel[j], isnan(v) ? "NaN" : "Inf",
			    (long long)(r->pos + (int64_t)i),
			    (double)(r->pos + (int64_t)i) / r->fs);
		if (st->bad < 0) {
			st->bad = r->pos + (int64_t)i;
			st->badnan = isnan(v);
		}
		out[i] = 0;
		found = 1;
	}
	return found;
}

long
rail_recording_read(rail_recording *r, double *const *chan, size_t max)
{
	size_t want = max, i, j, nch = (size_t)r->nch, n;
	long got;
	const double *in;
	double *raw, *out, k, tol;
	struct cstat *st;
	struct bsums bs;
	int direct, bad;

	if (r->g1 >= 0 && r->pos >= r->g1)
		return 0;
	if (want > r->icap)
		want = r->icap;
	if (r->g1 >= 0 && (int64_t)want > r->g1 - r->pos)
		want = (size_t)(r->g1 - r->pos);
	/* One channel of one: read straight into the caller's buffer. */
	direct = nch == 1 && r->nsel == 1;
	raw = direct ? chan[0] : r->ibuf;
	if ((got = fill_raw(r, raw, want)) <= 0)
		return got;
	n = (size_t)got;
	for (j = 0; j < r->nsel; j++) {
		in = raw + (r->sel[j] - 1);
		out = chan[j];
		k = r->scale[j];
		st = &r->st[j];
		if (st->n == 0)
			st->shift = in[0] * k;
		if (direct)
			sums_contig(in, n, k, st->shift, &bs);
		else
			sums_strided(in, nch, n, k, st->shift, out, &bs);
		if ((isfinite(bs.s1) && isfinite(bs.s2)) ||
		    (bad = nonfinite(r, j, in, nch, out, n)) == 0) {
			st->s1 += bs.s1;
			st->s2 += bs.s2;
		} else if (bad < 0)
			return -1;
		st->n += got;
		tol = RAIL_CLIP_LEVEL_TOL * fmax(fabs(bs.vmax), fabs(bs.vmin));
		if (bs.vmax >= st->hi2 - tol || bs.vmin <= st->lo2 + tol)
			extremes(st, in, nch, n, r->pos, tol);
		/* In place, once the raw samples have been looked at. */
		if (direct && k != 1)
			for (i = 0; i < n; i++)
				out[i] *= k;
	}
	r->pos += got;
	return got;
}

int64_t
rail_recording_position(const rail_recording *r)
{
	return r->pos;
}

double
rail_recording_progress(const rail_recording *r)
{
	off_t at;

	if (r->kind == K_SOUND && r->frames > 0)
		return (double)r->pos / (double)r->frames;
	if (r->kind == K_TEXT && r->fsize > 0 && (at = ftello(r->f)) >= 0)
		return (double)at / (double)r->fsize;
	return -1;
}

/* One side of the clipping rule (recording.h), raw values. */
static int
clipped(const rail_recording *r, const struct cstat *st, double e,
    int64_t ne, int64_t ninside, double k, double mean, double sd)
{
	double need = RAIL_CLIP_MIN_FRACTION * (double)st->n;

	if (need < RAIL_CLIP_MIN_COUNT)
		need = RAIL_CLIP_MIN_COUNT;
	if ((double)ne < need || !(st->hi1 > st->lo1) ||
	    !(fabs(e * k - mean) > RAIL_CLIP_MIN_STD * sd))
		return 0;
	return (double)ne > RAIL_CLIP_PILEUP * (double)ninside ||
	    (r->full_scale && fabs(e) >= RAIL_CLIP_FULL_SCALE &&
	    (double)ne > RAIL_CLIP_FS_PILEUP * (double)ninside);
}

void
rail_recording_stats(const rail_recording *r, size_t j,
    rail_channel_stats *out)
{
	const struct cstat *st = &r->st[j];
	double m, var, k = r->scale[j];
	int ch, cl;

	memset(out, 0, sizeof *out);
	out->n = st->n;
	out->first_clip = -1;
	out->first_bad = st->bad;
	out->bad_nan = st->badnan;
	if (st->n == 0) {
		out->mean = out->std = out->max = out->min = NAN;
		return;
	}
	m = st->s1 / (double)st->n;
	var = st->s2 / (double)st->n - m * m;
	out->mean = st->shift + m;
	out->std = var > 0 ? sqrt(var) : 0;
	/* Calibrated: a negative factor swaps the extremes. */
	ch = clipped(r, st, st->hi1, st->nhi1, st->nhi2, k, out->mean,
	    out->std);
	cl = clipped(r, st, st->lo1, st->nlo1, st->nlo2, k, out->mean,
	    out->std);
	if (k >= 0) {
		out->max = st->hi1 * k;
		out->n_max = st->nhi1;
		out->clip_max = ch;
		out->min = st->lo1 * k;
		out->n_min = st->nlo1;
		out->clip_min = cl;
	} else {
		out->max = st->lo1 * k;
		out->n_max = st->nlo1;
		out->clip_max = cl;
		out->min = st->hi1 * k;
		out->n_min = st->nhi1;
		out->clip_min = ch;
	}
	if (ch)
		out->first_clip = st->fhi;
	if (cl && (out->first_clip < 0 || st->flo < out->first_clip))
		out->first_clip = st->flo;
}

void
rail_recording_tolerate_nonfinite(rail_recording *r, int on)
{
	r->tolerant = on;
}

double
rail_recording_native_rate(const rail_recording *r)
{
	return r->native_fs;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

int
rail_recording_passage(rail_recording *r, int64_t *first, int64_t *last)
{
	int64_t g0 = r->g0, g1 = r->g1, L, a, b, end;
	size_t nsel = r->nsel, j, i, nenv = 0, capenv = 0, imax, lo, hi, at;
	double *buf = NULL, **chan = NULL, *env = NULL, *sorted = NULL;
	double *s1 = NULL, *s2 = NULL, *sh = NULL, ms, floor_, peak, thr;
	size_t bridge, fill = 0;
	long got;
	int rc = -1;

	L = llround(RAIL_PASSAGE_FRAME_S * r->fs);
	if (L < 1)
		L = 1;
	buf = rail_malloc(nsel * 4096 * sizeof *buf);
	chan = rail_malloc(nsel * sizeof *chan);
	s1 = rail_calloc(nsel, sizeof *s1);
	s2 = rail_calloc(nsel, sizeof *s2);
	sh = rail_calloc(nsel, sizeof *sh);
	if (buf == NULL || chan == NULL || s1 == NULL || s2 == NULL ||
	    sh == NULL)
		goto out;
	for (j = 0; j < nsel; j++)
		chan[j] = buf + j * 4096;
	if (rail_recording_gate(r, g0, g1) < 0)
		goto out;
	while ((got = rail_recording_read(r, chan, 4096)) > 0) {
		for (i = 0; i < (size_t)got; i++) {
			for (j = 0; j < nsel; j++) {
				double d;

				if (fill == 0)
					sh[j] = chan[j][i];
				d = chan[j][i] - sh[j];
				s1[j] += d;
				s2[j] += d * d;
			}
			if (++fill < (size_t)L)
				continue;
			for (ms = 0, j = 0; j < nsel; j++) {
				double m = s1[j] / (double)L;

				ms += s2[j] / (double)L - m * m;
				s1[j] = s2[j] = 0;
			}
			fill = 0;
			if (nenv == capenv) {
				double *e;

				capenv = capenv ? 2 * capenv : 1024;
				if ((e = rail_realloc(env, capenv *
				    sizeof *e)) == NULL)
					goto out;
				env = e;
			}
			env[nenv++] = sqrt(ms > 0 ? ms / (double)nsel : 0);
		}
	}
	if (got < 0)
		goto out;
	end = rail_recording_position(r);
	if (nenv < 3) {
		rail_fail("--passage: too short to find a pass-by (%.3g s)",
		    (double)(end - g0) / r->fs);
		goto out;
	}
	if ((sorted = rail_malloc(nenv * sizeof *sorted)) == NULL)
		goto out;
	memcpy(sorted, env, nenv * sizeof *env);
	qsort(sorted, nenv, sizeof *sorted, cmp_double);
	floor_ = sorted[(size_t)(RAIL_PASSAGE_FLOOR_QUANTILE *
	    (double)(nenv - 1))];
	for (imax = 0, i = 1; i < nenv; i++)
		if (env[i] > env[imax])
			imax = i;
	peak = env[imax];
	if (!(peak > 0) || peak < RAIL_PASSAGE_MIN_RATIO * floor_) {
		rail_fail("--passage: no pass-by stands out of the noise "
		    "(loudest 0.1 s %.3g dB above the floor, needs 6 dB)",
		    floor_ > 0 && peak > 0 ? 20 * log10(peak / floor_) : 0.0);
		goto out;
	}
	if (floor_ < peak * 1e-6)
		floor_ = peak * 1e-6;
	thr = sqrt(floor_ * peak);
	bridge = (size_t)llround(RAIL_PASSAGE_BRIDGE_S / RAIL_PASSAGE_FRAME_S);
	for (lo = at = imax; at-- > 0 && lo - at < bridge; )
		if (env[at] >= thr)
			lo = at;
	for (hi = at = imax; ++at < nenv && at - hi < bridge; )
		if (env[at] >= thr)
			hi = at;
	a = g0 + (int64_t)lo * L - llround(RAIL_PASSAGE_MARGIN_S * r->fs);
	b = g0 + (int64_t)(hi + 1) * L + llround(RAIL_PASSAGE_MARGIN_S * r->fs);
	if (a < g0)
		a = g0;
	if (b > end)
		b = end;
	*first = a;
	*last = b;
	rc = rail_recording_gate(r, a, b);
out:
	free(buf);
	free(chan);
	free(s1);
	free(s2);
	free(sh);
	free(env);
	free(sorted);
	return rc;
}
