/*
 * A large waterfall as one picture inside the SVG (fig_svg_private.h):
 * beyond FIG_IMAGE_CELLS cells, one <rect> a cell makes a file of tens of
 * megabytes that takes librsvg half a minute (300 records of 2048 bins:
 * 73 MB, 28 s), so the image is sampled at the plot box's pixels (a
 * pixel's row is the record under its centre, its colour the highest of
 * the cells its width covers, so that a line one bin wide still shows;
 * any axis scale holds) and written as a PNG (zlib's deflate, the format's CRC) in a
 * base64 data: URL of an <image>.  Pure but for zlib; nothing kept.
 */
#include "fig_svg_private.h"
#include "rail.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* The index k of the cell of edges e[0..n] (ascending or descending)
 * holding v, or -1. */
static long
cell_of(const double *e, size_t n, double v)
{
	size_t lo = 0, hi = n;
	int up = e[n] >= e[0];

	if (!(up ? v >= e[0] && v <= e[n] : v <= e[0] && v >= e[n]))
		return -1;
	while (hi - lo > 1) {
		size_t mid = (lo + hi) / 2;

		if (up ? v >= e[mid] : v <= e[mid])
			lo = mid;
		else
			hi = mid;
	}
	return (long)lo;
}

/* World value at px coordinate u of an axis spanning p0..p0+len px. */
static double
world(const fig_axis *a, double u, double p0, double len, int flip)
{
	double t = (u - p0) / len, l0, l1;

	if (flip)
		t = 1 - t;
	if (a->log && a->lo > 0) {
		l0 = log10(a->lo);
		l1 = log10(a->hi);
		return pow(10, l0 + t * (l1 - l0));
	}
	return a->lo + t * (a->hi - a->lo);
}

static void
put32(unsigned char *p, unsigned long v)
{
	p[0] = (unsigned char)(v >> 24);
	p[1] = (unsigned char)(v >> 16);
	p[2] = (unsigned char)(v >> 8);
	p[3] = (unsigned char)v;
}

/* A PNG chunk of type t and n bytes of data d, with its CRC, at out. */
static size_t
chunk(unsigned char *out, const char *t, const unsigned char *d, size_t n)
{
	unsigned long crc;

	put32(out, (unsigned long)n);
	memcpy(out + 4, t, 4);
	if (n > 0)
		memcpy(out + 8, d, n);
	crc = crc32(0, out + 4, (uInt)(n + 4));
	put32(out + 8 + n, crc);
	return n + 12;
}

/* The RGB pixels (w x h, rows with a leading filter byte 0) as a PNG;
 * NULL when out of memory. */
static unsigned char *
png_of(const unsigned char *raw, int w, int h, size_t *len)
{
	uLong rawn = (uLong)h * (uLong)(3 * w + 1), zn = compressBound(rawn);
	unsigned char ihdr[13], *z = rail_malloc(zn), *png;
	static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r',
	    '\n', 0x1a, '\n' };
	size_t n = 0;

	if (z == NULL)
		return NULL;
	if (compress2(z, &zn, raw, rawn, 6) != Z_OK ||
	    (png = rail_malloc(zn + 8 + 3 * 12 + 13)) == NULL) {
		free(z);
		return NULL;
	}
	put32(ihdr, (unsigned long)w);
	put32(ihdr + 4, (unsigned long)h);
	ihdr[8] = 8;		/* bits a channel */
	ihdr[9] = 2;		/* RGB */
	ihdr[10] = ihdr[11] = ihdr[12] = 0;
	memcpy(png, sig, 8);
	n = 8;
	n += chunk(png + n, "IHDR", ihdr, 13);
	n += chunk(png + n, "IDAT", z, zn);
	n += chunk(png + n, "IEND", NULL, 0);
	free(z);
	*len = n;
	return png;
}

