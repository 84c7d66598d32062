/*
 * Wheels on the rail, §4.2-4.3 of the reference paper: the contact forces
 * F_w = K_d R_w with K_d = (H_w + H_t + H_c)^-1 (Eq. 19), and the spectral
 * matrices S_f = K_d* S_r K_d^T and S_Ut = H_t* S_f H_t^T (Eq. 20-21)
 * under the FRA profile (Eq. 10, 22) with a phase-lag matrix (Eq. 23).
 *
 * Wheel i sits at x_i (positive in the direction of travel, the leading
 * wheel first), so that the track FRF is H_t[i][j] = H(x_i - x_j), which
 * is Eq. 17 for the half vehicle and Eq. A3 for two wheels.
 *
 * Phase lag: with the time factor e^{i omega t} of Eq. 1, wheel j meets the
 * profile (x_i - x_j)/V later than wheel i, so R_j = R_i e^{-i omega
 * (x_i - x_j)/V} and (R* R^T)_kl = e^{i omega (x_l - x_k)/V}.  Eq. 23 of
 * the paper prints the conjugate of this matrix (the convention of its
 * source, e^{-i omega t}); this file keeps one convention throughout.
 */
#include "model.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

double
rail_fra_psd_hz(const rail_params *p, double f_hz, double speed)
{
	double W = 2 * M_PI * f_hz / speed, oc2 = p->fra_Oc * p->fra_Oc;

	/* Eq. 10 in m2/(rad/m), then Eq. 22's 1/V, then per Hz (2 pi). */
	return 2 * M_PI / speed * p->fra_k * p->fra_Av * oc2 /
	    (W * W * (W * W + oc2));
}

/* a b without the C99 infinity recovery (every value here is finite):
 * the same rounding, a third of the instructions. */
static inline double complex
cmul(double complex a, double complex b)
{
	return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
	    creal(a) * cimag(b) + cimag(a) * creal(b));
}

/* Re(conj(a) a) and conj(a) b. */
static inline double
norm2(double complex a)
{
	return creal(a) * creal(a) + cimag(a) * cimag(a);
}

static inline double complex
cjmul(double complex a, double complex b)
{
	return CMPLX(creal(a) * creal(b) + cimag(a) * cimag(b),
	    creal(a) * cimag(b) - cimag(a) * creal(b));
}

/* Up to this many wheels the work arrays live on the stack and the
 * receptances of equal distances are shared; beyond, they are allocated. */
#define SMALL 8

/*
 * H_t[i][j] = H(x_i - x_j), row-major.  Up to SMALL wheels, the waves of
 * Eq. 7 over a distance are products of their values over the gaps between
 * neighbouring wheels (e^{-ik(a+b)} = e^{-ika} e^{-ikb}), each gap of a
 * length computed once: the half vehicle's 12 distances need the
 * exponentials of 2 gap lengths, not of 8 distances.  Every factor decays
 * (|e^{-ik g}| < 1 for the poles used), so the products stay in range.
 */
