/* One prediction across a campaign (track.h). */
#include "track.h"

#include <math.h>

int
rail_same_track(int kind_a, double spacing_a, double freq_a, int kind_b,
    double spacing_b, double freq_b)
{
	if (kind_a != kind_b)
		return 0;
	if (!(fabs(spacing_a - spacing_b) <= 1e-3) &&
	    !(isnan(spacing_a) && isnan(spacing_b)))
		return 0;
	return fabs(freq_a - freq_b) <= RAIL_TRACK_REL * fmax(fabs(freq_a),
	    fabs(freq_b));
}

int
rail_int_of(double v)
{
	return isfinite(v) && fabs(v) < 1e6 ? (int)v : 0;
}
