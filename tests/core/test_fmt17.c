/*
 * rail_fmt17 against glibc's own snprintf("%.17g"), byte for byte: random
 * bit patterns (every exponent, subnormals, NaN and Inf payloads), random
 * doubles in the ranges real data take, powers of 10 and 2 with their
 * neighbours, integers, and exact decimal ties (round half to even).  The
 * one intended difference: every NaN is "nan" (glibc writes "-nan" when the
 * sign bit is set).  Also: the text reads back to the same double, and
 * rail_block_write writes the rows a plain fputs of each %.17g would.
 *
 * RAIL_TEST_QUICK=1 in the environment divides the random counts by 10.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../unit.h"
#include "stream.h"

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;

/* splitmix64 */
static uint64_t
rnd64(void)
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double
rnd01(void)
{
	return (double)(rnd64() >> 11) * 0x1p-53;
}

static double
from_bits(uint64_t u)
{
	double v;

	memcpy(&v, &u, sizeof v);
	return v;
}

static uint64_t
to_bits(double v)
{
	uint64_t u;

	memcpy(&u, &v, sizeof u);
	return u;
}

/* The expected text: glibc's %.17g, except that NaN is "nan". */
static void
reference(char *buf, double v)
{
	snprintf(buf, 32, "%.17g", v);
	if (isnan(v) && (strcmp(buf, "nan") == 0 || strcmp(buf, "-nan") == 0))
		strcpy(buf, "nan");
}

struct tally {
	const char *what;
	long n, bad, badtrip;
	int first;
	uint64_t firstbits;
	char got[40], want[40];
	int trip;
	uint64_t tripbits;
};

static void
tally_start(struct tally *t, const char *what)
{
	memset(t, 0, sizeof *t);
	t->what = what;
}

static void
one(struct tally *t, double v, int roundtrip)
{
	char got[40], want[32];
	size_t len;

	memset(got, 'x', sizeof got);
	len = rail_fmt17(got, v);
	reference(want, v);
	t->n++;
	if (len != strlen(want) || memcmp(got, want, len + 1) != 0) {
		if (t->bad++ == 0) {
			t->firstbits = to_bits(v);
			got[sizeof got - 1] = '\0';
			snprintf(t->got, sizeof t->got, "%s", got);
			snprintf(t->want, sizeof t->want, "%s", want);
		}
	}
	if (roundtrip && !isnan(v)) {
		double back = strtod(got, NULL);

		if (to_bits(back) != to_bits(v) && t->badtrip++ == 0)
			t->tripbits = to_bits(v);
	}
}

/* v and -v. */
static void
both(struct tally *t, double v)
{
	one(t, v, 0);
	one(t, -v, 0);
}

/* v, -v and k neighbours on each side. */
static void
around(struct tally *t, double v, int k)
{
	double lo = v, hi = v;

	both(t, v);
	for (int i = 0; i < k; i++) {
		lo = nextafter(lo, 0);
		hi = nextafter(hi, INFINITY);
		both(t, lo);
		both(t, hi);
	}
}

static void
report(const struct tally *t)
{
	CHECK(t->bad == 0, "%s: %ld of %ld differ from glibc %%.17g",
	    t->what, t->bad, t->n);
	if (t->bad)
		printf("# first: bits 0x%016llx (%a): got \"%s\", glibc \"%s\"\n",
		    (unsigned long long)t->firstbits, from_bits(t->firstbits),
		    t->got, t->want);
}

static void
report_trip(const struct tally *t)
{
	CHECK(t->badtrip == 0, "%s: %ld do not read back to the same bits",
	    t->what, t->badtrip);
	if (t->badtrip)
		printf("# first: bits 0x%016llx\n",
		    (unsigned long long)t->tripbits);
}

/* 10^lo..10^hi, log-uniform, random sign. */
static void
range(long n, double lo, double hi, const char *what)
{
	struct tally t;

	tally_start(&t, what);
	for (long i = 0; i < n; i++) {
		double v = pow(10, lo + (hi - lo) * rnd01());

		one(&t, (rnd64() & 1) ? -v : v, 0);
	}
	report(&t);
}

/*
 * The exact ties: a / 2^k (a odd, a < 2^53) has exactly k decimals, ending
 * in 5, and its significant digits are those of a 5^k.  When a 5^k has 18
 * digits, the 18th is that 5 and nothing follows: %.17g must round half
 * to even.  These are all the ties there are (k <= 25); larger doubles are
 * multiples of a power of two too large to end in ...5 at the 18th digit.
 */
