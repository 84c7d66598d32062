/*
 * Text measured as a reader sees it: in code points of UTF-8, never cut
 * inside a character.  Not installed.
 */
#ifndef RAIL_UTF8_H
#define RAIL_UTF8_H

#include <stddef.h>

/*
 * The length of the UTF-8 sequence that begins at s (n bytes there), or 0
 * when it is not one: overlong forms, surrogates and values above U+10FFFF
 * are not UTF-8 either.
 */
size_t rail_utf8_seq(const unsigned char *s, size_t n);

/* The number of code points of s (a byte that does not continue a
 * sequence starts one). */
size_t rail_utf8_len(const char *s);

/* The bytes of the first ncp code points of s (all of s when shorter). */
size_t rail_utf8_prefix(const char *s, size_t ncp);

/*
 * s in at most maxcp code points: s itself when it fits, else its start
 * and its end with ell (one code point, e.g. "\u2026" or "~") between
 * them, so that names differing only inside stay apart when they differ
 * at their ends.  out: size bytes, always terminated.  1 when shortened.
 */
int rail_utf8_abbrev(char *out, size_t size, const char *s, size_t maxcp,
    const char *ell);

/* The code point of the k bytes at s, a sequence rail_utf8_seq found
 * (k 0 or 1: the byte itself). */
unsigned long rail_utf8_value(const unsigned char *s, size_t k);

/*
 * The code point that begins at s and its bytes in *len (a byte that is
 * not UTF-8: itself, one byte).
 */
unsigned long rail_utf8_cp(const char *s, size_t *len);

/*
 * Terminal columns of code point c: 2 for East Asian Wide and Fullwidth
 * characters (Unicode UAX #11: the Hangul, CJK, kana and fullwidth forms
 * blocks, the wide emoji), 0 for combining marks and zero-width
 * characters, else 1.
 */
int rail_cp_columns(unsigned long c);

/*
 * Whether code point c is one that changes how the text around it is
 * shown without being seen itself: the C1 controls (U+0080..U+009F, which
 * terminals obey as control sequences: U+009B is CSI), the bidirectional
 * formatting characters (Unicode's Bidi_Control property, UAX #9: U+061C,
 * U+200E, U+200F, U+202A..U+202E, U+2066..U+2069, which reorder the text
 * that follows them) and the line and paragraph separators U+2028,
 * U+2029.  The joiners U+200C, U+200D stay: scripts and emoji need them.
 */
int rail_cp_unsafe(unsigned long c);

/* The terminal columns of s. */
size_t rail_utf8_columns(const char *s);

/* The bytes of the longest start of s in at most cols columns, whole
 * characters only. */
size_t rail_utf8_columns_prefix(const char *s, size_t cols);

/*
 * s with its characters canonically composed, allocated (NULL with a
 * message): the composition of Unicode normalisation form C (lib/core/nfc.c,
 * tables from lib/core/nfc_table.py), so that "Bru\xcc\x88cke" (u and a
 * combining diaeresis, as macOS writes file names) becomes "Br\xc3\xbccke"
 * as typed.  Marks are composed in the order given, which is canonical in
 * decomposed (NFD) text; s itself, copied, when it is not UTF-8.
 */
char *rail_utf8_nfc(const char *s);

/*
 * Whether the n bytes at b begin UTF-16 text: a byte order mark (FF FE,
 * little-endian, as Excel's "Unicode Text" writes; FE FF, big-endian)
 * followed by code units that are no controls but tab, CR, LF and FF,
 * half of them or more below U+0100 (so that an MPEG Layer I frame,
 * which may begin FF FE too, is not taken for text).  1 little-endian,
 * 2 big-endian, 0 not.
 */
int rail_utf16_bom(const unsigned char *b, size_t n);

/* What the readers say of UTF-16 text, which they do not decode. */
#define RAIL_UTF16_MSG \
	"UTF-16 text: convert it to UTF-8 (iconv -f UTF-16 -t UTF-8)"

#endif
