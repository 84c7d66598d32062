/*
 * A campaign: more than a handful of records overlaid are drawn as their
 * median PSD with the band where 10 to 90 % of them lie (dB, bin by bin,
 * on the first record's frequencies; another's are interpolated linearly
 * in dB), not as curves nobody can tell apart.
 */
#include "plot_median.h"

#include <stdlib.h>
#include <string.h>

#include "quantile.h"

void
rail_plot_mband_free(struct mband *m)
{
	free(m->med);
	free(m->q10);
	free(m->q90);
	memset(m, 0, sizeof *m);
}

int
rail_plot_mband_make(const struct rec *const *r, size_t n, struct mband *m)
{
	const double *f0 = col(r[0]->psd, "freq_hz");
	size_t nb = rail_block_nrows(r[0]->psd), i, j, k, *at;
	double *v;

	memset(m, 0, sizeof *m);
	m->f = f0;
	m->n = nb;
	m->med = rail_calloc(nb + 1, sizeof *m->med);
	m->q10 = rail_calloc(nb + 1, sizeof *m->q10);
	m->q90 = rail_calloc(nb + 1, sizeof *m->q90);
	v = rail_calloc(n + 1, sizeof *v);
	at = rail_calloc(n + 1, sizeof *at);
	if (m->med == NULL || m->q10 == NULL || m->q90 == NULL || v == NULL ||
	    at == NULL) {
		free(v);
		free(at);
		rail_plot_mband_free(m);
		return -1;
	}
	for (j = 0; j < nb; j++) {
		size_t q = 0;

		for (i = 0; i < n; i++) {
			const double *f = col(r[i]->psd, "freq_hz");
			const double *p = col(r[i]->psd, "psd");
			size_t mi = rail_block_nrows(r[i]->psd);
			double y = NAN;

			k = at[i];
			while (k + 1 < mi && f[k + 1] <= f0[j])
				k++;
			at[i] = k;
			if (k < mi && f[k] == f0[j])
				y = db(p[k]);
			else if (k + 1 < mi && f[k] < f0[j] && f[k + 1] > f0[j])
				y = db(p[k]) + (db(p[k + 1]) - db(p[k])) *
				    (f0[j] - f[k]) / (f[k + 1] - f[k]);
			if (isfinite(y))
				v[q++] = y;
		}
		qsort(v, q, sizeof *v, rail_dbl_cmp);
		m->med[j] = rail_quantile(v, q, 0.5);
		m->q10[j] = rail_quantile(v, q, 0.1);
		m->q90[j] = rail_quantile(v, q, 0.9);
	}
	free(v);
	free(at);
	return 0;
}
