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

int
rail_forces(const rail_params *p, const rail_system *sys, double speed,
    double f_hz, double complex *Kd_out, double *force_psd, double *rail_psd,
    double *phase)
{
	size_t n = sys->n, i, j, l, q, ref;
	double w = 2 * M_PI * f_hz, sr, vr;
	double complex k[4], res[4], hw4[16];
	double complex *ht, *kd, *g, *b;
	lapack_complex_double *a, *x;
	lapack_int *ipiv;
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
	if (sys->vehicle && rail_vehicle_wheel_frf(p, f_hz, hw4) < 0)
		return -1;

	ht = rail_calloc(4 * n * n, sizeof *ht);
	a = rail_calloc(2 * n * n, sizeof *a);
	ipiv = rail_calloc(n, sizeof *ipiv);
	if (ht == NULL || a == NULL || ipiv == NULL)
		goto out;
	kd = ht + n * n;
	g = kd + n * n;
	b = g + n * n;
	x = a + n * n;

	/* Eq. 17 generalised, H_w (Eq. 14 or A1) and H_c (Eq. 15, A2). */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double complex h = rail_receptance_at(k, res,
			    sys->x[i] - sys->x[j]), v = h;

			ht[i * n + j] = h;
			if (sys->vehicle)
				v += hw4[i * 4 + j];
			else if (i == j)
				v += rail_free_wheel_frf(p, f_hz);
			if (i == j)
				v += 1 / p->kc;
			a[j * n + i] = v;
			x[j * n + i] = i == j;
		}
	/* Eq. 19: K_d, the inverse of the combined receptance. */
	if (LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, a,
	    (lapack_int)n, ipiv, x, (lapack_int)n) != 0) {
		rail_fail("%g Hz: singular combined receptance", f_hz);
		goto out;
	}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			kd[i * n + j] = x[j * n + i];
	/* U_t = H_t K_d R_w. */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double complex s = 0;

			for (l = 0; l < n; l++)
				s += ht[i * n + l] * kd[l * n + j];
			g[i * n + j] = s;
		}
	/* Eq. 22-23: the phase-lag matrix. */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double complex v = 0;

			switch (sys->excitation) {
			case RAIL_EXC_UNCORRELATED:
				v = i == j;
				break;
			case RAIL_EXC_CORRELATED:
				v = cexp(I * w * (sys->x[j] - sys->x[i]) /
				    speed);
				break;
			case RAIL_EXC_ACTIVE:
				v = i == j && i == sys->active;
				break;
			}
			b[i * n + j] = v;
		}
	sr = rail_fra_psd_hz(p, f_hz, speed);
	ref = sys->excitation == RAIL_EXC_ACTIVE ? sys->active : 0;
	/* Eq. 20-21: (K* B K^T)_ij = sum_lq conj(K_il) B_lq K_jq. */
	for (i = 0; i < n; i++) {
		double complex sf = 0, su = 0, cross = 0;

		for (l = 0; l < n; l++)
			for (q = 0; q < n; q++) {
				double complex bb = b[l * n + q];

				if (bb == 0)
					continue;
				sf += conj(kd[i * n + l]) * bb * kd[i * n + q];
				su += conj(g[i * n + l]) * bb * g[i * n + q];
				cross += conj(kd[ref * n + l]) * bb *
				    kd[i * n + q];
			}
		if (force_psd)
			force_psd[i] = creal(sf) * sr;
		if (rail_psd)
			rail_psd[i] = creal(su) * sr;
		if (phase)
			phase[i] = carg(cross);
	}
	if (Kd_out)
		memcpy(Kd_out, kd, n * n * sizeof *kd);
	rc = 0;
out:
	free(ht);
	free(a);
	free(ipiv);
	return rc;
}

int
rail_model_rail_accel_psd(const rail_params *p, double speed,
    const double *f_hz, size_t n, double *psd)
{
	double x[4];
	rail_system sys;
	size_t i;

	x[0] = p->a + p->b;
	x[1] = p->a - p->b;
	x[2] = -p->a + p->b;
	x[3] = -p->a - p->b;
	memset(&sys, 0, sizeof sys);
	sys.n = 4;
	sys.x = x;
	sys.vehicle = 1;
	sys.excitation = RAIL_EXC_UNCORRELATED;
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
