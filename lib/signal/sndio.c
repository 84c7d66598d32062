/*
 * libsndfile reads sound files through these callbacks (sf_open_virtual)
 * rather than through the descriptor itself.  The only difference is what
 * it is shown of a malformed LIST chunk: libsndfile 1.2's sub-chunk parser
 * (wavlike_subchunk_parse) can loop for ever on a LIST whose sub-chunks
 * are not well formed (its issue #1118), inside sf_open, where no error
 * and no timeout can reach it.  Such a chunk is checked here, before
 * libsndfile sees the file, and its name is read back as "JUNK", the
 * RIFF name for padding, which every reader skips by its size.  The
 * layout walked is the RIFF form of the WAVE specification (Microsoft/IBM
 * Multimedia Programming Interface and Data Specifications 1.0, 1991) and
 * its 64-bit variants RF64/BW64 (EBU Tech 3306, ITU-R BS.2088), whose
 * sizes of 0xFFFFFFFF are given by the ds64 chunk.
 */
#include "sndio.h"

#include <errno.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"

/* Chunks walked at the top level and inside one LIST, at most. */
#define TOP_MAX 4096
#define SUB_MAX 65536

struct walk {
	int fd;
	off_t size;
	int big;		/* RIFX: sizes are big-endian */
};

/* Exactly n bytes at off: 1, or 0 when the file ends first (or on error). */
static int
get(const struct walk *w, off_t off, unsigned char *b, size_t n)
{
	size_t got = 0;
	ssize_t k;

	if (off < 0 || off > w->size || (off_t)n > w->size - off)
		return 0;
	while (got < n) {
		k = pread(w->fd, b + got, n - got, off + (off_t)got);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			return 0;
		got += (size_t)k;
	}
	return 1;
}

static uint32_t
u32(const struct walk *w, const unsigned char *b)
{
	if (w->big)
		return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 |
		    (uint32_t)b[2] << 8 | b[3];
	return (uint32_t)b[3] << 24 | (uint32_t)b[2] << 16 |
	    (uint32_t)b[1] << 8 | b[0];
}

static uint64_t
u64le(const unsigned char *b)
{
	uint64_t v = 0;
	int i;

	for (i = 7; i >= 0; i--)
		v = v << 8 | b[i];
	return v;
}

/* A chunk name: four printable ASCII characters. */
static int
name_ok(const unsigned char *id)
{
	int i;

	for (i = 0; i < 4; i++)
		if (id[i] < 0x20 || id[i] > 0x7e)
			return 0;
	return 1;
}

/*
 * The sub-chunks of a LIST whose data are [start, end): 1 when they are
 * well formed.  Four zero bytes end the list (libsndfile takes the rest
 * as padding); fewer than 8 bytes left over are padding too.
 */
static int
list_ok(const struct walk *w, off_t start, off_t end)
{
	unsigned char h[8];
	off_t off;
	uint32_t n;
	int k;

	if (end > w->size || !get(w, start, h, 4))
		return 0;
	if (!name_ok(h))
		return 0;
	for (off = start + 4, k = 0; end - off >= 8; k++) {
		if (k == SUB_MAX || !get(w, off, h, 8))
			return 0;
		if (memcmp(h, "\0\0\0\0", 4) == 0)
			return 1;
		n = u32(w, h + 4);
		if (!name_ok(h) || (off_t)n > end - off - 8)
			return 0;
		off += 8 + (off_t)n + (n & 1);
	}
	return 1;
}

int
rail_sndio_init(rail_sndio *io, int fd, off_t size)
{
	struct walk w = { fd, size, 0 };
	unsigned char h[28];
	off_t off, end;
	uint64_t ds64_data = 0;
	uint32_t n;
	int rf64, k;

	memset(io, 0, sizeof *io);
	io->fd = fd;
	io->size = size;
	if (!get(&w, 0, h, 12) || memcmp(h + 8, "WAVE", 4) != 0)
		return 0;
	if (memcmp(h, "RIFX", 4) == 0)
		w.big = 1;
	rf64 = memcmp(h, "RF64", 4) == 0 || memcmp(h, "BW64", 4) == 0;
	if (!rf64 && !w.big && memcmp(h, "RIFF", 4) != 0)
		return 0;
	/* A truncated file announces more than it holds: walk what it has. */
	end = size;
	n = u32(&w, h + 4);
	if (!rf64 && n != 0 && n != 0xffffffffu && (off_t)n + 8 < end)
		end = (off_t)n + 8;
	for (off = 12, k = 0; k < TOP_MAX && end - off >= 8; k++) {
		if (!get(&w, off, h, 8) || !name_ok(h))
			break;	/* libsndfile stops at an unknown marker too */
		n = u32(&w, h + 4);
		if (rf64 && memcmp(h, "ds64", 4) == 0 && n >= 24 &&
		    get(&w, off + 8, h + 8, 16))
			ds64_data = u64le(h + 16);
		if (memcmp(h, "data", 4) == 0) {
			uint64_t len = n;

			if (rf64 && n == 0xffffffffu)
				len = ds64_data;
			/* A streamed writer's placeholder: data to the end. */
			if (len == 0 || len == 0xffffffffu ||
			    len > (uint64_t)(end - off - 8))
				break;
			off += 8 + (off_t)len + (off_t)(len & 1);
			continue;
		}
		if (memcmp(h, "LIST", 4) == 0 &&
		    !list_ok(&w, off + 8, off + 8 + (off_t)n)) {
			if (io->nmask == RAIL_SNDIO_MASKS)
				return rail_fail("malformed WAV: more than %d "
				    "broken LIST chunks", RAIL_SNDIO_MASKS);
			io->mask[io->nmask++] = off;
		}
		if ((off_t)n > end - off - 8)
			break;
		off += 8 + (off_t)n + (n & 1);
	}
	return io->nmask;
}

static sf_count_t
vio_len(void *user)
{
	return ((rail_sndio *)user)->size;
}

static sf_count_t
vio_seek(sf_count_t offset, int whence, void *user)
{
	rail_sndio *io = user;
	sf_count_t base;

	switch (whence) {
	case SEEK_SET:
		base = 0;
		break;
	case SEEK_CUR:
		base = io->pos;
		break;
	case SEEK_END:
		base = io->size;
		break;
	default:
		return -1;
	}
	if ((offset > 0 && base > INT64_MAX - offset) || base + offset < 0)
		return -1;
	io->pos = base + offset;
	return io->pos;
}

static sf_count_t
vio_read(void *ptr, sf_count_t count, void *user)
{
	rail_sndio *io = user;
	unsigned char *b = ptr;
	sf_count_t got = 0;
	ssize_t k;
	off_t m, lo, hi;
	int i;

	while (got < count) {
		k = pread(io->fd, b + got, (size_t)(count - got),
		    io->pos + got);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			break;
		got += k;
	}
	for (i = 0; i < io->nmask; i++) {
		m = io->mask[i];
		lo = m > io->pos ? m : io->pos;
		hi = m + 4 < io->pos + got ? m + 4 : io->pos + got;
		for (; lo < hi; lo++)
			b[lo - io->pos] = (unsigned char)"JUNK"[lo - m];
	}
	io->pos += got;
	return got;
}

static sf_count_t
vio_write(const void *ptr, sf_count_t count, void *user)
{
	(void)ptr;
	(void)count;
	(void)user;
	return 0;
}

static sf_count_t
vio_tell(void *user)
{
	return ((rail_sndio *)user)->pos;
}

SF_VIRTUAL_IO rail_sndio_virtual = {
	vio_len, vio_seek, vio_read, vio_write, vio_tell
};
