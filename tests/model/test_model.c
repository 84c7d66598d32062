/*
 * The model against references that do not share its code: closed forms of
 * the Euler-Bernoulli beam on an elastic foundation, the static deflection,
 * symmetry, the Doppler sense of the poles, the two-wheel closed forms of
 * Eq. 24-25, a hand-derived quarter car, passivity, and the errors.
 * (The residue sum against quadrature of Eq. 6 is in receptance_quad.py.)
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_private.h"
#include "../unit.h"

static rail_params P;

static double
crel(double complex a, double complex b)
{
	return cabs(a - b) / cabs(b);
}

/*
 * Euler-Bernoulli beam on a foundation, load at rest: 1/N = 1/(EI (k^4 -
 * lam^4)) with lam^4 = (rhoA w^2 - s)/EI splits into partial fractions
 * [1/(k^2 - lam^2) - 1/(k^2 + lam^2)] / (2 lam^2 EI), and the Fourier pair
 * (1/2pi) int e^{-ik xi}/(k^2 + mu^2) dk = e^{-mu|xi|}/(2 mu), Re mu > 0,
 * gives H(xi) = [e^{-mu1|xi|}/mu1 - e^{-mu2|xi|}/mu2] / (4 lam^2 EI) with
 * mu1^2 = -lam^2, mu2^2 = lam^2.
 */
static double complex
eb_receptance(const rail_params *p, double f, double xi)
{
	double w = 2 * M_PI * f;
	double complex EI = p->EI * (1 + I * p->eta_rail);
	double complex s = p->s * (1 + I * p->eta_s);
	double complex lam2 = csqrt((p->rhoA * w * w - s) / EI);
	double complex mu1 = csqrt(-lam2), mu2 = csqrt(lam2);

	if (creal(mu1) < 0)
		mu1 = -mu1;
	if (creal(mu2) < 0)
		mu2 = -mu2;
	return (cexp(-mu1 * fabs(xi)) / mu1 - cexp(-mu2 * fabs(xi)) / mu2) /
	    (4 * lam2 * EI);
}

static void
test_eb_limit(void)
{
	rail_params p = P;
	static const double fs[] = { 5, 50, 150, 300, 700, 1500 };
	static const double xs[] = { -3, -0.7, 0, 0.4, 2.5, 6 };
	double worst = 0;
	size_t i, j;

	p.GA = 1e22;	/* no shear deformation */
	p.rhoI = 0;	/* no rotary inertia */
	for (i = 0; i < 6; i++)
		for (j = 0; j < 6; j++) {
			double complex h, ref = eb_receptance(&p, fs[i], xs[j]);

			if (rail_receptance(&p, fs[i], 0, &xs[j], 1, &h) < 0) {
				CHECK(0, "EB limit %g Hz: %s", fs[i], rail_error());
				return;
			}
			if (crel(h, ref) > worst)
				worst = crel(h, ref);
			if (getenv("MODEL_DEBUG"))
				printf("# EB %g Hz %g m: %.3g\n", fs[i], xs[j],
				    crel(h, ref));
		}
	CHECK(worst < 1e-10, "Euler-Bernoulli limit (GA -> inf, rhoI = 0) "
	    "matches its closed form at 36 (f, xi): worst rel %.3g", worst);
}

static void
test_static(void)
{
	rail_params p = P;
	double beta, xi[5] = { 0, 0.5, 1.3, 2.5, -1.7 };
	double complex h[5];
	int j;

	/* Undamped, no shear, no rotary inertia, at rest, omega = 0:
	 * w = (beta/2s) e^{-beta x}(cos beta x + sin beta x), beta^4 = s/4EI. */
	p.GA = 1e18;
	p.rhoI = 0;
	p.eta_s = p.eta_rail = 0;
	beta = pow(p.s / (4 * p.EI), 0.25);
	if (rail_receptance(&p, 0, 0, xi, 5, h) < 0) {
		CHECK(0, "static: %s", rail_error());
		return;
	}
	for (j = 0; j < 5; j++) {
		double x = fabs(xi[j]);
		double ref = beta / (2 * p.s) * exp(-beta * x) *
		    (cos(beta * x) + sin(beta * x));

		CHECK_CLOSE(creal(h[j]), ref, 1e-9, 1e-12 * beta / p.s,
		    "static deflection at xi = %g m (beam on elastic "
		    "foundation)", xi[j]);
		CHECK(fabs(cimag(h[j])) < 1e-12 * beta / p.s,
		    "static deflection at %g m is real", xi[j]);
	}
	/* With shear: the static Timoshenko point receptance is larger. */
	p = P;
	p.eta_s = p.eta_rail = 0;
	if (rail_receptance(&p, 0, 0, xi, 1, h) == 0)
		CHECK(creal(h[0]) > beta / (2 * p.s),
		    "shear makes the static point receptance softer");
}

static void
test_symmetry(void)
{
	static const double fs[] = { 2, 80, 170, 300, 650, 1000, 2000 };
	double worst = 0, xi[2];
	size_t i;
	int j;

	for (i = 0; i < 7; i++)
		for (j = 0; j < 8; j++) {
			double complex h[2];

			xi[0] = 0.37 * (j + 1);
			xi[1] = -xi[0];
			if (rail_receptance(&P, fs[i], 0, xi, 2, h) < 0) {
				CHECK(0, "symmetry: %s", rail_error());
				return;
			}
			if (crel(h[0], h[1]) > worst)
				worst = crel(h[0], h[1]);
		}
	CHECK(worst < 1e-12, "H(xi) = H(-xi) at V = 0: worst rel %.3g", worst);
}

