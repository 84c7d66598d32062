/*
 * The calibration (calib.h) against values worked by hand: sensitivities
 * in volts per SI unit (10.2 mV/(m s-2) is 0.0102 V per m s-2; 100 mV/gn
 * is 0.1 / 9.80665 V per m s-2, gn being 9.80665 m s-2 exactly), Bruel &
 * Kjaer's "mV/ms-2" refused (it reads per millisecond squared), full
 * scales with and without a unit, lists with a comma inside parentheses,
 * a text header's units, the options checked together, and each
 * selected channel's factor and unit from a WAV file (written here with
 * libsndfile) and a CSV table with units in its header.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sndfile.h>

#include "calib.h"
#include "rail.h"
#include "recording.h"
#include "unit.h"

#define GN 9.80665

static void
parse_checks(void)
{
	rail_cal_value *v = NULL;
	size_t n = 0;

	CHECK(rail_cal_parse(RAIL_CAL_SENSITIVITY, "10.2mV/(m s-2)", &v,
	    &n) == 0 && n == 1, "10.2mV/(m s-2) parses as one sensitivity");
	if (n == 1) {
		CHECK_CLOSE(v[0].v, 0.0102, 1e-15, 0, "10.2mV/(m s-2) is 0.0102 "
		    "V per m s-2");
		CHECK(strcmp(v[0].si, "m s-2") == 0, "... per m s-2 (%s)",
		    v[0].si);
	}
	free(v);
	v = NULL;
	n = 7;
	CHECK(rail_cal_parse(RAIL_CAL_SENSITIVITY, "10.2mV/ms-2", &v, &n) < 0 &&
	    v == NULL && n == 7, "B&K's 10.2mV/ms-2 is refused, nothing "
	    "returned");
	CHECK(strstr(rail_error(), "milliseconds") != NULL &&
	    strstr(rail_error(), "10.2mV/(m s-2)") != NULL,
	    "... saying 'ms' is milliseconds and what to write (%s)",
	    rail_error());
	/* Two per channel, the first with a comma inside its parentheses
	 * read as part of the unit, which is then no unit. */
	CHECK(rail_cal_parse(RAIL_CAL_SENSITIVITY, "100mV/gn,10.2mV/(m/s2)",
	    &v, &n) == 0 && n == 2, "a per-channel list of two sensitivities");
	if (n == 2) {
		CHECK_CLOSE(v[0].v, 0.1 / GN, 1e-15, 0, "100mV/gn is 0.1/9.80665 "
		    "V per m s-2");
		CHECK_CLOSE(v[1].v, 0.0102, 1e-15, 0, "10.2mV/(m/s2) is 0.0102 V "
		    "per m s-2");
		CHECK(strcmp(v[0].si, "m s-2") == 0 &&
		    strcmp(v[1].si, "m s-2") == 0, "both per m s-2");
	}
	free(v);
	v = NULL;
	CHECK(rail_cal_parse(RAIL_CAL_SENSITIVITY, "10mV/(m,s-2)", &v, &n) <
	    0 && strstr(rail_error(), "'10mV/(m,s-2)'") != NULL,
	    "a comma inside parentheses is not a list separator "
	    "(10mV/(m,s-2) is one bad value: %s)", rail_error());
	CHECK(rail_cal_parse(RAIL_CAL_FULL_SCALE, "5V,200m/s2,2.5", &v,
	    &n) == 0 && n == 3, "full scales: volts, a physical value, a "
	    "number");
	if (n == 3) {
		CHECK(v[0].v == 5 && strcmp(v[0].si, "V") == 0, "5V is 5 V");
		CHECK(v[1].v == 200 && strcmp(v[1].si, "m s-2") == 0,
		    "200m/s2 is 200 m s-2 (%g %s)", v[1].v, v[1].si);
		CHECK(v[2].v == 2.5 && strcmp(v[2].si, "1") == 0,
		    "2.5 is 2.5 in unit 1");
	}
	free(v);
	v = NULL;
	CHECK(rail_cal_parse(RAIL_CAL_FULL_SCALE, "5V,0V", &v, &n) < 0 &&
	    strcmp(rail_error(), "'0V' is not a positive value") == 0,
	    "a full scale of 0 is refused (%s)", rail_error());
	CHECK(rail_cal_parse(RAIL_CAL_FULL_SCALE, "-1", &v, &n) < 0,
	    "a negative full scale is refused");
	CHECK(rail_cal_parse(RAIL_CAL_UNIT, "g,mV", &v, &n) == 0 && n == 2 &&
	    v[0].v == GN && strcmp(v[0].si, "m s-2") == 0 &&
	    fabs(v[1].v - 1e-3) <= 1e-18 && strcmp(v[1].si, "V") == 0,
	    "units: g is 9.80665 m s-2, mV is 0.001 V");
	free(v);
	v = NULL;
	CHECK(rail_cal_parse(RAIL_CAL_UNIT, "g,", &v, &n) < 0,
	    "an empty item is refused (%s)", rail_error());
}

