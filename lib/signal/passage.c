/*
 * Pass-by detection (passage.h).  The envelope is one RMS value per frame
 * of 0.1 s over the selected channels, kept in memory (36 000 values for
 * an hour); the floor is a quantile of it.  A pass-by is grown from a loud
 * frame to both sides over frames above its threshold, bridging quieter
 * gaps shorter than RAIL_PASSAGE_BRIDGE_S.
 */
#include "passage.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rail.h"

struct env {
	double *v;		/* RMS per frame */
	size_t n;
	int64_t g0, end, L;	/* gate start, end reached, frame length */
	double fs, floor_;
};

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* The envelope of the gated input and its floor; what names the option
 * in messages. */
static int
envelope(rail_recording *r, struct env *e, const char *what)
{
	int64_t g1;
	size_t nsel = rail_recording_nselected(r), j, i, capenv = 0, fill = 0;
	double *buf = NULL, **chan = NULL, *sorted = NULL;
	double *s1 = NULL, *s2 = NULL, *sh = NULL, ms;
	long got;
	int rc = -1;

	memset(e, 0, sizeof *e);
	e->fs = rail_recording_rate(r);
	rail_recording_span(r, &e->g0, &g1);
	e->L = llround(RAIL_PASSAGE_FRAME_S * e->fs);
	if (e->L < 1)
		e->L = 1;
	buf = rail_malloc(nsel * 4096 * sizeof *buf);
	chan = rail_malloc(nsel * sizeof *chan);
	s1 = rail_calloc(nsel, sizeof *s1);
	s2 = rail_calloc(nsel, sizeof *s2);
	sh = rail_calloc(nsel, sizeof *sh);
	if (buf == NULL || chan == NULL || s1 == NULL || s2 == NULL ||
	    sh == NULL)
		goto out;
	for (j = 0; j < nsel; j++)
		chan[j] = buf + j * 4096;
	if (rail_recording_gate(r, e->g0, g1) < 0)
		goto out;
	while ((got = rail_recording_read(r, chan, 4096)) > 0) {
		for (i = 0; i < (size_t)got; i++) {
			for (j = 0; j < nsel; j++) {
				double d;

				if (fill == 0)
					sh[j] = chan[j][i];
				d = chan[j][i] - sh[j];
				s1[j] += d;
				s2[j] += d * d;
			}
			if (++fill < (size_t)e->L)
				continue;
			for (ms = 0, j = 0; j < nsel; j++) {
				double m = s1[j] / (double)e->L;

				ms += s2[j] / (double)e->L - m * m;
				s1[j] = s2[j] = 0;
			}
			fill = 0;
			if (e->n == capenv) {
				double *v;

				capenv = capenv ? 2 * capenv : 1024;
				if ((v = rail_realloc(e->v, capenv *
				    sizeof *v)) == NULL)
					goto out;
				e->v = v;
			}
			e->v[e->n++] = sqrt(ms > 0 ? ms / (double)nsel : 0);
		}
	}
	if (got < 0)
		goto out;
	e->end = rail_recording_position(r);
	if (e->end <= e->g0) {
		rail_fail("--start %.6g s is beyond the end (%.6g s)",
		    (double)e->g0 / e->fs, (double)e->end / e->fs);
		goto out;
	}
	if (e->n < 3) {
		rail_fail("%s: too short to find a pass-by (%.3g s)", what,
		    (double)(e->end - e->g0) / e->fs);
		goto out;
	}
	if ((sorted = rail_malloc(e->n * sizeof *sorted)) == NULL)
		goto out;
	memcpy(sorted, e->v, e->n * sizeof *e->v);
	qsort(sorted, e->n, sizeof *sorted, cmp_double);
	e->floor_ = sorted[(size_t)(RAIL_PASSAGE_FLOOR_QUANTILE *
	    (double)(e->n - 1))];
	rc = 0;
out:
	free(buf);
	free(chan);
	free(s1);
	free(s2);
	free(sh);
	free(sorted);
	if (rc < 0) {
		free(e->v);
		e->v = NULL;
	}
	return rc;
}

/*
 * The pass-by around loud frame imax, inside frames [from, to): the frames
 * at or above the geometric mean of floor and env[imax] connected to imax
 * across gaps shorter than the bridge, as frames [*lo, *hi].
 */
