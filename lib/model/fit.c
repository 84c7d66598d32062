/*
 * railfit's core: named model parameters fitted to the measured peaks of
 * a campaign, so that the predicted interference frequencies (Eq. 38) of
 * each record, at its own speed, meet the peaks paired with them.
 *
 * rail_fit runs in stages: the set-up (fit_setup), the global stage over
 * the ranges of real tracks and vehicles (global_stage, below), the local
 * fit from its best starts (local_fit: the robust phase, the least
 * squares, the covariance), the verdict between them (verdict: fits,
 * ambiguous, does not fit), the sensitivity to the parameters held fixed
 * (sensitivity) and the block.  What follows describes the local fit.
 *
 * The parameters are fitted as x = ln(value), so that they stay positive
 * and the steps are relative.  The predictions of a record depend on its
 * speed only through the convection of the moving load, a fraction of a
 * percent over the campaign; so the band is walked (rail_predictions) at
 * no more than RAIL_FIT_NODES speeds, the campaign's own when it has that
 * few, else Chebyshev nodes over its range, and every prediction followed
 * over the nodes is interpolated to each record's speed by the barycentric
 * Lagrange formula (Berrut and Trefethen, SIAM Review 46 (2004) 501-517).
 * The derivative of a root f with respect to x_j comes from the implicit
 * function theorem on g = Arg(eta_r(f, x)) = 0 mod 2 pi: df/dx_j =
 * -(dg/dx_j) / (dg/df), both by finite differences at the root.  The band
 * is walked at the start of each phase; at the other steps each root is
 * moved to the new parameters from its first-order guess and polished by
 * Newton steps, the walk standing in when that fails.
 *
 * What is paired and fitted, though, is not the root but the maximum of
 * the model's rail PSD near it (peak_nodes, peakloc.c: a measured peak is
 * a maximum of the response, 0.2 to 0.5 % below the root), or where
 * railpeaks would see that maximum when a record says how its peaks were
 * found (measured_peak), located at every node and every evaluation, with
 * its own derivatives by the implicit function theorem on d ln S / df = 0;
 * so the Jacobian is that of the maxima, and nothing is held fixed between
 * iterations.
 *
 * The pairing is railmatch's (the nearest prediction within the tolerance,
 * of |eta_r| >= min_eta) and is made again at every step, so that a peak
 * may change partner as the fit moves.  Residuals are (f - f_pred) / sd,
 * sd the peak's frequency uncertainty (its own, or df / sqrt(12), a bin).
 * Phase 1 is an M-estimate with Tukey's biweight (c = 4.685 times the
 * residuals' MAD scale, or their uncertainty where that is larger), which
 * an outlier cannot drag; phase 2 keeps the
 * peaks within 3.5 of those scales (no weight on the others) and solves the
 * weighted least squares, whose covariance s^2 (J^T W J)^-1, s^2 the
 * residual scatter per degree of freedom (or White's estimate where it is
 * larger), gives the 95 % intervals with Student's t.  Both phases take Levenberg-Marquardt steps (Marquardt,
 * J. SIAM 11 (1963) 431-441): a step is kept only when the cost falls.
 * A parameter on which the paired predictions hardly depend (doubling it
 * moves them by less than one uncertainty in all) is not fitted and is
 * reported as undetermined, at its start value, with the interval 0 to
 * inf; a fit with fewer paired peaks than parameters + 1 is refused.
 * Only the peaks inside each record's band are paired, and not one that
 * a pinned-pinned mode (rail_pinned_pinned, as railmatch predicts it)
 * lies nearer to than any interference.
 */
#include "fit.h"
#include "peakloc.h"
#include "welch.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAIL_FIT_NODES 7
#define SCAN_NWIN 32		/* windows of the global stage's scan */
#define NLOC RAIL_PEAKLOC_NLOC
#define TUKEY_C 4.685
#define KEEP_C 3.5
#define MAX_ITER 60

#define P RAIL_FIT_MAX

/* A prediction followed over the speed nodes: the root of the phase
 * condition and, when the model's rail PSD has one near it at every node
 * (peak), that PSD's maximum, which is what is paired and fitted. */
struct ftrack {
	double L;
	double f[RAIL_FIT_NODES], eta[RAIL_FIT_NODES];
	double d[RAIL_FIT_NODES][P];	/* df/dx_j */
	int peak;
	double m[RAIL_FIT_NODES];	/* the maximum (f where !peak) */
	double dm[RAIL_FIT_NODES][P];	/* dm/dx_j */
	/* ln S - ln S(m) at m + (j - NLOC / 2) delta (measured) */
	double u[RAIL_FIT_NODES][NLOC];
};

/* The state at one x: the parameters, the tracks, the residuals. */
struct state {
	rail_params p;
	double x[P];
	struct ftrack *tr;
	size_t ntr;
	double cost;
};

struct fit {
	const rail_fit_opts *o;
	const rail_fit_record *rec;
	size_t nrec, npk, np;		/* records, peaks, parameters */
	size_t *first;			/* first peak of each record */
	int active[P];			/* fitted (not undetermined) */
	double V[RAIL_FIT_NODES], bw[RAIL_FIT_NODES];
	size_t nodes;
	double flo, fhi;
	/* per peak, at the current state */
	long *pair;			/* track, or -1 */
	double *r, *J, *w, *sd, *fp;
	double scale;			/* robust scale of the residuals */
	int phase;
	double delta;			/* of the local curve (0: none needed) */
	/* the start (every other parameter too) and its logarithms */
	rail_params p0;
	double x0[P], v0[P];
	size_t nin;			/* peaks inside their record's band */
	/* where the global stage scans: the reach of the peaks, merged */
	double win[2 * SCAN_NWIN];
	size_t nwin;
};

static double *
xfield(rail_params *p, const char *name)
{
	return rail_params_field(p, name);
}

static void
set_x(struct fit *F, struct state *s, const double *x)
{
	size_t j;

	for (j = 0; j < F->np; j++) {
		s->x[j] = x[j];
		*xfield(&s->p, F->o->names[j]) = exp(x[j]);
	}
}

static int
arg_eta(const rail_params *p, double f, double V, double L, double *g)
{
	double complex er;

	if (rail_eta(p, f, V, L, NULL, &er, NULL) < 0)
		return -1;
	*g = carg(er);
	return 0;
}

/* The derivatives of a predicted root f (speed V, spacing L) of the
 * parameters p with respect to the logarithms of the n named ones that are
 * active (0 for the others). */
static int
root_slopes(const rail_params *p, double f, double V, double L,
    const char *const *names, const int *active, size_t n, double *d)
{
	rail_params q = *p;
	double g0, g1, gf, h = 1e-6;
	size_t j;

	if (arg_eta(p, f, V, L, &g0) < 0 ||
	    arg_eta(p, f * (1 + h), V, L, &g1) < 0)
		return -1;
	gf = (g1 - g0) / (f * h);
	for (j = 0; j < n; j++) {
		double *v = xfield(&q, names[j]), v0 = *v;

		d[j] = 0;
		if (!active[j])
			continue;
		*v = v0 * exp(h);
		if (arg_eta(&q, f, V, L, &g1) < 0)
			return -1;
		*v = v0;
		d[j] = gf != 0 ? -(g1 - g0) / h / gf : 0;
	}
	return 0;
}

/* The derivatives of a predicted root f (speed V, spacing L) at s. */
static int
root_derivatives(struct fit *F, const struct state *s, double f, double V,
    double L, double *d)
{
	return root_slopes(&s->p, f, V, L, F->o->names, F->active, F->np, d);
}

#define PEAK_REACH 0.02			/* of the root, either way */

/*
 * The maxima of every track of s at every node: searched within
 * PEAK_REACH of the root from the seed, the root itself or (from, when
 * the track was followed from another state) the maximum there moved by
 * its derivatives.  A track the pairing cannot use (|eta_r| below
 * min_eta at every node), a spacing the half vehicle lacks (the gap
 * between cars: its PSD has no such interference), or near whose root
 * the PSD has no maximum at some node, keeps the roots (peak 0).
 */
/* Whether two wheels of the half vehicle are L apart: the PSD at its first
 * contact point has that interference, and no other spacing's. */
static int
vehicle_spacing(const rail_params *p, double L)
{
	double w[4];
	int i, j;

	rail_vehicle_wheels(p, w);
	for (i = 0; i < 4; i++)
		for (j = i + 1; j < 4; j++)
			if (fabs(fabs(w[i] - w[j]) - L) <= 1e-6 * L)
				return 1;
	return 0;
}

static int
peak_nodes(const struct fit *F, struct state *s, const struct state *from,
    const double *dx)
{
	size_t i, k, j;

	for (i = 0; i < s->ntr; i++) {
		struct ftrack *x = &s->tr[i];
		const struct ftrack *a = from != NULL ? &from->tr[i] : NULL;
		double emax = 0;
		int rc;

		for (k = 0; k < F->nodes; k++)
			emax = fmax(emax, x->eta[k]);
		/* A spacing the half vehicle lacks has no maximum of its
		 * own nearby; one of another series might lie within reach. */
		x->peak = emax >= F->o->min_eta && vehicle_spacing(&s->p, x->L);
		for (k = 0; k < F->nodes && x->peak; k++) {
			double seed = x->f[k], lo = x->f[k] * (1 - PEAK_REACH),
			    hi = x->f[k] * (1 + PEAK_REACH);

			if (a != NULL && a->peak) {
				seed = a->m[k];
				for (j = 0; j < F->np; j++)
					seed += a->dm[k][j] * dx[j];
				/* A long step may carry the moved maximum out
				 * of the reach of the new root: seed from the
				 * root then, rather than lose the track's
				 * maximum (its prediction would jump back to
				 * the root). */
				if (!(seed > lo && seed < hi))
					seed = x->f[k];
			}
			rc = rail_peakloc_max(&s->p, F->V[k], seed, lo, hi,
			    &x->m[k]);
			if (rc == 1)
				rc = rail_peakloc_polish(&s->p, F->V[k],
				    F->o->names, F->active, F->np, F->delta,
				    &x->m[k], x->dm[k], x->u[k]);
			if (rc < 0)
				return -1;
			x->peak = rc == 1;
		}
		if (!x->peak) {
			memcpy(x->m, x->f, sizeof x->m);
			memcpy(x->dm, x->d, sizeof x->dm);
		}
	}
	return 0;
}

