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
			 * the page's own text after it; a byte that is not
			 * UTF-8 (a file name in Latin-1) would make the whole
			 * document not well-formed, and U+FFFE, U+FFFF are
			 * not XML characters either. */
			p = (const unsigned char *)s;
			k = rail_utf8_seq(p, strnlen(s, 4));
			if (k == 0 || (*p < 0x20 && *s != '\t' && *s != '\n'))
				fputs("\xef\xbf\xbd", f);
			else if (k == 1)
				fputc(*s, f);
			else {
				unsigned long c = rail_utf8_value(p, k);

				if (rail_cp_unsafe(c) || c == 0xfffe ||
				    c == 0xffff)
					fputs("\xef\xbf\xbd", f);
				else
					fwrite(s, 1, k, f);
				s += k - 1;
			}
		}
}
