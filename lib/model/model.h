/*
 * The track/vehicle model of the reference paper (§3–5, Appendix A), used by
 * railmodel, railmatch and railsynth.  All quantities SI; frequencies in Hz
 * at this interface, angular inside.  This header is the contract between
 * the modules; the implementation lives in params.c, receptance.c,
 * vehicle.c, coupling.c and interference.c.
 */
#ifndef RAIL_MODEL_H
#define RAIL_MODEL_H

#include <stddef.h>

/* A complex double: C99's double complex, and in C++ std::complex<double>,
 * which has its layout (C++11 26.4), so that a C++ program calls the model
 * with its own complex numbers. */
#ifdef __cplusplus
#include <complex>
typedef std::complex<double> rail_complex;
#else
#include <complex.h>
typedef double complex rail_complex;
/* glibc's <complex.h> defines CMPLX for GCC only; clang has the builtin. */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif
#endif

#include "rail.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
	/* Track, Table 1: an infinite Timoshenko beam on a damped foundation. */
	double EI, GA, kappa, rhoA, rhoI, s, eta_s, eta_rail;
	/* The fastener spacing, for the pinned-pinned resonance (pinned.c). */
	double d;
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
/* One override, "NAME=VALUE", with the names of railmodel(1). */
int rail_params_set(rail_params *p, const char *assignment);
/* Several overrides, the FRA classes first: a class sets fra_Av and
 * fra_Oc, and an explicit fra_Av or fra_Oc then holds whatever the order
 * of the assignments. */
int rail_params_set_all(rail_params *p, const char *const *sets, size_t n);
/* Refuse impossible values (negative stiffness, class out of 1-6, ...). */
int rail_params_check(const rail_params *p);
/*
 * Possible but implausible values: the next parameter from *pos on that
 * lies outside the range of real tracks and vehicles (railmodel(1),
 * PLAUSIBLE VALUES), described in msg with the likely mistake ("s = 40
 * N/m2 is 10^6 below any track: did you mean 40MN/m2?"); 1, or 0 when
 * no parameter from *pos on is implausible.  Start with *pos = 0.
 */
int rail_params_implausible(const rail_params *p, size_t *pos, char *msg,
    size_t size);
/* The range of real tracks and vehicles (SI) of the parameter of that name,
 * as in that table: 0, or -1 (no message) for a name the table lacks. */
int rail_params_plausible_range(const char *name, double *lo, double *hi);

/* What made rail_params_build fail: the data (the defaults or a file:
 * missing, unreadable, malformed, or values impossible together), or the
 * assignments (malformed, or the values they make impossible). */
typedef enum {
	RAIL_PARAMS_OK,
	RAIL_PARAMS_BAD_DATA,
	RAIL_PARAMS_BAD_SET
} rail_params_fault;

/*
 * The one loading sequence of every tool that takes --track, --vehicle and
 * --set: the defaults (Tables 1, 2, FRA class 6), then the track file,
 * then the vehicle file (each a path or a preset, NULL for none), then the
 * n assignments (rail_params_set_all: FRA classes first), then
 * rail_params_check.  0, or -1 with a message and *fault: the messages of
 * files name them, "parameters: ..." when the files' values are impossible
 * together (and the assignments do not mend them); those of assignments
 * are rail_params_set_all's and rail_params_check's.
 */
int rail_params_build(rail_params *p, const char *track, const char *vehicle,
    const char *const *sets, size_t n, rail_params_fault *fault);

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
/* The same for neighbouring wheels only: the spacings across which a wave
 * travels from one wheel to the next with no wheel in between. */
int rail_layout_adjacent_spacings(const rail_layout *l, double max_m,
    double **sp, size_t *n);

/* Eq. 5: the four roots of N(k), labelled Im k1,k2 > 0 > Im k3,k4 and
 * k2,k4 the ones of larger |Re|.  -1 at or beyond the critical speed or
 * where a root reaches the real axis (no damping). */
int rail_poles(const rail_params *p, double f_hz, double speed,
    rail_complex k[4]);
/* Eq. 7: H(xi, omega) (m/N) at n distances, by residues. */
int rail_receptance(const rail_params *p, double f_hz, double speed,
    const double *xi, size_t n, rail_complex *H);

/* The kinds of prediction; the numbers are those of the kind column of
 * railmatch's summary (1 and 2 are kinds of measured peak there). */
typedef enum {
	RAIL_PRED_INTERFERENCE = 0,
	RAIL_PRED_PINNED_PINNED = 3
} rail_pred_kind;

/* One predicted interference frequency, Eq. 38 and 41; or, of kind
 * RAIL_PRED_PINNED_PINNED, the pinned-pinned resonance of mode `order`
 * over the fastener spacing `spacing_m`, with nan for eta_r_mag and
 * amplification. */
typedef struct {
	int order;
	double freq_hz;
	double spacing_m;
	double eta_r_mag;
	double amplification;	/* 1 / (1 - |eta_r|) */
	int kind;		/* RAIL_PRED_* */
} rail_prediction;

/* The frequencies in [flo, fhi] where Arg(eta_r) = 2 n pi for one spacing,
 * ascending; *out is allocated (free it).  The search walks the band, so
 * fhi is at most RAIL_PREDICT_MAX_HZ (the Nyquist frequency of a 96 kHz
 * recording, far above where a beam model of the track holds). */
#define RAIL_PREDICT_MAX_HZ 48000.0
/* and above this floor (below it the reflection is a static interaction
 * with no phase crossing; a band that ends below it is refused). */
#define RAIL_PREDICT_MIN_HZ 0.1
int rail_predict(const rail_params *p, double speed, double spacing_m,
    double flo, double fhi, rail_prediction **out, size_t *n);

