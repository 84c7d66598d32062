/*
 * railwelch: Welch power spectral densities of recordings, one psd block
 * per channel on stdout, optionally stored in an HDF5 survey store.
 */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "escape.h"
#include "metafile.h"
#include "passage.h"
#include "psdblock.h"
#include "quantity.h"
#include "rail.h"
#include "recording.h"
#include "sha256.h"
#include "store.h"
#include "stream.h"
#include "welch.h"
#include "window.h"

#define BLOCK 32768

/* A value in SI with its SI unit: --unit, --sensitivity, --full-scale. */
struct cal {
	double v;
	char si[48];
};

static struct {
	int *chan;		/* 0: by the name in chan_name */
	char **chan_name;
	size_t nchan;
	double *scale;
	size_t nscale;
	struct cal *units, *sens, *fsc;	/* --unit, --sensitivity, --full-scale */
	size_t nunits, nsens, nfsc;
	rail_recording_opts ropts;
	double start, end;
	int has_end, passage, passages;
	char window[80];
	size_t nperseg, noverlap, nfft;
	int nperseg_set, noverlap_set, nfft_set;
	rail_detrend detrend;
	rail_scaling scaling;
	rail_average average;
	double confidence;
	char **meta;
	size_t nmeta;
	const char *meta_file, *meta_speed_col;
	rail_metafile *mf;
	double speed;
	int has_speed;
	const char *store;
	char *store_abs;		/* the absolute path (allocated) */
	char store_err[PATH_MAX + 64];	/* why the store cannot be used */
	int quiet;
	const char *stem;	/* the record name's stem of the source read */
} o;


static int clean_name(const char *name, char *out, size_t size);

static int analyse(rail_recording *r, const char *path, const char *name,
    int64_t first, int64_t last, const char *label, const double *cal_scale,
    char (*cal_unit)[48]);

static void
usage(void)
{
	printf(
"usage: railwelch [-hqV] [-c CH[,CH...]] [--scale K[,K...]] [--unit U[,U...]]\n"
"                 [--full-scale V[,V...]] [--sensitivity S[,S...]]\n"
"                 [--rate HZ] [--time-column NAME|N] [--skip N]\n"
"                 [--delimiter C] [--decimal C] [--start T] [--end T]\n"
"                 [--passage | --passages] [--window NAME] [--nperseg N]\n"
"                 [--noverlap N] [--nfft N] [--detrend constant|linear|none]\n"
"                 [--scaling density|spectrum] [--average mean|median]\n"
"                 [--confidence P] [--meta KEY=VALUE] [--meta-file FILE]\n"
"                 [--meta-speed-column NAME]\n"
"                 [--stdin-max SIZE] [-o STORE.h5] [FILE ...]\n"
"Welch power spectral density of each channel of each recording (any\n"
"format libsndfile reads, or CSV/TSV text; stdin when no FILE or '-').\n"
"  -c, --channel CH[,CH...] channels by number (1-based) or by their name in\n"
"                          a text header (default all)\n"
"      --scale K[,K...]    physical units per file unit, one or per channel\n"
"      --unit U[,U...]     unit of the scaled samples, one or per channel,\n"
"                          converted to SI (g is standard gravity; default\n"
"                          m s-2 with --scale, else 1)\n"
"      --full-scale V[,V...] physical value of digital full scale (5V)\n"
"      --sensitivity S[,S...] sensor sensitivity (100mV/gn, 10.2mV/(m/s2),\n"
"                          50mV/Pa): the PSD is in its unit\n"
"      --rate HZ           sample rate (needed for text without a time\n"
"                          column; replaces the file's own)\n"
"      --time-column NAME|N  text: the time column (default: detected)\n"
"      --skip N            text: N lines before the header (default: detected)\n"
"      --delimiter C       text: cell delimiter , ; tab or space (detected)\n"
"      --decimal C         text: decimal mark . or , (detected)\n"
"      --start T, --end T  keep only this span (seconds from the start)\n"
"      --passage           keep only the train pass-by (see railwelch(1))\n"
"      --passages          one record per pass-by of a continuous recording\n"
"      --window NAME       hann (default), hamming, blackman, blackmanharris,\n"
"                          nuttall, flattop, boxcar, bartlett, triang, cosine,\n"
"                          bohman, parzen, barthann, tukey:ALPHA, kaiser:BETA,\n"
"                          gaussian:STD\n"
"      --nperseg N         samples per segment (default: bins of about 5 Hz,\n"
"                          2048 at 10 kHz, 8192 at 51.2 kHz)\n"
"      --noverlap N        overlap (default nperseg/2)\n"
"      --nfft N            FFT length, zero padding (default nperseg)\n"
"      --detrend D         constant (default), linear or none\n"
"      --scaling S         density (default) or spectrum\n"
"      --average A         mean (default) or median\n"
"      --confidence P      probability of the psd_lo..psd_hi interval (0.95)\n"
"      --meta KEY=VALUE    add metadata (repeatable; speed=60km/h also sets\n"
"                          speed_mps)\n"
"      --meta-file FILE    metadata per recording from a CSV/TSV table: a\n"
"                          column file, optional start, other columns as keys\n"
"      --meta-speed-column NAME  the meta-file's speed column (default: the\n"
"                          one named speed, Geschwindigkeit, vitesse, ...)\n"
"      --stdin-max SIZE    copy at most SIZE bytes of stdin (k, M, G, T:\n"
"                          powers of 1024; default 32G)\n"
"  -o, --output STORE.h5   store every PSD in this HDF5 store\n"
"      --store STORE.h5    the same as --output\n"
"  -q, --quiet             no warnings\n"
"  -h, --help              this help\n"
"  -V, --version           version\n");
}

/* --delimiter: one character, or tab/space by name. */
static char
delimiter(const char *arg)
{
	if (strcmp(arg, "tab") == 0 || strcmp(arg, "\\t") == 0 ||
	    strcmp(arg, "\t") == 0)
		return '\t';
	if (strcmp(arg, "space") == 0 || strcmp(arg, " ") == 0)
		return ' ';
	if (strlen(arg) != 1 || strchr(",;|:", arg[0]) == NULL)
		cli_usage_error("--delimiter: '%s' is not one of , ; | : tab "
		    "space", arg);
	return arg[0];
}

/* The index of arg among the names that list(&n) gives. */
static int
pick(const char *opt, const char *arg,
    const char *const *(*list)(size_t *))
{
	size_t n;
	const char *const *names = list(&n);
	int i;

	for (i = 0; i < (int)n; i++)
		if (strcmp(arg, names[i]) == 0)
			return i;
	cli_usage_error("%s: '%s' is not one of %s%s%s%s%s", opt, arg,
	    names[0], n > 1 ? ", " : "", n > 1 ? names[1] : "",
	    n > 2 ? ", " : "", n > 2 ? names[2] : "");
}

static void
add_meta(const char *arg)
{
	const char *eq = strchr(arg, '='), *own;
	size_t k;
	char key[128];

	if (eq == NULL || eq == arg || (size_t)(eq - arg) >= sizeof key)
		cli_usage_error("--meta: '%s' is not KEY=VALUE", arg);
	k = (size_t)(eq - arg);
	memcpy(key, arg, k);
	key[k] = '\0';
	if (strcspn(key, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
	    "0123456789_.-") != 0 || strspn(key, "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
	    "abcdefghijklmnopqrstuvwxyz0123456789_.-") != k)
		cli_usage_error("--meta: bad key '%s' (letters, digits, _ . -)",
		    key);
	if ((own = rail_stream_own_key(key)) != NULL)
		cli_usage_error("--meta: '%s' is a key written by %s: give it "
		    "another name", key, own);
	if (strchr(eq + 1, '\n') != NULL)
		cli_usage_error("--meta: the value of '%s' has a newline", key);
	if (strcmp(key, "speed") == 0) {
		o.speed = cli_speed("--meta speed", eq + 1);
		/* A pass-by's speed, which railmatch would refuse later. */
		if (!(o.speed > 0))
			cli_usage_error("--meta speed: %s is not positive",
			    eq + 1);
		o.has_speed = 1;
	}
	o.meta = rail_realloc(o.meta, (o.nmeta + 1) * sizeof *o.meta);
	if (o.meta == NULL)
		cli_out_of_memory();
	o.meta[o.nmeta++] = (char *)arg;
}

