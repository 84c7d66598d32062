/*
 * Two threads drawing two different pictures at once give the same bytes
 * as drawing them one after the other (issue 25: no process-wide state in
 * the picture code).  Each picture is built as a figure model, written as
 * SVG and rasterised to PNG by librsvg, in memory; the bytes drawn
 * sequentially are the reference, then both are drawn together, eight
 * rounds, and compared byte for byte.  Also: the descriptors 0-2 are the
 * same files before and after (nothing moved them).
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "figure.h"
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
