/*
 * The choice of SHA-256 code, for the tests that check each against an
 * independent hash: not installed, not part of librail's interface.
 */
#ifndef RAIL_SHA256_PRIVATE_H
#define RAIL_SHA256_PRIVATE_H

enum { RAIL_SHA256_AUTO = -1, RAIL_SHA256_PORTABLE = 0,
    RAIL_SHA256_SHANI = 1 };
/*
 * Hash with impl from now on (AUTO: the SHA extensions where the CPU has
 * them); the code chosen, or -1 when the CPU cannot run it (nothing
 * changed).  Process-wide: for tests, before any hashing.
 */
int rail_sha256_select(int impl);

#endif
