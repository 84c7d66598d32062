/*
 * railsynth: synthetic rail vibration recordings (WAV, FLAC or CSV) for
 * fixtures and demos.  The signal model is in lib/synth/synth.c; this file parses
 * options, builds the components and writes the file block by block.
 */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "model.h"
#include "quantity.h"
#include "stream.h"
#include "synth.h"

#define BLOCK 4096
#define ACCEL "m/s2"
#define MODEL_FMIN 20.0
/* The limits of the FLAC format (a 20-bit rate in units of 10 Hz at most,
 * 3 bits of channels). */
#define FLAC_MAX_RATE 655350
#define FLAC_MAX_CHANNELS 8

static void
usage(void)
{
	printf(
"usage: railsynth [-hV] [-c channels] [-d duration] [-E encoding] [-f format]\n"
"                 [-r rate] [-s seed] [--clip level] [--colour colour]\n"
"                 [--dc value] [--full-scale value] [--hum amp[:f0[:n]]]\n"
"                 [--model] [--noise rms[:colour]] [--passage t0:t1]\n"
"                 [--psd file] [--ramp time] [--resonance f:q:rms]\n"
"                 [--set name=value] [--speed speed] [--tone f:amp[:phase]]\n"
"                 [--track file] [--vehicle file] file\n"
"\n"
"  -c, --channels N      channels (default 1)\n"
"  -d, --duration T      length (default 10s)\n"
"  -E, --encoding E      pcm16 (default), pcm24 or float\n"
"  -f, --format F        wav, flac or csv (default: from the file name)\n"
"  -r, --rate F          sample rate (default 10kHz)\n"
"  -s, --seed N          seed of the random components (default 1)\n"
"      --clip LEVEL      limit the signal to +-LEVEL\n"
"      --colour C        white (default), pink or brown, for --noise\n"
"      --dc VALUE        constant offset\n"
"      --full-scale V    physical value of digital full scale\n"
"      --hum AMP[:F0[:N]] mains hum: N harmonics of F0 (50Hz, 5), AMP/k\n"
"      --model           rail acceleration with the model's PSD\n"
"      --noise RMS[:C]   background noise\n"
"      --passage T0:T1   pass-by envelope of the train components\n"
"      --psd FILE        noise with the PSD of a stream table (freq_hz, psd)\n"
"      --ramp T          envelope ramps (default 1s)\n"
"      --resonance F:Q:RMS  white noise through a resonator\n"
"      --set NAME=VALUE  model parameter\n"
"      --speed V         train speed for --model\n"
"      --tone F:AMP[:PHASE] AMP sin(2 pi F t + PHASE)\n"
"      --track FILE      track parameters for --model\n"
"      --vehicle FILE    vehicle parameters for --model\n"
"  -h, --help            this help\n"
"  -V, --version         version\n");
	exit(cli_finish(CLI_EXIT_OK));
}

enum {
	OPT_CLIP = 256, OPT_COLOUR, OPT_DC, OPT_FULL_SCALE, OPT_HUM, OPT_MODEL,
	OPT_NOISE, OPT_PASSAGE, OPT_PSD, OPT_RAMP, OPT_RESONANCE, OPT_SET,
	OPT_SPEED, OPT_TONE, OPT_TRACK, OPT_VEHICLE
};

static const struct option longopts[] = {
	{ "channels", required_argument, NULL, 'c' },
	{ "clip", required_argument, NULL, OPT_CLIP },
	{ "colour", required_argument, NULL, OPT_COLOUR },
	{ "color", required_argument, NULL, OPT_COLOUR },
	{ "dc", required_argument, NULL, OPT_DC },
	{ "duration", required_argument, NULL, 'd' },
	{ "encoding", required_argument, NULL, 'E' },
	{ "format", required_argument, NULL, 'f' },
	{ "full-scale", required_argument, NULL, OPT_FULL_SCALE },
	{ "help", no_argument, NULL, 'h' },
	{ "hum", required_argument, NULL, OPT_HUM },
	{ "model", no_argument, NULL, OPT_MODEL },
	{ "noise", required_argument, NULL, OPT_NOISE },
	{ "passage", required_argument, NULL, OPT_PASSAGE },
	{ "psd", required_argument, NULL, OPT_PSD },
	{ "ramp", required_argument, NULL, OPT_RAMP },
	{ "rate", required_argument, NULL, 'r' },
	{ "resonance", required_argument, NULL, OPT_RESONANCE },
	{ "seed", required_argument, NULL, 's' },
	{ "set", required_argument, NULL, OPT_SET },
	{ "speed", required_argument, NULL, OPT_SPEED },
	{ "tone", required_argument, NULL, OPT_TONE },
	{ "track", required_argument, NULL, OPT_TRACK },
	{ "vehicle", required_argument, NULL, OPT_VEHICLE },
	{ "version", no_argument, NULL, 'V' },
	{ NULL, 0, NULL, 0 }
};

