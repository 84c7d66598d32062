/* digest.c: the digest of a table's content (digest.h). */
#include "digest.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "sha256.h"

static void
put_u64(rail_sha256 *c, uint64_t v)
{
	unsigned char b[8];
	int i;

	for (i = 0; i < 8; i++)
		b[i] = (unsigned char)(v >> (8 * i));
	rail_sha256_update(c, b, sizeof b);
}

void
rail_table_digest(const rail_block *b, char hex[65])
{
	rail_sha256 c;
	size_t j, i, nc = rail_block_ncols(b), n = rail_block_nrows(b);

	rail_sha256_init(&c);
	put_u64(&c, nc);
	put_u64(&c, n);
	for (j = 0; j < nc; j++) {
		const char *name = rail_block_column_name(b, j);
		const double *v = rail_block_column(b, j);

		put_u64(&c, strlen(name));
		rail_sha256_update(&c, name, strlen(name));
		for (i = 0; i < n; i++) {
			double d = isnan(v[i]) ? NAN : v[i];
			uint64_t u;

			memcpy(&u, &d, sizeof u);
			put_u64(&c, u);
		}
	}
	rail_sha256_hex(&c, hex);
}
