/*
 * The vehicle of the reference paper, §4.1-4.2: a half car body on two
 * bogies, each on two wheels, rigid bodies joined by spring-dampers
 * (primary k1, c1 per wheel, secondary k2, c2 per bogie), 10 DOFs, Eq. 8.
 * Displacements are positive downwards like the rail's; a pitch theta
 * moves the point at x (positive towards the front) by x theta.
 */
#include "model_private.h"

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
rail_vehicle_wheels(const rail_params *p, double x[4])
{
	x[0] = p->a + p->b;
	x[1] = p->a - p->b;
	x[2] = -p->a + p->b;
	x[3] = -p->a - p->b;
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

/* The matrices depend on the vehicle only: the last ones, kept, and a
 * count of the rebuilds for what is derived from them. */
static _Thread_local unsigned long vehicle_generation;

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
		vehicle_generation++;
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
 */
#define NA ZW1
#define NS (2 * NA)

/*
 * D_aa^-1 in modal form.  With lambda = i w, D_aa = K + lambda C +
 * lambda^2 M (the sprung DOFs with the wheels held), and the first-order
 * form A = [0 I; -M^-1 K  -M^-1 C] = V diag(mu_r) V^-1 (12x12), the
 * upper right block of (lambda - A)^-1 is D_aa^-1 M, so
 *	D_aa^-1 = sum_r u_r v_r^T / (lambda - mu_r),
 *	u_r = V[0:6][r], v_r^T = (V^-1)[r][6:12] M^-1,
 * and, from V V^-1 = I and A's upper right block I,
 *	sum_r u_r v_r^T = 0,  sum_r mu_r u_r v_r^T = M^-1.
 * D_wa = K_wa + lambda C_wa (no mass couples a wheel to a bogie); dividing
 * the polynomial D_wa u_r v_r^T D_aw by lambda - mu_r and summing with
 * those two identities leaves
 *	D_wa D_aa^-1 D_aw = C_wa M^-1 C_aw + sum_r p_r q_r^T / (lambda - mu_r),
 *	p_r = D_wa(mu_r) u_r,  q_r = D_wa(mu_r) v_r,
 * a sum of rank-one residues that falls off at high frequency instead of
 * a difference of growing terms.  S then costs about 200 complex products
 * a frequency against a 6x6 factorisation: one eigen-decomposition
 * (zgeev) and one inverse (zgetrf, zgecon, zgetri) per vehicle.
 */
struct modal {
	int usable;		/* 0: V ill-conditioned, take the LU route */
	double lr[NS], li[NS];		/* mu_r */
	double pr[NS][4], pi[NS][4], qr[NS][4], qi[NS][4];	/* p_r, q_r */
	double c0[16];		/* C_wa M^-1 C_aw, column-major */
};

static void
modal_build(const double *m, const double *c, const double *k,
    struct modal *md)
{
	lapack_complex_double a[NS * NS], vr[NS * NS], w[NS], vl[1];
	lapack_complex_double work[NS * NS];
	double anorm = 0, rcond = 0, rwork[2 * NS];
	lapack_int ipiv[NS];
	int i, j, l, r;

	memset(md, 0, sizeof *md);
	for (i = 0; i < NA; i++)
		for (j = 0; j < NA; j++)
			if (i != j && m[i * N + j] != 0)
				return;		/* a full mass matrix: not here */
	for (i = 0; i < NA; i++)
		if (!(m[i * N + i] > 0))
			return;
	for (i = 0; i < 4; i++)
		for (j = 0; j < NA; j++)
			if (m[(ZW1 + i) * N + j] != 0)
				return;		/* mass coupling to a wheel */
	/* A, column-major. */
	memset(a, 0, sizeof a);
	for (i = 0; i < NA; i++) {
		a[(NA + i) * NS + i] = 1;
		for (j = 0; j < NA; j++) {
			a[j * NS + NA + i] = -k[i * N + j] / m[i * N + i];
			a[(NA + j) * NS + NA + i] = -c[i * N + j] / m[i * N + i];
		}
	}
	if (LAPACKE_zgeev_work(LAPACK_COL_MAJOR, 'N', 'V', NS, a, NS, w, vl, 1,
	    vr, NS, work, NS * NS, rwork) != 0)
		return;
	/* V^-1, and give up where V is nearly singular (a defective or
	 * nearly defective pencil, such as a critically damped mode). */
	memcpy(a, vr, sizeof a);
	for (j = 0; j < NS; j++) {
		double s = 0;

		for (i = 0; i < NS; i++)
			s += cabs(a[j * NS + i]);
		if (s > anorm)
			anorm = s;
	}
	if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, NS, NS, a, NS, ipiv) != 0 ||
	    LAPACKE_zgecon_work(LAPACK_COL_MAJOR, '1', NS, a, NS, anorm,
	    &rcond, work, rwork) != 0 || !(rcond > 1e-8) ||
	    LAPACKE_zgetri_work(LAPACK_COL_MAJOR, NS, a, NS, ipiv, work,
	    NS * NS) != 0)
		return;
	for (r = 0; r < NS; r++) {
		double complex u[NA], v[NA], mu = w[r];

		md->lr[r] = creal(mu);
		md->li[r] = cimag(mu);
		for (i = 0; i < NA; i++) {
			u[i] = vr[r * NS + i];
			v[i] = a[(NA + i) * NS + r] / m[i * N + i];
		}
		for (i = 0; i < 4; i++) {
			const double *kr = k + (ZW1 + i) * N, *cr = c + (ZW1 + i) * N;
			double complex p = 0, q = 0;

			for (j = 0; j < NA; j++) {
				p += (kr[j] + mu * cr[j]) * u[j];
				q += (kr[j] + mu * cr[j]) * v[j];
			}
			md->pr[r][i] = creal(p);
			md->pi[r][i] = cimag(p);
			md->qr[r][i] = creal(q);
			md->qi[r][i] = cimag(q);
		}
	}
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++)
			for (l = 0; l < NA; l++)
				md->c0[j * 4 + i] += c[(ZW1 + i) * N + l] *
				    c[(ZW1 + j) * N + l] / m[l * N + l];
	md->usable = 1;
}