static void
base64(FILE *f, const unsigned char *d, size_t n)
{
	static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
	    "0123456789+/";
	size_t i;

	for (i = 0; i + 2 < n; i += 3) {
		unsigned long v = (unsigned long)d[i] << 16 |
		    (unsigned long)d[i + 1] << 8 | d[i + 2];

		fputc(a[v >> 18], f);
		fputc(a[(v >> 12) & 63], f);
		fputc(a[(v >> 6) & 63], f);
		fputc(a[v & 63], f);
	}
	if (i < n) {
		unsigned long v = (unsigned long)d[i] << 16 |
		    (i + 1 < n ? (unsigned long)d[i + 1] << 8 : 0);

		fputc(a[v >> 18], f);
		fputc(a[(v >> 12) & 63], f);
		fputc(i + 1 < n ? a[(v >> 6) & 63] : '=', f);
		fputc('=', f);
	}
}

/* The cells under pixel column i of w: from c0 to c1 (-1: none). */
static void
columns(const fig_panel *p, int i, int w, long *c0, long *c1)
{
	const fig_image *im = p->image;
	long a = cell_of(im->xe, im->nx, world(&p->x, p->left + i * p->w / w,
	    p->left, p->w, 0));
	long b = cell_of(im->xe, im->nx, world(&p->x, p->left + (i + 1) *
	    p->w / w, p->left, p->w, 0));
	long m = cell_of(im->xe, im->nx, world(&p->x, p->left + (i + 0.5) *
	    p->w / w, p->left, p->w, 0));

	if (a < 0)
		a = m;
	if (b < 0)
		b = m;
	*c0 = a < b ? a : b;
	*c1 = a < b ? b : a;
	if (*c0 < 0)
		*c0 = *c1 = m;
}

/* The highest finite value of row r over cells c0..c1, or NAN. */
static double
row_max(const fig_image *im, long r, long c0, long c1)
{
	double v = NAN, x;
	long c;

	for (c = c0; r >= 0 && c >= 0 && c <= c1; c++)
		if (isfinite(x = im->v[(size_t)r * im->nx + (size_t)c]) &&
		    !(x <= v))
			v = x;
	return v;
}

/* The pixels of the box (white where there is no cell); -1 (out of
 * memory) with a message. */
static int
sample(const fig_panel *p, int w, int h, unsigned char *raw)
{
	const fig_image *im = p->image;
	long *col = rail_calloc(2 * (size_t)w, sizeof *col);
	int i, j;

	/* Without the columns' cells every pixel would be white. */
	if (col == NULL)
		return -1;
	for (i = 0; i < w; i++)
		columns(p, i, w, &col[2 * i], &col[2 * i + 1]);
	for (j = 0; j < h; j++) {
		unsigned char *row = raw + (size_t)j * (size_t)(3 * w + 1);
		long r = cell_of(im->ye, im->ny, world(&p->y, p->top + (j +
		    0.5) * p->h / h, p->top, p->h, 1));

		row[0] = 0;
		for (i = 0; i < w; i++) {
			double v = row_max(im, r, col[2 * i], col[2 * i + 1]);
			fig_rgb c = isfinite(v) ? fig_ramp((v - im->vlo) /
			    (im->vhi - im->vlo)) : FIG_RGB(255, 255, 255);

			row[1 + 3 * i] = (unsigned char)(c >> 16);
			row[2 + 3 * i] = (unsigned char)(c >> 8);
			row[3 + 3 * i] = (unsigned char)c;
		}
	}
	free(col);
	return 0;
}

int
fig_svg_image_png(FILE *f, const fig_panel *p)
{
	int w = (int)ceil(p->w), h = (int)ceil(p->h);
	unsigned char *raw, *png;
	size_t len;

	if (w < 1 || h < 1 || w > 20000 || h > 20000)
		return rail_fail("a waterfall of %d x %d px", w, h);
	if ((raw = rail_malloc((size_t)h * (size_t)(3 * w + 1))) == NULL)
		return -1;
	if (sample(p, w, h, raw) < 0) {
		free(raw);
		return -1;
	}
	png = png_of(raw, w, h, &len);
	free(raw);
	if (png == NULL)
		return rail_fail("out of memory");
	fprintf(f, "<image x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
	    "preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
	    "xlink:href=\"data:image/png;base64,", p->left, p->top, p->w, p->h);
	base64(f, png, len);
	fputs("\"/>\n", f);
	free(png);
	return 0;
}
