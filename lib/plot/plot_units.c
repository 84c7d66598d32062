/*
 * Units in the pictures' text: an axis's word and unit for a column or
 * metadata key, and a unit's exponents as superscripts, the one style of
 * every axis title (m² s⁻⁴ Hz⁻¹, m N⁻¹).
 */
#include "plot_private.h"

#include <stdio.h>
#include <string.h>

/* A unit in the picture's text: "m2 s-4 Hz-1" with its exponents as
 * superscripts (m² s⁻⁴ Hz⁻¹), real text that a search finds. */
void
rail_plot_unit_text(const char *u, char *buf, size_t size)
{
	static const char *const sup[10] = {
		"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074", "\u2075",
		"\u2076", "\u2077", "\u2078", "\u2079"
	};
	size_t len = 0;
	const char *p;

	buf[0] = '\0';
	while (*u != '\0' && len + 16 < size) {
		if (*u == ' ') {
			buf[len++] = *u++;
			continue;
		}
		for (p = u; *p != '\0' && *p != ' ' && !(*p == '-' ||
		    (*p >= '0' && *p <= '9')); p++)
			buf[len++] = *p;
		/* An exponent after a unit's letters. */
		for (; p > u && len + 8 < size && (*p == '-' ||
		    (*p >= '0' && *p <= '9')); p++)
			len += (size_t)snprintf(buf + len, size - len, "%s",
			    *p == '-' ? "\u207b" : sup[*p - '0']);
		for (; *p != '\0' && *p != ' '; p++)
			if (len + 8 < size)
				buf[len++] = *p;
		u = p;
	}
	buf[len] = '\0';
}

/* An axis's word for a column or metadata key, as the HTML report's
 * pictures say it ("Speed (km/h)", "Frequency (Hz)"); other keys as they
 * are. */
const char *
rail_plot_key_word(const char *k)
{
	static const char *const w[][2] = {
		{ "speed_mps", "Speed" }, { "freq_hz", "Frequency" },
		{ "pred_hz", "Predicted frequency" },
		{ "prominence_db", "Prominence" }, { "level_db", "Level" },
		{ "start_s", "Start" },
	};
	size_t i;

	for (i = 0; i < sizeof w / sizeof w[0]; i++)
		if (strcmp(k, w[i][0]) == 0)
			return w[i][1];
	return k;
}

/* A unit for a metadata key from its suffix (SPEC: SI everywhere). */
const char *
rail_plot_key_unit(const char *k)
{
	size_t n = strlen(k);

	/* A speed is drawn in km/h, as rail engineers read it and the HTML
	 * report shows it (the column stays speed_mps). */
	if (n > 4 && strcmp(k + n - 4, "_mps") == 0)
		return "km/h";
	if (n > 3 && strcmp(k + n - 3, "_hz") == 0)
		return "Hz";
	if (n > 2 && strcmp(k + n - 2, "_s") == 0)
		return "s";
	if (n > 2 && strcmp(k + n - 2, "_m") == 0)
		return "m";
	return "1";
}