static void
ties(long per_k)
{
	const uint64_t lo18 = 100000000000000000ULL, hi18 = 1000000000000000000ULL;
	struct tally t;
	long up = 0, down = 0;

	tally_start(&t, "exact 17-digit ties a/2^k (round half to even)");
	for (int k = 2; k <= 25; k++) {
		uint64_t p5 = 1, amin, amax;

		for (int i = 0; i < k; i++)
			p5 *= 5;
		amin = (lo18 + p5 - 1) / p5;
		amax = (hi18 - 1) / p5;
		if (amax >= (1ULL << 53))
			amax = (1ULL << 53) - 1;
		if (amin > amax)
			continue;
		for (long i = 0; i < per_k; i++) {
			uint64_t a;
			double v;

			if (i == 0)
				a = amin;
			else if (i == 1)
				a = amax;
			else
				a = amin + rnd64() % (amax - amin + 1);
			a |= 1;
			if (a > amax)
				a -= 2;
			if (a < amin)
				continue;
			v = ldexp((double)a, -k);	/* exact */
			/* 17th digit odd: the tie goes up, else down. */
			if ((a * p5 / 10) & 1)
				up++;
			else
				down++;
			around(&t, v, 1);
		}
	}
	report(&t);
	CHECK(up > 1000 && down > 1000,
	    "ties exercised both ways: %ld round up, %ld round down", up, down);
}

static void
writer(void)
{
	enum { NC = 5, NR = 20000, WIDE = 700 };
	rail_block *b = rail_block_new("t", "r");
	char *out = NULL, *want = NULL, f[32];
	size_t outlen = 0, wantlen = 0;
	FILE *mo, *mw;
	double row[WIDE];
	static const char *names[NC] = { "a", "b", "c", "d", "e" };
	int rc;

	for (int j = 0; j < NC; j++)
		rail_block_add_column(b, names[j], "m");
	for (int i = 0; i < NR; i++) {
		for (int j = 0; j < NC; j++) {
			uint64_t u = rnd64();

			switch (u % 8) {
			case 0:
				row[j] = from_bits(rnd64());	/* NaNs with payloads too */
				break;
			case 1:
				row[j] = (u & 8) ? -0.0 : (u & 16) ? INFINITY :
				    (u & 32) ? -INFINITY : -NAN;
				break;
			default:
				row[j] = pow(10, -12 + 20 * rnd01());
			}
		}
		rail_block_append_row(b, row);
	}
	mo = open_memstream(&out, &outlen);
	rc = rail_block_write(mo, b);
	fclose(mo);
	/* What the writer did before rail_fmt17: one fputs per field. */
	mw = open_memstream(&want, &wantlen);
	fputs("# rail-stream 1\n# table: t\n# record: r\n"
	    "# columns: a\tb\tc\td\te\n# units: m\tm\tm\tm\tm\n", mw);
	for (int i = 0; i < NR; i++)
		for (int j = 0; j < NC; j++) {
			reference(f, rail_block_value(b, (size_t)i, (size_t)j));
			fputs(f, mw);
			fputc(j + 1 < NC ? '\t' : '\n', mw);
		}
	fclose(mw);
	CHECK(rc == 0 && outlen == wantlen && memcmp(out, want, outlen) == 0,
	    "rail_block_write: %d rows x %d columns as fputs(%%.17g) writes them "
	    "(%zu bytes, expected %zu)", NR, NC, outlen, wantlen);
	free(out);
	free(want);
	rail_block_free(b);

	/* One row longer than the writer's buffer. */
	b = rail_block_new("t", "wide");
	for (int j = 0; j < WIDE; j++) {
		char nm[16];

		snprintf(nm, sizeof nm, "c%d", j);
		rail_block_add_column(b, nm, "");
	}
	for (int i = 0; i < 3; i++) {
		for (int j = 0; j < WIDE; j++)
			row[j] = -pow(10, -12 + 20 * rnd01());
		rail_block_append_row(b, row);
	}
	mo = open_memstream(&out, &outlen);
	rc = rail_block_write(mo, b);
	fclose(mo);
	{
		/* The data part: the text after the "# units:" line. */
		char *p = strstr(out, "\n# units:");
		size_t k = 0;
		int ok = p != NULL;

		if (ok)
			p = strchr(p + 1, '\n') + 1;
		for (int i = 0; i < 3 && ok; i++)
			for (int j = 0; j < WIDE && ok; j++) {
				reference(f, rail_block_value(b, (size_t)i,
				    (size_t)j));
				k = strlen(f);
				ok = strncmp(p, f, k) == 0 &&
				    p[k] == (j + 1 < WIDE ? '\t' : '\n');
				p += k + 1;
			}
		CHECK(rc == 0 && ok && *p == '\0',
		    "rail_block_write: rows of %d columns (%zu bytes)", WIDE,
		    outlen);
	}
	free(out);
	rail_block_free(b);

	/* A write error is still an error. */
	mo = fopen("/dev/full", "w");
	if (mo != NULL) {
		b = rail_block_new("t", "full");
		rail_block_add_column(b, "x", "");
		for (int i = 0; i < 10000; i++) {
			row[0] = i * 0.1;
			rail_block_append_row(b, row);
		}
		rc = rail_block_write(mo, b);
		CHECK(rc == -1 && strstr(rail_error(), "write error") != NULL,
		    "rail_block_write to /dev/full fails (%s)",
		    rc ? rail_error() : "returned 0");
		fclose(mo);
		rail_block_free(b);
	}
}