/* "1,3", "MP2_vertikal,MP3": numbers, or names of a text header's
 * columns (resolved per file by channel_numbers). */
/* Whether --meta gives key (it overrides the meta-file). */
static int
meta_given(const char *key)
{
	size_t i, n = strlen(key);

	for (i = 0; i < o.nmeta; i++)
		if (strncmp(o.meta[i], key, n) == 0 && o.meta[i][n] == '=')
			return 1;
	return 0;
}

/*
 * --meta-file: its keys are checked as --meta's are, and no row may name
 * two of the recordings (a usage error: the command line is ambiguous).
 */
static void
load_meta_file(int argc, char **argv)
{
	size_t i, k, named, unnamed, shown;

	if ((o.mf = rail_metafile_open(o.meta_file, o.meta_speed_col)) == NULL)
		cli_usage_error("--meta-file %s: %s", o.meta_file, rail_error());
	for (k = 0; k < rail_metafile_nkeys(o.mf); k++)
		if (strcmp(rail_metafile_key(o.mf, k), "speed") == 0)
			break;
	if (k == rail_metafile_nkeys(o.mf))
		cli_warn(o.meta_file, "no speed column (speed [km/h], Speed "
		    "(m/s), speed_kmh, Geschwindigkeit [km/h], vitesse [km/h], "
		    "or --meta-speed-column NAME): the records get no "
		    "speed_mps");
	if (rail_metafile_bind(o.mf, argv, (size_t)argc) < 0)
		cli_usage_error("--meta-file %s: %s", o.meta_file, rail_error());
	/* Rows that name none of the recordings: said when fewer rows name
	 * none than one (a typo, a file left out), not in a run over a part
	 * of the campaign (a job of GNU parallel), where most name none. */
	for (i = named = 0; i < rail_metafile_rows(o.mf); i++)
		named += rail_metafile_given(o.mf, i);
	unnamed = rail_metafile_rows(o.mf) - named;
	if (o.quiet || unnamed == 0 || unnamed >= named)
		return;
	for (i = shown = 0; i < rail_metafile_rows(o.mf); i++)
		if (!rail_metafile_given(o.mf, i) && shown++ < 10)
			cli_warn(o.meta_file, "line %ld: '%s' names none of the "
			    "recordings given", rail_metafile_line(o.mf, i),
			    rail_metafile_file(o.mf, i));
	if (shown > 10)
		cli_warn(o.meta_file, "%zu more rows name none of the "
		    "recordings given", shown - 10);
}

/* A size in bytes: a whole number, then k, M, G or T (powers of 1024). */
static int64_t
parse_size(const char *opt, const char *arg)
{
	static const char suffix[] = "kMGT";
	const char *p;
	char *end;
	double v;
	int i;

	errno = 0;
	v = strtod(arg, &end);
	if (end == arg || errno != 0 || !(v >= 1))
		cli_usage_error("%s: '%s' is not a size in bytes", opt, arg);
	if (*end != '\0') {
		if ((p = strchr(suffix, *end)) == NULL || end[1] != '\0')
			cli_usage_error("%s: '%s': a size is N, Nk, NM, NG or "
			    "NT", opt, arg);
		for (i = 0; i <= p - suffix; i++)
			v *= 1024;
	}
	if (!(v <= 0x1p62))
		cli_usage_error("%s: '%s' is too large", opt, arg);
	return (int64_t)v;
}

static void
parse_channels(const char *arg)
{
	char *copy, *tok, *save = NULL, *end;
	size_t n = 1, i, j;
	const char *p;
	long v;

	for (p = arg; *p != '\0'; p++)
		n += *p == ',';
	o.chan = rail_calloc(n, sizeof *o.chan);
	o.chan_name = rail_calloc(n, sizeof *o.chan_name);
	if (o.chan == NULL || o.chan_name == NULL || (copy = rail_strdup(arg)) == NULL)
		cli_out_of_memory();
	for (i = 0, tok = strtok_r(copy, ",", &save); tok != NULL;
	    tok = strtok_r(NULL, ",", &save), i++) {
		errno = 0;
		v = strtol(tok, &end, 10);
		if (*tok != '\0' && *end == '\0' && errno == 0) {
			if (v < 1 || v > 65536)
				cli_usage_error("--channel: %s is not a channel "
				    "number", tok);
			o.chan[i] = (int)v;
		} else if (isdigit((unsigned char)*tok) || *tok == '-' ||
		    *tok == '+')
			cli_usage_error("--channel: %s is not a channel number",
			    tok);
		else if ((o.chan_name[i] = rail_strdup(tok)) == NULL)
			cli_out_of_memory();
		for (j = 0; j < i; j++)
			if ((o.chan[i] && o.chan[j] == o.chan[i]) ||
			    (o.chan_name[i] && o.chan_name[j] &&
			    strcmp(o.chan_name[j], o.chan_name[i]) == 0))
				cli_usage_error("--channel: channel %s is given "
				    "twice", tok);
	}
	free(copy);
	if (i != n || n == 0)
		cli_usage_error("--channel: '%s' has an empty item", arg);
	o.nchan = n;
}

/* The channel numbers of -c for recording r (names looked up in its
 * header); NULL with a message. */
static int *
channel_numbers(rail_recording *r)
{
	int *ch, k, nch = rail_recording_channels(r);
	const char *nm;
	char cl[64];
	size_t i, j;

	if ((ch = rail_malloc(o.nchan * sizeof *ch)) == NULL) {
		rail_fail("out of memory");
		return NULL;
	}
	for (i = 0; i < o.nchan; i++) {
		ch[i] = o.chan[i];
		if (o.chan_name[i] == NULL)
			continue;
		for (k = 1; k <= nch; k++)
			if ((nm = rail_recording_channel_name(r, k)) != NULL &&
			    (strcmp(nm, o.chan_name[i]) == 0 || (clean_name(nm,
			    cl, sizeof cl) == 0 && strcmp(cl, o.chan_name[i]) ==
			    0)))
				break;
		if (k > nch) {
			rail_fail("no channel named '%s'", o.chan_name[i]);
			free(ch);
			return NULL;
		}
		ch[i] = k;
		for (j = 0; j < i; j++)
			if (ch[j] == k) {
				rail_fail("--channel: channel %d is given twice",
				    k);
				free(ch);
				return NULL;
			}
	}
	return ch;
}

/*
 * The record name of channel ch: "stem/NAME" after a text header's name
 * when every channel of the file has a distinct one made of letters,
 * digits and _ . - + (others become _), else "stem/chN".
 */
static void
record_name(rail_recording *r, const char *stem, int ch, char *buf,
    size_t size)
{
	char a[64], b[64];
	int k, nch = rail_recording_channels(r);

	snprintf(buf, size, "%s/ch%d", stem, ch);
	if (clean_name(rail_recording_channel_name(r, ch), a, sizeof a) < 0)
		return;
	for (k = 1; k <= nch; k++) {
		if (k == ch)
			continue;
		if (clean_name(rail_recording_channel_name(r, k), b,
		    sizeof b) < 0 || strcmp(a, b) == 0)
			return;
	}
	if ((size_t)snprintf(buf, size, "%s/%s", stem, a) >= size)
		snprintf(buf, size, "%s/ch%d", stem, ch);
}

