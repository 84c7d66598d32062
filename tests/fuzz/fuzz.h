/*
 * Shared by the fuzz targets: each defines LLVMFuzzerTestOneInput, which
 * libFuzzer drives (-Dfuzz=true, clang) and replay.c replays over the seed
 * corpus and the regression inputs in every build.  A broken property
 * aborts with a message, so both libFuzzer and the replay test see it.
 */
#ifndef RAIL_FUZZ_H
#define RAIL_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_ASSERT(cond, ...) do { \
	if (!(cond)) { \
		fprintf(stderr, "%s:%d: property failed: %s: ", __FILE__, \
		    __LINE__, #cond); \
		fprintf(stderr, __VA_ARGS__); \
		fputc('\n', stderr); \
		abort(); \
	} \
} while (0)

/* The input as a file (some parsers take a path): its path, rewritten
 * for each input and removed at exit. */
const char *fuzz_file(const uint8_t *data, size_t size);

#endif
