#include "quantity.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "rail.h"

/*
 * Dimensions as exponents of metre, kilogram, second, and of the volt and
 * the ampere, taken as base units of their own: a sensitivity (mV/gn) or
 * a full scale (5V) names them, nothing converts between them and the
 * mechanical units.
 */
#define NDIM 5
struct dim {
	double factor;
	int e[NDIM];
};

struct unit {
	const char *name;
	double factor;
	int m, kg, s, V, A;
};

static const struct unit units[] = {
	{ "m", 1, 1, 0, 0, 0, 0 },
	{ "g", 1e-3, 0, 1, 0, 0, 0 },
	{ "t", 1e3, 0, 1, 0, 0, 0 },
	{ "s", 1, 0, 0, 1, 0, 0 },
	{ "min", 60, 0, 0, 1, 0, 0 },
	{ "h", 3600, 0, 0, 1, 0, 0 },
	{ "Hz", 1, 0, 0, -1, 0, 0 },
	{ "N", 1, 1, 1, -2, 0, 0 },
	{ "Pa", 1, -1, 1, -2, 0, 0 },
	{ "J", 1, 2, 1, -2, 0, 0 },
	{ "W", 1, 2, 1, -3, 0, 0 },
	{ "rad", 1, 0, 0, 0, 0, 0 },
	/* Standard gravity (CGPM 1901, 9.80665 m s-2 exactly). */
	{ "gn", 9.80665, 1, 0, -2, 0, 0 },
	{ "V", 1, 0, 0, 0, 1, 0 },
	{ "A", 1, 0, 0, 0, 0, 1 },
	{ "1", 1, 0, 0, 0, 0, 0 },
};

static const struct {
	const char *p;
	double f;
} prefixes[] = {
	{ "G", 1e9 }, { "M", 1e6 }, { "k", 1e3 }, { "c", 1e-2 },
	{ "m", 1e-3 }, { "u", 1e-6 }, { "\xc2\xb5", 1e-6 }, { "n", 1e-9 },
};

static const struct unit *
find_unit(const char *s, size_t len)
{
	size_t i;

	for (i = 0; i < sizeof units / sizeof units[0]; i++)
		if (strlen(units[i].name) == len &&
		    strncmp(units[i].name, s, len) == 0)
			return &units[i];
	return NULL;
}

/* One unit symbol with an optional prefix: "km", "MN", "Hz". */
static int
parse_symbol(const char *s, size_t len, struct dim *d)
{
	const struct unit *u;
	size_t i;

	if ((u = find_unit(s, len)) == NULL) {
		for (i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++) {
			size_t pl = strlen(prefixes[i].p);

			if (len > pl && strncmp(s, prefixes[i].p, pl) == 0 &&
			    (u = find_unit(s + pl, len - pl)) != NULL &&
			    strcmp(u->name, "1") != 0) {
				d->factor = prefixes[i].f * u->factor;
				goto found;
			}
		}
		return -1;
	}
	d->factor = u->factor;
found:
	d->e[0] = u->m;
	d->e[1] = u->kg;
	d->e[2] = u->s;
	d->e[3] = u->V;
	d->e[4] = u->A;
	return 0;
}

/*
 * A unit expression: terms like "km", "m2", "s-2", "m^2" joined by "/",
 * "*", "." or spaces; "/" divides by the next term only.  next_term gives
 * the next term's symbol (sym, len) and power (negated after a '/'), and
 * *bare when a '^' has no power after it: 1, or 0 at the end, or -1 when
 * the expression is malformed (a '/' first, twice or last; no symbol; a
 * power beyond +-8).
 */
struct uterms {
	const char *p;
	int div, any;
};

static int
next_term(struct uterms *u, const char **sym, size_t *len, long *ex,
    int *bare)
{
	const char *p = u->p;
	char *end;

	for (;;) {
		while (*p == ' ' || *p == '*' || *p == '.')
			p++;
		if (*p != '/')
			break;
		if (u->div || !u->any)
			return -1;
		u->div = 1;
		p++;
	}
	if (*p == '\0')
		return u->div ? -1 : 0;
	*sym = p;
	if (*p == '1' && (p[1] == '\0' || p[1] == ' ' || p[1] == '/'))
		p++;
	else
		while (*p && (isalpha((unsigned char)*p) ||
		    (unsigned char)*p >= 0x80))
			p++;
	if ((*len = (size_t)(p - *sym)) == 0)
		return -1;
	*ex = 1;
	*bare = 0;
	if (*p == '^')
		p++;
	if (*p == '-' || *p == '+' || isdigit((unsigned char)*p)) {
		errno = 0;
		*ex = strtol(p, &end, 10);
		if (end == p || errno || *ex < -8 || *ex > 8)
			return -1;
		p = end;
	} else if (p[-1] == '^')
		*bare = 1;
	if (u->div)
		*ex = -*ex;
	u->div = 0;
	u->any = 1;
	u->p = p;
	return 1;
}

