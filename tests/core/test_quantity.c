/* Quantities with units, grids, lists and bands (SPEC §1). */
#include <stdlib.h>
#include <string.h>

#include "../unit.h"
#include "quantity.h"
#include "rail.h"
#include "sha256.h"

static void
q(const char *s, const char *unit, double want)
{
	double v = NAN;
	int rc = rail_quantity_parse(s, unit, &v);

	CHECK(rc == 0 && fabs(v - want) <= 1e-12 * fabs(want),
	    "%s as %s = %.17g (got %.17g, %s)", s, unit, want, v,
	    rc ? rail_error() : "");
}

static void
bad(const char *s, const char *unit, const char *needle)
{
	double v;
	int rc = rail_quantity_parse(s, unit, &v);

	CHECK(rc == -1 && strstr(rail_error(), needle) != NULL,
	    "'%s' as %s refused (%s)", s, unit, rail_error());
}

/* The grid s is exactly want[0 .. n-1]. */
static void
grid_is(const char *s, const char *unit, size_t n, const double *want)
{
	double *v = NULL;
	size_t got = 0, i;
	int rc = rail_grid_parse(s, unit, &v, &got), same = rc == 0 && got == n;

	for (i = 0; same && i < n; i++)
		same = v[i] == want[i] && signbit(v[i]) == signbit(want[i]);
	CHECK(same, "grid %s: %zu points exactly as strtod reads the decimals "
	    "(%s)", s, n, rc ? rail_error() : "");
	if (!same && rc == 0)
		for (i = 0; i < got; i++)
			printf("#   v[%zu] = %.17g%s\n", i, v[i],
			    i < n ? "" : " (extra)");
	free(v);
}

/* A signal's unit: its factor to SI and SI name. */
static void
sig(const char *s, double factor, const char *si)
{
	double f = NAN;
	char name[64] = "";
	int rc = rail_signal_unit(s, &f, name, sizeof name);

	CHECK(rc == 0 && fabs(f - factor) <= 1e-15 * factor &&
	    strcmp(name, si) == 0, "signal unit '%s' = %.17g %s (got %.17g "
	    "%s, %s)", s, factor, si, f, name, rc ? rail_error() : "");
}

static void
speeds(void)
{
	double v = NAN;

	CHECK(rail_speed_parse("60km/h", &v) == 0 && v == 60 / 3.6,
	    "speed 60km/h");
	CHECK(rail_speed_parse("16.7m/s", &v) == 0 && v == 16.7,
	    "speed 16.7m/s");
	CHECK(rail_speed_parse("0", &v) == 0 && v == 0, "speed 0 needs no unit");
	CHECK(rail_speed_parse("60", &v) < 0 && strcmp(rail_error(),
	    "'60' has no unit: give a unit: 60km/h or 16.7m/s") == 0,
	    "speed 60 without a unit refused (%s)", rail_error());
	CHECK(rail_speed_parse("60kg", &v) < 0, "speed in kg refused");
}

static void
signal_units(void)
{
	double v = NAN;
	char si[64];

	/* Standard gravity: CGPM 1901, exactly 9.80665 m s-2. */
	q("1gn", "m/s2", 9.80665);
	q("2mgn", "m s-2", 2 * 9.80665e-3);
	q("3g", "kg", 3e-3);		/* g stays the gram in quantities */
	q("5V", "V", 5);
	q("250mV", "V", 0.25);
	bad("5V", "m", "unit 'V' is");
	sig("g", 9.80665, "m s-2");
	sig("[g]", 9.80665, "m s-2");
	sig("mg", 9.80665e-3, "m s-2");
	sig("gn", 9.80665, "m s-2");
	sig("m/s\xc2\xb2", 1, "m s-2");
	sig("(m/s^2)", 1, "m s-2");
	sig("mm/s", 1e-3, "m s-1");
	sig("kPa", 1e3, "Pa");
	sig("mV", 1e-3, "V");
	sig("kg", 1, "kg");
	sig("1", 1, "1");
	sig("kN/m", 1e3, "kg s-2");
	CHECK(rail_signal_unit("furlong", &v, si, sizeof si) < 0,
	    "unknown signal unit refused");
	CHECK(rail_signal_unit("m0", &v, si, sizeof si) < 0, "m0 refused");
	CHECK(rail_sensitivity_parse("100mV/gn", &v, si, sizeof si) == 0 &&
	    fabs(v - 0.1 / 9.80665) < 1e-17 && strcmp(si, "m s-2") == 0,
	    "100mV/gn = %.17g V per m s-2", v);
	CHECK(rail_sensitivity_parse("10.2mV/(m/s2)", &v, si, sizeof si) == 0 &&
	    fabs(v - 0.0102) < 1e-17 && strcmp(si, "m s-2") == 0,
	    "10.2mV/(m/s2) = %.17g V per m s-2", v);
	CHECK(rail_sensitivity_parse("50mV/Pa", &v, si, sizeof si) == 0 &&
	    fabs(v - 0.05) < 1e-17 && strcmp(si, "Pa") == 0, "50mV/Pa");
	CHECK(rail_sensitivity_parse("100mV", &v, si, sizeof si) < 0,
	    "a sensitivity needs a '/'");
	CHECK(rail_sensitivity_parse("100m/gn", &v, si, sizeof si) < 0,
	    "a sensitivity is in volts");
}