/* Built again whenever vehicle_cached has rebuilt the matrices. */
static const struct modal *
modal_cached(const double *m, const double *c, const double *k)
{
	static _Thread_local struct modal md;
	static _Thread_local unsigned long gen;

	if (gen != vehicle_generation) {
		modal_build(m, c, k, &md);
		gen = vehicle_generation;
	}
	return &md;
}

/* S by the modal sum; 1 where it would not be as exact as the LU: lambda
 * at a pole of D_aa^-1 (an undamped vehicle at a resonance with its
 * wheels held), or a large cancellation.  Real and imaginary parts apart,
 * which the compiler vectorises. */
static int
stiffness_modal(const struct modal *md, const double *m, const double *c,
    const double *k, double w, double complex *S)
{
	double sr[16], si[16], xr[4], xi[4];
	int i, j, r;

	for (j = 0; j < 4; j++)
		for (i = 0; i < 4; i++) {
			int ij = (ZW1 + i) * N + ZW1 + j;

			sr[j * 4 + i] = k[ij] - m[ij] * w * w - md->c0[j * 4 + i];
			si[j * 4 + i] = w * c[ij];
		}
	for (r = 0; r < NS; r++) {
		double dr = -md->lr[r], di = w - md->li[r];
		double dd = dr * dr + di * di, s2, ar, ai;

		s2 = md->lr[r] * md->lr[r] + md->li[r] * md->li[r] + w * w;
		if (!(dd > 1e-16 * s2))
			return 1;
		/* 1 / (lambda - mu_r), times p_r */
		ar = dr / dd;
		ai = -di / dd;
		for (i = 0; i < 4; i++) {
			xr[i] = ar * md->pr[r][i] - ai * md->pi[r][i];
			xi[i] = ar * md->pi[r][i] + ai * md->pr[r][i];
		}
		for (j = 0; j < 4; j++)
			for (i = 0; i < 4; i++) {
				sr[j * 4 + i] -= xr[i] * md->qr[r][j] -
				    xi[i] * md->qi[r][j];
				si[j * 4 + i] -= xr[i] * md->qi[r][j] +
				    xi[i] * md->qr[r][j];
			}
	}
	/* Near 0 Hz S is a small difference of the primary stiffness (and
	 * C_wa M^-1 C_aw) and the sprung part behind it, which the modal sum
	 * resolves less well than an LU (about 1e-14 of the parts, against
	 * 1e-16): leave it to the LU when the parts are a hundred times S. */
	for (i = 0; i < 4; i++) {
		int ii = (ZW1 + i) * (N + 1);

		if ((fabs(sr[i * 5]) + fabs(si[i * 5])) * 100 <
		    fabs(k[ii] - m[ii] * w * w) + fabs(w * c[ii]) +
		    fabs(md->c0[i * 5]))
			return 1;
	}
	for (i = 0; i < 16; i++)
		S[i] = CMPLX(sr[i], si[i]);
	return 0;
}

/* S by one 6x6 LU with four right-hand sides, the unblocked LAPACK
 * factorisation; 1 where D_aa is singular, for the caller to take the
 * 10x10 route. */
static int
stiffness_lu(const double *m, const double *c, const double *k, double w,
    double complex *S)
{
	double w2 = w * w;
	lapack_complex_double a[NA * NA], x[NA * 4];
	double complex dwa[4 * NA];
	lapack_int ipiv[NA];
	int i, j, l;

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
			    w, w2), d;

			for (l = 0; l < NA; l++) {
				if ((d = dwa[i * NA + l]) == 0)
					continue;
				s -= d * x[j * NA + l];
			}
			S[j * 4 + i] = s;
		}
	return 0;
}

int
rail_vehicle_wheel_stiffness_how(const rail_params *p, double f_hz,
    double complex *S, rail_condense how)
{
	const double *m, *c, *k;
	const struct modal *md;
	double w = 2 * M_PI * f_hz;

	if (!(f_hz > 0) || !isfinite(f_hz))
		return rail_fail("vehicle FRF at %g Hz: the frequency must be "
		    "positive (the vehicle is free at 0 Hz)", f_hz);
	vehicle_cached(p, &m, &c, &k);
	if (how != RAIL_CONDENSE_LU) {
		md = modal_cached(m, c, k);
		if (md->usable && stiffness_modal(md, m, c, k, w, S) == 0)
			return 0;
		if (how == RAIL_CONDENSE_MODAL)
			return 2;
	}
	return stiffness_lu(m, c, k, w, S);
}

int
rail_vehicle_wheel_stiffness(const rail_params *p, double f_hz,
    double complex *S)
{
	return rail_vehicle_wheel_stiffness_how(p, f_hz, S, RAIL_CONDENSE_AUTO);
}

double complex
rail_free_wheel_frf(const rail_params *p, double f_hz)
{
	double w = 2 * M_PI * f_hz;

	return -1 / (p->mw * w * w);
}
