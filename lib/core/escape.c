/* escape.c: %XX escaping (escape.h). */
#include "escape.h"

#include <string.h>

#include "rail.h"
#include "utf8.h"

static const char hexdig[] = "0123456789ABCDEF";

static int
disk_safe(unsigned char c, size_t i)
{
	return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
	    (c >= '0' && c <= '9') || c == '_' || c == '+' || c == '-' ||
	    (c == '.' && i > 0);
}

size_t
rail_escape_n(const char *s, size_t n, unsigned how, char *out)
{
	const unsigned char *p = (const unsigned char *)s;
	size_t i, k, m = 0;

	for (i = 0; i < n; i += k) {
		unsigned char c = p[i];
		int esc;

		k = 1;
		if (c >= 0x80) {
			k = rail_utf8_seq(p + i, n - i);
			esc = k == 0 && (how & (RAIL_ESC_NOT_UTF8 |
			    RAIL_ESC_DISK));
			if (k == 0)
				k = 1;
			/* A C1 control or a bidirectional override: every
			 * byte of it (a record's file keeps its name's). */
			else if (!(how & RAIL_ESC_DISK) &&
			    rail_cp_unsafe(rail_utf8_value(p + i, k)))
				esc = 1;
		} else if (how & RAIL_ESC_DISK)
			esc = !disk_safe(c, i);
		else
			esc = c < 0x20 || c == 0x7f ||
			    (c == '%' && (how & RAIL_ESC_PERCENT)) ||
			    (c == ' ' && i == 0 &&
			    (how & (RAIL_ESC_LEAD | RAIL_ESC_EDGE))) ||
			    (c == ' ' && i + 1 == n && (how & RAIL_ESC_EDGE));
		if (esc && out != NULL) {
			size_t j;

			for (j = 0; j < k; j++) {
				out[m++] = '%';
				out[m++] = hexdig[p[i + j] >> 4];
				out[m++] = hexdig[p[i + j] & 15];
			}
		} else if (esc) {
			m += 3 * k;
		} else {
			if (out != NULL)
				memcpy(out + m, p + i, k);
			m += k;
		}
	}
	return m;
}

char *
rail_escape(const char *s, unsigned how)
{
	size_t n = strlen(s);
	char *out = rail_malloc(3 * n + 1);

	if (out != NULL)
		out[rail_escape_n(s, n, how, out)] = '\0';
	return out;
}

static int
hexval(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

void
rail_unescape(char *s)
{
	char *q = s;
	int h, l;

	for (; *s; s++) {
		if (*s == '%' && (h = hexval(s[1])) >= 0 &&
		    (l = hexval(s[2])) >= 0 && (h | l) != 0) {
			*q++ = (char)(h << 4 | l);
			s += 2;
		} else
			*q++ = *s;
	}
	*q = '\0';
}
