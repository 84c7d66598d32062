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

/* Character height of the panels (smaller in grids). */
double rail_plot_base_chr = 1;

static const int curve_rgb[NCURVE][3] = {
	{ 31, 119, 180 }, { 255, 127, 14 }, { 44, 160, 44 }, { 148, 103, 189 },
	{ 140, 86, 75 }, { 23, 190, 207 }, { 127, 127, 127 }, { 188, 189, 34 }
};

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

/* Draw the finite runs of a curve; a point alone, as a dot. */
void
rail_plot_line_runs(const double *x, const double *y, size_t n)
{
	size_t i = 0, j;

	while (i < n) {
		while (i < n && !(isfinite(x[i]) && isfinite(y[i])))
			i++;
		for (j = i; j < n && isfinite(x[j]) && isfinite(y[j]); j++)
			;
		if (j - i >= 2)
			plline((PLINT)(j - i), (PLFLT *)&x[i], (PLFLT *)&y[i]);
		else if (j - i == 1)
			plpoin(1, (PLFLT *)&x[i], (PLFLT *)&y[i], 17);
		i = j;
	}
}

void
rail_plot_set_colours(void)
{
	int i;

	plscmap0n(NCOL);
	plscol0(COL_BG, 255, 255, 255);
	plscol0(COL_FG, 0, 0, 0);
	for (i = 0; i < NCURVE; i++)
		plscol0(COL_CURVE0 + i, curve_rgb[i][0], curve_rgb[i][1],
		    curve_rgb[i][2]);
	plscol0(COL_BAND, 255, 244, 204);
	plscol0(COL_CONF, 200, 214, 235);
	plscol0(COL_PEAK, RAIL_PLOT_PEAK_RGB);
	plscol0(COL_PRED, 90, 90, 90);
	plscol0(COL_GRID, 225, 225, 225);
	plscol0(COL_FAINT, 185, 185, 185);
	plscol0(COL_WL, 44, 160, 44);	/* fixed wavelengths, as in HTML */
	/* The legend's sample of a peak: nearly the markers' colour, but not
	 * it, so that the markers can still be counted. */
	plscol0(COL_PEAK_KEY, 205, 0, 102);
	plscol0(COL_UNEXP, RAIL_PLOT_UNEXP_RGB);
	plscol0(COL_UNEXP_KEY, 225, 80, 0);
	for (i = 0; i < NRAMP; i++)
		plscol0(COL_RAMP0 + i, ramp_rgb[i][0], ramp_rgb[i][1],
		    ramp_rgb[i][2]);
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

/*
 * The length of s along the text, in character heights, glyph by glyph
 * (advance widths of a sans-serif font such as DejaVu Sans, the cairo
 * driver's, in em: narrow punctuation and i, l, f, t about 0.33, m, w,
 * M, W, @, % about 0.9, capitals 0.72, the rest 0.62, East Asian wide
 * characters 1.1 (their boxes when no font has them); an em measured as 1.3 character heights of PLplot).
 */
double
rail_plot_text_w(const char *s)
{
	static const char narrow[] = " .,:;'|!ijlI/()[]ft";
	double em = 0;
	size_t k;

	while (*s != '\0') {
		unsigned long c = rail_utf8_cp(s, &k);
		int cols = rail_cp_columns(c);

		if (cols == 2)
			em += 1.1;
		else if (cols == 0)
			;
		else if (c < 0x80 && strchr(narrow, (int)c) != NULL)
			em += 0.33;
		else if (c < 0x80 && strchr("mwMW@%", (int)c) != NULL)
			em += 0.9;
		else if (c >= 'A' && c <= 'Z')
			em += 0.72;
		else
			em += 0.62;
		s += k;
	}
	return 1.3 * em;
}

/* The narrower of the margins left and right of the last box set (mm):
 * a title centred on the box may reach that far past it either side. */
double rail_plot_box_margin;

/*
 * Set the plot box in the current subpage, with room for the tick labels
 * and axis labels (in character heights) and for a legend of lw mm on the
 * right; the box's size in mm.
 */
void
rail_plot_set_box(double lw, double *wmm, double *hmm)
{
	PLFLT sx0, sx1, sy0, sy1;
	double ht = chr_mm(), w, h, l = 8.5 * ht, r = 2.5 * ht, b = 5.5 * ht,
	    t = 4 * ht;

	plgspa(&sx0, &sx1, &sy0, &sy1);
	w = sx1 - sx0;
	h = sy1 - sy0;
	if (lw > 0)
		r = fmin(lw + 1.5 * ht, 0.4 * w);
	rail_plot_box_margin = fmin(l, r);
	*wmm = fmax(w - l - r, 1);
	*hmm = fmax(h - b - t, 1);
	plsvpa(l, l + *wmm, b, b + *hmm);
}

void
rail_plot_dotted(void)
{
	/* Dots of 0.5 mm every 3 mm (plstyl: micrometres). */
	PLINT mark = 500, space = 2500;

	plstyl(1, &mark, &space);
}

/* The width a title centred on the box of wmm mm may take: to half a
 * character height from the nearer edge of the subpage. */
double
rail_plot_title_room(double wmm)
{
	return wmm + 2 * fmax(rail_plot_box_margin - 0.5 * chr_mm(), 0);
}

/*
 * A title shortened with "..." to fit w mm at the current size (measured
 * by rail_plot_text_w).  Only its first head bytes (a record's name and
 * file) are shortened, in their middle, when the rest (its speed and
 * rate) fits beside a few characters of them; else the whole, in its
 * middle, so that its end stays.  t holds 512 bytes.
 */
void
rail_plot_fit_title_keep(char *t, double wmm, size_t head)
{
	double ht = chr_mm();
	size_t n, m;
	char s[512], h[512], o[512];

	if (rail_plot_text_w(t) * ht <= wmm)
		return;
	snprintf(s, sizeof s, "%s", t);
	if (head > strlen(s))
		head = strlen(s);
	if (head < strlen(s) && (rail_plot_text_w(s + head) + 4) * ht < wmm) {
		memcpy(h, s, head);
		h[head] = '\0';
		for (m = rail_utf8_len(h); m-- > 4;) {
			/* "..." is three characters where the abbreviation
			 * reckons one. */
			rail_utf8_abbrev(o, sizeof o, h, m, "...");
			snprintf(t, 512, "%s%s", o, s + head);
			if (rail_plot_text_w(t) * ht <= wmm)
				return;
		}
	}
	for (n = rail_utf8_len(s); n-- > 8;) {
		rail_utf8_abbrev(t, 512, s, n, "...");
		if (rail_plot_text_w(t) * ht <= wmm)
			return;
	}
}

void
rail_plot_fit_title(char *t, double wmm)
{
	rail_plot_fit_title_keep(t, wmm, strlen(t));
}

int
rail_plot_meta_num(const rail_block *b, const char *key, double *v)
{
	const char *s = rail_block_get(b, key);

	return s != NULL && rail_parse_double(s, v) == 0 && isfinite(*v);
}
