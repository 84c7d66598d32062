/*
 * The vehicle of the reference paper, §4.1-4.2: a half car body on two
 * bogies, each on two wheels, rigid bodies joined by spring-dampers
 * (primary k1, c1 per wheel, secondary k2, c2 per bogie), 10 DOFs, Eq. 8.
 * Displacements are positive downwards like the rail's; a pitch theta
 * moves the point at x (positive towards the front) by x theta.
 */
#include "model.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#define N RAIL_VEHICLE_NDOF

enum { ZB, TB, ZT1, TT1, ZT2, TT2, ZW1 };

/* Add the element of one spring (stiffness or damping v) whose elongation
 * is g . u to the matrix a. */
static void
add_spring(double *a, const double *g, double v)
{
	int i, j;

	for (i = 0; i < N; i++)
		for (j = 0; j < N; j++)
			a[i * N + j] += v * g[i] * g[j];
}

void
rail_vehicle_matrices(const rail_params *p, double *m, double *c, double *k)
{
	double g[N];
	int j, w;

	memset(m, 0, N * N * sizeof *m);
	memset(c, 0, N * N * sizeof *c);
	memset(k, 0, N * N * sizeof *k);
	m[ZB * N + ZB] = p->mb;
	m[TB * N + TB] = p->Jb;
	m[ZT1 * N + ZT1] = m[ZT2 * N + ZT2] = p->mt;
	m[TT1 * N + TT1] = m[TT2 * N + TT2] = p->Jt;
	for (w = 0; w < 4; w++)
		m[(ZW1 + w) * (N + 1)] = p->mw;
	for (j = 0; j < 2; j++) {
		int zt = j ? ZT2 : ZT1, tt = j ? TT2 : TT1;
		double xa = j ? -p->a : p->a;

		/* Secondary suspension: bogie centre against the body at xa. */
		memset(g, 0, sizeof g);
		g[zt] = 1;
		g[ZB] = -1;
		g[TB] = -xa;
		add_spring(k, g, p->k2);
		add_spring(c, g, p->c2);
		/* Primary suspensions: wheels against the bogie at +-b. */
		for (w = 0; w < 2; w++) {
			double xb = w ? -p->b : p->b;

			memset(g, 0, sizeof g);
			g[ZW1 + 2 * j + w] = 1;
			g[zt] = -1;
			g[tt] = -xb;
			add_spring(k, g, p->k1);
			add_spring(c, g, p->c1);
		}
	}
}

/* The matrices depend on the vehicle only: the last ones, kept. */
static void
vehicle_cached(const rail_params *p, const double **m, const double **c,
    const double **k)
{
	static _Thread_local double key[12], cm[N * N], cc[N * N], ck[N * N];
	static _Thread_local int have;
	double v[12];

	v[0] = p->mb;
	v[1] = p->Jb;
	v[2] = p->mt;
	v[3] = p->Jt;
	v[4] = p->mw;
	v[5] = p->a;
	v[6] = p->b;
	v[7] = p->k1;
	v[8] = p->c1;
	v[9] = p->k2;
	v[10] = p->c2;
	v[11] = p->kc;
	if (!have || memcmp(v, key, sizeof v) != 0) {
		rail_vehicle_matrices(p, cm, cc, ck);
		memcpy(key, v, sizeof v);
		have = 1;
	}
	*m = cm;
	*c = cc;
	*k = ck;
}

