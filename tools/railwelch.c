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
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "calib.h"
#include "cli.h"
#include "escape.h"
#include "metafile.h"
#include "psdblock.h"
#include "quantity.h"
#include "rail.h"
#include "recording.h"
#include "sha256.h"
#include "source.h"
#include "srcname.h"
#include "store.h"
#include "stream.h"
#include "welch.h"
#include "window.h"

#define BLOCK 32768

static struct {
	int *chan;		/* 0: by the name in chan_name */
	char **chan_name;
	size_t nchan;
	double *scale;
	rail_cal_value *units, *sens, *fsc; /* --unit, --sensitivity, --full-scale */
	rail_calibration cal;
	rail_source_opts src;	/* how each source is opened */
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

/* -c "1,3", "MP2_vertikal,MP3": numbers, or names of a text header's
 * columns (resolved per file by rail_source_open). */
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

/* A comma-separated list for a calibration option (a usage error if bad). */
static void
parse_cal(const char *opt, rail_cal_kind kind, const char *arg,
    rail_cal_value **out, size_t *n)
{
	rail_cal_value *l;
	size_t k;

	if (rail_cal_parse(kind, arg, &l, &k) < 0) {
		if (strncmp(rail_error(), "out of memory", 13) == 0)
			cli_out_of_memory();
		cli_usage_error("%s: %s", opt, rail_error());
	}
	free(*out);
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

/* The name on the progress line, or NULL when none is shown. */
static const char *progress_name;

/* "railwelch: NAME: 42% " on a terminal, the name escaped as in every
 * message. */
static void
show_progress(const char *name, double p)
{
	char *e = rail_escape(name, 0);

	fprintf(stderr, "\r%s: %s: %3.0f%% ", cli_progname, e != NULL ? e :
	    name, 100 * p);
	free(e);
	progress_name = name;
}

/* The progress line cleared, before a warning or at the end of a span. */
static void
progress_clear(void)
{
	char *e;

	if (progress_name == NULL)
		return;
	e = rail_escape(progress_name, 0);
	fprintf(stderr, "\r%*s\r", (int)(strlen(cli_progname) +
	    strlen(e != NULL ? e : progress_name) + 10), "");
	free(e);
	progress_name = NULL;
}

/* One record's analysis: a span of a source, every selected channel. */
struct span {
	rail_source *s;
	rail_recording *r;
	const char *path, *name, *label;
	int64_t first, last, nread;
	double fs;
	size_t nsel, nb;
	rail_welch_opts wo;
	rail_welch **w;		/* one accumulator per channel */
	char *bad;		/* a NaN or Inf in the channel */
	double *freq, *psd, *lo, *hi;
	int storing;
	const char *shap;	/* the source's SHA-256, or NULL */
	char sha[65];
	int has_row;		/* the meta-file's row mrow is the record's */
	size_t mrow;
	int failed;
};

/* The accumulators, when the span holds one segment at least. */
static int
span_setup(struct span *sp)
{
	int64_t frames = rail_recording_frames(sp->r), end;
	size_t j;

	rail_welch_opts_init(&sp->wo);
	if (segment(sp->fs, &sp->wo) < 0)
		return -1;
	/* Memory follows the recording: no segment longer than it is made. */
	end = sp->last < 0 || sp->last > frames ? frames : sp->last;
	if (frames >= 0 && end - sp->first < (int64_t)sp->wo.nperseg)
		return rail_fail("shorter than one segment: %lld samples, "
		    "nperseg %zu", (long long)(end - sp->first),
		    sp->wo.nperseg);
	sp->wo.window_name = o.window;
	sp->wo.detrend = o.detrend;
	sp->wo.scaling = o.scaling;
	sp->wo.average = o.average;
	if ((sp->w = rail_calloc(sp->nsel, sizeof *sp->w)) == NULL)
		return -1;
	for (j = 0; j < sp->nsel; j++)
		if ((sp->w[j] = rail_welch_new(&sp->wo)) == NULL)
			return -1;
	return 0;
}

/* Every sample of the span, straight into each accumulator's segment
 * buffer; the progress on a terminal. */
static int
accumulate(struct span *sp)
{
	int64_t frames = rail_recording_frames(sp->r);
	double **chan, t_last = 0, t0 = now(), p;
	int progress = !o.quiet && isatty(STDERR_FILENO) &&
	    (frames > (int64_t)1 << 22 || frames < 0);
	size_t j;
	long got;

	if ((chan = rail_calloc(sp->nsel, sizeof *chan)) == NULL)
		return -1;
	for (;;) {
		for (j = 0; j < sp->nsel; j++)
			if ((chan[j] = rail_welch_space(sp->w[j], BLOCK)) ==
			    NULL)
				goto fail;
		if ((got = rail_source_read(sp->s, chan, BLOCK)) <= 0)
			break;
		for (j = 0; j < sp->nsel; j++)
			if (rail_welch_commit(sp->w[j], (size_t)got) < 0)
				goto fail;
		sp->nread += got;
		/* Records of earlier files or passages are not held back by a
		 * long recording. */
		pass_on();
		if (progress && now() - t_last > 0.25 && now() - t0 > 1) {
			t_last = now();
			p = rail_recording_progress(sp->r);
			if (p >= 0)
				show_progress(sp->name, p);
		}
	}
	progress_clear();
	free(chan);
	return got < 0 ? -1 : 0;
fail:
	free(chan);
	return -1;
}

/* The channels with a NaN or Inf, each said, in sp->bad; how many. */
static size_t
bad_channels(struct span *sp)
{
	rail_channel_stats st;
	const char *cell;
	size_t j, nbad = 0;
	int ch;

	for (j = 0; j < sp->nsel; j++) {
		rail_recording_stats(sp->r, j, &st);
		if (st.first_bad < 0)
			continue;
		ch = rail_recording_selected(sp->r, j);
		/* A text cell: its line and column, and the time. */
		if ((cell = rail_recording_bad_cell(sp->r, j)) != NULL)
			cli_warn(sp->name, "%s (channel %d, t = %.6f s)", cell,
			    ch, (double)st.first_bad / sp->fs);
		else
			cli_warn(sp->name, "channel %d: %s at sample %lld (t = "
			    "%.6f s)", ch, st.bad_nan ? "NaN" : "Inf",
			    (long long)st.first_bad,
			    (double)st.first_bad / sp->fs);
		sp->bad[j] = 1;
		nbad++;
	}
	return nbad;
}

/* The warnings of a channel whose samples are all good: its unit, its
 * clipping, its DC offset. */
static void
warn_channel(const struct span *sp, size_t j)
{
	rail_channel_stats st;
	const char *unit = rail_source_unit(sp->s, j);
	int ch = rail_recording_selected(sp->r, j), one = !strcmp(unit, "1");
	double peak;

	rail_recording_stats(sp->r, j, &st);
	if (rail_unit_quantity(unit) == NULL)
		cli_warn(sp->name, "channel %d: the samples are in %s, no "
		    "quantity a rail sensor measures (acceleration m s-2, "
		    "velocity m s-1, displacement m, force N, pressure Pa, "
		    "strain 1, voltage V)%s", ch, unit, strncmp(unit, "s-", 2) ==
		    0 ? "; 'ms' is milliseconds: for metres per second write "
		    "'m s-2', 'm/s2'" : "");
	if (st.clip_max || st.clip_min)
		warn_clipping(sp->name, ch, &st, sp->fs, unit);
	/* (Samples out of the range of doubles' squares fail below.) */
	peak = fmax(fabs(st.max), fabs(st.min));
	if (fabs(st.mean) > 0.1 * st.std && st.mean != 0 &&
	    peak >= RAIL_WELCH_MIN_AMPLITUDE && peak <= RAIL_WELCH_MAX_AMPLITUDE)
		cli_warn(sp->name, "channel %d: DC offset %.4g%s%s (%.3g "
		    "standard deviations)", ch, st.mean, one ? "" : " ",
		    one ? "" : unit, st.std > 0 ? fabs(st.mean) / st.std :
		    INFINITY);
}

/* Whether the records are stored, and the source's digest if so. */
static int
source_digest(struct span *sp)
{
	struct stat sb;

	sp->storing = o.store != NULL && o.store_err[0] == '\0';
	if (o.store != NULL && !sp->storing) {
		cli_warn(sp->name, "store %s", o.store_err);
		sp->failed = 1;
	}
	if (!sp->storing)
		return 0;
	if (strcmp(sp->path, "-") == 0)
		sp->shap = rail_recording_sha256(sp->r);
	else if (stat(sp->path, &sb) == 0 && S_ISREG(sb.st_mode)) {
		if (rail_sha256_file(sp->path, sp->sha) < 0)
			return -1;
		sp->shap = sp->sha;
	}
	return 0;
}

/* The meta-file's row of this record, or a warning why there is none. */
static int
meta_row(struct span *sp)
{
	const char *origin = rail_recording_time_origin(sp->r);
	double t0 = (double)sp->first / sp->fs;
	double t1 = (double)(sp->first + sp->nread) / sp->fs;
	long ntimed = 0, unplaced = 0;

	if (o.mf == NULL)
		return 0;
	sp->has_row = rail_metafile_match(o.mf, sp->path, t0, t1, origin,
	    &sp->mrow);
	if (sp->has_row < 0)
		return -1;
	if (sp->has_row > 0 || o.quiet)
		return 0;
	if ((ntimed = rail_metafile_timed(o.mf, sp->path, origin,
	    &unplaced)) < 0)
		return -1;
	if (ntimed == 0)
		cli_warn(sp->name, "no row in the meta-file %s", o.meta_file);
	else if (unplaced == ntimed)
		cli_warn(sp->name, "the meta-file %s has %ld row%s for it, but "
		    "an ISO start needs a time of day for the recording (ISO or "
		    "epoch times in its time column)", o.meta_file, ntimed,
		    ntimed > 1 ? "s" : "");
	else
		cli_warn(sp->name, "none of the meta-file %s's %ld row%s for it "
		    "starts in %.6g..%.6g s", o.meta_file, ntimed,
		    ntimed > 1 ? "s" : "", t0, t1);
	return 0;
}

/* The user's metadata: the meta-file's row, --meta (which overrides
 * it), the speed of either. */
static int
user_meta(const struct span *sp, rail_block *b)
{
	size_t k;

	for (k = 0; sp->has_row && k < rail_metafile_nkeys(o.mf); k++) {
		const char *mk = rail_metafile_key(o.mf, k);
		const char *mv = rail_metafile_value(o.mf, sp->mrow, k);

		if (mv != NULL && !meta_given(mk) &&
		    rail_block_set(b, mk, mv) < 0)
			return -1;
	}
	for (k = 0; k < o.nmeta; k++) {
		char key[128];
		const char *eq = strchr(o.meta[k], '=');

		snprintf(key, sizeof key, "%.*s", (int)(eq - o.meta[k]),
		    o.meta[k]);
		if (rail_block_set(b, key, eq + 1) < 0)
			return -1;
	}
	if (o.has_speed && rail_block_set_double(b, "speed_mps", o.speed) < 0)
		return -1;
	if (!o.has_speed && sp->has_row && !meta_given("speed") &&
	    rail_metafile_speed(o.mf, sp->mrow) > 0 &&
	    rail_block_set_double(b, "speed_mps",
	    rail_metafile_speed(o.mf, sp->mrow)) < 0)
		return -1;
	return 0;
}

/* The block of selected channel j, record name rec. */
static rail_block *
channel_block(const struct span *sp, size_t j, const char *rec)
{
	rail_psd_opts po;
	int ch = rail_recording_selected(sp->r, j);

	rail_psd_opts_init(&po);
	po.source = sp->path;
	po.channel = ch;
	po.fs_hz = sp->fs;
	po.n_samples = (long long)sp->nread;
	po.start_s = (double)sp->first / sp->fs;
	po.end_s = (double)(sp->first + sp->nread) / sp->fs;
	po.unit = rail_source_unit(sp->s, j);
	po.scale = rail_source_scale(sp->s, j);
	po.confidence = o.confidence;
	po.source_sha256 = sp->shap;
	po.passage = sp->label;
	/* A text header's name and unit of the channel, as given. */
	po.channel_name = rail_recording_channel_name(sp->r, ch);
	po.channel_unit = rail_recording_channel_unit(sp->r, ch);
	po.time_origin = rail_recording_time_origin(sp->r);
	po.store = sp->storing ? o.store_abs : NULL;
	return rail_psd_block(rec, &po, &sp->wo, sp->w[j], sp->freq, sp->psd,
	    sp->lo, sp->hi, sp->nb);
}

/*
 * Channel j's PSD out, stored first with -o (in a group of records: out
 * when stored, see stored).  1 when its estimate failed (said), -1 with a
 * message.
 */
static int
emit(struct span *sp, size_t j, const char *stem)
{
	rail_channel_stats st;
	rail_block *b;
	char rec[PATH_MAX + 64], *nm;
	int ch = rail_recording_selected(sp->r, j);
	double amp;

	if (rail_welch_result(sp->w[j], sp->fs, sp->freq, sp->psd) < 0 ||
	    rail_welch_interval(sp->w[j], o.confidence, sp->psd, sp->lo,
	    sp->hi) < 0)
		return -1;
	/* Overflow or underflow costs this channel only. */
	rail_recording_stats(sp->r, j, &st);
	amp = fmax(fabs(st.max), fabs(st.min));
	if (rail_welch_check(sp->psd, sp->nb, amp) < 0 ||
	    rail_welch_check(sp->lo, sp->nb, amp) < 0 ||
	    rail_welch_check(sp->hi, sp->nb, amp) < 0) {
		cli_warn(sp->name, "channel %d: %s", ch, rail_error());
		return 1;
	}
	rail_source_record_name(sp->s, stem, ch, rec, sizeof rec);
	if ((b = channel_block(sp, j, rec)) == NULL)
		return -1;
	if (user_meta(sp, b) < 0) {
		rail_block_free(b);
		return -1;
	}
	if (sp->storing) {
		if ((nm = rail_strdup(sp->name)) == NULL) {
			rail_block_free(b);
			return -1;
		}
		rail_store_put_queued(o.store_abs, b, stored, nm);
		pass_on();
		return 0;
	}
	cli_write_block(b);
	rail_block_free(b);
	return 0;
}

/* The estimates, their warnings, then every good channel's block. */
static int
finish(struct span *sp)
{
	char stem[PATH_MAX];
	size_t j;
	int rc;

	if (rail_welch_nsegments(sp->w[0]) == 0)
		return rail_fail("shorter than one segment: %lld samples, "
		    "nperseg %zu", (long long)sp->nread, sp->wo.nperseg);
	/* Warnings once the whole input is known to be good. */
	coarse_bins(sp->name, sp->fs, sp->wo.nperseg);
	for (j = 0; j < sp->nsel && !o.quiet; j++)
		if (!sp->bad[j])
			warn_channel(sp, j);
	if (source_digest(sp) < 0)
		return -1;
	sp->nb = rail_welch_nbins(sp->w[0]);
	sp->freq = rail_calloc(sp->nb, sizeof *sp->freq);
	sp->psd = rail_calloc(sp->nb, sizeof *sp->psd);
	sp->lo = rail_calloc(sp->nb, sizeof *sp->lo);
	sp->hi = rail_calloc(sp->nb, sizeof *sp->hi);
	if (sp->freq == NULL || sp->psd == NULL || sp->lo == NULL ||
	    sp->hi == NULL || meta_row(sp) < 0)
		return -1;
	snprintf(stem, sizeof stem, "%s", o.stem);
	if (sp->label != NULL && strlen(stem) + strlen(sp->label) + 1 <
	    sizeof stem) {
		strcat(stem, "/");
		strcat(stem, sp->label);
	}
	for (j = 0; j < sp->nsel; j++) {
		if (sp->bad[j])
			continue;
		if ((rc = emit(sp, j, stem)) < 0)
			return -1;
		if (rc > 0)
			sp->failed = 1;
	}
	return 0;
}

/*
 * The PSDs of the span [first, last) of s, one block per selected
 * channel; label names a pass-by of --passages (else NULL).  -1 with a
 * message when nothing could be done, 1 when a failure was reported but
 * some output written.
 */
static int
analyse(rail_source *s, const char *path, const char *name, int64_t first,
    int64_t last, const char *label)
{
	struct span sp;
	size_t j, nbad;
	int rc = -1;

	memset(&sp, 0, sizeof sp);
	sp.s = s;
	sp.r = rail_source_recording(s);
	sp.path = path;
	sp.name = name;
	sp.label = label;
	sp.first = first;
	sp.last = last;
	sp.fs = rail_recording_rate(sp.r);
	sp.nsel = rail_recording_nselected(sp.r);
	if (span_setup(&sp) < 0 || accumulate(&sp) < 0 ||
	    (sp.bad = rail_calloc(sp.nsel, 1)) == NULL)
		goto out;
	nbad = bad_channels(&sp);
	if (nbad > 0)
		sp.failed = 1;
	if (nbad == sp.nsel)
		rc = 1;
	else if (finish(&sp) == 0)
		rc = sp.failed;
out:
	free(sp.bad);
	for (j = 0; sp.w != NULL && j < sp.nsel; j++)
		rail_welch_free(sp.w[j]);
	free(sp.w);
	free(sp.freq);
	free(sp.psd);
	free(sp.lo);
	free(sp.hi);
	return rc;
}

/* A warning of the source (rail_source_opts.warn); arg: the name. */
static void
source_warn(void *arg, const char *msg)
{
	progress_clear();
	cli_warn(*(const char *const *)arg, "%s", msg);
}

/*
 * One recording: every selected channel of each span (the one of --start,
 * --end and --passage, or one per pass-by, named by its start); -1 with a
 * message when nothing could be done, 1 when a failure was reported but
 * some output written.
 */
static int
process(const char *path, const char *name)
{
	rail_source *s;
	const char *label;
	int64_t first, last;
	size_t k, n;
	int rc = 0;

	o.src.warn_arg = &name;
	if ((s = rail_source_open(path, &o.src)) == NULL)
		return -1;
	for (k = 0, n = rail_source_nspans(s); k < n; k++) {
		if (rail_source_span(s, k, &first, &last, &label) < 0) {
			rc = -1;
			break;
		}
		switch (analyse(s, path, name, first, last, label)) {
		case -1:
			if (label == NULL) {
				rc = -1;
				break;
			}
			cli_warn(name, "%s: %s", label, rail_error());
			/* FALLTHROUGH */
		case 1:
			rc = 1;
		}
	}
	rail_source_close(s);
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

enum { O_SCALE = 256, O_UNIT, O_RATE, O_TCOL, O_START, O_END, O_PASSAGE,
	O_WINDOW, O_NPERSEG, O_NOVERLAP, O_NFFT, O_DETREND, O_SCALING,
	O_AVERAGE, O_CONF, O_META, O_SKIP, O_DELIM, O_DECIMAL, O_META_FILE,
	O_PASSAGES, O_STDIN_MAX, O_FULL_SCALE, O_SENSITIVITY, O_META_SPEED };

/* The options of the recording as it is read and selected. */
static int
source_option(int c, const char *arg)
{
	rail_recording_opts *ro = &o.src.read;
	size_t j;

	switch (c) {
	case 'c':
		free(o.chan);
		for (j = 0; j < o.nchan; j++)
			free(o.chan_name[j]);
		free(o.chan_name);
		parse_channels(arg);
		break;
	case O_DECIMAL:
		if (strcmp(arg, ".") && strcmp(arg, ","))
			cli_usage_error("--decimal: '%s' is not . or ,", arg);
		ro->decimal = arg[0];
		break;
	case O_DELIM:
		ro->delimiter = delimiter(arg);
		break;
	case O_END:
		o.src.end_s = cli_quantity("--end", arg, "s");
		o.src.has_end = 1;
		break;
	case O_FULL_SCALE:
		parse_cal("--full-scale", RAIL_CAL_FULL_SCALE, arg, &o.fsc,
		    &o.cal.nfsc);
		break;
	case O_PASSAGE:
		o.src.passage = 1;
		break;
	case O_PASSAGES:
		o.src.passages = 1;
		break;
	case O_RATE:
		ro->rate = cli_quantity("--rate", arg, "Hz");
		if (!(ro->rate > 0))
			cli_usage_error("--rate: %s is not positive", arg);
		break;
	case O_SCALE:
		free(o.scale);
		if (rail_list_parse(arg, "1", &o.scale, &o.cal.nscale) < 0)
			cli_usage_error("--scale: %s", rail_error());
		for (j = 0; j < o.cal.nscale; j++)
			if (o.scale[j] == 0)
				cli_usage_error("--scale: a factor is 0");
		break;
	case O_SENSITIVITY:
		parse_cal("--sensitivity", RAIL_CAL_SENSITIVITY, arg, &o.sens,
		    &o.cal.nsens);
		break;
	case O_SKIP:
		ro->skip = cli_long("--skip", arg, 0, 1000000);
		ro->skip_set = 1;
		break;
	case O_START:
		o.src.start_s = cli_quantity("--start", arg, "s");
		if (o.src.start_s < 0)
			cli_usage_error("--start: %s is negative", arg);
		break;
	case O_STDIN_MAX:
		ro->stdin_max = parse_size("--stdin-max", arg);
		break;
	case O_TCOL:
		/* A number, or a header's name. */
		if (strspn(arg, "0123456789") == strlen(arg)) {
			ro->time_column = cli_long("--time-column", arg, 1,
			    4096);
			ro->time_name = NULL;
		} else {
			ro->time_column = 0;
			ro->time_name = arg;
		}
		break;
	case O_UNIT:
		parse_cal("--unit", RAIL_CAL_UNIT, arg, &o.units, &o.cal.nunit);
		break;
	default:
		return 0;
	}
	return 1;
}

/* The options of the analysis and of its output; 0 for an unknown one. */
static int
analysis_option(int c, const char *arg, const char **window)
{
	switch (c) {
	case 'h':
		usage();
		exit(cli_finish(CLI_EXIT_OK));
	case 'o':
		o.store = arg;
		break;
	case 'q':
		o.quiet = 1;
		break;
	case 'V':
		cli_version();
	case O_AVERAGE:
		o.average = pick("--average", arg, rail_average_names);
		break;
	case O_CONF:
		o.confidence = cli_quantity("--confidence", arg, "1");
		if (!(o.confidence > 0 && o.confidence < 1))
			cli_usage_error("--confidence: %s is not between 0 and 1",
			    arg);
		break;
	case O_DETREND:
		o.detrend = pick("--detrend", arg, rail_detrend_names);
		break;
	case O_META:
		add_meta(arg);
		break;
	case O_META_FILE:
		o.meta_file = arg;
		break;
	case O_META_SPEED:
		if (*arg == '\0')
			cli_usage_error("--meta-speed-column: an empty name");
		o.meta_speed_col = arg;
		break;
	case O_NFFT:
		o.nfft = (size_t)cli_long("--nfft", arg, 1, 1L << 30);
		o.nfft_set = 1;
		break;
	case O_NOVERLAP:
		o.noverlap = (size_t)cli_long("--noverlap", arg, 0, 1L << 30);
		o.noverlap_set = 1;
		break;
	case O_NPERSEG:
		o.nperseg_set = 1;
		o.nperseg = (size_t)cli_long("--nperseg", arg, 1, 1L << 30);
		break;
	case O_SCALING:
		o.scaling = pick("--scaling", arg, rail_scaling_names);
		break;
	case O_WINDOW:
		*window = arg;
		break;
	default:
		return 0;
	}
	return 1;
}

/* The options together, once all are read: usage errors (exit 2). */
static void
check_options(const char *window)
{
	const rail_recording_opts *ro = &o.src.read;

	if (ro->decimal != 0 && ro->decimal == ro->delimiter)
		cli_usage_error("--delimiter %c and --decimal %c: the delimiter "
		    "cannot be the decimal mark too", ro->delimiter,
		    ro->decimal);
	/* Without --nperseg the segment follows each file's rate, and so do
	 * the defaults of --noverlap and --nfft (segment): what is given is
	 * checked here when it can be. */
	if (o.noverlap_set && o.nperseg_set && o.noverlap >= o.nperseg)
		cli_usage_error("--noverlap %zu must be less than --nperseg %zu",
		    o.noverlap, o.nperseg);
	if (o.nfft_set && o.nperseg_set && o.nfft < o.nperseg)
		cli_usage_error("--nfft %zu must be at least --nperseg %zu",
		    o.nfft, o.nperseg);
	if (o.src.passage && o.src.passages)
		cli_usage_error("--passage and --passages exclude each other");
	if (o.src.has_end && o.src.end_s <= o.src.start_s)
		cli_usage_error("--end must be after --start");
	if (rail_window_canonical(window, o.window, sizeof o.window) < 0)
		cli_usage_error("--window: %s", rail_error());
	o.cal.scale = o.scale;
	o.cal.unit = o.units;
	o.cal.sens = o.sens;
	o.cal.fsc = o.fsc;
	if (rail_calibration_check(&o.cal, o.nchan) < 0)
		cli_usage_error("%s", rail_error());
	o.src.chan = o.chan;
	o.src.chan_name = (const char *const *)o.chan_name;
	o.src.nchan = o.nchan;
	o.src.cal = &o.cal;
	/* A NaN in one channel does not cost the others their PSD. */
	o.src.tolerate_nonfinite = 1;
	o.src.warn = o.quiet ? NULL : source_warn;
}

/* The options, checked; the index of the first operand. */
static int
parse_options(int argc, char **argv)
{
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
	const char *window = "hann";
	int c;

	rail_source_opts_init(&o.src);
	o.nperseg = 2048;
	o.detrend = RAIL_DETREND_CONSTANT;
	o.confidence = 0.95;
	while ((c = getopt_long(argc, argv, ":c:hqo:V", longopts, NULL)) != -1)
		if (!source_option(c, optarg) &&
		    !analysis_option(c, optarg, &window))
			cli_bad_option(argv, c);
	check_options(window);
	return optind;
}

/* Each source in turn; the run's status. */
static int
run(int argc, char **argv)
{
	char **stems, **stem_why;
	int i, *same, status = CLI_EXIT_OK;

	if ((stems = rail_source_stems(argv, (size_t)argc, o.store != NULL,
	    &stem_why)) == NULL || (same = rail_same_files(argv,
	    (size_t)argc)) == NULL)
		cli_out_of_memory();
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
	rail_source_stems_free(stems, (size_t)argc);
	rail_source_stems_free(stem_why, (size_t)argc);
	free(same);
	return status;
}

/* The meta-file's rows that no pass-by took, said; the options freed. */
static void
finish_run(void)
{
	size_t j;

	for (j = 0; o.mf != NULL && !o.quiet && j < rail_metafile_rows(o.mf);
	    j++)
		if (rail_metafile_missed(o.mf, j))
			cli_warn(o.meta_file, "line %ld: its start matches no "
			    "pass-by of its recording",
			    rail_metafile_line(o.mf, j));
	rail_metafile_free(o.mf);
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
}

int
main(int argc, char **argv)
{
	const char *defpath = "-";
	int status, first;

	cli_init("railwelch");
	first = parse_options(argc, argv);
	argc -= first;
	argv += first;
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
	status = run(argc, argv);
	finish_run();
	rail_store_flush();
	if (store_failed)
		status = CLI_EXIT_DATA;
	return cli_finish(status);
}
