/*
 * Quantities on the command line: an SI number, or a number with a unit
 * ("60km/h", "2.5m", "40MN/m", "10kHz", "66.67 MN/m2").  The unit expected
 * is named in the same syntax; the result is always in SI.
 */
#ifndef RAIL_QUANTITY_H
#define RAIL_QUANTITY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest list or grid the parsers build, so a typo cannot ask for 1e12. */
#define RAIL_LIST_MAX 10000000u

/* Parse s as a quantity of the dimension of `unit` ("m/s", "Hz", "N/m",
 * "1" or "" for a pure number); 0 and *v in SI, or -1 with a message. */
int rail_quantity_parse(const char *s, const char *unit, double *v);
/*
 * A signal's unit, as a header, a units row or --unit writes it ("m/s2",
 * "m/s\xc2\xb2", "[g]", "mg", "Pa", "mV", "1"): the factor that takes a
 * value in it to SI, and the SI unit in UDUNITS form into si ("m s-2",
 * "Pa", "V", "m s-1"; size bytes).  Here, unlike UDUNITS, the symbol g
 * (with a prefix other than k) is standard gravity, 9.80665 m s-2, as
 * accelerometer data sheets write it; gn is standard gravity everywhere.
 * One pair of enclosing brackets or parentheses is dropped, and the
 * superscripts \xc2\xb2 and \xc2\xb3 are read as powers.  0, or -1 with
 * a message.
 */
int rail_signal_unit(const char *s, double *factor, char *si, size_t size);

/*
 * A sensitivity "100mV/gn", "10.2mV/(m/s2)", "50mV/Pa": volts per unit
 * of a physical quantity, whose unit (read as rail_signal_unit reads it,
 * after the first '/') gives si; *v in V per SI unit.  0, or -1.
 */
int rail_sensitivity_parse(const char *s, double *v, char *si, size_t size);
/*
 * The quantity a rail sensor measures in the SI unit si (as
 * rail_signal_unit writes it): "acceleration" (m s-2), "velocity",
 * "displacement", "force", "pressure", "strain" (1), "voltage"; NULL for
 * any other unit ("s-2": a typo such as "ms-2" for "m s-2").  A
 * sensitivity must be per one of them.
 */
const char *rail_unit_quantity(const char *si);

/*
 * A speed, which must have a unit ("60km/h", "16.7m/s"): nothing tells
 * 60 m/s from 60 km/h, and a bare number was once read as m/s (216 km/h).
 * A bare 0 is accepted.  0 and *v in m/s, or -1: "'60' has no unit: give
 * a unit: 60km/h or 16.7m/s".
 */
int rail_speed_parse(const char *s, double *v);
/* "LO:HI:STEP" (inclusive; STEP > 0) or "A,B,C" or a single value. */
int rail_grid_parse(const char *s, const char *unit, double **v, size_t *n);
/* "A,B,C": a comma-separated list of at least one quantity. */
int rail_list_parse(const char *s, const char *unit, double **v, size_t *n);
/* "LO:HI" with LO < HI. */
int rail_band_parse(const char *s, const char *unit, double *lo, double *hi);

/*
 * The square of a unit, in UDUNITS symbols, into out: "m s-2" and "m/s^2"
 * give "m2 s-4", "g" "g2", "1" "1".  The unit is checked with the grammar
 * of rail_quantity_parse (its symbols, plus V and A for naming only);
 * -1 with a message listing what is accepted.
 */
int rail_unit_square(const char *unit, char *out, size_t size);

#ifdef __cplusplus
}
#endif

#endif
