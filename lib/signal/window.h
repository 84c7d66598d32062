/*
 * Tapering windows, defined as scipy.signal.get_window defines them with
 * fftbins=True: the periodic ("DFT-even") form, i.e. the symmetric window
 * of length n + 1 with its last point dropped.
 */
#ifndef RAIL_WINDOW_H
#define RAIL_WINDOW_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Fill w[0..n-1] with the window named by spec: "hann", "hamming",
 * "blackman", "blackmanharris", "nuttall", "flattop", "boxcar", "bartlett",
 * "triang", "cosine", "bohman", "parzen", "barthann", "tukey:ALPHA" (ALPHA
 * defaults to 0.5), "kaiser:BETA", "gaussian:STD" (scipy's aliases such as
 * "hanning" or "rect" are accepted too).  0, or -1 with a message.
 */
int rail_window_fill(const char *spec, size_t n, double *w);
/* Check spec and write its canonical name ("hann", "tukey:0.25") into
 * canon (canonsz bytes); 0, or -1 with a message. */
int rail_window_canonical(const char *spec, char *canon, size_t canonsz);
/* The names known, for help texts: a static, space-separated list. */
const char *rail_window_names(void);
/* Modified Bessel function of the first kind, order 0. */
double rail_bessel_i0(double x);

#ifdef __cplusplus
}
#endif

#endif
