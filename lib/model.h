/*
 * The track/vehicle model of the reference paper (§3–5, Appendix A), used by
 * railmodel, railmatch and railsynth.  All quantities SI; frequencies in Hz
 * at this interface, angular inside.  This header is the contract between
 * the modules; the implementation lives in params.c, receptance.c,
 * vehicle.c, coupling.c and interference.c.
 */
#ifndef RAIL_MODEL_H
#define RAIL_MODEL_H

#include <complex.h>
#include <stddef.h>

#include "rail.h"

typedef struct {
	/* Track, Table 1: an infinite Timoshenko beam on a damped foundation. */
	double EI, GA, kappa, rhoA, rhoI, s, eta_s, eta_rail;
	/* Vehicle, Table 2: the 10-DOF half vehicle. */
	double mb, Jb, mt, Jt, mw, a, b, k1, c1, k2, c2, kc;
	/* Irregularity, Eq. 10 (FRA): class 1-6 sets the three constants. */
	int fra_class;
	double fra_k, fra_Av, fra_Oc;
} rail_params;

/* Path of a data file or preset ("track-viaduct" or a path); searched in
 * $RAILTOOLS_DATA, the installed data folder, then the source tree. */
int rail_data_path(const char *name, char *buf, size_t size);
/* Table 1, Table 2 and FRA class 6, from the files in data/. */
int rail_params_default(rail_params *p);
/* Read "NAME = VALUE" lines (units allowed) of a parameter file into p. */
int rail_params_load(rail_params *p, const char *path);
/* One override, "NAME=VALUE", with SPEC §5's names. */
int rail_params_set(rail_params *p, const char *assignment);
/* Refuse impossible values (negative stiffness, class out of 1-6, ...). */
int rail_params_check(const rail_params *p);

/* Wheel positions along the train (m), from a train file or preset. */
typedef struct {
	char *name;
	double *x;
	size_t n;
} rail_layout;

int rail_layout_load(rail_layout *l, const char *file_or_preset);
void rail_layout_free(rail_layout *l);
/* The distinct positive spacings between any two wheels up to max_m,
 * ascending, merged within 1 mm. */
int rail_layout_spacings(const rail_layout *l, double max_m, double **sp,
    size_t *n);

/* Eq. 5: the four roots of N(k), labelled Im k1,k2 > 0 > Im k3,k4 and
 * k2,k4 the ones of larger |Re|.  -1 at or beyond the critical speed or
 * where a root reaches the real axis (no damping). */
int rail_poles(const rail_params *p, double f_hz, double speed,
    double complex k[4]);
/* Eq. 7: H(xi, omega) (m/N) at n distances, by residues. */
int rail_receptance(const rail_params *p, double f_hz, double speed,
    const double *xi, size_t n, double complex *H);

/* One predicted interference frequency, Eq. 38 and 41. */
typedef struct {
	int order;
	double freq_hz;
	double spacing_m;
	double eta_r_mag;
	double amplification;	/* 1 / (1 - |eta_r|) */
} rail_prediction;

/* The frequencies in [flo, fhi] where Arg(eta_r) = 2 n pi for one spacing,
 * ascending; *out is allocated (free it). */
int rail_predict(const rail_params *p, double speed, double spacing_m,
    double flo, double fhi, rail_prediction **out, size_t *n);

/* PSD of the vertical rail acceleration at the first contact point
 * (m2 s-4 Hz-1) of the half vehicle at speed under uncorrelated FRA
 * excitation (Eq. 21 times omega^4), for railsynth --model. */
int rail_model_rail_accel_psd(const rail_params *p, double speed,
    const double *f_hz, size_t n, double *psd);

#endif