static void
header_checks(void)
{
	double f = 0;
	char si[RAIL_CAL_UNIT_SIZE];

	CHECK(rail_cal_header_unit("m/s²", &f, si, sizeof si) == 1 && f == 1 &&
	    strcmp(si, "m s-2") == 0, "header unit m/s² is m s-2");
	CHECK(rail_cal_header_unit("g", &f, si, sizeof si) == 1 && f == GN &&
	    strcmp(si, "m s-2") == 0, "header unit g is standard gravity");
	CHECK(rail_cal_header_unit("Volts", &f, si, sizeof si) == 1 && f == 1 &&
	    strcmp(si, "V") == 0, "LabVIEW's Volts is V");
	CHECK(rail_cal_header_unit("volt", &f, si, sizeof si) == 1 &&
	    strcmp(si, "V") == 0, "volt is V");
	CHECK(rail_cal_header_unit("mV", &f, si, sizeof si) == 1 &&
	    fabs(f - 1e-3) <= 1e-18 && strcmp(si, "V") == 0, "mV is 0.001 V");
	rail_error_clear();
	CHECK(rail_cal_header_unit("furlongs", &f, si, sizeof si) == 0 &&
	    rail_error()[0] == '\0', "an unknown header unit is none, "
	    "without an error left behind");
	CHECK(rail_cal_header_unit(NULL, &f, si, sizeof si) == 0,
	    "no header unit is none");
}

static void
check_checks(void)
{
	static const double two[] = { 2, 3 };
	static const rail_cal_value one = { 5, "V" };
	rail_calibration c;

	memset(&c, 0, sizeof c);
	CHECK(rail_calibration_check(&c, 0) == 0, "no options are fine");
	c.scale = two;
	c.nscale = 2;
	CHECK(rail_calibration_check(&c, 3) < 0 && strcmp(rail_error(),
	    "--scale: 2 factors for 3 channels") == 0,
	    "two factors for three channels: %s", rail_error());
	CHECK(rail_calibration_check(&c, 2) == 0, "two factors for two");
	c.fsc = &one;
	c.nfsc = 1;
	CHECK(rail_calibration_check(&c, 2) < 0 && strstr(rail_error(),
	    "not with --scale or --unit") != NULL,
	    "--full-scale with --scale: %s", rail_error());
	memset(&c, 0, sizeof c);
	c.sens = &one;
	c.nsens = 1;
	CHECK(rail_calibration_check(&c, 5) == 0, "one sensitivity for five");
	c.nsens = 2;
	c.sens = (const rail_cal_value[]){ { 1, "V" }, { 2, "V" } };
	CHECK(rail_calibration_check(&c, 3) < 0 && strcmp(rail_error(),
	    "--unit, --sensitivity, --full-scale: one value or one per "
	    "channel (3)") == 0, "two sensitivities for three channels: %s",
	    rail_error());
	CHECK(rail_calibration_check(&c, 0) == 0, "two for all the channels: "
	    "checked per file");
}

/* A 2-channel 16-bit WAV of n frames. */
static int
write_wav(const char *path, int n)
{
	SF_INFO info;
	SNDFILE *sf;
	short *x = calloc(2 * (size_t)n, sizeof *x);
	int i;

	memset(&info, 0, sizeof info);
	info.samplerate = 1000;
	info.channels = 2;
	info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
	if (x == NULL || (sf = sf_open(path, SFM_WRITE, &info)) == NULL) {
		free(x);
		return -1;
	}
	for (i = 0; i < 2 * n; i++)
		x[i] = (short)(1000 * ((i / 2) % 7));
	sf_writef_short(sf, x, n);
	sf_close(sf);
	free(x);
	return 0;
}

/* The factors and units of both channels of path under c. */
static int
calib_of(const char *path, const rail_calibration *c, double *scale,
    char (*unit)[RAIL_CAL_UNIT_SIZE])
{
	rail_recording_opts ro;
	rail_recording *r;
	int rc;

	rail_recording_opts_init(&ro);
	if ((r = rail_recording_open(path, &ro)) == NULL)
		return -2;
	rc = rail_recording_select(r, NULL, 0, NULL, 0) < 0 ? -2 :
	    rail_calibrate(r, c, 2, scale, unit);
	rail_recording_close(r);
	return rc;
}