/* M/N ~ 1/k^2: the four residues sum to zero, so H is continuous at the
 * load, where the two contours of Eq. 7 meet. */
static void
test_continuity(void)
{
	double worst = 0, f;
	int v;

	for (v = 0; v <= 100; v += 25)
		for (f = 1; f < 3000; f *= 1.3) {
			double complex k[4], res[4], a, b;

			if (rail_residues(&P, f, v, k, res) < 0) {
				CHECK(0, "residues: %s", rail_error());
				return;
			}
			a = rail_receptance_at(k, res, 0);
			b = rail_receptance_at(k, res, -1e-300);
			if (crel(b, a) > worst)
				worst = crel(b, a);
		}
	CHECK(worst < 1e-10, "H(0+) = H(0-): the residues sum to zero "
	    "(worst rel %.3g)", worst);
}

static void
test_poles(void)
{
	double complex k[4], prev[4];
	int v, ok_label = 1, ok_right = 1, ok_root = 1, i;
	double complex c[5], m[3];

	for (v = 0; v <= 100; v += 10) {
		if (rail_poles_coef(&P, 300, v, k, c, m) < 0) {
			CHECK(0, "poles at %d m/s: %s", v, rail_error());
			return;
		}
		if (!(cimag(k[0]) > 0 && cimag(k[1]) > 0 && cimag(k[2]) < 0 &&
		    cimag(k[3]) < 0 && fabs(creal(k[1])) > fabs(creal(k[0])) &&
		    fabs(creal(k[3])) > fabs(creal(k[2]))))
			ok_label = 0;
		for (i = 0; i < 4; i++) {
			double complex n = c[0] + k[i] * (c[1] + k[i] * (c[2] +
			    k[i] * (c[3] + k[i] * c[4])));
			double scale = cabs(c[0]) + cabs(c[4]) *
			    pow(cabs(k[i]), 4);

			if (cabs(n) > 1e-12 * scale)
				ok_root = 0;
		}
		/* Fig. 4a: k2 and k4 move to the right as V grows. */
		if (v > 0 && !(creal(k[1]) > creal(prev[1]) &&
		    creal(k[3]) > creal(prev[3])))
			ok_right = 0;
		memcpy(prev, k, sizeof k);
	}
	CHECK(ok_label, "poles labelled Im k1,k2 > 0 > Im k3,k4; k2, k4 of "
	    "larger |Re| (300 Hz, 0-100 m/s)");
	CHECK(ok_root, "poles are roots of N(k) to 1e-12");
	CHECK(ok_right, "Doppler: Re k2 and Re k4 increase with the speed");
	/* The k4 wave (ahead, V > 0) is shorter than the k2 wave behind. */
	rail_poles(&P, 300, 40, k);
	CHECK(fabs(creal(k[3])) > fabs(creal(k[1])),
	    "wave ahead of the load is compressed (|Re k4| > |Re k2| at 40 m/s)");
	/* At high frequency the k4 wave decays far slower than the k3 one. */
	rail_poles(&P, 600, 40, k);
	CHECK(rail_decay_db_m(k[3]) < 0.1 * rail_decay_db_m(k[2]),
	    "600 Hz: decay of k4 (%.3g dB/m) far below k3 (%.3g dB/m)",
	    rail_decay_db_m(k[3]), rail_decay_db_m(k[2]));
	CHECK_CLOSE(rail_decay_db_m(k[3]), 20 / log(10) * fabs(cimag(k[3])),
	    1e-15, 0, "decay rate is 8.686 |Im k| dB/m");
}

static void
test_errors(void)
{
	rail_params p = P;
	double complex k[4], h;
	double xi = 0, vcr = rail_critical_speed(&P);
	double EBcr = pow(4 * P.s * P.EI / (P.rhoA * P.rhoA), 0.25);

	/* The Timoshenko critical speed lies a little below the EB one. */
	CHECK(vcr > 0.8 * EBcr && vcr < EBcr, "critical speed %.5g m/s "
	    "below the Euler-Bernoulli (4 s EI / rhoA^2)^(1/4) = %.5g", vcr,
	    EBcr);
	CHECK(rail_poles(&P, 300, vcr, k) < 0 &&
	    strstr(rail_error(), "critical") != NULL,
	    "error at the critical speed: %s", rail_error());
	CHECK(rail_poles(&P, 300, 1.5 * vcr, k) < 0, "error beyond it");
	CHECK(rail_poles(&P, 300, 0.95 * vcr, k) == 0,
	    "no error just below it (%s)", rail_error());
	p.GA = 1e18;
	p.rhoI = 0;
	CHECK_CLOSE(rail_critical_speed(&p), EBcr, 1e-6, 0,
	    "EB limit of the critical speed");
	p = P;
	p.eta_s = p.eta_rail = 0;
	CHECK(rail_receptance(&p, 300, 0, &xi, 1, &h) < 0 &&
	    strstr(rail_error(), "real axis") != NULL,
	    "zero damping above cut-on: %s", rail_error());
	CHECK(rail_receptance(&p, 20, 0, &xi, 1, &h) == 0,
	    "zero damping below cut-on is fine (evanescent waves)");
	CHECK(rail_poles(&P, -1, 0, k) < 0, "negative frequency refused");
}

