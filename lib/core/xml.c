/* Text in XML (xml.h). */
#include "xml.h"

#include <string.h>

#include "utf8.h"

void
rail_xml_escape(FILE *f, const char *s)
{
	const unsigned char *p;
	size_t k;

	for (; *s != '\0'; s++)
		switch (*s) {
		case '&':
			fputs("&amp;", f);
			break;
		case '<':
			fputs("&lt;", f);
			break;
		case '>':
			fputs("&gt;", f);
			break;
		case '"':
			fputs("&quot;", f);
			break;
		case '\'':
			fputs("&#39;", f);
			break;
		default:
			/* Control characters have no place in XML 1.0; a C1
			 * control or a bidirectional override would reorder
			 * the page's own text after it. */
			p = (const unsigned char *)s;
			k = *p >= 0x80 ? rail_utf8_seq(p, strnlen(s, 4)) : 1;
			if (*p < 0x20 && *s != '\t' && *s != '\n')
				fputs("\xef\xbf\xbd", f);
			else if (k >= 2 && rail_cp_unsafe(rail_utf8_value(p,
			    k))) {
				fputs("\xef\xbf\xbd", f);
				s += k - 1;
			} else
				fputc(*s, f);
		}
}
