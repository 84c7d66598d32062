/*
 * The calibration of a recording's channels: the factor that takes each
 * selected channel's samples to a physical value, and that value's SI
 * unit, from railwelch(1)'s --scale, --unit, --sensitivity and
 * --full-scale (one value for every channel, or one per channel), from
 * the full scale a sound file states, or from a text header's unit.
 * Messages name those options, as the tools give them.
 */
#ifndef RAIL_CALIB_H
#define RAIL_CALIB_H

#include <stddef.h>

#include "recording.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Room for an SI unit, with its terminating NUL. */
#define RAIL_CAL_UNIT_SIZE 48

/* A value in SI with its SI unit ("1": none). */
typedef struct {
	double v;
	char si[RAIL_CAL_UNIT_SIZE];
} rail_cal_value;

typedef enum {
	RAIL_CAL_UNIT,		/* --unit: a unit (g, mV, m/s2) */
	RAIL_CAL_SENSITIVITY,	/* --sensitivity: 100mV/gn, 10.2mV/(m s-2) */
	RAIL_CAL_FULL_SCALE	/* --full-scale: 5V, 200m/s2, or a number */
} rail_cal_kind;

/*
 * A comma-separated list of values of kind (a comma inside parentheses
 * belongs to the unit: "10.2mV/(m,s-2)" is not two).  A unit is converted
 * to SI as rail_signal_unit converts it (g is standard gravity); a full
 * scale without a unit is in unit 1.  *v (allocated, *n values) on
 * success; -1 with a message (without the option's name), *v and *n
 * untouched.
 */
int rail_cal_parse(rail_cal_kind kind, const char *s, rail_cal_value **v,
    size_t *n);

/*
 * A text header's unit (its header, units row or preamble: "m/s²",
 * "[g]", "mV"; LabVIEW's default label "Volts" as V) in SI, as --unit is
 * converted: 1 with the factor in *f and the SI unit in si, or 0 for
 * NULL or a unit the signal-unit parser does not know (the samples then
 * stay as they are, in unit 1).
 */
int rail_cal_header_unit(const char *given, double *f, char *si,
    size_t size);

/* The calibration options, each list empty (n 0) when not given. */
typedef struct {
	const double *scale;		/* --scale: factors to m s-2 */
	size_t nscale;
	const rail_cal_value *unit;	/* --unit */
	size_t nunit;
	const rail_cal_value *sens;	/* --sensitivity, in V per unit */
	size_t nsens;
	const rail_cal_value *fsc;	/* --full-scale */
	size_t nfsc;
} rail_calibration;

/*
 * The options together, before any recording, for nchan channels
 * selected by number or name (0: all, unknown yet): --full-scale and
 * --sensitivity exclude --scale and --unit, and a list has one value or
 * one per channel, and with --sensitivity a full scale has a unit (5V, not
 * a bare 5).  -1 with a message: a usage error.
 */
int rail_calibration_check(const rail_calibration *c, size_t nchan);

/*
 * The factor scale[j] and the unit unit[j] of each of the nsel selected
 * channels of r: from --scale (in m s-2), or the physical value of full
 * scale (--full-scale, or the one the file states) divided by a
 * sensitivity in volts per unit, or times a --unit.  Samples of a sound
 * file are relative to full scale; of a text table, as written (in the
 * header's unit, else volts for --sensitivity alone).  -1 with a message.
 */
int rail_calibrate(const rail_recording *r, const rail_calibration *c,
    size_t nsel, double *scale, char (*unit)[RAIL_CAL_UNIT_SIZE]);

#ifdef __cplusplus
}
#endif

#endif
