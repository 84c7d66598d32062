/*
 * Synthetic signals for railsynth.
 *
 * Every component is a pure function of the sample index and its own random
 * stream, so the output does not depend on the block sizes asked for and is
 * the same for the same seed on every machine.  Noise with a prescribed PSD
 * (pink, brown, a table, the model) is made by spectral synthesis in blocks:
 * each block of L samples is a random-phase multisine whose bin k has
 * magnitude sqrt(S(f_k) fs L / 2) in the unnormalised DFT, so that its
 * power in bin k is S(f_k) fs / L, the PSD times the bin width.  The blocks
 * are weighted by w(n) = sin(pi n / L) and overlapped by L/2; since
 * w(n)^2 + w(n + L/2)^2 = 1 and the blocks are independent, the mean power,
 * and hence the PSD (smoothed over about two bins), is kept.
 */
#include "synth_private.h"

#include <errno.h>
#include <fftw3.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include "sndload.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "stream.h"

enum kind { C_TONE, C_RESONANCE, C_WHITE, C_HUM, C_DC, C_SPECTRAL };

struct chan_state {
	rail_rng rng;
	double z1, z2;		/* resonator state */
	double *acc;		/* spectral synthesis: L samples */
	size_t pos;		/* next sample of acc to emit (< L/2) */
};

struct comp {
	enum kind kind;
	int enveloped;
	double p[4];		/* tone: f amp phase; resonance: b0 a1 a2 sigma;
				 * white: sigma; hum: amp f0 n; dc: value */
	double *mag;		/* spectral: L/2 + 1 magnitudes */
	long warmup;		/* resonance: samples run before t = 0 */
	struct chan_state *ch;
};

struct rail_synth {
	double fs;
	size_t nch;
	uint64_t seed;
	struct comp *c;
	size_t nc;
	int started;
	unsigned long long n;	/* frames generated so far */
	int passage;
	double t0, t1, ramp;
	double clip;
	/* Shared by the spectral components. */
	fftw_complex *spec;
	double *blk;
	double *win;
	fftw_plan plan;
	double *train;		/* one block of enveloped components */
	size_t trainsz;
};

/* xoshiro256** seeded by splitmix64 (Blackman and Vigna). */
static uint64_t
splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

void
rail_rng_seed(rail_rng *r, uint64_t seed)
{
	int i;

	for (i = 0; i < 4; i++)
		r->s[i] = splitmix64(&seed);
	r->have = 0;
	r->spare = 0;
}

static uint64_t
rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

static uint64_t
rng_next(rail_rng *r)
{
	uint64_t *s = r->s;
	uint64_t result = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;

	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return result;
}