/* The predictions at every node, followed over the nodes, at s. */
static int
predict_nodes(struct fit *F, struct state *s)
{
	rail_prediction *pr[RAIL_FIT_NODES] = { NULL };
	size_t npr[RAIL_FIT_NODES] = { 0 }, k, i, t, nt = 0;
	struct ftrack *tr = NULL;
	int rc = -1;

	for (k = 0; k < F->nodes; k++)
		if (rail_predictions(&s->p, F->V[k], F->o->spacing,
		    F->o->nspacing, F->flo, F->fhi, 0, &pr[k], &npr[k]) < 0)
			goto out;
	if (npr[0] > 0 && (tr = rail_calloc(npr[0], sizeof *tr)) == NULL)
		goto out;
	for (i = 0; i < npr[0]; i++) {
		struct ftrack *x = &tr[nt];
		int ok = 1;

		if (pr[0][i].kind != RAIL_PRED_INTERFERENCE)
			continue;
		x->L = pr[0][i].spacing_m;
		x->f[0] = pr[0][i].freq_hz;
		x->eta[0] = pr[0][i].eta_r_mag;
		/* The same interference at the other speeds: the nearest of
		 * its spacing, within 2 % (they move by a fraction of that,
		 * and neighbours lie 10 % apart or more). */
		for (k = 1; k < F->nodes && ok; k++) {
			double best = INFINITY;

			for (t = 0; t < npr[k]; t++) {
				double dd = fabs(pr[k][t].freq_hz - x->f[0]);

				if (pr[k][t].kind != RAIL_PRED_INTERFERENCE ||
				    fabs(pr[k][t].spacing_m - x->L) > 1e-9 ||
				    !(dd < best))
					continue;
				best = dd;
				x->f[k] = pr[k][t].freq_hz;
				x->eta[k] = pr[k][t].eta_r_mag;
			}
			ok = best <= 0.02 * x->f[0];
		}
		if (!ok)
			continue;
		for (k = 0; k < F->nodes; k++)
			if (root_derivatives(F, s, x->f[k], F->V[k], x->L,
			    x->d[k]) < 0)
				goto out;
		nt++;
	}
	free(s->tr);
	s->tr = tr;
	s->ntr = nt;
	tr = NULL;
	rc = peak_nodes(F, s, NULL, NULL);
out:
	for (k = 0; k < F->nodes; k++)
		free(pr[k]);
	free(tr);
	return rc;
}

/*
 * The tracks of s moved to the parameters of t (t->x set): each root
 * from its first-order guess f + sum_j df/dx_j (t.x_j - s.x_j), polished
 * by Newton steps on Arg(eta_r) = 0 (the principal value is continuous
 * there), then its new derivatives.  Far cheaper than walking the band
 * again; a root that does not settle, or lands on another, fails (-1 with
 * no message), and the caller walks the band.
 */
static int
track_nodes(struct fit *F, const struct state *s, struct state *t)
{
	struct ftrack *tr = NULL;
	double dx[P];
	size_t i, k, j;
	int it;

	if (s->ntr > 0 && (tr = rail_calloc(s->ntr, sizeof *tr)) == NULL)
		return -2;
	for (i = 0; i < s->ntr; i++) {
		const struct ftrack *a = &s->tr[i];

		tr[i].L = a->L;
		for (k = 0; k < F->nodes; k++) {
			double f = a->f[k], g, g1, h = 1e-7, step = 0;
			double complex er;

			for (j = 0; j < F->np; j++)
				f += a->d[k][j] * (t->x[j] - s->x[j]);
			for (it = 0; it < 8; it++) {
				if (arg_eta(&t->p, f, F->V[k], a->L, &g) < 0 ||
				    arg_eta(&t->p, f * (1 + h), F->V[k], a->L,
				    &g1) < 0)
					goto fail;
				if (!(g1 != g) || fabs(g) > 1)
					goto fail;
				step = -g * f * h / (g1 - g);
				f += step;
				if (fabs(step) < 1e-9 * f)
					break;
			}
			if (!(fabs(step) < 1e-6 * f) ||
			    !(fabs(f - a->f[k]) < 0.2 * a->f[k]))
				goto fail;
			if (rail_eta(&t->p, f, F->V[k], a->L, NULL, &er,
			    NULL) < 0)
				goto fail;
			tr[i].f[k] = f;
			tr[i].eta[k] = cabs(er);
			if (root_derivatives(F, t, f, F->V[k], a->L,
			    tr[i].d[k]) < 0)
				goto fail;
		}
	}
	free(t->tr);
	t->tr = tr;
	t->ntr = s->ntr;
	for (j = 0; j < F->np; j++)
		dx[j] = t->x[j] - s->x[j];
	return peak_nodes(F, t, s, dx) < 0 ? -2 : 0;
fail:
	free(tr);
	rail_error_clear();
	return -1;
}

/* Barycentric interpolation of v[0..nodes) to speed V. */
static double
interp(const struct fit *F, const double *v, size_t stride, double V)
{
	double num = 0, den = 0, q;
	size_t k;

	if (F->nodes == 1)
		return v[0];
	for (k = 0; k < F->nodes; k++) {
		if (V == F->V[k])
			return v[k * stride];
		q = F->bw[k] / (V - F->V[k]);
		num += q * v[k * stride];
		den += q;
	}
	return num / den;
}

/* What railpeaks makes of track x's peak in record R (peakloc.c). */
static double
measured_peak(const struct fit *F, const struct ftrack *x,
    const rail_fit_record *R, double m)
{
	double u[NLOC];
	size_t j;

	if (!x->peak || !R->parabolic)
		return m;
	for (j = 0; j < NLOC; j++)
		u[j] = interp(F, &x->u[0][j], NLOC, R->speed);
	return rail_peakloc_measured(u, F->delta, R->df, R->kernel_sd, m);
}

static double
tukey_rho(double u)
{
	double c2 = TUKEY_C * TUKEY_C;

	if (fabs(u) >= TUKEY_C)
		return c2 / 6;
	u = 1 - (u / TUKEY_C) * (u / TUKEY_C);
	return c2 / 6 * (1 - u * u * u);
}

static int
dbl_cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Pair every peak at s, and its residual, Jacobian row, weight and cost. */
static int
evaluate(struct fit *F, struct state *s, int rescale)
{
	size_t r, i, t, j, npp = 0;
	double cost = 0, pp[8], fpp;
	int mode;

	/* The pinned-pinned modes at s, as railmatch predicts them: a peak
	 * they explain better is not an interference peak (railfit(1)). */
	for (mode = 1; mode <= 8; mode++) {
		if (rail_pinned_pinned(&s->p, s->p.d, mode, &fpp) < 0)
			return -1;
		if (fpp > F->fhi)
			break;
		pp[npp++] = fpp;
	}
	for (r = 0; r < F->nrec; r++) {
		const rail_fit_record *R = &F->rec[r];

		for (i = 0; i < R->n; i++) {
			size_t q = F->first[r] + i;
			double fi = R->freq[i], tol, best = INFINITY;
			long bt = -1;

			tol = rail_tolerance_hz(&F->o->tol, R->df, fi);
			/* A peak outside the band is never paired. */
			for (t = 0; fi >= R->band_lo && fi <= R->band_hi &&
			    t < s->ntr; t++) {
				const struct ftrack *x = &s->tr[t];
				double ft = measured_peak(F, x, R,
				    interp(F, x->m, 1, R->speed)), dd;

				dd = fabs(ft - fi);
				if (!(dd <= tol) || !(dd < best) ||
				    interp(F, x->eta, 1, R->speed) <
				    F->o->min_eta)
					continue;
				best = dd;
				bt = (long)t;
				F->fp[q] = ft;
			}
			for (t = 0; bt >= 0 && t < npp; t++)
				if (fabs(pp[t] - fi) <= tol &&
				    fabs(pp[t] - fi) < best)
					bt = -1;
			F->pair[q] = bt;
			if (bt < 0) {
				F->r[q] = NAN;
				F->fp[q] = NAN;
				continue;
			}
			F->r[q] = (fi - F->fp[q]) / F->sd[q];
			for (j = 0; j < F->np; j++)
				F->J[q * P + j] = interp(F,
				    &s->tr[bt].dm[0][j], P, R->speed) / F->sd[q];
		}
	}
	if (rescale) {
		/* The MAD scale of the paired residuals. */
		double *a = rail_calloc(F->npk + 1, sizeof *a);
		size_t m = 0;

		if (a == NULL)
			return -1;
		for (i = 0; i < F->npk; i++)
			if (F->pair[i] >= 0)
				a[m++] = fabs(F->r[i]);
		if (m > 0) {
			qsort(a, m, sizeof *a, dbl_cmp);
			F->scale = 1.4826 * (m % 2 ? a[m / 2] :
			    0.5 * (a[m / 2 - 1] + a[m / 2]));
		}
		free(a);
		/* Never below the peaks' own uncertainty: with few peaks the
		 * MAD of residuals that happen to agree can be a tenth of it,
		 * and the peaks 3.5 of those tenths off, no outliers at all,
		 * would be dropped and the interval made as narrow. */
		if (!(F->scale > 1))
			F->scale = 1;
	}
	for (i = 0; i < F->npk; i++) {
		double u;

		if (F->pair[i] < 0) {
			F->w[i] = 0;
			cost += F->phase == 1 ? TUKEY_C * TUKEY_C / 6 :
			    KEEP_C * KEEP_C;
			continue;
		}
		u = F->r[i] / F->scale;
		if (F->phase == 1) {
			double v = 1 - (u / TUKEY_C) * (u / TUKEY_C);

			F->w[i] = fabs(u) < TUKEY_C ? v * v : 0;
			cost += tukey_rho(u);
		} else {
			F->w[i] = fabs(u) <= KEEP_C ? 1 : 0;
			cost += fabs(u) <= KEEP_C ? u * u : KEEP_C * KEEP_C;
		}
	}
	s->cost = cost;
	return 0;
}