static void
record_stem(const char *path, char *buf, size_t size)
{
	const char *b = strrchr(path, '/'), *dot;
	char *e;
	size_t n;

	if (strcmp(path, "-") == 0) {
		snprintf(buf, size, "stdin");
		return;
	}
	b = b ? b + 1 : path;
	dot = strrchr(b, '.');
	n = dot != NULL && dot != b ? (size_t)(dot - b) : strlen(b);
	/* Escaped as the store escapes names (rail-store(5), Names), and cut
	 * to fit before an escape, never inside one. */
	if ((e = rail_malloc(3 * n + 1)) == NULL)
		cli_out_of_memory();
	n = rail_escape_n(b, n, RAIL_ESC_PERCENT | RAIL_ESC_NOT_UTF8 |
	    RAIL_ESC_LEAD, e);
	if (n >= size)
		n = size - 1;
	if (n >= 1 && e[n - 1] == '%')
		n -= 1;
	else if (n >= 2 && e[n - 2] == '%')
		n -= 2;
	snprintf(buf, size, "%.*s", (int)n, e);
	free(e);
}

/*
 * The stem of a source given as path, by the store's rule from the
 * current directory (rail-store(5), Names): its canonical path relative
 * to the current directory, or absolute without its '/', without the
 * extension.  Allocated.
 */
static char *
path_stem(const char *path, const char *canon)
{
	char cwd[PATH_MAX], *s;
	const char *rel = canon + 1;
	size_t n;

	if (getcwd(cwd, sizeof cwd) != NULL && strcmp(cwd, "/") != 0 &&
	    strncmp(canon, cwd, (n = strlen(cwd))) == 0 && canon[n] == '/')
		rel = canon + n + 1;
	if (*rel == '\0' || (s = rail_store_path_name(rel)) == NULL) {
		char stem[PATH_MAX];

		/* No name of its path: its stem, as before. */
		rail_error_clear();
		record_stem(path, stem, sizeof stem);
		if ((s = rail_strdup(stem)) == NULL)
			cli_out_of_memory();
	}
	return s;
}

struct src {
	size_t i;		/* in argv */
	char *canon;		/* realpath, or the path as given */
};

static char **src_stem;		/* the stems, by argv index */

static int
src_cmp(const void *x, const void *y)
{
	const struct src *a = x, *b = y;
	int c = strcmp(src_stem[a->i], src_stem[b->i]);

	return c != 0 ? c : (a->i > b->i) - (a->i < b->i);
}

struct file_id {
	dev_t dev;
	ino_t ino;
	int i;			/* in argv */
};

static int
file_id_cmp(const void *x, const void *y)
{
	const struct file_id *a = x, *b = y;

	if (a->dev != b->dev)
		return a->dev < b->dev ? -1 : 1;
	if (a->ino != b->ino)
		return a->ino < b->ino ? -1 : 1;
	return (a->i > b->i) - (a->i < b->i);
}

/*
 * For each source, the first source before it that is the same regular
 * file (a symbolic or hard link to it, ./run.wav beside run.wav), or -1:
 * one recording read under two names would be two records of one
 * pass-by, counted twice by the campaign tools.
 */
static int *
same_files(int argc, char **argv)
{
	struct file_id *v = rail_calloc((size_t)argc + 1, sizeof *v);
	int *first = rail_calloc((size_t)argc + 1, sizeof *first);
	struct stat sb;
	int i, j, n = 0;

	if (v == NULL || first == NULL)
		cli_out_of_memory();
	for (i = 0; i < argc; i++) {
		first[i] = -1;
		if (strcmp(argv[i], "-") != 0 && stat(argv[i], &sb) == 0 &&
		    S_ISREG(sb.st_mode)) {
			v[n].dev = sb.st_dev;
			v[n].ino = sb.st_ino;
			v[n++].i = i;
		}
	}
	qsort(v, (size_t)n, sizeof *v, file_id_cmp);
	for (i = 0; i < n; i = j)
		for (j = i + 1; j < n && v[j].dev == v[i].dev &&
		    v[j].ino == v[i].ino; j++)
			first[v[j].i] = v[i].i;
	free(v);
	return first;
}

/*
 * The stem of each source's record names (SPEC §6: a stream's record
 * names are unique per source): the file's name without its extension,
 * unless another source of this run has that stem; then both are named by
 * their path (path_stem), "a/run" and "b/run".  A source whose stem is
 * still another's (run.wav and run.flac side by side) gets NULL, and in
 * *why the source that has it, unless a store is named: with -o, the store
 * names the records and refuses such a pair itself.
 */
static char **
source_stems(int argc, char **argv, char ***why)
{
	struct src *v;
	char **out, **msg, *rp;
	size_t i, j, k, n = (size_t)argc;

	out = rail_calloc(n, sizeof *out);
	msg = rail_calloc(n, sizeof *msg);
	v = rail_calloc(n, sizeof *v);
	if (out == NULL || msg == NULL || v == NULL)
		cli_out_of_memory();
	for (i = 0; i < n; i++) {
		char stem[PATH_MAX];

		record_stem(argv[i], stem, sizeof stem);
		if ((out[i] = rail_strdup(stem)) == NULL)
			cli_out_of_memory();
		v[i].i = i;
		v[i].canon = NULL;
	}
	src_stem = out;
	qsort(v, n, sizeof *v, src_cmp);
	for (i = 0; i < n; i = j) {
		int distinct = 0;

		for (j = i + 1; j < n && strcmp(out[v[j].i], out[v[i].i]) == 0;
		    j++)
			;
		if (j - i < 2)
			continue;
		for (k = i; k < j; k++) {
			const char *a = argv[v[k].i];

			rp = strcmp(a, "-") == 0 ? NULL : realpath(a, NULL);
			v[k].canon = rail_strdup(rp != NULL ? rp : a);
			free(rp);
			if (v[k].canon == NULL)
				cli_out_of_memory();
			if (strcmp(v[k].canon, v[i].canon) != 0)
				distinct = 1;
		}
		for (k = i; distinct && k < j; k++) {
			if (strcmp(argv[v[k].i], "-") == 0 ||
			    v[k].canon[0] != '/')
				continue;
			free(out[v[k].i]);
			out[v[k].i] = path_stem(argv[v[k].i], v[k].canon);
		}
	}
	/* Names still shared by different sources: the later refused. */
	qsort(v, n, sizeof *v, src_cmp);
	for (i = 0; i < n; i = j) {
		for (j = i + 1; j < n && strcmp(out[v[j].i], out[v[i].i]) == 0;
		    j++)
			if ((v[j].canon == NULL || v[i].canon == NULL ||
			    strcmp(v[j].canon, v[i].canon) != 0) &&
			    (msg[v[j].i] = rail_strdup(argv[v[i].i])) == NULL)
				cli_out_of_memory();
	}
	for (i = 0; i < n; i++) {
		free(v[i].canon);
		if (msg[i] != NULL && o.store != NULL) {
			free(msg[i]);
			msg[i] = NULL;
		} else if (msg[i] != NULL) {
			free(out[i]);
			out[i] = NULL;
		}
	}
	free(v);
	*why = msg;
	return out;
}

/* A channel name as a record component, or -1: none, too long, or one
 * shaped like another channel's "chN". */
static int
clean_name(const char *name, char *out, size_t size)
{
	size_t i, n;

	if (name == NULL || *name == '\0' || (n = strlen(name)) >= size)
		return -1;
	for (i = 0; i < n; i++)
		out[i] = isalnum((unsigned char)name[i]) ||
		    strchr("_.-+", name[i]) != NULL ? name[i] : '_';
	out[n] = '\0';
	if (out[0] == '.' || (out[0] == 'c' && out[1] == 'h' &&
	    strspn(out + 2, "0123456789") == n - 2))
		return -1;
	return 0;
}