static void
track_frf(const rail_system *sys, const double complex k[4],
    const double complex res[4], double complex *ht)
{
	double complex e[4][SMALL], lo[SMALL][SMALL][2], up[SMALL][SMALL][2];
	double gap[SMALL];
	size_t n = sys->n, ord[SMALL], rank[SMALL], i, j, t, s, m;

	if (n > SMALL) {
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++)
				ht[i * n + j] = rail_receptance_at(k, res,
				    sys->x[i] - sys->x[j]);
		return;
	}
	/* The wheels in order of position (insertion sort, n <= SMALL). */
	for (i = 0; i < n; i++) {
		for (j = i; j > 0 && sys->x[ord[j - 1]] > sys->x[i]; j--)
			ord[j] = ord[j - 1];
		ord[j] = i;
	}
	for (i = 0; i < n; i++)
		rank[ord[i]] = i;
	/* e[m][t]: the wave of pole m over gap t, decaying; a repeated gap
	 * length takes the values already computed. */
	for (t = 0; t + 1 < n; t++) {
		gap[t] = sys->x[ord[t + 1]] - sys->x[ord[t]];
		for (s = 0; s < t && gap[s] != gap[t]; s++)
			;
		for (m = 0; m < 4; m++) {
			if (s < t) {
				e[m][t] = e[m][s];
				continue;
			}
			/* lower poles e^{-ik g}, upper ones e^{ik g} */
			e[m][t] = m >= 2 ? cexp(-I * k[m] * gap[t]) :
			    cexp(I * k[m] * gap[t]);
		}
	}
	/* lo[a][b]: the two lower-pole waves from rank a to rank b >= a;
	 * up[a][b] the upper-pole ones. */
	for (s = 0; s < n; s++) {
		lo[s][s][0] = res[2];
		lo[s][s][1] = res[3];
		up[s][s][0] = res[0];
		up[s][s][1] = res[1];
		for (t = s + 1; t < n; t++) {
			lo[s][t][0] = lo[s][t - 1][0] * e[2][t - 1];
			lo[s][t][1] = lo[s][t - 1][1] * e[3][t - 1];
			up[s][t][0] = up[s][t - 1][0] * e[0][t - 1];
			up[s][t][1] = up[s][t - 1][1] * e[1][t - 1];
		}
	}
	/* Eq. 7: -i (lower waves) for xi >= 0, i (upper waves) for xi < 0. */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			size_t ri = rank[i], rj = rank[j];
			size_t a = ri < rj ? ri : rj, b = ri < rj ? rj : ri;
			double complex w;

			/* (wheels at one place may be ranked either way) */
			if (sys->x[i] >= sys->x[j]) {
				w = lo[a][b][0] + lo[a][b][1];
				ht[i * n + j] = CMPLX(cimag(w), -creal(w));
			} else {
				w = up[a][b][0] + up[a][b][1];
				ht[i * n + j] = CMPLX(-cimag(w), creal(w));
			}
		}
}

/*
 * Eq. 19 for the half vehicle: K_d = (H_w + R)^-1 with R = H_t + H_c.
 * With the condensed wheel stiffness S = H_w^-1 this is (I + S R)^-1 S,
 * one 4x4 solve; the 10x10 route where S does not exist.  Column-major.
 */
static int
vehicle_kd(const rail_params *p, double f_hz, const double complex *ht,
    lapack_complex_double *kd)
{
	lapack_complex_double a[16], S[16];
	double complex hw[16], r[16], hc = 1 / p->kc;
	lapack_int ipiv[4];
	int i, j, l, rc;

	if ((rc = rail_vehicle_wheel_stiffness(p, f_hz, S)) < 0)
		return -1;
	if (rc == 0) {
		for (i = 0; i < 16; i++)
			r[i] = ht[i] + (i % 5 == 0 ? hc : 0);
		for (i = 0; i < 4; i++)
			for (j = 0; j < 4; j++) {
				double complex v = i == j;

				for (l = 0; l < 4; l++)
					v += cmul(S[l * 4 + i], r[l * 4 + j]);
				a[j * 4 + i] = v;
				kd[j * 4 + i] = S[j * 4 + i];
			}
	} else {
		if (rail_vehicle_wheel_frf(p, f_hz, hw) < 0)
			return -1;
		for (i = 0; i < 4; i++)
			for (j = 0; j < 4; j++) {
				a[j * 4 + i] = hw[i * 4 + j] + ht[i * 4 + j] +
				    (i == j ? 1 / p->kc : 0);
				kd[j * 4 + i] = i == j;
			}
	}
	if (LAPACKE_zgetf2_work(LAPACK_COL_MAJOR, 4, 4, a, 4, ipiv) != 0)
		return rail_fail("%g Hz: singular combined receptance", f_hz);
	LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', 4, 4, a, 4, ipiv, kd, 4);
	return 0;
}

/* Eq. 19 for free wheels (Appendix A): K_d = (H_t + H_w + H_c)^-1. */
static int
wheels_kd(const rail_params *p, double f_hz, size_t n,
    const double complex *ht, lapack_complex_double *a,
    lapack_complex_double *kd, lapack_int *ipiv)
{
	double complex diag = rail_free_wheel_frf(p, f_hz) + 1 / p->kc;
	lapack_int ln = (lapack_int)n;
	size_t i, j;

	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			a[j * n + i] = ht[i * n + j] + (i == j ? diag : 0);
			kd[j * n + i] = i == j;
		}
	if (n <= SMALL) {
		if (LAPACKE_zgetf2_work(LAPACK_COL_MAJOR, ln, ln, a, ln,
		    ipiv) != 0)
			return rail_fail("%g Hz: singular combined receptance",
			    f_hz);
		LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', ln, ln, a, ln, ipiv,
		    kd, ln);
	} else if (LAPACKE_zgesv_work(LAPACK_COL_MAJOR, ln, ln, a, ln, ipiv,
	    kd, ln) != 0)
		return rail_fail("%g Hz: singular combined receptance", f_hz);
	return 0;
}