/* The pinned-pinned frequency (Hz) of mode >= 1 of the rail between
 * fasteners span_m apart: the simply supported Timoshenko beam, undamped,
 * without the foundation (pinned.c). */
int rail_pinned_pinned(const rail_params *p, double span_m, int mode,
    double *f_hz);

/* PSD of the vertical rail acceleration at the first contact point
 * (m2 s-4 Hz-1) of the half vehicle at speed under uncorrelated FRA
 * excitation (Eq. 21 times omega^4), for railsynth --model. */
int rail_model_rail_accel_psd(const rail_params *p, double speed,
    const double *f_hz, size_t n, double *psd);
/* A corrugation, the profile amplitude sin(2 pi x / wavelength) under every
 * wheel of the half vehicle at speed: its frequency V / wavelength (Hz) and
 * the amplitude of the vertical rail acceleration it makes at the first
 * contact point (m s-2), for railsynth --corrugation. */
int rail_model_corrugation_accel(const rail_params *p, double speed,
    double wavelength, double amplitude, double *f_hz, double *accel);

/*
 * More of the model, for the tools and for programs that use librail
 * (what only its own files and tests use is in model_private.h).  Track,
 * receptance.c:
 */
/* Parameter enumeration for metadata, params.c: entry i of count, its SI
 * unit (UDUNITS) and value; NULL past the end. */
size_t rail_params_count(void);
/* The parameter of that name in *p, or NULL (fra_class is not one). */
double *rail_params_field(rail_params *p, const char *name);
const char *rail_params_entry(const rail_params *p, size_t i,
    const char **unit, double *value);

/* The critical speed (m/s) of the undamped track for a static load. */
double rail_critical_speed(const rail_params *p);
/* Poles and the wave amplitudes M(k_n)/N'(k_n) for rail_receptance_at. */
int rail_residues(const rail_params *p, double f_hz, double speed,
    rail_complex k[4], rail_complex res[4]);
rail_complex rail_receptance_at(const rail_complex k[4],
    const rail_complex res[4], double xi);
/* Decay rate (dB/m) of the wave of pole k: 20 log10(e) |Im k|. */
double rail_decay_db_m(rail_complex k);

/* Vehicle, vehicle.c: the 10-DOF half vehicle of Eq. 8 (its matrices in
 * model_private.h). */
/* Eq. 11-14: H_w = I_T H_v I_T^T, 4x4 row-major (m/N); f > 0. */
int rail_vehicle_wheel_frf(const rail_params *p, double f_hz,
    rail_complex *Hw);
/* The condensed wheel dynamic stiffness H_w^-1, 4x4 column-major; 1 where
 * it does not exist (undamped, at a resonance with the wheels held). */
int rail_vehicle_wheel_stiffness(const rail_params *p, double f_hz,
    rail_complex *S);
/* Appendix A: a free wheel, -1/(mw omega^2). */
rail_complex rail_free_wheel_frf(const rail_params *p, double f_hz);
/* The vehicle's four wheel positions (m, positive towards the front),
 * leading first: bogie centres at +-a, wheels at +-b about them (§4.1),
 * x = {a + b, a - b, -a + b, -a - b}. */
void rail_vehicle_wheels(const rail_params *p, double x[4]);

/* Coupling, coupling.c: wheels on the rail (Eq. 15-23). */
typedef enum {
	RAIL_EXC_UNCORRELATED,	/* B = I */
	RAIL_EXC_CORRELATED,	/* Eq. 23, the same profile under each wheel */
	RAIL_EXC_ACTIVE		/* only wheel `active` excited */
} rail_excitation;

typedef struct {
	size_t n;		/* number of wheels */
	const double *x;	/* positions (m), leading wheel first */
	int vehicle;		/* 1: the 10-DOF half vehicle (n = 4) */
	rail_excitation excitation;
	size_t active;		/* 0-based, for RAIL_EXC_ACTIVE */
	int moving_irregularity;	/* V = 0 in the receptances */
} rail_system;

/* One-sided PSD per Hz of the FRA profile seen at speed V (m2 Hz-1):
 * 2 pi S_r(omega/V)/V with S_r of Eq. 10. */
double rail_fra_psd_hz(const rail_params *p, double f_hz, double speed);
/*
 * At one frequency: K_d (n x n, row-major; may be NULL), the force PSDs
 * diag S_f (N2 Hz-1), the rail displacement PSDs diag S_Ut at the contact
 * points (m2 Hz-1) and the phase (rad) of each force relative to the
 * reference wheel (the active one, else wheel 1) -- any of them NULL.
 */
int rail_forces(const rail_params *p, const rail_system *sys, double speed,
    double f_hz, rail_complex *Kd, double *force_psd, double *rail_psd,
    double *phase);

/* Interference, interference.c, for a spacing L (Eq. 27, 32, 36, 24):
 * eta_i = H(-L) K_d, eta_r = H(L) H(-L) K_d^2 with the single-wheel K_d of
 * Eq. 27, and the denominator D^2 - H(L) H(-L) of Eq. 24-25. */
int rail_eta(const rail_params *p, double f_hz, double speed, double L,
    rail_complex *eta_i, rail_complex *eta_r, rail_complex *denom);
/* Arg(eta_r) unwrapped upwards from 1 Hz (as rail_predict does) at the n
 * ascending positive frequencies f_hz; the order of a prediction is
 * -phase / 2 pi there. */
int rail_eta_r_unwrapped(const rail_params *p, double speed, double L,
    const double *f_hz, size_t n, double *phase);

#ifdef __cplusplus
}
#endif

#endif
