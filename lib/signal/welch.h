/*
 * Welch's averaged periodogram with the semantics of scipy.signal.welch
 * (one-sided, real input): segments of nperseg samples every
 * nperseg - noverlap samples, each detrended, windowed, zero-padded to nfft
 * and transformed; the trailing partial segment is dropped.  The
 * accumulator is fed block by block and keeps O(nfft) memory (median
 * averaging keeps one value per segment and bin, as it must); its memory
 * follows the input until the first segment is complete (a window given
 * by name, the transform and its buffers are made then), so that a
 * segment longer than the input costs only the input.
 */
#ifndef RAIL_WELCH_H
#define RAIL_WELCH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* (The tags stay, for code that says "enum rail_detrend".) */
typedef enum rail_detrend {
	RAIL_DETREND_NONE,
	RAIL_DETREND_CONSTANT,
	RAIL_DETREND_LINEAR
} rail_detrend;
typedef enum rail_scaling {
	RAIL_SCALING_DENSITY,
	RAIL_SCALING_SPECTRUM
} rail_scaling;
typedef enum rail_average {
	RAIL_AVERAGE_MEAN,
	RAIL_AVERAGE_MEDIAN
} rail_average;
/* Their names, as scipy and the stream spell them, indexed by the enum
 * ("none", "constant", "linear"; "density", "spectrum"; "mean", "median"),
 * with their count in *n (n may be NULL): one list for the options and the
 * blocks' metadata. */
const char *const *rail_detrend_names(size_t *n);
const char *const *rail_scaling_names(size_t *n);
const char *const *rail_average_names(size_t *n);

typedef struct {
	size_t nperseg;		/* > 0 */
	size_t noverlap;	/* < nperseg */
	size_t nfft;		/* >= nperseg */
	const double *window;	/* nperseg values (copied), or NULL: */
	const char *window_name;	/* filled by rail_window_fill (copied) */
	rail_detrend detrend;
	rail_scaling scaling;
	rail_average average;
	unsigned fftw_flags;	/* 0: FFTW_ESTIMATE */
} rail_welch_opts;

/* scipy.signal.welch's defaults where there is one (constant detrend,
 * density, mean); nperseg and window are the caller's to set. */
void rail_welch_opts_init(rail_welch_opts *o);

typedef struct rail_welch rail_welch;

rail_welch *rail_welch_new(const rail_welch_opts *o);
void rail_welch_free(rail_welch *w);
/* Feed n more samples; 0, or -1 with a message (out of memory). */
int rail_welch_feed(rail_welch *w, const double *x, size_t n);
/*
 * Feeding without a copy: rail_welch_space returns room for want samples
 * inside the accumulator's own buffer (NULL with a message when out of
 * memory); write n <= want samples there and call rail_welch_commit(w, n),
 * which transforms every segment completed.  The pointer is good until
 * the commit.  Same results as rail_welch_feed of the same samples.
 */
double *rail_welch_space(rail_welch *w, size_t want);
int rail_welch_commit(rail_welch *w, size_t n);
size_t rail_welch_nsegments(const rail_welch *w);
/* Number of one-sided bins: nfft / 2 + 1. */
size_t rail_welch_nbins(const rail_welch *w);
/*
 * The estimate at sample rate fs: freq[] (Hz) and psd[] of nbins values.
 * -1 with a message when no whole segment was fed.  May be called once.
 */
int rail_welch_result(rail_welch *w, double fs, double *freq, double *psd);
/* Equivalent noise bandwidth fs * sum(w^2) / sum(w)^2, in Hz. */
double rail_welch_enbw(const rail_welch *w, double fs);
/*
 * Equivalent degrees of freedom of the estimate (Percival and Walden 1993,
 * Eq. 292b, for overlapped windowed segments; times (ln 2)^2 for the
 * median), for the segments fed so far.
 */
double rail_welch_dof(const rail_welch *w);
/*
 * Chi-square interval of probability p around psd[] (nbins values) with
 * rail_welch_dof() degrees of freedom (half of them at the unpaired DC and
 * Nyquist bins): lo = nu psd / q(1 - a/2), hi = nu psd / q(a/2).
 */
int rail_welch_interval(const rail_welch *w, double p, const double *psd,
    double *lo, double *hi);

/*
 * The magnitudes of samples whose spectrum doubles can carry: below the
 * first, squares come within 2^104 of the smallest normal double
 * (2^-1022) and the deep parts of the spectrum underflow; above the
 * second, squares summed over a segment of up to 2^30 samples and scaled
 * come within 2^58 of overflow (2^1024).
 */
#define RAIL_WELCH_MIN_AMPLITUDE 0x1p-460
#define RAIL_WELCH_MAX_AMPLITUDE 0x1p460

/*
 * Check an estimate (psd[] or its bounds, n values) of samples whose
 * largest magnitude is amplitude: -1 with a message when amplitude is
 * outside [RAIL_WELCH_MIN_AMPLITUDE, RAIL_WELCH_MAX_AMPLITUDE] (and not
 * 0), or a value is not finite or is subnormal; else 0.
 */
int rail_welch_check(const double *psd, size_t n, double amplitude);

/* The EDOF formula alone, for a window of nperseg points. */
double rail_welch_edof(const double *win, size_t nperseg, size_t noverlap,
    size_t nseg);
/* scipy's median bias: the median of n chi2(2)/2 periodograms over the mean. */
double rail_median_bias(size_t n);

/* Regularized lower incomplete gamma P(a, x). */
double rail_gamma_p(double a, double x);
/* Quantile of the chi-square distribution with nu > 0 degrees of freedom. */
double rail_chi2_quantile(double p, double nu);

#ifdef __cplusplus
}
#endif

#endif
