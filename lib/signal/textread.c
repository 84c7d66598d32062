/*
 * The text-table reader.  Detection looks at the first non-blank,
 * non-comment lines (at most RAIL_TEXT_SNIFF_LINES) and decides, in this
 * order:
 *   - the delimiter and decimal mark: of tab, ';', ',' and blanks (each
 *     with '.', and except ',' also with ',' as decimal mark), the one
 *     under which most lines are data rows (every cell a number, an ISO
 *     8601 time stamp or empty) of the most common width, two cells or
 *     more; otherwise one column (comma_is_decimal: "0,0213" one number,
 *     or refused when it reads as well as two);
 *   - the first data row: the first line that is such a row, or a line
 *     before it of that width (three cells or more) whose cells are mostly
 *     numbers (a row with an overload mark) unless it is a header_row;
 *   - the header: the line before it, when it has as many cells (or one
 *     more, LabVIEW's "Comment", or one fewer over an empty first column:
 *     header_cells) and is not a preamble line ("Key:" first); a units
 *     row: the line before it, when there is a header line before that
 *     one too and every cell of the line looks like a unit (s, g, m/s²,
 *     mV, ...);
 *   - the preamble: every line before the header, searched for a rate or
 *     a sampling interval and a unit, in German, English and French
 *     (read_preamble), its numbers in the table's notation (pre_number);
 *   - the time column: --time-column, else a header named t, time, zeit,
 *     timestamp, datetime or X_Value (with or without a unit), else a
 *     first column named as a time and more words with a time unit
 *     (time_words), else a column of ISO time stamps, else a ramp that
 *     --rate matches (choose_time_column); its unit from the header
 *     ("Time [ms]", "time_ms") or the units row; s, ms, us (µs) or ns,
 *     anything else refused; without one, epoch times too large for s
 *     are in ms, us or ns by their size (epoch_unit).  Times are read
 *     from the first row's exactly (split_time); epoch times keep their
 *     first as an ISO origin (epoch_origin).
 * Cells are quoted as RFC 4180 says (split), on one line.
 * Data rows are then split in place and parsed cell by cell; a cell that
 * is not a number reads as NaN and the first one of each channel is kept
 * with its line, so that only its channel is lost.
 */
#include "textread.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "rail.h"
#include "stream.h"

#define MAX_COLS RAIL_TEXT_MAX_COLS
/* Bytes of sampled lines kept for detection at most. */
#define SNIFF_BYTES (8u << 20)

struct bad {
	int64_t row;		/* -1: none */
	char msg[120];
};

struct rail_text {
	FILE *f;
	char *line;
	long lineno, data_lineno;
	off_t data_off;
	char delim, dec;
	int ncols, nch, tcol, drop_last, drop_first;
	char **fld;
	char **name, **unit;	/* per channel, or NULL */
	struct bad *bad;

	int cr;			/* lines end in CR alone */
	int tiso, texp;		/* ISO stamps; else time unit 10^texp s */
	int tinfer;		/* texp inferred from an epoch time's size */
	long day0;		/* origin of ISO stamps */
	double sod0;
	int have0;
	char origin[40];

	double dt, tprev;	/* the column's step (INFINITY: no check) */
	double g_u0, g_span;	/* half units: of the first time, the span */
	double g_n;		/* steps the rate was measured over */
	int g_exact;		/* the rate made whole: no slope error */
	int tres, tres_prev;	/* resolution of the time cells, 10^tres s */
	int tzero;		/* the last time cell printed a zero */
	int torg_set;		/* numeric times: the first row's value */
	int64_t torg_int;	/* its integer part (with its sign) */
	double torg_frac;	/* its fraction (with its sign) */
	double torg;		/* the whole of it, in seconds, for messages */
	int pow_k;
	double pow_v;
	int64_t row, watch;
	double fs;
	double pre_fs, pre_unc;	/* the preamble's rate (0: none) */
	long pre_line;		/* its line */
	char pre_two[200];	/* a second rate that disagrees with it */
	char pre_bad[200];	/* a rate stated not positive or too high */
	char pre_amb[64];	/* its number when it reads two ways */
	char **pu;		/* the preamble's units (npu cells) */
	int npu;
	char fmt[160];
	char note[400];
	char warn[200];
};

/* Line end of the line just read into t->line (n bytes): the BOM of the
 * first line removed. */
static int
line_read(rail_text *t, size_t n)
{
	t->line[n] = '\0';
	if (t->lineno == 1 && strncmp(t->line, "\xef\xbb\xbf", 3) == 0)
		memmove(t->line, t->line + 3, n - 2);
	return 1;
}

/* read_line for CR line ends alone (t->cr), byte by byte; a CRLF or LF
 * further on ends a line too. */
static int
read_line_cr(rail_text *t)
{
	size_t n = 0;
	int c, d;

	while ((c = getc_unlocked(t->f)) != EOF && c != '\n') {
		if (c == '\r') {
			if ((d = getc_unlocked(t->f)) != '\n' && d != EOF)
				ungetc(d, t->f);
			break;
		}
		if (n == RAIL_TEXT_MAX_LINE)
			return rail_fail("line %ld: longer than %u bytes",
			    t->lineno + 1, RAIL_TEXT_MAX_LINE);
		if (c == '\0')
			return rail_fail("line %ld: a NUL byte (not a text "
			    "table)", t->lineno + 1);
		t->line[n++] = (char)c;
	}
	if (c == EOF) {
		if (ferror(t->f))
			return rail_fail("read error: %s", strerror(errno));
		if (n == 0)
			return 0;
	}
	t->lineno++;
	return line_read(t, n);
}

/*
 * Whether the last line of the file, just read without a '\n' (n bytes
 * before a NUL, if any), held a NUL byte: the byte before those n is then
 * not the previous line's '\n'.
 */
static int
last_line_nul(rail_text *t, size_t n)
{
	off_t end = ftello(t->f);
	int c = '\n';

	if (end > (off_t)n && fseeko(t->f, end - (off_t)n - 1, SEEK_SET) == 0)
		c = getc(t->f);
	if (fseeko(t->f, end, SEEK_SET) < 0)
		return 0;
	return c != '\n' && c != EOF;
}

/* Whether the n bytes at s hold a CR that ends a line: one followed by
 * a byte other than CR (CRs at the end, "\r\r\n", are left as before). */
static int
bare_cr(const char *s, size_t n)
{
	const char *p;

	while ((p = memchr(s, '\r', n)) != NULL) {
		n -= (size_t)(p - s) + 1;
		s = p + 1;
		if (n > 0 && *s != '\r')
			return 1;
	}
	return 0;
}

static int
mixed_ends(rail_text *t)
{
	return rail_fail("line %ld: its line ends are mixed (LF, then CR "
	    "only): make them one kind (tr '\\r' '\\n')", t->lineno);
}

/*
 * Next line into t->line without its end of line (LF, CRLF, or, when
 * t->cr, CR alone as old Mac software ends lines): 1, 0 at EOF, or -1 (a
 * read error, a line longer than RAIL_TEXT_MAX_LINE, a NUL byte: not
 * text).  fgets ends a line at a NUL for strlen: the last byte of the
 * buffer, set before, tells a short line with a NUL from a long one.
 */
static int
read_line(rail_text *t)
{
	size_t n;

	if (t->cr)
		return read_line_cr(t);
	t->line[RAIL_TEXT_MAX_LINE + 1] = '\1';
	if (fgets(t->line, RAIL_TEXT_MAX_LINE + 2, t->f) == NULL) {
		if (ferror(t->f))
			return rail_fail("read error: %s", strerror(errno));
		return 0;
	}
	t->lineno++;
	n = strlen(t->line);
	if (n > 0 && t->line[n - 1] == '\n')
		t->line[--n] = '\0';
	else if (t->line[RAIL_TEXT_MAX_LINE + 1] != '\0' && (!feof(t->f) ||
	    last_line_nul(t, n)))
		return rail_fail("line %ld: a NUL byte at byte %zu of the line "
		    "(not a text table)", t->lineno, n + 1);
	else if (!feof(t->f))
		return bare_cr(t->line, n) ? mixed_ends(t) : rail_fail("line "
		    "%ld: longer than %u bytes", t->lineno, RAIL_TEXT_MAX_LINE);
	if (n > 0 && t->line[n - 1] == '\r')
		t->line[--n] = '\0';
	if (bare_cr(t->line, n))
		return mixed_ends(t);
	return line_read(t, n);
}

/*
 * Whether the lines of f end in CR alone: its first 64 KiB hold a CR and
 * no LF.  f is back at its start.
 */
static int
cr_line_ends(FILE *f)
{
	char b[65536];
	size_t n = fread(b, 1, sizeof b, f);

	rewind(f);
	return n > 0 && memchr(b, '\n', n) == NULL && memchr(b, '\r', n) !=
	    NULL;
}

static int
blank_or_comment(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return *s == '\0' || *s == '#';
}

/*
 * Split s in place into at most max fields; the count, -1 if more, or -2
 * when a quoted cell is not closed by the end of the line.  Cells are
 * quoted as RFC 4180 says, except with blanks as the delimiter: a cell
 * that begins with '"' (after blanks) runs to the next '"' not doubled,
 * delimiters in it included; it is kept with its quotes (unquote).
 */
static int
split(char *s, char delim, char **fld, int max)
{
	int n = 0;
	char *p = s, *e, *q;

	if (delim == ' ') {
		for (;;) {
			while (*p == ' ' || *p == '\t')
				p++;
			if (*p == '\0')
				return n;
			if (n == max)
				return -1;
			fld[n++] = p;
			while (*p != '\0' && *p != ' ' && *p != '\t')
				p++;
			if (*p != '\0')
				*p++ = '\0';
		}
	}
	for (;;) {
		if (n == max)
			return -1;
		fld[n++] = p;
		for (q = p; *q == ' ' || (*q == '\t' && delim != '\t'); q++)
			;
		if (*q == '"') {
			for (q++; *q != '"' || q[1] == '"'; q += 1 + (*q == '"'))
				if (*q == '\0')
					return -2;
			p = q + 1;
		}
		e = strchr(p, delim);
		if (e != NULL)
			*e = '\0';
		/* Trim blanks around the cell. */
		while (*fld[n - 1] == ' ' || *fld[n - 1] == '\t')
			fld[n - 1]++;
		p = fld[n - 1] + strlen(fld[n - 1]);
		while (p > fld[n - 1] && (p[-1] == ' ' || p[-1] == '\t'))
			*--p = '\0';
		if (e == NULL)
			return n;
		p = e + 1;
	}
}

static int
open_quote(long lineno)
{
	return rail_fail("line %ld: a quoted cell is not closed by the end of "
	    "the line (a cell cannot hold a line break)", lineno);
}

/* A cell without the double quotes around it, a doubled quote in it read
 * as one (in place). */
static char *
unquote(char *s)
{
	size_t n;
	char *p, *q;

	if (*s != '"')
		return s;
	n = strlen(s);
	if (n < 2 || s[n - 1] != '"')
		return s + 1;
	s[n - 1] = '\0';
	for (p = q = s + 1; *p != '\0'; p++) {
		if (*p == '"' && p[1] == '"')
			p++;
		*q++ = *p;
	}
	*q = '\0';
	return s + 1;
}

