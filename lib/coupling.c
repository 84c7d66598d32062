/* coupling.c: placeholder until the model issue lands (same signatures). */
#include "model.h"

int rail_model_rail_accel_psd(const rail_params *p, double speed,
    const double *f_hz, size_t n, double *psd)
{ (void)p; (void)speed; (void)f_hz; (void)n; (void)psd; return rail_fail("not implemented yet"); }
