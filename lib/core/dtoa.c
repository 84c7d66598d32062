/*
 * The shortest decimal text that reads back to the same double.
 *
 * The digits are found by Schubfach (R. Giulietti, "The Schubfach way to
 * render doubles", 2020; revised 2021): of the decimals in the rounding
 * interval of v (the reals that round to v), take those with the fewest
 * digits, and of those the one closest to v (an even last digit on a tie).
 * In the paper's terms: v = c 2^q; k = floor(log10 2^q) (of (3/4) 2^q at
 * the binade's lower end, where the interval is asymmetric); with a 126-bit
 * g ~ 10^-k 2^(125 - floor(log2 10^-k)) (lib/core/dtoa_table.h, made by
 * lib/core/dtoa_table.py) the products g 4c, g (4c - 2 or 4c - 1) and g (4c + 2),
 * rounded to odd, are 4 v 10^-k and the interval's ends scaled alike, exact
 * enough that comparing them decides which of s 10^k, (s + 1) 10^k (and of
 * one digit less, s' 10^(k+1), (s' + 1) 10^(k+1)) lie in the interval
 * (sections 8 and 9 of the paper).  The decimal is then laid out as
 * rail-stream(5) says.  Written here from the paper.
 */
#include "stream.h"

#include <stdint.h>
#include <string.h>

#include "dtoa_table.h"

#define C_MIN	(1ULL << 52)
#define Q_MIN	(-1074)

static const char digits2[] =
	"0001020304050607080910111213141516171819"
	"2021222324252627282930313233343536373839"
	"4041424344454647484950515253545556575859"
	"6061626364656667686970717273747576777879"
	"8081828384858687888990919293949596979899";

/*
 * The paper's r_o'(g cp): floor(g cp / 2^127), its low bit set when bits
 * 64..126 of g cp are not all zero (bits below 64 do not count: g is
 * itself one more than a truncation, and the paper's bounds are for this
 * quantity).  g = hi 2^64 + lo < 2^126, cp < 2^61.
 */
static uint64_t
rop(uint64_t ghi, uint64_t glo, uint64_t cp)
{
#ifdef __SIZEOF_INT128__
	__extension__ typedef unsigned __int128 u128;
	u128 lo = (u128)glo * cp;
	u128 mid = (u128)ghi * cp + (uint64_t)(lo >> 64);
	uint64_t q = (uint64_t)(mid >> 63);
	uint64_t rest = (uint64_t)mid & ((1ULL << 63) - 1);

	return q | (rest != 0);
#else
	/* The same with 32-bit limbs: P = g cp in 6 limbs of 32 bits. */
	uint32_t a[4] = { (uint32_t)glo, (uint32_t)(glo >> 32), (uint32_t)ghi,
	    (uint32_t)(ghi >> 32) };
	uint32_t b[2] = { (uint32_t)cp, (uint32_t)(cp >> 32) };
	uint32_t p[6] = { 0 };
	uint64_t q, rest;

	for (int i = 0; i < 4; i++) {
		uint64_t carry = 0;

		for (int j = 0; j < 2; j++) {
			uint64_t t = (uint64_t)a[i] * b[j] + p[i + j] + carry;

			p[i + j] = (uint32_t)t;
			carry = t >> 32;
		}
		for (int j = i + 2; carry != 0 && j < 6; j++) {
			uint64_t t = (uint64_t)p[j] + carry;

			p[j] = (uint32_t)t;
			carry = t >> 32;
		}
	}
	/* Bits 127.. are the quotient: p[3] >> 31, p[4], p[5]. */
	q = ((uint64_t)p[5] << 33) | ((uint64_t)p[4] << 1) | (p[3] >> 31);
	rest = (p[3] & 0x7fffffffu) | p[2];
	return q | (rest != 0);
#endif
}

/* The decimal f 10^k nearest v = c 2^q among the shortest. */
static uint64_t
shortest(uint64_t c, int q, int *kout)
{
	int out = (int)(c & 1), k, h;
	uint64_t cb = c << 2, cbr = cb + 2, cbl, ghi, glo, vb, vbl, vbr, s, t;

	if (c != C_MIN || q == Q_MIN) {
		cbl = cb - 2;
		k = (q * DTOA_L10_MUL) >> DTOA_L10_SHIFT;
	} else {
		/* The binade's lower end: the gap below is half that above. */
		cbl = cb - 1;
		k = (q * DTOA_L10_MUL + DTOA_L10_34_ADD) >> DTOA_L10_SHIFT;
	}
	h = q + ((-k * DTOA_L2_MUL) >> DTOA_L2_SHIFT) + 2;
	ghi = dtoa_g[k - DTOA_K_MIN][0];
	glo = dtoa_g[k - DTOA_K_MIN][1];
	vb = rop(ghi, glo, cb << h);
	vbl = rop(ghi, glo, cbl << h);
	vbr = rop(ghi, glo, cbr << h);
	/* An even c's interval includes its ends (strtod rounds to even). */
	s = vb >> 2;
	/* s >= 10 where the paper has 100: it keeps two digits at least for
	 * Java; only subnormals have s < 10^15, and their interval is under
	 * 5 units of 10^k wide, so no more than one digit ever goes. */
	if (s >= 10) {
		/* One digit fewer: s' 10^(k+1) or (s' + 1) 10^(k+1). */
		uint64_t sp10 = s / 10 * 10, tp10 = sp10 + 10;
		int upin = vbl + (uint64_t)out <= sp10 << 2;
		int wpin = (tp10 << 2) + (uint64_t)out <= vbr;

		if (upin != wpin) {
			*kout = k;
			return upin ? sp10 : tp10;
		}
	}
	t = s + 1;
	{
		int uin = vbl + (uint64_t)out <= s << 2;
		int win = (t << 2) + (uint64_t)out <= vbr;

		*kout = k;
		if (uin != win)
			return uin ? s : t;
	}
	/* Both in the interval: the nearer, the even one on a tie. */
	if (vb < (s + t) << 1 || (vb == (s + t) << 1 && (s & 1) == 0))
		return s;
	return t;
}