static void
test_passivity(void)
{
	double complex h, hw[16];
	double xi = 0, f;
	int ok = 1, okv = 1, v, i;

	/* e^{i w t}: mean power into the rail (1/2) Re(conj(F) i w H F) =
	 * -(w/2) Im H |F|^2 >= 0, so Im H(0) < 0 for a damped track. */
	for (v = 0; v <= 100; v += 50)
		for (f = 1; f <= 2000; f *= 1.1) {
			if (rail_receptance(&P, f, v, &xi, 1, &h) < 0 ||
			    !(cimag(h) < 0))
				ok = 0;
		}
	CHECK(ok, "passive track: Im H(0) < 0 for 1-2000 Hz, 0-100 m/s");
	for (f = 0.5; f <= 2000; f *= 1.2) {
		if (rail_vehicle_wheel_frf(&P, f, hw) < 0)
			okv = 0;
		for (i = 0; i < 4; i++)
			if (!(cimag(hw[i * 5]) < 0))
				okv = 0;
	}
	CHECK(okv, "passive vehicle: Im H_w[i][i] < 0 at the wheels");
}

/* The quarter car of the in-phase motion: four equal wheel forces excite
 * no pitch, so the wheel sees mw, k1 + i w c1, mt/2, (k2 + i w c2)/2, mb/4
 * in a chain; its receptance follows from the impedances. */
static void
test_quarter_car(void)
{
	double worst = 0, worst2 = 0;
	double f;

	for (f = 0.3; f < 3000; f *= 1.15) {
		double w = 2 * M_PI * f;
		double complex hw[16], sum = 0, d, ks = (P.k2 + I * w * P.c2) / 2;
		double complex kp = P.k1 + I * w * P.c1, zb = -P.mb / 4 * w * w;
		double complex d1, d2, ref, anti = 0, ref2, zbp;
		int j;

		if (rail_vehicle_wheel_frf(&P, f, hw) < 0) {
			CHECK(0, "vehicle: %s", rail_error());
			return;
		}
		for (j = 0; j < 4; j++)
			sum += hw[j];
		d1 = ks * zb / (ks + zb);
		d2 = -P.mt / 2 * w * w + d1;
		d = -P.mw * w * w + kp * d2 / (kp + d2);
		ref = 1 / d;
		if (crel(sum, ref) > worst)
			worst = crel(sum, ref);
		/* Forces +F,+F on bogie 1 and -F,-F on bogie 2: body pitch only,
		 * a body mass per wheel of Jb / (4 a^2). */
		anti = hw[0] + hw[1] - hw[2] - hw[3];
		zbp = -P.Jb / (4 * P.a * P.a) * w * w;
		d1 = ks * zbp / (ks + zbp);
		d2 = -P.mt / 2 * w * w + d1;
		ref2 = 1 / (-P.mw * w * w + kp * d2 / (kp + d2));
		if (crel(anti, ref2) > worst2)
			worst2 = crel(anti, ref2);
	}
	CHECK(worst < 1e-10, "10-DOF vehicle, in-phase wheels = quarter car "
	    "(mw, k1 c1, mt/2, k2/2 c2/2, mb/4): worst rel %.3g", worst);
	CHECK(worst2 < 1e-10, "10-DOF vehicle, anti-phase bogies = quarter car "
	    "with body pitch mass Jb/(4a^2): worst rel %.3g", worst2);
	{
		double complex hw[16];
		int i, j, sym = 1;

		rail_vehicle_wheel_frf(&P, 77, hw);
		for (i = 0; i < 4; i++)
			for (j = 0; j < 4; j++)
				if (cabs(hw[i * 4 + j] - hw[j * 4 + i]) >
				    1e-14 * cabs(hw[0]))
					sym = 0;
		CHECK(sym, "H_w is symmetric (reciprocity)");
		CHECK(crel(hw[0], hw[15]) < 1e-12 && crel(hw[5], hw[10]) < 1e-12,
		    "front and rear wheels are alike");
		/* Far above every suspension mode the wheel is a free mass. */
		rail_vehicle_wheel_frf(&P, 5000, hw);
		CHECK(crel(hw[0], rail_free_wheel_frf(&P, 5000)) < 1e-2,
		    "at 5 kHz the wheel is nearly free (Appendix A)");
	}
}

/* The wheel dynamic stiffness S = H_w^-1 by the modal sum of the sprung
 * part and by the 6x6 LU, each against the inverse of the 10x10 route
 * (S H_w = I), 0.05 Hz - 20 kHz; an undamped vehicle at a resonance with
 * its wheels held, where the modal sum must step aside; and a vehicle
 * change, which must rebuild the modes. */
static double
identity_error(const double complex *S, const double complex *hw)
{
	double worst = 0;
	int i, j, l;

	/* S column-major, hw row-major: (S H_w)_ij = sum_l S[l*4+i] hw[l*4+j]. */
	for (i = 0; i < 4; i++)
		for (j = 0; j < 4; j++) {
			double complex s = 0;

			for (l = 0; l < 4; l++)
				s += S[l * 4 + i] * hw[l * 4 + j];
			s -= i == j;
			if (cabs(s) > worst)
				worst = cabs(s);
		}
	return worst;
}

