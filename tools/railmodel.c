/*
 * railmodel: the embedded track/vehicle model as tables in the rail stream
 * -- receptances, poles and decay rates, eta_i/eta_r, contact force PSDs
 * and predicted interference frequencies.  The physics is in lib/.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_model.h"
#include "match.h"
#include "model.h"
#include "quantity.h"
#include "stream.h"

enum cmd { RECEPTANCE, POLES, ETA, FORCES, PREDICT };

static const char *cmdnames[] = { "receptance", "poles", "eta", "forces",
    "predict" };

struct opts {
	enum cmd cmd;
	const char *freq, *xi, *positions, *track, *vehicle;
	const char *wheels, *excitation, *train;
	char **sets;
	size_t nsets;
	double *spacing;		/* every --spacing, in order */
	size_t nspacing;
	double speed, band_lo, band_hi;
	double min_eta, max_spacing;	/* predict, as railmatch */
	rail_tolerance tol;
	int moving_irregularity, all_spacings;
	unsigned long given;		/* the options given, by option_bit */
};

/*
 * The options each subcommand takes besides the common ones; any other is
 * a usage error rather than silently ignored.
 */
enum {
	O_ALL_SPACINGS, O_BAND, O_EXCITATION, O_FREQ, O_MAX_SPACING, O_MIN_ETA,
	O_POSITIONS, O_SPACING, O_TOLERANCE, O_TRAIN, O_WHEELS, O_XI, O_COUNT
};

static const char *optnames[O_COUNT] = { "--all-spacings", "--band",
    "--excitation", "--freq", "--max-spacing", "--min-eta", "--positions",
    "--spacing", "--tolerance", "--train", "--wheels", "--xi" };

#define B(o) (1UL << (o))
static const unsigned long takes[] = {
	[RECEPTANCE] = B(O_FREQ) | B(O_XI),
	[POLES] = B(O_FREQ),
	[ETA] = B(O_FREQ) | B(O_SPACING),
	[FORCES] = B(O_FREQ) | B(O_EXCITATION) | B(O_POSITIONS) |
	    B(O_SPACING) | B(O_WHEELS),
	[PREDICT] = B(O_ALL_SPACINGS) | B(O_BAND) | B(O_MAX_SPACING) |
	    B(O_MIN_ETA) | B(O_SPACING) | B(O_TOLERANCE) | B(O_TRAIN),
};

static void
usage(FILE *f)
{
	fprintf(f,
"usage: railmodel receptance [--xi LIST] [common options]\n"
"       railmodel poles [common options]\n"
"       railmodel eta [--spacing L] [common options]\n"
"       railmodel forces [--excitation uncorrelated|correlated|active:N]\n"
"                 [--positions LIST] [--spacing L] [--wheels 1|2|4|N|vehicle]\n"
"                 [common options]\n"
"       railmodel predict [--all-spacings] [--band LO:HI] [--max-spacing L]\n"
"                 [--min-eta E] [--spacing LIST ...] [--tolerance T]\n"
"                 [--train FILE|PRESET] [common options]\n"
"common options: [--freq LO:HI:STEP|LIST] (not for predict)\n"
"                [--moving-irregularity] [--set NAME=VALUE ...] [--speed V]\n"
"                [--track FILE] [--vehicle FILE]\n"
"       railmodel -h | --help | -V | --version\n");
}

static void
die_model(const char *what)
{
	cli_warn(NULL, "%s%s%s", what ? what : "", what ? ": " : "",
	    rail_error());
	exit(cli_finish(CLI_EXIT_DATA));
}

/* The parameters (cli_params: one sequence and one exit status per cause
 * for every tool). */
static void
load_params(const struct opts *o, rail_params *p)
{
	if (cli_params(p, o->track, o->vehicle, (const char *const *)o->sets,
	    o->nsets) < 0)
		exit(cli_finish(CLI_EXIT_DATA));
}

