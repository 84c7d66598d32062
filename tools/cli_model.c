/*
 * cli_model.c: the model's options, shared by the tools that use the model
 * (railmatch, railfit, railmodel, railsynth): apart from cli.c, so that
 * the other tools do not link the model and LAPACK, nor load them at
 * start.
 */
#include "cli_model.h"

#include <stdlib.h>
#include <string.h>

#include "quantity.h"

int
cli_params(rail_params *p, const char *track, const char *vehicle,
    const char *const *sets, size_t n)
{
	rail_params_fault fault;
	char msg[256];
	size_t pos;

	if (rail_params_build(p, track, vehicle, sets, n, &fault) == 0) {
		/* Values no real track or vehicle has: likely a unit left off. */
		for (pos = 0; rail_params_implausible(p, &pos, msg,
		    sizeof msg); )
			cli_warn(NULL, "%s", msg);
		return 0;
	}
	if (fault == RAIL_PARAMS_BAD_SET)
		cli_usage_error("--set: %s", rail_error());
	cli_warn(NULL, "%s", rail_error());
	return -1;
}

void
cli_model_init(cli_model_opts *m, int argc)
{
	memset(m, 0, sizeof *m);
	m->min_eta = 0.5;
	m->max_spacing = 20;
	if ((m->sets = rail_calloc((size_t)argc + 1, sizeof *m->sets)) == NULL)
		cli_out_of_memory();
}

/* A file option given at most once. */
static int
model_file(const char **slot, const char *opt, const char *arg)
{
	if (*slot != NULL)
		cli_usage_error("%s given twice", opt);
	*slot = arg;
	return 1;
}

int
cli_model_opt(cli_model_opts *m, int ch, const char *arg)
{
	double *v, *q;
	size_t n, j;

	switch (ch) {
	case 'b':
		if (rail_band_parse(arg, "Hz", &m->band_lo, &m->band_hi) < 0)
			cli_usage_error("--band: %s", rail_error());
		if (m->band_lo < 0)
			cli_usage_error("--band: %s: negative frequency", arg);
		if (m->band_hi > RAIL_PREDICT_MAX_HZ)
			cli_usage_error("--band: %s: predictions go up to %g Hz",
			    arg, RAIL_PREDICT_MAX_HZ);
		return 1;
	case 's':
		m->speed = cli_speed("--speed", arg);
		if (!(m->speed > 0))
			cli_usage_error("--speed: %s is not positive", arg);
		return 1;
	case 't':
		if (rail_tolerance_parse(arg, &m->tol) < 0)
			cli_usage_error("--tolerance: %s", rail_error());
		return 1;
	case CLI_OPT_ALL_SPACINGS:
		m->all_spacings = 1;
		return 1;
	case CLI_OPT_MAX_SPACING:
		m->max_spacing = cli_quantity("--max-spacing", arg, "m");
		if (!(m->max_spacing > 0))
			cli_usage_error("--max-spacing: %s is not positive", arg);
		return 1;
	case CLI_OPT_MIN_ETA:
		m->min_eta = cli_quantity("--min-eta", arg, "1");
		if (!(m->min_eta >= 0 && m->min_eta < 1))
			cli_usage_error("--min-eta: %s is not in [0, 1)", arg);
		return 1;
	case CLI_OPT_SET:
		m->sets[m->nsets++] = arg;
		return 1;
	case CLI_OPT_SPACING:
		if (rail_list_parse(arg, "m", &v, &n) < 0)
			cli_usage_error("--spacing: %s", rail_error());
		for (j = 0; j < n; j++)
			if (!(v[j] > 0))
				cli_usage_error("--spacing: %s: spacings must be "
				    "positive", arg);
		if ((q = rail_realloc(m->spacing, (m->nspacing + n) *
		    sizeof *q)) == NULL)
			cli_out_of_memory();
		m->spacing = q;
		memcpy(m->spacing + m->nspacing, v, n * sizeof *v);
		m->nspacing += n;
		free(v);
		return 1;
	case CLI_OPT_TRACK:
		return model_file(&m->track, "--track", arg);
	case CLI_OPT_TRAIN:
		return model_file(&m->train, "--train", arg);
	case CLI_OPT_VEHICLE:
		return model_file(&m->vehicle, "--vehicle", arg);
	}
	return 0;
}

int
cli_model_finish(cli_model_opts *m)
{
	if (m->nspacing > 0 && m->train != NULL)
		cli_usage_error("--spacing and --train exclude each other");
	if (cli_params(&m->params, m->track, m->vehicle, m->sets, m->nsets) < 0)
		return -1;
	free(m->sets);
	m->sets = NULL;
	if (m->nspacing > 0)
		return 0;
	if (m->train == NULL)
		m->train = "train-metro3";
	/* Neighbouring wheels by default: between two wheels further apart,
	 * the wheels in between reflect the wave first. */
	if (rail_match_spacings(m->train, m->all_spacings, m->max_spacing,
	    &m->spacing, &m->nspacing) < 0) {
		cli_warn(NULL, "%s", rail_error());
		return -1;
	}
	return 0;
}

void
cli_model_free(cli_model_opts *m)
{
	free(m->sets);
	free(m->spacing);
	m->sets = NULL;
	m->spacing = NULL;
}
