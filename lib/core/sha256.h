/* SHA-256 (FIPS 180-4), for the provenance of stored records. */
#ifndef RAIL_SHA256_H
#define RAIL_SHA256_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
	uint32_t h[8];
	uint64_t len;
	unsigned char buf[64];
	size_t nbuf;
} rail_sha256;

void rail_sha256_init(rail_sha256 *c);
void rail_sha256_update(rail_sha256 *c, const void *data, size_t n);
/* Finish and write 64 lowercase hex digits and a NUL into hex. */
void rail_sha256_hex(rail_sha256 *c, char hex[65]);
/* Hash a whole file; 0, or -1 with a message. */
int rail_sha256_file(const char *path, char hex[65]);

#ifdef __cplusplus
}
#endif

#endif