static void
grow(const struct env *e, size_t imax, size_t from, size_t to, size_t *lo,
    size_t *hi)
{
	size_t bridge, at;
	double fl = e->floor_, thr;

	if (fl < e->v[imax] * 1e-6)
		fl = e->v[imax] * 1e-6;
	thr = sqrt(fl * e->v[imax]);
	bridge = (size_t)llround(RAIL_PASSAGE_BRIDGE_S / RAIL_PASSAGE_FRAME_S);
	for (*lo = at = imax; at-- > from && *lo - at < bridge; )
		if (e->v[at] >= thr)
			*lo = at;
	for (*hi = at = imax; ++at < to && at - *hi < bridge; )
		if (e->v[at] >= thr)
			*hi = at;
}

/* Frames [lo, hi] widened by the margin, as samples inside the gate. */
static void
widen(const struct env *e, size_t lo, size_t hi, int64_t *a, int64_t *b)
{
	*a = e->g0 + (int64_t)lo * e->L - llround(RAIL_PASSAGE_MARGIN_S * e->fs);
	*b = e->g0 + (int64_t)(hi + 1) * e->L +
	    llround(RAIL_PASSAGE_MARGIN_S * e->fs);
	if (*a < e->g0)
		*a = e->g0;
	if (*b > e->end)
		*b = e->end;
}

int
rail_recording_passage(rail_recording *r, int64_t *first, int64_t *last)
{
	struct env e;
	size_t imax, i, lo, hi;
	double peak;
	int64_t a, b;

	if (envelope(r, &e, "--passage") < 0)
		return -1;
	for (imax = 0, i = 1; i < e.n; i++)
		if (e.v[i] > e.v[imax])
			imax = i;
	peak = e.v[imax];
	if (!(peak > 0) || peak < RAIL_PASSAGE_MIN_RATIO * e.floor_) {
		rail_fail("--passage: no pass-by stands out of the noise "
		    "(loudest 0.1 s %.3g dB above the floor, needs 6 dB)",
		    e.floor_ > 0 && peak > 0 ? 20 * log10(peak / e.floor_) : 0.0);
		free(e.v);
		return -1;
	}
	grow(&e, imax, 0, e.n, &lo, &hi);
	widen(&e, lo, hi, &a, &b);
	free(e.v);
	*first = a;
	*last = b;
	return rail_recording_gate(r, a, b);
}

int
rail_recording_passages(rail_recording *r, int64_t **first,
    int64_t **last, size_t *n)
{
	struct env e;
	size_t i, j, k, imax, lo, hi, bridge, cap = 0, minf;
	double act, peak = 0;
	int64_t *fa = NULL, *fb = NULL, *p;

	*first = *last = NULL;
	*n = 0;
	if (envelope(r, &e, "--passages") < 0)
		return -1;
	act = RAIL_PASSAGE_MIN_RATIO * e.floor_;
	bridge = (size_t)llround(RAIL_PASSAGE_BRIDGE_S / RAIL_PASSAGE_FRAME_S);
	minf = (size_t)llround(RAIL_PASSAGES_MIN_S / RAIL_PASSAGE_FRAME_S);
	for (i = 0; i < e.n; i++)
		if (e.v[i] > peak)
			peak = e.v[i];
	for (i = 0; i < e.n; ) {
		if (!(e.v[i] > act && e.v[i] > 0)) {
			i++;
			continue;
		}
		/* An event: active frames less than the bridge apart. */
		for (imax = k = j = i; j < e.n && j - k < bridge; j++)
			if (e.v[j] > act) {
				k = j;
				if (e.v[j] > e.v[imax])
					imax = j;
			}
		grow(&e, imax, i, k + 1, &lo, &hi);
		if (hi + 1 - lo >= minf) {
			if (*n == cap) {
				cap = cap ? 2 * cap : 16;
				if ((p = rail_realloc(fa, cap * sizeof *p)) == NULL)
					goto fail;
				fa = p;
				if ((p = rail_realloc(fb, cap * sizeof *p)) == NULL)
					goto fail;
				fb = p;
			}
			widen(&e, lo, hi, &fa[*n], &fb[*n]);
			(*n)++;
		}
		i = k + 1;
	}
	if (*n == 0) {
		rail_fail("--passages: no pass-by stands out of the noise "
		    "(loudest 0.1 s %.3g dB above the floor, needs 6 dB for %g s)",
		    e.floor_ > 0 && peak > 0 ? 20 * log10(peak / e.floor_) : 0.0,
		    RAIL_PASSAGES_MIN_S);
		goto fail;
	}
	free(e.v);
	*first = fa;
	*last = fb;
	return 0;
fail:
	free(e.v);
	free(fa);
	free(fb);
	*n = 0;
	return -1;
}