static int
parse_unit(const char *s, struct dim *out)
{
	struct uterms u = { s, 0, 0 };
	struct dim d;
	const char *sym;
	size_t len;
	long ex;
	int bare, rc;

	out->factor = 1;
	memset(out->e, 0, sizeof out->e);
	while ((rc = next_term(&u, &sym, &len, &ex, &bare)) > 0) {
		if (parse_symbol(sym, len, &d) < 0)
			return -1;
		out->factor *= pow(d.factor, (double)ex);
		for (int k = 0; k < NDIM; k++)
			out->e[k] += d.e[k] * (int)ex;
	}
	return rc;
}

static void
dim_name(const struct dim *d, char *buf, size_t size)
{
	static const char *sym[NDIM] = { "m", "kg", "s", "V", "A" };
	size_t used = 0;
	int k;

	buf[0] = '\0';
	for (k = 0; k < NDIM; k++) {
		if (d->e[k] == 0)
			continue;
		used += (size_t)snprintf(buf + used, size > used ? size - used : 0,
		    "%s%s%d", used ? " " : "", sym[k], d->e[k]);
	}
	if (used == 0)
		snprintf(buf, size, "1");
}

int
rail_quantity_parse(const char *s, const char *unit, double *v)
{
	struct dim want, got;
	char *end;
	double x;

	if (unit == NULL || *unit == '\0')
		unit = "1";
	if (parse_unit(unit, &want) < 0)
		return rail_fail("internal: bad unit '%s'", unit);
	if (s == NULL)
		return rail_fail("missing value");
	while (*s == ' ')
		s++;
	if (*s == '\0')
		return rail_fail("empty value");
	/* Decimal numbers only: strtod would also take "0x10" as 16. */
	{
		const char *p = s + (*s == '-' || *s == '+');

		if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X'))
			return rail_fail("'%s' is not a decimal number", s);
	}
	errno = 0;
	x = strtod(s, &end);
	if (end == s)
		return rail_fail("'%s' is not a number", s);
	/* Overflow, and underflow to zero or a subnormal ("1e-400"). */
	if (errno == ERANGE)
		return rail_fail("'%s' is out of range", s);
	if (!isfinite(x))
		return rail_fail("'%s' is not a finite number", s);
	while (*end == ' ')
		end++;
	/* x + 0.0 turns "-0" into 0, which metadata then prints as 0. */
	if (*end == '\0') {
		*v = x + 0.0;
		return 0;
	}
	if (parse_unit(end, &got) < 0)
		return rail_fail("'%s': unknown unit '%s'", s, end);
	if (memcmp(got.e, want.e, sizeof got.e) != 0) {
		char a[64], b[64];

		dim_name(&got, a, sizeof a);
		dim_name(&want, b, sizeof b);
		return rail_fail("'%s': unit '%s' is %s, expected %s (%s)", s, end,
		    a, unit, b);
	}
	*v = x * got.factor / want.factor + 0.0;
	/* Overflow, and underflow of a non-zero value to 0, are refused. */
	if (!isfinite(*v) || (*v == 0 && x != 0))
		return rail_fail("'%s' is out of range", s);
	return 0;
}