/*
 * The frame at t >= 0 seconds.  Beyond 2^62 frames (no recording is that
 * long) it saturates: llround of a value outside int64_t is undefined.
 */
static int64_t
frame_at(double t, double fs)
{
	double f = t * fs;

	if (!(f < 0x1p62))
		return (int64_t)1 << 62;
	return (int64_t)llround(f);
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The clipping warning of one channel (rule: rail_recording_stats). */
static void
warn_clipping(const char *name, int ch, const rail_channel_stats *st,
    double fs, const char *unit)
{
	char a[400] = "", b[400] = "";
	const char *sp = strcmp(unit, "1") ? " " : "";
	const char *u = strcmp(unit, "1") ? unit : "";

	if (st->clip_max)
		snprintf(a, sizeof a, "%lld samples at the maximum %.6g%s%s",
		    (long long)st->n_max, st->max, sp, u);
	if (st->clip_min)
		snprintf(b, sizeof b, "%s%lld %s the minimum %.6g%s%s",
		    st->clip_max ? " and " : "", (long long)st->n_min,
		    st->clip_max ? "at" : "samples at", st->min, sp, u);
	cli_warn(name, "channel %d: clipped (%s%s; first at %.4f s)", ch, a,
	    b, (double)st->first_clip / fs);
}

/* The value of list l (n values) for channel j of nsel, or NULL. */
static const struct cal *
cal_of(const struct cal *l, size_t n, size_t j, size_t nsel, const char *opt)
{
	if (n == 0)
		return NULL;
	if (n != 1 && n != nsel) {
		rail_fail("%s: %zu values for %zu channel%s", opt, n, nsel,
		    nsel == 1 ? "" : "s");
		return NULL;
	}
	return &l[n == 1 ? 0 : j];
}

/*
 * A text channel's unit from its header, units row or preamble ("m/s²",
 * "[g]", "mV"; LabVIEW's default label "Volts" as V), converted to SI as
 * --unit is (a header's g is standard gravity); a unit the signal-unit
 * parser does not know leaves the samples as they are, in unit 1.
 */
static void
header_unit(rail_recording *r, size_t j, double *scale, char *unit,
    size_t size)
{
	const char *given;
	double f;
	char si[48];

	given = rail_recording_channel_unit(r, rail_recording_selected(r, j));
	if (given == NULL)
		return;
	if (strcasecmp(given, "volts") == 0 || strcasecmp(given, "volt") == 0)
		given = "V";
	if (rail_signal_unit(given, &f, si, sizeof si) < 0) {
		rail_error_clear();
		return;
	}
	*scale *= f;
	snprintf(unit, size, "%s", si);
}

/*
 * The factor and unit of each selected channel: from --scale (m s-2), or
 * the physical value of full scale (--full-scale, or the one the file
 * states), divided by a sensitivity in volts per unit, or a --unit.
 * Samples of a sound file are relative to full scale; of a text table,
 * as written (volts, for --sensitivity alone).
 */
static int
calibrate(rail_recording *r, size_t nsel, double *scale, char (*unit)[48])
{
	const struct cal *c;
	struct cal stated;
	int has_stated = 0, sound = rail_recording_full_scale(r);
	size_t j;

	if (sound && o.nscale == 0 && o.nfsc == 0 && o.nunits == 0)
		has_stated = rail_recording_stated_full_scale(r, &stated.v,
		    stated.si, sizeof stated.si);
	if (o.nscale > 1 && o.nscale != nsel)
		return rail_fail("--scale: %zu factors for %zu channel%s",
		    o.nscale, nsel, nsel == 1 ? "" : "s");
	for (j = 0; j < nsel; j++) {
		scale[j] = o.nscale ? o.scale[o.nscale == 1 ? 0 : j] : 1;
		snprintf(unit[j], sizeof unit[j], "%s", o.nscale ? "m s-2" :
		    "1");
		if (o.nfsc > 0) {
			if (!sound)
				return rail_fail("--full-scale: a text table's "
				    "values are not relative to a full scale");
			if ((c = cal_of(o.fsc, o.nfsc, j, nsel,
			    "--full-scale")) == NULL)
				return -1;
			scale[j] = c->v;
			snprintf(unit[j], sizeof unit[j], "%s", c->si);
		} else if (has_stated) {
			scale[j] = stated.v;
			snprintf(unit[j], sizeof unit[j], "%s", stated.si);
		}
		if (o.nsens > 0) {
			/* A header's unit says what the values are. */
			if (!sound && o.nscale == 0)
				header_unit(r, j, &scale[j], unit[j],
				    sizeof unit[j]);
			if (sound && o.nfsc == 0 && !has_stated)
				return rail_fail("--sensitivity: a sound file's "
				    "samples are relative to full scale: give "
				    "--full-scale (e.g. 5V)");
			if (strcmp(unit[j], "V") != 0 &&
			    strcmp(unit[j], "1") != 0)
				return rail_fail("--sensitivity: the samples are "
				    "in %s, not volts", unit[j]);
			if ((c = cal_of(o.sens, o.nsens, j, nsel,
			    "--sensitivity")) == NULL)
				return -1;
			scale[j] /= c->v;
			snprintf(unit[j], sizeof unit[j], "%s", c->si);
		}
		if (o.nunits > 0) {
			if ((c = cal_of(o.units, o.nunits, j, nsel,
			    "--unit")) == NULL)
				return -1;
			scale[j] *= c->v;
			snprintf(unit[j], sizeof unit[j], "%s", c->si);
		} else if (!sound && o.nscale == 0 && o.nsens == 0)
			header_unit(r, j, &scale[j], unit[j], sizeof unit[j]);
	}
	return 0;
}

/* A comma-separated list for a calibration option (a usage error if bad). */
static void
parse_cal(const char *opt, const char *arg, struct cal **out, size_t *n)
{
	char *copy, *p, *q;
	struct cal *l = NULL;
	size_t k = 0;
	int rc, depth;

	free(*out);
	if ((copy = rail_strdup(arg)) == NULL)
		cli_out_of_memory();
	for (p = copy; ; p = q + 1) {
		/* A comma inside parentheses belongs to the unit. */
		for (q = p, depth = 0; *q != '\0' && (*q != ',' || depth > 0);
		    q++)
			depth += (*q == '(') - (*q == ')');
		if ((l = rail_realloc(l, (k + 1) * sizeof *l)) == NULL)
			cli_out_of_memory();
		rc = 0;
		if (*q == ',')
			*q = '\0';
		else
			q = NULL;
		if (strcmp(opt, "--unit") == 0)
			rc = rail_signal_unit(p, &l[k].v, l[k].si, sizeof l[k].si);
		else if (strcmp(opt, "--sensitivity") == 0)
			rc = rail_sensitivity_parse(p, &l[k].v, l[k].si,
			    sizeof l[k].si);
		else {
			/* --full-scale: volts, or a physical value (200m/s2). */
			char *end;
			double x;

			x = strtod(p, &end);
			if (end == p || !isfinite(x) || !(x > 0))
				cli_usage_error("%s: '%s' is not a positive value",
				    opt, p);
			while (*end == ' ')
				end++;
			if (*end == '\0') {
				l[k].v = x;
				snprintf(l[k].si, sizeof l[k].si, "1");
			} else if ((rc = rail_signal_unit(end, &l[k].v, l[k].si,
			    sizeof l[k].si)) == 0)
				l[k].v *= x;
		}
		if (rc < 0)
			cli_usage_error("%s: %s", opt, rail_error());
		k++;
		if (q == NULL)
			break;
	}
	free(copy);
	*out = l;
	*n = k;
}

/* Whether a block could not be stored (the run's status is then 1). */
static int store_failed;

/*
 * A block whose storing ended (rail_store_put_queued): a store that failed
 * costs only the storing; the block goes out under its stem name, without
 * the store key (railpeaks does the same).  arg: the recording's name.
 */
static void
stored(void *arg, rail_block *b, int rc)
{
	char *name = arg;

	if (rc < 0) {
		cli_warn(name, "store %s: %s", o.store, rail_error());
		rail_block_unset(b, "store");
		store_failed = 1;
	}
	cli_write_block(b);
	rail_block_free(b);
	free(name);
}

/*
 * Between reads and after each record: spooled output to the next tool as
 * it takes it, and the queued group stored when due, sooner when the next
 * tool has nothing to read.
 */
static void
pass_on(void)
{
	cli_spool_drain();
	if (cli_reader_waiting())
		rail_store_flush_idle();
	else
		rail_store_flush_due();
}

/*
 * One recording: every selected channel; -1 with a message when nothing
 * could be done, 1 when a failure was reported but some output written.
 */
static int
process(const char *path, const char *name)
{
	rail_recording *r;
	double fs, native;
	int64_t first, last, frames, *pa = NULL, *pb = NULL;
	size_t k, np = 0;
	int rc = -1, *chn = NULL;
	double *cal_scale = NULL;
	char (*cal_unit)[48] = NULL;
	size_t nsel;
	char label[32];

	if ((r = rail_recording_open(path, &o.ropts)) == NULL)
		return -1;
	/* A NaN in one channel does not cost the others their PSD. */
	rail_recording_tolerate_nonfinite(r, 1);
	fs = rail_recording_rate(r);
	native = rail_recording_native_rate(r);
	if (!o.quiet && rail_recording_note(r) != NULL)
		cli_warn(name, "read as %s", rail_recording_note(r));
	if (!o.quiet && rail_recording_warning(r) != NULL)
		cli_warn(name, "%s", rail_recording_warning(r));
	if (!o.quiet && o.ropts.rate > 0 && native > 0 && native != fs)
		cli_warn(name, "--rate %.9g Hz replaces the file's own rate "
		    "%.9g Hz", fs, native);
	if (o.nchan > 0 && (chn = channel_numbers(r)) == NULL)
		goto out;
	if (rail_recording_select(r, chn, o.nchan, NULL, 0) < 0)
		goto out;
	nsel = rail_recording_nselected(r);
	cal_scale = rail_calloc(nsel, sizeof *cal_scale);
	cal_unit = rail_calloc(nsel, sizeof *cal_unit);
	if (cal_scale == NULL || cal_unit == NULL)
		goto out;
	if (calibrate(r, nsel, cal_scale, cal_unit) < 0 ||
	    rail_recording_select(r, chn, o.nchan, cal_scale, nsel) < 0)
		goto out;
	frames = rail_recording_frames(r);
	first = frame_at(o.start, fs);
	last = o.has_end ? frame_at(o.end, fs) : -1;
	if (frames == 0) {
		rail_fail("no samples");
		goto out;
	}
	if (frames >= 0 && first >= frames) {
		rail_fail("--start %g s is beyond the end (%.6g s)", o.start,
		    (double)frames / fs);
		goto out;
	}
	if (!o.quiet && frames >= 0 && last > frames)
		cli_warn(name, "--end %g s is beyond the end of the recording "
		    "(%.6g s)", o.end, (double)frames / fs);
	if (rail_recording_gate(r, first, last) < 0)
		goto out;
	if (o.passage && rail_recording_passage(r, &first, &last) < 0)
		goto out;
	if (!o.passages) {
		rc = analyse(r, path, name, first, last, NULL, cal_scale, cal_unit);
		goto out;
	}
	/* One record per pass-by, named by its start. */
	if (rail_recording_passages(r, &pa, &pb, &np) < 0)
		goto out;
	for (rc = 0, k = 0; k < np; k++) {
		snprintf(label, sizeof label, "t%07.1f", (double)pa[k] / fs);
		if (rail_recording_gate(r, pa[k], pb[k]) < 0) {
			rc = -1;
			goto out;
		}
		switch (analyse(r, path, name, pa[k], pb[k], label, cal_scale,
		    cal_unit)) {
		case -1:
			cli_warn(name, "%s: %s", label, rail_error());
			/* FALLTHROUGH */
		case 1:
			rc = 1;
		}
	}
out:
	free(cal_scale);
	free(cal_unit);
	free(pa);
	free(pb);
	free(chn);
	rail_recording_close(r);
	return rc;
}

/*
 * The default segment at sample rate fs: the power of two nearest fs / 5 Hz
 * but at least 2048 (2048 from 7.2 to 14.5 kHz, as at 10 kHz; 8192 at 44.1
 * to 51.2 kHz), so that bins are about 5 Hz wide at any rate and no narrow
 * resonance is smeared into 25 Hz bins.
 */
static size_t
default_nperseg(double fs)
{
	size_t n = 2048;

	while (n < ((size_t)1 << 24) && fs / 5 >= (double)n * M_SQRT2)
		n *= 2;
	return n;
}

/*
 * The segment at sample rate fs: --nperseg, or by default
 * default_nperseg(fs).  --noverlap (default half the segment) and --nfft
 * (default the segment) as given.  Bins wider than 10 Hz are warned about.
 */
static int
segment(double fs, rail_welch_opts *wo)
{
	size_t n = o.nperseg_set ? o.nperseg : default_nperseg(fs);

	wo->nperseg = n;
	wo->noverlap = o.noverlap_set ? o.noverlap : n / 2;
	wo->nfft = o.nfft_set ? o.nfft : n;
	if (wo->noverlap >= n)
		return rail_fail("--noverlap %zu must be less than nperseg %zu "
		    "(the default at %g Hz)", wo->noverlap, n, fs);
	if (wo->nfft < n)
		return rail_fail("--nfft %zu must be at least nperseg %zu (the "
		    "default at %g Hz)", wo->nfft, n, fs);
	return 0;
}

/* Bins wider than 10 Hz (a --nperseg short for the rate), once a file. */
static void
coarse_bins(const char *name, double fs, size_t nperseg)
{
	static const char *said;

	if (o.quiet || said == name || !(fs / (double)nperseg > 10))
		return;
	said = name;
	cli_warn(name, "bins of %.3g Hz (nperseg %zu at %g Hz): a resonance a "
	    "few bins wide loses its prominence; --nperseg %zu gives about "
	    "5 Hz", fs / (double)nperseg, nperseg, fs, default_nperseg(fs));
}

/*
 * The PSDs of the gated span [first, last) of r, one block per selected
 * channel; label names a pass-by of --passages (else NULL).  -1 with a
 * message when nothing could be done, 1 when a failure was reported but
 * some output written.
 */
/* "railwelch: NAME: 42% " on a terminal, the name escaped as in every
 * message; p < 0 clears it. */
static void
show_progress(const char *name, double p)
{
	char *e = rail_escape(name, 0);
	const char *s = e != NULL ? e : name;

	if (p >= 0)
		fprintf(stderr, "\r%s: %s: %3.0f%% ", cli_progname, s, 100 * p);
	else
		fprintf(stderr, "\r%*s\r", (int)(strlen(cli_progname) +
		    strlen(s) + 10), "");
	free(e);
}

static int
analyse(rail_recording *r, const char *path, const char *name, int64_t first,
    int64_t last, const char *label, const double *cal_scale,
    char (*cal_unit)[48])
{
	rail_welch **w = NULL;
	rail_welch_opts wo;
	rail_channel_stats st;
	double **chan = NULL, fs = rail_recording_rate(r), *freq = NULL;
	double *psd = NULL, *lo = NULL, *hi = NULL, t_last = 0, t0 = now(), p;
	double amp;
	int64_t frames = rail_recording_frames(r), nread = 0;
	size_t nsel = rail_recording_nselected(r), j, k, nb;
	long got;
	int rc = -1, progress = 0, ch, failed = 0, storing, nbad = 0;
	char stem[PATH_MAX], rec[PATH_MAX + 64], sha[65];
	int has_row = 0;
	long ntimed = 0, unplaced = 0;
	size_t mrow = 0;
	const char *cell;
	rail_psd_opts po;
	char *bad = NULL;
	const char *shap = NULL;
	struct stat sb;
	rail_block *b = NULL;

	rail_welch_opts_init(&wo);
	if (segment(fs, &wo) < 0)
		goto out;
	/* Memory follows the recording: no segment longer than it is made. */
	if (frames >= 0 && (last < 0 || last > frames ? frames : last) - first <
	    (int64_t)wo.nperseg) {
		rail_fail("shorter than one segment: %lld samples, nperseg %zu",
		    (long long)((last < 0 || last > frames ? frames : last) -
		    first), wo.nperseg);
		goto out;
	}
	wo.window_name = o.window;
	wo.detrend = o.detrend;
	wo.scaling = o.scaling;
	wo.average = o.average;
	chan = rail_calloc(nsel, sizeof *chan);
	w = rail_calloc(nsel, sizeof *w);
	if (chan == NULL || w == NULL)
		goto out;
	for (j = 0; j < nsel; j++)
		if ((w[j] = rail_welch_new(&wo)) == NULL)
			goto out;
	progress = !o.quiet && isatty(STDERR_FILENO) &&
	    (frames > (int64_t)1 << 22 || frames < 0);
	/* The samples go straight into each accumulator's segment buffer. */
	for (;;) {
		for (j = 0; j < nsel; j++)
			if ((chan[j] = rail_welch_space(w[j], BLOCK)) == NULL)
				goto out;
		if ((got = rail_recording_read(r, chan, BLOCK)) <= 0)
			break;
		for (j = 0; j < nsel; j++)
			if (rail_welch_commit(w[j], (size_t)got) < 0)
				goto out;
		nread += got;
		/* Records of earlier files or passages are not held back by a
		 * long recording. */
		pass_on();
		if (progress && now() - t_last > 0.25 && now() - t0 > 1) {
			t_last = now();
			p = rail_recording_progress(r);
			if (p >= 0)
				show_progress(name, p);
		}
	}
	if (progress && t_last > 0)
		show_progress(name, -1);
	if (got < 0)
		goto out;
	if (nread == 0 && frames < 0) {
		/* Text: its end is known now. */
		if (first > 0)
			rail_fail("--start %g s is beyond the end (%.6g s)",
			    o.start, (double)rail_recording_position(r) / fs);
		else
			rail_fail("no samples");
		goto out;
	}
	if (!o.quiet && frames < 0 && !o.passage && !o.passages &&
	    last > first + nread)
		cli_warn(name, "--end %g s is beyond the end of the recording "
		    "(%.6g s)", o.end, (double)(first + nread) / fs);
	if ((bad = rail_calloc(nsel, 1)) == NULL)
		goto out;
	for (j = 0; j < nsel; j++) {
		rail_recording_stats(r, j, &st);
		if (st.first_bad < 0)
			continue;
		/* A text cell: its line and column, and the time. */
		if ((cell = rail_recording_bad_cell(r, j)) != NULL)
			cli_warn(name, "%s (channel %d, t = %.6f s)", cell,
			    rail_recording_selected(r, j),
			    (double)st.first_bad / fs);
		else
			cli_warn(name, "channel %d: %s at sample %lld (t = %.6f s)",
			    rail_recording_selected(r, j), st.bad_nan ? "NaN" :
			    "Inf", (long long)st.first_bad,
			    (double)st.first_bad / fs);
		bad[j] = 1;
		nbad++;
		failed = 1;
	}
	if (nbad == (int)nsel) {
		rc = 1;
		goto out;
	}
	if (rail_welch_nsegments(w[0]) == 0) {
		rail_fail("shorter than one segment: %lld samples, nperseg %zu",
		    (long long)nread, wo.nperseg);
		goto out;
	}
	/* Warnings once the whole input is known to be good. */
	coarse_bins(name, fs, wo.nperseg);
	for (j = 0; j < nsel && !o.quiet; j++) {
		if (bad[j])
			continue;
		rail_recording_stats(r, j, &st);
		ch = rail_recording_selected(r, j);
		if (rail_unit_quantity(cal_unit[j]) == NULL)
			cli_warn(name, "channel %d: the samples are in %s, no "
			    "quantity a rail sensor measures (acceleration m "
			    "s-2, velocity m s-1, displacement m, force N, "
			    "pressure Pa, strain 1, voltage V)%s", ch,
			    cal_unit[j], strncmp(cal_unit[j], "s-", 2) == 0 ?
			    "; 'ms' is milliseconds: for metres per second "
			    "write 'm s-2', 'm/s2'" : "");
		if (st.clip_max || st.clip_min)
			warn_clipping(name, ch, &st, fs, cal_unit[j]);
		/* (Samples out of the range of doubles' squares fail below.) */
		if (fabs(st.mean) > 0.1 * st.std && st.mean != 0 &&
		    fmax(fabs(st.max), fabs(st.min)) >=
		    RAIL_WELCH_MIN_AMPLITUDE && fmax(fabs(st.max),
		    fabs(st.min)) <= RAIL_WELCH_MAX_AMPLITUDE)
			cli_warn(name, "channel %d: DC offset %.4g%s%s (%.3g "
			    "standard deviations)", ch, st.mean,
			    strcmp(cal_unit[j], "1") ? " " : "",
			    strcmp(cal_unit[j], "1") ? cal_unit[j] : "",
			    st.std > 0 ? fabs(st.mean) / st.std : INFINITY);
	}
	storing = o.store != NULL && o.store_err[0] == '\0';
	if (o.store != NULL && !storing) {
		cli_warn(name, "store %s", o.store_err);
		failed = 1;
	}
	if (storing) {
		if (strcmp(path, "-") == 0)
			shap = rail_recording_sha256(r);
		else if (stat(path, &sb) == 0 && S_ISREG(sb.st_mode)) {
			if (rail_sha256_file(path, sha) < 0)
				goto out;
			shap = sha;
		}
	}
	nb = rail_welch_nbins(w[0]);
	freq = rail_calloc(nb, sizeof *freq);
	psd = rail_calloc(nb, sizeof *psd);
	lo = rail_calloc(nb, sizeof *lo);
	hi = rail_calloc(nb, sizeof *hi);
	if (freq == NULL || psd == NULL || lo == NULL || hi == NULL)
		goto out;
	/* The meta-file's row of this record. */
	if (o.mf != NULL) {
		has_row = rail_metafile_match(o.mf, path, (double)first / fs,
		    (double)(first + nread) / fs, rail_recording_time_origin(r),
		    &mrow);
		if (has_row < 0)
			goto out;
		if (has_row == 0 && !o.quiet && (ntimed =
		    rail_metafile_timed(o.mf, path,
		    rail_recording_time_origin(r), &unplaced)) < 0)
			goto out;
		if (has_row == 0 && !o.quiet && ntimed == 0)
			cli_warn(name, "no row in the meta-file %s", o.meta_file);
		else if (has_row == 0 && !o.quiet && unplaced == ntimed)
			cli_warn(name, "the meta-file %s has %ld row%s for it, "
			    "but an ISO start needs a time of day for the "
			    "recording (ISO or epoch times in its time column)",
			    o.meta_file, ntimed, ntimed > 1 ? "s" : "");
		else if (has_row == 0 && !o.quiet)
			cli_warn(name, "none of the meta-file %s's %ld "
			    "row%s for it starts in %.6g..%.6g s", o.meta_file,
			    ntimed, ntimed > 1 ? "s" : "", (double)first / fs,
			    (double)(first + nread) / fs);
	}
	snprintf(stem, sizeof stem, "%s", o.stem);
	if (label != NULL && strlen(stem) + strlen(label) + 1 < sizeof stem) {
		strcat(stem, "/");
		strcat(stem, label);
	}
	for (j = 0; j < nsel; j++) {
		if (bad[j])
			continue;
		ch = rail_recording_selected(r, j);
		if (rail_welch_result(w[j], fs, freq, psd) < 0 ||
		    rail_welch_interval(w[j], o.confidence, psd, lo, hi) < 0)
			goto out;
		/* Overflow or underflow costs this channel only. */
		rail_recording_stats(r, j, &st);
		amp = fmax(fabs(st.max), fabs(st.min));
		if (rail_welch_check(psd, nb, amp) < 0 ||
		    rail_welch_check(lo, nb, amp) < 0 ||
		    rail_welch_check(hi, nb, amp) < 0) {
			cli_warn(name, "channel %d: %s", ch, rail_error());
			failed = 1;
			continue;
		}
		record_name(r, stem, ch, rec, sizeof rec);
		rail_psd_opts_init(&po);
		po.source = path;
		po.channel = ch;
		po.fs_hz = fs;
		po.n_samples = (long long)nread;
		po.start_s = (double)first / fs;
		po.end_s = (double)(first + nread) / fs;
		po.unit = cal_unit[j];
		po.scale = cal_scale[j];
		po.confidence = o.confidence;
		po.source_sha256 = shap;
		po.passage = label;
		/* A text header's name and unit of the channel, as given. */
		po.channel_name = rail_recording_channel_name(r, ch);
		po.channel_unit = rail_recording_channel_unit(r, ch);
		po.time_origin = rail_recording_time_origin(r);
		po.store = storing ? o.store_abs : NULL;
		if ((b = rail_psd_block(rec, &po, &wo, w[j], freq, psd, lo, hi,
		    nb)) == NULL)
			goto out;
		for (k = 0; has_row && k < rail_metafile_nkeys(o.mf); k++) {
			const char *mk = rail_metafile_key(o.mf, k);
			const char *mv = rail_metafile_value(o.mf, mrow, k);

			if (mv != NULL && !meta_given(mk) &&
			    rail_block_set(b, mk, mv) < 0)
				goto out;
		}
		for (k = 0; k < o.nmeta; k++) {
			char key[128];
			const char *eq = strchr(o.meta[k], '=');

			snprintf(key, sizeof key, "%.*s",
			    (int)(eq - o.meta[k]), o.meta[k]);
			if (rail_block_set(b, key, eq + 1) < 0)
				goto out;
		}
		if (o.has_speed &&
		    rail_block_set_double(b, "speed_mps", o.speed) < 0)
			goto out;
		if (!o.has_speed && has_row && !meta_given("speed") &&
		    rail_metafile_speed(o.mf, mrow) > 0 &&
		    rail_block_set_double(b, "speed_mps",
		    rail_metafile_speed(o.mf, mrow)) < 0)
			goto out;
		/* Stored with a group of records: out when it is stored
		 * (stored, below). */
		if (storing) {
			char *nm = rail_strdup(name);

			if (nm == NULL)
				goto out;
			rail_store_put_queued(o.store_abs, b, stored, nm);
			pass_on();
			b = NULL;
			continue;
		}
		cli_write_block(b);
		rail_block_free(b);
		b = NULL;
	}
	rc = failed;
out:
	free(bad);
	rail_block_free(b);
	for (j = 0; w != NULL && j < nsel; j++)
		rail_welch_free(w[j]);
	free(w);
	free(chan);
	free(freq);
	free(psd);
	free(lo);
	free(hi);
	return rc;
}

/* The store as every record names it (rail_store_abspath_dup); one that
 * cannot be opened is a runtime error (exit 1): the PSDs are still
 * written, each file reports it. */
static void
absolute_store(void)
{
	if ((o.store_abs = rail_store_abspath_dup(o.store)) == NULL)
		snprintf(o.store_err, sizeof o.store_err, "%s", rail_error());
}

int
main(int argc, char **argv)
{
	enum { O_SCALE = 256, O_UNIT, O_RATE, O_TCOL, O_START, O_END,
		O_PASSAGE, O_WINDOW, O_NPERSEG, O_NOVERLAP, O_NFFT, O_DETREND,
		O_SCALING, O_AVERAGE, O_CONF, O_META, O_SKIP, O_DELIM, O_DECIMAL,
		O_META_FILE, O_PASSAGES, O_STDIN_MAX, O_FULL_SCALE, O_SENSITIVITY,
		O_META_SPEED };
	static const struct option longopts[] = {
		{ "average", required_argument, NULL, O_AVERAGE },
		{ "channel", required_argument, NULL, 'c' },
		{ "confidence", required_argument, NULL, O_CONF },
		{ "decimal", required_argument, NULL, O_DECIMAL },
		{ "delimiter", required_argument, NULL, O_DELIM },
		{ "detrend", required_argument, NULL, O_DETREND },
		{ "end", required_argument, NULL, O_END },
		{ "full-scale", required_argument, NULL, O_FULL_SCALE },
		{ "help", no_argument, NULL, 'h' },
		{ "meta", required_argument, NULL, O_META },
		{ "meta-file", required_argument, NULL, O_META_FILE },
		{ "meta-speed-column", required_argument, NULL, O_META_SPEED },
		{ "nfft", required_argument, NULL, O_NFFT },
		{ "noverlap", required_argument, NULL, O_NOVERLAP },
		{ "nperseg", required_argument, NULL, O_NPERSEG },
		{ "output", required_argument, NULL, 'o' },
		{ "passage", no_argument, NULL, O_PASSAGE },
		{ "passages", no_argument, NULL, O_PASSAGES },
		{ "quiet", no_argument, NULL, 'q' },
		{ "rate", required_argument, NULL, O_RATE },
		{ "scale", required_argument, NULL, O_SCALE },
		{ "scaling", required_argument, NULL, O_SCALING },
		{ "sensitivity", required_argument, NULL, O_SENSITIVITY },
		{ "skip", required_argument, NULL, O_SKIP },
		{ "start", required_argument, NULL, O_START },
		{ "stdin-max", required_argument, NULL, O_STDIN_MAX },
		{ "store", required_argument, NULL, 'o' },
		{ "time-column", required_argument, NULL, O_TCOL },
		{ "unit", required_argument, NULL, O_UNIT },
		{ "version", no_argument, NULL, 'V' },
		{ "window", required_argument, NULL, O_WINDOW },
		{ NULL, 0, NULL, 0 }
	};
	const char *window = "hann", *defpath = "-";
	int c, i, status = CLI_EXIT_OK;
	size_t j;
	char **stems, **stem_why;
	int *same;

	cli_init("railwelch");
	rail_recording_opts_init(&o.ropts);
	o.nperseg = 2048;
	o.detrend = RAIL_DETREND_CONSTANT;
	o.confidence = 0.95;
	while ((c = getopt_long(argc, argv, ":c:hqo:V", longopts, NULL)) != -1) {
		switch (c) {
		case 'c':
			free(o.chan);
			for (j = 0; j < o.nchan; j++)
				free(o.chan_name[j]);
			free(o.chan_name);
			parse_channels(optarg);
			break;
		case 'h':
			usage();
			return cli_finish(CLI_EXIT_OK);
		case 'o':
			o.store = optarg;
			break;
		case 'q':
			o.quiet = 1;
			break;
		case 'V':
			cli_version();
		case O_AVERAGE:
			o.average = pick("--average", optarg, rail_average_names);
			break;
		case O_CONF:
			o.confidence = cli_quantity("--confidence", optarg, "1");
			if (!(o.confidence > 0 && o.confidence < 1))
				cli_usage_error("--confidence: %s is not between "
				    "0 and 1", optarg);
			break;
		case O_DECIMAL:
			if (strcmp(optarg, ".") && strcmp(optarg, ","))
				cli_usage_error("--decimal: '%s' is not . or ,",
				    optarg);
			o.ropts.decimal = optarg[0];
			break;
		case O_DELIM:
			o.ropts.delimiter = delimiter(optarg);
			break;
		case O_DETREND:
			o.detrend = pick("--detrend", optarg, rail_detrend_names);
			break;
		case O_END:
			o.end = cli_quantity("--end", optarg, "s");
			o.has_end = 1;
			break;
		case O_FULL_SCALE:
			parse_cal("--full-scale", optarg, &o.fsc, &o.nfsc);
			break;
		case O_META:
			add_meta(optarg);
			break;
		case O_META_FILE:
			o.meta_file = optarg;
			break;
		case O_META_SPEED:
			if (*optarg == '\0')
				cli_usage_error("--meta-speed-column: an empty "
				    "name");
			o.meta_speed_col = optarg;
			break;
		case O_NFFT:
			o.nfft = (size_t)cli_long("--nfft", optarg, 1, 1L << 30);
			o.nfft_set = 1;
			break;
		case O_NOVERLAP:
			o.noverlap = (size_t)cli_long("--noverlap", optarg, 0,
			    1L << 30);
			o.noverlap_set = 1;
			break;
		case O_NPERSEG:
			o.nperseg_set = 1;
			o.nperseg = (size_t)cli_long("--nperseg", optarg, 1,
			    1L << 30);
			break;
		case O_PASSAGE:
			o.passage = 1;
			break;
		case O_PASSAGES:
			o.passages = 1;
			break;
		case O_RATE:
			o.ropts.rate = cli_quantity("--rate", optarg, "Hz");
			if (!(o.ropts.rate > 0))
				cli_usage_error("--rate: %s is not positive",
				    optarg);
			break;
		case O_SCALE:
			free(o.scale);
			if (rail_list_parse(optarg, "1", &o.scale,
			    &o.nscale) < 0)
				cli_usage_error("--scale: %s", rail_error());
			for (j = 0; j < o.nscale; j++)
				if (o.scale[j] == 0)
					cli_usage_error("--scale: a factor is 0");
			break;
		case O_SENSITIVITY:
			parse_cal("--sensitivity", optarg, &o.sens, &o.nsens);
			break;
		case O_SCALING:
			o.scaling = pick("--scaling", optarg, rail_scaling_names);
			break;
		case O_SKIP:
			o.ropts.skip = cli_long("--skip", optarg, 0, 1000000);
			o.ropts.skip_set = 1;
			break;
		case O_START:
			o.start = cli_quantity("--start", optarg, "s");
			if (o.start < 0)
				cli_usage_error("--start: %s is negative", optarg);
			break;
		case O_STDIN_MAX:
			o.ropts.stdin_max = parse_size("--stdin-max", optarg);
			break;
		case O_TCOL:
			/* A number, or a header's name. */
			if (strspn(optarg, "0123456789") == strlen(optarg)) {
				o.ropts.time_column = cli_long("--time-column",
				    optarg, 1, 4096);
				o.ropts.time_name = NULL;
			} else {
				o.ropts.time_column = 0;
				o.ropts.time_name = optarg;
			}
			break;
		case O_UNIT:
			parse_cal("--unit", optarg, &o.units, &o.nunits);
			break;
		case O_WINDOW:
			window = optarg;
			break;
		default:
			cli_bad_option(argv, c);
		}
	}
	if (o.ropts.decimal != 0 && o.ropts.decimal == o.ropts.delimiter)
		cli_usage_error("--delimiter %c and --decimal %c: the delimiter "
		    "cannot be the decimal mark too", o.ropts.delimiter,
		    o.ropts.decimal);
	argc -= optind;
	argv += optind;
	/* Without --nperseg the segment follows each file's rate, and so do
	 * the defaults of --noverlap and --nfft (segment): what is given is
	 * checked here when it can be. */
	if (o.noverlap_set && o.nperseg_set && o.noverlap >= o.nperseg)
		cli_usage_error("--noverlap %zu must be less than --nperseg %zu",
		    o.noverlap, o.nperseg);
	if (o.nfft_set && o.nperseg_set && o.nfft < o.nperseg)
		cli_usage_error("--nfft %zu must be at least --nperseg %zu",
		    o.nfft, o.nperseg);
	if (o.passage && o.passages)
		cli_usage_error("--passage and --passages exclude each other");
	if (o.has_end && o.end <= o.start)
		cli_usage_error("--end must be after --start");
	if (rail_window_canonical(window, o.window, sizeof o.window) < 0)
		cli_usage_error("--window: %s", rail_error());
	if (o.nchan > 0 && o.nscale > 1 && o.nscale != o.nchan)
		cli_usage_error("--scale: %zu factors for %zu channels",
		    o.nscale, o.nchan);
	if ((o.nfsc > 0 || o.nsens > 0) && (o.nscale > 0 || o.nunits > 0))
		cli_usage_error("--full-scale and --sensitivity give the scale "
		    "and the unit: not with --scale or --unit");
	if (o.nchan > 0 && ((o.nunits > 1 && o.nunits != o.nchan) ||
	    (o.nsens > 1 && o.nsens != o.nchan) ||
	    (o.nfsc > 1 && o.nfsc != o.nchan)))
		cli_usage_error("--unit, --sensitivity, --full-scale: one value "
		    "or one per channel (%zu)", o.nchan);
	if (o.store != NULL) {
		absolute_store();
		/* Records are passed on a group at a time (rail_store_put_queued):
		 * what the next tool has not read yet waits in memory, not this
		 * run's analysis. */
		cli_spool();
	}
	if (argc == 0) {
		argc = 1;
		argv = (char **)&defpath;
	}
	if (o.meta_speed_col != NULL && o.meta_file == NULL)
		cli_usage_error("--meta-speed-column needs --meta-file");
	if (o.meta_file != NULL)
		load_meta_file(argc, argv);
	stems = source_stems(argc, argv, &stem_why);
	same = same_files(argc, argv);
	for (i = 0; i < argc; i++) {
		const char *name = strcmp(argv[i], "-") ? argv[i] : "stdin";

		if (same[i] >= 0) {
			cli_warn(name, "the same file as %s: read once",
			    argv[same[i]]);
			continue;
		}
		if ((o.stem = stems[i]) == NULL) {
			/* Two blocks of one name would be one record
			 * downstream: one of them lost. */
			cli_warn(name, "its records would be named like those "
			    "of %s: not read (rename one, or store them with "
			    "-o)", stem_why[i]);
			status = CLI_EXIT_DATA;
			continue;
		}
		switch (process(argv[i], name)) {
		case -1:
			cli_warn(name, "%s", rail_error());
			/* FALLTHROUGH */
		case 1:
			status = CLI_EXIT_DATA;
			break;
		}
		if (ferror(stdout))
			break;
	}
	for (i = 0; i < argc; i++) {
		free(stems[i]);
		free(stem_why[i]);
	}
	free(stems);
	free(stem_why);
	free(same);
	for (j = 0; j < o.nchan; j++)
		free(o.chan_name[j]);
	free(o.chan_name);
	free(o.chan);
	free(o.units);
	free(o.sens);
	free(o.fsc);
	free(o.scale);
	free(o.meta);
	free(o.store_abs);
	for (size_t mi = 0; o.mf != NULL && !o.quiet &&
	    mi < rail_metafile_rows(o.mf); mi++)
		if (rail_metafile_missed(o.mf, mi))
			cli_warn(o.meta_file, "line %ld: its start matches no "
			    "pass-by of its recording",
			    rail_metafile_line(o.mf, mi));
	rail_metafile_free(o.mf);
	rail_store_flush();
	if (store_failed)
		status = CLI_EXIT_DATA;
	return cli_finish(status);
}