/*
 * A plain decimal "-12.345" with at most 15 significant digits and at most
 * 22 decimals, exactly: its digits m are an exact double (m < 10^15 <
 * 2^53), and so is 10^k for k <= 22, so that m / 10^k, one correctly
 * rounded division, is the double nearest the decimal (Clinger, "How to
 * read floating point numbers accurately", PLDI 1990).  Anything else
 * (an exponent, more digits, nan) is left to strtod: -1.
 */
static int
fast_decimal(const char *s, char dec, double *v)
{
	static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
		1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
		1e19, 1e20, 1e21, 1e22 };
	uint64_t m = 0;
	int neg = 0, sig = 0, frac = 0, digits = 0;

	if (*s == '-' || *s == '+')
		neg = *s++ == '-';
	for (; *s >= '0' && *s <= '9'; s++, digits++)
		if ((m = m * 10 + (uint64_t)(*s - '0')) != 0)
			sig++;
	if (*s == dec)
		for (s++; *s >= '0' && *s <= '9'; s++, digits++, frac++)
			if ((m = m * 10 + (uint64_t)(*s - '0')) != 0)
				sig++;
	if (*s != '\0' || digits == 0 || sig > 15 || frac > 22)
		return -1;
	*v = (double)m / p10[frac];
	if (neg)
		*v = -*v;
	return 0;
}

/* A number cell (quoted or not, with the decimal mark dec): 0, or -1. */
static int
number(char *s, char dec, double *v)
{
	char *p;

	if (fast_decimal(s, dec, v) == 0)
		return 0;
	s = unquote(s);
	if (dec == ',') {
		if (strchr(s, '.') != NULL)
			return -1;
		if ((p = strchr(s, ',')) != NULL)
			*p = '.';
	}
	return rail_parse_double(s, v);
}

/* Days from 1970-01-01 to y-m-d of the proleptic Gregorian calendar: the
 * count of days of the years of 400 (146097 days), 100, 4 and 1 years,
 * with the year starting on 1 March so that leap days come last. */
static long
days_from_civil(long y, int m, int d)
{
	long era, yoe, doy, doe;

	y -= m <= 2;
	era = (y >= 0 ? y : y - 399) / 400;
	yoe = y - era * 400;
	doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
	doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
	return era * 146097 + doe - 719468;
}

static int
digits(const char *s, int n, long *v)
{
	int i;

	for (*v = 0, i = 0; i < n; i++) {
		if (!isdigit((unsigned char)s[i]))
			return -1;
		*v = *v * 10 + (s[i] - '0');
	}
	return 0;
}

int
rail_iso_time(const char *s, long *days, double *sod, int *decimals)
{
	static const int mdays[] = { 31, 29, 31, 30, 31, 30, 31, 31, 30, 31,
		30, 31 };
	long y, mo, d, h, mi, sec = 0, oh, om;
	const char *fd = NULL;
	double frac = 0;
	int nd = 0, sign;

	if (digits(s, 4, &y) < 0 || s[4] != '-' || digits(s + 5, 2, &mo) < 0 ||
	    s[7] != '-' || digits(s + 8, 2, &d) < 0 ||
	    (s[10] != 'T' && s[10] != ' ') || digits(s + 11, 2, &h) < 0 ||
	    s[13] != ':' || digits(s + 14, 2, &mi) < 0)
		return -1;
	s += 16;
	if (*s == ':') {
		if (digits(s + 1, 2, &sec) < 0)
			return -1;
		s += 3;
		if (*s == '.' || *s == ',') {
			for (fd = ++s; isdigit((unsigned char)*s); s++)
				nd++;
			if (nd == 0 || nd > 15)
				return -1;
		}
	}
	if (mo < 1 || mo > 12 || d < 1 || d > mdays[mo - 1] || h > 24 ||
	    mi > 59 || sec > 60)
		return -1;
	*days = days_from_civil(y, (int)mo, (int)d);
	*sod = (double)(h * 3600 + mi * 60 + sec);
	if (*s == 'Z')
		s++;
	else if (*s == '+' || *s == '-') {
		sign = *s == '-' ? -1 : 1;
		if (digits(s + 1, 2, &oh) < 0)
			return -1;
		s += 3;
		if (*s == ':')
			s++;
		if (digits(s, 2, &om) < 0)
			om = 0;
		else
			s += 2;
		*sod -= sign * (double)(oh * 3600 + om * 60);
	}
	if (*s != '\0')
		return -1;
	/* The fraction, the double nearest the printed decimal. */
	if (nd > 0) {
		char buf[24];

		snprintf(buf, sizeof buf, "0.%.*s", nd, fd);
		frac = strtod(buf, NULL);
	}
	*sod += frac;
	*decimals = nd;
	return 0;
}

/* ISO time of a cell (quotes removed): 0, or -1. */
static int
iso_cell(char *s, long *days, double *sod, int *nd)
{
	return rail_iso_time(unquote(s), days, sod, nd);
}

/*
 * The resolution of a printed number, one unit of its last digit, as a
 * power of ten: "0.039062" -6, "3.90625e-05" -10, "12" 0.
 */
static int
resolution(const char *s)
{
	const char *p = s;
	long e = 0;
	int d = 0;
	char *end;

	while (*p == '"' || *p == '+' || *p == '-')
		p++;
	while (isdigit((unsigned char)*p))
		p++;
	if (*p == '.' || *p == ',')
		for (p++; isdigit((unsigned char)*p); p++)
			d++;
	if (*p == 'e' || *p == 'E') {
		e = strtol(p + 1, &end, 10);
		if (e < -400)
			e = -400;
		if (e > 400)
			e = 400;
	}
	return (int)e - d;
}

static double
tenpow(rail_text *t, int k)
{
	if (k != t->pow_k) {
		t->pow_k = k;
		t->pow_v = pow(10, k);
	}
	return t->pow_v;
}

/* ---- detection ---- */

struct sline {
	char *s;
	off_t off;		/* of the line after it */
	long lineno;
};

struct shape {
	int n;			/* cells */
	int data;		/* a data row */
};

/* The shape of line s under delim and dec (s is not changed). */
static struct shape
shape_of(const char *s, char delim, char dec, char *scratch, char **fld)
{
	struct shape sh = { 0, 0 };
	int j, full = 0;
	long dd;
	double v, sod;
	int nd;

	strcpy(scratch, s);
	sh.n = split(scratch, delim, fld, MAX_COLS);
	if (sh.n == -2) {
		sh.n = 0;	/* an open quote: no row (refused later) */
		return sh;
	}
	if (sh.n < 0) {
		sh.n = MAX_COLS + 1;
		return sh;
	}
	for (j = 0; j < sh.n; j++) {
		char *c = fld[j];

		if (*c == '\0' || strcmp(c, "\"\"") == 0)
			continue;
		if (number(c, dec, &v) < 0 && iso_cell(fld[j], &dd, &sod,
		    &nd) < 0)
			return sh;
		full++;
	}
	sh.data = 2 * full >= sh.n && full > 0;
	return sh;
}

/*
 * Whether the two cells of a comma reading of "0,0213" show a decimal
 * comma: a fraction with a leading zero ("0213": no writer pads a whole
 * number so) or a whole part "-0" (no whole number is written so).
 */
static int
fraction_cells(const char *s, char *scratch, char **fld)
{
	strcpy(scratch, s);
	if (split(scratch, ',', fld, 2) != 2)
		return 0;
	fld[0] = unquote(fld[0]);
	return (fld[1][0] == '0' && isdigit((unsigned char)fld[1][1])) ||
	    strcmp(fld[0], "-0") == 0 || strcmp(fld[0], "+0") == 0;
}

/*
 * Whether the comma reading of width w of the sample is better read as one
 * column with decimal commas: every data row of that reading is one
 * decimal-comma number, and the line before the first one (its header)
 * has another number of cells, or a line before it contains ';', or,
 * with no line before the data, a row shows a decimal comma
 * (fraction_cells).  1, 0, or -1 with a message when the rows read as
 * well either way (header-less "1,5" lines: one number, or two).
 */
static int
comma_is_decimal(struct sline *sl, int ns, int w, char *scratch, char **fld)
{
	int i, first = -1, semi = 0, frac = 0;
	struct shape sh;

	for (i = 0; i < ns; i++) {
		sh = shape_of(sl[i].s, ',', '.', scratch, fld);
		if (!sh.data || sh.n != w)
			continue;
		if (first < 0)
			first = i;
		sh = shape_of(sl[i].s, ';', ',', scratch, fld);
		if (!sh.data || sh.n != 1)
			return 0;
		if (!frac && w == 2)
			frac = fraction_cells(sl[i].s, scratch, fld);
	}
	if (first < 0)
		return 0;
	for (i = 0; i < first; i++)
		if (strchr(sl[i].s, ';') != NULL)
			semi = 1;
	if (semi || (first >= 1 && shape_of(sl[first - 1].s, ',', '.',
	    scratch, fld).n != w))
		return 1;
	if (first >= 1)
		return 0;
	if (frac)
		return 1;
	return rail_fail("line %ld: every row reads as one number with a "
	    "decimal comma or as two whole numbers: give --decimal , (one "
	    "column) or --delimiter , (two)", sl[first].lineno);
}

/* How many cells of line s are numbers or ISO times. */
static int
numeric_cells(const char *s, char delim, char dec, char *scratch, char **fld)
{
	int j, n, k = 0, nd;
	long dd;
	double v, sod;

	strcpy(scratch, s);
	if ((n = split(scratch, delim, fld, MAX_COLS)) < 0)
		return 0;
	for (j = 0; j < n; j++)
		if (iso_cell(fld[j], &dd, &sod, &nd) == 0 ||
		    number(fld[j], dec, &v) == 0)
			k++;
	return k;
}

/* A cell that looks like a unit: s, ms, g, m/s², m s-2, mV, Pa, µm/s. */
static int
unit_like(const char *c)
{
	const unsigned char *p = (const unsigned char *)c;
	int letters = 0;

	if (*p == '[' || *p == '(')
		p++;
	for (; *p != '\0' && *p != ']' && *p != ')'; p++) {
		if (isalpha(*p) || *p >= 0x80)
			letters++;
		else if (!(isdigit(*p) || strchr("/^*-. %", *p) != NULL))
			return 0;
	}
	return letters <= 8 && strlen(c) <= 16;
}

/* Split a header cell into name and unit: "Zeit [s]", "a (m/s2)". */
static void
name_unit(char *cell, char **name, char **unit)
{
	char *s = unquote(cell), *e, *b;
	size_t n;

	*unit = NULL;
	n = strlen(s);
	while (n > 0 && s[n - 1] == ' ')
		s[--n] = '\0';
	if (n > 1 && (s[n - 1] == ']' || s[n - 1] == ')')) {
		b = strrchr(s, s[n - 1] == ']' ? '[' : '(');
		if (b != NULL && b > s) {
			s[n - 1] = '\0';
			*unit = b + 1;
			for (e = b; e > s && e[-1] == ' '; e--)
				;
			*e = '\0';
		}
	}
	*name = s;
}

/* A preamble line: "Datei:";"...", Abtastrate: 51200 Hz, Key = value. */
static int
preamble_line(const char *s)
{
	const char *c = strchr(s, ':');

	while (*s == '"' || *s == ' ')
		s++;
	return (c != NULL && (c[1] == '\0' || c[1] == '"' || c[1] == ' ' ||
	    c[1] == ';' || c[1] == ',' || c[1] == '\t')) || strchr(s, '=') != NULL;
}

