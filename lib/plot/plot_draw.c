/*
 * What every panel of railplot's pictures draws with: the colour map, the
 * plot box and its margins, curves with gaps, titles shortened to fit,
 * a record's title, a number from a block's metadata, and the picture's
 * text for SVG's <desc>.
 */
#include "plot_private.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "utf8.h"

void
rail_plot_desc_add(struct desc *d, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (d->failed)
		return;
	if (d->s == NULL) {
		if ((d->s = rail_malloc(256)) == NULL) {
			d->failed = 1;
			return;
		}
		d->cap = 256;
	}
	for (;;) {
		va_start(ap, fmt);
		n = vsnprintf(d->s + d->len, d->cap - d->len, fmt, ap);
		va_end(ap);
		if (n < 0)
			return;
		if (d->len + (size_t)n < d->cap)
			break;
		/* The capacity changes with the buffer only. */
		size_t cap = 2 * (d->len + (size_t)n) + 1;
		char *p = rail_realloc(d->s, cap);
		if (p == NULL) {
			d->failed = 1;
			return;
		}
		d->s = p;
		d->cap = cap;
	}
	d->len += (size_t)n;
}

fig_rgb
rail_plot_rgb(int c)
{
	static const fig_rgb curve[NCURVE] = {
		FIG_RGB(31, 119, 180), FIG_RGB(255, 127, 14),
		FIG_RGB(44, 160, 44), FIG_RGB(148, 103, 189),
		FIG_RGB(140, 86, 75), FIG_RGB(23, 190, 207),
		FIG_RGB(127, 127, 127), FIG_RGB(188, 189, 34)
	};

	if (c >= COL_CURVE0 && c < COL_CURVE0 + NCURVE)
		return curve[c - COL_CURVE0];
	switch (c) {
	case COL_BG:	return FIG_RGB(255, 255, 255);
	case COL_BAND:	return FIG_RGB(255, 244, 204);
	case COL_CONF:	return FIG_RGB(200, 214, 235);
	case COL_PEAK:	return FIG_PEAK_RGB;
	case COL_PRED:	return FIG_RGB(90, 90, 90);
	case COL_GRID:	return FIG_RGB(225, 225, 225);
	case COL_FAINT:	return FIG_RGB(130, 130, 130);
	case COL_WL:	return FIG_RGB(44, 160, 44); /* as in the HTML */
	/* A fixed-wavelength peak's legend sample, beside its markers'
	 * COL_WL (counted apart, as COL_PEAK_KEY). */
	case COL_WL_KEY: return FIG_RGB(45, 160, 44);
	/* The legend's sample of a peak: nearly the markers' colour, but
	 * not it, so that the markers can still be counted. */
	case COL_PEAK_KEY: return FIG_RGB(205, 0, 102);
	case COL_UNEXP:	return FIG_UNEXP_RGB;
	case COL_UNEXP_KEY: return FIG_RGB(225, 80, 0);
	default:	return FIG_RGB(0, 0, 0);
	}
}

int
rail_plot_curve(struct pctx *c, const double *x, const double *y, size_t n,
    int logx, int logy, int colour, enum fig_dash dash, double width)
{
	double *rx = rail_calloc(n + 1, sizeof *rx);
	double *ry = rail_calloc(n + 1, sizeof *ry);
	size_t k;
	int rc = -1;

	if (rx != NULL && ry != NULL) {
		for (k = 0; k < n; k++) {
			rx[k] = logx && isfinite(x[k]) ? pow(10, x[k]) : x[k];
			ry[k] = logy && isfinite(y[k]) ? pow(10, y[k]) : y[k];
		}
		rc = fig_add_curve(c->m, c->p, rx, ry, n, rail_plot_rgb(colour),
		    dash, NULL);
		if (rc == 0)
			c->p->curve[c->p->ncurve - 1].width = width;
	}
	free(rx);
	free(ry);
	return rc;
}

void
rail_plot_leg_desc(const fig_panel *p, struct desc *d)
{
	size_t i;

	if (p->nlegend == 0)
		return;
	rail_plot_desc_add(d, "legend: ");
	for (i = 0; i < p->nlegend; i++)
		rail_plot_desc_add(d, "%s%s", i > 0 ? ", " : "",
		    p->legend_text[i]);
	if (p->legend_more > 0)
		rail_plot_desc_add(d, ", %s", p->legend_text[p->nlegend]);
	rail_plot_desc_add(d, "; ");
}

size_t
rail_plot_record_title(const struct rec *r, char *buf, size_t size)
{
	const rail_block *b = r->psd;
	const char *src = rail_block_get(b, "source");
	double v;
	size_t len, head;

	snprintf(buf, size, "%s", r->name);
	len = strlen(buf);
	if (src != NULL && strrchr(src, '/') != NULL)
		src = strrchr(src, '/') + 1;
	if (src != NULL)
		len += (size_t)snprintf(buf + len, size > len ? size - len : 0,
		    ", %s", src);
	head = len < size ? len : strlen(buf);
	if (len < size && rail_block_get_double(b, "speed_mps", &v) == 0 &&
	    isfinite(v))
		len += (size_t)snprintf(buf + len, size - len, ", %.4g km/h",
		    v * 3.6);
	rail_error_clear();
	if (len < size && rail_block_get_double(b, "fs_hz", &v) == 0)
		snprintf(buf + len, size - len, ", fs %g Hz", v);
	rail_error_clear();
	return head;
}

/* Set the box of the panel, with room on its right for its legend and
 * extra px. */
void
rail_plot_set_box(struct pctx *c, double extra, double *wpx, double *hpx)
{
	c->p->font = c->chr;
	c->p->right_extra = extra;
	fig_panel_box(c->m, c->index, c->p, fig_legend_width(c->m, c->p) +
	    extra);
	*wpx = c->p->w;
	*hpx = c->p->h;
}

/*
 * A title shortened with "..." to fit w px at font px.  Only its first
 * head bytes (a record's name and file) are shortened, in their middle,
 * when the rest (its speed and rate) fits beside a few characters of
 * them; else the whole, in its middle, so that its end stays.  t holds
 * 512 bytes.
 */
void
rail_plot_fit_title_keep(char *t, double wpx, double font, size_t head)
{
	size_t m;
	char s[512], h[512], o[512];

	if (fig_text_width(t, font) <= wpx)
		return;
	snprintf(s, sizeof s, "%s", t);
	if (head > strlen(s))
		head = strlen(s);
	if (head < strlen(s) && fig_text_width(s + head, font) + 4 * font <
	    wpx) {
		memcpy(h, s, head);
		h[head] = '\0';
		for (m = rail_utf8_len(h); m-- > 4;) {
			rail_utf8_abbrev(o, sizeof o, h, m, "...");
			snprintf(t, 512, "%s%s", o, s + head);
			if (fig_text_width(t, font) <= wpx)
				return;
		}
	}
	fig_fit_text(t, 512, wpx, font);
}

int
rail_plot_meta_num(const rail_block *b, const char *key, double *v)
{
	const char *s = rail_block_get(b, key);

	return s != NULL && rail_parse_double(s, v) == 0 && isfinite(*v);
}
