/*
 * rail_dtoa, the shortest exact form of the stream's numbers, against
 * glibc's strtod and printf as the independent reference: for every number
 * tried, (1) the text reads back to the same bits with strtod, and (2) no
 * text with fewer significant digits does: of the decimals with one digit
 * fewer, the two that bracket v (the nearest, glibc's %.*e, and its
 * neighbour on the other side of v) both read back to other doubles; when
 * neither of the two does, no decimal with fewer digits lies in v's
 * rounding interval.  (3) The layout is rail-stream(5)'s: fixed notation
 * for decimal exponents -4..15, d.ddde+XX beyond, no trailing zeros.
 * Tens of millions of numbers: random bit patterns (every exponent,
 * subnormals, NaN and Inf payloads), random doubles in the ranges real
 * data take, powers of 10 and 2 with their neighbours (the asymmetric
 * intervals), integers, decimal ties.  tests/core/dtoa_python.py compares
 * the digits with Python's repr.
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

struct tally {
	const char *what;
	long n, bad, badtrip, badshort, badform;
	uint64_t bits, tripbits, shortbits, formbits;
	char got[40], shorter[48];
};

static void
tally_start(struct tally *t, const char *what)
{
	memset(t, 0, sizeof *t);
	t->what = what;
}

/*
 * The layout of rail-stream(5), checked on the text alone: an optional
 * "-", then either digits with an optional fraction (no trailing zero in
 * it) for exponents -4..15, or d[.ddd]e[+-]XX with a nonzero first digit
 * and no trailing zero for the others; the significant digits number
 * *nsig.  1 when well formed.
 */
static int
well_formed(const char *s, double v, int *nsig)
{
	const char *p = s + (*s == '-'), *q;
	char digs[40];
	int nd = 0, x;

	if (!isfinite(v) || v == 0) {
		*nsig = 1;
		return 1;
	}
	if ((*s == '-') != (signbit(v) != 0))
		return 0;
	if ((q = strchr(p, 'e')) != NULL) {
		/* d[.ddd]e±XX, at least two exponent digits, no leading 0 */
		if (p[0] < '1' || p[0] > '9')
			return 0;
		digs[nd++] = p[0];
		if (p[1] == '.') {
			for (const char *r = p + 2; r < q; r++) {
				if (*r < '0' || *r > '9')
					return 0;
				digs[nd++] = *r;
			}
			if (q == p + 2 || q[-1] == '0')
				return 0;
		} else if (q != p + 1)
			return 0;
		if ((q[1] != '+' && q[1] != '-') || strlen(q + 2) < 2 ||
		    strlen(q + 2) > 3 || (strlen(q + 2) == 3 && q[2] == '0'))
			return 0;
		for (const char *r = q + 2; *r; r++)
			if (*r < '0' || *r > '9')
				return 0;
		x = atoi(q + 1);
		if (x >= -4 && x < 16)
			return 0;
	} else {
		/* fixed: digits [. digits], no trailing zero in a fraction */
		const char *dot = strchr(p, '.'), *r;
		int lead = 1, xfirst = -1000, pos = 0;

		if (p[0] == '\0' || (p[0] == '0' && p[1] != '.' && p[1] != '\0'))
			return 0;
		if (dot != NULL && (dot[1] == '\0' || s[strlen(s) - 1] == '0'))
			return 0;
		/* decimal exponent of the first nonzero digit */
		for (r = p; *r; r++) {
			if (*r == '.')
				continue;
			if (*r < '0' || *r > '9')
				return 0;
			pos++;
			if (lead && *r == '0')
				continue;
			if (lead) {
				size_t intlen = dot ? (size_t)(dot - p) : strlen(p);

				/* r's place: intlen - 1 - (digits before r) */
				xfirst = (int)intlen - pos;
				lead = 0;
			}
			digs[nd++] = *r;
		}
		if (lead || xfirst < -4 || xfirst >= 16)
			return 0;
		/* a whole number's trailing zeros are not significant */
		if (dot == NULL)
			while (nd > 1 && digs[nd - 1] == '0')
				nd--;
	}
	*nsig = nd;
	return 1;
}

