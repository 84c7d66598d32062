/*
 * A pipe cannot be rewound, and libsndfile, the text reader's time column
 * scan and --passage all need to read their input again.  stdin is
 * therefore copied, but only after its first bytes have shown that it is
 * something the readers take (a text table, or a sound format libsndfile
 * recognises by its opening bytes): an endless stream of zeros is refused
 * after 4 KiB, not after it has filled the disk.  A WAV file's header
 * gives its length, and the copy stops there, so that a recording
 * followed by anything (`cat run.wav /dev/zero`) is read as the recording.
 * The copy lives in $TMPDIR, unlinked at once, and is bounded.
 */
#include "spool.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rail.h"
#include "sha256.h"

int
rail_spool_start(rail_spool *sp, int in)
{
	ssize_t k;

	sp->in = in;
	sp->nhead = 0;
	while (sp->nhead < sizeof sp->head) {
		k = read(in, sp->head + sp->nhead, sizeof sp->head - sp->nhead);
		if (k < 0 && errno == EINTR)
			continue;
		if (k < 0)
			return rail_fail("read error: %s", strerror(errno));
		if (k == 0)
			break;
		sp->nhead += (size_t)k;
	}
	return 0;
}

static int
starts(const unsigned char *b, size_t n, size_t at, const char *s)
{
	size_t len = strlen(s);

	return n >= at + len && memcmp(b + at, s, len) == 0;
}

int
rail_spool_sound_magic(const unsigned char *b, size_t n, const char **name)
{
	static const struct { size_t at; const char *s, *name; } t[] = {
		{ 8, "WAVE", "WAV" },	/* after RIFF, RIFX, RF64, BW64 */
		{ 0, "fLaC", "FLAC" },
		{ 0, "OggS", "Ogg" },
		{ 0, "caff", "CAF" },
		{ 0, ".snd", "AU" },
		{ 0, "dns.", "AU" },
		{ 0, "NIST_1A", "NIST" },
		{ 0, "Creative Voice File", "VOC" },
		{ 0, " paf", "PAF" },
		{ 0, "fap ", "PAF" },
		{ 0, "2BIT", "AVR" },
		{ 0, "PVF1", "PVF" },
		{ 0, "MATLAB 5.0 MAT-file", "MAT5" },
		{ 0, "Extended Instrument:", "XI" },
		{ 0, "ALaw", "WVE" },
		{ 0, "ID3", "MPEG" },
	};
	static const unsigned char ircam[][4] = {
		{ 0x64, 0xa3, 0x01, 0x00 }, { 0x00, 0x01, 0xa3, 0x64 },
		{ 0x64, 0xa3, 0x02, 0x00 }, { 0x00, 0x02, 0xa3, 0x64 },
		{ 0x64, 0xa3, 0x03, 0x00 }, { 0x00, 0x03, 0xa3, 0x64 },
		{ 0x64, 0xa3, 0x04, 0x00 }, { 0x00, 0x04, 0xa3, 0x64 },
	};
	size_t i;

	*name = NULL;
	for (i = 0; i < sizeof t / sizeof t[0]; i++) {
		if (!starts(b, n, t[i].at, t[i].s))
			continue;
		if (t[i].at == 8 && !starts(b, n, 0, "RIFF") &&
		    !starts(b, n, 0, "RIFX") && !starts(b, n, 0, "RF64") &&
		    !starts(b, n, 0, "BW64"))
			continue;
		*name = t[i].name;
		return 1;
	}
	if (starts(b, n, 0, "riff") && n >= 16)
		*name = "W64";
	else if (starts(b, n, 0, "FORM") && (starts(b, n, 8, "AIFF") ||
	    starts(b, n, 8, "AIFC") || starts(b, n, 8, "8SVX") ||
	    starts(b, n, 8, "16SV")))
		*name = "AIFF";
	else if (n >= 2 && b[0] == 0xf0 && b[1] == 0x7e)
		*name = "SDS";
	else if (n >= 2 && b[0] == 0xff && (b[1] & 0xe0) == 0xe0)
		*name = "MPEG";
	for (i = 0; *name == NULL && i < sizeof ircam / sizeof ircam[0]; i++)
		if (n >= 4 && memcmp(b, ircam[i], 4) == 0)
			*name = "IRCAM";
	return *name != NULL;
}