static int
time_name(const char *name)
{
	static const char *names[] = { "t", "time", "zeit", "timestamp",
		"time stamp", "datetime", "date/time", "date time", "abs time",
		"rel. time", "relative time", "x_value", NULL };
	char b[32];
	size_t i, n = strlen(name);

	if (n >= sizeof b)
		return 0;
	for (i = 0; i <= n; i++)
		b[i] = (char)tolower((unsigned char)name[i]);
	for (i = 0; names[i] != NULL; i++)
		if (strcmp(b, names[i]) == 0)
			return 1;
	/* "time_s", "t_ms", "zeit_us", "timestamp_ns": the name and a
	 * unit. */
	for (i = 0; names[i] != NULL && i < 4; i++) {
		n = strlen(names[i]);
		if (strncmp(b, names[i], n) == 0 && b[n] == '_' && b[n + 1])
			return 1;
	}
	return 0;
}

/* The unit of a time column's name with a unit ("time_ms": "ms"), or
 * NULL ("Time", LabVIEW's "X_Value"). */
static const char *
time_suffix(const char *h)
{
	const char *u = strrchr(h, '_');
	char b[32];

	if (u == NULL || !time_name(h) || (size_t)(u - h) >= sizeof b)
		return NULL;
	snprintf(b, sizeof b, "%.*s", (int)(u - h), h);
	return time_name(b) ? u + 1 : NULL;
}

/* The power of ten of a time unit: s 0, ms -3, us/µs/μs -6, ns -9. */
static int
time_unit(const char *u, int *e)
{
	if (u == NULL || *u == '\0' || strcmp(u, "s") == 0 ||
	    strcmp(u, "sec") == 0)
		*e = 0;
	else if (strcmp(u, "ms") == 0)
		*e = -3;
	else if (strcmp(u, "us") == 0 || strcmp(u, "\xc2\xb5s") == 0 ||
	    strcmp(u, "\xce\xbcs") == 0)
		*e = -6;
	else if (strcmp(u, "ns") == 0)
		*e = -9;
	else
		return -1;
	return 0;
}

/*
 * A first column's header named as a time followed by more words, with a
 * time unit in brackets (name: without it, unit: the bracket's): catman's
 * "Zeit  1 - Standardmessrate [s]", "Time 1 - default sample rate [s]",
 * "Temps relatif [s]".
 */
static int
time_words(const char *name, const char *unit)
{
	static const char *words[] = { "zeit", "time", "temps", "t", NULL };
	size_t i, n;
	int e;

	if (name == NULL || unit == NULL || *unit == '\0' ||
	    time_unit(unit, &e) < 0)
		return 0;
	for (i = 0; words[i] != NULL; i++) {
		n = strlen(words[i]);
		if (strncasecmp(name, words[i], n) == 0 && (name[n] == ' ' ||
		    name[n] == '\t') && name[n + 1 + strspn(name + n + 1,
		    " \t")] != '\0')
			return 1;
	}
	return 0;
}

static void
free_sample(struct sline *sl, int n)
{
	int i;

	for (i = 0; i < n; i++)
		free(sl[i].s);
	free(sl);
}

/* Whether s is UTF-8 (a header of Windows software is often Latin-1). */
static int
utf8(const unsigned char *s)
{
	int k;

	for (; *s != '\0'; s++) {
		if (*s < 0x80)
			continue;
		k = (*s & 0xe0) == 0xc0 ? 1 : (*s & 0xf0) == 0xe0 ? 2 :
		    (*s & 0xf8) == 0xf0 ? 3 : -1;
		if (k < 0 || *s == 0xc0 || *s == 0xc1)
			return 0;
		while (k-- > 0)
			if ((*++s & 0xc0) != 0x80)
				return 0;
	}
	return 1;
}

/* A copy in UTF-8: as it is, or read as Latin-1 ("m/s\xb2" is m/s²). */
static char *
strdup_or_null(const char *s)
{
	const unsigned char *p;
	char *out, *q;

	if (s == NULL || *s == '\0')
		return NULL;
	if (utf8((const unsigned char *)s))
		return rail_strdup(s);
	if ((out = rail_malloc(2 * strlen(s) + 1)) == NULL)
		return NULL;
	for (p = (const unsigned char *)s, q = out; *p != '\0'; p++)
		if (*p < 0x80)
			*q++ = (char)*p;
		else {
			*q++ = (char)(0xc0 | (*p >> 6));
			*q++ = (char)(0x80 | (*p & 0x3f));
		}
	*q = '\0';
	return out;
}

char *
rail_text_to_utf8(const char *s)
{
	return *s == '\0' ? rail_strdup("") : strdup_or_null(s);
}

/*
 * The number at p in a preamble line, as the table's notation reads it:
 * in a decimal-comma table '.' groups thousands ("10.000 Hz" is ten
 * thousand, "1.200,5" 1200.5); in a decimal-point table ',' does when a
 * '.' follows ("10,000.5"), is a decimal comma when it is not followed by
 * a group of three digits ("25,6 kHz"), and "10,000" alone reads both
 * ways; a mark after the decimal mark ("1.000,5" in a '.' table) too.
 * In a ','-separated line a ',' ends the number unless a digit follows
 * it.  1
 * with *v and *end, 0 when p holds no number, -1 when it reads two ways
 * (the number's text in amb).
 */
static int
pre_number(const char *p, char dec, char delim, double *v, const char **end,
    int *res, char *amb, size_t size)
{
	char tok[64], *e;
	const char *q = p;
	char grp = dec == ',' ? '.' : ',';
	int n = 0, ngrp = 0, ndec = 0, valid = 1, run = 0, lead = 0;

	if (*q == '-' || *q == '+')
		q++;
	for (; isdigit((unsigned char)*q) || *q == '.' || (*q == ',' &&
	    (delim != ',' || isdigit((unsigned char)q[1]))); q++) {
		if (isdigit((unsigned char)*q)) {
			run++;
			continue;
		}
		if (*q == grp && ndec == 0) {
			if (ngrp++ == 0)
				lead = run;
			else if (run != 3)
				valid = 0;
		} else if (*q == dec) {
			if (ngrp > 0 && run != 3)
				valid = 0;
			ndec++;
		} else
			break;		/* a second kind of mark after dec */
		run = 0;
	}
	/* A mark after the decimal mark, "1.000,5" in a '.' table: the
	 * notation is not the table's. */
	if ((*q == '.' || *q == ',') && isdigit((unsigned char)q[1])) {
		snprintf(amb, size, "%.*s", (int)(q - p) + 2, p);
		return -1;
	}
	while (q > p && (q[-1] == '.' || q[-1] == ','))
		q--;		/* "10000." at the end of a sentence */
	if (q == p || (q - p) >= (long)sizeof tok - 8)
		return 0;
	if (ngrp > 0 && ndec == 0 && run != 3)
		valid = 0;
	if (ngrp > 0 && (lead < 1 || lead > 3))
		valid = 0;
	if (ngrp > 0 && dec == '.' && ndec == 0 && valid) {
		snprintf(amb, size, "%.*s", (int)(q - p), p);
		return -1;
	}
	if (ngrp > 0 && !valid && !(ngrp == 1 && ndec == 0))
		return 0;
	for (; p < q; p++) {
		if (*p == grp && valid && ngrp > 0)
			continue;	/* thousands */
		tok[n++] = *p == grp || *p == dec ? '.' : *p;
	}
	/* An exponent: "1.000000E-4". */
	if ((*q == 'e' || *q == 'E') && (isdigit((unsigned char)q[1]) ||
	    ((q[1] == '-' || q[1] == '+') && isdigit((unsigned char)q[2]))))
		for (tok[n++] = *q++, tok[n++] = *q++; isdigit((unsigned char)*q) &&
		    n < (int)sizeof tok - 1; q++)
			tok[n++] = *q;
	tok[n] = '\0';
	errno = 0;
	*v = strtod(tok, &e);
	if (*e != '\0' || errno != 0 || !isfinite(*v))
		return 0;
	*end = q;
	*res = resolution(tok);
	return 1;
}

/* A copy of a preamble line in UTF-8 without quotes, the typographic
 * apostrophe as ', and in lower case (ASCII) when low: NULL when out of
 * memory.  Both copies have the same layout. */
static char *
pre_copy(const char *line, int low)
{
	char *u, *p, *q;

	if ((u = strdup_or_null(line)) == NULL)
		return *line == '\0' ? rail_strdup("") : NULL;
	for (p = q = u; *p != '\0'; p++) {
		if (*p == '"')
			continue;
		if (strncmp(p, "\xe2\x80\x99", 3) == 0) {
			*q++ = '\'';
			p += 2;
			continue;
		}
		*q++ = low ? (char)tolower((unsigned char)*p) : *p;
	}
	*q = '\0';
	return u;
}

/* The text after one of keys at the start of low (after blanks), when
 * the key ends there (a blank, ':', '=', '[', '(', the delimiter or the
 * end follows), else NULL. */
static const char *
pre_key(const char *low, const char *const *keys, char delim)
{
	const char *p;
	size_t i, n;

	while (*low == ' ' || *low == '\t')
		low++;
	for (i = 0; keys[i] != NULL; i++) {
		n = strlen(keys[i]);
		p = low + n;
		if (strncmp(low, keys[i], n) == 0 && (*p == '\0' || *p == ' ' ||
		    *p == ':' || *p == '=' || *p == '[' || *p == '(' ||
		    *p == '\t' || *p == delim))
			return p;
	}
	return NULL;
}

/*
 * From p (after a key) to the value: separators skipped, a unit in
 * brackets before it ("Sample rate [kHz]: 25.6") copied into unit (else
 * unit is ""); NULL when a word comes first ("Sample rate divider: 4") or
 * a fraction without its whole part (",5", unless ',' is the delimiter).
 */
static const char *
pre_value(const char *p, char delim, char *unit, size_t size)
{
	const char *e;

	*unit = '\0';
	for (; *p != '\0'; p++) {
		if ((*p == '[' || *p == '(') && (e = strpbrk(p, "])")) != NULL) {
			snprintf(unit, size, "%.*s", (int)(e - p - 1), p + 1);
			p = e;
			continue;
		}
		if (isdigit((unsigned char)*p) || ((*p == '-' || *p == '+' ||
		    *p == '.') && isdigit((unsigned char)p[1])))
			return p;
		if (*p == ',' && delim != ',' && isdigit((unsigned char)p[1]))
			return NULL;	/* ",5": a fraction without its 0 */
		if (isalpha((unsigned char)*p) || (unsigned char)*p >= 0x80)
			return NULL;
	}
	return NULL;
}

/* The unit word at p (after blanks and separators) into u. */
static void
pre_unit_after(const char *p, char *u, size_t size)
{
	size_t n = 0;

	while (*p == ' ' || *p == ';' || *p == ',' || *p == '\t')
		p++;
	if (isdigit((unsigned char)*p) || *p == '-' || *p == '+' || *p == '.')
		p = "";		/* the next cell's number: no unit */
	while (p[n] != '\0' && p[n] != ' ' && p[n] != ';' && p[n] != ',' &&
	    p[n] != '\t' && n + 1 < size)
		n++;
	snprintf(u, size, "%.*s", (int)n, p);
}