static void
test_condensation(void)
{
	rail_params q = P;
	double complex S[16], L[16], hw[16];
	double f, wm = 0, wl = 0, wd = 0, fres;
	int v, modal_used = 1, ok = 1, rc;

	for (v = 0; v < 3; v++) {
		q = P;
		if (v == 1) {		/* stiff, light, lightly damped */
			q.k1 *= 10;
			q.c1 /= 20;
			q.mt /= 3;
		} else if (v == 2) {	/* heavy damping */
			q.c1 *= 30;
			q.c2 *= 30;
		}
		for (f = 0.05; f <= 20000; f *= 1.07) {
			if (rail_vehicle_wheel_frf(&q, f, hw) < 0 ||
			    (rc = rail_vehicle_wheel_stiffness_how(&q, f, S,
			    RAIL_CONDENSE_MODAL)) < 0 ||
			    rail_vehicle_wheel_stiffness_how(&q, f, L,
			    RAIL_CONDENSE_LU) != 0) {
				ok = 0;
				continue;
			}
			if (rc != 0) {
				if (f > 10)
					modal_used = 0;
				continue;
			}
			if (identity_error(S, hw) > wm)
				wm = identity_error(S, hw);
			if (identity_error(L, hw) > wl)
				wl = identity_error(L, hw);
			for (rc = 0; rc < 16; rc++)
				if (cabs(S[rc] - L[rc]) / cabs(L[0]) > wd)
					wd = cabs(S[rc] - L[rc]) / cabs(L[0]);
		}
	}
	CHECK(ok && modal_used, "vehicle condensation: every route computes "
	    "at 0.05 Hz - 20 kHz for three vehicles, the modal one above 10 Hz");
	CHECK(wm < 1e-11, "modal S H_w = I to %.3g", wm);
	CHECK(wl < 1e-11, "6x6 LU S H_w = I to %.3g", wl);
	CHECK(wd < 1e-11, "modal and LU S agree to %.3g of |S_11|", wd);

	/* Undamped: the poles of D_aa^-1 lie on the frequency axis, and the
	 * route that serves must still give H_w^-1 across them. */
	q = P;
	q.c1 = q.c2 = 0;
	wm = 0;
	fres = sqrt((2 * q.k1 + q.k2) / q.mt) / (2 * M_PI);
	for (f = 0.5; f < 3 * fres; f += fres / 997) {
		if (rail_vehicle_wheel_frf(&q, f, hw) < 0 ||
		    rail_vehicle_wheel_stiffness(&q, f, S) != 0)
			continue;
		if (identity_error(S, hw) > wm)
			wm = identity_error(S, hw);
	}
	CHECK(wm < 1e-9, "undamped vehicle, 0.5 Hz - 3x the bogie bounce: "
	    "S H_w = I to %.3g", wm);
	/* A second vehicle after the first: the modes follow the change. */
	q = P;
	q.k1 *= 2;
	rail_vehicle_wheel_stiffness_how(&P, 30, L, RAIL_CONDENSE_LU);
	rail_vehicle_wheel_stiffness_how(&q, 30, S, RAIL_CONDENSE_MODAL);
	rail_vehicle_wheel_frf(&q, 30, hw);
	CHECK(identity_error(S, hw) < 1e-10, "modes rebuilt for a changed "
	    "vehicle: S H_w = I to %.3g", identity_error(S, hw));
	rail_vehicle_wheel_stiffness_how(&P, 30, S, RAIL_CONDENSE_MODAL);
	rail_vehicle_wheel_frf(&P, 30, hw);
	CHECK(identity_error(S, hw) < 1e-10, "and back: %.3g",
	    identity_error(S, hw));
}

/* H_t from the gaps between neighbouring wheels: for layouts in any
 * order, with wheels at one place, and beyond the stack limit (9 wheels),
 * K_d from rail_forces inverts H_t + H_w + H_c built here from
 * rail_receptance distance by distance. */
static void
test_layout_frf(void)
{
	static const double lay[][9] = {
		{ 0, 2.5, 15.7, 18.2 },			/* sorted */
		{ 9.1, -6.6, 6.6, -9.1 },		/* shuffled */
		{ 3, 3, -1.5, 7.25, 0.4 },		/* two at one place */
		{ 0, 1.8, 1.8, 20, 5.5, -3, 12.2, 8, 1 },	/* 9 wheels */
	};
	static const size_t nw[] = { 4, 4, 5, 9 };
	double worst = 0;
	size_t c, i, j, l;
	int ok = 1;

	for (c = 0; c < sizeof nw / sizeof nw[0]; c++) {
		rail_system sys;
		double f, V;
		int mi;

		memset(&sys, 0, sizeof sys);
		sys.n = nw[c];
		sys.x = lay[c];
		/* moving load at 10 and 60 m/s; moving irregularity (V = 0 in
		 * the receptance) at 60 m/s */
		for (mi = 0; mi < 3; mi++)
			for (f = 3; f < 2000; f *= 1.9) {
				double complex kd[81], a[81], h;
				double psd[9];

				V = mi == 0 ? 10 : 60;
				sys.moving_irregularity = mi == 2;
				if (rail_forces(&P, &sys, V, f, kd, psd, NULL,
				    NULL) < 0) {
					ok = 0;
					continue;
				}
				for (i = 0; i < sys.n; i++)
					for (j = 0; j < sys.n; j++) {
						double xi = sys.x[i] - sys.x[j];

						rail_receptance(&P, f, mi == 2 ? 0 : V,
						    &xi, 1, &h);
						a[i * sys.n + j] = h + (i == j ?
						    rail_free_wheel_frf(&P, f) + 1 / P.kc : 0);
					}
				for (i = 0; i < sys.n; i++)
					for (j = 0; j < sys.n; j++) {
						double complex s = 0;

						for (l = 0; l < sys.n; l++)
							s += a[i * sys.n + l] * kd[l * sys.n + j];
						s -= i == j;
						if (cabs(s) > worst)
							worst = cabs(s);
					}
			}
	}
	CHECK(ok && worst < 1e-9, "H_t by gaps: K_d (H_t + H_w + H_c) = I for "
	    "shuffled, coincident and 9-wheel layouts: worst %.3g", worst);
}

