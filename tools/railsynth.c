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

#include "cli_model.h"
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
"                 [--corrugation wavelength:amp] [--dc value]\n"
"                 [--full-scale value] [--hum amp[:f0[:n]]]\n"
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
"      --corrugation L:A the model's rail response to a corrugation of\n"
"                        wavelength L and amplitude A (needs --speed)\n"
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
"      --speed V         train speed for --model and --corrugation\n"
"      --tone F:AMP[:PHASE] AMP sin(2 pi F t + PHASE)\n"
"      --track FILE      track parameters for --model\n"
"      --vehicle FILE    vehicle parameters for --model\n"
"  -h, --help            this help\n"
"  -V, --version         version\n");
	exit(cli_finish(CLI_EXIT_OK));
}

enum {
	OPT_CLIP = 256, OPT_COLOUR, OPT_CORRUGATION, OPT_DC, OPT_FULL_SCALE,
	OPT_HUM, OPT_MODEL,
	OPT_NOISE, OPT_PASSAGE, OPT_PSD, OPT_RAMP, OPT_RESONANCE, OPT_SET,
	OPT_SPEED, OPT_TONE, OPT_TRACK, OPT_VEHICLE
};

static const struct option longopts[] = {
	{ "channels", required_argument, NULL, 'c' },
	{ "clip", required_argument, NULL, OPT_CLIP },
	{ "colour", required_argument, NULL, OPT_COLOUR },
	{ "color", required_argument, NULL, OPT_COLOUR },
	{ "corrugation", required_argument, NULL, OPT_CORRUGATION },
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

/* What the command line asks for. */
struct opts {
	struct spec *specs;	/* the components, in the order given */
	size_t nspecs, nch;
	double fs, duration, full_scale, clip, ramp, speed, t0, t1;
	double corr_wavelength, corr_amp;
	const char *track, *vehicle, *out, *fmtarg;
	const char **sets;
	size_t nsets;
	rail_noise_colour colour;
	rail_out_encoding enc;
	rail_out_format fmt;
	int enc_given, ramp_given, colour_given, model, passage, corrugation;
	uint64_t seed;
};

static void
add_spec(struct opts *o, int ch, const char *arg)
{
	if ((o->specs = rail_realloc(o->specs, (o->nspecs + 1) *
	    sizeof *o->specs)) == NULL)
		cli_out_of_memory();
	o->specs[o->nspecs].opt = ch;
	o->specs[o->nspecs++].arg = arg;
}

/* The options that take a number, a unit or a name of their own. */
static void
value_option(struct opts *o, int ch, const char *arg)
{
	static const char *const u_pass[] = { "s", "s" };
	static const char *const u_corr[] = { "m", "m" };
	double v[2];
	char *end;

	switch (ch) {
	case 'c':
		o->nch = (size_t)cli_long("--channels", arg, 1, 256);
		break;
	case 'd':
		o->duration = cli_quantity("--duration", arg, "s");
		if (!(o->duration > 0) || o->duration > 1e7)
			cli_usage_error("--duration: must be positive and at "
			    "most 1e7 s");
		break;
	case 'E':
		o->enc_given = 1;
		if (strcmp(arg, "pcm16") == 0)
			o->enc = RAIL_OUT_PCM16;
		else if (strcmp(arg, "pcm24") == 0)
			o->enc = RAIL_OUT_PCM24;
		else if (strcmp(arg, "float") == 0)
			o->enc = RAIL_OUT_FLOAT;
		else
			cli_usage_error("--encoding: '%s' is not pcm16, pcm24 "
			    "or float", arg);
		break;
	case 'r':
		o->fs = cli_quantity("--rate", arg, "Hz");
		if (!(o->fs > 0) || o->fs > 1e7)
			cli_usage_error("--rate: must be positive and at most "
			    "10MHz");
		break;
	case 's':
		errno = 0;
		o->seed = strtoull(arg, &end, 0);
		if (end == arg || *end != '\0' || errno != 0 || arg[0] == '-')
			cli_usage_error("--seed: '%s' is not a whole number",
			    arg);
		break;
	case OPT_CLIP:
		o->clip = cli_quantity("--clip", arg, ACCEL);
		if (!(o->clip > 0))
			cli_usage_error("--clip: must be positive");
		break;
	case OPT_CORRUGATION:
		fields("--corrugation", arg, 2, 2, u_corr, v);
		if (!(v[0] > 0) || !(v[1] > 0))
			cli_usage_error("--corrugation: the wavelength and the "
			    "amplitude must be positive");
		o->corr_wavelength = v[0];
		o->corr_amp = v[1];
		o->corrugation = 1;
		break;
	case OPT_FULL_SCALE:
		o->full_scale = cli_quantity("--full-scale", arg, ACCEL);
		if (!(o->full_scale > 0))
			cli_usage_error("--full-scale: must be positive");
		break;
	case OPT_PASSAGE:
		fields("--passage", arg, 2, 2, u_pass, v);
		o->t0 = v[0];
		o->t1 = v[1];
		if (!(o->t1 > o->t0))
			cli_usage_error("--passage: T0 must come before T1");
		o->passage = 1;
		break;
	case OPT_RAMP:
		o->ramp = cli_quantity("--ramp", arg, "s");
		if (!(o->ramp >= 0))
			cli_usage_error("--ramp: must not be negative");
		o->ramp_given = 1;
		break;
	case OPT_SPEED:
		o->speed = cli_speed("--speed", arg);
		if (!(o->speed >= 0))
			cli_usage_error("--speed: must not be negative");
		break;
	}
}

static void
parse_options(struct opts *o, int argc, char **argv)
{
	int ch;

	while ((ch = getopt_long(argc, argv, ":c:d:E:f:hr:s:V", longopts,
	    NULL)) != -1) {
		switch (ch) {
		case 'f':
			o->fmtarg = optarg;
			(void)format_parse("--format", optarg);
			break;
		case 'h':
			usage();
			break;
		case 'V':
			cli_version();
			break;
		case OPT_COLOUR:
			o->colour = colour_parse("--colour", optarg);
			o->colour_given = 1;
			break;
		case OPT_MODEL:
			o->model = 1;
			break;
		case OPT_SET:
			if ((o->sets = rail_realloc(o->sets, (o->nsets + 1) *
			    sizeof *o->sets)) == NULL)
				cli_out_of_memory();
			o->sets[o->nsets++] = optarg;
			break;
		case OPT_TRACK:
			if (o->track != NULL)
				cli_usage_error("--track: given twice ('%s' and "
				    "'%s'); name one file", o->track, optarg);
			o->track = optarg;
			break;
		case OPT_VEHICLE:
			if (o->vehicle != NULL)
				cli_usage_error("--vehicle: given twice ('%s' and "
				    "'%s'); name one file", o->vehicle, optarg);
			o->vehicle = optarg;
			break;
		case OPT_DC:
		case OPT_HUM:
		case OPT_NOISE:
		case OPT_PSD:
		case OPT_RESONANCE:
		case OPT_TONE:
			add_spec(o, ch, optarg);
			break;
		case 'c': case 'd': case 'E': case 'r': case 's':
		case OPT_CLIP: case OPT_CORRUGATION: case OPT_FULL_SCALE:
		case OPT_PASSAGE: case OPT_RAMP: case OPT_SPEED:
			value_option(o, ch, optarg);
			break;
		default:
			cli_bad_option(argv, ch);
		}
	}
	if (argc - optind != 1)
		cli_usage_error(argc == optind ? "no output file named" :
		    "one output file only");
	o->out = argv[optind];
}

/* Options that contradict each other or the format, or would be ignored:
 * usage errors, before anything is written. */
static void
check_options(struct opts *o)
{
	size_t i;
	int physics = o->model || o->corrugation;

	if (o->fmtarg != NULL)
		o->fmt = format_parse("--format", o->fmtarg);
	else if (strcmp(o->out, "-") == 0)
		o->fmt = RAIL_OUT_CSV;
	else
		o->fmt = format_parse(NULL, extension(o->out));
	if (o->fmt == RAIL_OUT_CSV && o->enc_given)
		cli_usage_error("--encoding: applies to sound files (wav, flac) "
		    "only, not to csv");
	if (o->fmt == RAIL_OUT_FLAC && o->enc == RAIL_OUT_FLOAT)
		cli_usage_error("FLAC has no floating-point samples");
	if (o->fmt != RAIL_OUT_CSV && o->enc != RAIL_OUT_FLOAT &&
	    o->full_scale == 0)
		cli_usage_error("PCM output needs --full-scale (the physical "
		    "value of digital full scale)");
	if (o->model && isnan(o->speed))
		cli_usage_error("--model needs --speed");
	if (o->corrugation && isnan(o->speed))
		cli_usage_error("--corrugation needs --speed");
	if (o->ramp_given && !o->passage)
		cli_usage_error("--ramp: goes with --passage");
	if (o->ramp_given && o->ramp > (o->t1 - o->t0) / 2)
		cli_usage_error("--ramp: %g s is more than half the passage "
		    "(%g s)", o->ramp, (o->t1 - o->t0) / 2);
	if (o->colour_given) {
		for (i = 0; i < o->nspecs && o->specs[i].opt != OPT_NOISE; i++)
			;
		if (i == o->nspecs)
			cli_usage_error("--colour: goes with --noise");
	}
	if (physics && !(o->speed > 0))
		cli_usage_error("--speed: %g m/s: the excitation of %s needs a "
		    "positive speed", o->speed, o->model ? "--model" :
		    "--corrugation");
	/* The line at V/wavelength must be below Nyquist to be sampled. */
	if (o->corrugation && o->speed > 0 &&
	    !(o->speed / o->corr_wavelength < o->fs / 2))
		cli_usage_error("--corrugation: a %g m wavelength at %g m/s is "
		    "a line at %g Hz, at or above the Nyquist frequency %g Hz "
		    "(half of --rate): a longer wavelength, a lower speed or a "
		    "higher rate", o->corr_wavelength, o->speed,
		    o->speed / o->corr_wavelength, o->fs / 2);
	/* What sound files hold. */
	if (o->fmt != RAIL_OUT_CSV && o->fs != floor(o->fs))
		cli_usage_error("--rate: %.17g Hz: sound files need a whole "
		    "number of samples per second", o->fs);
	if (o->fmt == RAIL_OUT_FLAC && o->fs > FLAC_MAX_RATE)
		cli_usage_error("--rate: %.17g Hz: FLAC holds rates up to %d Hz",
		    o->fs, FLAC_MAX_RATE);
	if (o->fmt == RAIL_OUT_FLAC && o->nch > FLAC_MAX_CHANNELS)
		cli_usage_error("--channels: %zu: FLAC holds at most %d channels",
		    o->nch, FLAC_MAX_CHANNELS);
	if (!physics && (o->track != NULL || o->vehicle != NULL ||
	    o->nsets > 0 || !isnan(o->speed)))
		cli_usage_error("--speed, --track, --vehicle and --set go with "
		    "--model or --corrugation");
	if (llround(o->duration * o->fs) == 0)
		cli_usage_error("--duration: shorter than one sample");
}

/* One component of the command line into s; -1 on a data error. */
static int
add_component(rail_synth *s, const struct opts *o, const struct spec *sp)
{
	static const char *const u_tone[] = { "Hz", ACCEL, "rad" };
	static const char *const u_res[] = { "Hz", "1", ACCEL };
	static const char *const u_hum[] = { ACCEL, "Hz", "1" };
	const char *a = sp->arg;
	double v[3];
	int r = 0;

	switch (sp->opt) {
	case OPT_DC:
		r = rail_synth_add_dc(s, cli_quantity("--dc", a, ACCEL));
		break;
	case OPT_HUM:
		v[1] = 50;
		v[2] = 5;
		if (fields("--hum", a, 1, 3, u_hum, v) == 3 && (v[2] !=
		    floor(v[2]) || v[2] < 1 || v[2] > 1000))
			cli_usage_error("--hum: N must be a whole number from "
			    "1 to 1000");
		r = rail_synth_add_hum(s, v[0], v[1], (int)v[2]);
		break;
	case OPT_NOISE: {
		char buf2[128];
		const char *colon = strchr(a, ':');
		rail_noise_colour c = o->colour;

		if (colon != NULL) {
			if ((size_t)(colon - a) >= sizeof buf2)
				cli_usage_error("--noise: too long");
			memcpy(buf2, a, (size_t)(colon - a));
			buf2[colon - a] = '\0';
			c = colour_parse("--noise", colon + 1);
			a = buf2;
		}
		r = rail_synth_add_noise(s, cli_quantity("--noise", a, ACCEL),
		    c);
		break;
	}
	case OPT_PSD:
		return add_psd_file(s, a);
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
		cli_usage_error("%s %s: %s", spec_name(sp->opt), sp->arg,
		    rail_error());
	return 0;
}

/* The components, the model's response and the envelope; -1 on a data
 * error (told). */
static int
build(rail_synth *s, const struct opts *o)
{
	rail_params p;
	double f, amp;
	size_t i;

	for (i = 0; i < o->nspecs; i++)
		if (add_component(s, o, &o->specs[i]) < 0)
			return -1;
	if (o->model || o->corrugation) {
		if (cli_params(&p, o->track, o->vehicle, o->sets, o->nsets) < 0)
			return -1;
		if (o->model && add_model(s, &p, o->speed, o->fs) < 0)
			return -1;
		if (o->corrugation && (rail_model_corrugation_accel(&p,
		    o->speed, o->corr_wavelength, o->corr_amp, &f, &amp) < 0 ||
		    rail_synth_add_tone(s, f, amp, 0) < 0)) {
			cli_warn(NULL, "--corrugation: %s", rail_error());
			return -1;
		}
	}
	if (o->passage && rail_synth_set_passage(s, o->t0, o->t1, o->ramp) < 0)
		cli_usage_error("--passage: %s", rail_error());
	if (o->clip > 0) {
		if (o->full_scale > 0 && o->clip > o->full_scale)
			cli_usage_error("--clip %g is beyond --full-scale %g",
			    o->clip, o->full_scale);
		rail_synth_set_clip(s, o->clip);
	}
	return 0;
}

/* The file, block by block; -1 on an error (told). */
static int
write_file(rail_synth *s, const struct opts *o)
{
	unsigned long long total = (unsigned long long)llround(o->duration *
	    o->fs), done;
	char comment[256], num[RAIL_DTOA_SIZE];
	rail_writer *w;
	double *buf;
	int n, st = -1;

	snprintf(comment, sizeof comment, "railsynth: full_scale=%s m s-2, "
	    "seed=%" PRIu64, rail_format_double(num, sizeof num,
	    o->full_scale > 0 ? o->full_scale : 1.0), o->seed);
	if ((w = rail_writer_open(o->out, o->fmt, o->enc, o->fs, o->nch,
	    o->full_scale, comment)) == NULL) {
		cli_warn(o->out, "%s", rail_error());
		return -1;
	}
	if ((buf = rail_calloc(BLOCK * o->nch, sizeof *buf)) == NULL) {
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
			cli_warn(o->out, "%s%s", rail_error(),
			    strstr(rail_error(), "full scale") != NULL ?
			    " (raise --full-scale, or limit with --clip)" : "");
			goto done;
		}
	}
	st = 0;
done:
	if (rail_writer_close(w, st < 0) < 0 && st == 0) {
		cli_warn(o->out, "%s", rail_error());
		st = -1;
	}
	free(buf);
	return st;
}

int
main(int argc, char **argv)
{
	struct opts o;
	rail_synth *s;
	int status = CLI_EXIT_DATA;

	cli_init("railsynth");
	memset(&o, 0, sizeof o);
	o.nch = 1;
	o.fs = 10000;
	o.duration = 10;
	o.ramp = 1;
	o.speed = NAN;
	o.colour = RAIL_NOISE_WHITE;
	o.enc = RAIL_OUT_PCM16;
	o.seed = 1;
	parse_options(&o, argc, argv);
	check_options(&o);
	if ((s = rail_synth_new(o.fs, o.nch, o.seed)) == NULL)
		cli_usage_error("%s", rail_error());
	if (build(s, &o) == 0 && write_file(s, &o) == 0)
		status = CLI_EXIT_OK;
	rail_synth_free(s);
	free(o.specs);
	free(o.sets);
	return cli_finish(status);
}