/*
 * A rate stated in a preamble line (low: pre_copy), in Hz: 1 with *fs
 * and the rate's uncertainty *unc (from an interval, half a unit of its
 * last digit), 0 when it states none, -1 when its number reads two ways
 * (pre_number; the text in amb), -2 when the rate *fs it states is not
 * positive or above RAIL_RATE_MAX.  A rate: "Abtastrate: 51200 Hz",
 * "Sample rate;25,6;kHz", "Fréquence d'échantillonnage : 10 kHz"; an
 * interval: "Abtastzeit: 0,1 ms", "Sampling interval: 1e-4 s",
 * "Période d'échantillonnage : 0,1 ms", "Delta_X\t1.000000E-4" (LabVIEW).
 */
static int
pre_rate(const char *low, char dec, char delim, double *fs, double *unc,
    char *amb, size_t size)
{
	static const char *rates[] = { "abtastrate", "abtastfrequenz",
		"sample rate", "sampling rate", "samplerate", "sample_rate",
		"sampling frequency", "sample frequency", "samplingrate",
		"fr\xc3\xa9quence d'\xc3\xa9" "chantillonnage",
		"frequence d'echantillonnage",
		"taux d'\xc3\xa9" "chantillonnage", NULL };
	static const char *intervals[] = { "abtastzeit", "abtastintervall",
		"abtastperiode", "sample interval", "sampling interval",
		"sample period", "sampling period", "delta_x", "delta t",
		"delta-t", "p\xc3\xa9riode d'\xc3\xa9" "chantillonnage",
		"periode d'echantillonnage",
		"intervalle d'\xc3\xa9" "chantillonnage",
		"pas d'\xc3\xa9" "chantillonnage", NULL };
	const char *p = NULL, *end;
	char bu[16], u[16];
	double v, k = 1;
	size_t i;
	int r, ival = 0, e, res;

	for (i = 0; rates[i] != NULL && p == NULL; i++)
		if ((p = strstr(low, rates[i])) != NULL)
			p += strlen(rates[i]);
	if (p == NULL && (p = pre_key(low, intervals, delim)) != NULL)
		ival = 1;
	if (p == NULL || (p = pre_value(p, delim, bu, sizeof bu)) == NULL)
		return 0;
	if ((r = pre_number(p, dec, delim, &v, &end, &res, amb, size)) <= 0)
		return r;
	pre_unit_after(end, u, sizeof u);
	if (*u == '\0' || strcmp(u, ".") == 0)
		snprintf(u, sizeof u, "%s", bu);
	if (ival) {
		if (time_unit(u, &e) < 0)
			return 0;
		if (!(v > 0)) {
			*fs = v;
			return -2;
		}
		v *= pow(10, e);
		/* Half a unit of the interval's last printed digit. */
		*unc = 0.5 * pow(10, res + e) / (v * v);
		*fs = 1 / v;
		if (fabs(*fs - round(*fs)) <= *unc)
			*fs = round(*fs);
		return 1;
	}
	if (*u == '\0' || strcmp(u, "hz") == 0 || strcmp(u, "s/s") == 0 ||
	    strcmp(u, "sa/s") == 0 || strcmp(u, "samples/s") == 0 ||
	    strcmp(u, "1/s") == 0)
		k = 1;
	else if (strcmp(u, "khz") == 0 || strcmp(u, "ks/s") == 0)
		k = 1e3;
	else if (strcmp(u, "mhz") == 0 || strcmp(u, "ms/s") == 0)
		k = 1e6;
	else if (strcmp(u, "ghz") == 0 || strcmp(u, "gs/s") == 0)
		k = 1e9;
	else
		return 0;
	*fs = v * k;
	*unc = 0;
	return v > 0 && *fs <= RAIL_RATE_MAX ? 1 : -2;
}

/*
 * A unit stated in a preamble line ("Einheit: m/s²", "Unit: g",
 * "Unité : m/s²", LabVIEW's "Y_Unit_Label\tVolts\tVolts"), from low and
 * orig (pre_copy of the line, lowered and not): the cells of its value
 * (split by delim, in orig, brackets removed) into fld[], their count, or
 * 0 when the line states none.
 */
static int
pre_units(char *orig, const char *low, char delim, char **fld, int max)
{
	static const char *keys[] = { "einheit", "einheiten", "unit", "units",
		"unit\xc3\xa9", "unite", "y_unit_label", "y-einheit", "y unit",
		"y-unit", NULL };
	const char *p;
	char *v;
	int n, j;

	if ((p = pre_key(low, keys, delim)) == NULL)
		return 0;
	for (v = orig + (p - low); *v == ' ' || *v == ':' || *v == '=' ||
	    *v == '\t' || (delim != ' ' && *v == delim); v++)
		;
	if (*v == '\0')
		return 0;
	if ((n = split(v, delim == ' ' ? '\t' : delim, fld, max)) < 0)
		return 0;
	while (n > 0 && *fld[n - 1] == '\0')
		n--;
	for (j = 0; j < n; j++) {
		if (*fld[j] == '[' || *fld[j] == '(') {
			fld[j]++;
			if (*fld[j] && strchr("])", fld[j][strlen(fld[j]) - 1]))
				fld[j][strlen(fld[j]) - 1] = '\0';
		}
	}
	return n;
}

/*
 * The rate stated by preamble line sl (pre_rate of its copy low) against
 * the first one stated: the first into t->pre_fs, t->pre_unc, t->pre_line
 * (or its number into t->pre_amb when it reads two ways, or a message
 * into t->pre_bad when not positive or too high), a later one that
 * disagrees with it into t->pre_two.
 */
static void
pre_rate_line(rail_text *t, const struct sline *sl, const char *low)
{
	char amb[sizeof t->pre_amb];
	double fs = 0, unc = 0;
	int r, first = t->pre_fs == 0 && t->pre_amb[0] == '\0' &&
	    t->pre_bad[0] == '\0';

	r = pre_rate(low, t->dec, t->delim, &fs, &unc, first ? t->pre_amb :
	    amb, sizeof amb);
	if (r == -2 && first)
		snprintf(t->pre_bad, sizeof t->pre_bad, "line %ld: the "
		    "preamble's rate '%.80s' is %s: give --rate", sl->lineno,
		    sl->s, fs > 0 ? "out of range (at most 1e9 Hz)" :
		    "not positive");
	if (r <= 0)
		return;
	if (first) {
		t->pre_fs = fs;
		t->pre_unc = unc;
		t->pre_line = sl->lineno;
	} else if (t->pre_fs > 0 && t->pre_two[0] == '\0' &&
	    fabs(fs - t->pre_fs) > unc + t->pre_unc + 1e-6 * t->pre_fs)
		snprintf(t->pre_two, sizeof t->pre_two, "the preamble states "
		    "two rates: line %ld %.9g Hz, line %ld %.9g Hz ('%.60s'): "
		    "give --rate", t->pre_line, t->pre_fs, sl->lineno, fs,
		    sl->s);
}

/*
 * The preamble's lines sl[0..n-1]: the rates stated (pre_rate_line), the
 * first unit stated (pre_units) into t->pu.  0, or -1 when out of memory.
 */
static int
read_preamble(rail_text *t, const struct sline *sl, int n, char **fld)
{
	char *low, *orig;
	int i, j, k;

	for (i = 0; i < n; i++) {
		if ((low = pre_copy(sl[i].s, 1)) == NULL ||
		    (orig = pre_copy(sl[i].s, 0)) == NULL) {
			free(low);
			return -1;
		}
		pre_rate_line(t, &sl[i], low);
		if (t->pu == NULL && (k = pre_units(orig, low, t->delim, fld,
		    MAX_COLS)) > 0) {
			if ((t->pu = rail_calloc((size_t)k, sizeof *t->pu)) ==
			    NULL) {
				free(low);
				free(orig);
				return -1;
			}
			t->npu = k;
			for (j = 0; j < k; j++)
				if (*fld[j] != '\0' && (t->pu[j] =
				    rail_strdup(fld[j])) == NULL) {
					free(low);
					free(orig);
					return -1;
				}
		}
		free(low);
		free(orig);
	}
	return 0;
}

/*
 * The preamble's units given to the channels without one of their own:
 * one unit for all, one per column of the table, or one per channel.
 * How many were given, or -1.
 */
static int
apply_pre_units(rail_text *t, int width)
{
	int j, k, c, n = 0;
	const char *u;

	for (j = t->drop_first, k = 0; j < width - t->drop_last && t->npu > 0;
	    j++) {
		if (j == t->tcol)
			continue;
		c = k++;
		if (t->npu == 1)
			u = t->pu[0];
		else if (t->npu == width - t->drop_last - t->drop_first)
			u = t->pu[j - t->drop_first];
		else if (t->npu == t->nch)
			u = t->pu[c];
		else
			return 0;
		if (t->unit[c] != NULL || u == NULL)
			continue;
		if ((t->unit[c] = rail_strdup(u)) == NULL)
			return -1;
		n++;
	}
	return n;
}

/* Append to the note, ", "-separated. */
static void
note(rail_text *t, const char *fmt, const char *a)
{
	size_t n = strlen(t->note);

	snprintf(t->note + n, sizeof t->note - n, "%s", n ? ", " : "");
	n = strlen(t->note);
	snprintf(t->note + n, sizeof t->note - n, fmt, a);
}

/*
 * The rate of the time column: its mean step over the first rows, as
 * many as it takes to know the rate to RAIL_TIME_RATE_UNC (the span of
 * the printed times is known to one unit of their resolution).
 */
static int
measure_rate(rail_text *t, double *out, double *unc_out)
{
	double *row, t0 = 0, tl = 0, u0 = 0, ul = 0, unc;
	long rows;
	int found;

	if ((row = rail_malloc((size_t)(t->nch > 0 ? t->nch : 1) *
	    sizeof *row)) == NULL)
		return -1;
	t->dt = INFINITY;	/* no spacing check during the scan */
	for (rows = 0; rows < RAIL_TIME_SCAN_MAX; rows++) {
		if (rows >= RAIL_TIME_SCAN_MIN && tl > t0 &&
		    (double)(rows - 1) * (u0 + ul) / ((tl - t0) * (tl - t0)) <
		    RAIL_TIME_RATE_UNC)
			break;
		if ((found = rail_text_next(t, row)) < 0) {
			free(row);
			return -1;
		}
		if (found == 0)
			break;
		/* A step far from the mean step so far (a gap, a repeated
		 * time) ends the scan: the rate is of the rows before it, and
		 * the reading reports the step.  Times printed coarser than
		 * half the step but finer than it may differ from it by a
		 * unit of their last digit (on_grid checks them). */
		if (rows >= 2) {
			double mean = (tl - t0) / (double)(rows - 1), r, d;

			r = fmax(ul, t->tzero ? 0 : tenpow(t, t->tres));
			d = r < mean ? r : 0;
			if (t->tprev - tl > 1.5 * mean + d ||
			    t->tprev - tl < 0.5 * mean - d)
				break;
		}
		/* One unit of the last printed digit; a printed 0 is exact. */
		if (rows == 0) {
			t0 = t->tprev;
			u0 = t->tzero ? 0 : tenpow(t, t->tres);
		}
		tl = t->tprev;
		ul = t->tzero ? 0 : tenpow(t, t->tres);
	}
	free(row);
	if (rows < 2)
		return rail_fail("the time column needs two rows or more");
	if (!(tl > t0))
		return rail_fail("the time column does not increase");
	*out = (double)(rows - 1) / (tl - t0);
	/* A whole rate within the uncertainty is the rate, when no other
	 * whole rate is. */
	unc = (double)(rows - 1) * (u0 + ul) / ((tl - t0) * (tl - t0));
	t->g_exact = 0;
	if (unc < 0.5 && fabs(*out - round(*out)) <= unc) {
		*out = round(*out);
		t->g_exact = 1;
	}
	t->g_u0 = 0.5 * u0;
	t->g_span = 0.5 * (u0 + ul);
	t->g_n = (double)(rows - 1);
	/* Times in ms or us are scaled to s inexactly: a rate whole to a few
	 * units of rounding is whole. */
	if (fabs(*out - round(*out)) <= 1e-12 * *out)
		*out = round(*out);
	*unc_out = unc;
	t->dt = 1 / *out;
	return 0;
}