int
main(void)
{
	double *v, lo, hi;
	size_t n;

	speeds();
	signal_units();
	q("60km/h", "m/s", 60.0 / 3.6);
	q("16.667", "m/s", 16.667);
	q("2.5m", "m", 2.5);
	q("40MN/m", "N/m", 40e6);
	q("66.67 MN/m2", "N/m2", 66.67e6);
	q("10kHz", "Hz", 1e4);
	q("6.42MN m2", "N m2", 6.42e6);
	q("250 ms", "s", 0.25);
	q("1.5e9 N/m", "N/m", 1.5e9);
	q("894kg", "kg", 894);
	q("3", "1", 3);
	q("120 cm", "m", 1.2);
	bad("60km", "m/s", "expected m/s");
	bad("60 furlongs", "m", "unknown unit");
	bad("fast", "m/s", "not a number");
	bad("", "m", "empty");
	bad("1e999", "m", "out of range");
	bad("nan", "m", "finite");
	bad("5 m/", "m", "unknown unit");
	bad("0x10", "m/s", "not a decimal number");
	bad("-0X1p3", "m", "not a decimal number");
	bad("1e-400", "m/s", "out of range");
	bad("infinity", "m", "finite");

	CHECK(rail_grid_parse("400:1000:100", "Hz", &v, &n) == 0 && n == 7 &&
	    v[0] == 400 && v[6] == 1000, "inclusive grid");
	free(v);
	CHECK(rail_grid_parse("0:1:0.1", "Hz", &v, &n) == 0 && n == 11 &&
	    fabs(v[10] - 1) < 1e-15, "inclusive grid with an inexact step");
	free(v);
	/* Grid points are the doubles nearest to the decimals meant, where
	 * lo + i step lies within a few ulps of one. */
	grid_is("0.3:0.9:0.3", "Hz", 3, (const double[]){ 0.3, 0.6, 0.9 });
	grid_is("0:1:0.1", "Hz", 11, (const double[]){ 0, 0.1, 0.2, 0.3, 0.4,
	    0.5, 0.6, 0.7, 0.8, 0.9, 1 });
	grid_is("0.1:0.7:0.3", "Hz", 3, (const double[]){ 0.1, 0.4, 0.7 });
	grid_is("0.001:0.005:0.001", "m", 5, (const double[]){ 0.001, 0.002,
	    0.003, 0.004, 0.005 });
	grid_is("1.1:1.5:0.1", "m", 5, (const double[]){ 1.1, 1.2, 1.3, 1.4,
	    1.5 });
	grid_is("100Hz:0.5kHz:0.1kHz", "Hz", 5, (const double[]){ 100, 200,
	    300, 400, 500 });
	grid_is("1:11:3", "Hz", 4, (const double[]){ 1, 4, 7, 10 });
	grid_is("-0.3:0.3:0.1", "m", 7, (const double[]){ -0.3, -0.2, -0.1, 0,
	    0.1, 0.2, 0.3 });
	CHECK(rail_grid_parse("-1:1:0.1", "m", &v, &n) == 0 && n == 21 &&
	    v[10] == 0 && !signbit(v[10]) && v[20] == 1,
	    "-1:1:0.1: 0 (not -0, nor 1e-16) in the middle, 1 at the end");
	free(v);
	/* Steps with more digits than a double resolves are not touched. */
	{
		double st = strtod("0.1234567890123456", NULL);
		size_t i;
		int same = 1;

		CHECK(rail_grid_parse("0:1:0.1234567890123456", "1", &v, &n) ==
		    0 && n == 9, "0:1:0.1234567890123456: 9 points (got %zu)", n);
		for (i = 0; i < n; i++)
			same &= v[i] == (double)i * st;
		CHECK(same, "0:1:0.1234567890123456: the points are i step, "
		    "undistorted");
		free(v);
		st = 60 / 3.6 / 7;
		CHECK(rail_grid_parse("0:60km/h:8.571428571428571km/h", "m/s",
		    &v, &n) == 0 && n == 8, "a km/h grid: 8 points (got %zu)", n);
		for (i = 0, same = 1; i + 1 < n; i++)
			same &= fabs(v[i] - (double)i * st) <= 4e-16 * 60 / 3.6;
		CHECK(same && n == 8 && v[7] == 60 / 3.6,
		    "a km/h grid: points i step, the end exactly 60 km/h "
		    "(%.17g)", n == 8 ? v[7] : NAN);
		free(v);
	}
	/* The end is in the grid when it lies on it within rounding only. */
	grid_is("0:0.9999999999999:1", "Hz", 1, (const double[]){ 0 });
	grid_is("0:2.9999999999999996:1", "Hz", 4, (const double[]){ 0, 1, 2,
	    2.9999999999999996 });
	grid_is("0:3.0000000000000004:1", "Hz", 4, (const double[]){ 0, 1, 2,
	    3.0000000000000004 });
	grid_is("0:0.30000000000000004:0.1", "Hz", 4, (const double[]){ 0,
	    0.1, 0.2, 0.30000000000000004 });
	grid_is("0:0.29999999999999:0.1", "Hz", 3, (const double[]){ 0, 0.1,
	    0.2 });
	grid_is("5:5:1", "Hz", 1, (const double[]){ 5 });
	/* Negative zero is 0. */
	{
		double z = 1;

		CHECK(rail_quantity_parse("-0", "m/s", &z) == 0 && z == 0 &&
		    !signbit(z), "-0 is 0, not -0");
		z = 1;
		CHECK(rail_quantity_parse("-0km/h", "m/s", &z) == 0 && z == 0 &&
		    !signbit(z), "-0km/h is 0, not -0");
		CHECK(rail_list_parse("-0,-0.0e3", "m", &v, &n) == 0 && n == 2 &&
		    !signbit(v[0]) && !signbit(v[1]), "a list of -0 is of 0");
		free(v);
		CHECK(rail_band_parse("-0:10", "Hz", &lo, &hi) == 0 &&
		    !signbit(lo), "a band from -0 starts at 0");
	}
	CHECK(rail_grid_parse("1kHz,2kHz", "Hz", &v, &n) == 0 && n == 2 &&
	    v[1] == 2000, "comma list");
	free(v);
	CHECK(rail_grid_parse("10:1:1", "Hz", &v, &n) == -1, "reversed grid refused");
	CHECK(rail_grid_parse("0:1e12:1", "Hz", &v, &n) == -1, "huge grid refused");
	CHECK(rail_grid_parse("0:1:0", "Hz", &v, &n) == -1, "zero step refused");
	CHECK(rail_grid_parse("0:1:2:3", "Hz", &v, &n) == -1, "four parts refused");
	CHECK(rail_band_parse("400:1000", "Hz", &lo, &hi) == 0 && lo == 400 &&
	    hi == 1000, "band");
	CHECK(rail_band_parse("1000:400", "Hz", &lo, &hi) == -1, "reversed band refused");
	CHECK(rail_list_parse("1,,2", "1", &v, &n) == -1, "empty list item refused");

	/* FIPS 180-4 examples. */
	{
		rail_sha256 c;
		char hex[65];

		rail_sha256_init(&c);
		rail_sha256_update(&c, "abc", 3);
		rail_sha256_hex(&c, hex);
		CHECK(strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0,
		    "sha256(abc)");
		rail_sha256_init(&c);
		rail_sha256_update(&c, "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 56);
		rail_sha256_hex(&c, hex);
		CHECK(strcmp(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1") == 0,
		    "sha256 of the two-block message");
		rail_sha256_init(&c);
		char a[1000];
		memset(a, 'a', sizeof a);
		for (int i = 0; i < 1000; i++)
			rail_sha256_update(&c, a, sizeof a);
		rail_sha256_hex(&c, hex);
		CHECK(strcmp(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0") == 0,
		    "sha256 of a million 'a'");
	}
	/* rail_unit_square: the UDUNITS form of a squared unit. */
	{
		static const char *cases[][2] = {
			{ "m s-2", "m2 s-4" }, { "m/s^2", "m2 s-4" },
			{ "m/s2", "m2 s-4" }, { "m/s/s", "m2 s-4" },
			{ "g", "g2" }, { "V", "V2" }, { "mV", "mV2" },
			{ "1", "1" }, { "m", "m2" }, { "um", "um2" },
			{ "m*s^-2", "m2 s-4" }, { "N m-2", "N2 m-4" },
			{ "m s-1 s-1", "m2 s-4" }, { "m m-1", "1" },
		};
		static const char *bad[] = { "m s-2 garbage!", "", "furlong",
			"m/", "/s", "m^", "m s-0", "m s-99", "m//s", "m!" };
		char u2[64];
		size_t i;

		for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
			CHECK(rail_unit_square(cases[i][0], u2, sizeof u2) == 0 &&
			    strcmp(u2, cases[i][1]) == 0, "unit square '%s' -> "
			    "'%s' (got '%s')", cases[i][0], cases[i][1], u2);
		for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
			CHECK(rail_unit_square(bad[i], u2, sizeof u2) == -1 &&
			    strstr(rail_error(), "not a unit") != NULL,
			    "unit '%s' refused (%s)", bad[i], rail_error());
		CHECK(rail_unit_square("m s-2", u2, 4) == -1,
		    "a result too long for the buffer is refused");
	}
	return unit_done();
}