/* The long option of a component, for messages. */
static const char *
spec_name(int opt)
{
	switch (opt) {
	case OPT_DC:
		return "--dc";
	case OPT_HUM:
		return "--hum";
	case OPT_NOISE:
		return "--noise";
	case OPT_PSD:
		return "--psd";
	case OPT_RESONANCE:
		return "--resonance";
	default:
		return "--tone";
	}
}

/* A component as given, kept until the rate and channels are known. */
struct spec {
	int opt;
	const char *arg;
};

/*
 * Split "A:B:C" into at most max fields of quantities with the given units;
 * at least min fields.  Returns the number of fields.
 */
static int
fields(const char *opt, const char *arg, int min, int max,
    const char *const *units, double *v)
{
	char buf[256], *p, *q;
	int n = 0;

	if (strlen(arg) >= sizeof buf)
		cli_usage_error("%s: argument too long", opt);
	strcpy(buf, arg);
	for (p = buf; ; p = q + 1) {
		if ((q = strchr(p, ':')) != NULL)
			*q = '\0';
		if (n == max)
			cli_usage_error("%s: '%s' has more than %d fields", opt,
			    arg, max);
		v[n] = cli_quantity(opt, p, units[n]);
		n++;
		if (q == NULL)
			break;
	}
	if (n < min)
		cli_usage_error("%s: '%s' needs at least %d fields", opt, arg,
		    min);
	return n;
}

static rail_noise_colour
colour_parse(const char *opt, const char *s)
{
	if (strcmp(s, "white") == 0)
		return RAIL_NOISE_WHITE;
	if (strcmp(s, "pink") == 0)
		return RAIL_NOISE_PINK;
	if (strcmp(s, "brown") == 0 || strcmp(s, "red") == 0)
		return RAIL_NOISE_BROWN;
	cli_usage_error("%s: '%s' is not white, pink or brown", opt, s);
}

static const char *
extension(const char *path)
{
	const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');

	if (dot == NULL || (slash != NULL && dot < slash))
		return "";
	return dot + 1;
}

static rail_out_format
format_parse(const char *opt, const char *s)
{
	if (strcasecmp(s, "wav") == 0)
		return RAIL_OUT_WAV;
	if (strcasecmp(s, "flac") == 0)
		return RAIL_OUT_FLAC;
	if (strcasecmp(s, "csv") == 0 || strcasecmp(s, "txt") == 0)
		return RAIL_OUT_CSV;
	if (opt == NULL)
		cli_usage_error("cannot tell the format of '%s'; use --format",
		    s);
	cli_usage_error("%s: '%s' is not wav, flac or csv", opt, s);
}

/* Add the psd of the first block of a stream table; -1 on a data error. */
static int
add_psd_file(rail_synth *s, const char *path)
{
	rail_reader *r;
	rail_block *b = NULL;
	long jf, jp;
	FILE *f;
	int st;

	if ((f = cli_open(path)) == NULL) {
		cli_warn(path, "%s", rail_error());
		return -1;
	}
	if ((r = rail_reader_new(f, path)) == NULL) {
		cli_close(f);
		cli_warn(path, "%s", rail_error());
		return -1;
	}
	st = rail_reader_next(r, &b);
	rail_reader_free(r);
	cli_close(f);
	if (st <= 0) {
		if (st == 0)
			cli_warn(path, "no table");
		else
			cli_warn(NULL, "%s", rail_error());
		return -1;
	}
	jf = rail_block_find_column(b, "freq_hz");
	jp = rail_block_find_column(b, "psd");
	if (jf < 0 || jp < 0) {
		cli_warn(path, "the table has no freq_hz and psd columns");
		rail_block_free(b);
		return -1;
	}
	st = rail_synth_add_psd(s, rail_block_column(b, (size_t)jf),
	    rail_block_column(b, (size_t)jp), rail_block_nrows(b));
	rail_block_free(b);
	if (st < 0)
		cli_warn(path, "%s", rail_error());
	return st;
}

/*
 * The model's rail acceleration PSD on a grid of at most 0.5 Hz (or the
 * synthesis bin width, if coarser) up to fs/2, interpolated linearly onto
 * the synthesis bins.
 */