/* The normal equations A = sum w J J^T, b = sum w J r (active only). */
static void
normal(const struct fit *F, double *A, double *b)
{
	size_t i, j, k;

	memset(A, 0, P * P * sizeof *A);
	memset(b, 0, P * sizeof *b);
	for (i = 0; i < F->npk; i++) {
		const double *Ji = &F->J[i * P];

		if (!(F->w[i] > 0))
			continue;
		for (j = 0; j < F->np; j++) {
			b[j] += F->w[i] * Ji[j] * F->r[i];
			for (k = 0; k < F->np; k++)
				A[j * P + k] += F->w[i] * Ji[j] * Ji[k];
		}
	}
}

/* Solve A x = b (n x n, stride P, symmetric positive definite) by
 * Cholesky; -1 when A is not. */
static int
cholesky_solve(const double *A0, const double *b, size_t n, double *x)
{
	double L[P * P], y[P];
	size_t i, j, k;

	memcpy(L, A0, sizeof L);
	for (j = 0; j < n; j++) {
		double d = L[j * P + j];

		for (k = 0; k < j; k++)
			d -= L[j * P + k] * L[j * P + k];
		if (!(d > 1e-14 * fabs(A0[j * P + j])) || !(d > 0))
			return -1;
		L[j * P + j] = sqrt(d);
		for (i = j + 1; i < n; i++) {
			double v = L[i * P + j];

			for (k = 0; k < j; k++)
				v -= L[i * P + k] * L[j * P + k];
			L[i * P + j] = v / L[j * P + j];
		}
	}
	for (i = 0; i < n; i++) {
		double v = b[i];

		for (k = 0; k < i; k++)
			v -= L[i * P + k] * y[k];
		y[i] = v / L[i * P + i];
	}
	for (i = n; i-- > 0;) {
		double v = y[i];

		for (k = i + 1; k < n; k++)
			v -= L[k * P + i] * x[k];
		x[i] = v / L[i * P + i];
	}
	return 0;
}

/*
 * The step for the active parameters: (A + lambda diag A) dx = b, with the
 * active ones packed.  -1 when singular.
 */
static int
lm_step(const struct fit *F, const double *A, const double *b,
    double lambda, double *dx)
{
	double As[P * P], bs[P], xs[P];
	size_t idx[P], n = 0, i, j;

	for (j = 0; j < F->np; j++)
		if (F->active[j])
			idx[n++] = j;
	memset(As, 0, sizeof As);
	for (i = 0; i < n; i++) {
		bs[i] = b[idx[i]];
		for (j = 0; j < n; j++)
			As[i * P + j] = A[idx[i] * P + idx[j]];
		As[i * P + i] *= 1 + lambda;
	}
	for (j = 0; j < F->np; j++)
		dx[j] = 0;
	if (n == 0)
		return 0;
	if (cholesky_solve(As, bs, n, xs) < 0)
		return -1;
	for (i = 0; i < n; i++)
		dx[idx[i]] = xs[i];
	return 0;
}

static void
state_free(struct state *s)
{
	free(s->tr);
	s->tr = NULL;
}

/* Levenberg-Marquardt on the current phase from *cur; returns the
 * iterations taken, -1 on error. */
/* How many parameters of p lie outside the range of real tracks and
 * vehicles (rail_params_implausible). */
static int
n_implausible(const rail_params *p)
{
	size_t pos = 0;
	char msg[160];
	int n = 0;

	while (rail_params_implausible(p, &pos, msg, sizeof msg) == 1)
		n++;
	return n;
}

static int
minimise(struct fit *F, struct state *cur, struct state *tmp, int *converged)
{
	double A[P * P], b[P], dx[P], x[P], lambda = 1e-3;
	int it, tries, rc;
	size_t j;

	*converged = 0;
	for (it = 0; it < MAX_ITER; it++) {
		double step = 0;

		if (evaluate(F, cur, F->phase == 1) < 0)
			return -1;
		normal(F, A, b);
		for (tries = 0; tries < 12; tries++) {
			if (lm_step(F, A, b, lambda, dx) < 0) {
				lambda *= 10;
				continue;
			}
			step = 0;
			for (j = 0; j < F->np; j++) {
				/* No step beyond a factor of 2 at once. */
				if (dx[j] > M_LN2)
					dx[j] = M_LN2;
				if (dx[j] < -M_LN2)
					dx[j] = -M_LN2;
				x[j] = cur->x[j] + dx[j];
				step = fmax(step, fabs(dx[j]));
			}
			tmp->p = cur->p;
			set_x(F, tmp, x);
			/*
			 * A step out of the range of real tracks and vehicles
			 * is refused as one that costs more: a wrong pairing
			 * would otherwise run a parameter down by orders of
			 * magnitude, into a model that breaks (a critical
			 * speed below the train's).
			 */
			if (n_implausible(&tmp->p) > n_implausible(&cur->p)) {
				lambda *= 4;
				continue;
			}
			/* A step where the model cannot be evaluated (a
			 * critical speed below the train's) costs more too. */
			if ((rc = track_nodes(F, cur, tmp)) == -2 ||
			    (rc == -1 && predict_nodes(F, tmp) < 0) ||
			    evaluate(F, tmp, 0) < 0) {
				rail_error_clear();
				lambda *= 4;
				continue;
			}
			if (tmp->cost <= cur->cost)
				break;
			lambda *= 4;
		}
		if (tries == 12 || step < 1e-10) {
			/* No step lowers the cost: a minimum. */
			*converged = 1;
			return it + 1;
		}
		{
			struct state t = *cur;

			*cur = *tmp;
			*tmp = t;
		}
		lambda = fmax(lambda / 3, 1e-9);
		if (step < 1e-8) {
			*converged = 1;
			return it + 1;
		}
	}
	return it;
}

static const char *fit_cols[][2] = {
	{ "record_index", "1" }, { "speed_mps", "m/s" }, { "freq_hz", "Hz" },
	{ "freq_sd_hz", "Hz" }, { "pred_start_hz", "Hz" }, { "pred_fit_hz", "Hz" },
	{ "residual_hz", "Hz" }, { "used", "1" }, { "spacing_m", "m" },
};
#define NFITCOLS (sizeof fit_cols / sizeof fit_cols[0])

void
rail_fit_opts_init(rail_fit_opts *o)
{
	memset(o, 0, sizeof *o);
	o->min_eta = 0.5;
}

/* ------------------------------------------------------------------------
 * The set-up: the names checked, the records' peaks counted, the band, the
 * speed nodes and every per-peak array.
 */

/* The speed nodes: the campaign's distinct speeds when few, else
 * Chebyshev points of the first kind over its range; and their
 * barycentric weights. */
static int
speed_nodes(struct fit *F)
{
	double *v = rail_calloc(F->nrec, sizeof *v), vmin, vmax;
	size_t m = 0, r, k, j;

	if (v == NULL)
		return -1;
	for (r = 0; r < F->nrec; r++)
		v[r] = F->rec[r].speed;
	qsort(v, F->nrec, sizeof *v, dbl_cmp);
	vmin = v[0];
	vmax = v[F->nrec - 1];
	for (r = 0; r < F->nrec; r++)
		if (m == 0 || v[r] != v[m - 1])
			v[m++] = v[r];
	if (m <= RAIL_FIT_NODES) {
		memcpy(F->V, v, m * sizeof *v);
		F->nodes = m;
	} else {
		F->nodes = RAIL_FIT_NODES;
		for (k = 0; k < F->nodes; k++)
			F->V[k] = 0.5 * (vmin + vmax) + 0.5 * (vmax - vmin) *
			    cos((2.0 * (double)k + 1) * M_PI /
			    (2.0 * RAIL_FIT_NODES));
	}
	free(v);
	for (k = 0; k < F->nodes; k++) {
		F->bw[k] = 1;
		for (j = 0; j < F->nodes; j++)
			if (j != k)
				F->bw[k] /= F->V[k] - F->V[j];
	}
	return 0;
}

static int
check_names(struct fit *F)
{
	const rail_fit_opts *o = F->o;
	size_t j, k;

	if (F->np == 0 || F->np > P)
		return rail_fail("%zu parameters to fit: give 1 to %d", F->np, P);
	for (j = 0; j < F->np; j++) {
		double *v = xfield(&F->p0, o->names[j]);

		for (k = 0; k < j; k++)
			if (strcmp(o->names[k], o->names[j]) == 0)
				return rail_fail("%s: named twice", o->names[j]);
		if (v == NULL)
			return rail_fail("%s: not a model parameter",
			    o->names[j]);
		if (!(*v > 0))
			return rail_fail("%s: starts at %g; a fitted parameter "
			    "must start positive", o->names[j], *v);
		F->v0[j] = *v;
		F->x0[j] = log(*v);
	}
	return 0;
}

static int scan_windows(struct fit *F);

