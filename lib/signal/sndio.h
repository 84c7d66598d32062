/*
 * libsndfile's view of a recording: its virtual I/O over a descriptor,
 * with the metadata chunks that make libsndfile's header parser loop
 * (libsndfile issue #1118) masked, so that no child process, signal or
 * timer is needed to open a sound file safely.  Private to librail.
 */
#ifndef RAIL_SNDIO_H
#define RAIL_SNDIO_H

#include <sys/types.h>

#include "sndload.h"

/* At most this many LIST chunks are masked; a file with more is refused. */
#define RAIL_SNDIO_MASKS 16

typedef struct {
	int fd;			/* not owned */
	off_t size, pos;
	int nmask;
	off_t mask[RAIL_SNDIO_MASKS];	/* offsets of masked chunk ids */
} rail_sndio;

/*
 * Prepare io for fd (a regular file of size bytes).  For a RIFF, RIFX,
 * RF64 or BW64 WAVE file, the top-level chunks are walked; a LIST chunk
 * whose sub-chunks are not well formed (a name that is not four printable
 * characters, a sub-chunk that overruns the LIST or the file) is shown to
 * libsndfile as a JUNK chunk of the same size, which it skips: only the
 * text metadata of that chunk is lost.  Returns the number of chunks
 * masked, or -1 with a message.
 */
int rail_sndio_init(rail_sndio *io, int fd, off_t size);

/* The callbacks for sf_open_virtual (user data: a rail_sndio). */
extern SF_VIRTUAL_IO rail_sndio_virtual;

#endif