/* The SI name of a dimension: a named unit where one is usual. */
static int
si_name(const struct dim *d, char *out, size_t size)
{
	static const struct { int e[NDIM]; const char *name; } named[] = {
		{ { 1, 0, -2, 0, 0 }, "m s-2" }, { { 1, 0, -1, 0, 0 }, "m s-1" },
		{ { 1, 0, 0, 0, 0 }, "m" }, { { -1, 1, -2, 0, 0 }, "Pa" },
		{ { 1, 1, -2, 0, 0 }, "N" }, { { 0, 0, 0, 1, 0 }, "V" },
		{ { 0, 0, 0, 0, 1 }, "A" }, { { 0, 0, 0, 0, 0 }, "1" },
	};
	static const char *sym[NDIM] = { "kg", "m", "s", "V", "A" };
	static const int order[NDIM] = { 1, 0, 2, 3, 4 };
	size_t i, used = 0;
	int k, w;

	for (i = 0; i < sizeof named / sizeof named[0]; i++)
		if (memcmp(named[i].e, d->e, sizeof d->e) == 0) {
			if ((size_t)snprintf(out, size, "%s", named[i].name) >=
			    size)
				return rail_fail("unit name too long");
			return 0;
		}
	out[0] = '\0';
	for (i = 0; i < NDIM; i++) {
		k = order[i];
		if (d->e[k] == 0)
			continue;
		w = d->e[k] == 1 ? snprintf(out + used, size - used, "%s%s",
		    used ? " " : "", sym[i]) : snprintf(out + used, size - used,
		    "%s%s%d", used ? " " : "", sym[i], d->e[k]);
		if (w < 0 || (size_t)w >= size - used)
			return rail_fail("unit name too long");
		used += (size_t)w;
	}
	return 0;
}

int
rail_signal_unit(const char *s, double *factor, char *si, size_t size)
{
	char in[128], out[160];
	struct uterms u;
	struct dim d;
	const char *sym;
	size_t n, len, o = 0, i;
	long ex;
	int bare, rc;

	while (*s == ' ')
		s++;
	n = strlen(s);
	while (n > 0 && s[n - 1] == ' ')
		n--;
	if (n >= 2 && ((s[0] == '[' && s[n - 1] == ']') ||
	    (s[0] == '(' && s[n - 1] == ')'))) {
		s++;
		n -= 2;
	}
	/* Superscript powers (U+00B2, U+00B3) as digits. */
	for (i = 0, len = 0; i < n && len + 1 < sizeof in; i++) {
		if ((unsigned char)s[i] == 0xc2 && i + 1 < n &&
		    ((unsigned char)s[i + 1] == 0xb2 ||
		    (unsigned char)s[i + 1] == 0xb3)) {
			in[len++] = (unsigned char)s[i + 1] == 0xb2 ? '2' : '3';
			i++;
		} else
			in[len++] = s[i];
	}
	if (i < n)
		return rail_fail("unit '%.40s...': too long", s);
	in[len] = '\0';
	if (len == 0)
		return rail_fail("empty unit");
	/* The terms again, with g (not kg) as gn, then parsed as quantities'
	 * units are. */
	u.p = in;
	u.div = u.any = 0;
	while ((rc = next_term(&u, &sym, &len, &ex, &bare)) > 0) {
		const char *gpos = NULL;

		/* As rail_unit_square: no m0, no bare '^'. */
		if (ex == 0 || bare) {
			rc = -1;
			break;
		}
		if (len >= 1 && sym[len - 1] == 'g' &&
		    !(len == 2 && sym[0] == 'k') &&
		    parse_symbol(sym, len, &d) == 0)
			gpos = sym + len;
		{
			int w = snprintf(out + o, sizeof out - o, "%s%.*s%s",
			    o ? " " : "", (int)(gpos ? (size_t)(gpos - sym) :
			    len), sym, gpos ? "n" : "");

			if (w < 0 || (size_t)w >= sizeof out - o)
				return rail_fail("unit '%s': too long", in);
			o += (size_t)w;
		}
		if (ex != 1 || bare) {
			int w = snprintf(out + o, sizeof out - o, "%ld", ex);

			if (w < 0 || (size_t)w >= sizeof out - o)
				return rail_fail("unit '%s': too long", in);
			o += (size_t)w;
		}
	}
	if (rc < 0 || !u.any || parse_unit(out, &d) < 0)
		return rail_fail("'%s' is not a unit (symbols m g gn t s min h "
		    "Hz N Pa J W rad V A, prefixes G M k c m u n; g is "
		    "standard gravity)", in);
	*factor = d.factor;
	return si_name(&d, si, size);
}

const char *
rail_unit_quantity(const char *si)
{
	static const char *const q[][2] = {
		{ "m s-2", "acceleration" }, { "m s-1", "velocity" },
		{ "m", "displacement" }, { "N", "force" }, { "Pa", "pressure" },
		{ "1", "strain" }, { "V", "voltage" },
	};
	size_t i;

	for (i = 0; i < sizeof q / sizeof q[0]; i++)
		if (strcmp(si, q[i][0]) == 0)
			return q[i][1];
	return NULL;
}