/* The length a RIFF/RIFX WAVE header announces, or -1 (none, or RF64). */
static int64_t
riff_length(const unsigned char *b, size_t n)
{
	uint32_t len;

	if (n < 12 || memcmp(b + 8, "WAVE", 4) != 0)
		return -1;
	if (memcmp(b, "RIFF", 4) == 0)
		len = (uint32_t)b[7] << 24 | (uint32_t)b[6] << 16 |
		    (uint32_t)b[5] << 8 | b[4];
	else if (memcmp(b, "RIFX", 4) == 0)
		len = (uint32_t)b[4] << 24 | (uint32_t)b[5] << 16 |
		    (uint32_t)b[6] << 8 | b[7];
	else
		return -1;
	/* Streamed writers leave 0 or all ones until they finish. */
	if (len == 0 || len >= 0x7fffffffu)
		return -1;
	return (int64_t)len + 8 + (len & 1);
}

static int
put(int fd, const unsigned char *b, size_t n)
{
	ssize_t k;

	while (n > 0) {
		if ((k = write(fd, b, n)) < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			return rail_fail("cannot copy stdin to a temporary "
			    "file: %s", k < 0 ? strerror(errno) : "no space");
		b += k;
		n -= (size_t)k;
	}
	return 0;
}

int
rail_spool_finish(rail_spool *sp, int64_t max, int *out, char sha[65])
{
	const char *dir = getenv("TMPDIR");
	unsigned char buf[65536];
	const unsigned char *src;
	rail_sha256 c;
	int64_t need, total;
	size_t want, n;
	ssize_t k;
	char *path;
	int fd;

	if (max <= 0)
		max = RAIL_SPOOL_MAX_DEFAULT;
	if (dir == NULL || *dir == '\0')
		dir = "/tmp";
	if ((path = rail_malloc(strlen(dir) + 32)) == NULL)
		return -1;
	sprintf(path, "%s/railtools-stdin-XXXXXX", dir);
	if ((fd = mkstemp(path)) < 0) {
		rail_fail("cannot make a temporary file for stdin in %s "
		    "(TMPDIR): %s", dir, strerror(errno));
		free(path);
		return -1;
	}
	unlink(path);
	free(path);
	need = riff_length(sp->head, sp->nhead);
	n = sp->nhead;
	if (need >= 0 && (int64_t)n > need)
		n = (size_t)need;
	rail_sha256_init(&c);
	total = 0;
	for (;;) {
		if (total + (int64_t)n > max) {
			close(fd);
			return rail_fail("stdin holds more than %lld bytes, the "
			    "bound of its copy; give the recording as a file",
			    (long long)max);
		}
		src = total == 0 ? sp->head : buf;
		rail_sha256_update(&c, src, n);
		if (put(fd, src, n) < 0) {
			close(fd);
			return -1;
		}
		total += (int64_t)n;
		if (sp->nhead < sizeof sp->head || (need >= 0 && total >= need))
			break;
		want = sizeof buf;
		if (need >= 0 && need - total < (int64_t)want)
			want = (size_t)(need - total);
		while ((k = read(sp->in, buf, want)) < 0 && errno == EINTR)
			;
		if (k < 0) {
			close(fd);
			return rail_fail("read error: %s", strerror(errno));
		}
		if (k == 0)
			break;
		n = (size_t)k;
	}
	if (lseek(fd, 0, SEEK_SET) != 0) {
		close(fd);
		return rail_fail("temporary file: %s", strerror(errno));
	}
	rail_sha256_hex(&c, sha);
	*out = fd;
	return 0;
}
