/*
 * railwelch: Welch power spectral densities of recordings, one psd block
 * per channel on stdout, optionally stored in an HDF5 survey store.
 */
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

#include "cli.h"
#include "quantity.h"
#include "rail.h"
#include "recording.h"
#include "sha256.h"
#include "store.h"
#include "stream.h"
#include "welch.h"
#include "window.h"

#define BLOCK 32768

static struct {
	int *chan;
	size_t nchan;
	double *scale;
	size_t nscale;
	const char *unit;
	rail_recording_opts ropts;
	double start, end;
	int has_end, passage;
	char window[80];
	size_t nperseg, noverlap, nfft;
	int noverlap_set, nfft_set;
	rail_detrend detrend;
	rail_scaling scaling;
	rail_average average;
	double confidence;
	char **meta;
	size_t nmeta;
	double speed;
	int has_speed;
	const char *store;
	char store_abs[PATH_MAX + 1];
	char store_err[PATH_MAX + 64];	/* why the store cannot be used */
	char unit2[256];		/* the unit squared */
	int quiet;
	double *win;
} o;

static const char *detrend_names[] = { "none", "constant", "linear" };
static const char *scaling_names[] = { "density", "spectrum" };
static const char *average_names[] = { "mean", "median" };

/* Keys railwelch writes itself; --meta may not set them. */
static const char *own_keys[] = { "table", "record", "columns", "units",
	"source", "source_path", "channel", "fs_hz", "n_samples", "start_s",
	"end_s", "unit",
	"scale", "window", "nperseg", "noverlap", "nfft", "detrend", "scaling",
	"average", "n_segments", "enbw_hz", "dof", "confidence",
	"source_sha256", "store", "speed_mps", NULL };

static void
usage(void)
{
	printf(
"usage: railwelch [-hqV] [-c N[,N...]] [--scale K[,K...]] [--unit UNIT]\n"
"                 [--rate HZ] [--time-column N] [--start T] [--end T]\n"
"                 [--passage] [--window NAME] [--nperseg N] [--noverlap N]\n"
"                 [--nfft N] [--detrend constant|linear|none]\n"
"                 [--scaling density|spectrum] [--average mean|median]\n"
"                 [--confidence P] [--meta KEY=VALUE] [-o STORE.h5]\n"
"                 [FILE ...]\n"
"Welch power spectral density of each channel of each recording (any\n"
"format libsndfile reads, or CSV/TSV text; stdin when no FILE or '-').\n"
"  -c, --channel N[,N...]  channels (1-based; default all)\n"
"      --scale K[,K...]    physical units per file unit, one or per channel\n"
"      --unit UNIT         unit of the scaled samples (default m s-2 with\n"
"                          --scale, else 1)\n"
"      --rate HZ           sample rate (needed for text without a time\n"
"                          column; replaces the file's own)\n"
"      --time-column N     text column N holds the time (default: t/time)\n"
"      --start T, --end T  keep only this span (seconds from the start)\n"
"      --passage           keep only the train pass-by (see railwelch(1))\n"
"      --window NAME       hann (default), hamming, blackman, blackmanharris,\n"
"                          nuttall, flattop, boxcar, bartlett, triang, cosine,\n"
"                          bohman, parzen, barthann, tukey:ALPHA, kaiser:BETA,\n"
"                          gaussian:STD\n"
"      --nperseg N         samples per segment (default 2048)\n"
"      --noverlap N        overlap (default nperseg/2)\n"
"      --nfft N            FFT length, zero padding (default nperseg)\n"
"      --detrend D         constant (default), linear or none\n"
"      --scaling S         density (default) or spectrum\n"
"      --average A         mean (default) or median\n"
"      --confidence P      probability of the psd_lo..psd_hi interval (0.95)\n"
"      --meta KEY=VALUE    add metadata (repeatable; speed=60km/h also sets\n"
"                          speed_mps)\n"
"  -o, --output STORE.h5   store every PSD in this HDF5 store\n"
"      --store STORE.h5    the same as --output\n"
"  -q, --quiet             no warnings\n"
"  -h, --help              this help\n"
"  -V, --version           version\n");
}

