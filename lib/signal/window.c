/*
 * Windows with the definitions of scipy.signal.windows, in their periodic
 * form: every formula below is evaluated on the symmetric grid of M = n + 1
 * points and the last point is not kept (get_window's fftbins=True).
 */
#include "window.h"
#include "stream.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rail.h"

enum wkind {
	W_COSINE_SUM, W_BOXCAR, W_BARTLETT, W_TRIANG, W_COSINE, W_BOHMAN,
	W_PARZEN, W_BARTHANN, W_TUKEY, W_KAISER, W_GAUSSIAN
};

struct wdef {
	const char *name;
	const char *aliases;	/* space-separated, each followed by a space */
	enum wkind kind;
	int param;		/* 0 none, 1 optional, 2 required */
	double defparam;
	const double *a;	/* cosine-sum coefficients */
	int na;
};

static const double a_hann[] = { 0.5, 0.5 };
static const double a_hamming[] = { 0.54, 0.46 };
static const double a_blackman[] = { 0.42, 0.50, 0.08 };
static const double a_bh[] = { 0.35875, 0.48829, 0.14128, 0.01168 };
static const double a_nuttall[] = { 0.3635819, 0.4891775, 0.1365995,
	0.0106411 };
static const double a_flattop[] = { 0.21557895, 0.41663158, 0.277263158,
	0.083578947, 0.006947368 };

static const struct wdef wdefs[] = {
	{ "hann", "han ", W_COSINE_SUM, 0, 0, a_hann, 2 },
	{ "hamming", "hamm ham ", W_COSINE_SUM, 0, 0, a_hamming, 2 },
	{ "blackman", "black blk ", W_COSINE_SUM, 0, 0, a_blackman, 3 },
	{ "blackmanharris", "blackharr bkh ", W_COSINE_SUM, 0, 0, a_bh, 4 },
	{ "nuttall", "nutl nut ", W_COSINE_SUM, 0, 0, a_nuttall, 4 },
	{ "flattop", "flat flt ", W_COSINE_SUM, 0, 0, a_flattop, 5 },
	{ "boxcar", "box ones rect rectangular ", W_BOXCAR, 0, 0, NULL, 0 },
	{ "bartlett", "bart brt ", W_BARTLETT, 0, 0, NULL, 0 },
	{ "triang", "triangle tri ", W_TRIANG, 0, 0, NULL, 0 },
	{ "cosine", "halfcosine ", W_COSINE, 0, 0, NULL, 0 },
	{ "bohman", "bman bmn ", W_BOHMAN, 0, 0, NULL, 0 },
	{ "parzen", "parz par ", W_PARZEN, 0, 0, NULL, 0 },
	{ "barthann", "brthan bth ", W_BARTHANN, 0, 0, NULL, 0 },
	{ "tukey", "tuk ", W_TUKEY, 1, 0.5, NULL, 0 },
	{ "kaiser", "ksr ", W_KAISER, 2, 0, NULL, 0 },
	{ "gaussian", "gauss gss ", W_GAUSSIAN, 2, 0, NULL, 0 },
};
#define NWDEFS (sizeof wdefs / sizeof wdefs[0])

const char *
rail_window_names(void)
{
	return "hann hamming blackman blackmanharris nuttall flattop boxcar "
	    "bartlett triang cosine bohman parzen barthann tukey:ALPHA "
	    "kaiser:BETA gaussian:STD";
}

/*
 * I0 by its power series sum ((x/2)^k / k!)^2: every term is positive, so
 * the sum keeps full relative precision for the betas windows use.
 */
double
rail_bessel_i0(double x)
{
	double q = x * x / 4, term = 1, sum = 1;
	int k;

	for (k = 1; k < 1000; k++) {
		term *= q / ((double)k * k);
		sum += term;
		if (term < sum * 1e-17)
			break;
	}
	return sum;
}

static const struct wdef *
lookup(const char *spec, double *param)
{
	char name[64], *end;
	const char *colon;
	size_t len, i, nl;
	const char *p;

	colon = strchr(spec, ':');
	len = colon ? (size_t)(colon - spec) : strlen(spec);
	if (len == 0 || len >= sizeof name) {
		rail_fail("unknown window '%s' (known: %s)", spec,
		    rail_window_names());
		return NULL;
	}
	for (i = 0; i < len; i++)
		name[i] = (char)tolower((unsigned char)spec[i]);
	name[len] = '\0';
	for (i = 0; i < NWDEFS; i++) {
		if (strcmp(name, wdefs[i].name) == 0)
			break;
		for (p = wdefs[i].aliases; *p != '\0'; p += nl + 1) {
			nl = strcspn(p, " ");
			if (nl == len && strncmp(p, name, len) == 0)
				goto found;
		}
	}
found:
	if (i == NWDEFS) {
		rail_fail("unknown window '%s' (known: %s)", spec,
		    rail_window_names());
		return NULL;
	}
	*param = wdefs[i].defparam;
	if (colon != NULL) {
		if (wdefs[i].param == 0) {
			rail_fail("window '%s' takes no parameter", wdefs[i].name);
			return NULL;
		}
		*param = strtod(colon + 1, &end);
		if (end == colon + 1 || *end != '\0' || !isfinite(*param)) {
			rail_fail("window '%s': bad parameter '%s'",
			    wdefs[i].name, colon + 1);
			return NULL;
		}
	} else if (wdefs[i].param == 2) {
		rail_fail("window '%s' needs a parameter (%s:VALUE)",
		    wdefs[i].name, wdefs[i].name);
		return NULL;
	}
	if (wdefs[i].kind == W_GAUSSIAN && !(*param > 0)) {
		rail_fail("window 'gaussian': STD must be positive");
		return NULL;
	}
	/* I0(BETA) overflows a double beyond about 713 (scipy's window is all
	 * nan there too); such a window is a spike anyway. */
	if (wdefs[i].kind == W_KAISER && !(fabs(*param) <= 700)) {
		rail_fail("window 'kaiser': |BETA| must be at most 700");
		return NULL;
	}
	return &wdefs[i];
}