/*
 * Whether the row s (of the table's width) is a header though it reads
 * as a data row: its first cell names a time column ("Time,1,2,3": the
 * channels numbered), or, at the start of the table (start), its first
 * cell is not a number (nor a time stamp, nor empty).
 */
static int
header_row(const char *s, char delim, char dec, int start, char *scratch,
    char **fld)
{
	char *nm, *un;
	double v, sod;
	long dd;
	int nd;

	strcpy(scratch, s);
	if (split(scratch, delim, fld, MAX_COLS) < 1)
		return 0;
	if (start && *unquote(fld[0]) != '\0' && number(fld[0], dec, &v) < 0 &&
	    iso_cell(fld[0], &dd, &sod, &nd) < 0)
		return 1;
	strcpy(scratch, s);
	split(scratch, delim, fld, MAX_COLS);
	name_unit(fld[0], &nm, &un);
	return time_name(nm);
}

/* LabVIEW's "Comment" header cell, over a column of comments. */
static int
comment_cell(const char *c)
{
	return c != NULL && strcasecmp(c, "comment") == 0;
}

/*
 * Whether the first column of the table is empty in every sampled data
 * row from first on (Siemens/LMS Test.Lab's ASCII export leaves it for
 * row labels): its cells are then no channel.
 */
static int
lead_empty_column(struct sline *sl, int ns, int first, char delim,
    char dec, int w, char *scratch, char **fld)
{
	int i;

	if (w < 2 || delim == ' ')
		return 0;
	for (i = first; i < ns; i++) {
		if (shape_of(sl[i].s, delim, dec, scratch, fld).n != w)
			continue;
		strcpy(scratch, sl[i].s);
		split(scratch, delim, fld, w);
		if (*unquote(fld[0]) != '\0')
			return 0;
	}
	return 1;
}

/*
 * How the header line s lines up with the table's w columns: 0 cell for
 * column, 1 when it has one more cell, "Comment", at the end (LabVIEW
 * .lvm), -1 when it has one fewer and the table's first column is empty
 * (lead: the names are of the columns after it); -2: not a header.
 */
static int
header_cells(const char *s, char delim, int w, int lead, char *scratch,
    char **fld)
{
	char *nm, *un;
	int n;

	if (preamble_line(s))
		return -2;
	strcpy(scratch, s);
	if ((n = split(scratch, delim, fld, MAX_COLS)) == w)
		return 0;
	if (n == w + 1) {
		name_unit(fld[w], &nm, &un);
		return comment_cell(nm) ? 1 : -2;
	}
	return n == w - 1 && lead ? -1 : -2;
}

/*
 * The names and units of the header line s into hdr[], uni[] (of w
 * columns), lined up as header_cells says (shift); 0, or -1.
 */
static int
read_header(const char *s, char delim, int w, int shift, char **hdr,
    char **uni, char *scratch, char **fld)
{
	char *nm, *un, *e;
	int n, c, j;

	strcpy(scratch, s);
	n = split(scratch, delim, fld, w + 1);
	/* One channel and LabVIEW's "Comment" after a tab, in a table of one
	 * column (no delimiter): the name is the cell before it. */
	if (w == 1 && n == 1 && (e = strrchr(fld[0], '\t')) != NULL &&
	    comment_cell(e + 1)) {
		while (e > fld[0] && (e[-1] == '\t' || e[-1] == ' '))
			e--;
		*e = '\0';
	}
	for (c = 0; c < n; c++) {
		if ((j = shift < 0 ? c + 1 : c) >= w)
			break;
		name_unit(fld[c], &nm, &un);
		if ((*nm && (hdr[j] = strdup_or_null(nm)) == NULL) ||
		    (un && *un && (uni[j] = strdup_or_null(un)) == NULL))
			return -1;
	}
	return 0;
}

/*
 * Whether column c of the sampled data rows (first..ns-1) is a ramp of
 * constant step, as a time column or a sample counter is: 16 rows or more,
 * increasing, each step within one unit of the printed resolution plus
 * 1 % of the mean step.  Its mean step into *step.
 */
static int
ramp_column(struct sline *sl, int first, int ns, char delim, char dec,
    int w, int c, double *step, char *scratch, char **fld)
{
	double v, prev = 0, v0 = 0, tol;
	int i, n = 0, res = INT_MIN;

	for (i = first; i < ns; i++, n++) {
		strcpy(scratch, sl[i].s);
		if (split(scratch, delim, fld, w) != w ||
		    number(fld[c], dec, &v) < 0 || !isfinite(v))
			return 0;
		if (resolution(fld[c]) > res)
			res = resolution(fld[c]);
		if (n == 0)
			v0 = v;
		else if (!(v > prev))
			return 0;
		prev = v;
	}
	if (n < 16)
		return 0;
	*step = (prev - v0) / (n - 1);
	tol = pow(10, res) + 0.01 * *step;
	for (i = first + 1, prev = v0; i < ns; i++) {
		strcpy(scratch, sl[i].s);
		split(scratch, delim, fld, w);
		number(fld[c], dec, &v);
		if (fabs(v - prev - *step) > tol)
			return 0;
		prev = v;
	}
	return 1;
}

/*
 * A first column that is a ramp (ramp_column) and no time column found:
 * with --rate and a step of 1/rate in s, ms, us or ns, it is the time
 * column (its power of ten into *texp: 1); else a warning says what it is
 * (0).  Not for a column with a unit of its own.
 */
static int
ramp_time(rail_text *t, struct sline *sl, int first, int ns, int w,
    double rate, const char *unit, int *texp, char *scratch, char **fld)
{
	static const int exps[] = { 0, -3, -6, -9 };
	int c = t->drop_first, k;
	double step;

	if (w - t->drop_last - c < 2 || !ramp_column(sl, first, ns, t->delim,
	    t->dec, w, c, &step, scratch, fld))
		return 0;
	for (k = 0; k < 4 && rate > 0 && unit == NULL; k++)
		if (fabs(step * pow(10, exps[k]) * rate - 1) < 0.01) {
			*texp = exps[k];
			t->tcol = c;
			return 1;
		}
	snprintf(t->warn, sizeof t->warn, "column %d, read as channel 1, is "
	    "a ramp of constant step %.6g (a sample counter, or a time column: "
	    "--time-column %d)", c + 1, step, c + 1);
	return 0;
}

/* A line of the sample with more than MAX_COLS cells under one of the
 * delimiters, or -1. */
static int
too_wide(struct sline *sl, int ns, char *scratch, char **fld)
{
	static const char delims[] = { '\t', ';', ',', ' ' };
	int i, k;

	for (i = 0; i < ns; i++)
		for (k = 0; k < 4; k++) {
			strcpy(scratch, sl[i].s);
			if (split(scratch, delims[k], fld, MAX_COLS) == -1)
				return i;
		}
	return -1;
}

/* The first data row of the sample of width w, or -1. */
static int
first_data_row(struct sline *sl, int ns, char delim, char dec, int w,
    char *scratch, char **fld)
{
	int i;
	struct shape sh;

	for (i = 0; i < ns; i++) {
		sh = shape_of(sl[i].s, delim, dec, scratch, fld);
		if (sh.data && sh.n == w)
			return i;
	}
	return -1;
}

/*
 * The unit of a time column given in s or without a unit whose first
 * time v is too large for seconds (above RAIL_EPOCH_S_MAX, year 5138):
 * epoch times in ms, us or ns, told by v's size (epoch s are ~1.7e9, ms
 * ~1.7e12, us ~1.7e15, ns ~1.7e18; each unit covers 1973 to 5138).
 * Without a unit it is inferred (*texp, t->tinfer); a unit s given is
 * refused with the unit to give.  0, or -1 with a message.
 */
#define RAIL_EPOCH_S_MAX 1e11
static int
epoch_unit(rail_text *t, const char *cell, const char *h, const char *u,
    int *texp)
{
	static const char *units[] = { "ms", "us", "ns" };
	char b[64];
	double v;
	int k;

	/* number() may change its cell: a copy, the cell is read again. */
	snprintf(b, sizeof b, "%s", cell);
	if (*texp != 0 || number(b, t->dec, &v) < 0 ||
	    !(fabs(v) > RAIL_EPOCH_S_MAX))
		return 0;
	for (k = 0; k < 3 && fabs(v) > RAIL_EPOCH_S_MAX * pow(10, 3 * k + 3);
	    k++)
		;
	if (k == 3)
		return rail_fail("time column '%s': first time %.6g is no "
		    "time in s, ms, us or ns since 1970", h ? h : "", v);
	if (*u != '\0')
		return rail_fail("time column '%s': first time %.6g s is not "
		    "seconds (more than 3000 years; epoch times in %s?): give "
		    "the unit in the header ('time [%s]' or 'time_%s')",
		    h ? h : "", v, units[k], units[k], units[k]);
	*texp = -3 * (k + 1);
	t->tinfer = 1;
	return 0;
}

/*
 * The origin of epoch times: the first time cell s (a plain decimal in
 * units of 10^texp s) as an ISO 8601 UTC time "2024-05-14T10:40:00.0001Z",
 * from its digits (the fraction to 15 digits), when it is at or after
 * RAIL_EPOCH_MIN s (1973-03-03); else nothing (times from a start).
 */
#define RAIL_EPOCH_MIN 1e8
static void
epoch_origin(rail_text *t, const char *s, int texp)
{
	char d[80];
	int n = 0, ni, nf, k;
	long long sec = 0;
	time_t tt;
	struct tm tm;
	size_t w;

	if (*s == '"')
		s++;
	if (*s == '+')
		s++;
	for (; isdigit((unsigned char)*s) && n < 30; s++)
		d[n++] = *s;
	ni = n;
	if (*s == t->dec)
		for (s++; isdigit((unsigned char)*s) && n < 75; s++)
			d[n++] = *s;
	if (*s == '"')
		s++;
	if (*s != '\0' || ni == 0 || (ni += texp) < 9 || ni > 12)
		return;		/* not plain, under 1e8 s, or too large */
	for (k = 0; k < ni; k++)
		sec = sec * 10 + (d[k] - '0');
	tt = (time_t)sec;
	if (sec < RAIL_EPOCH_MIN || gmtime_r(&tt, &tm) == NULL ||
	    (w = strftime(t->origin, sizeof t->origin, "%Y-%m-%dT%H:%M:%S",
	    &tm)) == 0)
		return;
	for (nf = n - ni; nf > 0 && d[ni + nf - 1] == '0'; nf--)
		;
	if (nf > 15)
		nf = 15;
	snprintf(t->origin + w, sizeof t->origin - w, "%s%.*sZ", nf ? "." : "",
	    nf, d + ni);
	t->have0 = 1;
}

