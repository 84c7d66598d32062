/*
 * The keys of a psd block (rail-stream(5), the psd table; railwelch(1)
 * lists them), the one list of them: in the order lib/signal/psdblock.c
 * writes them (railwelch adds speed_mps), each with what the store makes
 * of it (rail-store(5), Layout) and whether it is also an attribute of
 * the record (SPEC §6: its source, channel and span).  ownkeys.c refuses
 * them as a user's keys; lib/store types and copies them by it.
 */
#ifndef RAIL_PSDKEYS_H
#define RAIL_PSDKEYS_H

#include <stddef.h>

typedef enum {
	RAIL_KEY_AUTO,		/* a number when its text reads back the same */
	RAIL_KEY_TEXT,		/* always a string ("2024" is a file's name) */
	RAIL_KEY_NUMBER		/* always a double */
} rail_key_kind;

typedef struct {
	const char *key;
	rail_key_kind kind;
	int record;		/* its place among the record's attributes
				 * (1, 2, ...), or 0 */
} rail_psd_key;

/* Ends with a NULL key. */
extern const rail_psd_key rail_psd_keys[];

/* The psd key key, or NULL. */
const rail_psd_key *rail_psd_key_find(const char *key);
/* The record's attribute i (0-based) in the order they are written, or
 * NULL after the last. */
const char *rail_psd_record_key(size_t i);

#endif
