/*
 * railplot's pictures when memory runs out: each allocation of
 * rail_plot_model and fig_svg_string fails in turn (the allocator wrapped
 * at link time: -Wl,--wrap) for a PSD picture, a scatter, a waterfall (in
 * rectangles and as a PNG) and a grid of two records with peaks.  Each
 * must then give no picture and a message: never a crash (a legend entry
 * whose text could not be copied was kept with a NULL text, and the
 * layout read it), never a picture drawn without what could not be had
 * (a waterfall's pixels all white when the table of its columns could not
 * be had).  Each try runs in a child, so that a crash is counted, not the
 * end of the test; a sanitizer build also sees leaks there.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plot_model.h"
#include "oom.h"
#include "unit.h"

static int kind;	/* the picture drawn (a debugger's condition) */

/* A record's PSD of rows frequencies 5 Hz apart (a resonance at f0 Hz on
 * a flat floor, m s-2) and its peak there, at speed v m/s. */
static void
record(rail_figure *f, const char *name, double f0, double v, int rows)
{
	rail_block *b = rail_block_new("psd", name);
	rail_block *p = rail_block_new("peaks", name);
	char sp[32];
	double row[3];
	int k;

	snprintf(sp, sizeof sp, "%g", v);
	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "psd", "m2 s-4 Hz-1");
	rail_block_set(b, "speed_mps", sp);
	for (k = 0; k < rows; k++) {
		row[0] = 5.0 * k;
		row[1] = 1e-3 * (1 + 40 / (1 + pow((row[0] - f0) / 10, 2)));
		rail_block_append_row(b, row);
	}
	rail_block_add_column(p, "freq_hz", "Hz");
	rail_block_add_column(p, "psd", "m2 s-4 Hz-1");
	rail_block_add_column(p, "level_db", "dB");
	rail_block_set(p, "speed_mps", sp);
	row[0] = f0;
	row[1] = 41e-3;
	row[2] = 16;
	rail_block_append_row(p, row);
	rail_figure_add(f, b);
	rail_figure_add(f, p);
}

static const char *const ycol[] = { "freq_hz" };

static void
mode(rail_plot_opts *o, int k)
{
	rail_plot_opts_init(o);
	if (k == 1) {
		o->xcol = "speed_mps";
		o->ycols = ycol;
		o->nycols = 1;
	}
	o->waterfall = k == 2 || k == 4;
	o->grid = k == 3;
}

/* The picture of mode k with allocation at failing (0: none): 1 drawn,
 * 0 failed with a message, -1 failed without one. */
static int
picture(int k, long at)
{
	rail_figure *f = rail_figure_new();
	rail_plot_opts o;
	fig_model *m;
	char *svg = NULL;
	size_t n;

	/* Mode 4: a waterfall of more cells than SVG rectangles, drawn as
	 * a PNG inside the SVG (fig_image.c). */
	record(f, "run01/ch1", 320, 20, k == 4 ? 12001 : 201);
	record(f, "run02/ch1", 480, 30, k == 4 ? 12001 : 201);
	mode(&o, k);
	kind = k;
	rail_error_clear();
	count = 0;
	fail_at = at;
	armed = 1;
	m = rail_plot_model(f, &o);
	if (m != NULL)
		svg = fig_svg_string(m, &n);
	armed = 0;
	fig_free(m);
	rail_figure_free(f);
	if (svg != NULL) {
		free(svg);
		return 1;
	}
	return *rail_error() != '\0' ? 0 : -1;
}

int
main(void)
{
	static const char *const name[] = { "PSD", "scatter", "waterfall",
	    "grid", "waterfall (a PNG)" };
	long at, n, crash, bad, drawn;
	int k, st, r;
	pid_t pid;

	for (k = 0; k < 5; k++) {
		r = picture(k, 0);
		n = count;
		CHECK(r == 1 && n > 10, "the %s picture is drawn when no "
		    "allocation fails (%ld allocations)", name[k], n);
		crash = bad = drawn = 0;
		for (at = 1; at <= n; at++) {
			fflush(stdout);
			if ((pid = fork()) == 0)
				exit(picture(k, at) + 1);
			if (pid < 0 || waitpid(pid, &st, 0) != pid) {
				crash++;
				continue;
			}
			if (!WIFEXITED(st) || WEXITSTATUS(st) > 2) {
				crash++;
				printf("# %s, allocation %ld: %s %d\n", name[k],
				    at, WIFEXITED(st) ? "exit" : "signal",
				    WIFEXITED(st) ? WEXITSTATUS(st) :
				    WTERMSIG(st));
			} else if (WEXITSTATUS(st) == 0) {
				bad++;
				printf("# %s, allocation %ld: no message\n",
				    name[k], at);
			} else if (WEXITSTATUS(st) == 2) {
				drawn++;
				printf("# %s, allocation %ld: drawn anyway\n",
				    name[k], at);
			}
		}
		CHECK(crash == 0 && bad == 0 && drawn == 0, "%s: each of the %ld "
		    "allocations failing gives no picture and a message (%ld "
		    "crashed, %ld without a message, %ld drawn anyway)",
		    name[k], n, crash, bad, drawn);
	}
	return unit_done();
}
