/*
 * railfit's core: named model parameters fitted to the measured peaks of
 * a campaign, so that the predicted interference frequencies (Eq. 38) of
 * each record, at its own speed, meet the peaks paired with them.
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

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RAIL_FIT_NODES 7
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

/* The derivatives of a predicted root f (speed V, spacing L) at s. */
static int
root_derivatives(struct fit *F, const struct state *s, double f, double V,
    double L, double *d)
{
	rail_params q = s->p;
	double g0, g1, gf, h = 1e-6;
	size_t j;

	if (arg_eta(&s->p, f, V, L, &g0) < 0 ||
	    arg_eta(&s->p, f * (1 + h), V, L, &g1) < 0)
		return -1;
	gf = (g1 - g0) / (f * h);
	for (j = 0; j < F->np; j++) {
		double *v = xfield(&q, F->o->names[j]), v0 = *v;

		d[j] = 0;
		if (!F->active[j])
			continue;
		*v = v0 * exp(h);
		if (arg_eta(&q, f, V, L, &g1) < 0)
			return -1;
		*v = v0;
		d[j] = gf != 0 ? -(g1 - g0) / h / gf : 0;
	}
	return 0;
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
			if ((rc = track_nodes(F, cur, tmp)) == -2 ||
			    (rc == -1 && predict_nodes(F, tmp) < 0) ||
			    evaluate(F, tmp, 0) < 0)
				return -1;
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

rail_block *
rail_fit(const rail_params *p, const rail_fit_opts *o,
    const rail_fit_record *rec, size_t nrec)
{
	struct fit F;
	struct state cur, tmp;
	rail_block *b = NULL;
	double *start_fp = NULL, A[P * P], bb[P], cov[P * P], v0[P];
	double vmin = INFINITY, vmax = -INFINITY, ssr = 0, t;
	size_t r, i, j, k, npaired = 0, nused = 0, nact = 0;
	int it1 = 0, it2 = 0, conv1 = 0, conv2 = 0;
	char key[96];

	memset(&F, 0, sizeof F);
	memset(&cur, 0, sizeof cur);
	memset(&tmp, 0, sizeof tmp);
	F.o = o;
	F.rec = rec;
	F.nrec = nrec;
	F.np = o->nnames;
	if (F.np == 0 || F.np > P) {
		rail_fail("%zu parameters to fit: give 1 to %d", F.np, P);
		return NULL;
	}
	cur.p = *p;
	for (j = 0; j < F.np; j++) {
		double *v = xfield(&cur.p, o->names[j]);

		for (k = 0; k < j; k++)
			if (strcmp(o->names[k], o->names[j]) == 0) {
				rail_fail("%s: named twice", o->names[j]);
				return NULL;
			}
		if (v == NULL) {
			rail_fail("%s: not a model parameter", o->names[j]);
			return NULL;
		}
		if (!(*v > 0)) {
			rail_fail("%s: starts at %g; a fitted parameter must "
			    "start positive", o->names[j], *v);
			return NULL;
		}
		v0[j] = *v;
		cur.x[j] = log(*v);
		F.active[j] = 1;
	}
	if ((F.first = rail_calloc(nrec + 1, sizeof *F.first)) == NULL)
		return NULL;
	F.flo = INFINITY;
	F.fhi = 0;
	for (r = 0; r < nrec; r++) {
		const rail_fit_record *R = &rec[r];

		F.first[r] = F.npk;
		F.npk += R->n;
		vmin = fmin(vmin, R->speed);
		vmax = fmax(vmax, R->speed);
		F.flo = fmin(F.flo, R->band_lo -
		    rail_tolerance_hz(&o->tol, R->df, R->band_lo));
		F.fhi = fmax(F.fhi, R->band_hi +
		    rail_tolerance_hz(&o->tol, R->df, R->band_hi));
	}
	F.first[nrec] = F.npk;
	/* The local curves reach the bins an estimate may use (measured_peak). */
	for (r = 0; r < nrec; r++)
		if (rec[r].parabolic && rec[r].df > 0 && rec[r].kernel_sd >= 0)
			F.delta = fmax(F.delta, (2.5 * rec[r].df + sqrt(3.0) *
			    rec[r].kernel_sd) / (NLOC / 2));
	if (F.npk == 0) {
		rail_fail("no peaks to fit");
		goto fail;
	}
	/* The predictions are followed over the band, the tolerance and a
	 * margin of 15 %, so that one near the band's edge is followed at
	 * every speed node, and one that enters the reach of the band as the
	 * fit moves is followed already; the peaks paired are the band's
	 * own (evaluate), as in railmatch. */
	F.flo = fmax(0, F.flo * 0.85);
	F.fhi = fmin(RAIL_PREDICT_MAX_HZ, F.fhi * 1.15);
	/* The speed nodes: the campaign's distinct speeds when few, else
	 * Chebyshev points of the first kind over its range. */
	{
		double *v = rail_calloc(nrec, sizeof *v);
		size_t m = 0;

		if (v == NULL)
			goto fail;
		for (r = 0; r < nrec; r++)
			v[r] = rec[r].speed;
		qsort(v, nrec, sizeof *v, dbl_cmp);
		for (r = 0; r < nrec; r++)
			if (m == 0 || v[r] != v[m - 1])
				v[m++] = v[r];
		if (m <= RAIL_FIT_NODES) {
			memcpy(F.V, v, m * sizeof *v);
			F.nodes = m;
		} else {
			F.nodes = RAIL_FIT_NODES;
			for (k = 0; k < F.nodes; k++)
				F.V[k] = 0.5 * (vmin + vmax) + 0.5 * (vmax - vmin) *
				    cos((2.0 * (double)k + 1) * M_PI /
				    (2.0 * RAIL_FIT_NODES));
		}
		free(v);
		for (k = 0; k < F.nodes; k++) {
			F.bw[k] = 1;
			for (j = 0; j < F.nodes; j++)
				if (j != k)
					F.bw[k] /= F.V[k] - F.V[j];
		}
	}
	if ((F.pair = rail_calloc(F.npk, sizeof *F.pair)) == NULL ||
	    (F.r = rail_calloc(F.npk, sizeof *F.r)) == NULL ||
	    (F.J = rail_calloc(F.npk * P, sizeof *F.J)) == NULL ||
	    (F.w = rail_calloc(F.npk, sizeof *F.w)) == NULL ||
	    (F.sd = rail_calloc(F.npk, sizeof *F.sd)) == NULL ||
	    (F.fp = rail_calloc(F.npk, sizeof *F.fp)) == NULL ||
	    (start_fp = rail_calloc(F.npk, sizeof *start_fp)) == NULL)
		goto fail;
	for (r = 0; r < nrec; r++)
		for (i = 0; i < rec[r].n; i++) {
			double sd = rec[r].sd ? rec[r].sd[i] : NAN;

			if (!(sd > 0))
				sd = rec[r].df > 0 ? rec[r].df / sqrt(12.0) :
				    1e-3 * rec[r].freq[i];
			F.sd[F.first[r] + i] = sd;
		}
	F.phase = 1;
	if (predict_nodes(&F, &cur) < 0 || evaluate(&F, &cur, 1) < 0)
		goto fail;
	memcpy(start_fp, F.fp, F.npk * sizeof *start_fp);
	for (i = 0; i < F.npk; i++)
		npaired += F.pair[i] >= 0;
	if (npaired == 0) {
		rail_fail("no peak lies within the tolerance of a prediction "
		    "at the start: nothing to fit");
		goto fail;
	}
	/* A parameter the paired predictions hardly depend on cannot be
	 * fitted: one whose doubling moves them by less than one uncertainty
	 * in all (sqrt(A_jj) ln 2 < 1, the cost's rise by less than 1).  The
	 * maxima depend a little on every vehicle parameter, the car body's
	 * mass too, where the phase condition does not depend at all. */
	normal(&F, A, bb);
	for (j = 0; j < F.np; j++)
		if (!(sqrt(A[j * P + j]) * M_LN2 >= 1))
			F.active[j] = 0;
	/* With no more paired peaks than parameters, the peaks fix the
	 * parameters exactly or not at all, and nothing says how well. */
	for (j = 0; j < F.np; j++)
		nact += F.active[j];
	if (npaired < nact + 1) {
		rail_fail("%zu peak%s paired with a prediction at the start: a "
		    "fit of %zu parameter%s needs at least %zu", npaired,
		    npaired == 1 ? "" : "s", nact, nact == 1 ? "" : "s",
		    nact + 1);
		goto fail;
	}
	nact = 0;
	if ((it1 = minimise(&F, &cur, &tmp, &conv1)) < 0)
		goto fail;
	/* Phase 2: least squares on the peaks within KEEP_C robust scales
	 * (the scale of phase 1's end, held). */
	if (evaluate(&F, &cur, 1) < 0)
		goto fail;
	F.phase = 2;
	if (predict_nodes(&F, &cur) < 0 || evaluate(&F, &cur, 0) < 0 ||
	    (it2 = minimise(&F, &cur, &tmp, &conv2)) < 0 ||
	    evaluate(&F, &cur, 0) < 0)
		goto fail;
	normal(&F, A, bb);
	npaired = 0;
	for (i = 0; i < F.npk; i++) {
		npaired += F.pair[i] >= 0;
		if (F.w[i] > 0) {
			nused++;
			ssr += F.r[i] * F.r[i];
		}
	}
	for (j = 0; j < F.np; j++)
		nact += F.active[j];
	/* The covariance s^2 A^-1 of the active parameters, column by
	 * column; s^2 the residual scatter per degree of freedom.  When the
	 * uncertainties are not the peaks' own (df / sqrt 12 for all, while
	 * some records scatter more than others) that form is too narrow, so
	 * each variance is the larger of it and White's heteroscedasticity-
	 * consistent A^-1 (sum J J^T r^2) A^-1 n / (n - p) (Econometrica 48
	 * (1980) 817-838). */
	for (j = 0; j < P * P; j++)
		cov[j] = NAN;
	if (nused > nact) {
		double s2 = ssr / (double)(nused - nact), Ai[P * P];
		double fac = (double)nused / (double)(nused - nact);
		int ok = 1;

		memset(Ai, 0, sizeof Ai);
		for (j = 0; j < F.np && ok; j++) {
			double e[P] = { 0 }, c[P];

			if (!F.active[j])
				continue;
			e[j] = 1;
			if (lm_step(&F, A, e, 0, c) < 0)
				ok = 0;
			for (k = 0; ok && k < F.np; k++) {
				Ai[k * P + j] = c[k];
				cov[k * P + j] = F.active[k] ? s2 * c[k] : NAN;
			}
		}
		for (j = 0; ok && j < F.np; j++) {
			double v = 0;

			if (!F.active[j])
				continue;
			/* (A^-1 J_i)_j r_i, summed in squares. */
			for (i = 0; i < F.npk; i++) {
				double q = 0;

				if (!(F.w[i] > 0))
					continue;
				for (k = 0; k < F.np; k++)
					q += Ai[j * P + k] * F.J[i * P + k];
				v += q * q * F.r[i] * F.r[i];
			}
			v *= fac;
			if (v > cov[j * P + j]) {
				/* Scale the row and column, so that the
				 * correlations stay those of A^-1. */
				double g = sqrt(v / cov[j * P + j]);

				for (k = 0; k < F.np; k++) {
					cov[j * P + k] *= g;
					cov[k * P + j] *= g;	/* the diagonal twice */
				}
			}
		}
	}
	t = nused > nact ? rail_t975(nused - nact) : INFINITY;

	if ((b = rail_block_new("fit", "campaign")) == NULL ||
	    rail_block_setf(b, "n_records", "%zu", nrec) < 0 ||
	    rail_block_setf(b, "n_peaks", "%zu", F.npk) < 0 ||
	    rail_block_setf(b, "n_paired", "%zu", npaired) < 0 ||
	    rail_block_setf(b, "n_used", "%zu", nused) < 0 ||
	    rail_block_setf(b, "n_outliers", "%zu", npaired - nused) < 0 ||
	    rail_block_setf(b, "speed_nodes", "%zu", F.nodes) < 0 ||
	    rail_block_setf(b, "iterations", "%d", it1 + it2) < 0 ||
	    rail_block_set(b, "converged", conv1 && conv2 ? "yes" : "no") < 0 ||
	    rail_block_set_double(b, "robust_scale", F.scale) < 0)
		goto fail;
	{
		double q = 0;

		for (i = 0; i < F.npk; i++)
			if (F.w[i] > 0)
				q += (F.r[i] * F.sd[i]) * (F.r[i] * F.sd[i]);
		if (rail_block_set_double(b, "residual_rms_hz", nused > 0 ?
		    sqrt(q / (double)nused) : NAN) < 0 ||
		    rail_block_set_double(b, "residual_chi2_dof",
		    nused > nact ? ssr / (double)(nused - nact) : NAN) < 0)
			goto fail;
	}
	for (j = 0; j < F.np; j++) {
		const char *n = o->names[j];
		double v = v0[j], lo = 0, hi = INFINITY;
		const char *status = "undetermined";

		/* An undetermined parameter keeps its start value. */
		if (F.active[j] && isfinite(cov[j * P + j]) &&
		    cov[j * P + j] >= 0 && isfinite(t)) {
			v = exp(cur.x[j]);
			double hw = t * sqrt(cov[j * P + j]);

			lo = exp(cur.x[j] - hw);
			hi = exp(cur.x[j] + hw);
			/* Wider than a factor of 2 either way: the peaks
			 * hardly fix it. */
			status = hw > M_LN2 ? "weak" : "determined";
		}
		snprintf(key, sizeof key, "fit_%s", n);
		if (rail_block_set_double(b, key, v) < 0)
			goto fail;
		snprintf(key, sizeof key, "fit_%s_lo", n);
		if (rail_block_set_double(b, key, lo) < 0)
			goto fail;
		snprintf(key, sizeof key, "fit_%s_hi", n);
		if (rail_block_set_double(b, key, hi) < 0)
			goto fail;
		snprintf(key, sizeof key, "fit_%s_start", n);
		if (rail_block_set_double(b, key, v0[j]) < 0)
			goto fail;
		snprintf(key, sizeof key, "fit_%s_status", n);
		if (rail_block_set(b, key, status) < 0)
			goto fail;
	}
	for (j = 0; j < F.np; j++)
		for (k = j + 1; k < F.np; k++) {
			double c = cov[j * P + k] /
			    sqrt(cov[j * P + j] * cov[k * P + k]);

			snprintf(key, sizeof key, "corr_%s_%s", o->names[j],
			    o->names[k]);
			if (rail_block_set_double(b, key, c) < 0)
				goto fail;
		}
	for (j = 0; j < NFITCOLS; j++)
		if (rail_block_add_column(b, fit_cols[j][0], fit_cols[j][1]) < 0)
			goto fail;
	for (r = 0; r < nrec; r++)
		for (i = 0; i < rec[r].n; i++) {
			size_t q = F.first[r] + i;
			double row[NFITCOLS];

			if (F.pair[q] < 0)
				continue;
			row[0] = (double)r;
			row[1] = rec[r].speed;
			row[2] = rec[r].freq[i];
			row[3] = F.sd[q];
			row[4] = start_fp[q];
			row[5] = F.fp[q];
			row[6] = rec[r].freq[i] - F.fp[q];
			row[7] = F.w[q] > 0;
			row[8] = cur.tr[F.pair[q]].L;
			if (rail_block_append_row(b, row) < 0)
				goto fail;
		}
	goto out;
fail:
	rail_block_free(b);
	b = NULL;
out:
	state_free(&cur);
	state_free(&tmp);
	free(F.first);
	free(F.pair);
	free(F.r);
	free(F.J);
	free(F.w);
	free(F.sd);
	free(F.fp);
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
