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

int
main(void)
{
	double *v, lo, hi;
	size_t n;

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
