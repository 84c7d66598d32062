/*
 * Text from the data inside XML and HTML (the SVG of railreport, the
 * <title> and <desc> railplot writes into its SVG): & < > " ' as entities,
 * control characters, which XML 1.0 cannot hold, and C1 controls and
 * bidirectional formatting characters (rail_cp_unsafe), which would
 * reorder the text around them, as U+FFFD.  Not installed.
 */
#ifndef RAIL_XML_H
#define RAIL_XML_H

#include <stdio.h>

void rail_xml_escape(FILE *f, const char *s);

#endif