static int
pick(const char *opt, const char *arg, const char **names, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (strcmp(arg, names[i]) == 0)
			return i;
	cli_usage_error("%s: '%s' is not one of %s%s%s%s%s", opt, arg,
	    names[0], n > 1 ? ", " : "", n > 1 ? names[1] : "",
	    n > 2 ? ", " : "", n > 2 ? names[2] : "");
}

static void
add_meta(const char *arg)
{
	const char *eq = strchr(arg, '=');
	size_t k, i;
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
	for (i = 0; own_keys[i] != NULL; i++)
		if (strcmp(key, own_keys[i]) == 0)
			cli_usage_error("--meta: '%s' is written by railwelch", key);
	if (strchr(eq + 1, '\n') != NULL)
		cli_usage_error("--meta: the value of '%s' has a newline", key);
	if (strcmp(key, "speed") == 0) {
		o.speed = cli_quantity("--meta speed", eq + 1, "m/s");
		o.has_speed = 1;
	}
	o.meta = rail_realloc(o.meta, (o.nmeta + 1) * sizeof *o.meta);
	if (o.meta == NULL)
		cli_out_of_memory();
	o.meta[o.nmeta++] = (char *)arg;
}

static void
parse_channels(const char *arg)
{
	double *v;
	size_t n, i, j;

	if (rail_list_parse(arg, "1", &v, &n) < 0)
		cli_usage_error("--channel: %s", rail_error());
	o.chan = rail_calloc(n, sizeof *o.chan);
	if (o.chan == NULL)
		cli_out_of_memory();
	for (i = 0; i < n; i++) {
		if (v[i] < 1 || v[i] > 65536 || v[i] != floor(v[i]))
			cli_usage_error("--channel: %g is not a channel number",
			    v[i]);
		o.chan[i] = (int)v[i];
		for (j = 0; j < i; j++)
			if (o.chan[j] == o.chan[i])
				cli_usage_error("--channel: channel %d is given "
				    "twice", o.chan[i]);
	}
	o.nchan = n;
	free(v);
}