static int
fit_setup(struct fit *F, const rail_params *p, const rail_fit_opts *o,
    const rail_fit_record *rec, size_t nrec)
{
	size_t r, i;

	F->o = o;
	F->rec = rec;
	F->nrec = nrec;
	F->np = o->nnames;
	F->p0 = *p;
	if (check_names(F) < 0 ||
	    (F->first = rail_calloc(nrec + 1, sizeof *F->first)) == NULL)
		return -1;
	F->flo = INFINITY;
	F->fhi = 0;
	for (r = 0; r < nrec; r++) {
		const rail_fit_record *R = &rec[r];

		F->first[r] = F->npk;
		F->npk += R->n;
		for (i = 0; i < R->n; i++)
			F->nin += R->freq[i] >= R->band_lo &&
			    R->freq[i] <= R->band_hi;
		F->flo = fmin(F->flo, R->band_lo -
		    rail_tolerance_hz(&o->tol, R->df, R->band_lo));
		F->fhi = fmax(F->fhi, R->band_hi +
		    rail_tolerance_hz(&o->tol, R->df, R->band_hi));
		/* The local curves reach the bins an estimate may use
		 * (measured_peak). */
		if (R->parabolic && R->df > 0 && R->kernel_sd >= 0)
			F->delta = fmax(F->delta, (2.5 * R->df + sqrt(3.0) *
			    R->kernel_sd) / (NLOC / 2));
	}
	F->first[nrec] = F->npk;
	if (F->npk == 0)
		return rail_fail("no peaks to fit");
	/* The predictions are followed over the band, the tolerance and a
	 * margin of 15 %, so that one near the band's edge is followed at
	 * every speed node, and one that enters the reach of the band as the
	 * fit moves is followed already; the peaks paired are the band's
	 * own (evaluate), as in railmatch. */
	F->flo = fmax(0, F->flo * 0.85);
	F->fhi = fmin(RAIL_PREDICT_MAX_HZ, F->fhi * 1.15);
	if (speed_nodes(F) < 0 || scan_windows(F) < 0 ||
	    (F->pair = rail_calloc(F->npk, sizeof *F->pair)) == NULL ||
	    (F->r = rail_calloc(F->npk, sizeof *F->r)) == NULL ||
	    (F->J = rail_calloc(F->npk * P, sizeof *F->J)) == NULL ||
	    (F->w = rail_calloc(F->npk, sizeof *F->w)) == NULL ||
	    (F->sd = rail_calloc(F->npk, sizeof *F->sd)) == NULL ||
	    (F->fp = rail_calloc(F->npk, sizeof *F->fp)) == NULL)
		return -1;
	for (r = 0; r < nrec; r++)
		for (i = 0; i < rec[r].n; i++) {
			double sd = rec[r].sd ? rec[r].sd[i] : NAN;

			if (!(sd > 0))
				sd = rec[r].df > 0 ? rec[r].df / sqrt(12.0) :
				    1e-3 * rec[r].freq[i];
			F->sd[F->first[r] + i] = sd;
		}
	return 0;
}

static void
fit_free(struct fit *F)
{
	free(F->first);
	free(F->pair);
	free(F->r);
	free(F->J);
	free(F->w);
	free(F->sd);
	free(F->fp);
}

/* ------------------------------------------------------------------------
 * The global stage.  The local fit below finds the minimum of the basin it
 * starts in; where the peaks pair with other predictions (a ~400 Hz peak
 * with the 3.55 m root instead of the 2.5 m one) that is a confident wrong
 * fit, and a start far from the truth pairs nothing at all.  So the fitted
 * parameters are first put on a grid over their ranges of real tracks and
 * vehicles (railmodel(1), logarithmic), and at each point every peak is
 * paired anew with the nearest prediction (the roots, at the campaign's
 * middle speed node: the maxima lie 0.2 to 0.5 % below them and the speeds
 * move them less, both far inside the tolerance): the cost of a peak is
 * (d / tol)^2 within the tolerance tol of its prediction and 1 beyond it,
 * or where a pinned-pinned mode is nearer, so that a basin is as wide as
 * the reach of a prediction.  The grid's best local minima, its best
 * other points (a long valley's floor may hold two basins between grid
 * points) and the start are polished by a compass search (steps halved
 * three times from half the grid's), and the best of them, with those
 * nearly as good, one of each basin, go to the local fit.
 */
#define GRID_BUDGET 400		/* points of the grid */
#define GRID_MIN_STEP 0.15	/* in ln, per parameter */
#define NCAND 5			/* local minima of the grid polished */
#define NBEST 6			/* and best other points (2 for one parameter) */
#define NLOCAL 4		/* of which fitted locally at most */

struct cand {
	double x[P];
	double cost;
};

/*
 * The roots of Arg(eta_r) = 0 mod 2 pi in [flo, fhi] at speed V, of
 * |eta_r| >= min_eta, for every spacing, and the pinned-pinned modes (kind
 * RAIL_PRED_PINNED_PINNED), into pr[0..*n) (at most max).  The global
 * stage's own scan: the wrapped phase on steps of SCAN_STEP Hz (it turns
 * by a few tenths of a radian a step for the spacings of a train in the
 * band), a root where it changes sign without wrapping, placed by linear
 * interpolation -- far cheaper than rail_predict's walk from 1 Hz with its
 * refined roots, and as good for a cost whose reach is the tolerance.
 */
#define SCAN_STEP 4.0

static int
scan_window(const rail_params *q, double V, double L, double min_eta,
    double lo, double hi, rail_prediction *pr, size_t max, size_t *n)
{
	size_t m = (size_t)ceil((hi - lo) / SCAN_STEP) + 1, k;
	double a = 0, e = 0, h = (hi - lo) / (double)(m < 2 ? 1 : m - 1);

	for (k = 0; k < m; k++) {
		double f = lo + h * (double)k, ak, ek, t;
		double complex er;

		if (rail_eta(q, f, V, L, NULL, &er, NULL) < 0)
			return -1;
		ak = carg(er);
		ek = cabs(er);
		if (k > 0 && (ak < 0) != (a < 0) && fabs(ak - a) < M_PI &&
		    *n < max) {
			t = a / (a - ak);
			if (e + t * (ek - e) >= min_eta) {
				pr[*n].kind = RAIL_PRED_INTERFERENCE;
				pr[(*n)++].freq_hz = f - (1 - t) * h;
			}
		}
		a = ak;
		e = ek;
	}
	return 0;
}

static int
scan_roots(const struct fit *F, const rail_params *q, double V,
    rail_prediction *pr, size_t max, size_t *n)
{
	double fpp;
	size_t s, w;
	int mode;

	*n = 0;
	for (s = 0; s < F->o->nspacing; s++)
		for (w = 0; w < F->nwin; w++)
			if (scan_window(q, V, F->o->spacing[s], F->o->min_eta,
			    F->win[2 * w], F->win[2 * w + 1], pr, max, n) < 0)
				return -1;
	for (mode = 1; mode <= 8 && *n < max; mode++) {
		if (rail_pinned_pinned(q, q->d, mode, &fpp) < 0)
			return -1;
		if (fpp > F->fhi)
			break;
		pr[*n].kind = RAIL_PRED_PINNED_PINNED;
		pr[(*n)++].freq_hz = fpp;
	}
	return 0;
}

/* The windows of the scan: each in-band peak's reach (its tolerance and a
 * step more), merged; the whole band when there are too many.  A root
 * outside them is beyond every peak's tolerance and costs nothing. */
static int
scan_windows(struct fit *F)
{
	double *w = rail_calloc(2 * F->nin + 2, sizeof *w);
	size_t r, i, m = 0, k;

	if (w == NULL)
		return -1;
	for (r = 0; r < F->nrec; r++)
		for (i = 0; i < F->rec[r].n; i++) {
			const rail_fit_record *R = &F->rec[r];
			double fi = R->freq[i], tol;

			if (!(fi >= R->band_lo && fi <= R->band_hi))
				continue;
			tol = rail_tolerance_hz(&F->o->tol, R->df, fi) +
			    SCAN_STEP;
			w[2 * m] = fmax(fi - tol, fmax(F->flo, 1));
			w[2 * m++ + 1] = fi + tol;
		}
	/* Sorted by their low ends (pairs of doubles), then merged. */
	qsort(w, m, 2 * sizeof *w, dbl_cmp);
	F->nwin = 0;
	for (k = 0; k < m; k++) {
		if (F->nwin > 0 && w[2 * k] <= F->win[2 * F->nwin - 1]) {
			F->win[2 * F->nwin - 1] = fmax(F->win[2 * F->nwin - 1],
			    w[2 * k + 1]);
			continue;
		}
		if (F->nwin == SCAN_NWIN) {
			F->win[0] = fmax(F->flo, 1);
			F->win[1] = F->fhi;
			F->nwin = 1;
			break;
		}
		F->win[2 * F->nwin] = w[2 * k];
		F->win[2 * F->nwin++ + 1] = w[2 * k + 1];
	}
	free(w);
	return 0;
}

static double peak_cap(const struct fit *F, size_t r, size_t i);

/* The cheap cost of the global stage at x (INFINITY where the model
 * cannot be evaluated: parameters that cannot be, a critical speed). */
static double
grid_cost(const struct fit *F, const double *x)
{
	rail_params q = F->p0;
	rail_prediction pr[128];
	size_t npr = 0, r, i, t, j;
	double cost = 0;

	for (j = 0; j < F->np; j++)
		*xfield(&q, F->o->names[j]) = exp(x[j]);
	if (rail_params_check(&q) < 0 ||
	    scan_roots(F, &q, F->V[F->nodes / 2], pr, 128, &npr) < 0) {
		rail_error_clear();
		return INFINITY;
	}
	for (r = 0; r < F->nrec; r++) {
		const rail_fit_record *R = &F->rec[r];

		for (i = 0; i < R->n; i++) {
			double fi = R->freq[i], best = INFINITY, u;
			int kind = -1;

			if (!(fi >= R->band_lo && fi <= R->band_hi))
				continue;
			for (t = 0; t < npr; t++)
				if (fabs(pr[t].freq_hz - fi) < best) {
					best = fabs(pr[t].freq_hz - fi);
					kind = pr[t].kind;
				}
			u = best / rail_tolerance_hz(&F->o->tol, R->df, fi);
			/* A peak counts as much as it can say (peak_cap). */
			cost += (kind == RAIL_PRED_INTERFERENCE && u < 1 ?
			    u * u : 1) * peak_cap(F, r, i) / (KEEP_C * KEEP_C);
		}
	}
	return cost;
}

