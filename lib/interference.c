/* interference.c: placeholder until the model issue lands (same signatures). */
#include "model.h"

int rail_predict(const rail_params *p, double speed, double spacing_m,
    double flo, double fhi, rail_prediction **out, size_t *n)
{ (void)p; (void)speed; (void)spacing_m; (void)flo; (void)fhi; *out = NULL; *n = 0;
  return rail_fail("not implemented yet"); }