/* "ms-2" and "ms^-1" read as milliseconds: per metre and second was
 * meant, as Bruel & Kjaer data sheets write "mV/ms-2". */
static int
reads_milliseconds(const char *per)
{
	while (*per == ' ' || *per == '(' || *per == '[')
		per++;
	return strncmp(per, "ms", 2) == 0 && (per[2] == '-' ||
	    (per[2] == '^' && per[3] == '-'));
}

int
rail_sensitivity_parse(const char *s, double *v, char *si, size_t size)
{
	char num[64];
	const char *slash;
	double volts, per;
	size_t n;

	if ((slash = strchr(s, '/')) == NULL)
		return rail_fail("'%s' is not a sensitivity: give volts per "
		    "unit, e.g. 100mV/gn or 10.2mV/(m/s2)", s);
	n = (size_t)(slash - s);
	if (n >= sizeof num)
		return rail_fail("'%.40s...': too long", s);
	memcpy(num, s, n);
	num[n] = '\0';
	if (rail_quantity_parse(num, "V", &volts) < 0)
		return rail_fail("sensitivity '%s': %s (volts per unit, e.g. "
		    "100mV/gn)", s, rail_error());
	if (rail_signal_unit(slash + 1, &per, si, size) < 0)
		return rail_fail("sensitivity '%s': %s", s, rail_error());
	/* Volts per a quantity a rail sensor measures, or it is a typo that
	 * scales the PSD by powers of ten ("mV/ms-2" is per ms^-2). */
	if (rail_unit_quantity(si) == NULL) {
		if (reads_milliseconds(slash + 1))
			return rail_fail("sensitivity '%s': per '%s' reads as "
			    "%s ('ms' is milliseconds), which is no quantity a "
			    "rail sensor measures: for metres per second "
			    "squared write %s/(m s-2) or %s/(m/s2)", s,
			    slash + 1, si, num, num);
		return rail_fail("sensitivity '%s': per '%s' reads as %s, which "
		    "is no quantity a rail sensor measures (acceleration m s-2, "
		    "velocity m s-1, displacement m, force N, pressure Pa, "
		    "strain 1, voltage V)", s, slash + 1, si);
	}
	if (!(volts > 0))
		return rail_fail("sensitivity '%s' must be positive", s);
	/* volts / (1 unit) = volts / (per SI units) */
	*v = volts / per;
	if (!isfinite(*v) || *v == 0)
		return rail_fail("sensitivity '%s' is out of range", s);
	return 0;
}

int
rail_speed_parse(const char *s, double *v)
{
	double x;

	if (rail_quantity_parse(s, "1", &x) == 0) {
		if (x == 0) {
			*v = 0;
			return 0;
		}
		return rail_fail("'%s' has no unit: give a unit: %gkm/h or "
		    "%.3gm/s", s, x, x / 3.6);
	}
	return rail_quantity_parse(s, "m/s", v);
}

int
rail_list_parse(const char *s, const char *unit, double **out, size_t *n)
{
	char *copy, *p, *q;
	double *v = NULL;
	size_t cnt = 1, i = 0;

	*out = NULL;
	*n = 0;
	if (s == NULL || *s == '\0')
		return rail_fail("empty list");
	for (p = (char *)s; *p; p++)
		if (*p == ',')
			cnt++;
	if (cnt > RAIL_LIST_MAX)
		return rail_fail("list of more than %u values", RAIL_LIST_MAX);
	if ((copy = rail_strdup(s)) == NULL)
		return -1;
	if ((v = rail_calloc(cnt, sizeof *v)) == NULL) {
		free(copy);
		return -1;
	}
	for (p = copy; ; p = q + 1) {
		q = strchr(p, ',');
		if (q)
			*q = '\0';
		if (rail_quantity_parse(p, unit, &v[i]) < 0) {
			free(copy);
			free(v);
			return -1;
		}
		i++;
		if (q == NULL)
			break;
	}
	free(copy);
	*out = v;
	*n = i;
	return 0;
}

/* Split "a:b[:c]" into at most three parts; returns the count or -1. */
static int
split_colon(const char *s, char parts[3][128])
{
	int k = 0;
	const char *p = s;

	for (;;) {
		const char *q = strchr(p, ':');
		size_t len = q ? (size_t)(q - p) : strlen(p);

		if (k == 3 || len >= 128)
			return -1;
		memcpy(parts[k], p, len);
		parts[k][len] = '\0';
		k++;
		if (q == NULL)
			break;
		p = q + 1;
	}
	return k;
}

