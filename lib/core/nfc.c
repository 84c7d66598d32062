/*
 * Canonical composition (utf8.h, rail_utf8_nfc): the composition step of
 * Unicode normalisation form C (UAX #15, Unicode section 3.11), with the
 * pairs and combining classes of lib/core/nfc_table.h and the Hangul formula.
 * So that a name written decomposed (macOS's file names, NFD) and the
 * same name composed (a log typed elsewhere) compare equal.
 */
#include <stdlib.h>
#include <string.h>

#include "rail.h"
#include "utf8.h"
#include "nfc_table.h"

/* Hangul (Unicode section 3.12). */
#define S_BASE 0xAC00UL
#define L_BASE 0x1100UL
#define V_BASE 0x1161UL
#define T_BASE 0x11A7UL
#define L_COUNT 19UL
#define V_COUNT 21UL
#define T_COUNT 28UL
#define N_COUNT (V_COUNT * T_COUNT)
#define S_COUNT (L_COUNT * N_COUNT)

static int
ccc(unsigned long c)
{
	size_t lo = 0, hi = sizeof nfc_ccc / sizeof nfc_ccc[0], mid;

	while (lo < hi) {
		mid = (lo + hi) / 2;
		if (c < nfc_ccc[mid][0])
			hi = mid;
		else if (c > nfc_ccc[mid][1])
			lo = mid + 1;
		else
			return (int)nfc_ccc[mid][2];
	}
	return 0;
}

/* The composite of a and b, or 0. */
static unsigned long
compose(unsigned long a, unsigned long b)
{
	size_t lo = 0, hi = sizeof nfc_pairs / sizeof nfc_pairs[0], mid;

	if (a >= L_BASE && a < L_BASE + L_COUNT && b >= V_BASE &&
	    b < V_BASE + V_COUNT)
		return S_BASE + ((a - L_BASE) * V_COUNT + (b - V_BASE)) *
		    T_COUNT;
	if (a >= S_BASE && a < S_BASE + S_COUNT && (a - S_BASE) % T_COUNT == 0
	    && b > T_BASE && b < T_BASE + T_COUNT)
		return a + (b - T_BASE);
	while (lo < hi) {
		mid = (lo + hi) / 2;
		if (a < nfc_pairs[mid][0] || (a == nfc_pairs[mid][0] &&
		    b < nfc_pairs[mid][1]))
			hi = mid;
		else if (a > nfc_pairs[mid][0] || b > nfc_pairs[mid][1])
			lo = mid + 1;
		else
			return nfc_pairs[mid][2];
	}
	return 0;
}

static size_t
put_cp(char *out, unsigned long c)
{
	unsigned char *o = (unsigned char *)out;

	if (c < 0x80) {
		o[0] = (unsigned char)c;
		return 1;
	}
	if (c < 0x800) {
		o[0] = (unsigned char)(0xc0 | c >> 6);
		o[1] = (unsigned char)(0x80 | (c & 0x3f));
		return 2;
	}
	if (c < 0x10000) {
		o[0] = (unsigned char)(0xe0 | c >> 12);
		o[1] = (unsigned char)(0x80 | (c >> 6 & 0x3f));
		o[2] = (unsigned char)(0x80 | (c & 0x3f));
		return 3;
	}
	o[0] = (unsigned char)(0xf0 | c >> 18);
	o[1] = (unsigned char)(0x80 | (c >> 12 & 0x3f));
	o[2] = (unsigned char)(0x80 | (c >> 6 & 0x3f));
	o[3] = (unsigned char)(0x80 | (c & 0x3f));
	return 4;
}

char *
rail_utf8_nfc(const char *s)
{
	size_t n = strlen(s), i, k, len, nc = 0, starter = 0;
	unsigned long *cp, c, comp;
	int last = -1, cc;
	char *out;

	/* Not UTF-8 throughout: compared byte for byte, as it is. */
	for (i = 0; i < n; i += k)
		if ((k = rail_utf8_seq((const unsigned char *)s + i,
		    n - i)) == 0)
			return rail_strdup(s);
	if ((cp = rail_malloc((n + 1) * sizeof *cp)) == NULL)
		return NULL;
	for (i = 0; i < n; i += len) {
		c = rail_utf8_cp(s + i, &len);
		cc = ccc(c);
		/* A mark composes with the last starter when nothing between
		 * blocks it: no starter, no mark of its class or higher. */
		if (nc > 0 && last >= 0 && (last < cc || (last == 0 &&
		    starter == nc - 1)) && (comp = compose(cp[starter], c))
		    != 0) {
			cp[starter] = comp;
			continue;
		}
		if (cc == 0) {
			starter = nc;
			last = 0;
		} else if (last >= 0)
			last = cc;
		cp[nc++] = c;
	}
	if ((out = rail_malloc(4 * nc + 1)) == NULL) {
		free(cp);
		return NULL;
	}
	for (i = k = 0; i < nc; i++)
		k += put_cp(out + k, cp[i]);
	out[k] = '\0';
	free(cp);
	return out;
}