/* Eq. 24-25: the two-wheel forces against the general matrix path. */
static void
test_two_wheels(void)
{
	double x[2], L = 2.5, worst = 0, worstp = 0;
	rail_system sys;
	double f;
	int v;

	x[0] = 0;
	x[1] = -L;
	memset(&sys, 0, sizeof sys);
	sys.n = 2;
	sys.x = x;
	sys.excitation = RAIL_EXC_ACTIVE;
	sys.active = 0;
	for (v = 0; v <= 100; v += 100)
		for (f = 3; f < 1500; f *= 1.07) {
			double complex kd[4], hh[3], D, den, fa, fp;
			double xi[3] = { 0, L, -L }, psd[2], sr;
			double complex eta_i, eta_r, dn;
			double V = v ? v : 40;

			sys.moving_irregularity = v == 0;
			if (rail_forces(&P, &sys, V, f, kd, psd, NULL, NULL) < 0 ||
			    rail_receptance(&P, f, v, xi, 3, hh) < 0) {
				CHECK(0, "two wheels: %s", rail_error());
				return;
			}
			D = hh[0] + 1 / P.kc - 1 / (P.mw * pow(2 * M_PI * f, 2));
			den = D * D - hh[1] * hh[2];
			fa = D / den;
			fp = -hh[2] / den;
			if (crel(kd[0], fa) > worst)
				worst = crel(kd[0], fa);
			if (crel(kd[2], fp) > worst)
				worst = crel(kd[2], fp);
			sr = rail_fra_psd_hz(&P, f, V);
			if (fabs(psd[0] - cabs(fa) * cabs(fa) * sr) >
			    worstp * cabs(fa) * cabs(fa) * sr)
				worstp = fabs(psd[0] / (cabs(fa) * cabs(fa) * sr)
				    - 1);
			if (fabs(psd[1] / (cabs(fp) * cabs(fp) * sr) - 1) > worstp)
				worstp = fabs(psd[1] / (cabs(fp) * cabs(fp) * sr)
				    - 1);
			/* The same denominator through eta. */
			rail_eta(&P, f, v, L, &eta_i, &eta_r, &dn);
			if (crel(dn, den) > worst)
				worst = crel(dn, den);
			if (crel(dn, D * D * (1 - eta_r)) > worst)
				worst = crel(dn, D * D * (1 - eta_r));
			if (crel(eta_i * eta_i * hh[1] / hh[2], eta_r) > worst)
				worst = crel(eta_i * eta_i * hh[1] / hh[2], eta_r);
		}
	CHECK(worst < 1e-10, "Eq. 24-25 closed forms = K_d of the matrix path "
	    "(moving load and moving irregularity): worst rel %.3g", worst);
	CHECK(worstp < 1e-10, "force PSDs = |F|^2 S_r: worst rel %.3g", worstp);
}

/* Uncorrelated excitation is the sum of the active-wheel cases; the
 * correlated one has the cross terms of Eq. 23 (checked against a direct
 * sum with explicit delays). */
static void
test_excitations(void)
{
	double x[4], f = 431, V = 23;
	double complex kd[16];
	double un[4], act[4][4], co[4], sum, worst = 0, worstc = 0;
	rail_system sys;
	int i, j;

	x[0] = P.a + P.b;
	x[1] = P.a - P.b;
	x[2] = -P.a + P.b;
	x[3] = -P.a - P.b;
	memset(&sys, 0, sizeof sys);
	sys.n = 4;
	sys.x = x;
	sys.vehicle = 1;
	if (rail_forces(&P, &sys, V, f, kd, un, NULL, NULL) < 0) {
		CHECK(0, "forces: %s", rail_error());
		return;
	}
	sys.excitation = RAIL_EXC_ACTIVE;
	for (j = 0; j < 4; j++) {
		sys.active = (size_t)j;
		rail_forces(&P, &sys, V, f, NULL, act[j], NULL, NULL);
	}
	for (i = 0; i < 4; i++) {
		sum = act[0][i] + act[1][i] + act[2][i] + act[3][i];
		if (fabs(sum / un[i] - 1) > worst)
			worst = fabs(sum / un[i] - 1);
	}
	CHECK(worst < 1e-12, "uncorrelated = sum of the four active-wheel "
	    "cases: worst rel %.3g", worst);
	sys.excitation = RAIL_EXC_CORRELATED;
	rail_forces(&P, &sys, V, f, NULL, co, NULL, NULL);
	for (i = 0; i < 4; i++) {
		/* One profile, met by wheel j a time (x0 - xj)/V after wheel 0:
		 * F_i = sum_j K_ij e^{-i w (x0 - xj)/V} R_0. */
		double complex fi = 0;
		double w = 2 * M_PI * f;

		for (j = 0; j < 4; j++)
			fi += kd[i * 4 + j] * cexp(-I * w * (x[0] - x[j]) / V);
		if (fabs(co[i] / (cabs(fi) * cabs(fi) *
		    rail_fra_psd_hz(&P, f, V)) - 1) > worstc)
			worstc = fabs(co[i] / (cabs(fi) * cabs(fi) *
			    rail_fra_psd_hz(&P, f, V)) - 1);
	}
	CHECK(worstc < 1e-12, "correlated excitation = one profile with time "
	    "delays: worst rel %.3g", worstc);
}

