/* The order of record names (names.h). */
#include "names.h"

#include <ctype.h>
#include <string.h>

int
rail_namecmp(const char *a, const char *b)
{
	const unsigned char *p = (const unsigned char *)a;
	const unsigned char *q = (const unsigned char *)b;

	while (*p != '\0' && *q != '\0') {
		if (isdigit(*p) && isdigit(*q)) {
			const unsigned char *pe, *qe;
			size_t lp, lq;
			int c;

			/* Leading zeros do not make a number larger. */
			while (*p == '0' && isdigit(p[1]))
				p++;
			while (*q == '0' && isdigit(q[1]))
				q++;
			for (pe = p; isdigit(*pe); pe++)
				;
			for (qe = q; isdigit(*qe); qe++)
				;
			lp = (size_t)(pe - p);
			lq = (size_t)(qe - q);
			if (lp != lq)
				return lp < lq ? -1 : 1;
			if ((c = memcmp(p, q, lp)) != 0)
				return c;
			p = pe;
			q = qe;
			continue;
		}
		if (*p != *q)
			return *p < *q ? -1 : 1;
		p++;
		q++;
	}
	if (*p != *q)
		return *p < *q ? -1 : 1;
	/* Equal but for leading zeros: fall back on the bytes. */
	return strcmp(a, b);
}