/* The grid: each parameter's range (in ln; one from 0 from a thousandth of
 * its top; a parameter without one over a factor of 10 either way of its
 * start), widened to hold the start, at steps about equal in ln. */
static void
grid_box(const struct fit *F, double *lo, double *hi, size_t *n)
{
	double vol = 1, step;
	size_t j, prod = 1, big;

	for (j = 0; j < F->np; j++) {
		double a, b;

		if (rail_params_plausible_range(F->o->names[j], &a, &b) < 0) {
			a = exp(F->x0[j]) / 10;
			b = exp(F->x0[j]) * 10;
		}
		if (!(a > 0))
			a = b * 1e-3;
		lo[j] = fmin(log(a), F->x0[j]);
		hi[j] = fmax(log(b), F->x0[j]);
		vol *= hi[j] - lo[j];
	}
	step = fmax(GRID_MIN_STEP, pow(vol / GRID_BUDGET, 1.0 / (double)F->np));
	for (j = 0; j < F->np; j++) {
		n[j] = (size_t)fmax(2, floor((hi[j] - lo[j]) / step + 0.5) + 1);
		prod *= n[j];
	}
	while (prod > GRID_BUDGET) {
		for (big = 0, j = 1; j < F->np; j++)
			if (n[j] > n[big])
				big = j;
		if (n[big] <= 2)
			break;
		prod = prod / n[big] * (n[big] - 1);
		n[big]--;
	}
}

/* Whether grid point k is a local minimum of c (ties to the lower index). */
static int
grid_minimum(const double *c, const size_t *n, size_t np, size_t k)
{
	size_t idx[P], m, j, nb, t, stride, n3 = 1;

	for (j = 0, t = k; j < np; j++) {
		idx[j] = t % n[j];
		t /= n[j];
		n3 *= 3;
	}
	for (m = 0; m < n3; m++) {
		int ok = 1, centre = 1;

		nb = 0;
		stride = 1;
		for (j = 0, t = m; j < np; j++, t /= 3) {
			long v = (long)idx[j] + (long)(t % 3) - 1;

			centre &= t % 3 == 1;
			if (v < 0 || v >= (long)n[j])
				ok = 0;
			nb += (size_t)(v < 0 ? 0 : v) * stride;
			stride *= n[j];
		}
		if (!ok || centre)
			continue;
		if (c[nb] < c[k] || (c[nb] == c[k] && nb < k))
			return 0;
	}
	return 1;
}

/* Compass search on the cheap cost from x (steps h, halved 3 times). */
static double
polish(const struct fit *F, const double *lo, const double *hi,
    const double *step, double *x, double c)
{
	double h[P], y[P], cy;
	size_t j, evals = 0;
	int round, moved, sg;

	for (j = 0; j < F->np; j++)
		h[j] = step[j] / 2;
	for (round = 0; round < 3; round++) {
		do {
			moved = 0;
			for (j = 0; j < F->np; j++)
				for (sg = -1; sg <= 1; sg += 2) {
					memcpy(y, x, sizeof y);
					y[j] += sg * h[j];
					if (y[j] < lo[j] || y[j] > hi[j])
						continue;
					cy = grid_cost(F, y);
					evals++;
					if (cy < c) {
						memcpy(x, y, sizeof y);
						c = cy;
						moved = 1;
					}
				}
		} while (moved && evals < 8 * F->np * (size_t)(round + 1));
		for (j = 0; j < F->np; j++)
			h[j] /= 2;
	}
	return c;
}

static void
cand_insert(struct cand *c, size_t *nc, size_t max, const double *x,
    size_t np, double cost)
{
	size_t i;

	if (*nc == max && !(cost < c[max - 1].cost))
		return;
	i = *nc < max ? (*nc)++ : max - 1;
	for (; i > 0 && cost < c[i - 1].cost; i--)
		c[i] = c[i - 1];
	memset(c[i].x, 0, sizeof c[i].x);
	memcpy(c[i].x, x, np * sizeof *x);
	c[i].cost = cost;
}

/*
 * The starts of the local stage, best first: the grid's local minima and
 * the start, polished, one of each basin (those that end within a grid
 * step of a better one dropped), and of those only the ones whose cost is
 * within one peak and a quarter of the peaks of the best, and the start's
 * basin whatever its cost (out: room for NLOCAL + 1).  *npoints: the
 * cheap costs evaluated on the grid.
 */
static int
global_stage(const struct fit *F, struct cand *out, size_t *nout,
    size_t *npoints)
{
	double lo[P], hi[P], step[P], x[P], *c;
	struct cand cd[NCAND + NBEST + 1];
	size_t n[P], total = 1, k, j, t, nc = 0, nb = 0, i, istart;

	grid_box(F, lo, hi, n);
	for (j = 0; j < F->np; j++) {
		step[j] = (hi[j] - lo[j]) / (double)(n[j] - 1);
		total *= n[j];
	}
	*npoints = total;
	if ((c = rail_calloc(total, sizeof *c)) == NULL)
		return -1;
	for (k = 0; k < total; k++) {
		for (j = 0, t = k; j < F->np; j++, t /= n[j - 1])
			x[j] = lo[j] + step[j] * (double)(t % n[j]);
		c[k] = grid_cost(F, x);
	}
	/* The best local minima, and the best points of all (a long
	 * valley's floor holds more than one basin between grid points). */
	for (k = 0; k < total; k++) {
		if (!(c[k] < (double)F->nin))
			continue;
		for (j = 0, t = k; j < F->np; j++, t /= n[j - 1])
			x[j] = lo[j] + step[j] * (double)(t % n[j]);
		/* (A minimum is among the best points too: once.) */
		if (grid_minimum(c, n, F->np, k))
			cand_insert(cd, &nc, NCAND, x, F->np, c[k]);
		else
			cand_insert(cd + NCAND, &nb, F->np == 1 ? 2 : NBEST, x,
			    F->np, c[k]);
	}
	free(c);
	memmove(cd + nc, cd + NCAND, nb * sizeof *cd);
	nc += nb;
	/* The start, always (within the grid's box by construction). */
	istart = nc;
	cd[nc].cost = grid_cost(F, F->x0);
	memcpy(cd[nc].x, F->x0, sizeof cd[nc].x);
	nc++;
	for (i = 0; i < nc; i++)
		cd[i].cost = polish(F, lo, hi, step, cd[i].x, cd[i].cost);
	*nout = 0;
	for (i = 0; i < nc; i++) {
		size_t b = 0;
		int twin = 0;

		for (b = 0; b < nc && !twin; b++) {
			int near = 1;

			if (b == i || cd[b].cost > cd[i].cost ||
			    (cd[b].cost == cd[i].cost && b > i))
				continue;
			for (j = 0; j < F->np; j++)
				near &= fabs(cd[b].x[j] - cd[i].x[j]) <
				    step[j] / 4;
			twin = near;
		}
		if (!twin)
			cand_insert(out, nout, NLOCAL, cd[i].x, F->np,
			    cd[i].cost);
	}
	for (i = 1; i < *nout; i++)
		if (out[i].cost > out[0].cost + 1 + 0.25 * (double)F->nin)
			break;
	*nout = i;
	/* And the start's basin, fitted locally however the grid's cost ranks
	 * it: that cost caps a bad pairing at an unpaired peak's, so that a
	 * basin pairing a corrugation with interference roots could rank
	 * above the start's, whose local fit holds the peaks at chi^2/dof
	 * 0.9 where the other's is 10 (the verdict prefers a fit that holds
	 * them, fits_peaks). */
	for (i = 0; i < *nout; i++) {
		int near = 1;

		for (j = 0; j < F->np; j++)
			near &= fabs(out[i].x[j] - cd[istart].x[j]) < step[j] / 4;
		if (near)
			break;
	}
	if (i == *nout)
		out[(*nout)++] = cd[istart];
	return 0;
}

/* ------------------------------------------------------------------------
 * The local stage: the robust fit and the least squares from one start.
 */

/* What one local fit ends with; the per-peak arrays are copies of F's. */
struct result {
	int ok;				/* enough peaks paired to fit */
	double x[P], cov[P * P], t, scale, ssr, q;
	int active[P], it, conv;
	size_t npaired, nused, nact;
	long *pair;
	double *r, *w, *fp, *J;
	struct state st;
};

static void
result_free(struct result *R)
{
	free(R->pair);
	free(R->r);
	free(R->w);
	free(R->fp);
	free(R->J);
	state_free(&R->st);
	memset(R, 0, sizeof *R);
}

/* F's per-peak arrays into R (copy 1) or back from it (copy 0). */
static int
result_copy(struct fit *F, struct result *R, int save)
{
	size_t n = F->npk;

	if (save && ((R->pair = rail_calloc(n, sizeof *R->pair)) == NULL ||
	    (R->r = rail_calloc(n, sizeof *R->r)) == NULL ||
	    (R->w = rail_calloc(n, sizeof *R->w)) == NULL ||
	    (R->fp = rail_calloc(n, sizeof *R->fp)) == NULL ||
	    (R->J = rail_calloc(n * P, sizeof *R->J)) == NULL))
		return -1;
#define CP(a, b, m) (save ? memcpy(R->a, F->b, m) : memcpy(F->b, R->a, m))
	CP(pair, pair, n * sizeof *F->pair);
	CP(r, r, n * sizeof *F->r);
	CP(w, w, n * sizeof *F->w);
	CP(fp, fp, n * sizeof *F->fp);
	CP(J, J, n * P * sizeof *F->J);
#undef CP
	if (save)
		memcpy(R->active, F->active, sizeof R->active);
	else {
		memcpy(F->active, R->active, sizeof F->active);
		F->scale = R->scale;
	}
	return 0;
}

