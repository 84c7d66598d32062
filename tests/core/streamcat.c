/* Test helper: read a rail stream and write it back through librail, so that
 * Python tests can check the C reader and writer against numpy. */
#include <stdio.h>

#include "stream.h"

int
main(int argc, char **argv)
{
	rail_reader *r = rail_reader_new(stdin, argc > 1 ? argv[1] : "-");
	rail_block *b;
	int rc;

	while ((rc = rail_reader_next(r, &b)) > 0) {
		if (rail_block_write(stdout, b) < 0) {
			fprintf(stderr, "streamcat: %s\n", rail_error());
			return 1;
		}
		rail_block_free(b);
	}
	if (rc < 0)
		fprintf(stderr, "streamcat: %s\n", rail_error());
	rail_reader_free(r);
	return rc < 0 ? 1 : 0;
}
