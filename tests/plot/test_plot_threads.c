/*
 * Two threads drawing two different pictures at once give the same bytes
 * as drawing them one after the other (issue 25: no process-wide state in
 * the picture code).  Each picture is built as a figure model, written as
 * SVG and rasterised to PNG by librsvg, in memory; the bytes drawn
 * sequentially are the reference, then both are drawn together, eight
 * rounds, and compared byte for byte.  Then the same through railplot's
 * public API (plot.h: rail_figure_render of two figures into files, a
 * PSD to PNG and an x-y picture to SVG), which on the PLplot engine
 * (one stream, the guard's static jmp_buf and its dup2 of 0-2) could not
 * hold.  Also: the descriptors 0-2 are the same files before and after
 * (nothing moved them).
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "figure.h"
#include "plot.h"
#include "rail.h"
#include "unit.h"

struct out {
	int which;
	char *svg, *png;
	size_t nsvg, npng;
	int rc;
};

static fig_model *
psd_picture(void)
{
	fig_model *m = fig_new(1000, 650);
	fig_panel *p = fig_add_panel(m);
	double f[400], v[400], lo[400], hi[400];
	int k;

	for (k = 0; k < 400; k++) {
		f[k] = 2.5 * (k + 1);
		v[k] = -40 + 30 / (1 + pow((f[k] - 640) / 20, 2)) +
		    3 * sin(k * 0.7);
		lo[k] = v[k] - 2;
		hi[k] = v[k] + 2;
	}
	/* A CJK title: the font lookup runs in both threads. */
	fig_panel_title(m, p, "\xe6\xb5\x8b\xe9\x87\x8f run01/ch1 72.0 km/h");
	fig_axis_set(m, &p->x, "Frequency (Hz)", 0, 1000, 0);
	fig_axis_set(m, &p->y, "PSD (dB re 1 m2 s-4 Hz-1)", -50, 0, 0);
	fig_add_span(m, p, 400, 1000, 0, FIG_RGB(255, 244, 204), "band");
	fig_add_band(m, p, f, lo, hi, 400, FIG_RGB(197, 214, 238), "95 %");
	fig_add_curve(m, p, f, v, 400, FIG_RGB(31, 119, 180), FIG_SOLID, "PSD");
	fig_add_marker(m, p, 640, -10, FIG_TRI_DOWN, FIG_PEAK_RGB, "640 Hz",
	    "peak");
	fig_add_line(m, p, 655, NAN, 655, NAN, FIG_RGB(90, 90, 90), FIG_DASHED,
	    "predicted");
	fig_add_label(m, p, 655, -45, "n=3 2.50 m", FIG_RGB(90, 90, 90));
	fig_last_label(p)->rot = 90;
	fig_desc_add(m, "title: psd; ");
	return m;
}

static fig_model *
scatter_picture(void)
{
	fig_model *m = fig_new(800, 500);
	fig_panel *p = fig_add_panel(m);
	int k;

	fig_panel_title(m, p, "Peak frequency against speed");
	fig_axis_set(m, &p->x, "Speed (km/h)", 40, 100, 0);
	fig_axis_set(m, &p->y, "Frequency (Hz)", 380, 1000, 0);
	for (k = 0; k < 30; k++)
		fig_add_marker(m, p, 45 + 2 * k, 400 + 19 * k, k % 2 ?
		    FIG_CIRCLE : FIG_DIAMOND, k % 2 ? FIG_PEAK_RGB :
		    FIG_UNEXP_RGB, NULL, k % 2 ? "explained" : "unexplained");
	fig_add_line(m, p, 40, 650, 100, 650, FIG_RGB(90, 90, 90), FIG_DASHED,
	    "predicted");
	fig_add_label(m, p, 95, 650, "n=3 2.50 m", FIG_RGB(90, 90, 90));
	return m;
}

static void *
draw(void *arg)
{
	struct out *o = arg;
	fig_model *m = o->which ? scatter_picture() : psd_picture();
	FILE *f;

	o->rc = -1;
	if (m == NULL || fig_layout(m) < 0 ||
	    (o->svg = fig_svg_string(m, &o->nsvg)) == NULL ||
	    (f = open_memstream(&o->png, &o->npng)) == NULL) {
		fig_free(m);
		return NULL;
	}
	o->rc = fig_raster(o->svg, o->nsvg, FIG_PNG, m->width, m->height, f);
	if (fclose(f) != 0)
		o->rc = -1;
	fig_free(m);
	return NULL;
}

/* --- through rail_figure_render ------------------------------------- */

static rail_figure *
figure_of(int which)
{
	rail_figure *f = rail_figure_new();
	rail_block *b = rail_block_new(which ? "t" : "psd", "run01/ch1");
	double row[2];
	int k;

	if (f == NULL || b == NULL)
		return NULL;
	rail_block_add_column(b, which ? "x" : "freq_hz", "Hz");
	rail_block_add_column(b, which ? "y" : "psd", "m2 s-4 Hz-1");
	rail_block_set(b, "speed_mps", "20");
	for (k = 0; k < 500; k++) {
		row[0] = 2.0 * k;
		row[1] = 1e-3 * (1 + 40 / (1 + pow((row[0] - 640) / 10, 2))) *
		    (1 + 0.3 * sin(k * (which ? 0.1 : 0.37)));
		rail_block_append_row(b, row);
	}
	rail_figure_add(f, b);
	return f;
}

struct job {
	int which;
	const char *path;
	int rc;
};