/* 8 digits of x < 10^8 at p, leading zeros included. */
static inline void
put8(char *p, uint32_t x)
{
	uint32_t hi = x / 10000, lo = x % 10000;

	memcpy(p, digits2 + 2 * (hi / 100), 2);
	memcpy(p + 2, digits2 + 2 * (hi % 100), 2);
	memcpy(p + 4, digits2 + 2 * (lo / 100), 2);
	memcpy(p + 6, digits2 + 2 * (lo % 100), 2);
}

/*
 * f 10^k as the stream writes it: fixed notation when the decimal
 * exponent x of the first digit is -4 <= x < 16, else d.ddde+XX (two
 * exponent digits at least, as C's %e and Python's repr).
 */
static size_t
layout(char *buf, int neg, uint64_t f, int k)
{
	char d[48], *p = buf;
	const char *dig = d;
	uint64_t hi = f / 100000000;
	uint32_t lo = (uint32_t)(f % 100000000);
	int n = 17, x;

	/* f < 10^17 in 17 places, '0' after them; then the leading zeros go
	 * and the trailing ones into k.  The copies below have fixed sizes
	 * (moves, not calls) and may write scratch past the end, within
	 * RAIL_DTOA_SIZE: at most 34 bytes. */
	memset(d, '0', sizeof d);
	d[0] = (char)('0' + hi / 100000000);
	put8(d + 1, (uint32_t)(hi % 100000000));
	put8(d + 9, lo);
	if (f >= 10000000000000000ULL)
		;	/* 17 digits */
	else if (f >= 1000000000000000ULL) {
		dig++;
		n--;
	} else
		while (*dig == '0') {
			dig++;
			n--;
		}
	if (lo == 0) {
		/* Eight zeros at once (3.55 is 3550000000000000e-15): f >=
		 * 10^8 here, so a nonzero digit stays. */
		n -= 8;
		k += 8;
	}
	while (dig[n - 1] == '0') {
		n--;
		k++;
	}
	x = k + n - 1;
	*p = '-';
	p += neg;
	if (x < -4 || x >= 16) {
		p[0] = dig[0];
		p[1] = '.';
		memcpy(p + 2, dig + 1, 16);
		p += n > 1 ? n + 1 : 1;
		*p++ = 'e';
		*p++ = x < 0 ? '-' : '+';
		if (x < 0)
			x = -x;
		if (x >= 100) {
			*p++ = (char)('0' + x / 100);
			x %= 100;
		}
		memcpy(p, digits2 + 2 * x, 2);
		p += 2;
	} else if (x >= n - 1) {
		/* A whole number: its digits, then zeros (dig has them). */
		memcpy(p, dig, 16);
		p += x + 1;
	} else if (x >= 0) {
		memcpy(p, dig, 16);
		p[x + 1] = '.';
		memcpy(p + x + 2, dig + x + 1, 16);
		p += n + 1;
	} else {
		/* 0.ddd to 0.000ddd */
		memcpy(p, "0.000", 5);
		p += 1 - x;
		memcpy(p, dig, 17);
		p += n;
	}
	*p = '\0';
	return (size_t)(p - buf);
}

size_t
rail_dtoa(char *buf, double v)
{
	uint64_t bits, t, c;
	int be, neg, k;

	memcpy(&bits, &v, sizeof bits);
	neg = (int)(bits >> 63);
	be = (int)((bits >> 52) & 0x7ff);
	t = bits & (C_MIN - 1);
	if (be == 0x7ff) {
		/* The stream's spelling: every NaN is "nan". */
		if (t != 0) {
			memcpy(buf, "nan", 4);
			return 3;
		}
		memcpy(buf, neg ? "-inf" : "inf", neg ? 5 : 4);
		return neg ? 4 : 3;
	}
	if (be == 0) {
		if (t == 0) {
			memcpy(buf, neg ? "-0" : "0", neg ? 3 : 2);
			return neg ? 2 : 1;
		}
		/* Subnormal.  (Java's rule of two digits at least, for which
		 * the paper scales the two smallest by 10, is not ours.) */
		c = shortest(t, Q_MIN, &k);
		return layout(buf, neg, c, k);
	}
	c = t | C_MIN;
	/* Whole numbers below 2^53 (counts, indices) are their digits. */
	if (be >= 1023 && be < 1023 + 52) {
		int sh = 1075 - be;
		uint64_t f = c >> sh;

		if (f << sh == c) {
			if (f < 100) {
				/* Wheel numbers, orders, channels. */
				char *p = buf;

				*p = '-';
				p += neg;
				if (f >= 10)
					*p++ = (char)('0' + f / 10);
				*p++ = (char)('0' + f % 10);
				*p = '\0';
				return (size_t)(p - buf);
			}
			return layout(buf, neg, f, 0);
		}
	}
	c = shortest(c, be - 1075, &k);
	return layout(buf, neg, c, k);
}