/*
 * The variances of the active parameters from the scatter between the
 * predictions paired, not between the peaks: the peaks of one prediction
 * (one spacing and order, at every record's speed) share its error, the
 * model's at that frequency with every parameter held fixed and the
 * background's under that peak, so that more records of the same
 * predictions do not average it away.  Clustered by prediction, the
 * sandwich A^-1 (sum_g u_g u_g^T) A^-1 G / (G - p), u_g = sum over the
 * peaks of prediction g of J_i r_i (Liang and Zeger, Biometrika 73 (1986)
 * 13-22), with Student's t for G - p degrees of freedom, G the
 * predictions used and p the active parameters; folded into var[j] as
 * the variance that Student's t for tn degrees of freedom turns into the
 * same half-width.  INFINITY when G <= p: as many predictions as
 * parameters fix them exactly and say nothing of that error.  Returns G,
 * or 0 when out of memory (var is then untouched).
 */
static size_t
cluster_variance(const struct fit *F, const double *Ai, size_t nact,
    double tn, double *var)
{
	long *id = rail_calloc(F->npk + 1, sizeof *id);
	double *u = rail_calloc((F->npk + 1) * P, sizeof *u), tg;
	size_t G = 0, i, g, j, k;

	if (id == NULL || u == NULL) {
		rail_error_clear();
		free(id);
		free(u);
		return 0;
	}
	for (i = 0; i < F->npk; i++) {
		if (!(F->w[i] > 0))
			continue;
		for (g = 0; g < G && id[g] != F->pair[i]; g++)
			;
		if (g == G)
			id[G++] = F->pair[i];
		for (k = 0; k < F->np; k++)
			u[g * P + k] += F->J[i * P + k] * F->r[i];
	}
	tg = G > nact ? rail_t975(G - nact) : INFINITY;
	for (j = 0; j < F->np; j++) {
		double v = 0;

		if (!F->active[j])
			continue;
		for (g = 0; g < G && isfinite(tg); g++) {
			double q = 0;

			for (k = 0; k < F->np; k++)
				q += Ai[j * P + k] * u[g * P + k];
			v += q * q;
		}
		var[j] = isfinite(tg) ? v * (double)G / (double)(G - nact) *
		    (tg / tn) * (tg / tn) : INFINITY;
	}
	free(id);
	free(u);
	return G;
}

/*
 * The covariance s^2 A^-1 of the active parameters, column by column; s^2
 * the residual scatter per degree of freedom.  When the uncertainties are
 * not the peaks' own (df / sqrt 12 for all, while some records scatter
 * more than others) that form is too narrow, so each variance is the
 * larger of it and White's heteroscedasticity-consistent A^-1 (sum J J^T
 * r^2) A^-1 n / (n - p) (Econometrica 48 (1980) 817-838).
 */
static void
covariance(const struct fit *F, const double *A, size_t nused, size_t nact,
    double ssr, double *cov)
{
	double s2, Ai[P * P], fac, vc[P];
	size_t i, j, k;

	for (j = 0; j < P * P; j++)
		cov[j] = NAN;
	if (nused <= nact)
		return;
	for (j = 0; j < P; j++)
		vc[j] = 0;
	s2 = ssr / (double)(nused - nact);
	fac = (double)nused / (double)(nused - nact);
	memset(Ai, 0, sizeof Ai);
	for (j = 0; j < F->np; j++) {
		double e[P] = { 0 }, c[P];

		if (!F->active[j])
			continue;
		e[j] = 1;
		if (lm_step(F, A, e, 0, c) < 0) {
			for (k = 0; k < P * P; k++)
				cov[k] = NAN;
			return;
		}
		for (k = 0; k < F->np; k++) {
			Ai[k * P + j] = c[k];
			cov[k * P + j] = F->active[k] ? s2 * c[k] : NAN;
		}
	}
	cluster_variance(F, Ai, nact, rail_t975(nused - nact), vc);
	for (j = 0; j < F->np; j++) {
		double v = 0;

		if (!F->active[j])
			continue;
		/* (A^-1 J_i)_j r_i, summed in squares. */
		for (i = 0; i < F->npk; i++) {
			double q = 0;

			if (!(F->w[i] > 0))
				continue;
			for (k = 0; k < F->np; k++)
				q += Ai[j * P + k] * F->J[i * P + k];
			v += q * q * F->r[i] * F->r[i];
		}
		v *= fac;
		if (isfinite(vc[j]) && vc[j] > v)
			v = vc[j];
		if (!isfinite(vc[j])) {
			for (k = 0; k < F->np; k++)
				cov[j * P + k] = cov[k * P + j] = NAN;
			cov[j * P + j] = INFINITY;
			continue;
		}
		if (v > cov[j * P + j]) {
			/* Scale the row and column, so that the correlations
			 * stay those of A^-1. */
			double g = sqrt(v / cov[j * P + j]);

			for (k = 0; k < F->np; k++) {
				cov[j * P + k] *= g;
				cov[k * P + j] *= g;	/* the diagonal twice */
			}
		}
	}
}

/*
 * A parameter the paired predictions hardly depend on cannot be fitted:
 * one whose doubling moves them by less than one uncertainty in all
 * (sqrt(A_jj) ln 2 < 1, the cost's rise by less than 1).  The maxima
 * depend a little on every vehicle parameter, the car body's mass too,
 * where the phase condition does not depend at all.  Such a parameter
 * stays where the local fit starts: set back to the user's start, it
 * would undo the global stage (a kc that does not matter at the
 * candidate's soft pads matters at the start's, and nothing pairs).
 */
static void
deactivate(struct fit *F)
{
	double A[P * P], b[P];
	size_t j;

	normal(F, A, b);
	for (j = 0; j < F->np; j++)
		if (!(sqrt(A[j * P + j]) * M_LN2 >= 1))
			F->active[j] = 0;
}

/* The most a peak's squared residual (in its uncertainty) counts in the
 * comparison of fits: KEEP_C^2, or less for a peak so uncertain that the
 * tolerance is fewer of its uncertainties: one cannot tell where its
 * partner is (paired at the tolerance, or not, it costs the same). */
static double
peak_cap(const struct fit *F, size_t r, size_t i)
{
	const rail_fit_record *R = &F->rec[r];
	double u = rail_tolerance_hz(&F->o->tol, R->df, R->freq[i]) /
	    F->sd[F->first[r] + i];

	return fmin(KEEP_C * KEEP_C, u * u);
}

/* The cost that compares fits: every peak's squared residual (in its
 * uncertainties), at most its peak_cap, and that for one not paired. */
static double
compare_cost(const struct fit *F)
{
	double q = 0;
	size_t r, i, k;

	for (r = 0; r < F->nrec; r++)
		for (i = 0; i < F->rec[r].n; i++) {
			double c = peak_cap(F, r, i);

			k = F->first[r] + i;
			q += F->pair[k] < 0 ? c : fmin(F->r[k] * F->r[k], c);
		}
	return q;
}

/*
 * The local fit from x0: phase 1, the M-estimate with Tukey's biweight;
 * phase 2, the least squares on the peaks within KEEP_C robust scales
 * (the scale of phase 1's end, held); then the covariance.  R->ok is 0
 * when fewer peaks pair at x0 than the active parameters + 1.
 */
static int
local_fit(struct fit *F, const double *x0, struct result *R)
{
	struct state cur, tmp;
	double A[P * P], bb[P], x[P];
	size_t i, j;
	int rc = -1, conv1 = 0, conv2 = 0, it1, it2;

	memset(&cur, 0, sizeof cur);
	memset(&tmp, 0, sizeof tmp);
	memset(R, 0, sizeof *R);
	memcpy(x, x0, sizeof x);
	cur.p = F->p0;
	set_x(F, &cur, x);
	for (j = 0; j < F->np; j++)
		F->active[j] = 1;
	F->phase = 1;
	/* A start where the model cannot be evaluated (a critical speed
	 * below the train's) is no start: not an error of the fit. */
	if (predict_nodes(F, &cur) < 0 || evaluate(F, &cur, 1) < 0) {
		rail_error_clear();
		rc = 0;
		goto out;
	}
	deactivate(F);
	for (i = 0; i < F->npk; i++)
		R->npaired += F->pair[i] >= 0;
	for (j = 0; j < F->np; j++)
		R->nact += F->active[j];
	if (R->npaired < R->nact + 1) {
		rc = 0;
		goto out;
	}
	if ((it1 = minimise(F, &cur, &tmp, &conv1)) < 0 ||
	    evaluate(F, &cur, 1) < 0)
		goto out;
	F->phase = 2;
	if (predict_nodes(F, &cur) < 0 || evaluate(F, &cur, 0) < 0 ||
	    (it2 = minimise(F, &cur, &tmp, &conv2)) < 0 ||
	    evaluate(F, &cur, 0) < 0)
		goto out;
	normal(F, A, bb);
	R->npaired = 0;
	for (i = 0; i < F->npk; i++) {
		R->npaired += F->pair[i] >= 0;
		if (F->w[i] > 0) {
			R->nused++;
			R->ssr += F->r[i] * F->r[i];
		}
	}
	covariance(F, A, R->nused, R->nact, R->ssr, R->cov);
	R->t = R->nused > R->nact ? rail_t975(R->nused - R->nact) : INFINITY;
	R->it = it1 + it2;
	R->conv = conv1 && conv2;
	R->scale = F->scale;
	R->q = compare_cost(F);
	memcpy(R->x, cur.x, sizeof R->x);
	if (result_copy(F, R, 1) < 0)
		goto out;
	R->st = cur;
	memset(&cur, 0, sizeof cur);
	R->ok = 1;
	rc = 0;
out:
	state_free(&cur);
	state_free(&tmp);
	return rc;
}