static void *
render(void *arg)
{
	struct job *j = arg;
	rail_figure *f = figure_of(j->which);
	rail_plot_opts o;
	const char *const ycols[] = { "y" };

	rail_plot_opts_init(&o);
	if (j->which) {
		o.xcol = "x";
		o.ycols = ycols;
		o.nycols = 1;
	}
	j->rc = f != NULL ? rail_figure_render(f, j->path, &o) : -1;
	rail_figure_free(f);
	return NULL;
}

static char *
slurp(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	char *buf = NULL;
	long len;

	*n = 0;
	if (f == NULL)
		return NULL;
	if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) > 0 &&
	    fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)len)) != NULL)
		*n = fread(buf, 1, (size_t)len, f);
	fclose(f);
	return buf;
}

static void
through_render(void)
{
	char dir[] = "/tmp/test_plot_threads.XXXXXX", p[4][4200];
	char *ref[2] = { NULL, NULL }, *got;
	size_t nref[2], n;
	struct job j[2];
	pthread_t th[2];
	int i, round, same = 1;

	if (mkdtemp(dir) == NULL) {
		CHECK(0, "a temporary folder");
		return;
	}
	for (i = 0; i < 2; i++) {
		snprintf(p[i], sizeof p[i], "%s/seq%d.%s", dir, i, i ? "svg" :
		    "png");
		snprintf(p[2 + i], sizeof p[2 + i], "%s/par%d.%s", dir, i,
		    i ? "svg" : "png");
		j[i].which = i;
		j[i].path = p[i];
		render(&j[i]);
		ref[i] = slurp(p[i], &nref[i]);
	}
	CHECK(j[0].rc == 0 && j[1].rc == 0 && nref[0] > 1000 && nref[1] > 1000,
	    "rail_figure_render one after the other: a PNG and an SVG");
	for (round = 0; round < 6; round++) {
		for (i = 0; i < 2; i++) {
			j[i].path = p[2 + i];
			pthread_create(&th[i], NULL, render, &j[i]);
		}
		for (i = 0; i < 2; i++)
			pthread_join(th[i], NULL);
		for (i = 0; i < 2; i++) {
			got = slurp(p[2 + i], &n);
			same &= j[i].rc == 0 && got != NULL && ref[i] != NULL &&
			    n == nref[i] && memcmp(got, ref[i], n) == 0;
			free(got);
			remove(p[2 + i]);
		}
	}
	CHECK(same, "rail_figure_render in two threads at once, 6 rounds: the "
	    "same files as one after the other");
	for (i = 0; i < 2; i++) {
		remove(p[i]);
		free(ref[i]);
	}
	rmdir(dir);
}

static void
clear(struct out *o)
{
	free(o->svg);
	free(o->png);
	o->svg = o->png = NULL;
}

/* With a folder argument, the two pictures are left there to look at. */
static void
keep(const char *dir, const struct out *o)
{
	char path[4096];
	FILE *f;

	snprintf(path, sizeof path, "%s/thread%d.png", dir, o->which);
	if ((f = fopen(path, "wb")) != NULL) {
		fwrite(o->png, 1, o->npng, f);
		fclose(f);
	}
	snprintf(path, sizeof path, "%s/thread%d.svg", dir, o->which);
	if ((f = fopen(path, "wb")) != NULL) {
		fwrite(o->svg, 1, o->nsvg, f);
		fclose(f);
	}
}

int
main(int argc, char **argv)
{
	struct out ref[2], par[2];
	struct stat before[3], after[3];
	pthread_t th[2];
	int i, round, same = 1, fd;

	for (fd = 0; fd < 3; fd++)
		fstat(fd, &before[fd]);
	memset(ref, 0, sizeof ref);
	for (i = 0; i < 2; i++) {
		ref[i].which = i;
		draw(&ref[i]);
	}
	CHECK(ref[0].rc == 0 && ref[1].rc == 0 && ref[0].npng > 1000 &&
	    ref[1].npng > 1000, "one after the other: two PNGs (%zu, %zu "
	    "bytes)", ref[0].npng, ref[1].npng);
	if (argc > 1 && ref[0].rc == 0 && ref[1].rc == 0) {
		keep(argv[1], &ref[0]);
		keep(argv[1], &ref[1]);
	}
	CHECK(ref[0].nsvg != ref[1].nsvg || memcmp(ref[0].svg, ref[1].svg,
	    ref[0].nsvg) != 0, "two different pictures");
	for (round = 0; round < 8; round++) {
		memset(par, 0, sizeof par);
		for (i = 0; i < 2; i++) {
			par[i].which = i;
			pthread_create(&th[i], NULL, draw, &par[i]);
		}
		for (i = 0; i < 2; i++)
			pthread_join(th[i], NULL);
		for (i = 0; i < 2; i++) {
			same &= par[i].rc == 0 && par[i].nsvg == ref[i].nsvg &&
			    memcmp(par[i].svg, ref[i].svg, ref[i].nsvg) == 0 &&
			    par[i].npng == ref[i].npng &&
			    memcmp(par[i].png, ref[i].png, ref[i].npng) == 0;
			clear(&par[i]);
		}
	}
	CHECK(same, "two threads at once, 8 rounds: the same SVG and PNG bytes "
	    "as one after the other");
	through_render();
	for (fd = 0; fd < 3; fd++)
		fstat(fd, &after[fd]);
	for (fd = 0, same = 1; fd < 3; fd++)
		same &= before[fd].st_ino == after[fd].st_ino &&
		    before[fd].st_dev == after[fd].st_dev;
	CHECK(same, "descriptors 0-2 are the files they were");
	clear(&ref[0]);
	clear(&ref[1]);
	return unit_done();
}