/*
 * Does a decimal with fewer than nsig significant digits read back to v?
 * The nearest (nsig-1)-digit decimal is glibc's %.*e; the other one that
 * brackets v is one unit of its last digit away, on v's other side.  Any
 * decimal with fewer digits that reads back to v lies between these two
 * (it is an (nsig-1)-digit decimal too, padded with zeros), and so would
 * one of them.  Returns 1 and the offender in out.
 */
static int
shorter_exists(double v, int nsig, char *out, size_t size)
{
	char near[48], digits[48], *d = digits, *e;
	long long m;
	int x;
	double a = fabs(v), w;

	if (nsig <= 1 || !isfinite(v) || v == 0)
		return 0;
	snprintf(near, sizeof near, "%.*e", nsig - 2, a);
	w = strtod(near, NULL);
	if (w == a) {
		snprintf(out, size, "%s", near);
		return 1;
	}
	/* near = m 10^x with m an integer of nsig-1 digits */
	e = strchr(near, 'e');
	x = atoi(e + 1) - (nsig - 2);
	for (char *p = near; p < e; p++)
		if (*p != '.')
			*d++ = *p;
	*d = '\0';
	m = atoll(digits);
	/* strtod is monotonic: w < a means near < a, so the other one is
	 * above, and the other way round. */
	m += w < a ? 1 : -1;
	snprintf(out, size, "%llde%d", m, x);
	return strtod(out, NULL) == a;
}

static void
one(struct tally *t, double v)
{
	char got[40], shorter[48];
	size_t len;
	int nsig;

	memset(got, 'x', sizeof got);
	len = rail_dtoa(got, v);
	t->n++;
	if (len >= RAIL_DTOA_SIZE || strlen(got) != len ||
	    !well_formed(got, v, &nsig)) {
		if (t->badform++ == 0) {
			t->formbits = to_bits(v);
			got[sizeof got - 1] = '\0';
			snprintf(t->got, sizeof t->got, "%s", got);
		}
		return;
	}
	if (isnan(v)) {
		if (strcmp(got, "nan") != 0 && t->badtrip++ == 0)
			t->tripbits = to_bits(v);
		return;
	}
	if (to_bits(strtod(got, NULL)) != to_bits(v)) {
		if (t->badtrip++ == 0) {
			t->tripbits = to_bits(v);
			snprintf(t->got, sizeof t->got, "%s", got);
		}
		return;
	}
	if (shorter_exists(v, nsig, shorter, sizeof shorter) &&
	    t->badshort++ == 0) {
		t->shortbits = to_bits(v);
		snprintf(t->got, sizeof t->got, "%s", got);
		snprintf(t->shorter, sizeof t->shorter, "%s", shorter);
	}
}

/* v and -v. */
static void
both(struct tally *t, double v)
{
	one(t, v);
	one(t, -v);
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
	CHECK(t->badform == 0 && t->badtrip == 0 && t->badshort == 0,
	    "%s: %ld numbers: %ld malformed, %ld do not read back, "
	    "%ld not the shortest", t->what, t->n, t->badform, t->badtrip,
	    t->badshort);
	if (t->badform)
		printf("# first malformed: bits 0x%016llx: \"%s\"\n",
		    (unsigned long long)t->formbits, t->got);
	else if (t->badtrip)
		printf("# first misread: bits 0x%016llx (%a): \"%s\"\n",
		    (unsigned long long)t->tripbits, from_bits(t->tripbits),
		    t->got);
	if (t->badshort)
		printf("# first too long: bits 0x%016llx (%a): \"%s\", but "
		    "\"%s\" reads back too\n", (unsigned long long)t->shortbits,
		    from_bits(t->shortbits), t->got, t->shorter);
}

/* 10^lo..10^hi, log-uniform, random sign. */
static void
range(long n, double lo, double hi, const char *what)
{
	struct tally t;

	tally_start(&t, what);
	for (long i = 0; i < n; i++) {
		double v = pow(10, lo + (hi - lo) * rnd01());

		one(&t, (rnd64() & 1) ? -v : v);
	}
	report(&t);
}

/*
 * Decimals as people and loggers write them (1..15 significant digits,
 * exponents -30..30): each is the only decimal of 15 digits or fewer that
 * reads back to its double, so its digits are the answer, exactly.
 */