/* The 95 % half-width of ln(parameter j) of R, or NAN. */
static double
half_width(const struct result *R, size_t j)
{
	double v = R->cov[j * P + j];

	if (R->active[j] && v == INFINITY)
		return INFINITY;	/* as many predictions as parameters */
	return R->active[j] && isfinite(v) && v >= 0 && isfinite(R->t) ?
	    R->t * sqrt(v) : NAN;
}

/* ------------------------------------------------------------------------
 * The verdict.  The best fit is the one of least compare_cost.  Another
 * is as good when it lies outside the best's interval, or the best
 * outside its own, in some parameter (by more than a factor of 2 where an
 * interval has no bound) and its cost exceeds the best's by
 * less than the 95 % quantile of chi^2 with the active parameters' count
 * of degrees of freedom, in units of the best's residual scatter per
 * degree of freedom (1 at least): the peaks cannot reject it, and the fit
 * is ambiguous.  The best fits badly when its chi^2 exceeds the 99.9 %
 * quantile of chi^2 with its degrees of freedom: the model does not fit
 * these peaks.
 */
enum { VERDICT_FITS, VERDICT_AMBIGUOUS, VERDICT_MISFIT };

static const char *const verdict_name[] = { "fits", "ambiguous",
    "does not fit" };

/*
 * Does the model place r's peaks within their uncertainty: its chi^2
 * within the 99.9 % quantile for its degrees of freedom (or too few
 * degrees of freedom to tell)?  A fit that does not is not chosen over
 * one that does, nor named as the best's alternative, whatever its cost:
 * the cost caps a bad pairing at what a peak left unpaired costs, so that
 * pairing a corrugation's peaks with interference roots at chi^2/dof 10
 * could cost less than the fit that leaves them out at 0.9.
 */
static int
fits_peaks(const struct result *r)
{
	double dof = (double)r->nused - (double)r->nact;

	return !(dof >= 1) ||
	    r->ssr / dof <= rail_chi2_quantile(0.999, dof) / dof;
}

/* A fit that fitted every parameter (none left undetermined at its
 * start) and whose peaks the model holds (fits_peaks). */
static int
holds(const struct fit *F, const struct result *r)
{
	return r->nact == F->np && fits_peaks(r);
}

static int
verdict(const struct fit *F, const struct result *res, size_t nres,
    size_t best, long *alt, double *limit)
{
	const struct result *B = &res[best];
	double s2 = 1, dof = (double)B->nused - (double)B->nact, qa = INFINITY;
	size_t i, j;

	*alt = -1;
	*limit = dof >= 1 ? rail_chi2_quantile(0.999, dof) / dof : NAN;
	if (dof >= 1)
		s2 = fmax(1, B->ssr / dof);
	for (i = 0; i < nres; i++) {
		int distinct = 0;

		if (i == best || !res[i].ok || !fits_peaks(&res[i]))
			continue;
		for (j = 0; j < F->np; j++) {
			double d = fabs(res[i].x[j] - B->x[j]);
			double h = fmin(half_width(B, j),
			    half_width(&res[i], j));

			if (B->active[j] && res[i].active[j] &&
			    (d > h || (!isfinite(h) && d > M_LN2)))
				distinct = 1;
		}
		if (distinct && (res[i].q - B->q) / s2 <=
		    rail_chi2_quantile(0.95, (double)B->nact) && res[i].q < qa) {
			qa = res[i].q;
			*alt = (long)i;
		}
	}
	if (dof >= 1 && B->ssr / dof > *limit)
		return VERDICT_MISFIT;
	return *alt >= 0 ? VERDICT_AMBIGUOUS : VERDICT_FITS;
}

/* ------------------------------------------------------------------------
 * The sensitivity to the parameters held fixed.  The fit is conditional on
 * them: linearised at the fit, a held parameter q moves the fitted ones by
 * d ln x / d ln q = -A^-1 J^T W g, g the derivatives of the used peaks'
 * predictions with respect to ln q (in their uncertainties).  Those of the
 * held parameters below that move some fitted one by more than a tenth of
 * its interval's half-width for a change of 20 % are reported.
 */
static const char *const held_names[] = {
	"kc", "s", "mw", "EI", "rhoA", "eta_s", "GA", "kappa", "rhoI",
	"eta_rail", "k1", "c1", "mt",
};
#define NHELD (sizeof held_names / sizeof held_names[0])

/* dm/d ln(name) of track x of s at node k. */
static int
held_slope(const struct fit *F, const struct state *s, const struct ftrack *x,
    size_t k, const char *name, double *d)
{
	static const int one = 1;
	double m = x->m[k], dm = 0;
	int rc;

	if (!x->peak)
		return root_slopes(&s->p, x->f[k], F->V[k], x->L, &name, &one,
		    1, d);
	rc = rail_peakloc_polish(&s->p, F->V[k], &name, &one, 1, 0, &m, &dm,
	    NULL);
	if (rc < 0)
		return -1;
	/* A maximum that is not one any more (it was at the fit): the
	 * root's slope stands in. */
	if (rc == 0)
		return root_slopes(&s->p, x->f[k], F->V[k], x->L, &name, &one,
		    1, d);
	*d = dm;
	return 0;
}

/* e[j] = d ln x_j / d ln q of the result loaded into F. */
static int
elasticity(const struct fit *F, const struct result *R, const char *q,
    double *e)
{
	double A[P * P], b[P] = { 0 }, (*g)[RAIL_FIT_NODES] = NULL, dx[P];
	size_t i, j, k, r;

	if ((g = rail_calloc(R->st.ntr + 1, sizeof *g)) == NULL)
		return -1;
	for (i = 0; i < R->st.ntr; i++)
		for (k = 0; k < F->nodes; k++)
			if (held_slope(F, &R->st, &R->st.tr[i], k, q,
			    &g[i][k]) < 0) {
				free(g);
				return -1;
			}
	normal(F, A, dx);
	for (r = 0; r < F->nrec; r++)
		for (i = 0; i < F->rec[r].n; i++) {
			size_t p = F->first[r] + i;
			double gi;

			if (!(F->w[p] > 0))
				continue;
			gi = interp(F, g[F->pair[p]], 1, F->rec[r].speed) /
			    F->sd[p];
			for (j = 0; j < F->np; j++)
				b[j] += F->w[p] * F->J[p * P + j] * gi;
		}
	free(g);
	if (lm_step(F, A, b, 0, dx) < 0) {
		rail_error_clear();
		for (j = 0; j < F->np; j++)
			e[j] = NAN;
		return 0;
	}
	for (j = 0; j < F->np; j++)
		e[j] = F->active[j] ? -dx[j] : NAN;
	return 0;
}

/* The sensitivity lines of the block: sens_NAME_HELD, and assumes_NAME,
 * the held parameters that matter, largest first. */
static int
sensitivity(const struct fit *F, const struct result *R, rail_block *b)
{
	double e[NHELD][P], mag[NHELD];
	char key[96], list[512];
	size_t h, j, k, ord[NHELD];

	for (h = 0; h < NHELD; h++) {
		rail_params q = R->st.p;
		double *v = xfield(&q, held_names[h]);
		int fitted = 0;

		for (j = 0; j < F->np; j++)
			fitted |= strcmp(F->o->names[j], held_names[h]) == 0;
		for (j = 0; j < F->np; j++)
			e[h][j] = NAN;
		if (!fitted && v != NULL && *v > 0 &&
		    elasticity(F, R, held_names[h], e[h]) < 0)
			return -1;
	}
	for (j = 0; j < F->np; j++) {
		size_t n = 0, len = 0;
		double hw = half_width(R, j);

		if (!R->active[j])
			continue;
		for (h = 0; h < NHELD; h++) {
			mag[h] = fabs(e[h][j]) * log(1.2);
			if (!(mag[h] > 0.1 * hw) &&
			    !(!isfinite(hw) && mag[h] > 0))
				continue;
			for (k = n++; k > 0 && mag[ord[k - 1]] < mag[h]; k--)
				ord[k] = ord[k - 1];
			ord[k] = h;
		}
		list[0] = '\0';
		for (k = 0; k < n; k++) {
			h = ord[k];
			snprintf(key, sizeof key, "sens_%s_%s", F->o->names[j],
			    held_names[h]);
			if (rail_block_set_double(b, key, e[h][j]) < 0)
				return -1;
			len += (size_t)snprintf(list + len, sizeof list - len,
			    "%s%s", k ? "," : "", held_names[h]);
			if (len >= sizeof list)
				len = sizeof list - 1;
		}
		snprintf(key, sizeof key, "assumes_%s", F->o->names[j]);
		if (rail_block_set(b, key, n ? list : "none") < 0)
			return -1;
	}
	return 0;
}

/* ------------------------------------------------------------------------
 * The block.
 */
static int
set_param(rail_block *b, const char *pre, const char *name, const char *tail,
    double v)
{
	char key[96];

	snprintf(key, sizeof key, "%s%s%s", pre, name, tail);
	return rail_block_set_double(b, key, v);
}

/* fit_NAME, its interval, start and status; alt_NAME and its interval
 * for the other fit of an ambiguous one. */