int
rail_forces(const rail_params *p, const rail_system *sys, double speed,
    double f_hz, double complex *Kd_out, double *force_psd, double *rail_psd,
    double *phase)
{
	size_t n = sys->n, i, j, l, q, ref;
	double w = 2 * M_PI * f_hz, sr, vr;
	double complex k[4], res[4];
	double complex s_ht[SMALL * SMALL], s_g[SMALL * SMALL];
	lapack_complex_double s_a[SMALL * SMALL], s_kd[SMALL * SMALL];
	lapack_int s_ipiv[SMALL];
	double complex *ht = s_ht, *g = s_g, *kd, *bm = NULL;
	lapack_complex_double *a = s_a, *kdc = s_kd;
	lapack_int *ipiv = s_ipiv;
	int rc = -1;

	if (n == 0)
		return rail_fail("no wheels");
	if (sys->vehicle && n != 4)
		return rail_fail("the half vehicle has 4 wheels, not %zu", n);
	if (sys->excitation == RAIL_EXC_ACTIVE && sys->active >= n)
		return rail_fail("active wheel %zu: there are %zu wheels",
		    sys->active + 1, n);
	if (!(speed > 0))
		return rail_fail("speed %g m/s: the irregularity excitation "
		    "needs a positive speed", speed);
	if (!(f_hz > 0))
		return rail_fail("%g Hz: the frequency must be positive", f_hz);
	vr = sys->moving_irregularity ? 0 : speed;
	if (rail_residues(p, f_hz, vr, k, res) < 0)
		return -1;
	if (n > SMALL) {
		ht = rail_calloc(2 * n * n, sizeof *ht);
		a = rail_calloc(2 * n * n, sizeof *a);
		ipiv = rail_calloc(n, sizeof *ipiv);
		if (ht == NULL || a == NULL || ipiv == NULL)
			goto out;
		g = ht + n * n;
		kdc = a + n * n;
	}
	if (sys->excitation == RAIL_EXC_CORRELATED &&
	    (bm = rail_calloc(n * n, sizeof *bm)) == NULL)
		goto out;

	/* Eq. 17 generalised, then Eq. 19 with H_w (Eq. 14 or A1) and H_c. */
	track_frf(sys, k, res, ht);
	if (sys->vehicle) {
		if (vehicle_kd(p, f_hz, ht, kdc) < 0)
			goto out;
	} else if (wheels_kd(p, f_hz, n, ht, a, kdc, ipiv) < 0)
		goto out;
	/* K_d row-major, in place of the factors, which are done with. */
	kd = a;
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			kd[i * n + j] = kdc[j * n + i];
	/* U_t = H_t K_d R_w. */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double complex s = 0;

			for (l = 0; l < n; l++)
				s += cmul(ht[i * n + l], kd[l * n + j]);
			g[i * n + j] = s;
		}
	sr = rail_fra_psd_hz(p, f_hz, speed);
	ref = sys->excitation == RAIL_EXC_ACTIVE ? sys->active : 0;
	/* Eq. 22-23: the phase-lag matrix, e^{i w (x_q - x_l)/V}. */
	if (bm != NULL)
		for (l = 0; l < n; l++)
			for (q = 0; q < n; q++)
				bm[l * n + q] = cexp(I * w *
				    (sys->x[q] - sys->x[l]) / speed);
	/* Eq. 20-21: (K* B K^T)_ii = sum_lq conj(K_il) B_lq K_iq. */
	for (i = 0; i < n; i++) {
		const double complex *ki = kd + i * n, *gi = g + i * n;
		const double complex *kr = kd + ref * n;
		double complex cross = 0;
		double sf = 0, su = 0;

		switch (sys->excitation) {
		case RAIL_EXC_UNCORRELATED:
			for (l = 0; l < n; l++) {
				sf += norm2(ki[l]);
				su += norm2(gi[l]);
				cross += cjmul(kr[l], ki[l]);
			}
			break;
		case RAIL_EXC_ACTIVE:
			l = sys->active;
			sf = norm2(ki[l]);
			su = norm2(gi[l]);
			cross = cjmul(kr[l], ki[l]);
			break;
		case RAIL_EXC_CORRELATED:
			for (l = 0; l < n; l++)
				for (q = 0; q < n; q++) {
					double complex bb = bm[l * n + q];

					sf += creal(cmul(cjmul(ki[l], bb), ki[q]));
					su += creal(cmul(cjmul(gi[l], bb), gi[q]));
					cross += cmul(cjmul(kr[l], bb), ki[q]);
				}
			break;
		}
		/* The irregularity PSD grows as f^-4: at a frequency near 0
		 * the products overflow (1e-300 Hz gave NaN, exit 0). */
		if (!isfinite(sf * sr) || !isfinite(su * sr)) {
			rail_fail("%g Hz: the forces are not finite (the "
			    "irregularity spectrum diverges at 0 Hz)", f_hz);
			goto out;
		}
		if (force_psd)
			force_psd[i] = sf * sr;
		if (rail_psd)
			rail_psd[i] = su * sr;
		if (phase)
			phase[i] = carg(cross);
	}
	if (Kd_out)
		memcpy(Kd_out, kd, n * n * sizeof *kd);
	rc = 0;
