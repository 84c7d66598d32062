/*
 * rail_plot_model (plot_model.h) is railplot's figure: the SVG of the model
 * it gives is byte for byte the file rail_figure_render writes for the same
 * figure and options (so that the HTML report, drawing that model inline,
 * shows railplot's picture), its panel's ranges are the ones its <desc>
 * states, and a figure with nothing to draw gives NULL with the message
 * railplot prints.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plot_model.h"
#include "unit.h"

static rail_figure *
figure(void)
{
	rail_figure *f = rail_figure_new();
	rail_block *b = rail_block_new("psd", "run01/ch1");
	double row[2];
	int k;

	rail_block_add_column(b, "freq_hz", "Hz");
	rail_block_add_column(b, "psd", "m2 s-4 Hz-1");
	rail_block_set(b, "speed_mps", "20");
	for (k = 0; k <= 400; k++) {
		row[0] = 5.0 * k;
		row[1] = 1e-3 * (1 + 40 / (1 + pow((row[0] - 640) / 10, 2)));
		rail_block_append_row(b, row);
	}
	rail_figure_add(f, b);
	return f;
}

int
main(void)
{
	char path[] = "/tmp/test_plot_model.XXXXXX.svg", *svg, *file;
	rail_figure *f = figure();
	rail_plot_opts o;
	fig_model *m;
	size_t n, got = 0;
	FILE *fp;
	int fd;
	double lo, hi;
	const char *x;

	rail_plot_opts_init(&o);
	o.xlo = 100;
	o.xhi = 1200;
	m = rail_plot_model(f, &o);
	CHECK(m != NULL && m->npanel == 1, "a model of one panel");
	svg = m != NULL ? fig_svg_string(m, &n) : NULL;
	fd = mkstemps(path, 4);
	if (fd >= 0)
		close(fd);
	CHECK(fd >= 0 && rail_figure_render(f, path, &o) == 0, "railplot's file");
	file = calloc(n + 2, 1);
	if ((fp = fopen(path, "rb")) != NULL) {
		got = fread(file, 1, n + 1, fp);
		fclose(fp);
	}
	CHECK(svg != NULL && got == n && memcmp(svg, file, n) == 0,
	    "the model's SVG is railplot's file, byte for byte (%zu bytes)", n);
	x = m != NULL && m->desc != NULL ? strstr(m->desc, "x range: ") : NULL;
	CHECK(x != NULL && sscanf(x, "x range: %lf to %lf Hz", &lo, &hi) == 2 &&
	    lo == 100 && hi == 1200 && m->panel[0]->x.lo == 100 &&
	    m->panel[0]->x.hi == 1200, "--xrange 100:1200: the panel's x axis "
	    "and its <desc> say 100-1200 Hz");
	fig_free(m);
	rail_figure_free(f);
	f = rail_figure_new();
	rail_figure_add(f, rail_block_new("t", "x"));
	m = rail_plot_model(f, &o);
	CHECK(m == NULL && strstr(rail_error(), "no psd table") != NULL,
	    "nothing to draw: NULL, '%s'", rail_error());
	rail_figure_free(f);
	unlink(path);
	free(svg);
	free(file);
	return unit_done();
}