int
rail_vehicle_wheel_frf(const rail_params *p, double f_hz, double complex *Hw)
{
	const double *m, *c, *k;
	double w = 2 * M_PI * f_hz;
	lapack_complex_double a[N * N], x[N * 4];
	lapack_int ipiv[N];
	int i, j;

	if (!(f_hz > 0) || !isfinite(f_hz))
		return rail_fail("vehicle FRF at %g Hz: the frequency must be "
		    "positive (the vehicle is free at 0 Hz)", f_hz);
	vehicle_cached(p, &m, &c, &k);
	/* Column-major -m w^2 + i w c + k; the matrix is symmetric anyway. */
	for (i = 0; i < N; i++)
		for (j = 0; j < N; j++)
			a[j * N + i] = -m[i * N + j] * w * w +
			    I * w * c[i * N + j] + k[i * N + j];
	memset(x, 0, sizeof x);
	for (j = 0; j < 4; j++)
		x[j * N + ZW1 + j] = 1;
	/* Only the wheel columns of H_v are needed: solve for four of them. */
	if (LAPACKE_zgesv(LAPACK_COL_MAJOR, N, 4, a, N, ipiv, x, N) != 0)
		return rail_fail("vehicle FRF at %g Hz: singular dynamic "
		    "stiffness", f_hz);
	/* Eq. 14: H_w = I_T H_v I_T^T, the wheel rows of those columns. */
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			Hw[i * 4 + j] = x[j * N + ZW1 + i];
	return 0;
}

/* Entry ij of the dynamic stiffness -m w^2 + i w c + k, row-major. */
static inline double complex
dyn(const double *m, const double *c, const double *k, int ij, double w,
    double w2)
{
	return CMPLX(k[ij] - m[ij] * w2, w * c[ij]);
}

/*
 * The condensation of Eq. 11-14 written as the wheel dynamic stiffness
 * S = H_w^-1 (4x4, column-major): with the sprung DOFs (body, bogies) a
 * and the wheels w, D = -m w^2 + i w c + k, S = D_ww - D_wa D_aa^-1 D_aw.
 * One 6x6 LU with four right-hand sides instead of the 10x10 system; the
 * unblocked LAPACK factorisation, which suits matrices this small.
 * Returns 1 (not an error) where D_aa is singular -- an undamped vehicle
 * exactly at a resonance with its wheels held -- for the caller to take
 * the 10x10 route.
 */
#define NA ZW1

int
rail_vehicle_wheel_stiffness(const rail_params *p, double f_hz,
    double complex *S)
{
	const double *m, *c, *k;
	double w = 2 * M_PI * f_hz, w2 = w * w;
	lapack_complex_double a[NA * NA], x[NA * 4];
	double complex dwa[4 * NA];
	lapack_int ipiv[NA];
	int i, j, l;

	if (!(f_hz > 0) || !isfinite(f_hz))
		return rail_fail("vehicle FRF at %g Hz: the frequency must be "
		    "positive (the vehicle is free at 0 Hz)", f_hz);
	vehicle_cached(p, &m, &c, &k);
	/* D_aa and D_aw column-major, D_wa row-major. */
	for (i = 0; i < NA; i++) {
		for (j = 0; j < NA; j++)
			a[j * NA + i] = dyn(m, c, k, i * N + j, w, w2);
		for (j = 0; j < 4; j++) {
			x[j * NA + i] = dyn(m, c, k, i * N + ZW1 + j, w, w2);
			dwa[j * NA + i] = dyn(m, c, k, (ZW1 + j) * N + i, w, w2);
		}
	}
	if (LAPACKE_zgetf2_work(LAPACK_COL_MAJOR, NA, NA, a, NA, ipiv) != 0)
		return 1;
	LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', NA, 4, a, NA, ipiv, x, NA);
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++) {
			double complex s = dyn(m, c, k, (ZW1 + i) * N + ZW1 + j,
			    w, w2), d, xl;

			for (l = 0; l < NA; l++) {
				if ((d = dwa[i * NA + l]) == 0)
					continue;
				xl = x[j * NA + l];
				s -= CMPLX(creal(d) * creal(xl) - cimag(d) * cimag(xl),
				    creal(d) * cimag(xl) + cimag(d) * creal(xl));
			}
			S[j * 4 + i] = s;
		}
	return 0;
}

double complex
rail_free_wheel_frf(const rail_params *p, double f_hz)
{
	double w = 2 * M_PI * f_hz;

	return -1 / (p->mw * w * w);
}