out:
	free(bm);
	if (n > SMALL) {
		free(ht);
		free(a);
		free(ipiv);
	}
	return rc;
}

/* The half vehicle's four wheels on the rail (x: their positions). */
static void
half_vehicle(const rail_params *p, double x[4], rail_excitation exc,
    rail_system *sys)
{
	rail_vehicle_wheels(p, x);
	memset(sys, 0, sizeof *sys);
	sys->n = 4;
	sys->x = x;
	sys->vehicle = 1;
	sys->excitation = exc;
}

int
rail_model_rail_accel_psd(const rail_params *p, double speed,
    const double *f_hz, size_t n, double *psd)
{
	double x[4];
	rail_system sys;
	size_t i;

	half_vehicle(p, x, RAIL_EXC_UNCORRELATED, &sys);
	if (rail_params_check(p) < 0)
		return -1;
	for (i = 0; i < n; i++) {
		double u[4], w = 2 * M_PI * f_hz[i];

		/* The acceleration PSD vanishes at 0 Hz (omega^4). */
		if (f_hz[i] == 0) {
			psd[i] = 0;
			continue;
		}
		if (rail_forces(p, &sys, speed, f_hz[i], NULL, NULL, u,
		    NULL) < 0)
			return -1;
		psd[i] = u[0] * w * w * w * w;
	}
	return 0;
}

/*
 * One spectral line of the profile: the same sinusoid under each wheel,
 * lagged by x_q / V (Eq. 23, correlated).  Eq. 21 is linear in S_r, so
 * S_Ut,1 / S_r at f = V / wavelength is |G_1(f)|^2, the squared transfer
 * from the profile to the rail displacement at the first contact, and the
 * acceleration there has the amplitude omega^2 |G_1| amplitude.
 */
int
rail_model_corrugation_accel(const rail_params *p, double speed,
    double wavelength, double amplitude, double *f_hz, double *accel)
{
	double x[4], u[4], f, w;
	rail_system sys;

	if (!(speed > 0) || !(wavelength > 0) || !isfinite(speed / wavelength))
		return rail_fail("a corrugation needs a positive speed and "
		    "wavelength");
	if (rail_params_check(p) < 0)
		return -1;
	f = speed / wavelength;
	w = 2 * M_PI * f;
	half_vehicle(p, x, RAIL_EXC_CORRELATED, &sys);
	if (rail_forces(p, &sys, speed, f, NULL, NULL, u, NULL) < 0)
		return -1;
	*f_hz = f;
	*accel = w * w * fabs(amplitude) * sqrt(u[0] / rail_fra_psd_hz(p, f,
	    speed));
	return 0;
}