/*
 * The time column, of the table of width columns whose first data row is
 * sl[first] and header hdr[] (line hline, or -1) with units uni[]: the
 * one --time-column names, else one named as time (time_name), else one
 * of ISO time stamps, else a ramp with a matching --rate (ramp_time,
 * *ramp 1); into t->tcol (else -1) with its unit t->texp, or t->tiso and
 * the origin of ISO stamps.  0, or -1 with a message.
 */
static int
choose_time_column(rail_text *t, const rail_recording_opts *o,
    struct sline *sl, int first, int ns, int width, int hline, char **hdr,
    char **uni, int *ramp, char *scratch, char **fld)
{
	int j, nd, texp = 0, rexp = 0;
	long dd;
	double sod;

	*ramp = 0;
	strcpy(scratch, sl[first].s);
	split(scratch, t->delim, fld, width);
	if (o->time_column > 0) {
		if (o->time_column > width - t->drop_last) {
			rail_fail("--time-column %ld: the table has %d columns",
			    o->time_column, width - t->drop_last);
			return -1;
		}
		t->tcol = (int)o->time_column - 1;
	} else if (o->time_name != NULL) {
		for (j = 0; j < width; j++)
			if (hdr[j] != NULL && strcmp(hdr[j], o->time_name) == 0)
				break;
		if (j == width) {
			rail_fail("--time-column %s: no column of that name%s",
			    o->time_name, hline < 0 ? " (no header)" : "");
			return -1;
		}
		t->tcol = j;
	} else if (o->time_column == 0) {
		for (j = 0; j < width && hline >= 0; j++)
			if (hdr[j] != NULL && time_name(hdr[j])) {
				t->tcol = j;
				break;
			}
		j = t->drop_first;
		if (t->tcol < 0 && hline >= 0 && width - t->drop_last - j >=
		    2 && time_words(hdr[j], uni[j]))
			t->tcol = j;
		if (t->tcol < 0)
			for (j = 0; j < width; j++)
				if (iso_cell(fld[j], &dd, &sod, &nd) == 0) {
					t->tcol = j;
					break;
				}
		if (t->tcol < 0)
			*ramp = ramp_time(t, sl, first, ns, width, o->rate,
			    uni[t->drop_first], &rexp, scratch, fld);
	}
	if (t->tcol >= 0) {
		const char *u = uni[t->tcol], *h = hdr[t->tcol];

		strcpy(scratch, sl[first].s);
		split(scratch, t->delim, fld, width);
		t->tiso = iso_cell(fld[t->tcol], &dd, &sod, &nd) == 0;
		if (u == NULL && h != NULL)
			u = time_suffix(h);
		if (u == NULL)
			u = "";
		if (!t->tiso && time_unit(u, &texp) < 0) {
			rail_fail("time column '%s': unknown time unit '%s' (s, "
			    "ms, us or ns)", h ? h : "", u);
			return -1;
		}
		if (*ramp)
			texp = rexp;
		else if (!t->tiso && epoch_unit(t, fld[t->tcol], h, u,
		    &texp) < 0)
			return -1;
		t->texp = texp;
		if (!t->tiso)
			epoch_origin(t, fld[t->tcol], texp);
		if (t->tiso) {
			t->day0 = dd;
			t->sod0 = sod;
			t->have0 = 1;
			snprintf(t->origin, sizeof t->origin, "%.39s",
			    unquote(fld[t->tcol]));
			if (t->origin[10] == ' ')
				t->origin[10] = 'T';
		}
	}
	return 0;
}

/*
 * What detection learns from the sample, handed from stage to stage of
 * rail_text_open; the handle keeps only what reading the rows needs.
 */
struct sniff {
	struct sline *sl;	/* the sampled lines */
	int ns;
	char *scratch;		/* a copy of one line, split in place */
	char **fld;		/* its cells (MAX_COLS + 1) */
	int width;		/* cells of a data row */
	int first;		/* the first data row, in sl[] */
	int hline, uline;	/* the header and units row in sl[], or -1 */
	int hshift;		/* the header's shift (header_cells) */
	int lead;		/* an empty first column (lead_empty_column) */
	char **hdr, **uni;	/* per column: name and unit, or NULL */
	int ramp;		/* the time column is a ramp of --rate */
	int npu;		/* channels with a unit from the preamble */
};

static void
sniff_free(struct sniff *s)
{
	int j;

	free(s->scratch);
	free(s->fld);
	if (s->sl != NULL)
		free_sample(s->sl, s->ns);
	for (j = 0; j < s->width; j++) {
		if (s->hdr != NULL)
			free(s->hdr[j]);
		if (s->uni != NULL)
			free(s->uni[j]);
	}
	free(s->hdr);
	free(s->uni);
}

/*
 * The sample: after --skip N lines (whatever they say), up to
 * RAIL_TEXT_SNIFF_LINES lines that are not blank or comments, SNIFF_BYTES
 * at most.  0, or -1 with a message.
 */
static int
sample_lines(rail_text *t, const rail_recording_opts *o, struct sniff *s)
{
	size_t bytes = 0;
	int i, k;

	for (i = 0; o->skip_set && i < o->skip; i++) {
		if ((k = read_line(t)) < 0)
			return -1;
		if (k == 0)
			return rail_fail("--skip %ld: the file has %ld lines",
			    o->skip, t->lineno);
	}
	while (s->ns < RAIL_TEXT_SNIFF_LINES && bytes < SNIFF_BYTES) {
		if ((k = read_line(t)) < 0)
			return -1;
		if (k == 0)
			break;
		if (blank_or_comment(t->line))
			continue;
		if ((s->sl[s->ns].s = rail_strdup(t->line)) == NULL)
			return -1;
		s->sl[s->ns].off = ftello(t->f);
		s->sl[s->ns].lineno = t->lineno;
		bytes += strlen(t->line);
		s->ns++;
	}
	if (s->ns == 0)
		return rail_fail("no data rows");
	return 0;
}

/* How many sampled lines are data rows of the most common width under
 * delimiter d and decimal mark m; that width into *width (0: none). */
static int
rows_of_reading(struct sniff *s, char d, char m, int *width)
{
	int count[8] = { 0 }, wid[8] = { 0 }, nw = 0, w, n, i;

	for (i = 0; i < s->ns; i++) {
		struct shape sh = shape_of(s->sl[i].s, d, m, s->scratch,
		    s->fld);

		if (!sh.data)
			continue;
		for (w = 0; w < nw && wid[w] != sh.n; w++)
			;
		if (w == nw && nw < 8)
			wid[nw++] = sh.n;
		if (w < nw)
			count[w]++;
	}
	for (w = 0, n = 0, *width = 0; w < nw; w++)
		if (count[w] > n) {
			n = count[w];
			*width = wid[w];
		}
	return n;
}

/*
 * Delimiter and decimal mark (into t) and the width of a data row: the
 * reading under which most lines are data rows of one width (two cells or
 * more), else one column.  0, or -1 with a message.
 */
static int
choose_reading(rail_text *t, const rail_recording_opts *o, struct sniff *s)
{
	static const char cands[] = { '\t', ';', ',', ' ' };
	const char *cand = cands;
	int ncand = 4, c, i, k, n, best = -1, bestn = 0;
	char delim, dec;

	if (o->delimiter) {
		cand = &o->delimiter;
		ncand = 1;
	}
	for (c = 0; c < ncand * 2; c++) {
		char d = cand[c / 2], m = c % 2 ? ',' : '.';

		if ((o->decimal && m != o->decimal) || (d == ',' && m == ','))
			continue;
		n = rows_of_reading(s, d, m, &k);
		if (n > 0 && (k >= 2 || o->delimiter) && n > bestn) {
			best = c;
			bestn = n;
			s->width = k;
		}
	}
	/*
	 * A comma reading of decimal-comma numbers in one column ("0,25" as
	 * two cells 0 and 25) loses to the one-column decimal-comma reading
	 * when its header line has another number of cells than its data
	 * rows, or when a line before the data is ';'-separated (catman).
	 */
	if (best >= 0 && cand[best / 2] == ',' && best % 2 == 0 &&
	    !o->delimiter && !o->decimal) {
		if ((k = comma_is_decimal(s->sl, s->ns, s->width, s->scratch,
		    s->fld)) < 0)
			return -1;
		if (k)
			best = -1;
	}
	if (best >= 0) {
		delim = cand[best / 2];
		dec = best % 2 ? ',' : '.';
	} else {
		/*
		 * One column: the whole line is the cell (';' occurs in no
		 * data row), so that a header "a [m/s2]" is one cell too.
		 */
		delim = o->delimiter ? o->delimiter : ';';
		dec = o->decimal ? o->decimal : '.';
		for (i = 0; i < s->ns; i++)
			if (shape_of(s->sl[i].s, delim, dec, s->scratch,
			    s->fld).data || (!o->decimal && shape_of(s->sl[i].s,
			    delim, ',', s->scratch, s->fld).data))
				break;
		if (i < s->ns && dec == '.' && !o->decimal &&
		    strchr(s->sl[i].s, ',') != NULL && shape_of(s->sl[i].s,
		    delim, ',', s->scratch, s->fld).data)
			dec = ',';
		s->width = 1;
	}
	t->delim = delim;
	t->dec = dec;
	return 0;
}

/*
 * The first data row (into s->first): the first line that is a data row
 * of the width, or a line before it that is one with bad cells.  0, or -1
 * with a message (none found, or a header line with an open quote).
 */
static int
find_first_row(rail_text *t, struct sniff *s)
{
	struct sline *sl = s->sl;
	char delim = t->delim, dec = t->dec, *scratch = s->scratch;
	char **fld = s->fld;
	int k, width = s->width, first;

	first = first_data_row(sl, s->ns, delim, dec, width, scratch, fld);
	if (first < 0) {
		if ((k = too_wide(sl, s->ns, scratch, fld)) >= 0)
			rail_fail("line %ld: more than %d columns (the limit)",
			    sl[k].lineno, MAX_COLS);
		else if (s->ns == RAIL_TEXT_SNIFF_LINES)
			rail_fail("no data rows in the first %d lines (a longer "
			    "preamble? give --skip)", RAIL_TEXT_SNIFF_LINES);
		else
			rail_fail("no data rows");
		return -1;
	}
	/*
	 * A line before it of the same width whose cells are mostly numbers
	 * is a data row with bad cells ("0,003;ovl;1,25"), not a header: the
	 * data begin there (its bad cells then cost their channels only);
	 * unless it is a header_row ("Time,1,2,3").
	 */
	while (first >= 1 && width >= 3 &&
	    shape_of(sl[first - 1].s, delim, dec, scratch, fld).n == width &&
	    2 * numeric_cells(sl[first - 1].s, delim, dec, scratch, fld) >
	    width && !header_row(sl[first - 1].s, delim, dec, first == 1 ||
	    shape_of(sl[first - 2].s, delim, dec, scratch, fld).n != width,
	    scratch, fld))
		first--;
	s->first = first;
	/* A header line with an open quote is refused, not taken for a
	 * preamble line. */
	if (first >= 1 && !preamble_line(sl[first - 1].s)) {
		strcpy(scratch, sl[first - 1].s);
		if (split(scratch, delim, fld, MAX_COLS) == -2)
			return open_quote(sl[first - 1].lineno);
	}
	return 0;
}

