/*
 * Parameter files, --set assignments and train layouts (lib/model/params.c) on
 * arbitrary text, over the defaults of data/.  A file that loads and
 * passes rail_params_check must give finite parameters, and the model must
 * then give finite poles and receptances or a message (never NaN
 * silently); a layout must have finite, decreasing wheel positions and
 * ascending, distinct spacings.
 */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "model.h"

static void
check_model(const rail_params *p)
{
	static const double freq[] = { 1, 500, 2000 };
	double complex k[4], H[2];
	double xi[2] = { 0, 2.5 }, v;
	const char *unit;
	size_t i, j;

	for (i = 0; i < rail_params_count(); i++) {
		FUZZ_ASSERT(rail_params_entry(p, i, &unit, &v) != NULL &&
		    isfinite(v), "parameter %zu not finite", i);
	}
	for (i = 0; i < sizeof freq / sizeof freq[0]; i++) {
		if (rail_poles(p, freq[i], 20, k) == 0)
			for (j = 0; j < 4; j++)
				FUZZ_ASSERT(isfinite(creal(k[j])) &&
				    isfinite(cimag(k[j])), "pole %zu at %g Hz",
				    j, freq[i]);
		else
			FUZZ_ASSERT(rail_error()[0] != '\0', "poles failed "
			    "silently");
		if (rail_receptance(p, freq[i], 20, xi, 2, H) == 0)
			for (j = 0; j < 2; j++)
				FUZZ_ASSERT(isfinite(creal(H[j])) &&
				    isfinite(cimag(H[j])), "H(%g) at %g Hz: "
				    "%g%+gi", xi[j], freq[i], creal(H[j]),
				    cimag(H[j]));
	}
}

static void
check_layout(const char *path)
{
	rail_layout l;
	double *sp;
	size_t n, i;

	if (rail_layout_load(&l, path) < 0) {
		FUZZ_ASSERT(l.x == NULL && l.name == NULL, "failed layout kept "
		    "memory");
		return;
	}
	FUZZ_ASSERT(l.n >= 1 && l.name != NULL, "empty layout");
	for (i = 0; i < l.n; i++) {
		FUZZ_ASSERT(isfinite(l.x[i]), "wheel %zu", i);
		FUZZ_ASSERT(i == 0 || l.x[i] < l.x[i - 1], "wheel order");
	}
	if (l.n <= 2000 && rail_layout_spacings(&l, 100, &sp, &n) == 0) {
		for (i = 0; i < n; i++) {
			FUZZ_ASSERT(sp[i] > 0 && sp[i] <= 100, "spacing %g",
			    sp[i]);
			FUZZ_ASSERT(i == 0 || sp[i] > sp[i - 1] + 1e-3,
			    "spacings not distinct");
		}
		free(sp);
	}
	rail_layout_free(&l);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static rail_params def;
	static int have_def;
	rail_params p;
	const char *path;
	char *text, *line, *next;

	if (size > 65536)
		return 0;
	if (!have_def) {
		if (rail_params_default(&def) < 0) {
			fprintf(stderr, "defaults: %s\n", rail_error());
			abort();
		}
		have_def = 1;
	}
	path = fuzz_file(data, size);
	p = def;
	if (rail_params_load(&p, path) == 0 && rail_params_check(&p) == 0)
		check_model(&p);
	else
		FUZZ_ASSERT(rail_error()[0] != '\0', "failed silently");
	check_layout(path);
	/* Each line as a --set NAME=VALUE. */
	if ((text = malloc(size + 1)) == NULL)
		abort();
	memcpy(text, data, size);
	text[size] = '\0';
	p = def;
	for (line = text; line != NULL; line = next) {
		if ((next = strchr(line, '\n')) != NULL)
			*next++ = '\0';
		(void)rail_params_set(&p, line);
	}
	if (rail_params_check(&p) == 0)
		check_model(&p);
	free(text);
	return 0;
}
