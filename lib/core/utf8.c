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

unsigned long
rail_utf8_value(const unsigned char *s, size_t k)
{
	unsigned long v;
	size_t i;

	if (k <= 1)
		return s[0];
	v = s[0] & (k == 2 ? 0x1f : k == 3 ? 0x0f : 0x07);
	for (i = 1; i < k; i++)
		v = v << 6 | (s[i] & 0x3f);
	return v;
}

unsigned long
rail_utf8_cp(const char *s, size_t *len)
{
	const unsigned char *p = (const unsigned char *)s;
	size_t k = rail_utf8_seq(p, strnlen(s, 4));

	*len = k <= 1 ? 1 : k;
	return rail_utf8_value(p, k);
}

/* East Asian Wide (W) and Fullwidth (F) ranges of UAX #11, by block. */
static const unsigned long wide[][2] = {
	{ 0x1100, 0x115f },	/* Hangul Jamo initials */
	{ 0x231a, 0x231b }, { 0x2329, 0x232a }, { 0x23e9, 0x23ec },
	{ 0x23f0, 0x23f0 }, { 0x23f3, 0x23f3 }, { 0x25fd, 0x25fe },
	{ 0x2614, 0x2615 }, { 0x2648, 0x2653 }, { 0x267f, 0x267f },
	{ 0x2693, 0x2693 }, { 0x26a1, 0x26a1 }, { 0x26aa, 0x26ab },
	{ 0x26bd, 0x26be }, { 0x26c4, 0x26c5 }, { 0x26ce, 0x26ce },
	{ 0x26d4, 0x26d4 }, { 0x26ea, 0x26ea }, { 0x26f2, 0x26f3 },
	{ 0x26f5, 0x26f5 }, { 0x26fa, 0x26fa }, { 0x26fd, 0x26fd },
	{ 0x2705, 0x2705 }, { 0x270a, 0x270b }, { 0x2728, 0x2728 },
	{ 0x274c, 0x274c }, { 0x274e, 0x274e }, { 0x2753, 0x2755 },
	{ 0x2757, 0x2757 }, { 0x2795, 0x2797 }, { 0x27b0, 0x27b0 },
	{ 0x27bf, 0x27bf }, { 0x2b1b, 0x2b1c }, { 0x2b50, 0x2b50 },
	{ 0x2b55, 0x2b55 },
	{ 0x2e80, 0x303e },	/* CJK radicals .. CJK symbols */
	{ 0x3041, 0x33ff },	/* kana, Bopomofo, compatibility */
	{ 0x3400, 0x4dbf },	/* CJK extension A */
	{ 0x4e00, 0x9fff },	/* CJK unified ideographs */
	{ 0xa000, 0xa4cf },	/* Yi */
	{ 0xa960, 0xa97f },	/* Hangul Jamo extended A */
	{ 0xac00, 0xd7a3 },	/* Hangul syllables */
	{ 0xf900, 0xfaff },	/* CJK compatibility ideographs */
	{ 0xfe10, 0xfe19 }, { 0xfe30, 0xfe6f },	/* vertical, small forms */
	{ 0xff00, 0xff60 }, { 0xffe0, 0xffe6 },	/* fullwidth forms */
	{ 0x16fe0, 0x18cff },	/* Tangut, Khitan */
	{ 0x1b000, 0x1b2ff },	/* kana supplement, Nushu */
	{ 0x1f004, 0x1f004 }, { 0x1f0cf, 0x1f0cf }, { 0x1f18e, 0x1f18e },
	{ 0x1f191, 0x1f19a }, { 0x1f200, 0x1f251 },
	{ 0x1f300, 0x1f64f },	/* pictographs, emoticons (most wide) */
	{ 0x1f680, 0x1f6ff }, { 0x1f900, 0x1f9ff }, { 0x1fa70, 0x1faff },
	{ 0x20000, 0x2fffd }, { 0x30000, 0x3fffd },	/* CJK ext. B .. */
};

int
rail_cp_columns(unsigned long c)
{
	size_t lo = 0, hi = sizeof wide / sizeof wide[0];

	if ((c >= 0x300 && c <= 0x36f) || (c >= 0x200b && c <= 0x200f) ||
	    (c >= 0x1ab0 && c <= 0x1aff) || (c >= 0x1dc0 && c <= 0x1dff) ||
	    (c >= 0x20d0 && c <= 0x20ff) || (c >= 0xfe00 && c <= 0xfe0f) ||
	    (c >= 0xfe20 && c <= 0xfe2f) || c == 0xfeff)
		return 0;
	while (lo < hi) {
		size_t m = (lo + hi) / 2;

		if (c < wide[m][0])
			hi = m;
		else if (c > wide[m][1])
			lo = m + 1;
		else
			return 2;
	}
	return 1;
}

int
rail_cp_unsafe(unsigned long c)
{
	return (c >= 0x80 && c <= 0x9f) || c == 0x61c || c == 0x200e ||
	    c == 0x200f || (c >= 0x2028 && c <= 0x2029) ||
	    (c >= 0x202a && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069);
}

size_t
rail_utf8_columns(const char *s)
{
	size_t n = 0, k;

	for (; *s != '\0'; s += k)
		n += (size_t)rail_cp_columns(rail_utf8_cp(s, &k));
	return n;
}

size_t
rail_utf8_columns_prefix(const char *s, size_t cols)
{
	size_t i = 0, n = 0, k;
	int w;

	while (s[i] != '\0') {
		w = rail_cp_columns(rail_utf8_cp(s + i, &k));
		if (n + (size_t)w > cols)
			break;
		n += (size_t)w;
		i += k;
	}
	return i;
}

int
rail_utf16_bom(const unsigned char *b, size_t n)
{
	int le;
	size_t i, low = 0, units = 0;
	unsigned c;

	if (n < 2 || !((b[0] == 0xff && b[1] == 0xfe) || (b[0] == 0xfe &&
	    b[1] == 0xff)))
		return 0;
	le = b[0] == 0xff;
	for (i = 2; i + 1 < n; i += 2, units++) {
		c = le ? (unsigned)b[i] | (unsigned)b[i + 1] << 8 :
		    (unsigned)b[i] << 8 | b[i + 1];
		if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' &&
		    c != '\f')
			return 0;
		low += c < 0x100;
	}
	if (2 * low < units)
		return 0;
	return le ? 1 : 2;
}