static void
put_meta(rail_block *b, const struct opts *o, const rail_params *p)
{
	size_t i, n = rail_params_count();

	rail_block_set(b, "model", "Timoshenko beam on a damped foundation, "
	    "residues (reference paper Eq. 1-41)");
	rail_block_set(b, "subcommand", cmdnames[o->cmd]);
	rail_block_set(b, "track_file", o->track ? o->track : "track-viaduct");
	rail_block_set(b, "vehicle_file", o->vehicle ? o->vehicle :
	    "vehicle-metro");
	rail_block_set_double(b, "speed_mps", o->speed);
	rail_block_set(b, "moving_irregularity", o->moving_irregularity ?
	    "yes" : "no");
	rail_block_set_double(b, "critical_speed_mps", rail_critical_speed(p));
	for (i = 0; i < n; i++) {
		const char *unit, *name;
		double v;

		name = rail_params_entry(p, i, &unit, &v);
		rail_block_set_double(b, name, v);
	}
}

static void
emit(rail_block *b)
{
	cli_write_block(b);
	rail_block_free(b);
}

static rail_block *
new_block(const struct opts *o, const rail_params *p)
{
	char rec[64];
	rail_block *b;

	snprintf(rec, sizeof rec, "model/%s", cmdnames[o->cmd]);
	if ((b = rail_block_new(cmdnames[o->cmd], rec)) == NULL)
		die_model(NULL);
	put_meta(b, o, p);
	return b;
}

static void
grid(const char *opt, const char *s, const char *unit, double **v, size_t *n)
{
	if (rail_grid_parse(s, unit, v, n) < 0)
		cli_usage_error("%s: %s", opt, rail_error());
}

/*
 * The frequencies of --freq (default 1:1000:1 Hz), checked against what
 * the subcommand takes: 0 and above, or above 0 where the model divides
 * by the frequency (eta, forces).
 */
static void
freq_grid(const struct opts *o, int positive, double **f, size_t *nf)
{
	size_t i;

	grid("--freq", o->freq ? o->freq : "1:1000:1", "Hz", f, nf);
	for (i = 0; i < *nf; i++)
		if (positive ? !((*f)[i] > 0) : !((*f)[i] >= 0))
			cli_usage_error("--freq: %.17g Hz: %s takes frequencies "
			    "%s", (*f)[i], cmdnames[o->cmd], positive ?
			    "above 0" : "of 0 and above");
}

static double
receptance_speed(const struct opts *o)
{
	return o->moving_irregularity ? 0 : o->speed;
}

static void
do_receptance(const struct opts *o, const rail_params *p)
{
	double *f, *xi;
	size_t nf, nx, i, j;
	double complex *H;
	rail_block *b;

	freq_grid(o, 0, &f, &nf);
	grid("--xi", o->xi ? o->xi : "0", "m", &xi, &nx);
	b = new_block(o, p);
	if ((H = rail_calloc(nx * nf, sizeof *H)) == NULL)
		die_model(NULL);
	/* The poles depend on the frequency and speed only: once per row. */
	for (i = 0; i < nf; i++)
		if (rail_receptance(p, f[i], receptance_speed(o), xi, nx,
		    H + i * nx) < 0)
			die_model("receptance");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "xi_m", "m");
	rail_block_add_column(b, "re", "m N-1");
	rail_block_add_column(b, "im", "m N-1");
	rail_block_add_column(b, "mag", "m N-1");
	rail_block_add_column(b, "arg", "rad");
	rail_block_reserve(b, nf * nx);
	/* Long format, one curve per distance. */
	for (j = 0; j < nx; j++)
		for (i = 0; i < nf; i++) {
			double complex h = H[i * nx + j];
			double row[6];

			row[0] = f[i];
			row[1] = xi[j];
			row[2] = creal(h);
			row[3] = cimag(h);
			row[4] = cabs(h);
			row[5] = carg(h);
			rail_block_append_row(b, row);
		}
	emit(b);
	free(H);
	free(f);
	free(xi);
}