static void
test_fra(void)
{
	rail_params p = P;
	double V = 16.6, f = 10, W = 2 * M_PI * f / V;
	/* Class 6 by hand, SI: 0.0339 cm2 rad/m = 3.39e-6 m. */
	double Sr = 1 * 3.39e-6 * 0.8245 * 0.8245 / (W * W * (W * W +
	    0.8245 * 0.8245));

	CHECK(p.fra_class == 6, "default FRA class 6");
	CHECK_CLOSE(p.fra_Av, 3.39e-6, 1e-12, 0, "class 6 Av in SI");
	CHECK_CLOSE(rail_fra_psd_hz(&p, f, V), Sr * 2 * M_PI / V, 1e-12, 0,
	    "S_r per Hz = 2 pi S_r(omega/V)/V");
	CHECK(rail_params_set(&p, "fra_class=1") == 0 &&
	    fabs(p.fra_Av - 1.2107e-4) < 1e-12, "class 1 Av = 1.2107 cm2 rad/m");
	CHECK(rail_params_set(&p, "fra_class=0") < 0, "class 0 refused: %s",
	    rail_error());
	CHECK(rail_params_set(&p, "fra_class=7") < 0, "class 7 refused");
}

static void
test_params(void)
{
	rail_params p = P;
	char path[] = "/tmp/rail-params-XXXXXX";
	FILE *f;
	int fd;

	CHECK_CLOSE(P.s, 40e6 / 0.6, 1e-12, 0, "s = 40 MN/m / 0.6 m");
	CHECK_CLOSE(P.GA * P.kappa, 246.8e6, 1e-12, 0, "GA kappa");
	CHECK_CLOSE(P.EI, 6.42e6, 1e-12, 0, "EI in N m2");
	CHECK_CLOSE(P.Jb, 8.994e5, 1e-12, 0, "Jb");
	CHECK(rail_params_set(&p, "s=10MN/m/0.6m") == 0 &&
	    fabs(p.s - 10e6 / 0.6) < 1e-6, "--set s=10MN/m/0.6m");
	{
		const char *a[] = { "fra_Av=1e-6", " fra_class = 3", "EI=7e6" };
		const char *b[] = { "fra_class=3", "EI=7e6", "fra_Av=1e-6" };
		const char *bad[] = { "fra_class=3", "nope=1" };
		rail_params pa = P, pb = P, pc = P, pd = P;

		CHECK(rail_params_set_all(&pa, a, 3) == 0 &&
		    rail_params_set_all(&pb, b, 3) == 0 && pa.fra_Av == 1e-6 &&
		    pb.fra_Av == 1e-6 && pa.fra_class == 3 && pa.EI == 7e6 &&
		    memcmp(&pa, &pb, sizeof pa) == 0,
		    "set_all: classes first, so fra_Av holds in either order");
		CHECK(rail_params_set(&pc, "fra_class=3") == 0 &&
		    rail_params_set_all(&pd, b, 1) == 0 && pc.fra_Av == pd.fra_Av &&
		    pc.fra_Av != P.fra_Av, "set_all: a class alone sets its Av");
		CHECK(rail_params_set_all(&pd, bad, 2) < 0 &&
		    strstr(rail_error(), "nope") != NULL,
		    "set_all: an unknown name fails (%s)", rail_error());
	}
	CHECK(rail_params_set(&p, "kc = 1.2 GN/m") == 0 &&
	    fabs(p.kc - 1.2e9) < 1e-3, "units in --set");
	CHECK(rail_params_set(&p, "nope=1") < 0 &&
	    strstr(rail_error(), "unknown") != NULL, "unknown name: %s",
	    rail_error());
	CHECK(rail_params_set(&p, "k1=-5") < 0, "negative stiffness: %s",
	    rail_error());
	CHECK(rail_params_set(&p, "EI=5 m") < 0, "wrong dimension: %s",
	    rail_error());
	CHECK(rail_params_set(&p, "EI") < 0, "no '='");
	p = P;
	p.a = 1;
	CHECK(rail_params_check(&p) < 0, "a < b refused");

	fd = mkstemp(path);
	f = fdopen(fd, "w");
	fprintf(f, "# comment\n\nmw = 900 kg # trailing\nk1 = -3\n");
	fclose(f);
	p = P;
	CHECK(rail_params_load(&p, path) < 0 && strstr(rail_error(), path) &&
	    strstr(rail_error(), "line 4"), "bad file names file and line: %s",
	    rail_error());
	CHECK(p.mw == 900, "earlier lines applied");
	f = fopen(path, "w");
	fprintf(f, "mw 900\n");
	fclose(f);
	CHECK(rail_params_load(&p, path) < 0 && strstr(rail_error(), "line 1"),
	    "missing '=': %s", rail_error());
	remove(path);
	CHECK(rail_params_load(&p, path) < 0, "missing file: %s", rail_error());
}