static int
block_params(const struct fit *F, const struct result *R,
    const struct result *alt, int vd, rail_block *b)
{
	char key[96];
	size_t j, k;

	for (j = 0; j < F->np; j++) {
		const char *n = F->o->names[j];
		double v = F->v0[j], lo = 0, hi = INFINITY;
		double hw = half_width(R, j);
		const char *status = "undetermined";

		/* An undetermined parameter keeps its start value. */
		if (!isnan(hw)) {
			v = exp(R->x[j]);
			lo = exp(R->x[j] - hw);
			hi = exp(R->x[j] + hw);
			/* Wider than a factor of 2 either way: the peaks
			 * hardly fix it. */
			status = hw > M_LN2 ? "weak" : "determined";
			if (vd != VERDICT_FITS)
				status = verdict_name[vd];
		}
		snprintf(key, sizeof key, "fit_%s_status", n);
		if (set_param(b, "fit_", n, "", v) < 0 ||
		    set_param(b, "fit_", n, "_lo", lo) < 0 ||
		    set_param(b, "fit_", n, "_hi", hi) < 0 ||
		    set_param(b, "fit_", n, "_start", F->v0[j]) < 0 ||
		    rail_block_set(b, key, status) < 0)
			return -1;
		hw = alt != NULL ? half_width(alt, j) : NAN;
		if (alt != NULL && (set_param(b, "alt_", n, "",
		    exp(alt->x[j])) < 0 ||
		    set_param(b, "alt_", n, "_lo", isnan(hw) ? 0 :
		    exp(alt->x[j] - hw)) < 0 ||
		    set_param(b, "alt_", n, "_hi", isnan(hw) ? INFINITY :
		    exp(alt->x[j] + hw)) < 0))
			return -1;
	}
	for (j = 0; j < F->np; j++)
		for (k = j + 1; k < F->np; k++) {
			double c = R->cov[j * P + k] /
			    sqrt(R->cov[j * P + j] * R->cov[k * P + k]);

			snprintf(key, sizeof key, "corr_%s_%s", F->o->names[j],
			    F->o->names[k]);
			if (rail_block_set_double(b, key, c) < 0)
				return -1;
		}
	return 0;
}

static int
block_summary(const struct fit *F, const struct result *R,
    const struct result *alt, int vd, double limit, size_t nstarts,
    size_t npoints, rail_block *b)
{
	double q = 0, dof = (double)R->nused - (double)R->nact;
	size_t i;

	for (i = 0; i < F->npk; i++)
		if (F->w[i] > 0)
			q += (F->r[i] * F->sd[i]) * (F->r[i] * F->sd[i]);
	if (rail_block_setf(b, "n_records", "%zu", F->nrec) < 0 ||
	    rail_block_setf(b, "n_peaks", "%zu", F->npk) < 0 ||
	    rail_block_setf(b, "n_paired", "%zu", R->npaired) < 0 ||
	    rail_block_setf(b, "n_used", "%zu", R->nused) < 0 ||
	    rail_block_setf(b, "n_outliers", "%zu", R->npaired - R->nused) < 0 ||
	    rail_block_setf(b, "speed_nodes", "%zu", F->nodes) < 0 ||
	    rail_block_setf(b, "grid_points", "%zu", npoints) < 0 ||
	    rail_block_setf(b, "local_fits", "%zu", nstarts) < 0 ||
	    rail_block_setf(b, "iterations", "%d", R->it) < 0 ||
	    rail_block_set(b, "converged", R->conv ? "yes" : "no") < 0 ||
	    rail_block_set_double(b, "robust_scale", R->scale) < 0 ||
	    rail_block_set_double(b, "residual_rms_hz", R->nused > 0 ?
	    sqrt(q / (double)R->nused) : NAN) < 0 ||
	    rail_block_set_double(b, "residual_chi2_dof", dof >= 1 ?
	    R->ssr / dof : NAN) < 0 ||
	    rail_block_set_double(b, "chi2_dof_limit", limit) < 0 ||
	    rail_block_set(b, "verdict", verdict_name[vd]) < 0)
		return -1;
	if (alt != NULL && (rail_block_set_double(b, "alt_residual_chi2_dof",
	    alt->nused > alt->nact ? alt->ssr / (double)(alt->nused -
	    alt->nact) : NAN) < 0 ||
	    rail_block_setf(b, "alt_n_used", "%zu", alt->nused) < 0))
		return -1;
	return 0;
}

/* One row per paired peak of the fit loaded into F. */
static int
block_rows(const struct fit *F, const struct result *R,
    const double *start_fp, rail_block *b)
{
	size_t r, i, j;

	for (j = 0; j < NFITCOLS; j++)
		if (rail_block_add_column(b, fit_cols[j][0], fit_cols[j][1]) < 0)
			return -1;
	for (r = 0; r < F->nrec; r++)
		for (i = 0; i < F->rec[r].n; i++) {
			size_t q = F->first[r] + i;
			double row[NFITCOLS];

			if (F->pair[q] < 0)
				continue;
			row[0] = (double)r;
			row[1] = F->rec[r].speed;
			row[2] = F->rec[r].freq[i];
			row[3] = F->sd[q];
			row[4] = start_fp[q];
			row[5] = F->fp[q];
			row[6] = F->rec[r].freq[i] - F->fp[q];
			row[7] = F->w[q] > 0;
			row[8] = R->st.tr[F->pair[q]].L;
			if (rail_block_append_row(b, row) < 0)
				return -1;
		}
	return 0;
}

/* The predictions paired at the start itself, for pred_start_hz. */
static int
start_predictions(struct fit *F, double *start_fp)
{
	struct state s;
	size_t j;
	int rc;

	memset(&s, 0, sizeof s);
	s.p = F->p0;
	set_x(F, &s, F->x0);
	for (j = 0; j < F->np; j++)
		F->active[j] = 1;
	F->phase = 1;
	rc = predict_nodes(F, &s) < 0 || evaluate(F, &s, 1) < 0 ? -1 : 0;
	if (rc == 0)
		memcpy(start_fp, F->fp, F->npk * sizeof *start_fp);
	state_free(&s);
	return rc;
}

/* No local fit had enough peaks: why. */
static void
fail_unpaired(const struct fit *F, const struct result *res, size_t nres)
{
	size_t i, most = 0, nact = F->np;

	for (i = 0; i < nres; i++)
		if (res[i].npaired >= most) {
			most = res[i].npaired;
			nact = res[i].nact;
		}
	if (most == 0)
		rail_fail("no peak lies within the tolerance of a prediction "
		    "anywhere in the range of real tracks and vehicles: "
		    "nothing to fit");
	else
		rail_fail("%zu peak%s paired with a prediction at best: a fit "
		    "of %zu parameter%s needs at least %zu", most,
		    most == 1 ? "" : "s", nact, nact == 1 ? "" : "s", nact + 1);
}

rail_block *
rail_fit(const rail_params *p, const rail_fit_opts *o,
    const rail_fit_record *rec, size_t nrec)
{
	struct fit F;
	struct cand cd[NLOCAL + 1];	/* and the start's basin */
	struct result res[NLOCAL + 1];
	rail_block *b = NULL;
	double *start_fp = NULL, limit;
	size_t i, ncd = 0, npoints = 0, best = 0;
	long alt = -1;
	int vd, any = 0;

	memset(&F, 0, sizeof F);
	memset(res, 0, sizeof res);
	if (fit_setup(&F, p, o, rec, nrec) < 0 ||
	    (start_fp = rail_calloc(F.npk, sizeof *start_fp)) == NULL ||
	    start_predictions(&F, start_fp) < 0 ||
	    global_stage(&F, cd, &ncd, &npoints) < 0)
		goto fail;
	for (i = 0; i < ncd; i++) {
		if (local_fit(&F, cd[i].x, &res[i]) < 0)
			goto fail;
		/* The least cost among the fits that fit every parameter
		 * and whose peaks the model holds, if there is one. */
		if (res[i].ok && (!any ||
		    holds(&F, &res[i]) > holds(&F, &res[best]) ||
		    (holds(&F, &res[i]) == holds(&F, &res[best]) &&
		    res[i].q < res[best].q)))
			best = i;
		any |= res[i].ok;
	}
	if (!any) {
		fail_unpaired(&F, res, ncd);
		goto fail;
	}
	vd = verdict(&F, res, ncd, best, &alt, &limit);
	result_copy(&F, &res[best], 0);
	if ((b = rail_block_new("fit", "campaign")) == NULL ||
	    block_summary(&F, &res[best], alt >= 0 ? &res[alt] : NULL, vd,
	    limit, ncd, npoints, b) < 0 ||
	    block_params(&F, &res[best], alt >= 0 ? &res[alt] : NULL, vd,
	    b) < 0 ||
	    sensitivity(&F, &res[best], b) < 0 ||
	    block_rows(&F, &res[best], start_fp, b) < 0)
		goto fail;
	goto out;
fail:
	rail_block_free(b);
	b = NULL;
out:
	for (i = 0; i < NLOCAL + 1; i++)
		result_free(&res[i]);
	fit_free(&F);
	free(start_fp);
	return b;
}

int
rail_fit_record_welch(rail_fit_record *R, const rail_block *b)
{
	const char *interp = rail_block_get(b, "interpolation");
	const char *win = rail_block_get(b, "window");
	double fs, nseg;

	R->parabolic = interp != NULL && strcmp(interp, "parabolic-db") == 0;
	R->kernel_sd = 0;
	if (win == NULL || rail_block_get_double(b, "nperseg", &nseg) < 0 ||
	    rail_block_get_double(b, "fs_hz", &fs) < 0) {
		rail_error_clear();
		return 0;
	}
	if (!(nseg >= 2 && nseg <= 16777216) || nseg != floor(nseg) ||
	    !(fs > 0) || !isfinite(fs))
		return rail_fail("nperseg %g at fs_hz %g: not a Welch segment",
		    nseg, fs);
	if (rail_peakloc_kernel_sd(win, (size_t)nseg, fs, &R->kernel_sd) < 0)
		return -1;
	return 0;
}
