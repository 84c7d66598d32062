#include "rail.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rail_config.h"

static _Thread_local char errbuf[1024];

const char *
rail_error(void)
{
	return errbuf;
}

int
rail_fail(const char *fmt, ...)
{
	char tmp[sizeof errbuf];
	va_list ap;

	/* Through a copy: callers may pass rail_error() as an argument. */
	va_start(ap, fmt);
	vsnprintf(tmp, sizeof tmp, fmt, ap);
	va_end(ap);
	memcpy(errbuf, tmp, sizeof errbuf);
	return -1;
}

void
rail_error_prefix(const char *prefix)
{
	char tmp[sizeof errbuf];
	size_t n = strlen(prefix);

	/* Truncation keeps the prefix, which names the file. */
	if (n > sizeof tmp - 3)
		n = sizeof tmp - 3;
	memcpy(tmp, prefix, n);
	memcpy(tmp + n, ": ", 2);
	memcpy(tmp + n + 2, errbuf, sizeof tmp - n - 2);
	tmp[sizeof tmp - 1] = '\0';
	memcpy(errbuf, tmp, sizeof errbuf);
}

void
rail_error_clear(void)
{
	errbuf[0] = '\0';
}

void *
rail_malloc(size_t n)
{
	void *p = malloc(n ? n : 1);

	if (p == NULL)
		rail_fail("out of memory (%zu bytes)", n);
	return p;
}

void *
rail_calloc(size_t count, size_t size)
{
	void *p = calloc(count ? count : 1, size ? size : 1);

	if (p == NULL)
		rail_fail("out of memory (%zu x %zu bytes)", count, size);
	return p;
}

void *
rail_realloc(void *p, size_t n)
{
	void *q = realloc(p, n ? n : 1);

	if (q == NULL)
		rail_fail("out of memory (%zu bytes)", n);
	return q;
}

char *
rail_strdup(const char *s)
{
	char *p = strdup(s ? s : "");

	if (p == NULL)
		rail_fail("out of memory");
	return p;
}

const char *
rail_version(void)
{
	return RAIL_VERSION;
}