/*
 * The exponent e of the last digit of the shortest decimal that reads back
 * as x (0.3 gives -1, 1250 gives 1); INT_MAX for 0, which fixes no digit.
 */
static int
last_digit_exponent(double x)
{
	char buf[40], *e, *p;
	int prec, exp10, digits;

	if (x == 0)
		return INT_MAX;
	for (prec = 0; prec < 17; prec++) {
		snprintf(buf, sizeof buf, "%.*e", prec, x);
		if (strtod(buf, NULL) == x)
			break;
	}
	e = strchr(buf, 'e');
	exp10 = atoi(e + 1);
	/* Trailing zeros of the mantissa fix no digit. */
	for (p = e - 1, digits = prec; digits > 0 && *p == '0'; p--)
		digits--;
	return exp10 - digits;
}

/*
 * Point i of the grid: lo + i step, or the double nearest to the decimal
 * it stands for when that decimal is unambiguous.  The decimal has its last
 * digit where the shorter of lo and step has theirs (quantum 10^q), and is
 * taken only when it has at most 15 significant digits (so that it names
 * one double) and lies within a few ulps of lo + i step, the rounding of
 * the sum and product.  0.3:0.9:0.3 thus gives 0.9, not 0.8999999999999999;
 * a step of 0.1234567890123456 (16 digits) is left alone.
 */
static double
ulp(double a)
{
	return nextafter(a, INFINITY) - a;
}

static double
grid_point(double lo, double step, size_t i, int q)
{
	static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
	    1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
	    1e19, 1e20, 1e21, 1e22 };
	double ist = (double)i * step, x = lo + ist, big, y;
	char buf[400];
	int dec = q < 0 ? -q : 0;

	big = fmax(fmax(fabs(lo), fabs(ist)), fabs(x));
	/* Over 15 significant digits down to the quantum: ambiguous. */
	if (!(fabs(x) < 1e15 * pow(10, -dec)))
		return x + 0.0;
	if (dec < (int)(sizeof p10 / sizeof p10[0])) {
		/* The decimal as an integer count of 10^-dec (below 1e15, so
		 * exact) over an exact power of ten: IEEE division rounds it
		 * as strtod would.  x 10^dec is off by at most 0.11, so the
		 * count differs from the printed decimal's only where x is
		 * half a quantum from the grid, and then neither is taken. */
		y = nearbyint(x * p10[dec]) / p10[dec] + 0.0;
	} else {
		snprintf(buf, sizeof buf, "%.*f", dec, x);
		y = strtod(buf, NULL) + 0.0;
	}
	return fabs(y - x) <= 4 * ulp(big) ? y : x + 0.0;
}

int
rail_grid_parse(const char *s, const char *unit, double **out, size_t *n)
{
	char parts[3][128];
	double lo, hi, step, span, tol;
	double *v;
	size_t i, cnt;
	int k, q, qs;

	*out = NULL;
	*n = 0;
	if (s == NULL || strchr(s, ':') == NULL)
		return rail_list_parse(s, unit, out, n);
	if (strchr(s, ',') != NULL)
		return rail_fail("'%s': use LO:HI:STEP or a comma list, not both", s);
	if ((k = split_colon(s, parts)) != 3)
		return rail_fail("'%s': expected LO:HI:STEP", s);
	if (rail_quantity_parse(parts[0], unit, &lo) < 0 ||
	    rail_quantity_parse(parts[1], unit, &hi) < 0 ||
	    rail_quantity_parse(parts[2], unit, &step) < 0)
		return -1;
	if (!(step > 0))
		return rail_fail("'%s': STEP must be positive", s);
	if (hi < lo)
		return rail_fail("'%s': HI is below LO", s);
	span = floor((hi - lo) / step);
	if (span + 1 > RAIL_LIST_MAX)
		return rail_fail("'%s': more than %u points", s, RAIL_LIST_MAX);
	q = last_digit_exponent(lo);
	qs = last_digit_exponent(step);
	if (qs < q)
		q = qs;
	/* A few ulps of the end: rounding, not a point off the grid. */
	tol = 4 * ulp(fmax(fabs(hi), fabs(lo)));
	cnt = (size_t)span + 1;
	/* The quotient may round either way: the last point is the largest
	 * one not beyond HI by more than rounding. */
	while (cnt > 1 && grid_point(lo, step, cnt - 1, q) > hi + tol)
		cnt--;
	while (cnt < RAIL_LIST_MAX && grid_point(lo, step, cnt, q) <= hi + tol)
		cnt++;
	if ((v = rail_calloc(cnt, sizeof *v)) == NULL)
		return -1;
	for (i = 0; i < cnt; i++)
		v[i] = grid_point(lo, step, i, q);
	/* HI itself when it lies on the grid within rounding. */
	if (fabs(v[cnt - 1] - hi) <= tol)
		v[cnt - 1] = hi;
	/* A step below the resolution of the doubles there (30 at 4e21)
	 * would repeat a point. */
	for (i = 1; i < cnt; i++)
		if (!(v[i] > v[i - 1])) {
			rail_fail("'%s': STEP is below the resolution of "
			    "numbers near %g", s, v[i]);
			free(v);
			return -1;
		}
	*out = v;
	*n = cnt;
	return 0;
}

