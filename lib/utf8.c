/* Text in code points of UTF-8 (utf8.h). */
#include <stdio.h>
#include <string.h>

#include "utf8.h"

#define CONT(c) (((unsigned char)(c) & 0xc0) == 0x80)

size_t
rail_utf8_seq(const unsigned char *s, size_t n)
{
	unsigned long v;
	size_t k, i;

	if (s[0] < 0x80)
		return 1;
	if (s[0] >= 0xc2 && s[0] <= 0xdf) {
		k = 2;
		v = s[0] & 0x1f;
	} else if (s[0] >= 0xe0 && s[0] <= 0xef) {
		k = 3;
		v = s[0] & 0x0f;
	} else if (s[0] >= 0xf0 && s[0] <= 0xf4) {
		k = 4;
		v = s[0] & 0x07;
	} else
		return 0;
	if (n < k)
		return 0;
	for (i = 1; i < k; i++) {
		if ((s[i] & 0xc0) != 0x80)
			return 0;
		v = v << 6 | (s[i] & 0x3f);
	}
	if ((k == 3 && v < 0x800) || (k == 4 && (v < 0x10000 ||
	    v > 0x10ffff)) || (v >= 0xd800 && v <= 0xdfff))
		return 0;
	return k;
}

size_t
rail_utf8_len(const char *s)
{
	size_t n = 0;

	for (; *s != '\0'; s++)
		n += !CONT(*s);
	return n;
}

size_t
rail_utf8_prefix(const char *s, size_t ncp)
{
	size_t i = 0;

	while (s[i] != '\0') {
		if (!CONT(s[i])) {
			if (ncp == 0)
				break;
			ncp--;
		}
		i++;
	}
	return i;
}

int
rail_utf8_abbrev(char *out, size_t size, const char *s, size_t maxcp,
    const char *ell)
{
	size_t n = rail_utf8_len(s), head, tail, hb, tb, eb = strlen(ell);
	const char *t;

	if (size == 0)
		return 0;
	if (n <= maxcp || maxcp < 3) {
		/* Fits (or no room to abbreviate): as much as the buffer
		 * holds, whole characters only. */
		hb = strlen(s);
		if (hb >= size)
			for (hb = size - 1; hb > 0 && CONT(s[hb]); hb--)
				;
		memcpy(out, s, hb);
		out[hb] = '\0';
		return hb < strlen(s);
	}
	/* The end carries what tells names apart (pass10/ch2 and
	 * pass10/ch3): it gets the larger half. */
	head = (maxcp - 1) / 2;
	tail = maxcp - 1 - head;
	hb = rail_utf8_prefix(s, head);
	t = s + rail_utf8_prefix(s, n - tail);
	tb = strlen(t);
	while (hb + eb + tb >= size && (hb > 0 || tb > 0)) {
		/* A small buffer: drop whole characters, from the start. */
		if (hb > 0)
			while (hb > 0 && CONT(s[--hb]))
				;
		else
			do
				t++, tb--;
			while (tb > 0 && CONT(*t));
	}
	if (hb + eb + tb >= size) {
		out[0] = '\0';
		return 1;
	}
	memcpy(out, s, hb);
	memcpy(out + hb, ell, eb);
	memcpy(out + hb + eb, t, tb + 1);
	return 1;
}
