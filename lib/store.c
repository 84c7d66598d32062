/* store.c: placeholder until the store issue lands (same signatures). */
#include "store.h"

int
rail_store_put_record(const char *store, const rail_block *psd, char *name,
    size_t namesz)
{
	(void)psd; (void)name; (void)namesz;
	return rail_fail("%s: the store is not implemented yet", store);
}

int
rail_store_put_table(const char *store, const rail_block *b)
{
	(void)b;
	return rail_fail("%s: the store is not implemented yet", store);
}

int
rail_store_records(const char *store, char ***names, size_t *n)
{
	*names = NULL;
	*n = 0;
	return rail_fail("%s: the store is not implemented yet", store);
}

rail_block *
rail_store_get(const char *store, const char *record, const char *table)
{
	(void)record; (void)table;
	rail_fail("%s: the store is not implemented yet", store);
	return NULL;
}
