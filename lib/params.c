/* params.c: placeholder until the model issue lands (same signatures). */
#include "model.h"

int rail_data_path(const char *name, char *buf, size_t size)
{ (void)buf; (void)size; return rail_fail("%s: not implemented yet", name); }
int rail_params_default(rail_params *p)
{ (void)p; return rail_fail("model parameters: not implemented yet"); }
int rail_params_load(rail_params *p, const char *path)
{ (void)p; return rail_fail("%s: not implemented yet", path); }
int rail_params_set(rail_params *p, const char *assignment)
{ (void)p; return rail_fail("%s: not implemented yet", assignment); }
int rail_params_check(const rail_params *p)
{ (void)p; return rail_fail("not implemented yet"); }
int rail_layout_load(rail_layout *l, const char *file_or_preset)
{ (void)l; return rail_fail("%s: not implemented yet", file_or_preset); }
void rail_layout_free(rail_layout *l) { (void)l; }
int rail_layout_spacings(const rail_layout *l, double max_m, double **sp, size_t *n)
{ (void)l; (void)max_m; *sp = NULL; *n = 0; return rail_fail("not implemented yet"); }
