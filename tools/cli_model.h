/*
 * The model's options, for the tools that use the model (railmatch,
 * railfit, railmodel, railsynth; cli_model.c): apart from cli.h, so that
 * the other tools do not see model.h and match.h.
 */
#ifndef RAIL_CLI_MODEL_H
#define RAIL_CLI_MODEL_H

#include <stddef.h>

#include "cli.h"
#include "match.h"
#include "model.h"

/*
 * The model's parameters from --track, --vehicle and the --set arguments
 * (rail_params_build), with one exit status per cause in every tool: an
 * assignment's fault is a usage error ("--set: message", exit 2); the
 * data's (a file, or files impossible together) is reported and -1
 * returned, for exit 1.
 */
int cli_params(rail_params *p, const char *track, const char *vehicle,
    const char *const *sets, size_t n);

/*
 * The model, train and tolerance options of railmatch and railfit (as
 * railmatch(1) gives them): -b, -s, -t and the long ones below, parsed and
 * checked alike in both.  A tool puts CLI_MODEL_OPTSTRING in its optstring
 * and CLI_MODEL_LONGOPTS in its table, hands every option to
 * cli_model_opt first, then calls cli_model_finish: the parameters
 * (cli_params) and the spacings (the --spacing list, else the train's,
 * train-metro3 by default).
 */
typedef struct {
	double speed;			/* 0: each block's */
	double band_lo, band_hi;	/* both 0: each block's */
	rail_tolerance tol;
	double min_eta;			/* 0.5 */
	double max_spacing;		/* 20 m */
	int all_spacings;
	double *spacing;		/* --spacing, or the train's */
	size_t nspacing;
	const char *track, *vehicle, *train;	/* train: NULL with --spacing */
	const char **sets;		/* the --set arguments, in order */
	size_t nsets;
	rail_params params;
} cli_model_opts;

enum {
	CLI_OPT_ALL_SPACINGS = 512, CLI_OPT_MAX_SPACING, CLI_OPT_MIN_ETA,
	CLI_OPT_SET, CLI_OPT_SPACING, CLI_OPT_TRACK, CLI_OPT_TRAIN,
	CLI_OPT_VEHICLE
};
#define CLI_MODEL_OPTSTRING "b:s:t:"
#define CLI_MODEL_LONGOPTS \
	{ "all-spacings", no_argument, NULL, CLI_OPT_ALL_SPACINGS }, \
	{ "band", required_argument, NULL, 'b' }, \
	{ "max-spacing", required_argument, NULL, CLI_OPT_MAX_SPACING }, \
	{ "min-eta", required_argument, NULL, CLI_OPT_MIN_ETA }, \
	{ "set", required_argument, NULL, CLI_OPT_SET }, \
	{ "spacing", required_argument, NULL, CLI_OPT_SPACING }, \
	{ "speed", required_argument, NULL, 's' }, \
	{ "tolerance", required_argument, NULL, 't' }, \
	{ "track", required_argument, NULL, CLI_OPT_TRACK }, \
	{ "train", required_argument, NULL, CLI_OPT_TRAIN }, \
	{ "vehicle", required_argument, NULL, CLI_OPT_VEHICLE }

/* The defaults, room for argc --set arguments; out of memory exits 1. */
void cli_model_init(cli_model_opts *m, int argc);
/* 1 when ch is one of these options (taken, or a usage error), else 0. */
int cli_model_opt(cli_model_opts *m, int ch, const char *arg);
/* After the options: 0, or -1 reported (exit 1); usage errors exit 2. */
int cli_model_finish(cli_model_opts *m);
void cli_model_free(cli_model_opts *m);
#endif
