/*
 * sha256.c: SHA-256 (FIPS 180-4), for the provenance of stored records.
 *
 * Every source a store records is hashed whole, so the hash runs at the
 * speed of the store.  Where the CPU has the SHA extensions (x86 SHA-NI:
 * sha256rnds2, sha256msg1, sha256msg2; Intel, "Intel SHA Extensions", Gulley
 * et al. 2013, describes their use) the blocks go through them, about nine
 * times faster than the portable compression function below, which stays
 * the reference and the fallback; both are tested against Python's hashlib
 * (tests/core/sha256_hashlib.py).
 */
#include "sha256.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "rail.h"
#include "sha256_private.h"

#if (defined(__x86_64__) || defined(__i386__)) && \
    (defined(__GNUC__) || defined(__clang__))
#define HAVE_SHANI 1
#include <cpuid.h>
#include <immintrin.h>
#endif

static const uint32_t K[64] = {
	0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1,
	0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3,
	0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
	0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
	0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
	0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
	0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
	0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
	0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
	0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
	0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2,
};

#define ROR(x, n) (((x) >> (n)) | ((x) << (32 - (n))))

static void
block(uint32_t *hs, const unsigned char *p)
{
	uint32_t w[64], a, b, d, e, f, g, h, cc, t1, t2;
	int i;

	for (i = 0; i < 16; i++)
		w[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 |
		    (uint32_t)p[4 * i + 2] << 8 | p[4 * i + 3];
	for (i = 16; i < 64; i++) {
		uint32_t s0 = ROR(w[i - 15], 7) ^ ROR(w[i - 15], 18) ^ (w[i - 15] >> 3);
		uint32_t s1 = ROR(w[i - 2], 17) ^ ROR(w[i - 2], 19) ^ (w[i - 2] >> 10);
		w[i] = w[i - 16] + s0 + w[i - 7] + s1;
	}
	a = hs[0]; b = hs[1]; cc = hs[2]; d = hs[3];
	e = hs[4]; f = hs[5]; g = hs[6]; h = hs[7];
	for (i = 0; i < 64; i++) {
		t1 = h + (ROR(e, 6) ^ ROR(e, 11) ^ ROR(e, 25)) +
		    ((e & f) ^ (~e & g)) + K[i] + w[i];
		t2 = (ROR(a, 2) ^ ROR(a, 13) ^ ROR(a, 22)) +
		    ((a & b) ^ (a & cc) ^ (b & cc));
		h = g; g = f; f = e; e = d + t1;
		d = cc; cc = b; b = a; a = t1 + t2;
	}
	hs[0] += a; hs[1] += b; hs[2] += cc; hs[3] += d;
	hs[4] += e; hs[5] += f; hs[6] += g; hs[7] += h;
}

static void
blocks_portable(uint32_t h[8], const unsigned char *p, size_t n)
{
	for (; n > 0; n--, p += 64)
		block(h, p);
}

#ifdef HAVE_SHANI
/*
 * The same compression with the SHA extensions.  sha256rnds2 does two
 * rounds on the state held as the words (A, B, E, F) and (C, D, G, H);
 * after two rounds the old A, B, E, F are the new C, D, G, H, so the two
 * registers swap roles at each call.  sha256msg1 and sha256msg2 compute the
 * message schedule four words at a time: W[t..t+3] from W[t-16..t-13] and
 * W[t-15..t-12] (sigma0), W[t-7..t-4] (the words between, by alignr), and
 * W[t-2..t-1] (sigma1).
 */
__attribute__((target("sha,sse4.1,ssse3")))
static void
blocks_shani(uint32_t h[8], const unsigned char *p, size_t n)
{
	const __m128i be = _mm_set_epi64x(0x0c0d0e0f08090a0bLL,
	    0x0405060700010203LL);
	__m128i st0, st1, t, m[4], w, save0, save1;
	int i;

	/* h[0..3] = A B C D, h[4..7] = E F G H (lane 0 first). */
	t = _mm_shuffle_epi32(_mm_loadu_si128((const __m128i *)(const void *)
	    &h[0]), 0xB1);			/* C D A B -> lanes B A D C */
	st1 = _mm_shuffle_epi32(_mm_loadu_si128((const __m128i *)(const void *)
	    &h[4]), 0x1B);			/* H G F E */
	st0 = _mm_alignr_epi8(t, st1, 8);	/* F E B A: ABEF */
	st1 = _mm_blend_epi16(st1, t, 0xF0);	/* H G D C: CDGH */
	for (; n > 0; n--, p += 64) {
		save0 = st0;
		save1 = st1;
		for (i = 0; i < 4; i++)
			m[i] = _mm_shuffle_epi8(_mm_loadu_si128(
			    (const __m128i *)(const void *)(p + 16 * i)), be);
#pragma GCC unroll 16
		for (i = 0; i < 16; i++) {
			if (i >= 4)
				m[i & 3] = _mm_sha256msg2_epu32(_mm_add_epi32(
				    _mm_sha256msg1_epu32(m[i & 3],
				    m[(i + 1) & 3]), _mm_alignr_epi8(
				    m[(i + 3) & 3], m[(i + 2) & 3], 4)),
				    m[(i + 3) & 3]);
			w = _mm_add_epi32(m[i & 3], _mm_loadu_si128(
			    (const __m128i *)(const void *)&K[4 * i]));
			st1 = _mm_sha256rnds2_epu32(st1, st0, w);
			st0 = _mm_sha256rnds2_epu32(st0, st1,
			    _mm_shuffle_epi32(w, 0x0E));
		}
		st0 = _mm_add_epi32(st0, save0);
		st1 = _mm_add_epi32(st1, save1);
	}
	t = _mm_shuffle_epi32(st0, 0x1B);	/* A B E F -> lanes F E B A */
	st1 = _mm_shuffle_epi32(st1, 0xB1);	/* D C H G */
	st0 = _mm_blend_epi16(t, st1, 0xF0);	/* D C B A */
	st1 = _mm_alignr_epi8(st1, t, 8);	/* H G F E */
	_mm_storeu_si128((__m128i *)(void *)&h[0], st0);
	_mm_storeu_si128((__m128i *)(void *)&h[4], st1);
}

static int
cpu_has_shani(void)
{
	unsigned a, b, c, d;

	if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & (1u << 9)) ||
	    !(c & (1u << 19)))
		return 0;		/* SSSE3, SSE4.1 */
	if (__get_cpuid_max(0, NULL) < 7)
		return 0;
	__cpuid_count(7, 0, a, b, c, d);
	return (b & (1u << 29)) != 0;	/* SHA */
}
#endif

