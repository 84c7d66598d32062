/*
 * The calibration of a recording's channels (calib.h; railwelch(1),
 * Calibration).
 */
#include "calib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "quantity.h"
#include "rail.h"

/* --full-scale: volts or a number, or a physical value (200m/s2). */
static int
parse_full_scale(const char *p, rail_cal_value *c)
{
	char *end;
	double x;

	x = strtod(p, &end);
	if (end == p || !isfinite(x) || !(x > 0))
		return rail_fail("'%s' is not a positive value", p);
	while (*end == ' ')
		end++;
	if (*end == '\0') {
		c->v = x;
		snprintf(c->si, sizeof c->si, "1");
		return 0;
	}
	if (rail_signal_unit(end, &c->v, c->si, sizeof c->si) < 0)
		return -1;
	c->v *= x;
	return 0;
}

static int
parse_one(rail_cal_kind kind, const char *p, rail_cal_value *c)
{
	switch (kind) {
	case RAIL_CAL_UNIT:
		return rail_signal_unit(p, &c->v, c->si, sizeof c->si);
	case RAIL_CAL_SENSITIVITY:
		return rail_sensitivity_parse(p, &c->v, c->si, sizeof c->si);
	case RAIL_CAL_FULL_SCALE:
		return parse_full_scale(p, c);
	}
	return rail_fail("calibration: unknown kind %d", (int)kind);
}

int
rail_cal_parse(rail_cal_kind kind, const char *s, rail_cal_value **v,
    size_t *n)
{
	char *copy, *p, *q;
	rail_cal_value *l = NULL, *nl;
	size_t k = 0;
	int depth, last;

	if ((copy = rail_strdup(s)) == NULL)
		return -1;
	for (p = copy; ; p = q + 1) {
		/* A comma inside parentheses belongs to the unit. */
		for (q = p, depth = 0; *q != '\0' && (*q != ',' || depth > 0);
		    q++)
			depth += (*q == '(') - (*q == ')');
		last = *q == '\0';
		*q = '\0';
		if ((nl = rail_realloc(l, (k + 1) * sizeof *l)) == NULL ||
		    parse_one(kind, p, &nl[k]) < 0) {
			free(nl != NULL ? nl : l);
			free(copy);
			return -1;
		}
		l = nl;
		k++;
		if (last)
			break;
	}
	free(copy);
	*v = l;
	*n = k;
	return 0;
}

int
rail_cal_header_unit(const char *given, double *f, char *si, size_t size)
{
	if (given == NULL)
		return 0;
	if (strcasecmp(given, "volts") == 0 || strcasecmp(given, "volt") == 0)
		given = "V";
	if (rail_signal_unit(given, f, si, size) < 0) {
		rail_error_clear();
		return 0;
	}
	return 1;
}

int
rail_calibration_check(const rail_calibration *c, size_t nchan)
{
	size_t k;

	/* A bare number is a voltage or a value of the quantity: with a
	 * sensitivity, which one cannot be told (railwelch(1)). */
	for (k = 0; c->nsens > 0 && k < c->nfsc; k++)
		if (strcmp(c->fsc[k].si, "1") == 0)
			return rail_fail("--full-scale: %g without a unit is "
			    "ambiguous with --sensitivity: write the voltage "
			    "with its unit (%gV)", c->fsc[k].v, c->fsc[k].v);
	if (nchan > 0 && c->nscale > 1 && c->nscale != nchan)
		return rail_fail("--scale: %zu factors for %zu channels",
		    c->nscale, nchan);
	if ((c->nfsc > 0 || c->nsens > 0) && (c->nscale > 0 || c->nunit > 0))
		return rail_fail("--full-scale and --sensitivity give the scale "
		    "and the unit: not with --scale or --unit");
	if (nchan > 0 && ((c->nunit > 1 && c->nunit != nchan) ||
	    (c->nsens > 1 && c->nsens != nchan) ||
	    (c->nfsc > 1 && c->nfsc != nchan)))
		return rail_fail("--unit, --sensitivity, --full-scale: one value "
		    "or one per channel (%zu)", nchan);
	return 0;
}