int
rail_window_canonical(const char *spec, char *canon, size_t canonsz)
{
	const struct wdef *d;
	double param;
	char num[RAIL_DTOA_SIZE];
	int n;

	if ((d = lookup(spec, &param)) == NULL)
		return -1;
	if (d->param == 0)
		n = snprintf(canon, canonsz, "%s", d->name);
	else
		n = snprintf(canon, canonsz, "%s:%s", d->name,
		    rail_format_double(num, sizeof num, param));
	if (n < 0 || (size_t)n >= canonsz)
		return rail_fail("window name too long");
	return 0;
}

int
rail_window_fill(const char *spec, size_t n, double *w)
{
	const struct wdef *d;
	double param, M1, fac, x, half, q, alpha, i0b;
	size_t i, width;
	int k;

	if ((d = lookup(spec, &param)) == NULL)
		return -1;
	if (n == 0)
		return rail_fail("window length 0");
	if (n == 1) {
		w[0] = 1;
		return 0;
	}
	/* The symmetric grid has M = n + 1 points; M1 = M - 1 = n. */
	M1 = (double)n;
	switch (d->kind) {
	case W_TUKEY:
		if (param <= 0) {
			for (i = 0; i < n; i++)
				w[i] = 1;
			return 0;
		}
		if (param >= 1)
			return rail_window_fill("hann", n, w);
		alpha = param;
		width = (size_t)floor(alpha * M1 / 2.0);
		for (i = 0; i < n; i++) {
			if (i <= width)
				w[i] = 0.5 * (1 + cos(M_PI *
				    (-1 + 2.0 * (double)i / alpha / M1)));
			else if (i < n - width)	/* M - width - 1 = n - width */
				w[i] = 1;
			else
				w[i] = 0.5 * (1 + cos(M_PI * (-2.0 / alpha +
				    1 + 2.0 * (double)i / alpha / M1)));
		}
		return 0;
	default:
		break;
	}
	for (i = 0; i < n; i++) {
		x = (double)i;
		switch (d->kind) {
		case W_COSINE_SUM:
			/* linspace(-pi, pi, M) */
			fac = -M_PI + x * (2 * M_PI / M1);
			w[i] = 0;
			for (k = 0; k < d->na; k++)
				w[i] += d->a[k] * cos(k * fac);
			break;
		case W_BOXCAR:
			w[i] = 1;
			break;
		case W_BARTLETT:
			w[i] = x <= M1 / 2.0 ? 2.0 * x / M1 : 2.0 - 2.0 * x / M1;
			break;
		case W_TRIANG:
			/* M = n + 1 points: (2k-1)/M for even M, 2k/(M+1) odd. */
			if ((n + 1) % 2 == 0) {
				q = x < (double)(n + 1) / 2 ? x + 1 : M1 - x + 1;
				w[i] = (2 * q - 1.0) / (M1 + 1);
			} else {
				q = x <= M1 / 2 ? x + 1 : M1 - x + 1;
				w[i] = 2 * q / (M1 + 2.0);
			}
			break;
		case W_COSINE:
			w[i] = sin(M_PI / (M1 + 1) * (x + 0.5));
			break;
		case W_BOHMAN:
			if (i == 0) {
				w[i] = 0;
				break;
			}
			fac = fabs(-1 + x * (2.0 / M1));
			w[i] = (1 - fac) * cos(M_PI * fac) +
			    1.0 / M_PI * sin(M_PI * fac);
			break;
		case W_PARZEN:
			q = fabs(-M1 / 2.0 + x);
			half = (M1 + 1) / 2.0;
			if (q <= M1 / 4.0)
				w[i] = 1 - 6 * pow(q / half, 2.0) +
				    6 * pow(q / half, 3.0);
			else
				w[i] = 2 * pow(1 - q / half, 3.0);
			break;
		case W_BARTHANN:
			fac = fabs(x / M1 - 0.5);
			w[i] = 0.62 - 0.48 * fac + 0.38 * cos(2 * M_PI * fac);
			break;
		case W_KAISER:
			alpha = M1 / 2.0;
			i0b = rail_bessel_i0(param);
			q = (x - alpha) / alpha;
			w[i] = rail_bessel_i0(param * sqrt(1 - q * q)) / i0b;
			break;
		case W_GAUSSIAN:
			q = x - M1 / 2.0;
			w[i] = exp(-q * q / (2 * param * param));
			break;
		case W_TUKEY:
			break;
		}
	}
	return 0;
}
