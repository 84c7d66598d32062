/*
 * One prediction across the records of a campaign, as the pictures draw
 * it (one line, one label) and railreport follows it: the same kind, the
 * same spacing within 1 mm (or both without one), and frequencies within
 * 3 % -- the speed moves an interference by about 0.3 % from 10 to
 * 100 m/s, while two predictions of one spacing and kind lie tens of
 * percent apart.  Not the order: the unwrapped phase that counts n can
 * give one interference n = 3 at one speed and n = 4 at another (see
 * match.c).  Not installed.
 */
#ifndef RAIL_TRACK_H
#define RAIL_TRACK_H

#define RAIL_TRACK_REL 0.03

int rail_same_track(int kind_a, double spacing_a, double freq_a, int kind_b,
    double spacing_b, double freq_b);

/* A table's integer (order, kind): 0 when it is not a finite number of
 * reasonable size (no undefined cast). */
int rail_int_of(double v);

#endif