static void
test_layout(void)
{
	rail_layout l;
	double *sp;
	size_t n, i;

	if (rail_layout_load(&l, "train-metro3") < 0) {
		CHECK(0, "layout: %s", rail_error());
		return;
	}
	CHECK(l.n == 12, "three cars, 12 wheels");
	CHECK_CLOSE(l.x[0] - l.x[1], 2.5, 1e-12, 0, "wheelbase 2b");
	CHECK_CLOSE(l.x[3] - l.x[4], 3.55, 1e-12, 0, "c = 3.55 m between cars");
	CHECK_CLOSE(l.x[0] - l.x[4], 21.75, 1e-12, 0, "car length 21.75 m");
	rail_layout_spacings(&l, 10, &sp, &n);
	CHECK(n == 4 && fabs(sp[0] - 2.5) < 1e-12 && fabs(sp[1] - 3.55) < 1e-12
	    && fabs(sp[2] - 6.05) < 1e-12 && fabs(sp[3] - 8.55) < 1e-12,
	    "spacings up to 10 m: 2.5 3.55 6.05 8.55");
	for (i = 1; i < n; i++)
		if (!(sp[i] > sp[i - 1] + 1e-3))
			CHECK(0, "spacings ascending and distinct");
	free(sp);
	rail_layout_free(&l);
	if (rail_layout_load(&l, "vehicle-metro") < 0) {
		CHECK(0, "layout: %s", rail_error());
		return;
	}
	CHECK(l.n == 4 && fabs(l.x[0] - 9.1) < 1e-12 && fabs(l.x[3] + 9.1) <
	    1e-12, "vehicle file: wheels at +-a +-b");
	rail_layout_spacings(&l, 100, &sp, &n);
	CHECK(n == 4 && fabs(sp[0] - 2.5) < 1e-12 && fabs(sp[1] - 13.2) < 1e-12
	    && fabs(sp[2] - 15.7) < 1e-12 && fabs(sp[3] - 18.2) < 1e-12,
	    "vehicle spacings 2b, 2a-2b, 2a, 2a+2b");
	free(sp);
	rail_layout_free(&l);
	CHECK(rail_layout_load(&l, "no-such-train") < 0, "unknown preset: %s",
	    rail_error());
}

static void
test_predict(void)
{
	static const double Ls[] = { 1.25, 2.5, 3.75, 5, 13.2, 18.2 };
	static const double Vs[] = { 0, 40, 100 };
	size_t i, j, k;
	int ok = 1, okb = 1, okord = 1, okasc = 1, nt = 0;
	double worst = 0;

	for (i = 0; i < 6; i++)
		for (k = 0; k < 3; k++) {
			rail_prediction *pr;
			size_t n;

			if (rail_predict(&P, Vs[k], Ls[i], 100, 1500, &pr, &n) <
			    0) {
				CHECK(0, "predict: %s", rail_error());
				return;
			}
			for (j = 0; j < n; j++) {
				double complex a, b, c;

				nt++;
				rail_eta(&P, pr[j].freq_hz, Vs[k], Ls[i], NULL, &c,
				    NULL);
				if (fabs(carg(c)) > worst)
					worst = fabs(carg(c));
				/* A sign change of Arg within +-0.005 Hz. */
				rail_eta(&P, pr[j].freq_hz - 0.005, Vs[k], Ls[i],
				    NULL, &a, NULL);
				rail_eta(&P, pr[j].freq_hz + 0.005, Vs[k], Ls[i],
				    NULL, &b, NULL);
				if (!((carg(a) > 0) != (carg(b) > 0)))
					okb = 0;
				if (fabs(cabs(c) - pr[j].eta_r_mag) > 1e-12 ||
				    fabs(pr[j].amplification * (1 - cabs(c)) - 1)
				    > 1e-12)
					ok = 0;
				/* Near the pad resonance the phase may turn back
				 * and cross the same 2 n pi twice. */
				if (j > 0 && abs(pr[j].order - pr[j - 1].order) > 1)
					okord = 0;
				if (j > 0 && !(pr[j].freq_hz > pr[j - 1].freq_hz))
					okasc = 0;
			}
			free(pr);
		}
	CHECK(nt > 30, "%d predictions for 6 spacings x 3 speeds", nt);
	CHECK(worst < 1e-7, "Arg(eta_r) = 2 n pi at the predictions: worst "
	    "|Arg| %.3g rad", worst);
	CHECK(okb, "each prediction within 0.005 Hz of the phase crossing");
	CHECK(ok, "|eta_r| and 1/(1 - |eta_r|) reported");
	CHECK(okord, "orders step by at most one");
	CHECK(okasc, "ascending frequencies");
	{
		/* A longer spacing gives more orders in the band, as the
		 * round trip grows. */
		rail_prediction *a, *b;
		size_t na, nb;

		rail_predict(&P, 40, 2.5, 400, 1000, &a, &na);
		rail_predict(&P, 40, 5, 400, 1000, &b, &nb);
		CHECK(nb > na && na >= 1, "2.5 m: %zu, 5 m: %zu orders in "
		    "400-1000 Hz", na, nb);
		free(a);
		free(b);
	}
}

/* Quartics of known roots, including a double root, which the closed form
 * cannot resolve and the companion-matrix fallback must. */