static void
decimals(long n)
{
	long bad = 0;
	char in[64], got[40], first[128] = "";

	for (long i = 0; i < n; i++) {
		int p = 1 + (int)(rnd64() % 15), x = (int)(rnd64() % 61) - 30;
		uint64_t m = rnd64() % 1000000000000000ULL, lim = 1;
		int nz;
		char want[40];

		for (int j = 0; j < p; j++)
			lim *= 10;
		m %= lim;
		if (m == 0)
			m = 1;
		snprintf(in, sizeof in, "%llue%d", (unsigned long long)m, x);
		rail_dtoa(got, strtod(in, NULL));
		/* Expected digits: m without its trailing zeros. */
		for (nz = 0; m % 10 == 0; nz++)
			m /= 10;
		snprintf(want, sizeof want, "%llu", (unsigned long long)m);
		{
			char gd[40], *d = gd;

			for (const char *s = got; *s && *s != 'e'; s++)
				if (*s >= '0' && *s <= '9')
					*d++ = *s;
			*d = '\0';
			d = gd;
			while (*d == '0' && d[1] != '\0')
				d++;	/* leading zeros of 0.000ddd */
			/* a whole number's zeros in fixed notation */
			if (strchr(got, 'e') == NULL && strchr(got, '.') == NULL)
				for (size_t l = strlen(d); l > 1 && d[l - 1] == '0'; l--)
					d[l - 1] = '\0';
			if (strcmp(d, want) != 0 ||
			    strtod(got, NULL) != strtod(in, NULL)) {
				if (bad++ == 0)
					snprintf(first, sizeof first,
					    "%s printed as \"%s\"", in, got);
			}
		}
	}
	CHECK(bad == 0, "%ld decimals of 1..15 digits keep exactly their digits"
	    " (%ld wrong)", n, bad);
	if (bad)
		printf("# first: %s\n", first);
}