double
rail_rng_uniform(rail_rng *r)
{
	return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

/* Marsaglia's polar method; the second deviate is kept for the next call. */
double
rail_rng_normal(rail_rng *r)
{
	double u, v, q, m;

	if (r->have) {
		r->have = 0;
		return r->spare;
	}
	do {
		u = 2 * rail_rng_uniform(r) - 1;
		v = 2 * rail_rng_uniform(r) - 1;
		q = u * u + v * v;
	} while (q >= 1 || q == 0);
	m = sqrt(-2 * log(q) / q);
	r->spare = v * m;
	r->have = 1;
	return u * m;
}

rail_synth *
rail_synth_new(double fs, size_t channels, uint64_t seed)
{
	rail_synth *s;

	if (!(fs > 0) || !isfinite(fs)) {
		rail_fail("sample rate must be positive");
		return NULL;
	}
	if (channels < 1 || channels > 256) {
		rail_fail("channels must be 1 to 256");
		return NULL;
	}
	if ((s = rail_calloc(1, sizeof *s)) == NULL)
		return NULL;
	s->fs = fs;
	s->nch = channels;
	s->seed = seed;
	return s;
}

void
rail_synth_free(rail_synth *s)
{
	size_t i, j;

	if (s == NULL)
		return;
	for (i = 0; i < s->nc; i++) {
		if (s->c[i].ch != NULL)
			for (j = 0; j < s->nch; j++)
				free(s->c[i].ch[j].acc);
		free(s->c[i].ch);
		free(s->c[i].mag);
	}
	free(s->c);
	if (s->plan != NULL)
		fftw_destroy_plan(s->plan);
	fftw_free(s->spec);
	fftw_free(s->blk);
	free(s->win);
	free(s->train);
	free(s);
}

static struct comp *
add_comp(rail_synth *s, enum kind k, int enveloped)
{
	struct comp *c;
	size_t j;

	if (s->started) {
		rail_fail("components must be added before generating");
		return NULL;
	}
	if ((c = rail_realloc(s->c, (s->nc + 1) * sizeof *c)) == NULL)
		return NULL;
	s->c = c;
	c = &s->c[s->nc];
	memset(c, 0, sizeof *c);
	if ((c->ch = rail_calloc(s->nch, sizeof *c->ch)) == NULL)
		return NULL;
	c->kind = k;
	c->enveloped = enveloped;
	for (j = 0; j < s->nch; j++) {
		/* A stream per (component, channel): adding a component never
		 * changes the noise of the others. */
		uint64_t x = s->seed ^ ((uint64_t)(s->nc + 1) *
		    0xd1342543de82ef95ULL) ^ ((uint64_t)(j + 1) *
		    0xaf251af3b0f025b5ULL);
		rail_rng_seed(&c->ch[j].rng, splitmix64(&x));
	}
	s->nc++;
	return c;
}

int
rail_synth_add_tone(rail_synth *s, double f, double amp, double phase)
{
	struct comp *c;

	if (!(f >= 0))
		return rail_fail("tone frequency %g Hz is negative", f);
	if (!(f < s->fs / 2))
		return rail_fail("tone frequency %g Hz is at or above the "
		    "Nyquist frequency %g Hz (half the sample rate)", f,
		    s->fs / 2);
	if (!isfinite(amp) || !isfinite(phase))
		return rail_fail("tone amplitude and phase must be finite");
	if ((c = add_comp(s, C_TONE, 1)) == NULL)
		return -1;
	c->p[0] = f;
	c->p[1] = amp;
	c->p[2] = phase;
	return 0;
}

/*
 * The band-pass H(z) = (1 - A(z)) / 2, with A the second-order all-pass
 * (beta - (1 + beta) cos(w0) z^-1 + z^-2) / (1 - (1 + beta) cos(w0) z^-1
 * + beta z^-2): |H| = 1 exactly at w0 = 2 pi f / fs, and |H|^2 = 1/2 at two
 * frequencies exactly B = f / q apart when beta = (1 - t) / (1 + t),
 * t = tan(pi B / fs).  Its noise power gain, sum h(n)^2, is (1 - beta) / 2
 * (the mean of |1 - A|^2 / 4 over the circle, A's impulse response at 0
 * being beta).
 */
void
rail_synth_resonator(double fs, double f, double q, double c[4])
{
	double t = tan(M_PI * (f / q) / fs);
	double beta = (1 - t) / (1 + t);

	c[0] = (1 - beta) / 2;
	c[1] = -(1 - beta) / 2;
	c[2] = -(1 + beta) * cos(2 * M_PI * f / fs);
	c[3] = beta;
}

int
rail_synth_add_resonance(rail_synth *s, double f, double q, double rms)
{
	struct comp *c;
	double co[4], beta, b, wu;

	if (!(f > 0))
		return rail_fail("resonance frequency %g Hz is not positive", f);
	if (!(f < s->fs / 2))
		return rail_fail("resonance frequency %g Hz is at or above the "
		    "Nyquist frequency %g Hz (half the sample rate)", f,
		    s->fs / 2);
	if (!(q >= 0.5) || !isfinite(q))
		return rail_fail("resonance Q %g is below 0.5", q);
	b = f / q;
	if (!(f + b / 2 < s->fs / 2) || !(f - b / 2 > 0))
		return rail_fail("resonance at %g Hz with Q %g does not fit "
		    "between 0 and %g Hz", f, q, s->fs / 2);
	if (!(rms >= 0) || !isfinite(rms))
		return rail_fail("resonance rms must be positive");
	if ((c = add_comp(s, C_RESONANCE, 1)) == NULL)
		return -1;
	rail_synth_resonator(s->fs, f, q, co);
	beta = co[3];
	c->p[0] = co[0];	/* b0; b1 = 0, b2 = -b0 */
	c->p[1] = co[2];
	c->p[2] = co[3];
	c->p[3] = rms / sqrt((1 - beta) / 2);
	/* The envelope of the impulse response falls as beta^(n/2); start
	 * early enough that it has fallen by e^-20 at t = 0. */
	wu = ceil(40 / -log(beta));
	if (!(wu <= 1e8))	/* also beta = 1: no cast of an infinity */
		return rail_fail("resonance Q %g is too high for %g Hz", q, f);
	c->warmup = (long)wu;
	return 0;
}

static int
add_spectral(rail_synth *s, const double *S, int enveloped)
{
	struct comp *c;
	size_t L = RAIL_SYNTH_FFT_LEN, k;

	if ((c = add_comp(s, C_SPECTRAL, enveloped)) == NULL)
		return -1;
	if ((c->mag = rail_malloc((L / 2 + 1) * sizeof *c->mag)) == NULL)
		return -1;
	/* FFTW's inverse transform is unnormalised: bin magnitude
	 * sqrt(S fs L / 2) of the normalised DFT becomes sqrt(S fs / (2 L)). */
	for (k = 0; k <= L / 2; k++)
		c->mag[k] = (k == 0 || k == L / 2) ? 0 :
		    sqrt(S[k] * s->fs / (2.0 * (double)L));
	return 0;
}

int
rail_synth_add_noise(rail_synth *s, double rms, rail_noise_colour colour)
{
	struct comp *c;
	size_t L = RAIL_SYNTH_FFT_LEN, k;
	double *S, df = s->fs / (double)L, sum = 0, f;
	int r;

	if (!(rms >= 0) || !isfinite(rms))
		return rail_fail("noise rms must be positive");
	if (colour == RAIL_NOISE_WHITE) {
		if ((c = add_comp(s, C_WHITE, 0)) == NULL)
			return -1;
		c->p[0] = rms;
		return 0;
	}
	/* Pink 1/f, brown 1/f^2, flat below 1 Hz; scaled so that the sum of
	 * S df over the bins is rms^2. */
	if ((S = rail_calloc(L / 2 + 1, sizeof *S)) == NULL)
		return -1;
	for (k = 1; k < L / 2; k++) {
		f = fmax((double)k * df, 1.0);
		S[k] = colour == RAIL_NOISE_PINK ? 1 / f : 1 / (f * f);
		sum += S[k] * df;
	}
	for (k = 1; k < L / 2; k++)
		S[k] *= rms * rms / sum;
	r = add_spectral(s, S, 0);
	free(S);
	return r;
}

int
rail_synth_add_psd(rail_synth *s, const double *f, const double *psd,
    size_t n)
{
	size_t L = RAIL_SYNTH_FFT_LEN, k, i = 0;
	double *S, fk, df = s->fs / (double)L;
	int r;

	if (n < 2)
		return rail_fail("a PSD table needs at least two rows");
	for (i = 0; i < n; i++) {
		if (!isfinite(f[i]) || !isfinite(psd[i]) || psd[i] < 0)
			return rail_fail("PSD table row %zu: frequency and PSD "
			    "must be finite, the PSD not negative", i + 1);
		if (i > 0 && !(f[i] > f[i - 1]))
			return rail_fail("PSD table row %zu: frequencies must "
			    "increase", i + 1);
	}
	if ((S = rail_calloc(L / 2 + 1, sizeof *S)) == NULL)
		return -1;
	for (k = 1, i = 0; k < L / 2; k++) {
		fk = (double)k * df;
		if (fk < f[0] || fk > f[n - 1])
			continue;
		while (i + 2 < n && f[i + 1] < fk)
			i++;
		S[k] = psd[i] + (psd[i + 1] - psd[i]) * (fk - f[i]) /
		    (f[i + 1] - f[i]);
	}
	r = add_spectral(s, S, 1);
	free(S);
	return r;
}

int
rail_synth_add_hum(rail_synth *s, double amp, double f0, int n)
{
	struct comp *c;

	if (!(f0 > 0))
		return rail_fail("hum frequency %g Hz is not positive", f0);
	if (!(f0 < s->fs / 2))
		return rail_fail("hum frequency %g Hz is at or above the "
		    "Nyquist frequency %g Hz (half the sample rate)", f0,
		    s->fs / 2);
	if (n < 1 || n > 1000 || !isfinite(amp))
		return rail_fail("hum: 1 to 1000 harmonics of a finite amplitude");
	if ((c = add_comp(s, C_HUM, 0)) == NULL)
		return -1;
	c->p[0] = amp;
	c->p[1] = f0;
	c->p[2] = n;
	return 0;
}

int
rail_synth_add_dc(rail_synth *s, double dc)
{
	struct comp *c;

	if (!isfinite(dc))
		return rail_fail("DC offset must be finite");
	if ((c = add_comp(s, C_DC, 0)) == NULL)
		return -1;
	c->p[0] = dc;
	return 0;
}

int
rail_synth_set_passage(rail_synth *s, double t0, double t1, double ramp)
{
	if (!isfinite(t0) || !isfinite(t1) || !(t1 > t0))
		return rail_fail("passage: T0 must come before T1");
	if (!(ramp >= 0) || !isfinite(ramp))
		return rail_fail("passage ramp must not be negative");
	s->passage = 1;
	s->t0 = t0;
	s->t1 = t1;
	s->ramp = fmin(ramp, (t1 - t0) / 2);
	return 0;
}

int
rail_synth_set_clip(rail_synth *s, double level)
{
	if (!(level > 0) || !isfinite(level))
		return rail_fail("clip level must be positive");
	s->clip = level;
	return 0;
}

double
rail_synth_envelope(const rail_synth *s, double t)
{
	double r = s->ramp;

	if (!s->passage)
		return 1;
	if (t <= s->t0 || t >= s->t1)
		return 0;
	if (r > 0 && t < s->t0 + r)
		return 0.5 * (1 - cos(M_PI * (t - s->t0) / r));
	if (r > 0 && t > s->t1 - r)
		return 0.5 * (1 - cos(M_PI * (s->t1 - t) / r));
	return 1;
}

/* Add the next windowed random-phase block to acc[0..L). */
static void
spectral_block(rail_synth *s, const struct comp *c, struct chan_state *cs)
{
	size_t L = RAIL_SYNTH_FFT_LEN, k;
	double ph;

	for (k = 0; k <= L / 2; k++) {
		ph = 2 * M_PI * rail_rng_uniform(&cs->rng);
		s->spec[k][0] = c->mag[k] * cos(ph);
		s->spec[k][1] = c->mag[k] * sin(ph);
	}
	s->spec[0][1] = 0;
	s->spec[L / 2][1] = 0;
	fftw_execute(s->plan);
	for (k = 0; k < L; k++)
		cs->acc[k] += s->win[k] * s->blk[k];
}

static void
spectral_shift(struct chan_state *cs)
{
	size_t H = RAIL_SYNTH_FFT_LEN / 2;

	memcpy(cs->acc, cs->acc + H, H * sizeof *cs->acc);
	memset(cs->acc + H, 0, H * sizeof *cs->acc);
	cs->pos = 0;
}

static int
start(rail_synth *s)
{
	size_t L = RAIL_SYNTH_FFT_LEN, i, j, k;
	int spectral = 0;
	struct comp *c;
	double x, y;
	long n;

	for (i = 0; i < s->nc; i++)
		if (s->c[i].kind == C_SPECTRAL)
			spectral = 1;
	if (spectral) {
		s->spec = fftw_malloc((L / 2 + 1) * sizeof *s->spec);
		s->blk = fftw_malloc(L * sizeof *s->blk);
		s->win = rail_malloc(L * sizeof *s->win);
		if (s->spec == NULL || s->blk == NULL || s->win == NULL)
			return rail_fail("out of memory");
		s->plan = fftw_plan_dft_c2r_1d((int)L, s->spec, s->blk,
		    FFTW_ESTIMATE);
		if (s->plan == NULL)
			return rail_fail("cannot plan the FFT");
		for (k = 0; k < L; k++)
			s->win[k] = sin(M_PI * (double)k / (double)L);
	}
	for (i = 0; i < s->nc; i++) {
		c = &s->c[i];
		for (j = 0; j < s->nch; j++) {
			struct chan_state *cs = &c->ch[j];

			if (c->kind == C_SPECTRAL) {
				if ((cs->acc = rail_calloc(L, sizeof *cs->acc))
				    == NULL)
					return -1;
				/* The first block starts at -L/2 so that
				 * every t >= 0 is covered by two blocks. */
				spectral_block(s, c, cs);
				spectral_shift(cs);
				spectral_block(s, c, cs);
			} else if (c->kind == C_RESONANCE) {
				for (n = 0; n < c->warmup; n++) {
					x = c->p[3] * rail_rng_normal(&cs->rng);
					y = c->p[0] * x + cs->z1;
					cs->z1 = -c->p[1] * y + cs->z2;
					cs->z2 = -c->p[0] * x - c->p[2] * y;
				}
			}
		}
	}
	s->started = 1;
	return 0;
}

int
rail_synth_generate(rail_synth *s, double *buf, size_t nframes)
{
	size_t H = RAIL_SYNTH_FFT_LEN / 2, i, j, m, nch = s->nch;
	double fs = s->fs, x, y, *tr;
	unsigned long long n;
	struct comp *c;
	int k;

	if (!s->started && start(s) < 0)
		return -1;
	if (nframes > s->trainsz) {
		free(s->train);
		if ((s->train = rail_malloc(nframes * nch * sizeof *s->train))
		    == NULL) {
			s->trainsz = 0;
			return -1;
		}
		s->trainsz = nframes;
	}
	tr = s->train;
	memset(buf, 0, nframes * nch * sizeof *buf);
	memset(tr, 0, nframes * nch * sizeof *tr);
	for (i = 0; i < s->nc; i++) {
		c = &s->c[i];
		double *out = c->enveloped ? tr : buf;

		for (j = 0; j < nch; j++) {
			struct chan_state *cs = &c->ch[j];

			for (m = 0; m < nframes; m++) {
				n = s->n + m;
				switch (c->kind) {
				case C_TONE:
					/* Reduce the phase in cycles first so
					 * that long signals keep their
					 * precision. */
					x = fmod(c->p[0] / fs * (double)n, 1.0);
					x = c->p[1] * sin(2 * M_PI * x + c->p[2]);
					break;
				case C_RESONANCE:
					x = c->p[3] * rail_rng_normal(&cs->rng);
					y = c->p[0] * x + cs->z1;
					cs->z1 = -c->p[1] * y + cs->z2;
					cs->z2 = -c->p[0] * x - c->p[2] * y;
					x = y;
					break;
				case C_WHITE:
					x = c->p[0] * rail_rng_normal(&cs->rng);
					break;
				case C_HUM:
					x = 0;
					for (k = 1; k <= (int)c->p[2]; k++) {
						double f = k * c->p[1];

						if (f >= fs / 2)
							break;
						y = fmod(f / fs * (double)n, 1.0);
						x += c->p[0] / k *
						    sin(2 * M_PI * y);
					}
					break;
				case C_DC:
					x = c->p[0];
					break;
				case C_SPECTRAL:
				default:
					if (cs->pos == H) {
						spectral_shift(cs);
						spectral_block(s, c, cs);
					}
					x = cs->acc[cs->pos++];
					break;
				}
				out[m * nch + j] += x;
			}
		}
	}
	for (m = 0; m < nframes; m++) {
		double e = rail_synth_envelope(s, (double)(s->n + m) / fs);

		for (j = 0; j < nch; j++) {
			x = buf[m * nch + j] + e * tr[m * nch + j];
			if (s->clip > 0)
				x = fmax(-s->clip, fmin(s->clip, x));
			buf[m * nch + j] = x;
		}
	}
	s->n += nframes;
	return 0;
}

/* Writers. */
struct rail_writer {
	char *path;
	rail_out_format fmt;
	double fs, full_scale;
	int check;		/* refuse samples beyond full_scale */
	int is_float;		/* 32-bit float samples */
	size_t nch;
	SNDFILE *sf;
	FILE *f;
	double *tmp;
	size_t tmpsz;
	unsigned long long n;
};

rail_writer *
rail_writer_open(const char *path, rail_out_format fmt, rail_out_encoding enc,
    double fs, size_t channels, double full_scale, const char *comment)
{
	rail_writer *w;
	SF_INFO info;
	size_t j;
	int existed;

	if (enc != RAIL_OUT_FLOAT && fmt != RAIL_OUT_CSV && !(full_scale > 0)) {
		rail_fail("PCM output needs the physical value of full scale");
		return NULL;
	}
	if (fmt == RAIL_OUT_FLAC && enc == RAIL_OUT_FLOAT) {
		rail_fail("FLAC has no floating-point samples");
		return NULL;
	}
	if (fmt != RAIL_OUT_CSV && strcmp(path, "-") == 0) {
		rail_fail("sound files cannot be written to standard output; "
		    "write CSV or name a file");
		return NULL;
	}
	if ((w = rail_calloc(1, sizeof *w)) == NULL)
		return NULL;
	if ((w->path = rail_strdup(path)) == NULL) {
		free(w);
		return NULL;
	}
	w->fmt = fmt;
	w->fs = fs;
	w->nch = channels;
	w->full_scale = full_scale;
	w->check = full_scale > 0;
	w->is_float = fmt != RAIL_OUT_CSV && enc == RAIL_OUT_FLOAT;
	if (fmt == RAIL_OUT_CSV) {
		w->f = strcmp(path, "-") == 0 ? stdout : fopen(path, "w");
		if (w->f == NULL) {
			rail_fail("%s", strerror(errno));
			goto fail;
		}
		fputs("t", w->f);
		if (channels == 1)
			fputs(",accel", w->f);
		else
			for (j = 0; j < channels; j++)
				fprintf(w->f, ",accel%zu", j + 1);
		fputc('\n', w->f);
		return w;
	}
	memset(&info, 0, sizeof info);
	if (!(fs >= 1 && fs <= INT_MAX)) {
		rail_fail("sample rate %g Hz: sound files hold 1 Hz to %d Hz",
		    fs, INT_MAX);
		goto fail;
	}
	info.samplerate = (int)lrint(fs);
	if (fabs(info.samplerate - fs) > 1e-9 * fs || info.samplerate < 1) {
		rail_fail("sound files need a whole number of samples per "
		    "second (%g Hz)", fs);
		goto fail;
	}
	info.channels = (int)channels;
	info.format = (fmt == RAIL_OUT_FLAC ? SF_FORMAT_FLAC : SF_FORMAT_WAV) |
	    (enc == RAIL_OUT_PCM16 ? SF_FORMAT_PCM_16 :
	    enc == RAIL_OUT_PCM24 ? SF_FORMAT_PCM_24 : SF_FORMAT_FLOAT);
	if (rail_sndfile_load() < 0)
		goto fail;
	if (!sf_format_check(&info)) {
		rail_fail("libsndfile cannot write this format");
		goto fail;
	}
	existed = access(path, F_OK) == 0;
	if ((w->sf = sf_open(path, SFM_WRITE, &info)) == NULL) {
		rail_fail("%s", sf_strerror(NULL));
		/* libsndfile may create the file before it refuses it. */
		if (!existed)
			remove(path);
		goto fail;
	}
	/* The PEAK chunk of float WAV carries the time of writing: without
	 * it the same options give the same file, byte for byte. */
	sf_command(w->sf, SFC_SET_ADD_PEAK_CHUNK, NULL, SF_FALSE);
	/* Values beyond full scale are refused before they get here; clipping
	 * instead of wrapping is a second line of defence. */
	sf_command(w->sf, SFC_SET_CLIPPING, NULL, SF_TRUE);
	sf_set_string(w->sf, SF_STR_SOFTWARE, "railsynth (railtools)");
	if (comment != NULL)
		sf_set_string(w->sf, SF_STR_COMMENT, comment);
	if (w->full_scale == 0)
		w->full_scale = 1;
	return w;
fail:
	free(w->path);
	free(w);
	return NULL;
}

int
rail_writer_write(rail_writer *w, const double *buf, size_t nframes)
{
	size_t m, j, nv = nframes * w->nch;
	double fsc = w->full_scale;

	/* A sum that overflowed, or a value float samples cannot hold, is
	 * refused rather than written as inf. */
	for (m = 0; m < nv; m++) {
		double t = (double)(w->n + m / w->nch) / w->fs;

		if (!isfinite(buf[m]))
			return rail_fail("the signal is not a finite number at "
			    "%.6g s (amplitudes too large)", t);
		if (w->check && !(fabs(buf[m]) <= fsc))
			return rail_fail("the signal reaches %.6g at %.6g s, "
			    "beyond the full scale %g", buf[m], t, fsc);
		if (w->is_float && !(fabs(buf[m] / (fsc > 0 ? fsc : 1)) <=
		    FLT_MAX))
			return rail_fail("the signal reaches %.6g at %.6g s, "
			    "beyond the range of 32-bit float samples", buf[m],
			    t);
	}
	if (w->fmt == RAIL_OUT_CSV) {
		for (m = 0; m < nframes; m++) {
			char num[RAIL_DTOA_SIZE];

			rail_dtoa(num, (double)(w->n + m) / w->fs);
			fputs(num, w->f);
			for (j = 0; j < w->nch; j++) {
				rail_dtoa(num, buf[m * w->nch + j]);
				fputc(',', w->f);
				fputs(num, w->f);
			}
			fputc('\n', w->f);
		}
		w->n += nframes;
		if (ferror(w->f))
			return rail_fail("%s", strerror(errno));
		return 0;
	}
	if (nv > w->tmpsz) {
		free(w->tmp);
		if ((w->tmp = rail_malloc(nv * sizeof *w->tmp)) == NULL) {
			w->tmpsz = 0;
			return -1;
		}
		w->tmpsz = nv;
	}
	for (m = 0; m < nv; m++)
		w->tmp[m] = buf[m] / w->full_scale;
	if (sf_writef_double(w->sf, w->tmp, (sf_count_t)nframes) !=
	    (sf_count_t)nframes)
		return rail_fail("%s", sf_strerror(w->sf));
	w->n += nframes;
	return 0;
}

int
rail_writer_close(rail_writer *w, int discard)
{
	int r = 0;

	if (w == NULL)
		return 0;
	if (w->sf != NULL && sf_close(w->sf) != 0 && !discard)
		r = rail_fail("%s", sf_strerror(NULL));
	if (w->f != NULL && w->f != stdout && fclose(w->f) != 0 && !discard)
		r = rail_fail("%s", strerror(errno));
	if (w->f == stdout && fflush(stdout) != 0 && !discard)
		r = rail_fail("%s", strerror(errno));
	if (discard && strcmp(w->path, "-") != 0)
		remove(w->path);
	free(w->tmp);
	free(w->path);
	free(w);
	return r;
}
