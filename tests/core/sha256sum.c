/*
 * sha256sum [-p|-n] [-c CHUNK] FILE...: the SHA-256 of each file as
 * rail_sha256 computes it, fed CHUNK bytes per update (default: the file
 * at once), with the portable code (-p) or the SHA extensions (-n; exit 77
 * when the CPU has none).  For tests/core/sha256_hashlib.py.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sha256.h"
#include "sha256_private.h"

int
main(int argc, char **argv)
{
	int i = 1, impl = RAIL_SHA256_AUTO;
	size_t chunk = 0;

	for (; i < argc && argv[i][0] == '-'; i++) {
		if (strcmp(argv[i], "-p") == 0)
			impl = RAIL_SHA256_PORTABLE;
		else if (strcmp(argv[i], "-n") == 0)
			impl = RAIL_SHA256_SHANI;
		else if (strcmp(argv[i], "-c") == 0 && i + 1 < argc)
			chunk = strtoul(argv[++i], NULL, 10);
		else
			return 2;
	}
	if (rail_sha256_select(impl) < 0)
		return 77;
	for (; i < argc; i++) {
		FILE *f = fopen(argv[i], "rb");
		unsigned char *buf;
		size_t n, off, k;
		long len;
		rail_sha256 c;
		char hex[65];

		if (f == NULL || fseek(f, 0, SEEK_END) < 0 ||
		    (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) < 0)
			return 1;
		n = (size_t)len;
		if ((buf = malloc(n + 1)) == NULL ||
		    fread(buf, 1, n, f) != n)
			return 1;
		fclose(f);
		rail_sha256_init(&c);
		for (off = 0; off < n || (n == 0 && off == 0); off += k) {
			k = chunk == 0 || chunk > n - off ? n - off : chunk;
			rail_sha256_update(&c, buf + off, k);
			if (k == 0)
				break;
		}
		rail_sha256_hex(&c, hex);
		printf("%s\n", hex);
		free(buf);
	}
	return 0;
}
