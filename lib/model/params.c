/*
 * Model parameters: the data files of data/ (railmodel(1), FILES), overrides
 * "NAME=VALUE" with the names of railmodel(1), and axle layouts of trains.
 *
 * A parameter file is a list of "NAME = VALUE [UNIT]" lines; "#" starts a
 * comment, blank lines are ignored.  VALUE may carry any unit of the right
 * dimension (lib/core/quantity.h), and a quotient "40MN/m / 0.6m" divides by a
 * length (a fastener stiffness over its spacing).  Setting fra_class looks
 * the class constants up in the fra file (keys fra_Av_N and fra_Oc_N); a
 * file's own fra_Av and fra_Oc hold over its class, line order aside.
 * Layout keys (train, wheels) may appear in any parameter file.
 */
#include "model.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "quantity.h"
#include "rail_config.h"

enum check { POS, NONNEG, ANY };

static const struct pdef {
	const char *name;
	size_t off;
	const char *unit;
	enum check check;
} pdefs[] = {
	{ "EI", offsetof(rail_params, EI), "N m2", POS },
	{ "GA", offsetof(rail_params, GA), "N", POS },
	{ "kappa", offsetof(rail_params, kappa), "1", POS },
	{ "rhoA", offsetof(rail_params, rhoA), "kg/m", POS },
	{ "rhoI", offsetof(rail_params, rhoI), "kg m", NONNEG },
	{ "s", offsetof(rail_params, s), "N/m2", POS },
	{ "eta_s", offsetof(rail_params, eta_s), "1", NONNEG },
	{ "eta_rail", offsetof(rail_params, eta_rail), "1", NONNEG },
	{ "d", offsetof(rail_params, d), "m", POS },
	{ "mb", offsetof(rail_params, mb), "kg", POS },
	{ "Jb", offsetof(rail_params, Jb), "kg m2", POS },
	{ "mt", offsetof(rail_params, mt), "kg", POS },
	{ "Jt", offsetof(rail_params, Jt), "kg m2", POS },
	{ "mw", offsetof(rail_params, mw), "kg", POS },
	{ "a", offsetof(rail_params, a), "m", POS },
	{ "b", offsetof(rail_params, b), "m", POS },
	{ "k1", offsetof(rail_params, k1), "N/m", POS },
	{ "c1", offsetof(rail_params, c1), "N s/m", NONNEG },
	{ "k2", offsetof(rail_params, k2), "N/m", POS },
	{ "c2", offsetof(rail_params, c2), "N s/m", NONNEG },
	{ "kc", offsetof(rail_params, kc), "N/m", POS },
	{ "fra_k", offsetof(rail_params, fra_k), "1", POS },
	{ "fra_Av", offsetof(rail_params, fra_Av), "m", POS },
	{ "fra_Oc", offsetof(rail_params, fra_Oc), "rad/m", POS },
};
#define NPDEF (sizeof pdefs / sizeof pdefs[0])

static double *
field(rail_params *p, const struct pdef *d)
{
	return (double *)(void *)((char *)p + d->off);
}

static const struct pdef *
find_pdef(const char *name)
{
	size_t i;

	for (i = 0; i < NPDEF; i++)
		if (strcmp(pdefs[i].name, name) == 0)
			return &pdefs[i];
	return NULL;
}