/* The header line and units row before the first data row (s->hline,
 * s->uline), and whether the first column is empty (s->lead). */
static void
find_header(const rail_text *t, struct sniff *s)
{
	struct sline *sl = s->sl;
	char delim = t->delim, dec = t->dec, *scratch = s->scratch;
	char **fld = s->fld;
	int j, width = s->width, first = s->first;

	s->lead = lead_empty_column(sl, s->ns, first, delim, dec, width,
	    scratch, fld);
	if (first >= 1 && (s->hshift = header_cells(sl[first - 1].s, delim,
	    width, s->lead, scratch, fld)) > -2) {
		s->hline = first - 1;
		if (s->hshift == 0 && first >= 2 && shape_of(sl[first - 2].s,
		    delim, dec, scratch, fld).n == width &&
		    !preamble_line(sl[first - 2].s)) {
			strcpy(scratch, sl[first - 1].s);
			split(scratch, delim, fld, MAX_COLS);
			for (j = 0; j < width; j++)
				if (!unit_like(unquote(fld[j])))
					break;
			if (j == width) {
				s->uline = first - 1;
				s->hline = first - 2;
			}
		}
	}
}

/* The columns' names and units (s->hdr, s->uni) from the header and the
 * units row.  0, or -1 with a message. */
static int
read_names(rail_text *t, struct sniff *s)
{
	int j, width = s->width;
	char *cell;

	t->ncols = width;
	if ((t->fld = rail_malloc(((size_t)width + 1) * sizeof *t->fld)) ==
	    NULL ||
	    (s->hdr = rail_calloc((size_t)width, sizeof *s->hdr)) == NULL ||
	    (s->uni = rail_calloc((size_t)width, sizeof *s->uni)) == NULL)
		return -1;
	if (s->hline >= 0 && read_header(s->sl[s->hline].s, t->delim, width,
	    s->hshift, s->hdr, s->uni, s->scratch, s->fld) < 0)
		return -1;
	if (s->uline < 0)
		return 0;
	strcpy(s->scratch, s->sl[s->uline].s);
	split(s->scratch, t->delim, s->fld, width);
	for (j = 0; j < width; j++) {
		cell = unquote(s->fld[j]);
		if (*cell == '[' || *cell == '(') {
			cell++;
			if (*cell && strchr("])", cell[strlen(cell) - 1]))
				cell[strlen(cell) - 1] = '\0';
		}
		if (*cell != '\0') {
			free(s->uni[j]);
			if ((s->uni[j] = strdup_or_null(cell)) == NULL)
				return -1;
		}
	}
	return 0;
}

/*
 * The channels: every column but an empty last or first one and the time
 * column, with their names and units (the preamble's where the header
 * has none).  0, or -1 with a message.
 */
static int
find_channels(rail_text *t, const rail_recording_opts *o, struct sniff *s)
{
	int j, k, width = s->width;
	char **hdr = s->hdr, **uni = s->uni, **fld = s->fld;

	/* A trailing delimiter on every line makes an empty last column. */
	strcpy(s->scratch, s->sl[s->first].s);
	split(s->scratch, t->delim, fld, width);
	if (width > 1 && t->delim != ' ' && *fld[width - 1] == '\0' &&
	    (s->hline < 0 || hdr[width - 1] == NULL ||
	    comment_cell(hdr[width - 1])))
		t->drop_last = 1;
	/* An empty first column, unnamed (LMS Test.Lab), is no channel. */
	if (s->lead && (s->hline < 0 || hdr[0] == NULL) &&
	    width - t->drop_last > 1)
		t->drop_first = 1;
	if (choose_time_column(t, o, s->sl, s->first, s->ns, width, s->hline,
	    hdr, uni, &s->ramp, s->scratch, fld) < 0)
		return -1;
	if (t->tcol == 0)
		t->drop_first = 0;
	t->nch = width - t->drop_last - t->drop_first - (t->tcol >= 0);
	if (t->nch < 1)
		return rail_fail("no data column besides the time column");
	if ((t->name = rail_calloc((size_t)t->nch, sizeof *t->name)) == NULL ||
	    (t->unit = rail_calloc((size_t)t->nch, sizeof *t->unit)) == NULL ||
	    (t->bad = rail_calloc((size_t)t->nch, sizeof *t->bad)) == NULL)
		return -1;
	for (j = t->drop_first, k = 0; j < width - t->drop_last; j++) {
		if (j == t->tcol)
			continue;
		if ((hdr[j] && (t->name[k] = strdup_or_null(hdr[j])) == NULL) ||
		    (uni[j] && (t->unit[k] = strdup_or_null(uni[j])) == NULL))
			return -1;
		k++;
	}
	if ((s->npu = apply_pre_units(t, width)) < 0)
		return -1;
	return 0;
}

/* Where the data begin (t->data_off, t->data_lineno): after the line
 * before the first data row.  0, or -1 with a message. */
static int
data_start(rail_text *t, const rail_recording_opts *o, const struct sniff *s)
{
	int i;

	if (s->first > 0) {
		t->data_off = s->sl[s->first - 1].off;
		t->data_lineno = s->sl[s->first - 1].lineno;
		return 0;
	}
	/* The data begin with the first line kept: after --skip and any
	 * blank or comment lines (read again, skipped again). */
	t->data_off = 0;
	t->data_lineno = 0;
	if (!o->skip_set)
		return 0;
	if (fseeko(t->f, 0, SEEK_SET) < 0)
		return rail_fail("cannot rewind: %s", strerror(errno));
	t->lineno = 0;
	for (i = 0; i < o->skip; i++)
		if (read_line(t) <= 0)
			return -1;
	t->data_off = ftello(t->f);
	t->data_lineno = t->lineno;
	return 0;
}

/*
 * The rate (t->fs): the time column's, which must agree with the
 * preamble's, else the preamble's (0: none; --rate then gives it).  A
 * preamble's rate that cannot be used is refused unless --rate is given.
 * 0, or -1 with a message.
 */
static int
settle_rate(rail_text *t, const rail_recording_opts *o)
{
	double col_fs = 0, unc = 0;

	if (t->pre_two[0] != '\0' && !(o->rate > 0))
		return rail_fail("%s", t->pre_two);
	if (t->tcol >= 0) {
		if (measure_rate(t, &col_fs, &unc) < 0 ||
		    rail_text_rewind(t, 0) < 0)
			return -1;
		if (t->pre_fs > 0 && fabs(t->pre_fs - col_fs) > unc +
		    t->pre_unc + 1e-6 * col_fs)
			return rail_fail("the preamble says %.9g Hz, the time "
			    "column %.9g Hz", t->pre_fs, col_fs);
		t->fs = col_fs;
	} else if (t->pre_amb[0] != '\0' && !(o->rate > 0))
		return rail_fail("the preamble's rate '%s' reads two ways (',' "
		    "as a decimal comma or as a thousands separator): give "
		    "--rate", t->pre_amb);
	else if (t->pre_bad[0] != '\0' && !(o->rate > 0))
		return rail_fail("%s", t->pre_bad);
	else
		t->fs = t->pre_fs;
	return 0;
}

/* The note (what was detected, when it is not plain) and the format. */
static void
describe(rail_text *t, const rail_recording_opts *o, const struct sniff *s)
{
	int plain = 1, width = s->width, hline = s->hline;
	char delim = t->delim, dec = t->dec, buf[128];
	const char *dn;

	if (hline > 0 || (hline < 0 && s->first > 0)) {
		/* Lines of the file before the header (blank ones too). */
		snprintf(buf, sizeof buf, "%ld", s->sl[hline >= 0 ? hline :
		    s->first].lineno - 1 - (o->skip_set ? o->skip : 0));
		note(t, strcmp(buf, "1") ? "%s preamble lines" :
		    "%s preamble line", buf);
		plain = 0;
	}
	dn = width == 1 ? "blank" : delim == '\t' ? "tab" : delim == ',' ?
	    "comma" : delim == ';' ? "semicolon" : "blank";
	if (width > 1 && (delim == ';' || dec == ',')) {
		note(t, "%s-separated", dn);
		plain = 0;
	}
	if (dec == ',') {
		note(t, "%s", "decimal comma");
		plain = 0;
	}
	if (s->uline >= 0) {
		note(t, "%s", "a units row");
		plain = 0;
	}
	if (t->tcol >= 0 && (t->tiso || t->texp != 0 || t->have0 ||
	    (s->hdr[t->tcol] && !time_name(s->hdr[t->tcol])))) {
		if (t->tiso)
			snprintf(buf, sizeof buf, "time column %d: ISO 8601 time "
			    "stamps from %.39s", t->tcol + 1, t->origin);
		else
			snprintf(buf, sizeof buf, "time column %d in %s%s",
			    t->tcol + 1, t->texp == -3 ? "ms" : t->texp == -6 ?
			    "us" : t->texp == -9 ? "ns" : "s", t->tinfer ?
			    " (epoch times too large for s)" : "");
		note(t, "%s", buf);
		if (t->have0 && !t->tiso)
			note(t, "epoch times from %s", t->origin);
		plain = 0;
	}
	if (s->ramp) {
		snprintf(buf, sizeof buf, "%d", t->tcol + 1);
		note(t, "time column %s (unnamed, a ramp of step 1/rate)", buf);
		plain = 0;
	}
	if (s->npu > 0) {
		note(t, "%s", "units from the preamble");
		plain = 0;
	}
	if (t->tcol < 0 && t->pre_fs > 0) {
		snprintf(buf, sizeof buf, "rate %.9g Hz from the preamble",
		    t->pre_fs);
		note(t, "%s", buf);
		plain = 0;
	}
	if (t->drop_last) {
		note(t, "%s", "an empty last column");
		plain = 0;
	}
	if (t->drop_first) {
		note(t, "%s", "an empty first column");
		plain = 0;
	}
	if (plain)
		t->note[0] = '\0';
	snprintf(t->fmt, sizeof t->fmt, "text (%s-separated%s%s%s)", dn,
	    dec == ',' ? ", decimal comma" : "", hline >= 0 ? ", header" : "",
	    t->tcol >= 0 ? ", time column" : "");
}

/*
 * Open a text table: its sample read, the reading chosen, its rows, names,
 * channels and rate found in named stages (the file head says how), the
 * handle positioned at the first data row.  NULL with a message; f is
 * closed then.
 */