int
rail_band_parse(const char *s, const char *unit, double *lo, double *hi)
{
	char parts[3][128];

	if (s == NULL || split_colon(s, parts) != 2)
		return rail_fail("'%s': expected LO:HI", s ? s : "");
	if (rail_quantity_parse(parts[0], unit, lo) < 0 ||
	    rail_quantity_parse(parts[1], unit, hi) < 0)
		return -1;
	if (!(*lo < *hi))
		return rail_fail("'%s': LO must be below HI", s);
	return 0;
}

/* Symbols accepted for naming a unit only (no dimension in the parser). */
static const char *naming_only[] = { "V", "A" };

static int
known_symbol(const char *s, size_t len)
{
	struct dim d;
	size_t i, j, pl;

	if (parse_symbol(s, len, &d) == 0)
		return 1;
	for (i = 0; i < sizeof naming_only / sizeof naming_only[0]; i++) {
		if (strlen(naming_only[i]) == len &&
		    strncmp(s, naming_only[i], len) == 0)
			return 1;
		for (j = 0; j < sizeof prefixes / sizeof prefixes[0]; j++) {
			pl = strlen(prefixes[j].p);
			if (len == pl + strlen(naming_only[i]) &&
			    strncmp(s, prefixes[j].p, pl) == 0 &&
			    strncmp(s + pl, naming_only[i], len - pl) == 0)
				return 1;
		}
	}
	return 0;
}

int
rail_unit_square(const char *unit, char *out, size_t size)
{
	struct {
		char sym[16];
		long e;
	} t[16];
	struct uterms u = { unit, 0, 0 };
	size_t nt = 0, i, used = 0, len;
	const char *start;
	long ex;
	int w, bare, rc;

	if (unit == NULL || *unit == '\0')
		goto bad;
	while ((rc = next_term(&u, &start, &len, &ex, &bare)) > 0) {
		/* Stricter than a quantity's unit: no m0, no bare '^'. */
		if (len >= sizeof t[0].sym || !known_symbol(start, len) ||
		    bare || ex == 0)
			goto bad;
		if (len == 1 && *start == '1')
			continue;
		for (i = 0; i < nt; i++)
			if (strlen(t[i].sym) == len &&
			    strncmp(t[i].sym, start, len) == 0)
				break;
		if (i == nt) {
			if (nt == sizeof t / sizeof t[0])
				goto bad;
			memcpy(t[nt].sym, start, len);
			t[nt].sym[len] = '\0';
			t[nt++].e = 0;
		}
		t[i].e += ex;
	}
	if (rc < 0 || !u.any)
		goto bad;
	out[0] = '\0';
	for (i = 0; i < nt; i++) {
		if (t[i].e == 0)
			continue;
		w = snprintf(out + used, size - used, "%s%s%ld", used ? " " : "",
		    t[i].sym, 2 * t[i].e);
		if (w < 0 || (size_t)w >= size - used)
			return rail_fail("unit '%s': too long", unit);
		used += (size_t)w;
	}
	if (used == 0) {
		if (size < 2)
			return rail_fail("unit '%s': too long", unit);
		snprintf(out, size, "1");
	}
	return 0;
bad:
	return rail_fail("'%s' is not a unit: use symbols m g t s min h Hz N Pa "
	    "J W rad V A, with a prefix G M k c m u n, powers m2 or m^2, "
	    "products 'm s-2' and '/' (m/s^2, m/s/s), or 1", unit ? unit : "");
}