/* 0 not chosen yet, else 1 + RAIL_SHA256_PORTABLE or RAIL_SHA256_SHANI. */
static atomic_int chosen;

int
rail_sha256_select(int impl)
{
	int have = 0;

#ifdef HAVE_SHANI
	have = cpu_has_shani();
#endif
	if (impl == RAIL_SHA256_AUTO)
		impl = have ? RAIL_SHA256_SHANI : RAIL_SHA256_PORTABLE;
	if (impl == RAIL_SHA256_SHANI && !have)
		return -1;
	atomic_store_explicit(&chosen, 1 + impl, memory_order_relaxed);
	return impl;
}

static void
blocks(uint32_t h[8], const unsigned char *p, size_t n)
{
	int c = atomic_load_explicit(&chosen, memory_order_relaxed);

	if (c == 0)
		c = 1 + rail_sha256_select(RAIL_SHA256_AUTO);
#ifdef HAVE_SHANI
	if (c == 1 + RAIL_SHA256_SHANI) {
		blocks_shani(h, p, n);
		return;
	}
#endif
	blocks_portable(h, p, n);
}

void
rail_sha256_init(rail_sha256 *c)
{
	static const uint32_t h0[8] = {
		0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
		0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19,
	};

	memcpy(c->h, h0, sizeof h0);
	c->len = 0;
	c->nbuf = 0;
}

void
rail_sha256_update(rail_sha256 *c, const void *data, size_t n)
{
	const unsigned char *p = data;

	c->len += n;
	if (c->nbuf) {
		size_t k = 64 - c->nbuf < n ? 64 - c->nbuf : n;

		memcpy(c->buf + c->nbuf, p, k);
		c->nbuf += k;
		p += k;
		n -= k;
		if (c->nbuf < 64)
			return;
		blocks(c->h, c->buf, 1);
		c->nbuf = 0;
	}
	if (n >= 64) {
		blocks(c->h, p, n / 64);
		p += n / 64 * 64;
		n %= 64;
	}
	memcpy(c->buf, p, n);
	c->nbuf = n;
}

void
rail_sha256_hex(rail_sha256 *c, char hex[65])
{
	uint64_t bits = c->len * 8;
	unsigned char pad[72] = { 0x80 };
	size_t padlen = (c->nbuf < 56 ? 56 : 120) - c->nbuf;
	int i;

	for (i = 0; i < 8; i++)
		pad[padlen + i] = (unsigned char)(bits >> (56 - 8 * i));
	rail_sha256_update(c, pad, padlen + 8);
	for (i = 0; i < 32; i++)
		snprintf(hex + 2 * i, 3, "%02x",
		    (unsigned)(c->h[i / 4] >> (24 - 8 * (i % 4))) & 0xff);
}

int
rail_sha256_file(const char *path, char hex[65])
{
	unsigned char buf[1 << 16];
	rail_sha256 c;
	FILE *f;
	size_t n;

	if ((f = fopen(path, "rb")) == NULL)
		return rail_fail("%s: %s", path, strerror(errno));
	rail_sha256_init(&c);
	while ((n = fread(buf, 1, sizeof buf, f)) > 0)
		rail_sha256_update(&c, buf, n);
	if (ferror(f)) {
		fclose(f);
		return rail_fail("%s: read error", path);
	}
	fclose(f);
	rail_sha256_hex(&c, hex);
	return 0;
}
