/* recname.c: record names on disk (recname.h). */
#include "recname.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "rail.h"
#include "sha256.h"
#include "utf8.h"

/* One component (n bytes at p) escaped into q; the bytes written. */
static size_t
escape_component(const char *p, size_t n, char *q)
{
	return rail_escape_n(p, n, RAIL_ESC_DISK, q);
}

/*
 * A component of m bytes at q (escaped) cut to fit max bytes with the
 * suffix "~" and 16 hex digits of its digest; the new length.  The cut
 * falls before a character or an escape, never inside one.
 */
static size_t
shorten(char *q, size_t m, size_t max)
{
	rail_sha256 c;
	char hex[65];
	size_t keep = max - 17, i = 0, k;

	rail_sha256_init(&c);
	rail_sha256_update(&c, q, m);
	rail_sha256_hex(&c, hex);
	while (i < m) {
		unsigned char b = (unsigned char)q[i];

		k = b == '%' ? 3 : b >= 0x80 ?
		    rail_utf8_seq((const unsigned char *)q + i, m - i) : 1;
		if (k == 0)
			k = 1;
		if (i + k > keep)
			break;
		i += k;
	}
	q[i] = '~';
	memcpy(q + i + 1, hex, 16);
	return i + 17;
}

char *
rail_record_file(const char *name)
{
	size_t n = strlen(name), m;
	char *out = rail_malloc(3 * n + 24), *q = out;
	const char *p = name, *e;

	if (out == NULL)
		return NULL;
	for (;;) {
		int last;

		e = strchr(p, '/');
		last = e == NULL;
		if (last)
			e = p + strlen(p);
		m = escape_component(p, (size_t)(e - p), q);
		if (m + (last ? 3 : 0) > RAIL_RECNAME_COMPONENT_MAX)
			m = shorten(q, m, RAIL_RECNAME_COMPONENT_MAX -
			    (last ? 3 : 0));
		q += m;
		if (last)
			break;
		*q++ = '/';
		p = e + 1;
	}
	strcpy(q, ".h5");
	return out;
}
