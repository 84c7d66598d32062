/*
 * A figure into a file: the format by the name's suffix, the model
 * (rail_plot_model) written as SVG, or PNG or PDF by librsvg
 * (fig_raster.c).  Apart from plot.c so that a program that only builds
 * models (railreport) does not link the rasteriser.
 */
#include "plot.h"
#include "plot_model.h"
#include "plot_private.h"

#include <stddef.h>

const char *
rail_plot_device(const char *path)
{
	switch (fig_format_of(path)) {
	case FIG_PNG:	return "png";
	case FIG_SVG:	return "svg";
	case FIG_PDF:	return "pdf";
	default:	return NULL;
	}
}

int
rail_figure_render(rail_figure *fig, const char *path,
    const rail_plot_opts *o)
{
	fig_model *m;
	int rc;

	if (rail_plot_device(path) == NULL)
		return -1;
	if ((m = rail_plot_model(fig, o)) == NULL)
		return -1;
	rc = fig_write_file(m, path);
	fig_free(m);
	return rc;
}