static int
add_model(rail_synth *s, const rail_params *p, double speed, double fs)
{
	double df = fmax(fs / RAIL_SYNTH_FFT_LEN, 0.5), *f, *psd;
	size_t n = (size_t)floor(fs / 2 / df), i;
	int st = -1;

	f = rail_calloc(n, sizeof *f);
	psd = rail_calloc(n, sizeof *psd);
	if (f == NULL || psd == NULL)
		goto out;
	for (i = 0; i < n; i++)
		f[i] = (double)(i + 1) * df;
	/* The model is evaluated point by point: at the lowest frequencies
	 * (below MODEL_FMIN) its roots may touch the real axis, and there the
	 * rail acceleration, which falls as f^4, is taken as zero. */
	for (i = 0; i < n; i++)
		if (rail_model_rail_accel_psd(p, speed, &f[i], 1, &psd[i]) < 0) {
			if (f[i] >= MODEL_FMIN)
				goto out;
			psd[i] = 0;
		}
	st = rail_synth_add_psd(s, f, psd, n);
out:
	if (st < 0)
		cli_warn(NULL, "--model: %s", rail_error());
	free(f);
	free(psd);
	return st;
}

int
main(int argc, char **argv)
{
	static const char *const u_tone[] = { "Hz", ACCEL, "rad" };
	static const char *const u_res[] = { "Hz", "1", ACCEL };
	static const char *const u_hum[] = { ACCEL, "Hz", "1" };
	static const char *const u_pass[] = { "s", "s" };
	struct spec *specs = NULL;
	size_t nspecs = 0, i, nch = 1;
	double fs = 10000, duration = 10, full_scale = 0, clip = 0, ramp = 1;
	double speed = NAN, v[3], *buf = NULL, t0 = 0, t1 = 0;
	const char *track = NULL, *vehicle = NULL, *out, *fmtarg = NULL;
	const char **sets = NULL;
	size_t nsets = 0;
	rail_noise_colour colour = RAIL_NOISE_WHITE;
	rail_out_encoding enc = RAIL_OUT_PCM16;
	int enc_given = 0, ramp_given = 0, colour_given = 0;
	rail_out_format fmt;
	rail_synth *s = NULL;
	rail_writer *w = NULL;
	uint64_t seed = 1;
	unsigned long long total, done;
	int ch, model = 0, passage = 0, status = CLI_EXIT_DATA, n;
	char comment[256], num[RAIL_DTOA_SIZE], *end;

	cli_init("railsynth");
	while ((ch = getopt_long(argc, argv, ":c:d:E:f:hr:s:V", longopts,
	    NULL)) != -1) {
		switch (ch) {
		case 'c':
			nch = (size_t)cli_long("--channels", optarg, 1, 256);
			break;
		case 'd':
			duration = cli_quantity("--duration", optarg, "s");
			if (!(duration > 0) || duration > 1e7)
				cli_usage_error("--duration: must be positive "
				    "and at most 1e7 s");
			break;
		case 'E':
			enc_given = 1;
			if (strcmp(optarg, "pcm16") == 0)
				enc = RAIL_OUT_PCM16;
			else if (strcmp(optarg, "pcm24") == 0)
				enc = RAIL_OUT_PCM24;
			else if (strcmp(optarg, "float") == 0)
				enc = RAIL_OUT_FLOAT;
			else
				cli_usage_error("--encoding: '%s' is not "
				    "pcm16, pcm24 or float", optarg);
			break;
		case 'f':
			fmtarg = optarg;
			(void)format_parse("--format", optarg);
			break;
		case 'h':
			usage();
			break;
		case 'r':
			fs = cli_quantity("--rate", optarg, "Hz");
			if (!(fs > 0) || fs > 1e7)
				cli_usage_error("--rate: must be positive and "
				    "at most 10MHz");
			break;
		case 's':
			errno = 0;
			seed = strtoull(optarg, &end, 0);
			if (end == optarg || *end != '\0' || errno != 0 ||
			    optarg[0] == '-')
				cli_usage_error("--seed: '%s' is not a whole "
				    "number", optarg);
			break;
		case 'V':
			cli_version();
			break;
		case OPT_CLIP:
			clip = cli_quantity("--clip", optarg, ACCEL);
			if (!(clip > 0))
				cli_usage_error("--clip: must be positive");
			break;
		case OPT_COLOUR:
			colour = colour_parse("--colour", optarg);
			colour_given = 1;
			break;
		case OPT_FULL_SCALE:
			full_scale = cli_quantity("--full-scale", optarg, ACCEL);
			if (!(full_scale > 0))
				cli_usage_error("--full-scale: must be "
				    "positive");
			break;
		case OPT_MODEL:
			model = 1;
			break;
		case OPT_PASSAGE:
			fields("--passage", optarg, 2, 2, u_pass, v);
			t0 = v[0];
			t1 = v[1];
			if (!(t1 > t0))
				cli_usage_error("--passage: T0 must come "
				    "before T1");
			passage = 1;
			break;
		case OPT_RAMP:
			ramp = cli_quantity("--ramp", optarg, "s");
			if (!(ramp >= 0))
				cli_usage_error("--ramp: must not be negative");
			ramp_given = 1;
			break;
		case OPT_SET:
			if ((sets = rail_realloc(sets, (nsets + 1) *
			    sizeof *sets)) == NULL)
				cli_out_of_memory();
			sets[nsets++] = optarg;
			break;
		case OPT_SPEED:
			speed = cli_speed("--speed", optarg);
			if (!(speed >= 0))
				cli_usage_error("--speed: must not be "
				    "negative");
			break;
		case OPT_TRACK:
			if (track != NULL)
				cli_usage_error("--track: given twice ('%s' and "
				    "'%s'); name one file", track, optarg);
			track = optarg;
			break;
		case OPT_VEHICLE:
			if (vehicle != NULL)
				cli_usage_error("--vehicle: given twice ('%s' and "
				    "'%s'); name one file", vehicle, optarg);
			vehicle = optarg;
			break;
		case OPT_DC:
		case OPT_HUM:
		case OPT_NOISE:
		case OPT_PSD:
		case OPT_RESONANCE:
		case OPT_TONE:
			if ((specs = rail_realloc(specs, (nspecs + 1) *
			    sizeof *specs)) == NULL)
				cli_out_of_memory();
			specs[nspecs].opt = ch;
			specs[nspecs++].arg = optarg;
			break;
		default:
			cli_bad_option(argv, ch);
		}
	}
	argc -= optind;
	argv += optind;
	if (argc != 1)
		cli_usage_error(argc == 0 ? "no output file named" :
		    "one output file only");
	out = argv[0];
	if (fmtarg != NULL)
		fmt = format_parse("--format", fmtarg);
	else if (strcmp(out, "-") == 0)
		fmt = RAIL_OUT_CSV;
	else
		fmt = format_parse(NULL, extension(out));
	if (fmt == RAIL_OUT_CSV && enc_given)
		cli_usage_error("--encoding: applies to sound files (wav, flac) "
		    "only, not to csv");
	if (fmt == RAIL_OUT_FLAC && enc == RAIL_OUT_FLOAT)
		cli_usage_error("FLAC has no floating-point samples");
	if (fmt != RAIL_OUT_CSV && enc != RAIL_OUT_FLOAT && full_scale == 0)
		cli_usage_error("PCM output needs --full-scale (the physical "
		    "value of digital full scale)");
	if (model && isnan(speed))
		cli_usage_error("--model needs --speed");
	/* Options that would otherwise be ignored. */
	if (ramp_given && !passage)
		cli_usage_error("--ramp: goes with --passage");
	if (ramp_given && ramp > (t1 - t0) / 2)
		cli_usage_error("--ramp: %g s is more than half the passage "
		    "(%g s)", ramp, (t1 - t0) / 2);
	if (colour_given) {
		for (i = 0; i < nspecs && specs[i].opt != OPT_NOISE; i++)
			;
		if (i == nspecs)
			cli_usage_error("--colour: goes with --noise");
	}
	if (model && !(speed > 0))
		cli_usage_error("--speed: %g m/s: the irregularity excitation of "
		    "--model needs a positive speed", speed);
	/* What sound files hold, checked before anything is written. */
	if (fmt != RAIL_OUT_CSV && fs != floor(fs))
		cli_usage_error("--rate: %.17g Hz: sound files need a whole "
		    "number of samples per second", fs);
	if (fmt == RAIL_OUT_FLAC && fs > FLAC_MAX_RATE)
		cli_usage_error("--rate: %.17g Hz: FLAC holds rates up to %d Hz",
		    fs, FLAC_MAX_RATE);
	if (fmt == RAIL_OUT_FLAC && nch > FLAC_MAX_CHANNELS)
		cli_usage_error("--channels: %zu: FLAC holds at most %d channels",
		    nch, FLAC_MAX_CHANNELS);
	if (!model && (track != NULL || vehicle != NULL || nsets > 0 ||
	    !isnan(speed)))
		cli_usage_error("--speed, --track, --vehicle and --set go with "
		    "--model");
	total = (unsigned long long)llround(duration * fs);
	if (total == 0)
		cli_usage_error("--duration: shorter than one sample");

	if ((s = rail_synth_new(fs, nch, seed)) == NULL)
		cli_usage_error("%s", rail_error());
	for (i = 0; i < nspecs; i++) {
		const char *a = specs[i].arg;
		int r = 0;

		switch (specs[i].opt) {
		case OPT_DC:
			r = rail_synth_add_dc(s, cli_quantity("--dc", a, ACCEL));
			break;
		case OPT_HUM:
			v[1] = 50;
			v[2] = 5;
			n = fields("--hum", a, 1, 3, u_hum, v);
			if (n == 3 && (v[2] != floor(v[2]) || v[2] < 1 ||
			    v[2] > 1000))
				cli_usage_error("--hum: N must be a whole "
				    "number from 1 to 1000");
			r = rail_synth_add_hum(s, v[0], v[1], (int)v[2]);
			break;
		case OPT_NOISE: {
			char buf2[128];
			const char *colon = strchr(a, ':');
			rail_noise_colour c = colour;

			if (colon != NULL) {
				if ((size_t)(colon - a) >= sizeof buf2)
					cli_usage_error("--noise: too long");
				memcpy(buf2, a, (size_t)(colon - a));
				buf2[colon - a] = '\0';
				c = colour_parse("--noise", colon + 1);
				a = buf2;
			}
			r = rail_synth_add_noise(s,
			    cli_quantity("--noise", a, ACCEL), c);
			break;
		}
		case OPT_PSD:
			if (add_psd_file(s, a) < 0)
				goto done;
			break;
		case OPT_RESONANCE:
			fields("--resonance", a, 3, 3, u_res, v);
			r = rail_synth_add_resonance(s, v[0], v[1], v[2]);
			break;
		case OPT_TONE:
			v[2] = 0;
			fields("--tone", a, 2, 3, u_tone, v);
			r = rail_synth_add_tone(s, v[0], v[1], v[2]);
			break;
		}
		if (r < 0)
			cli_usage_error("%s %s: %s", spec_name(specs[i].opt),
			    specs[i].arg, rail_error());
	}
	if (model) {
		rail_params p;

		if (cli_params(&p, track, vehicle, sets, nsets) < 0)
			goto done;
		if (add_model(s, &p, speed, fs) < 0)
			goto done;
	}
	if (passage && rail_synth_set_passage(s, t0, t1, ramp) < 0)
		cli_usage_error("--passage: %s", rail_error());
	if (clip > 0) {
		if (full_scale > 0 && clip > full_scale)
			cli_usage_error("--clip %g is beyond --full-scale %g",
			    clip, full_scale);
		rail_synth_set_clip(s, clip);
	}

	snprintf(comment, sizeof comment, "railsynth: full_scale=%s m s-2, "
	    "seed=%" PRIu64, rail_format_double(num, sizeof num,
	    full_scale > 0 ? full_scale : 1.0), seed);
	if ((w = rail_writer_open(out, fmt, enc, fs, nch, full_scale,
	    comment)) == NULL) {
		cli_warn(out, "%s", rail_error());
		goto done;
	}
	if ((buf = rail_calloc(BLOCK * nch, sizeof *buf)) == NULL) {
		cli_warn(NULL, "%s", rail_error());
		goto done;
	}
	for (done = 0; done < total; done += (unsigned long long)n) {
		n = total - done < BLOCK ? (int)(total - done) : BLOCK;
		if (rail_synth_generate(s, buf, (size_t)n) < 0) {
			cli_warn(NULL, "%s", rail_error());
			goto done;
		}
		if (rail_writer_write(w, buf, (size_t)n) < 0) {
			cli_warn(out, "%s%s", rail_error(),
			    strstr(rail_error(), "full scale") != NULL ?
			    " (raise --full-scale, or limit with --clip)" : "");
			goto done;
		}
	}
	status = CLI_EXIT_OK;
done:
	if (w != NULL && rail_writer_close(w, status != CLI_EXIT_OK) < 0 &&
	    status == CLI_EXIT_OK) {
		cli_warn(out, "%s", rail_error());
		status = CLI_EXIT_DATA;
	}
	rail_synth_free(s);
	free(buf);
	free(specs);
	free(sets);
	return cli_finish(status);
}