rail_text *
rail_text_open(FILE *f, const rail_recording_opts *o)
{
	struct sniff s = { 0 };
	rail_text *t;

	if ((t = rail_calloc(1, sizeof *t)) == NULL) {
		fclose(f);
		return NULL;
	}
	t->f = f;
	t->tcol = -1;
	t->pow_k = INT_MIN;
	s.first = s.hline = s.uline = -1;
	if ((t->line = rail_malloc(RAIL_TEXT_MAX_LINE + 2)) == NULL ||
	    (s.scratch = rail_malloc(RAIL_TEXT_MAX_LINE + 2)) == NULL ||
	    (s.fld = rail_malloc((MAX_COLS + 1) * sizeof *s.fld)) == NULL ||
	    (s.sl = rail_calloc(RAIL_TEXT_SNIFF_LINES, sizeof *s.sl)) == NULL)
		goto fail;
	t->cr = cr_line_ends(f);
	if (sample_lines(t, o, &s) < 0 || choose_reading(t, o, &s) < 0 ||
	    find_first_row(t, &s) < 0)
		goto fail;
	find_header(t, &s);
	if (read_preamble(t, s.sl, s.hline >= 0 ? s.hline : s.first,
	    s.fld) < 0 || read_names(t, &s) < 0 ||
	    find_channels(t, o, &s) < 0 || data_start(t, o, &s) < 0 ||
	    rail_text_rewind(t, 0) < 0 || settle_rate(t, o) < 0)
		goto fail;
	describe(t, o, &s);
	sniff_free(&s);
	return t;
fail:
	sniff_free(&s);
	rail_text_close(t);
	return NULL;
}

void
rail_text_close(rail_text *t)
{
	int j;

	if (t == NULL)
		return;
	if (t->f != NULL)
		fclose(t->f);
	for (j = 0; j < t->nch; j++) {
		if (t->name != NULL)
			free(t->name[j]);
		if (t->unit != NULL)
			free(t->unit[j]);
	}
	free(t->name);
	free(t->unit);
	for (j = 0; j < t->npu; j++)
		free(t->pu[j]);
	free(t->pu);
	free(t->bad);
	free(t->fld);
	free(t->line);
	free(t);
}

int
rail_text_channels(const rail_text *t)
{
	return t->nch;
}

double
rail_text_rate(const rail_text *t)
{
	return t->fs;
}

const char *
rail_text_name(const rail_text *t, int ch)
{
	return ch >= 1 && ch <= t->nch ? t->name[ch - 1] : NULL;
}

const char *
rail_text_unit(const rail_text *t, int ch)
{
	return ch >= 1 && ch <= t->nch ? t->unit[ch - 1] : NULL;
}

const char *
rail_text_format(const rail_text *t)
{
	return t->fmt;
}

const char *
rail_text_note(const rail_text *t)
{
	return t->note[0] ? t->note : NULL;
}

const char *
rail_text_warning(const rail_text *t)
{
	return t->warn[0] ? t->warn : NULL;
}

const char *
rail_text_origin(const rail_text *t)
{
	return t->have0 ? t->origin : NULL;
}

off_t
rail_text_offset(const rail_text *t)
{
	return ftello(t->f);
}

int
rail_text_rewind(rail_text *t, int64_t from)
{
	int j;

	if (fseeko(t->f, t->data_off, SEEK_SET) < 0)
		return rail_fail("cannot rewind: %s", strerror(errno));
	t->lineno = t->data_lineno;
	t->row = 0;
	t->watch = from;
	for (j = 0; j < t->nch; j++)
		t->bad[j].row = -1;
	return 0;
}

const char *
rail_text_bad(const rail_text *t, int ch, int64_t *row)
{
	if (ch < 1 || ch > t->nch || t->bad[ch - 1].row < 0)
		return NULL;
	*row = t->bad[ch - 1].row;
	return t->bad[ch - 1].msg;
}

/* A channel's cell that is not a finite number: NaN, the first noted. */
static double
bad_cell(rail_text *t, int c, int col, const char *cell, double v)
{
	struct bad *b = &t->bad[c];

	if (b->row < 0 && t->row >= t->watch) {
		b->row = t->row;
		if (*cell == '\0')
			snprintf(b->msg, sizeof b->msg, "line %ld, column %d: "
			    "empty cell", t->lineno, col + 1);
		else if (isnan(v) || isinf(v))
			snprintf(b->msg, sizeof b->msg, "line %ld, column %d: "
			    "%s sample", t->lineno, col + 1, isnan(v) ? "NaN" :
			    "infinite");
		else
			snprintf(b->msg, sizeof b->msg, "line %ld, column %d: "
			    "'%.40s' is not a number", t->lineno, col + 1, cell);
	}
	return NAN;
}

/*
 * A plain decimal time "[-]digits[.digits]" (the table's decimal mark) as
 * its integer part, exactly (up to 19 digits), and its fraction, both with
 * the sign: 0, or -1 (an exponent, a longer integer part, not a number).
 * Epoch times in ns (1715678100000000000) or in s with 9 decimals have
 * more digits than a double holds; their origin is subtracted from these
 * parts, exactly, before anything is rounded.
 */
static int
split_time(const char *s, char dec, int64_t *ip, double *frac)
{
	char buf[48];
	int neg = 0, n = 0;
	int64_t m = 0;
	double f = 0;

	if (*s == '"')
		s++;
	if (*s == '-' || *s == '+')
		neg = *s++ == '-';
	if (!isdigit((unsigned char)*s) && !(*s == dec &&
	    isdigit((unsigned char)s[1])))
		return -1;
	for (; isdigit((unsigned char)*s); s++) {
		if (m > (INT64_MAX - 9) / 10)
			return -1;
		m = m * 10 + (*s - '0');
	}
	if (*s == dec) {
		buf[n++] = '0';
		buf[n++] = '.';
		for (s++; isdigit((unsigned char)*s); s++)
			if (n < (int)sizeof buf - 1)
				buf[n++] = *s;
		buf[n] = '\0';
		if (n > 2 && fast_decimal(buf, '.', &f) < 0 &&
		    rail_parse_double(buf, &f) < 0)
			return -1;
	}
	if (*s == '"')
		s++;
	if (*s != '\0')
		return -1;
	*ip = neg ? -m : m;
	*frac = neg ? -f : f;
	return 0;
}

/*
 * The time of cell s in seconds from the first row's (from the first
 * stamp when ISO): the difference of the printed decimals, exact to the
 * rounding of the fractions (see split_time), when both are plain.
 */
static int
time_cell(rail_text *t, char *s, double *tv)
{
	long dd;
	double sod, v, rel;
	int64_t ip;
	int nd, exact;

	if (t->tiso) {
		if (iso_cell(s, &dd, &sod, &nd) < 0)
			return rail_fail("line %ld, column %d: '%.40s' is not an "
			    "ISO 8601 time", t->lineno, t->tcol + 1, s);
		*tv = (double)(dd - t->day0) * 86400 + (sod - t->sod0);
		t->tres = -nd;
		t->tzero = *tv == 0;
		return 0;
	}
	exact = split_time(s, t->dec, &ip, &v) == 0;
	if (number(s, t->dec, &sod) < 0 || !isfinite(sod))
		return rail_fail("line %ld, column %d: time '%.40s' is not a "
		    "number", t->lineno, t->tcol + 1, s);
	if (!t->torg_set) {
		t->torg_set = exact ? 1 : 2;
		t->torg_int = exact ? ip : 0;
		t->torg_frac = exact ? v : 0;
		t->torg = sod;
	}
	/* Both integer parts of one sign: their difference fits. */
	if (exact && t->torg_set == 1 && (ip >= 0) == (t->torg_int >= 0))
		rel = (double)(ip - t->torg_int) + (v - t->torg_frac);
	else
		rel = sod - t->torg;
	t->tzero = sod == 0;
	t->tres = resolution(s) + t->texp;
	*tv = t->texp == 0 ? rel : rel * tenpow(t, t->texp);
	/* tenpow remembers one power: the resolution's is asked next. */
	return 0;
}

/* A time from the column's origin as the file prints it, for messages. */
static double
file_time(rail_text *t, double tv)
{
	if (t->tiso || !t->torg_set)
		return tv;
	return tv + (t->texp == 0 ? t->torg : t->torg * pow(10, t->texp));
}

/*
 * Whether time tv of the current row, printed coarser than half the step
 * but finer than it (a logger rounding its times to 10 us at 51.2 kHz:
 * steps of 10, 20 and 30 us), lies on the grid of the rate: within half
 * a unit of its last digit of i / rate from the first time, plus half a
 * unit of the first time and the error of the rate's span at row i (none
 * for a rate made whole) and RAIL_TIME_STEP_TOL of the step, and by less
 * than half a step.  A missing sample or a repeated time moves the rows
 * after it a whole step off the grid.
 */
static int
on_grid(rail_text *t, double tv)
{
	double u = t->tzero ? 0 : tenpow(t, t->tres), i = (double)t->row, tol;

	if (!(u < t->dt && u + RAIL_TIME_STEP_TOL * t->dt > 0.5 * t->dt) ||
	    !(t->g_n > 0))
		return 0;
	tol = 0.5 * u + t->g_u0 + (t->g_exact ? 0 : i / t->g_n * t->g_span) +
	    RAIL_TIME_STEP_TOL * t->dt;
	return tol < 0.5 * t->dt && fabs(tv - i * t->dt) <= tol;
}

int
rail_text_next(rail_text *t, double *out)
{
	char **fld = t->fld;
	double v, tv = 0, step, dev, tol, q;
	int k, n, j, c;
	long long miss;

	do {
		if ((k = read_line(t)) <= 0)
			return k;
	} while (blank_or_comment(t->line));
	n = split(t->line, t->delim, fld, t->ncols);
	if (n != t->ncols) {
		if (n == -2)
			return open_quote(t->lineno);
		if (n < 0)
			return rail_fail("line %ld: more than %d cells", t->lineno,
			    t->ncols);
		return rail_fail("line %ld: %d cells, expected %d", t->lineno,
		    n, t->ncols);
	}
	n -= t->drop_last;
	for (j = t->drop_first, c = 0; j < n; j++) {
		if (j == t->tcol) {
			if (time_cell(t, fld[j], &tv) < 0)
				return -1;
			continue;
		}
		if (number(fld[j], t->dec, &v) < 0 || !isfinite(v))
			v = bad_cell(t, c, j, unquote(fld[j]), v);
		out[c++] = v;
	}
	if (t->tcol >= 0) {
		if (t->row > 0 && isfinite(t->dt)) {
			/* The rule: see RAIL_TIME_STEP_TOL in recording.h. */
			step = tv - t->tprev;
			dev = fabs(step - t->dt);
			tol = tenpow(t, t->tres > t->tres_prev ? t->tres :
			    t->tres_prev) + RAIL_TIME_STEP_TOL * t->dt;
			if (tol > 0.5 * t->dt)
				tol = 0.5 * t->dt;
			if ((!(dev <= tol) || !(dev < 0.5 * t->dt)) &&
			    !on_grid(t, tv)) {
				rail_fail("line %ld: time column not evenly spaced "
				    "(step %.9g s, expected %.9g s +- %.3g s)",
				    t->lineno, step, t->dt, tol);
				/* Whole steps missing: a count that fits
				 * (a step of 1e300 s, or nan, is none). */
				q = step / t->dt;
				miss = q >= 1.5 && q < 0x1p62 ? llround(q) - 1 : 0;
				if (miss >= 1 && fabs(step - (double)(miss + 1) *
				    t->dt) <= tol * (double)(miss + 1))
					rail_fail("line %ld: time column not evenly "
					    "spaced (step %.9g s, expected %.9g s "
					    "+- %.3g s): %lld sample%s missing "
					    "after t = %.9g s", t->lineno, step,
					    t->dt, tol, miss, miss > 1 ? "s" : "",
					    file_time(t, t->tprev));
				return -1;
			}
		}
		t->tprev = tv;
		t->tres_prev = t->tres;
	}
	t->row++;
	return 1;
}