static void
do_poles(const struct opts *o, const rail_params *p)
{
	double *f;
	size_t nf, i;
	rail_block *b;
	static const char *cols[] = { "k1_re", "k1_im", "k2_re", "k2_im",
	    "k3_re", "k3_im", "k4_re", "k4_im" };

	freq_grid(o, 0, &f, &nf);
	b = new_block(o, p);
	rail_block_add_column(b, "freq_hz", "Hz");
	for (i = 0; i < 8; i++)
		rail_block_add_column(b, cols[i], "rad m-1");
	rail_block_add_column(b, "decay1_db_m", "dB m-1");
	rail_block_add_column(b, "decay2_db_m", "dB m-1");
	rail_block_add_column(b, "decay3_db_m", "dB m-1");
	rail_block_add_column(b, "decay4_db_m", "dB m-1");
	rail_block_reserve(b, nf);
	for (i = 0; i < nf; i++) {
		double complex k[4];
		double row[13];
		int j;

		if (rail_poles(p, f[i], receptance_speed(o), k) < 0)
			die_model("poles");
		row[0] = f[i];
		for (j = 0; j < 4; j++) {
			row[1 + 2 * j] = creal(k[j]);
			row[2 + 2 * j] = cimag(k[j]);
			row[9 + j] = rail_decay_db_m(k[j]);
		}
		rail_block_append_row(b, row);
	}
	emit(b);
	free(f);
}

/* The one spacing of eta and forces (default 2b). */
static double
one_spacing(const struct opts *o, const rail_params *p)
{
	if (o->nspacing == 0)
		return 2 * p->b;
	if (o->nspacing > 1)
		cli_usage_error("--spacing: %s takes one spacing, not %zu",
		    cmdnames[o->cmd], o->nspacing);
	return o->spacing[0];
}

static void
do_eta(const struct opts *o, const rail_params *p)
{
	double *f, *uw, L = one_spacing(o, p);
	size_t nf, i;
	rail_block *b;

	freq_grid(o, 1, &f, &nf);
	b = new_block(o, p);
	rail_block_set_double(b, "spacing_m", L);
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "eta_i_mag", "1");
	rail_block_add_column(b, "eta_i_arg", "rad");
	rail_block_add_column(b, "eta_r_mag", "1");
	rail_block_add_column(b, "eta_r_arg", "rad");
	rail_block_add_column(b, "denom_mag", "m2 N-2");
	rail_block_add_column(b, "eta_r_phase", "rad");
	rail_block_reserve(b, nf);
	/* The unwrapped phase, tracked from 1 Hz, when the grid ascends. */
	if ((uw = rail_calloc(nf, sizeof *uw)) == NULL)
		die_model(NULL);
	for (i = 1; i < nf && f[i] > f[i - 1]; i++)
		;
	if (i == nf && f[0] > 0) {
		if (rail_eta_r_unwrapped(p, receptance_speed(o), L, f, nf, uw) < 0)
			die_model("eta");
	} else
		for (i = 0; i < nf; i++)
			uw[i] = NAN;
	for (i = 0; i < nf; i++) {
		double complex ei, er, dn;
		double row[7];

		if (rail_eta(p, f[i], receptance_speed(o), L, &ei, &er, &dn) < 0)
			die_model("eta");
		row[0] = f[i];
		row[1] = cabs(ei);
		row[2] = carg(ei);
		row[3] = cabs(er);
		row[4] = carg(er);
		row[5] = cabs(dn);
		row[6] = uw[i];
		rail_block_append_row(b, row);
	}
	emit(b);
	free(uw);
	free(f);
}

/*
 * The wheels of forces (into sys: their number, positions and whether
 * they are the vehicle's): --positions, else the vehicle's four at +-a
 * +-b (--wheels vehicle or 4), else N at --spacing.  The positions are the
 * caller's to free; usage errors exit.
 */