static void
record_stem(const char *path, char *buf, size_t size)
{
	const char *b = strrchr(path, '/'), *dot;
	size_t n;

	if (strcmp(path, "-") == 0) {
		snprintf(buf, size, "stdin");
		return;
	}
	b = b ? b + 1 : path;
	dot = strrchr(b, '.');
	n = dot != NULL && dot != b ? (size_t)(dot - b) : strlen(b);
	snprintf(buf, size, "%.*s", (int)n, b);
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int
put_common(rail_block *b, const char *path, int channel, double fs,
    long long n, double start_s, double end_s, double scale)
{
	char *real = strcmp(path, "-") != 0 ? realpath(path, NULL) : NULL;
	int rc;

	/* The canonical path travels too, so that a later tool run from another
	 * folder stores into the record of this source (rail-store(5)). */
	rc = rail_block_set(b, "source", path) < 0 ||
	    (real != NULL && rail_block_set(b, "source_path", real) < 0);
	free(real);
	if (rc ||
	    rail_block_setf(b, "channel", "%d", channel) < 0 ||
	    rail_block_set_double(b, "fs_hz", fs) < 0 ||
	    rail_block_setf(b, "n_samples", "%lld", n) < 0 ||
	    rail_block_set_double(b, "start_s", start_s) < 0 ||
	    rail_block_set_double(b, "end_s", end_s) < 0 ||
	    rail_block_set(b, "unit", o.unit) < 0 ||
	    rail_block_set_double(b, "scale", scale) < 0 ||
	    rail_block_set(b, "window", o.window) < 0)
		return -1;
	return 0;
}

/* The clipping warning of one channel (rule: rail_recording_stats). */
static void
warn_clipping(const char *name, int ch, const rail_channel_stats *st,
    double fs)
{
	char a[128] = "", b[128] = "";
	const char *sp = strcmp(o.unit, "1") ? " " : "";
	const char *u = strcmp(o.unit, "1") ? o.unit : "";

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

/*
 * One recording: every selected channel; -1 with a message when nothing
 * could be done, 1 when a failure was reported but some output written.
 */
static int
process(const char *path, const char *name)
{
	rail_recording *r;
	rail_welch **w = NULL;
	rail_welch_opts wo;
	rail_channel_stats st;
	double **chan = NULL, fs, *freq = NULL, *psd = NULL;
	double *lo = NULL, *hi = NULL, t_last = 0, t0 = now(), p;
	int64_t first, last, frames, nread = 0;
	size_t nsel, j, k, nb;
	long got;
	int rc = -1, progress = 0, ch, failed = 0, storing, nbad = 0;
	char stem[256], rec[300], sha[65], pu[320];
	char *bad = NULL;
	const char *shap = NULL;
	struct stat sb;
	rail_block *b = NULL;
	double native;

	if ((r = rail_recording_open(path, &o.ropts)) == NULL)
		return -1;
	/* A NaN in one channel does not cost the others their PSD. */
	rail_recording_tolerate_nonfinite(r, 1);
	fs = rail_recording_rate(r);
	native = rail_recording_native_rate(r);
	if (!o.quiet && o.ropts.rate > 0 && native > 0 && native != fs)
		cli_warn(name, "--rate %.9g Hz replaces the file's own rate "
		    "%.9g Hz", fs, native);
	if (rail_recording_select(r, o.chan, o.nchan, o.scale, o.nscale) < 0)
		goto out;
	nsel = rail_recording_nselected(r);
	frames = rail_recording_frames(r);
	first = llround(o.start * fs);
	last = o.has_end ? llround(o.end * fs) : -1;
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
	rail_welch_opts_init(&wo);
	wo.nperseg = o.nperseg;
	wo.noverlap = o.noverlap;
	wo.nfft = o.nfft;
	wo.window = o.win;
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
		if (progress && now() - t_last > 0.25 && now() - t0 > 1) {
			t_last = now();
			p = rail_recording_progress(r);
			if (p >= 0)
				fprintf(stderr, "\r%s: %s: %3.0f%% ", cli_progname,
				    name, 100 * p);
		}
	}
	if (progress && t_last > 0)
		fprintf(stderr, "\r%*s\r", (int)(strlen(cli_progname) +
		    strlen(name) + 10), "");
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
	if (!o.quiet && frames < 0 && !o.passage && last > first + nread)
		cli_warn(name, "--end %g s is beyond the end of the recording "
		    "(%.6g s)", o.end, (double)(first + nread) / fs);
	if ((bad = rail_calloc(nsel, 1)) == NULL)
		goto out;
	for (j = 0; j < nsel; j++) {
		rail_recording_stats(r, j, &st);
		if (st.first_bad < 0)
			continue;
		cli_warn(name, "channel %d: %s at sample %lld (t = %.6f s)",
		    rail_recording_selected(r, j), st.bad_nan ? "NaN" : "Inf",
		    (long long)st.first_bad, (double)st.first_bad / fs);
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
		    (long long)nread, o.nperseg);
		goto out;
	}
	/* Warnings once the whole input is known to be good. */
	for (j = 0; j < nsel && !o.quiet; j++) {
		if (bad[j])
			continue;
		rail_recording_stats(r, j, &st);
		ch = rail_recording_selected(r, j);
		if (st.clip_max || st.clip_min)
			warn_clipping(name, ch, &st, fs);
		if (fabs(st.mean) > 0.1 * st.std && st.mean != 0)
			cli_warn(name, "channel %d: DC offset %.4g%s%s (%.3g "
			    "standard deviations)", ch, st.mean,
			    strcmp(o.unit, "1") ? " " : "",
			    strcmp(o.unit, "1") ? o.unit : "",
			    st.std > 0 ? fabs(st.mean) / st.std : INFINITY);
	}
	storing = o.store != NULL && o.store_err[0] == '\0';
	if (o.store != NULL && !storing) {
		cli_warn(name, "store %s: %s", o.store, o.store_err);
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
	if (o.scaling == RAIL_SCALING_DENSITY)
		snprintf(pu, sizeof pu, "%s%sHz-1", strcmp(o.unit2, "1") ?
		    o.unit2 : "", strcmp(o.unit2, "1") ? " " : "");
	else
		snprintf(pu, sizeof pu, "%s", o.unit2);
	record_stem(path, stem, sizeof stem);
	for (j = 0; j < nsel; j++) {
		if (bad[j])
			continue;
		ch = rail_recording_selected(r, j);
		if (rail_welch_result(w[j], fs, freq, psd) < 0 ||
		    rail_welch_interval(w[j], o.confidence, psd, lo, hi) < 0)
			goto out;
		snprintf(rec, sizeof rec, "%s/ch%d", stem, ch);
		if ((b = rail_block_new("psd", rec)) == NULL)
			goto out;
		if (put_common(b, path, ch, fs, (long long)nread,
		    (double)first / fs, (double)(first + nread) / fs,
		    o.nscale == 0 ? 1 : o.scale[o.nscale == 1 ? 0 : j]) < 0 ||
		    rail_block_setf(b, "nperseg", "%zu", o.nperseg) < 0 ||
		    rail_block_setf(b, "noverlap", "%zu", o.noverlap) < 0 ||
		    rail_block_setf(b, "nfft", "%zu", o.nfft) < 0 ||
		    rail_block_set(b, "detrend", detrend_names[o.detrend]) < 0 ||
		    rail_block_set(b, "scaling", scaling_names[o.scaling]) < 0 ||
		    rail_block_set(b, "average", average_names[o.average]) < 0 ||
		    rail_block_setf(b, "n_segments", "%zu",
		    rail_welch_nsegments(w[j])) < 0 ||
		    rail_block_set_double(b, "enbw_hz",
		    rail_welch_enbw(w[j], fs)) < 0 ||
		    rail_block_set_double(b, "dof", rail_welch_dof(w[j])) < 0 ||
		    rail_block_set_double(b, "confidence", o.confidence) < 0)
			goto out;
		if (shap != NULL && rail_block_set(b, "source_sha256", shap) < 0)
			goto out;
		if (storing && rail_block_set(b, "store", o.store_abs) < 0)
			goto out;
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
		if (rail_block_add_column(b, "freq_hz", "Hz") < 0 ||
		    rail_block_add_column(b, "psd", pu) < 0 ||
		    rail_block_add_column(b, "psd_lo", pu) < 0 ||
		    rail_block_add_column(b, "psd_hi", pu) < 0 ||
		    rail_block_set_column(b, 0, freq, nb) < 0 ||
		    rail_block_set_column(b, 1, psd, nb) < 0 ||
		    rail_block_set_column(b, 2, lo, nb) < 0 ||
		    rail_block_set_column(b, 3, hi, nb) < 0)
			goto out;
		/*
		 * A store that fails costs only the storing: the block goes
		 * out under its stem name, without the store key, and the
		 * file's status is 1 (railpeaks does the same).
		 */
		if (storing && rail_store_put(o.store_abs, b) < 0) {
			cli_warn(name, "store %s: %s", o.store, rail_error());
			rail_block_unset(b, "store");
			storing = 0;
			failed = 1;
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
	rail_recording_close(r);
	return rc;
}

static void
absolute_store(void)
{
	char dir[PATH_MAX], real[PATH_MAX];
	const char *slash = strrchr(o.store, '/'), *base;

	if (slash == NULL) {
		snprintf(dir, sizeof dir, ".");
		base = o.store;
	} else {
		snprintf(dir, sizeof dir, "%.*s", (int)(slash - o.store) > 0 ?
		    (int)(slash - o.store) : 1, o.store);
		base = slash + 1;
	}
	/* A store that cannot be opened is a runtime error (exit 1): the
	 * PSDs are still written, each file reports it. */
	if (*base == '\0')
		snprintf(o.store_err, sizeof o.store_err, "names a directory");
	else if (realpath(dir, real) == NULL)
		snprintf(o.store_err, sizeof o.store_err, "%s: %s", dir,
		    strerror(errno));
	else if (snprintf(o.store_abs, sizeof o.store_abs, "%s/%s",
	    strcmp(real, "/") ? real : "", base) >= (int)sizeof o.store_abs)
		snprintf(o.store_err, sizeof o.store_err, "path too long");
}

int
main(int argc, char **argv)
{
	enum { O_SCALE = 256, O_UNIT, O_RATE, O_TCOL, O_START, O_END,
		O_PASSAGE, O_WINDOW, O_NPERSEG, O_NOVERLAP, O_NFFT, O_DETREND,
		O_SCALING, O_AVERAGE, O_CONF, O_META };
	static const struct option longopts[] = {
		{ "average", required_argument, NULL, O_AVERAGE },
		{ "channel", required_argument, NULL, 'c' },
		{ "confidence", required_argument, NULL, O_CONF },
		{ "detrend", required_argument, NULL, O_DETREND },
		{ "end", required_argument, NULL, O_END },
		{ "help", no_argument, NULL, 'h' },
		{ "meta", required_argument, NULL, O_META },
		{ "nfft", required_argument, NULL, O_NFFT },
		{ "noverlap", required_argument, NULL, O_NOVERLAP },
		{ "nperseg", required_argument, NULL, O_NPERSEG },
		{ "output", required_argument, NULL, 'o' },
		{ "passage", no_argument, NULL, O_PASSAGE },
		{ "quiet", no_argument, NULL, 'q' },
		{ "rate", required_argument, NULL, O_RATE },
		{ "scale", required_argument, NULL, O_SCALE },
		{ "scaling", required_argument, NULL, O_SCALING },
		{ "start", required_argument, NULL, O_START },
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

	cli_init("railwelch");
	rail_recording_opts_init(&o.ropts);
	o.nperseg = 2048;
	o.detrend = RAIL_DETREND_CONSTANT;
	o.confidence = 0.95;
	while ((c = getopt_long(argc, argv, ":c:hqo:V", longopts, NULL)) != -1) {
		switch (c) {
		case 'c':
			free(o.chan);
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
			o.average = pick("--average", optarg, average_names, 2);
			break;
		case O_CONF:
			o.confidence = cli_quantity("--confidence", optarg, "1");
			if (!(o.confidence > 0 && o.confidence < 1))
				cli_usage_error("--confidence: %s is not between "
				    "0 and 1", optarg);
			break;
		case O_DETREND:
			o.detrend = pick("--detrend", optarg, detrend_names, 3);
			break;
		case O_END:
			o.end = cli_quantity("--end", optarg, "s");
			o.has_end = 1;
			break;
		case O_META:
			add_meta(optarg);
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
			o.nperseg = (size_t)cli_long("--nperseg", optarg, 1,
			    1L << 30);
			break;
		case O_PASSAGE:
			o.passage = 1;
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
		case O_SCALING:
			o.scaling = pick("--scaling", optarg, scaling_names, 2);
			break;
		case O_START:
			o.start = cli_quantity("--start", optarg, "s");
			if (o.start < 0)
				cli_usage_error("--start: %s is negative", optarg);
			break;
		case O_TCOL:
			o.ropts.time_column = cli_long("--time-column", optarg, 1,
			    4096);
			break;
		case O_UNIT:
			if (rail_unit_square(optarg, o.unit2,
			    sizeof o.unit2) < 0)
				cli_usage_error("--unit: %s", rail_error());
			o.unit = optarg;
			break;
		case O_WINDOW:
			window = optarg;
			break;
		default:
			cli_bad_option(argv, c);
		}
	}
	argc -= optind;
	argv += optind;
	if (!o.noverlap_set)
		o.noverlap = o.nperseg / 2;
	if (o.noverlap >= o.nperseg)
		cli_usage_error("--noverlap %zu must be less than --nperseg %zu",
		    o.noverlap, o.nperseg);
	if (!o.nfft_set)
		o.nfft = o.nperseg;
	if (o.nfft < o.nperseg)
		cli_usage_error("--nfft %zu must be at least --nperseg %zu",
		    o.nfft, o.nperseg);
	if (o.has_end && o.end <= o.start)
		cli_usage_error("--end must be after --start");
	if (rail_window_canonical(window, o.window, sizeof o.window) < 0)
		cli_usage_error("--window: %s", rail_error());
	if (o.nchan > 0 && o.nscale > 1 && o.nscale != o.nchan)
		cli_usage_error("--scale: %zu factors for %zu channels",
		    o.nscale, o.nchan);
	if (o.unit == NULL) {
		o.unit = o.nscale > 0 ? "m s-2" : "1";
		snprintf(o.unit2, sizeof o.unit2, "%s", o.nscale > 0 ?
		    "m2 s-4" : "1");
	}
	if (o.store != NULL)
		absolute_store();
	if ((o.win = rail_calloc(o.nperseg, sizeof *o.win)) == NULL ||
	    rail_window_fill(o.window, o.nperseg, o.win) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return CLI_EXIT_DATA;
	}
	if (argc == 0) {
		argc = 1;
		argv = (char **)&defpath;
	}
	for (i = 0; i < argc; i++) {
		const char *name = strcmp(argv[i], "-") ? argv[i] : "stdin";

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
	free(o.win);
	free(o.chan);
	free(o.scale);
	free(o.meta);
	return cli_finish(status);
}
