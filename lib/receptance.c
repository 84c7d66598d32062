/* receptance.c: placeholder until the model issue lands (same signatures). */
#include "model.h"

int rail_poles(const rail_params *p, double f_hz, double speed, double complex k[4])
{ (void)p; (void)f_hz; (void)speed; (void)k; return rail_fail("not implemented yet"); }
int rail_receptance(const rail_params *p, double f_hz, double speed,
    const double *xi, size_t n, double complex *H)
{ (void)p; (void)f_hz; (void)speed; (void)xi; (void)n; (void)H; return rail_fail("not implemented yet"); }
