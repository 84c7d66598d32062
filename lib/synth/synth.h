/*
 * Synthetic rail vibration signals (railsynth): tones, resonances, noise of
 * several colours, mains hum, DC, a pass-by envelope and noise shaped to a
 * tabulated PSD (such as the model's rail acceleration PSD), generated block
 * by block in constant memory and deterministically from a seed.  Values
 * are physical (SI); the writers turn them into sound files or CSV.
 */
#ifndef RAIL_SYNTH_H
#define RAIL_SYNTH_H

#include <stddef.h>
#include <stdint.h>

#include "rail.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rail_synth rail_synth;

typedef enum {
	RAIL_NOISE_WHITE,
	RAIL_NOISE_PINK,	/* PSD proportional to 1/f above 1 Hz */
	RAIL_NOISE_BROWN	/* PSD proportional to 1/f^2 above 1 Hz */
} rail_noise_colour;

/* Length of the blocks of the spectral (FFT) synthesis, in samples. */
#define RAIL_SYNTH_FFT_LEN 32768

/* fs in Hz; channels >= 1; every random component draws from its own
 * stream, derived from seed, the component's index and the channel. */
rail_synth *rail_synth_new(double fs, size_t channels, uint64_t seed);
void rail_synth_free(rail_synth *s);

/*
 * Components.  Tones, resonances and PSD-shaped noise are the train's
 * vibration and follow the pass-by envelope; noise, hum and DC are the
 * background and do not.  Components must be added before the first
 * rail_synth_generate().
 */
/* amp * sin(2 pi f t + phase), t = n / fs. */
int rail_synth_add_tone(rail_synth *s, double f, double amp, double phase);
/* White noise through the digital band-pass resonator of synth.c (peak
 * gain 1 at f, -3 dB bandwidth f / q), scaled so that the output has the
 * given rms. */
int rail_synth_add_resonance(rail_synth *s, double f, double q, double rms);
int rail_synth_add_noise(rail_synth *s, double rms, rail_noise_colour c);
/* Harmonics k = 1..n of f0, amplitude amp / k each. */
int rail_synth_add_hum(rail_synth *s, double amp, double f0, int n);
int rail_synth_add_dc(rail_synth *s, double dc);
/* Noise whose one-sided PSD (unit^2 / Hz) follows the table (f ascending,
 * interpolated linearly, zero outside it and at DC). */
int rail_synth_add_psd(rail_synth *s, const double *f, const double *psd,
    size_t n);
/* Pass-by: 0 before t0 and after t1, 1 between t0 + ramp and t1 - ramp,
 * raised-cosine ramps (ramp is shortened to (t1 - t0) / 2 if longer). */
int rail_synth_set_passage(rail_synth *s, double t0, double t1, double ramp);
/* Limit every sample to [-level, level] (level > 0). */
int rail_synth_set_clip(rail_synth *s, double level);

/* The next nframes frames, interleaved (nframes * channels values). */
int rail_synth_generate(rail_synth *s, double *buf, size_t nframes);

/* Output files. */
typedef enum {
	RAIL_OUT_WAV,
	RAIL_OUT_FLAC,
	RAIL_OUT_CSV
} rail_out_format;

typedef enum {
	RAIL_OUT_PCM16,
	RAIL_OUT_PCM24,
	RAIL_OUT_FLOAT
} rail_out_encoding;

typedef struct rail_writer rail_writer;

/*
 * Open path ("-" is stdout, CSV only).  Sound files hold value/full_scale
 * (PCM needs full_scale > 0; float uses 1 when full_scale is 0); CSV holds
 * the physical values, a header "t,accel" (or "t,accel1,accel2,...") and
 * rows of numbers in the stream's shortest exact form (rail_dtoa).
 * comment is stored in sound files when not NULL.
 */
rail_writer *rail_writer_open(const char *path, rail_out_format fmt,
    rail_out_encoding enc, double fs, size_t channels, double full_scale,
    const char *comment);
int rail_writer_write(rail_writer *w, const double *buf, size_t nframes);
/* Close; with discard, remove the file (after a failure). */
int rail_writer_close(rail_writer *w, int discard);

#ifdef __cplusplus
}
#endif

#endif