static double *
wheel_positions(const struct opts *o, const rail_params *p,
    rail_system *sys)
{
	double *x = NULL;
	size_t i, n;

	if (o->wheels == NULL || strcmp(o->wheels, "vehicle") == 0) {
		sys->vehicle = 1;
		n = 4;
	} else {
		n = (size_t)cli_long("--wheels", o->wheels, 1, 1000);
	}
	/* --spacing places 2 or N != 4 wheels; anything else would ignore it. */
	if (o->nspacing > 0 && (o->positions || sys->vehicle || n == 1 ||
	    n == 4))
		cli_usage_error("--spacing: %s", o->positions ? "excludes "
		    "--positions" : sys->vehicle || n == 4 ? "the four wheels "
		    "are at +-a +-b; use --positions or --set a=... b=..." :
		    "one wheel has no spacing");
	if (o->positions) {
		size_t np;

		if (rail_list_parse(o->positions, "m", &x, &np) < 0)
			cli_usage_error("--positions: %s", rail_error());
		if (np != n)
			cli_usage_error("--positions: %zu positions for %zu "
			    "wheels", np, n);
		for (i = 1; i < n; i++)
			if (!(x[i] < x[i - 1]))
				cli_usage_error("--positions: must decrease from "
				    "the leading wheel");
		if (sys->vehicle) {
			double w[4];

			/* The vehicle's layout, shifted anywhere. */
			rail_vehicle_wheels(p, w);
			for (i = 1; i < 4; i++)
				if (fabs(x[0] - x[i] - (w[0] - w[i])) > 1e-9)
					cli_usage_error("--positions: the "
					    "vehicle's wheels are at +-a +-b; "
					    "use --set a=... b=...");
		}
	} else {
		double L = one_spacing(o, p);

		if ((x = rail_calloc(n, sizeof *x)) == NULL)
			die_model(NULL);
		if (n == 4) {
			rail_vehicle_wheels(p, x);
		} else {
			for (i = 0; i < n; i++)
				x[i] = i == 0 ? 0 : -(double)i * L;
		}
	}
	sys->n = n;
	sys->x = x;
	return x;
}

/* --excitation into sys (of sys->n wheels); a usage error exits. */
static void
excitation_of(const struct opts *o, rail_system *sys)
{
	if (o->excitation == NULL || strcmp(o->excitation, "uncorrelated") == 0)
		sys->excitation = RAIL_EXC_UNCORRELATED;
	else if (strcmp(o->excitation, "correlated") == 0)
		sys->excitation = RAIL_EXC_CORRELATED;
	else if (strncmp(o->excitation, "active:", 7) == 0) {
		sys->excitation = RAIL_EXC_ACTIVE;
		sys->active = (size_t)cli_long("--excitation", o->excitation + 7,
		    1, (long)sys->n) - 1;
	} else
		cli_usage_error("--excitation: '%s': expected uncorrelated, "
		    "correlated or active:N", o->excitation);
}

static void
do_forces(const struct opts *o, const rail_params *p)
{
	double *f, *x, *psd, *upsd, *ph;
	size_t nf, i, j, n;
	rail_system sys;
	rail_block *b;
	char buf[64];

	memset(&sys, 0, sizeof sys);
	x = wheel_positions(o, p, &sys);
	n = sys.n;
	sys.moving_irregularity = o->moving_irregularity;
	excitation_of(o, &sys);
	if (!(o->speed > 0))
		cli_usage_error("--speed: forces need a positive speed");

	freq_grid(o, 1, &f, &nf);
	psd = rail_calloc(nf * n, sizeof *psd);
	upsd = rail_calloc(nf * n, sizeof *upsd);
	ph = rail_calloc(nf * n, sizeof *ph);
	if (psd == NULL || upsd == NULL || ph == NULL)
		die_model(NULL);
	for (i = 0; i < nf; i++)
		if (rail_forces(p, &sys, o->speed, f[i], NULL, psd + i * n,
		    upsd + i * n, ph + i * n) < 0)
			die_model("forces");

	b = new_block(o, p);
	rail_block_set(b, "wheels", sys.vehicle ? "vehicle" : o->wheels);
	rail_block_setf(b, "n_wheels", "%zu", n);
	{
		char *s = NULL;
		size_t len = 0;
		FILE *m = open_memstream(&s, &len);

		/* x + 0 turns the -0 of the leading wheel into 0. */
		for (i = 0; m && i < n; i++)
			fprintf(m, "%s%s", i ? "," : "",
			    rail_format_double(buf, sizeof buf, x[i] + 0.0));
		if (m) {
			fclose(m);
			rail_block_set(b, "positions_m", s);
			free(s);
		}
	}
	if (sys.excitation == RAIL_EXC_ACTIVE)
		rail_block_setf(b, "excitation", "active:%zu", sys.active + 1);
	else
		rail_block_set(b, "excitation", sys.excitation ==
		    RAIL_EXC_CORRELATED ? "correlated" : "uncorrelated");
	rail_block_set(b, "irregularity", "FRA (Eq. 10), one-sided");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "wheel", "1");
	rail_block_add_column(b, "psd", "N2 Hz-1");
	rail_block_add_column(b, "rail_psd", "m2 Hz-1");
	rail_block_add_column(b, "phase_rad", "rad");
	rail_block_reserve(b, nf * n);
	/* Long format: one curve per wheel. */
	for (j = 0; j < n; j++)
		for (i = 0; i < nf; i++) {
			double row[5];

			row[0] = f[i];
			row[1] = (double)(j + 1);
			row[2] = psd[i * n + j];
			row[3] = upsd[i * n + j];
			row[4] = ph[i * n + j];
			rail_block_append_row(b, row);
		}
	emit(b);
	free(psd);
	free(upsd);
	free(ph);
	free(f);
	free(x);
}