/* The value of list l (n values) for channel j of nsel, or NULL. */
static const rail_cal_value *
cal_of(const rail_cal_value *l, size_t n, size_t j, size_t nsel,
    const char *opt)
{
	if (n == 0)
		return NULL;
	if (n != 1 && n != nsel) {
		rail_fail("%s: %zu values for %zu channel%s", opt, n, nsel,
		    nsel == 1 ? "" : "s");
		return NULL;
	}
	return &l[n == 1 ? 0 : j];
}

/* Selected channel j's header unit, when known, applied to *scale. */
static void
header_unit(const rail_recording *r, size_t j, double *scale, char *unit,
    size_t size)
{
	double f;
	char si[RAIL_CAL_UNIT_SIZE];

	if (rail_cal_header_unit(rail_recording_channel_unit(r,
	    rail_recording_selected(r, j)), &f, si, sizeof si)) {
		*scale *= f;
		snprintf(unit, size, "%s", si);
	}
}

/* What the values of channel j are before a sensitivity: a full scale
 * (given or stated) or as read; then the sensitivity, volts per unit. */
static int
sensitivity(const rail_recording *r, const rail_calibration *c, size_t j,
    size_t nsel, int has_stated, double *scale, char *unit, size_t size)
{
	const rail_cal_value *v;
	int sound = rail_recording_full_scale(r);

	/* A header's unit says what the values are. */
	if (!sound && c->nscale == 0)
		header_unit(r, j, scale, unit, size);
	if (sound && c->nfsc == 0 && !has_stated)
		return rail_fail("--sensitivity: a sound file's samples are "
		    "relative to full scale: give --full-scale (e.g. 5V)");
	if (strcmp(unit, "V") != 0 && strcmp(unit, "1") != 0)
		return rail_fail("--sensitivity: the samples are in %s, not "
		    "volts", unit);
	if ((v = cal_of(c->sens, c->nsens, j, nsel, "--sensitivity")) == NULL)
		return -1;
	*scale /= v->v;
	snprintf(unit, size, "%s", v->si);
	return 0;
}

int
rail_calibrate(const rail_recording *r, const rail_calibration *c,
    size_t nsel, double *scale, char (*unit)[RAIL_CAL_UNIT_SIZE])
{
	const rail_cal_value *v;
	rail_cal_value stated;
	int has_stated = 0, sound = rail_recording_full_scale(r);
	size_t j;

	if (sound && c->nscale == 0 && c->nfsc == 0 && c->nunit == 0)
		has_stated = rail_recording_stated_full_scale(r, &stated.v,
		    stated.si, sizeof stated.si);
	if (c->nscale > 1 && c->nscale != nsel)
		return rail_fail("--scale: %zu factors for %zu channel%s",
		    c->nscale, nsel, nsel == 1 ? "" : "s");
	for (j = 0; j < nsel; j++) {
		scale[j] = c->nscale ? c->scale[c->nscale == 1 ? 0 : j] : 1;
		snprintf(unit[j], sizeof unit[j], "%s", c->nscale ? "m s-2" :
		    "1");
		if (c->nfsc > 0) {
			if (!sound)
				return rail_fail("--full-scale: a text table's "
				    "values are not relative to a full scale");
			if ((v = cal_of(c->fsc, c->nfsc, j, nsel,
			    "--full-scale")) == NULL)
				return -1;
			scale[j] = v->v;
			snprintf(unit[j], sizeof unit[j], "%s", v->si);
		} else if (has_stated) {
			scale[j] = stated.v;
			snprintf(unit[j], sizeof unit[j], "%s", stated.si);
		}
		if (c->nsens > 0 && sensitivity(r, c, j, nsel, has_stated,
		    &scale[j], unit[j], sizeof unit[j]) < 0)
			return -1;
		if (c->nunit > 0) {
			if ((v = cal_of(c->unit, c->nunit, j, nsel,
			    "--unit")) == NULL)
				return -1;
			scale[j] *= v->v;
			snprintf(unit[j], sizeof unit[j], "%s", v->si);
		} else if (!sound && c->nscale == 0 && c->nsens == 0)
			header_unit(r, j, &scale[j], unit[j], sizeof unit[j]);
	}
	return 0;
}
