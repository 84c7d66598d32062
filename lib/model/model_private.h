/*
 * The model's internals that its files share and its tests call: not
 * installed, not part of librail's interface (model.h is).
 */
#ifndef RAIL_MODEL_PRIVATE_H
#define RAIL_MODEL_PRIVATE_H

#include "model.h"

/* Track, receptance.c. */
/* Coefficients c[0..4] of N(k) and m[0..2] of M(k) (Eq. 4-5). */
void rail_quartic(const rail_params *p, double f_hz, double speed,
    double complex c[5], double complex m[3]);
/* The four roots of c[4] k^4 + ... + c[0] (c[4] != 0), polished. */
int rail_quartic_roots(const double complex c[5], double complex r[4]);
/* Poles and the coefficients they are roots of. */
int rail_poles_coef(const rail_params *p, double f_hz, double speed,
    double complex k[4], double complex c[5], double complex m[3]);

/* Vehicle, vehicle.c: the 10-DOF half vehicle of Eq. 8 (DOFs: body bounce,
 * body pitch, bogie 1 bounce and pitch, bogie 2 bounce and pitch, wheels
 * 1-4, leading first; displacements positive downwards).  Row-major 10x10. */
#define RAIL_VEHICLE_NDOF 10
void rail_vehicle_matrices(const rail_params *p, double *m, double *c,
    double *k);
/* rail_vehicle_wheel_stiffness by a chosen route, for tests: AUTO is the
 * modal sum of the sprung part (one eigen-decomposition per vehicle) with
 * the 6x6 LU where that cannot serve; MODAL returns 2 where it cannot; LU
 * never tries it. */
typedef enum {
	RAIL_CONDENSE_AUTO,
	RAIL_CONDENSE_MODAL,
	RAIL_CONDENSE_LU
} rail_condense;
int rail_vehicle_wheel_stiffness_how(const rail_params *p, double f_hz,
    double complex *S, rail_condense how);

#endif