/*
 * The predictions railmatch pairs the peaks of a band with, by its code and
 * with its defaults: the spacings of --spacing, or of the axle layout of
 * --train (train-metro3), between neighbouring wheels (every pair with
 * --all-spacings) up to --max-spacing; their frequencies in the band
 * widened by the tolerance at each end (as railmatch reaches a peak at the
 * edge), with |eta_r| >= --min-eta; in ascending frequency.  No PSD is
 * known here, so the default tolerance is railmatch's without a bin
 * width: 3 %.
 */
static void
do_predict(const struct opts *o, const rail_params *p)
{
	double *sp = NULL;
	size_t nsp = 0, i, np;
	rail_block *b;
	rail_prediction *pr;
	double V = receptance_speed(o);
	const char *layout = NULL;
	char num[40], tol[64], *list = NULL;
	size_t len = 0;
	FILE *m;

	if (o->nspacing > 0 && o->train)
		cli_usage_error("--spacing and --train exclude each other");
	if (o->nspacing > 0) {
		if ((sp = rail_calloc(o->nspacing, sizeof *sp)) == NULL)
			die_model(NULL);
		memcpy(sp, o->spacing, o->nspacing * sizeof *sp);
		nsp = o->nspacing;
	} else {
		layout = o->train ? o->train : "train-metro3";
		if (rail_match_spacings(layout, o->all_spacings,
		    o->max_spacing, &sp, &nsp) < 0)
			die_model(NULL);
	}
	if (rail_match_predictions(p, V, sp, nsp, o->band_lo, o->band_hi,
	    &o->tol, 0, o->min_eta, &pr, &np) < 0)
		die_model("predict");
	b = new_block(o, p);
	rail_block_set_double(b, "band_lo_hz", o->band_lo);
	rail_block_set_double(b, "band_hi_hz", o->band_hi);
	rail_tolerance_format(&o->tol, tol, sizeof tol);
	rail_block_set(b, "tolerance", o->tol.abs_hz > 0 || o->tol.rel > 0 ?
	    tol : "3% (no PSD bins)");
	rail_block_set(b, "train", layout ? layout : "spacings");
	if ((m = open_memstream(&list, &len)) != NULL) {
		for (i = 0; i < nsp; i++)
			fprintf(m, "%s%s", i ? "," : "",
			    rail_format_double(num, sizeof num, sp[i]));
		fclose(m);
		rail_block_set(b, "spacings_m", list);
		free(list);
	}
	rail_block_set(b, "all_spacings", o->nspacing > 0 ? "given" :
	    o->all_spacings ? "yes" : "no");
	rail_block_set_double(b, "max_spacing_m", o->max_spacing);
	rail_block_set_double(b, "min_eta", o->min_eta);
	/* The corrugation wavelength V/f has no meaning for a train at
	 * rest: the column is left out rather than filled with nan. */
	if (!(o->speed > 0))
		rail_block_set(b, "wavelength", "none at speed 0 (V/f "
		    "undefined)");
	rail_block_set(b, "kind_0", rail_kind_name(RAIL_PRED_INTERFERENCE));
	rail_block_set(b, "kind_3", rail_kind_name(RAIL_PRED_PINNED_PINNED));
	rail_block_add_column(b, "order", "1");
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "spacing_m", "m");
	rail_block_add_column(b, "eta_r_mag", "1");
	rail_block_add_column(b, "amplification", "1");
	if (o->speed > 0)
		rail_block_add_column(b, "wavelength_m", "m");
	rail_block_add_column(b, "kind", "1");
	rail_block_reserve(b, np);
	for (i = 0; i < np; i++) {
		double row[7];
		size_t j = 5;

		row[0] = pr[i].order;
		row[1] = pr[i].freq_hz;
		row[2] = pr[i].spacing_m;
		row[3] = pr[i].eta_r_mag;
		row[4] = pr[i].amplification;
		if (o->speed > 0)
			row[j++] = o->speed / pr[i].freq_hz;
		row[j] = pr[i].kind;
		rail_block_append_row(b, row);
	}
	emit(b);
	free(pr);
	free(sp);
}