int
main(void)
{
	const char *q = getenv("RAIL_TEST_QUICK");
	long div = q != NULL && *q != '\0' && strcmp(q, "0") != 0 ? 10 : 1;
	struct tally t;
	char buf[40];

	/* Random bit patterns: every exponent, subnormals, NaN payloads. */
	tally_start(&t, "random 64-bit patterns");
	for (long i = 0; i < 5000000 / div; i++)
		one(&t, from_bits(rnd64()), 1);
	report(&t);
	report_trip(&t);

	range(3000000 / div, -12, -8, "random in 1e-12..1e-8");
	range(3000000 / div, -3, 3, "random in 1e-3..1e3");
	range(3000000 / div, 5, 8, "random in 1e5..1e8");
	range(2000000 / div, -11, 7, "random in 1e-11..1e7 (psd-like)");

	/* Each binary exponent: the ends of the mantissa and some between. */
	tally_start(&t, "every binary exponent, ends and random mantissas");
	for (uint64_t be = 0; be <= 0x7ff; be++)
		for (int i = 0; i < 40; i++) {
			uint64_t m = i == 0 ? 0 : i == 1 ? (1ULL << 52) - 1 :
			    i == 2 ? 1 : rnd64() & ((1ULL << 52) - 1);
			double v = from_bits(be << 52 | m);

			one(&t, v, 1);
			one(&t, -v, 1);
		}
	report(&t);
	report_trip(&t);

	tally_start(&t, "powers of 10, 1e-30..1e30, and 3 neighbours each side");
	for (int k = -30; k <= 30; k++) {
		snprintf(buf, sizeof buf, "1e%d", k);
		around(&t, strtod(buf, NULL), 3);
	}
	/* And every other decimal exponent, for the layout and the ends. */
	for (int k = -323; k <= 308; k++) {
		snprintf(buf, sizeof buf, "1e%d", k);
		around(&t, strtod(buf, NULL), 3);
		snprintf(buf, sizeof buf, "9.99999999999999999e%d", k);
		around(&t, strtod(buf, NULL), 3);
	}
	report(&t);

	tally_start(&t, "powers of 2, 2^-100..2^130, and 3 neighbours each side");
	for (int k = -100; k <= 130; k++)
		around(&t, ldexp(1, k), 3);
	for (int k = -1074; k <= 1023; k++)
		around(&t, ldexp(1, k), 1);
	report(&t);

	tally_start(&t, "integers 0..100000, and around 2^53, 1e16, 1e17");
	for (int i = 0; i <= 100000; i++)
		both(&t, i);
	for (int i = -20000; i <= 20000; i++) {
		both(&t, 9007199254740992.0 + i);
		both(&t, 1e16 + i);
	}
	around(&t, 1e17, 20000);
	around(&t, 1e18, 2000);
	around(&t, 0x1p64, 2000);
	around(&t, 0x1p128, 2000);
	report(&t);

	ties(20000 / div);

	tally_start(&t, "zeros, extremes, non-finite");
	both(&t, 0.0);
	around(&t, DBL_MIN, 5);
	around(&t, DBL_MAX, 5);
	around(&t, DBL_TRUE_MIN, 5);
	both(&t, INFINITY);
	both(&t, NAN);
	report(&t);
	rail_fmt17(buf, -0.0);
	CHECK(strcmp(buf, "-0") == 0, "-0.0 is \"%s\"", buf);
	rail_fmt17(buf, -NAN);
	CHECK(strcmp(buf, "nan") == 0, "-nan is \"%s\", the stream's spelling",
	    buf);
	rail_fmt17(buf, 0.1);
	CHECK(strcmp(buf, "0.10000000000000001") == 0, "0.1 is \"%s\"", buf);

	writer();
	return unit_done();
}
