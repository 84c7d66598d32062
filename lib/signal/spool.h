/*
 * Standard input made rewindable: its first bytes are looked at before
 * anything is copied, and only what the format needs is then copied, up
 * to a bound, to an unlinked file in $TMPDIR.  Private to librail.
 */
#ifndef RAIL_SPOOL_H
#define RAIL_SPOOL_H

#include <stddef.h>
#include <stdint.h>

#define RAIL_SPOOL_HEAD 4096
/* The default bound of a copy of stdin, in bytes (32 GiB). */
#define RAIL_SPOOL_MAX_DEFAULT ((int64_t)32 << 30)

typedef struct {
	int in;
	unsigned char head[RAIL_SPOOL_HEAD];
	size_t nhead;		/* bytes of head read (fewer: input ended) */
} rail_spool;

/* Read the first bytes of descriptor in into sp->head. */
int rail_spool_start(rail_spool *sp, int in);

/*
 * 1 when b (n bytes) starts like a sound file libsndfile reads from its
 * first bytes (WAV, RF64, W64, AIFF, AU, CAF, FLAC, Ogg, ...), with its
 * name in *name.
 */
int rail_spool_sound_magic(const unsigned char *b, size_t n,
    const char **name);

/*
 * Copy the input (its head, then the rest) to an unlinked temporary file
 * in $TMPDIR (/tmp when unset), hashing it on the way, and give its
 * descriptor, rewound.  A RIFF/RIFX WAVE file is copied up to the end its
 * header announces (what follows is not read); anything else to the end
 * of the input.  More than max bytes (0: RAIL_SPOOL_MAX_DEFAULT) fail.
 */
int rail_spool_finish(rail_spool *sp, int64_t max, int *fd, char sha[65]);

#endif