static void
recording_checks(const char *dir)
{
	char wav[512], csv[512], unit[2][RAIL_CAL_UNIT_SIZE];
	double scale[2];
	rail_calibration c;
	rail_cal_value *fsc = NULL, *sens = NULL, *u = NULL;
	size_t nf, ns, nu;
	FILE *f;
	int i;

	snprintf(wav, sizeof wav, "%s/two.wav", dir);
	snprintf(csv, sizeof csv, "%s/two.csv", dir);
	if (write_wav(wav, 200) < 0 || (f = fopen(csv, "w")) == NULL) {
		printf("Bail out! cannot write %s\n", dir);
		exit(1);
	}
	fprintf(f, "Zeit [s],MP1 [g],MP2 [mV]\r\n");
	for (i = 0; i < 200; i++)
		fprintf(f, "%.3f,%d,%d\r\n", i / 1000.0, i % 5, i % 3);
	fclose(f);
	rail_cal_parse(RAIL_CAL_FULL_SCALE, "5V", &fsc, &nf);
	rail_cal_parse(RAIL_CAL_SENSITIVITY, "100mV/gn,10.2mV/(m s-2)", &sens,
	    &ns);
	rail_cal_parse(RAIL_CAL_UNIT, "g", &u, &nu);

	memset(&c, 0, sizeof c);
	CHECK(calib_of(wav, &c, scale, unit) == 0 && scale[0] == 1 &&
	    scale[1] == 1 && strcmp(unit[0], "1") == 0,
	    "a WAV without options: relative to full scale, unit 1");
	c.fsc = fsc;
	c.nfsc = nf;
	c.sens = sens;
	c.nsens = ns;
	CHECK(calib_of(wav, &c, scale, unit) == 0, "a WAV: 5 V full scale, a "
	    "sensitivity per channel");
	CHECK_CLOSE(scale[0], 5 / (0.1 / GN), 1e-14, 0, "channel 1: 5 V / "
	    "(100 mV/gn) = 490.3325 m s-2 at full scale");
	CHECK_CLOSE(scale[1], 5 / 0.0102, 1e-14, 0, "channel 2: 5 V / "
	    "(10.2 mV/(m s-2)) = 490.196... m s-2");
	CHECK(strcmp(unit[0], "m s-2") == 0 && strcmp(unit[1], "m s-2") == 0,
	    "both in m s-2");
	c.fsc = NULL;
	c.nfsc = 0;
	CHECK(calib_of(wav, &c, scale, unit) == -1 && strstr(rail_error(),
	    "give --full-scale") != NULL, "a WAV's sensitivity needs a full "
	    "scale: %s", rail_error());
	c.sens = NULL;
	c.nsens = 0;
	c.unit = u;
	c.nunit = nu;
	CHECK(calib_of(csv, &c, scale, unit) == 0 && scale[0] == GN &&
	    scale[1] == GN && strcmp(unit[1], "m s-2") == 0,
	    "a CSV with --unit g: both 9.80665 m s-2, the header's units "
	    "replaced");
	c.unit = NULL;
	c.nunit = 0;
	CHECK(calib_of(csv, &c, scale, unit) == 0 && scale[0] == GN &&
	    strcmp(unit[0], "m s-2") == 0 && fabs(scale[1] - 1e-3) <= 1e-18 &&
	    strcmp(unit[1], "V") == 0,
	    "a CSV's header units: [g] is 9.80665 m s-2, [mV] 0.001 V");
	c.fsc = fsc;
	c.nfsc = nf;
	CHECK(calib_of(csv, &c, scale, unit) == -1 && strstr(rail_error(),
	    "not relative to a full scale") != NULL, "no full scale for a "
	    "text table: %s", rail_error());
	c.fsc = NULL;
	c.nfsc = 0;
	c.sens = sens;
	c.nsens = ns;
	CHECK(calib_of(csv, &c, scale, unit) == -1 && strcmp(rail_error(),
	    "--sensitivity: the samples are in m s-2, not volts") == 0,
	    "a sensitivity for values in g: %s", rail_error());
	c.sens = (const rail_cal_value[]){ { 1, "V" }, { 2, "V" }, { 3, "V" } };
	c.nsens = 3;
	c.fsc = fsc;
	c.nfsc = nf;
	CHECK(calib_of(wav, &c, scale, unit) == -1 && strcmp(rail_error(),
	    "--sensitivity: 3 values for 2 channels") == 0,
	    "three sensitivities for two channels: %s", rail_error());
	unlink(wav);
	unlink(csv);
	free(fsc);
	free(sens);
	free(u);
}

int
main(void)
{
	char dir[] = "/tmp/rail-calib.XXXXXX";

	if (mkdtemp(dir) == NULL) {
		printf("Bail out! mkdtemp\n");
		return 1;
	}
	parse_checks();
	header_checks();
	check_checks();
	recording_checks(dir);
	rmdir(dir);
	return unit_done();
}