static void
test_quartic(void)
{
	double complex r[4], got[4], c[5];
	unsigned seed = 12345;
	int t, i, j, ok = 1;
	double worst = 0;

	for (t = 0; t < 2000; t++) {
		for (i = 0; i < 4; i++) {
			double re, im;

			seed = seed * 1103515245u + 12345u;
			re = (double)(seed >> 8) / (1 << 24) * 20 - 10;
			seed = seed * 1103515245u + 12345u;
			im = (double)(seed >> 8) / (1 << 24) * 20 - 10;
			r[i] = re + I * im;
		}
		if (t % 4 == 3)
			r[1] = r[0] + 1e-3;	/* close roots */
		/* c4 (k - r0)(k - r1)(k - r2)(k - r3) */
		c[4] = 2.5 + I;
		c[3] = -c[4] * (r[0] + r[1] + r[2] + r[3]);
		c[2] = c[4] * (r[0] * r[1] + r[0] * r[2] + r[0] * r[3] +
		    r[1] * r[2] + r[1] * r[3] + r[2] * r[3]);
		c[1] = -c[4] * (r[0] * r[1] * r[2] + r[0] * r[1] * r[3] +
		    r[0] * r[2] * r[3] + r[1] * r[2] * r[3]);
		c[0] = c[4] * r[0] * r[1] * r[2] * r[3];
		if (rail_quartic_roots(c, got) < 0) {
			ok = 0;
			continue;
		}
		for (i = 0; i < 4; i++) {
			double best = INFINITY;

			for (j = 0; j < 4; j++)
				if (cabs(got[j] - r[i]) < best)
					best = cabs(got[j] - r[i]);
			if (best / (1 + cabs(r[i])) > worst)
				worst = best / (1 + cabs(r[i]));
		}
	}
	CHECK(ok && worst < 1e-9, "2000 random quartics: roots recovered, "
	    "worst %.3g", worst);
	/* (k - 1)^2 (k + 2)(k - 3i): a double root. */
	c[4] = 1;
	r[0] = r[1] = 1;
	r[2] = -2;
	r[3] = 3 * I;
	c[3] = -(r[0] + r[1] + r[2] + r[3]);
	c[2] = r[0] * r[1] + r[0] * r[2] + r[0] * r[3] + r[1] * r[2] +
	    r[1] * r[3] + r[2] * r[3];
	c[1] = -(r[0] * r[1] * r[2] + r[0] * r[1] * r[3] + r[0] * r[2] * r[3] +
	    r[1] * r[2] * r[3]);
	c[0] = r[0] * r[1] * r[2] * r[3];
	CHECK(rail_quartic_roots(c, got) == 0, "double root solved");
	{
		int n1 = 0, n2 = 0, n3 = 0;

		for (i = 0; i < 4; i++) {
			n1 += cabs(got[i] - 1) < 1e-6;
			n2 += cabs(got[i] + 2) < 1e-12;
			n3 += cabs(got[i] - 3 * I) < 1e-12;
		}
		CHECK(n1 == 2 && n2 == 1 && n3 == 1, "double root: 1, 1, -2, 3i "
		    "(to 1e-6 for the double root)");
	}
}

/* The order of a prediction is the unwrapped phase over -2 pi there. */
static void
test_unwrapped(void)
{
	rail_prediction *pr;
	size_t n, j;
	double *f, *ph;
	int ok = 1;

	if (rail_predict(&P, 40, 3.55, 100, 1200, &pr, &n) < 0 || n == 0) {
		CHECK(0, "predict: %s", rail_error());
		return;
	}
	f = calloc(n, sizeof *f);
	ph = calloc(n, sizeof *ph);
	for (j = 0; j < n; j++)
		f[j] = pr[j].freq_hz;
	if (rail_eta_r_unwrapped(&P, 40, 3.55, f, n, ph) < 0)
		ok = 0;
	for (j = 0; ok && j < n; j++)
		if (fabs(ph[j] + 2 * M_PI * pr[j].order) > 1e-6)
			ok = 0;
	CHECK(ok, "unwrapped Arg(eta_r) = -2 pi n at the %zu predictions", n);
	free(f);
	free(ph);
	free(pr);
}

static void
test_accel(void)
{
	double f[3] = { 0, 100, 600 }, psd[3], u[4], x[4];
	rail_system sys;

	if (rail_model_rail_accel_psd(&P, 16.667, f, 3, psd) < 0) {
		CHECK(0, "accel psd: %s", rail_error());
		return;
	}
	x[0] = P.a + P.b;
	x[1] = P.a - P.b;
	x[2] = -P.a + P.b;
	x[3] = -P.a - P.b;
	memset(&sys, 0, sizeof sys);
	sys.n = 4;
	sys.x = x;
	sys.vehicle = 1;
	rail_forces(&P, &sys, 16.667, 600, NULL, NULL, u, NULL);
	CHECK(psd[0] == 0, "acceleration PSD 0 at 0 Hz");
	CHECK_CLOSE(psd[2], u[0] * pow(2 * M_PI * 600, 4), 1e-12, 0,
	    "acceleration PSD = omega^4 S_Ut[1][1]");
	CHECK(psd[1] > 0 && psd[2] > 0, "positive");
}

/* The wheel layout: bogie centres at +-a, wheels at +-b about each. */
static void
test_wheels(void)
{
	rail_params p = P;
	double x[4];

	/* Exact in binary: the sums are too. */
	p.a = 8.75;
	p.b = 1.25;
	rail_vehicle_wheels(&p, x);
	CHECK(x[0] == 10 && x[1] == 7.5 && x[2] == -7.5 && x[3] == -10,
	    "a = 8.75, b = 1.25: wheels at 10 7.5 -7.5 -10 m, leading first "
	    "(got %g %g %g %g)", x[0], x[1], x[2], x[3]);
	p.a = 8.7;
	rail_vehicle_wheels(&p, x);
	CHECK_CLOSE((x[0] + x[1]) / 2, p.a, 1e-15, 0, "front bogie at +a");
	CHECK_CLOSE((x[2] + x[3]) / 2, -p.a, 1e-15, 0, "rear bogie at -a");
	CHECK_CLOSE(x[0] - x[1], 2 * p.b, 1e-15, 0, "wheelbase 2b");
}

int
main(void)
{
	if (rail_params_default(&P) < 0) {
		printf("Bail out! %s\n", rail_error());
		return 1;
	}
	test_eb_limit();
	test_static();
	test_symmetry();
	test_continuity();
	test_poles();
	test_errors();
	test_passivity();
	test_quarter_car();
	test_condensation();
	test_layout_frf();
	test_two_wheels();
	test_excitations();
	test_fra();
	test_params();
	test_layout();
	test_predict();
	test_accel();
	test_wheels();
	test_quartic();
	test_unwrapped();
	return unit_done();
}