/* A file option named once: a second would be silently ignored. */
static const char *
once(const char *opt, const char *prev, const char *arg)
{
	if (prev != NULL)
		cli_usage_error("%s: given twice ('%s' and '%s'); name one file",
		    opt, prev, arg);
	return arg;
}

/* --spacing LIST, repeatable as in railmatch: the lists add up. */
static void
add_spacings(struct opts *o, const char *arg)
{
	double *v, *q;
	size_t n, j;

	if (rail_list_parse(arg, "m", &v, &n) < 0)
		cli_usage_error("--spacing: %s", rail_error());
	for (j = 0; j < n; j++)
		if (!(v[j] > 0))
			cli_usage_error("--spacing: %s: spacings must be positive",
			    arg);
	if ((q = rail_realloc(o->spacing, (o->nspacing + n) * sizeof *q)) ==
	    NULL)
		cli_out_of_memory();
	o->spacing = q;
	memcpy(o->spacing + o->nspacing, v, n * sizeof *v);
	o->nspacing += n;
	free(v);
}

/* The option ch (getopt_long's, with optarg) into o: 1 for --help,
 * else 0; a usage error exits. */
static int
set_option(struct opts *o, int ch, char **argv)
{
	switch (ch) {
	case 'A':
		o->given |= B(O_ALL_SPACINGS);
		o->all_spacings = 1;
		break;
	case 'E':
		o->given |= B(O_MIN_ETA);
		o->min_eta = cli_quantity("--min-eta", optarg, "1");
		if (!(o->min_eta >= 0 && o->min_eta < 1))
			cli_usage_error("--min-eta: %s is not in [0, 1)",
			    optarg);
		break;
	case 'M':
		o->given |= B(O_MAX_SPACING);
		o->max_spacing = cli_quantity("--max-spacing", optarg,
		    "m");
		if (!(o->max_spacing > 0))
			cli_usage_error("--max-spacing: %s is not "
			    "positive", optarg);
		break;
	case 'T':
		o->given |= B(O_TRAIN);
		o->train = once("--train", o->train, optarg);
		break;
	case 'b':
		o->given |= B(O_BAND);
		if (rail_band_parse(optarg, "Hz", &o->band_lo,
		    &o->band_hi) < 0)
			cli_usage_error("--band: %s", rail_error());
		if (o->band_lo < 0)
			cli_usage_error("--band: LO must not be negative");
		if (o->band_hi > RAIL_PREDICT_MAX_HZ)
			cli_usage_error("--band: %s: predictions go up to "
			    "%g Hz", optarg, RAIL_PREDICT_MAX_HZ);
		if (o->band_hi <= RAIL_PREDICT_MIN_HZ)
			cli_usage_error("--band: %s: predictions start at "
			    "%g Hz", optarg, RAIL_PREDICT_MIN_HZ);
		break;
	case 'c':
		o->vehicle = once("--vehicle", o->vehicle, optarg);
		break;
	case 'e':
		o->given |= B(O_EXCITATION);
		o->excitation = optarg;
		break;
	case 'f':
		o->given |= B(O_FREQ);
		o->freq = optarg;
		break;
	case 'h':
		return 1;
	case 'L':
		o->given |= B(O_SPACING);
		add_spacings(o, optarg);
		break;
	case 'm':
		o->moving_irregularity = 1;
		break;
	case 'o':
		o->given |= B(O_TOLERANCE);
		if (rail_tolerance_parse(optarg, &o->tol) < 0)
			cli_usage_error("--tolerance: %s", rail_error());
		break;
	case 'p':
		o->given |= B(O_POSITIONS);
		o->positions = optarg;
		break;
	case 'S':
		o->sets[o->nsets++] = optarg;
		break;
	case 't':
		o->track = once("--track", o->track, optarg);
		break;
	case 'v':
		o->speed = cli_speed("--speed", optarg);
		if (o->speed < 0)
			cli_usage_error("--speed: must not be negative");
		break;
	case 'V':
		cli_version();
	case 'w':
		o->given |= B(O_WHEELS);
		o->wheels = optarg;
		break;
	case 'x':
		o->given |= B(O_XI);
		o->xi = optarg;
		break;
	default:
		cli_bad_option(argv, ch);
	}
	return 0;
}

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "all-spacings", no_argument, NULL, 'A' },
		{ "band", required_argument, NULL, 'b' },
		{ "excitation", required_argument, NULL, 'e' },
		{ "freq", required_argument, NULL, 'f' },
		{ "help", no_argument, NULL, 'h' },
		{ "max-spacing", required_argument, NULL, 'M' },
		{ "min-eta", required_argument, NULL, 'E' },
		{ "moving-irregularity", no_argument, NULL, 'm' },
		{ "positions", required_argument, NULL, 'p' },
		{ "set", required_argument, NULL, 'S' },
		{ "spacing", required_argument, NULL, 'L' },
		{ "speed", required_argument, NULL, 'v' },
		{ "tolerance", required_argument, NULL, 'o' },
		{ "track", required_argument, NULL, 't' },
		{ "train", required_argument, NULL, 'T' },
		{ "vehicle", required_argument, NULL, 'c' },
		{ "version", no_argument, NULL, 'V' },
		{ "wheels", required_argument, NULL, 'w' },
		{ "xi", required_argument, NULL, 'x' },
		{ NULL, 0, NULL, 0 }
	};
	struct opts o;
	rail_params p;
	size_t i;
	int ch;

	cli_init("railmodel");
	memset(&o, 0, sizeof o);
	o.speed = 40;
	o.band_lo = 400;
	o.band_hi = 1000;
	o.min_eta = 0.5;
	o.max_spacing = 20;
	if ((o.sets = rail_calloc((size_t)argc, sizeof *o.sets)) == NULL)
		cli_out_of_memory();
	opterr = 0;
	while ((ch = getopt_long(argc, argv, ":hV", longopts, NULL)) != -1)
		if (set_option(&o, ch, argv)) {
			usage(stdout);
			free(o.sets);
			return cli_finish(CLI_EXIT_OK);
		}
	argc -= optind;
	argv += optind;
	if (argc != 1)
		cli_usage_error(argc ? "one subcommand only" :
		    "missing subcommand (receptance, poles, eta, forces or "
		    "predict)");
	for (i = 0; i < sizeof cmdnames / sizeof cmdnames[0]; i++)
		if (strcmp(argv[0], cmdnames[i]) == 0)
			break;
	if (i == sizeof cmdnames / sizeof cmdnames[0])
		cli_usage_error("unknown subcommand '%s'", argv[0]);
	o.cmd = (enum cmd)i;
	for (i = 0; i < O_COUNT; i++)
		if ((o.given & B(i)) && !(takes[o.cmd] & B(i)))
			cli_usage_error("%s: not an option of %s", optnames[i],
			    cmdnames[o.cmd]);
	load_params(&o, &p);
	switch (o.cmd) {
	case RECEPTANCE:
		do_receptance(&o, &p);
		break;
	case POLES:
		do_poles(&o, &p);
		break;
	case ETA:
		do_eta(&o, &p);
		break;
	case FORCES:
		do_forces(&o, &p);
		break;
	case PREDICT:
		do_predict(&o, &p);
		break;
	}
	free(o.sets);
	free(o.spacing);
	return cli_finish(CLI_EXIT_OK);
}