/* The writer puts rail_dtoa's text in every field, through its buffer. */
static void
writer(void)
{
	enum { NC = 5, NR = 20000, WIDE = 700 };
	rail_block *b = rail_block_new("t", "r");
	char *out = NULL, *p, f[RAIL_DTOA_SIZE];
	size_t outlen = 0;
	FILE *mo;
	double row[WIDE];
	static const char *names[NC] = { "a", "b", "c", "d", "e" };
	int rc, ok;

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
	p = strstr(out, "\n# units:");
	ok = rc == 0 && p != NULL &&
	    strncmp(out, "# rail-stream 1\n# table: t\n# record: r\n"
	    "# columns: a\tb\tc\td\te\n# units: m\tm\tm\tm\tm\n",
	    (size_t)(strchr(p + 1, '\n') + 1 - out)) == 0;
	if (ok)
		p = strchr(p + 1, '\n') + 1;
	for (int i = 0; i < NR && ok; i++)
		for (int j = 0; j < NC && ok; j++) {
			double v = rail_block_value(b, (size_t)i, (size_t)j);
			size_t k = rail_dtoa(f, v);

			ok = strncmp(p, f, k) == 0 &&
			    p[k] == (j + 1 < NC ? '\t' : '\n') &&
			    (isnan(v) || to_bits(strtod(p, NULL)) == to_bits(v));
			p += k + 1;
		}
	CHECK(ok && *p == '\0', "rail_block_write: %d rows x %d columns, each "
	    "field rail_dtoa's text and read back exactly (%zu bytes)", NR, NC,
	    outlen);
	free(out);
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
	p = strstr(out, "\n# units:");
	ok = p != NULL;
	if (ok)
		p = strchr(p + 1, '\n') + 1;
	for (int i = 0; i < 3 && ok; i++)
		for (int j = 0; j < WIDE && ok; j++) {
			double v = rail_block_value(b, (size_t)i, (size_t)j);
			size_t k = rail_dtoa(f, v);

			ok = strncmp(p, f, k) == 0 &&
			    p[k] == (j + 1 < WIDE ? '\t' : '\n') &&
			    to_bits(strtod(p, NULL)) == to_bits(v);
			p += k + 1;
		}
	CHECK(rc == 0 && ok && *p == '\0',
	    "rail_block_write: rows of %d columns (%zu bytes)", WIDE, outlen);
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

/* Texts the issue and rail-stream(5) name. */
static void
examples(void)
{
	static const struct {
		double v;
		const char *want;
	} ex[] = {
		{ 3.55, "3.55" }, { 0.1, "0.1" }, { 2.5, "2.5" },
		{ 9.974192767631532e-09, "9.974192767631532e-09" },
		{ 1e16, "1e+16" }, { 9007199254740992.0, "9007199254740992" },
		{ 1234567890123456.8, "1234567890123456.8" },
		{ 1e15, "1000000000000000" }, { 0.0001, "0.0001" },
		{ 1e-5, "1e-05" }, { 1.5e-5, "1.5e-05" }, { 1e100, "1e+100" },
		{ 5e-324, "5e-324" }, { 1e-323, "1e-323" },
		{ DBL_MAX, "1.7976931348623157e+308" },
		{ DBL_MIN, "2.2250738585072014e-308" },
		{ -0.0, "-0" }, { 0.0, "0" }, { -NAN, "nan" }, { NAN, "nan" },
		{ INFINITY, "inf" }, { -INFINITY, "-inf" }, { -42.0, "-42" },
		{ 1.0 / 3, "0.3333333333333333" }, { 2.0 / 3, "0.6666666666666666" },
		{ 100.0, "100" }, { 123e18, "1.23e+20" },
	};
	char buf[RAIL_DTOA_SIZE], fd[8];

	for (size_t i = 0; i < sizeof ex / sizeof ex[0]; i++) {
		rail_dtoa(buf, ex[i].v);
		CHECK(strcmp(buf, ex[i].want) == 0, "%a is \"%s\" (got \"%s\")",
		    ex[i].v, ex[i].want, buf);
	}
	CHECK(strcmp(rail_format_double(fd, sizeof fd, 3.55), "3.55") == 0 &&
	    strcmp(rail_format_double(fd, sizeof fd, 1.0 / 3), "0.33333") == 0,
	    "rail_format_double fits the text in its buffer (\"%s\")", fd);
}

int
main(void)
{
	const char *q = getenv("RAIL_TEST_QUICK");
	long div = q != NULL && *q != '\0' && strcmp(q, "0") != 0 ? 10 : 1;
	struct tally t;
	char buf[40];

	examples();

	/* Random bit patterns: every exponent, subnormals, NaN payloads. */
	tally_start(&t, "random 64-bit patterns");
	for (long i = 0; i < 6000000 / div; i++)
		one(&t, from_bits(rnd64()));
	report(&t);

	range(3000000 / div, -12, -8, "random in 1e-12..1e-8");
	range(3000000 / div, -3, 3, "random in 1e-3..1e3");
	range(3000000 / div, 5, 8, "random in 1e5..1e8");
	range(3000000 / div, -11, 7, "random in 1e-11..1e7 (psd-like)");
	decimals(2000000 / div);

	/* Each binary exponent: the ends of the mantissa and some between
	 * (the lower end is where the rounding interval is asymmetric). */
	tally_start(&t, "every binary exponent, ends and random mantissas");
	for (uint64_t be = 0; be <= 0x7ff; be++)
		for (int i = 0; i < 200; i++) {
			uint64_t m = i == 0 ? 0 : i == 1 ? (1ULL << 52) - 1 :
			    i < 6 ? (uint64_t)i - 1 : rnd64() & ((1ULL << 52) - 1);
			double v = from_bits(be << 52 | m);

			both(&t, v);
		}
	report(&t);

	tally_start(&t, "powers of 10 and numbers just below, all exponents, "
	    "3 neighbours each side");
	for (int k = -323; k <= 308; k++) {
		snprintf(buf, sizeof buf, "1e%d", k);
		around(&t, strtod(buf, NULL), 3);
		snprintf(buf, sizeof buf, "9.99999999999999999e%d", k);
		around(&t, strtod(buf, NULL), 3);
	}
	report(&t);

	tally_start(&t, "powers of 2 (the asymmetric intervals), 20 neighbours");
	for (int k = -1074; k <= 1023; k++)
		around(&t, ldexp(1, k), 20);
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

	tally_start(&t, "zeros, extremes, subnormals, non-finite");
	both(&t, 0.0);
	around(&t, DBL_MIN, 2000);
	around(&t, DBL_MAX, 2000);
	around(&t, DBL_TRUE_MIN, 2000);
	both(&t, INFINITY);
	both(&t, NAN);
	report(&t);

	writer();
	return unit_done();
}