static int
is_file(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* name or name.params in the folder dir (len bytes of it) into buf. */
static int
in_folder(const char *dir, size_t len, const char *name, char *buf,
    size_t size)
{
	int k;

	for (k = 0; k < 2; k++) {
		if (len == 0 || snprintf(buf, size, "%.*s/%s%s", (int)len, dir,
		    name, k ? ".params" : "") >= (int)size)
			continue;
		if (is_file(buf))
			return 1;
	}
	return 0;
}

int
rail_data_path(const char *name, char *buf, size_t size)
{
	const char *env, *dir;

	if (name == NULL || *name == '\0')
		return rail_fail("empty data file name");
	/* A path (or an existing file in the working folder) is taken as is;
	 * it may be a device or a pipe (/dev/stdin), not a folder. */
	if (strchr(name, '/') != NULL || is_file(name)) {
		struct stat st;

		if (snprintf(buf, size, "%s", name) >= (int)size)
			return rail_fail("%s: path too long", name);
		if (stat(buf, &st) < 0)
			return rail_fail("%s: %s", name, strerror(errno));
		if (S_ISDIR(st.st_mode))
			return rail_fail("%s: is a folder, not a parameter file",
			    name);
		return 0;
	}
	/* $RAILTOOLS_DATA, a list of folders separated by ':' as PATH is,
	 * then the installed folder.  The library knows no other: a tool run
	 * from its build folder appends the source tree's data/ to the list
	 * (tools/cli.c). */
	if ((env = getenv("RAILTOOLS_DATA")) != NULL) {
		for (dir = env; ; dir += strcspn(dir, ":") + 1) {
			if (in_folder(dir, strcspn(dir, ":"), name, buf, size))
				return 0;
			if (dir[strcspn(dir, ":")] == '\0')
				break;
		}
	}
	if (in_folder(RAIL_DATADIR, strlen(RAIL_DATADIR), name, buf, size))
		return 0;
	return rail_fail("%s: no such parameter file or preset (looked in "
	    "$RAILTOOLS_DATA and %s)", name, RAIL_DATADIR);
}

/* Trim leading and trailing blanks in place. */
static char *
trim(char *s)
{
	char *e;

	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = '\0';
	return s;
}

/*
 * A quantity, or a quotient "Q / D" of a quantity by a length (the split is
 * at a "/" followed by a number): "40MN/m/0.6m" is 40 MN/m over 0.6 m.
 */
static int
parse_value(const char *s, const char *unit, double *v)
{
	const char *q;
	char num[256], numunit[64];
	double x, d;

	const char *slash = NULL;

	for (q = s; *q; q++) {
		const char *r = q + 1;

		while (*r == ' ')
			r++;
		if (*q == '/' && q > s && (isdigit((unsigned char)*r) ||
		    *r == '.'))
			slash = q;
	}
	if (slash == NULL)
		return rail_quantity_parse(s, unit, v);
	if ((size_t)(slash - s) >= sizeof num)
		return rail_fail("'%s': too long", s);
	memcpy(num, s, (size_t)(slash - s));
	num[slash - s] = '\0';
	q = slash + 1;
	snprintf(numunit, sizeof numunit, "%s m", unit);
	if (rail_quantity_parse(trim(num), numunit, &x) < 0 ||
	    rail_quantity_parse(q, "m", &d) < 0)
		return -1;
	if (!(d > 0))
		return rail_fail("'%s': the divisor must be a positive length", s);
	*v = x / d;
	return 0;
}

/*
 * The next "NAME = VALUE" line of a parameter, class-table or layout file,
 * comments and blank lines skipped: 1 with name and val pointing into line,
 * 0 at the end, or -1 with "PATH: line N: ..." for a line that is too long
 * (it would be split silently), has no '=', or has no value.
 */
static int
next_assignment(FILE *f, const char *path, int *lineno, char *line,
    size_t size, char **name, char **val)
{
	char *h, *eq;

	while (fgets(line, (int)size, f) != NULL) {
		(*lineno)++;
		if (strchr(line, '\n') == NULL && !feof(f))
			return rail_fail("%s: line %d: line too long", path,
			    *lineno);
		if ((h = strchr(line, '#')) != NULL)
			*h = '\0';
		if (*trim(line) == '\0')
			continue;
		if ((eq = strchr(line, '=')) == NULL)
			return rail_fail("%s: line %d: expected NAME = VALUE",
			    path, *lineno);
		*eq = '\0';
		*name = trim(line);
		*val = trim(eq + 1);
		if (**val == '\0')
			return rail_fail("%s: line %d: %s: empty value", path,
			    *lineno, *name);
		return 1;
	}
	if (ferror(f))
		return rail_fail("%s: read error", path);
	return 0;
}

/* Look the constants of FRA class cls up in the fra file. */
static int
fra_lookup(int cls, double *av, double *oc)
{
	char path[4096], line[1024], kav[32], koc[32], *name, *val;
	FILE *f;
	int lineno = 0, have = 0, rc;

	if (rail_data_path("fra", path, sizeof path) < 0)
		return -1;
	if ((f = fopen(path, "r")) == NULL)
		return rail_fail("%s: %s", path, strerror(errno));
	snprintf(kav, sizeof kav, "fra_Av_%d", cls);
	snprintf(koc, sizeof koc, "fra_Oc_%d", cls);
	while ((rc = next_assignment(f, path, &lineno, line, sizeof line,
	    &name, &val)) > 0) {
		if (strcmp(name, kav) == 0) {
			if (parse_value(val, "m", av) < 0)
				goto bad;
			have |= 1;
		} else if (strcmp(name, koc) == 0) {
			if (parse_value(val, "rad/m", oc) < 0)
				goto bad;
			have |= 2;
		}
	}
	fclose(f);
	if (rc < 0)
		return -1;
	if (have != 3)
		return rail_fail("%s: no constants for FRA class %d", path, cls);
	return 0;
bad:
	fclose(f);
	return rail_fail("%s: line %d: %s", path, lineno, rail_error());
}

/* Names that belong to the layout or the class table, not to rail_params. */
static int
is_aux_name(const char *name)
{
	if (strcmp(name, "train") == 0 || strcmp(name, "wheels") == 0)
		return 1;
	if ((strncmp(name, "fra_Av_", 7) == 0 || strncmp(name, "fra_Oc_", 7) == 0)
	    && name[7] >= '1' && name[7] <= '6' && name[8] == '\0')
		return 1;
	return 0;
}

static int
set_one(rail_params *p, const char *name, const char *val)
{
	const struct pdef *d;
	double v;

	if (strcmp(name, "fra_class") == 0) {
		char *end;
		long c;

		errno = 0;
		c = strtol(val, &end, 10);
		if (end == val || *trim(end) != '\0' || errno)
			return rail_fail("fra_class: '%s' is not a whole number",
			    val);
		if (c < 1 || c > 6)
			return rail_fail("fra_class: %ld is outside 1 to 6", c);
		if (fra_lookup((int)c, &p->fra_Av, &p->fra_Oc) < 0)
			return -1;
		p->fra_class = (int)c;
		return 0;
	}
	if ((d = find_pdef(name)) == NULL)
		return rail_fail("unknown parameter '%s'", name);
	if (parse_value(val, d->unit, &v) < 0) {
		rail_error_prefix(name);
		return -1;
	}
	if (d->check == POS && !(v > 0))
		return rail_fail("%s: %g must be positive", name, v);
	if (d->check == NONNEG && !(v >= 0))
		return rail_fail("%s: %g must not be negative", name, v);
	*field(p, d) = v;
	return 0;
}

int
rail_params_set(rail_params *p, const char *assignment)
{
	char buf[1024], *eq, *name, *val;

	if (snprintf(buf, sizeof buf, "%s", assignment) >= (int)sizeof buf)
		return rail_fail("'%.40s...': too long", assignment);
	if ((eq = strchr(buf, '=')) == NULL)
		return rail_fail("'%s': expected NAME=VALUE", assignment);
	*eq = '\0';
	name = trim(buf);
	val = trim(eq + 1);
	if (*val == '\0')
		return rail_fail("%s: empty value", name);
	return set_one(p, name, val);
}

/* Is the assignment a an FRA class? */
static int
is_class_set(const char *a)
{
	size_t n;

	while (*a == ' ' || *a == '\t')
		a++;
	n = strcspn(a, "= \t");
	return n == 9 && strncmp(a, "fra_class", 9) == 0;
}

int
rail_params_set_all(rail_params *p, const char *const *sets, size_t n)
{
	size_t i;
	int pass;

	for (pass = 0; pass < 2; pass++)
		for (i = 0; i < n; i++)
			if (is_class_set(sets[i]) == (pass == 0) &&
			    rail_params_set(p, sets[i]) < 0)
				return -1;
	return 0;
}

int
rail_params_load(rail_params *p, const char *path)
{
	char line[4096], *name, *val;
	FILE *f;
	int lineno = 0, nset = 0, rc, have_av = 0, have_oc = 0;
	double av = 0, oc = 0;

	if ((f = fopen(path, "r")) == NULL)
		return rail_fail("%s: %s", path, strerror(errno));
	while ((rc = next_assignment(f, path, &lineno, line, sizeof line,
	    &name, &val)) > 0) {
		if (is_aux_name(name))
			continue;
		nset++;
		if (set_one(p, name, val) < 0) {
			fclose(f);
			return rail_fail("%s: line %d: %s", path, lineno,
			    rail_error());
		}
		if (strcmp(name, "fra_Av") == 0) {
			have_av = 1;
			av = p->fra_Av;
		} else if (strcmp(name, "fra_Oc") == 0) {
			have_oc = 1;
			oc = p->fra_Oc;
		}
	}
	fclose(f);
	if (rc < 0)
		return -1;
	/* fra_class sets fra_Av and fra_Oc; the file's own constants hold
	 * whatever the order of its lines, as with the --set options. */
	if (have_av)
		p->fra_Av = av;
	if (have_oc)
		p->fra_Oc = oc;
	/* A file named to set parameters that sets none (empty, comments
	 * only, /dev/null, a layout alone) is the wrong file: refused rather
	 * than quietly leaving the defaults under its name. */
	if (nset == 0)
		return rail_fail("%s: no parameters in this file", path);
	return 0;
}

static int
load_named(rail_params *p, const char *name)
{
	char path[4096];

	if (rail_data_path(name, path, sizeof path) < 0)
		return -1;
	return rail_params_load(p, path);
}

int
rail_params_default(rail_params *p)
{
	memset(p, 0, sizeof *p);
	if (load_named(p, "track-viaduct") < 0 ||
	    load_named(p, "vehicle-metro") < 0 ||
	    load_named(p, "fra") < 0)
		return -1;
	return rail_params_check(p);
}

int
rail_params_check(const rail_params *p)
{
	size_t i;

	for (i = 0; i < NPDEF; i++) {
		double v = *(const double *)(const void *)
		    ((const char *)p + pdefs[i].off);

		if (!isfinite(v))
			return rail_fail("%s: not a finite number", pdefs[i].name);
		if (pdefs[i].check == POS && !(v > 0))
			return rail_fail("%s: %g must be positive (missing from "
			    "the parameter files?)", pdefs[i].name, v);
		if (pdefs[i].check == NONNEG && !(v >= 0))
			return rail_fail("%s: %g must not be negative",
			    pdefs[i].name, v);
	}
	if (p->fra_class < 1 || p->fra_class > 6)
		return rail_fail("fra_class: %d is outside 1 to 6", p->fra_class);
	if (!(p->a > p->b))
		return rail_fail("a = %g m must exceed b = %g m (the bogies "
		    "would overlap)", p->a, p->b);
	return 0;
}

/*
 * The plausible ranges (SI) of railmodel(1)'s table, with what they are
 * the range of, and the SI-prefixed or other unit a value below (up) or
 * above (down) the range was likely meant in: a stiffness of 40 N/m2 is
 * 40 MN/m2 without its prefix, a bogie distance of 7850 m is 7850 mm.
 */
static const struct plaus {
	const char *name, *of;
	double lo, hi;
	double up;		/* factor of the likely unit (0: none) */
	const char *upunit;
	double down;
	const char *downunit;
} plaus[] = {
	{ "EI", "rail", 1e5, 1e8, 1e6, "MN m2", 0, NULL },
	{ "GA", "rail", 1e7, 1e10, 1e6, "MN", 0, NULL },
	{ "kappa", "rail section", 0.1, 1, 0, NULL, 0, NULL },
	{ "rhoA", "track", 10, 1000, 0, NULL, 0, NULL },
	{ "rhoI", "rail", 0.01, 10, 0, NULL, 0, NULL },
	{ "s", "track", 1e6, 1e9, 1e6, "MN/m2", 0, NULL },
	{ "eta_s", "track", 0, 2, 0, NULL, 0.01, "% (a loss factor is a "
	    "fraction)" },
	{ "eta_rail", "rail", 0, 1, 0, NULL, 0.01, "% (a loss factor is a "
	    "fraction)" },
	{ "mb", "vehicle", 1e3, 1e5, 1e3, "t", 0, NULL },
	{ "Jb", "vehicle", 1e4, 1e7, 1e3, "t m2", 0, NULL },
	{ "mt", "vehicle", 100, 2e4, 1e3, "t", 0, NULL },
	{ "Jt", "vehicle", 100, 1e5, 1e3, "t m2", 0, NULL },
	{ "mw", "vehicle", 100, 5000, 1e3, "t", 0, NULL },
	{ "a", "vehicle", 1, 20, 0, NULL, 1e-3, "mm" },
	{ "b", "vehicle", 0.5, 5, 0, NULL, 1e-3, "mm" },
	{ "k1", "vehicle", 1e4, 1e8, 1e3, "kN/m", 0, NULL },
	{ "c1", "vehicle", 0, 1e6, 0, NULL, 0, NULL },
	{ "k2", "vehicle", 1e4, 1e8, 1e3, "kN/m", 0, NULL },
	{ "c2", "vehicle", 0, 1e6, 0, NULL, 0, NULL },
	{ "kc", "wheel-rail contact", 1e7, 1e11, 1e9, "GN/m", 0, NULL },
	{ "fra_k", "track", 0.1, 10, 0, NULL, 0, NULL },
	{ "fra_Av", "track", 1e-8, 1e-3, 0, NULL, 1e-6, "um" },
	{ "fra_Oc", "track", 0.1, 2, 0, NULL, 0, NULL },
};

int
rail_params_implausible(const rail_params *p, size_t *pos, char *msg,
    size_t size)
{
	const struct plaus *q;
	const struct pdef *d;
	const char *sp, *u;
	double v, e;

	for (; *pos < sizeof plaus / sizeof plaus[0]; (*pos)++) {
		q = &plaus[*pos];
		if ((d = find_pdef(q->name)) == NULL)
			continue;
		v = *(const double *)(const void *)((const char *)p + d->off);
		if (v >= q->lo && v <= q->hi)
			continue;
		u = strcmp(d->unit, "1") != 0 ? d->unit : "";
		sp = *u != '\0' ? " " : "";
		if (v < q->lo && q->up > 0 && v > 0 && v * q->up >= q->lo &&
		    v * q->up <= q->hi) {
			e = log10(q->up);
			snprintf(msg, size, "%s = %g%s%s is 10^%.0f below any %s: "
			    "did you mean %g%s?", q->name, v, sp, u, e, q->of,
			    v, q->upunit);
		} else if (v > q->hi && q->down > 0 && v * q->down >= q->lo &&
		    v * q->down <= q->hi) {
			snprintf(msg, size, "%s = %g%s%s is above any %s: did you "
			    "mean %g%s?", q->name, v, sp, u, q->of, v,
			    q->downunit);
		} else
			snprintf(msg, size, "%s = %g%s%s is outside the range of "
			    "real %ss (%g to %g%s%s)", q->name, v, sp, u, q->of,
			    q->lo, q->hi, sp, u);
		(*pos)++;
		return 1;
	}
	return 0;
}

int
rail_params_plausible_range(const char *name, double *lo, double *hi)
{
	size_t i;

	for (i = 0; i < sizeof plaus / sizeof plaus[0]; i++)
		if (strcmp(plaus[i].name, name) == 0) {
			*lo = plaus[i].lo;
			*hi = plaus[i].hi;
			return 0;
		}
	return -1;
}

int
rail_params_build(rail_params *p, const char *track, const char *vehicle,
    const char *const *sets, size_t n, rail_params_fault *fault)
{
	rail_params files;

	*fault = RAIL_PARAMS_BAD_DATA;
	if (rail_params_default(p) < 0 ||
	    (track != NULL && load_named(p, track) < 0) ||
	    (vehicle != NULL && load_named(p, vehicle) < 0))
		return -1;
	files = *p;
	*fault = RAIL_PARAMS_BAD_SET;
	if (rail_params_set_all(p, sets, n) < 0)
		return -1;
	if (rail_params_check(p) < 0) {
		/* Files that are wrong together (a <= b) and that the
		 * assignments do not mend are the data's fault; what the
		 * assignments made wrong is theirs. */
		if (n == 0 || rail_params_check(&files) < 0) {
			*fault = RAIL_PARAMS_BAD_DATA;
			rail_error_prefix("parameters");
		} else
			rail_params_check(p);
		return -1;
	}
	*fault = RAIL_PARAMS_OK;
	return 0;
}

/* Layouts: "wheels = x1, x2, ..." (m, leading wheel first) in a train file,
 * or the four wheels of a vehicle file's a and b. */
int
rail_layout_load(rail_layout *l, const char *file_or_preset)
{
	char path[4096], line[8192], *wheels = NULL, *train = NULL, *name, *val;
	rail_params p;
	FILE *f;
	int lineno = 0, wline = 0, rc;
	double *x = NULL;
	size_t n = 0, i;

	memset(l, 0, sizeof *l);
	if (rail_data_path(file_or_preset, path, sizeof path) < 0)
		return -1;
	if ((f = fopen(path, "r")) == NULL)
		return rail_fail("%s: %s", path, strerror(errno));
	while ((rc = next_assignment(f, path, &lineno, line, sizeof line,
	    &name, &val)) > 0) {
		if (strcmp(name, "wheels") == 0) {
			free(wheels);
			wheels = rail_strdup(val);
			wline = lineno;
		} else if (strcmp(name, "train") == 0) {
			free(train);
			train = rail_strdup(val);
		}
	}
	fclose(f);
	if (rc < 0) {
		free(wheels);
		free(train);
		return -1;
	}
	if (wheels != NULL) {
		if (rail_list_parse(wheels, "m", &x, &n) < 0) {
			free(wheels);
			free(train);
			return rail_fail("%s: line %d: wheels: %s", path, wline,
			    rail_error());
		}
		free(wheels);
		for (i = 1; i < n; i++)
			if (!(x[i] < x[i - 1])) {
				free(x);
				free(train);
				return rail_fail("%s: line %d: wheels: positions "
				    "must decrease from the leading wheel", path,
				    wline);
			}
	} else {
		/* A vehicle file: its four wheels, leading first. */
		memset(&p, 0, sizeof p);
		if (rail_params_load(&p, path) < 0) {
			free(train);
			return -1;
		}
		if (!(p.a > p.b && p.b > 0)) {
			free(train);
			return rail_fail("%s: neither wheels nor a > b > 0 given",
			    path);
		}
		if ((x = rail_calloc(4, sizeof *x)) == NULL) {
			free(train);
			return -1;
		}
		rail_vehicle_wheels(&p, x);
		n = 4;
	}
	if (train == NULL) {
		const char *base = strrchr(path, '/');
		char *dot;

		train = rail_strdup(base ? base + 1 : path);
		if (train && (dot = strrchr(train, '.')) != NULL &&
		    strcmp(dot, ".params") == 0)
			*dot = '\0';
	}
	if (train == NULL) {
		free(x);
		return -1;
	}
	l->name = train;
	l->x = x;
	l->n = n;
	return 0;
}

void
rail_layout_free(rail_layout *l)
{
	if (l == NULL)
		return;
	free(l->name);
	free(l->x);
	l->name = NULL;
	l->x = NULL;
	l->n = 0;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Sort, round to the micrometre (positions like 21.75 - 18.2 carry
 * representation noise), and merge spacings within 1 mm of the first of
 * their group. */
static size_t
merge_spacings(double *d, size_t m)
{
	size_t i, j, k;

	for (i = 0; i < m; i++)
		d[i] = round(d[i] * 1e6) / 1e6;
	qsort(d, m, sizeof *d, cmp_double);
	for (i = 0, k = 0; i < m; ) {
		double first = d[i];

		j = i;
		while (j < m && d[j] - first <= 1e-3)
			j++;
		d[k++] = first;
		i = j;
	}
	return k;
}

int
rail_layout_spacings(const rail_layout *l, double max_m, double **sp,
    size_t *n)
{
	double *d;
	size_t i, j, m = 0;

	*sp = NULL;
	*n = 0;
	if (l->n < 2)
		return rail_fail("%s: fewer than two wheels", l->name);
	if ((d = rail_calloc(l->n * (l->n - 1) / 2, sizeof *d)) == NULL)
		return -1;
	for (i = 0; i < l->n; i++)
		for (j = i + 1; j < l->n; j++) {
			double s = fabs(l->x[i] - l->x[j]);

			if (s > 0 && s <= max_m)
				d[m++] = s;
		}
	*sp = d;
	*n = merge_spacings(d, m);
	return 0;
}

int
rail_layout_adjacent_spacings(const rail_layout *l, double max_m,
    double **sp, size_t *n)
{
	double *x, *d;
	size_t i, m = 0;

	*sp = NULL;
	*n = 0;
	if (l->n < 2)
		return rail_fail("%s: fewer than two wheels", l->name);
	x = rail_calloc(l->n, sizeof *x);
	d = rail_calloc(l->n - 1, sizeof *d);
	if (x == NULL || d == NULL) {
		free(x);
		free(d);
		return -1;
	}
	memcpy(x, l->x, l->n * sizeof *x);
	qsort(x, l->n, sizeof *x, cmp_double);
	for (i = 1; i < l->n; i++) {
		double s = x[i] - x[i - 1];

		if (s > 0 && s <= max_m)
			d[m++] = s;
	}
	free(x);
	*sp = d;
	*n = merge_spacings(d, m);
	return 0;
}

double *
rail_params_field(rail_params *p, const char *name)
{
	const struct pdef *d = find_pdef(name);

	return d != NULL ? field(p, d) : NULL;
}

size_t
rail_params_count(void)
{
	return NPDEF + 1;
}

/* Parameter i (0 .. count-1): its name, SI unit (UDUNITS) and value;
 * fra_class comes last. */
const char *
rail_params_entry(const rail_params *p, size_t i, const char **unit,
    double *value)
{
	static const char *udunits[NPDEF] = {
		"N m2", "N", "1", "kg m-1", "kg m", "N m-2", "1", "1", "m",
		"kg", "kg m2", "kg", "kg m2", "kg", "m", "m", "N m-1",
		"N s m-1", "N m-1", "N s m-1", "N m-1", "1", "m", "rad m-1",
	};

	if (i < NPDEF) {
		*unit = udunits[i];
		*value = *(const double *)(const void *)
		    ((const char *)p + pdefs[i].off);
		return pdefs[i].name;
	}
	if (i == NPDEF) {
		*unit = "1";
		*value = p->fra_class;
		return "fra_class";
	}
	return NULL;
}
