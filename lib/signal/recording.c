/*
 * Readers for recordings: libsndfile for sound files, a strict parser for
 * text tables.  Both produce interleaved frames of every channel in a
 * bounded buffer; rail_recording_read then selects, calibrates, checks and
 * takes statistics of the channels wanted (chanstat.c).
 */
#include "recording.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sndload.h"
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include "chanstat.h"
#include "rail.h"
#include "quantity.h"
#include "sndio.h"
#include "spool.h"
#include "stream.h"
#include "textread.h"
#include "utf8.h"

enum { K_SOUND, K_TEXT };

/* Interleaved values held at a time, whatever the number of channels. */
#define RAW_VALUES 65536u
#define SNIFF 4096

struct rail_recording {
	int kind;
	int fd;			/* the file (libsndfile reads it through io);
				 * -1 once the text reader's FILE owns it */
	SNDFILE *sf;
	SF_INFO info;
	rail_sndio io;		/* libsndfile reads through it */
	char fmt[160];
	int nch;
	double fs;
	int64_t frames;
	int full_scale;
	int has_sha;
	char sha[65];
	off_t fsize;

	int *sel;
	double *scale;
	size_t nsel;
	struct cstat *st;

	int64_t g0, g1, pos;
	double native_fs;	/* the file's own rate (0: none) */
	int tolerant;		/* NaN/Inf delivered as 0, not an error */
	int dirty;		/* frames were read since the open */
	double *ibuf;
	size_t icap;		/* frames */
	float *fbuf;		/* icap frames of a float file, or NULL */

	rail_text *text;
};

static int
is_text(const unsigned char *b, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (b[i] < 0x20 && b[i] != '\t' && b[i] != '\n' &&
		    b[i] != '\r' && b[i] != '\f')
			return 0;
	return 1;
}

/*
 * Whether the n bytes at b are text but for a few NUL bytes (one in 64 at
 * most; nine in ten of the others ASCII, so that binary data is not taken
 * for text): a text table with a NUL byte in its first SNIFF bytes, as
 * the text reader reports one further on.  0, or -1 with that message.
 */
static int
text_nul(const unsigned char *b, size_t n)
{
	size_t i, ascii = 0, nul = 0, at = n, start = 0;
	long line = 1;
	int lf = memchr(b, '\n', n) != NULL;

	for (i = 0; i < n; i++) {
		if (b[i] == '\0') {
			if (nul++ == 0)
				at = i;
			continue;
		}
		if (!is_text(b + i, 1))
			return 0;
		ascii += b[i] < 0x80;
		if (at == n && (b[i] == '\n' || (!lf && b[i] == '\r'))) {
			line++;
			start = i + 1;
		}
	}
	if (nul == 0 || 64 * nul > n || 10 * ascii < 9 * (n - nul))
		return 0;
	return rail_fail("line %ld: a NUL byte at byte %zu of the line (not a "
	    "text table)", line, at - start + 1);
}

/* ---- text (lib/signal/textread.c) ---- */

static int
text_open(rail_recording *r, const rail_recording_opts *o)
{
	FILE *f;

	if ((f = fdopen(r->fd, "r")) == NULL)
		return rail_fail("%s", strerror(errno));
	r->fd = -1;
	if ((r->text = rail_text_open(f, o)) == NULL)
		return -1;
	r->nch = rail_text_channels(r->text);
	r->native_fs = rail_text_rate(r->text);
	if (o->rate > 0)
		r->fs = o->rate;
	else if (r->native_fs > 0)
		r->fs = r->native_fs;
	else
		return rail_fail("no sample rate: give --rate, or a time column "
		    "(named t or time, or --time-column), or a preamble line "
		    "'Sample rate: 10 kHz'%s%s",
		    rail_text_warning(r->text) ? "; " : "",
		    rail_text_warning(r->text) ? rail_text_warning(r->text) : "");
	r->frames = -1;
	snprintf(r->fmt, sizeof r->fmt, "%s", rail_text_format(r->text));
	return 0;
}

/* ---- sound files ---- */

/*
 * libsndfile shortens the data of a truncated file silently, but notes in
 * its log "data : DECLARED (should be ACTUAL)".  Placeholder sizes of
 * streamed writers (0 or all ones) are not truncation.
 */
static int
truncated(rail_recording *r)
{
	char log[8192], *p;
	long long declared, actual;

	log[0] = '\0';
	sf_command(r->sf, SFC_GET_LOG_INFO, log, sizeof log);
	for (p = log; p != NULL && *p != '\0'; p = strchr(p, '\n'), p = p ? p + 1 : p) {
		if (sscanf(p, "data : %lld (should be %lld)", &declared,
		    &actual) != 2)
			continue;
		if (declared == 0 || declared == 0xffffffffLL ||
		    declared == 0x7fffffffLL || declared == -1 ||
		    actual >= declared)
			continue;
		return rail_fail("truncated: the header announces %lld bytes of "
		    "data, the file holds %lld", declared, actual);
	}
	return 0;
}

/*
 * The lossy encodings libsndfile decodes: perceptual coders, speech
 * codecs, ADPCM and G.711 companding all change the spectrum (their error
 * depends on the signal), so none is a measurement format.  NULL: not
 * lossy.
 */
static const char *
lossy(int format)
{
	static const struct { int sub; const char *name; } t[] = {
		{ SF_FORMAT_VORBIS, "Vorbis" },
		{ SF_FORMAT_OPUS, "Opus" },
		{ SF_FORMAT_MPEG_LAYER_I, "MPEG Layer I" },
		{ SF_FORMAT_MPEG_LAYER_II, "MPEG Layer II" },
		{ SF_FORMAT_MPEG_LAYER_III, "MPEG Layer III (MP3)" },
		{ SF_FORMAT_GSM610, "GSM 6.10" },
		{ SF_FORMAT_IMA_ADPCM, "IMA ADPCM" },
		{ SF_FORMAT_MS_ADPCM, "Microsoft ADPCM" },
		{ SF_FORMAT_VOX_ADPCM, "OKI/Dialogic ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_16, "NMS ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_24, "NMS ADPCM" },
		{ SF_FORMAT_NMS_ADPCM_32, "NMS ADPCM" },
		{ SF_FORMAT_G721_32, "G.721 ADPCM" },
		{ SF_FORMAT_G723_24, "G.723 ADPCM" },
		{ SF_FORMAT_G723_40, "G.723 ADPCM" },
		{ SF_FORMAT_ULAW, "u-law" },
		{ SF_FORMAT_ALAW, "A-law" },
	};
	size_t i;

	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if ((format & SF_FORMAT_SUBMASK) == t[i].sub)
			return t[i].name;
	if ((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG)
		return "MPEG";
	return NULL;
}

/*
 * The layer of an MPEG audio stream from its first frame header (ISO/IEC
 * 11172-3, 2.4.1.3), after an ID3v2 tag (10 bytes, a 28-bit "syncsafe"
 * size, and 10 more for a footer) when there is one.
 */
static const char *
mpeg_name(const unsigned char *b, size_t n)
{
	static const char *layer[] = { "MPEG", "MPEG Layer III (MP3)",
	    "MPEG Layer II", "MPEG Layer I" };
	size_t at = 0;

	if (n >= 10 && memcmp(b, "ID3", 3) == 0)
		at = 10 + ((size_t)(b[6] & 0x7f) << 21 |
		    (size_t)(b[7] & 0x7f) << 14 | (size_t)(b[8] & 0x7f) << 7 |
		    (b[9] & 0x7f)) + (b[5] & 0x10 ? 10 : 0);
	if (at + 2 > n || b[at] != 0xff || (b[at + 1] & 0xe0) != 0xe0)
		return layer[0];
	return layer[(b[at + 1] >> 1) & 3];
}

static int
sound_open(rail_recording *r, const unsigned char *head, size_t n)
{
	SF_FORMAT_INFO fi;
	char major[64] = "?", sub[64] = "?";
	const char *codec, *name;

	/*
	 * MPEG is refused before libsndfile opens it: its decoder
	 * (libmpg123) prints its notes on stderr.
	 */
	if (rail_spool_sound_magic(head, n, &name) && strcmp(name, "MPEG") == 0)
		return rail_fail("%s audio is lossy, not a measurement "
		    "format: convert the recording to WAV or FLAC",
		    mpeg_name(head, n));
	if (rail_sndio_init(&r->io, r->fd, r->fsize) < 0)
		return -1;
	memset(&r->info, 0, sizeof r->info);
	r->sf = sf_open_virtual(&rail_sndio_virtual, SFM_READ, &r->info, &r->io);
	if (r->sf == NULL && text_nul(head, n) == 0)
		return rail_fail("not a sound file or a text table "
		    "(libsndfile: %s)", sf_strerror(NULL));
	if (r->sf == NULL)
		return -1;
	if ((codec = lossy(r->info.format)) != NULL)
		return rail_fail("%s audio is lossy, not a measurement "
		    "format: convert the recording to WAV or FLAC", codec);
	if (truncated(r) < 0)
		return -1;
	if (r->info.channels < 1 || r->info.samplerate < 1)
		return rail_fail("%d channels at %d Hz", r->info.channels,
		    r->info.samplerate);
	r->nch = r->info.channels;
	r->fs = r->native_fs = r->info.samplerate;
	r->frames = r->info.frames;
	r->full_scale = 1;
	fi.format = r->info.format & SF_FORMAT_TYPEMASK;
	if (sf_command(NULL, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0)
		snprintf(major, sizeof major, "%s", fi.name);
	fi.format = r->info.format & SF_FORMAT_SUBMASK;
	if (sf_command(NULL, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0)
		snprintf(sub, sizeof sub, "%s", fi.name);
	snprintf(r->fmt, sizeof r->fmt, "%s, %s", major, sub);
	return 0;
}

/* ---- common ---- */

/* stdin, copied once its first bytes show a format the readers take. */
static int
open_stdin(rail_recording *r, const rail_recording_opts *o)
{
	rail_spool sp;
	const char *name;

	if (rail_spool_start(&sp, STDIN_FILENO) < 0)
		return -1;
	if (sp.nhead == 0)
		return rail_fail("empty input");
	if (rail_utf16_bom(sp.head, sp.nhead))
		return rail_fail("%s", RAIL_UTF16_MSG);
	if (!is_text(sp.head, sp.nhead) &&
	    !rail_spool_sound_magic(sp.head, sp.nhead, &name))
		return text_nul(sp.head, sp.nhead) < 0 ? -1 :
		    rail_fail("not a sound file or a text table (its first "
		    "bytes are not those of a sound format; from stdin only "
		    "formats with a signature are read)");
	if (rail_spool_finish(&sp, o->stdin_max, &r->fd, r->sha) < 0)
		return -1;
	r->has_sha = 1;
	return 0;
}

void
rail_recording_opts_init(rail_recording_opts *o)
{
	memset(o, 0, sizeof *o);
}

rail_recording *
rail_recording_open(const char *path, const rail_recording_opts *o)
{
	rail_recording *r;
	unsigned char head[SNIFF];
	struct stat sb;
	ssize_t n;

	if ((r = rail_calloc(1, sizeof *r)) == NULL)
		return NULL;
	r->fd = -1;
	r->g1 = -1;
	if (strcmp(path, "-") == 0) {
		if (open_stdin(r, o) < 0)
			goto fail;
	} else if ((r->fd = open(path, O_RDONLY)) < 0) {
		rail_fail("%s", strerror(errno));
		goto fail;
	}
	if (fstat(r->fd, &sb) == 0)
		r->fsize = sb.st_size;
	if (S_ISDIR(sb.st_mode)) {
		rail_fail("is a directory");
		goto fail;
	}
	if ((n = pread(r->fd, head, sizeof head, 0)) < 0) {
		rail_fail("%s", strerror(errno));
		goto fail;
	}
	if (n == 0) {
		rail_fail("empty %s", strcmp(path, "-") == 0 ? "input" : "file");
		goto fail;
	}
	if (rail_utf16_bom(head, (size_t)n)) {
		rail_fail("%s", RAIL_UTF16_MSG);
		goto fail;
	}
	if (is_text(head, (size_t)n)) {
		r->kind = K_TEXT;
		if (text_open(r, o) < 0)
			goto fail;
	} else {
		r->kind = K_SOUND;
		if (sound_open(r, head, (size_t)n) < 0)
			goto fail;
		if (o->rate > 0)
			r->fs = o->rate;
	}
	/* Frames and times stay exact int64_t/double products below this. */
	if (!(r->fs > 0 && r->fs <= RAIL_RATE_MAX)) {
		rail_fail("sample rate %g Hz: at most %g Hz", r->fs,
		    RAIL_RATE_MAX);
		goto fail;
	}
	r->icap = RAW_VALUES / (size_t)r->nch;
	if (r->icap == 0)
		r->icap = 1;
	if ((r->ibuf = rail_malloc(r->icap * (size_t)r->nch *
	    sizeof *r->ibuf)) == NULL)
		goto fail;
	/*
	 * Float samples are read as they are stored and widened here: the
	 * same values as sf_readf_double gives (float to double is exact),
	 * without libsndfile's small bounce buffer.
	 */
	if (r->kind == K_SOUND &&
	    (r->info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_FLOAT &&
	    (r->fbuf = rail_malloc(r->icap * (size_t)r->nch *
	    sizeof *r->fbuf)) == NULL)
		goto fail;
	if (rail_recording_select(r, NULL, 0, NULL, 0) < 0)
		goto fail;
	return r;
fail:
	rail_recording_close(r);
	return NULL;
}

void
rail_recording_close(rail_recording *r)
{
	if (r == NULL)
		return;
	if (r->sf != NULL)
		sf_close(r->sf);
	rail_text_close(r->text);
	if (r->fd >= 0)
		close(r->fd);
	free(r->ibuf);
	free(r->fbuf);
	free(r->sel);
	free(r->scale);
	free(r->st);
	free(r);
}

int
rail_recording_channels(const rail_recording *r)
{
	return r->nch;
}

double
rail_recording_rate(const rail_recording *r)
{
	return r->fs;
}

int64_t
rail_recording_frames(const rail_recording *r)
{
	return r->frames;
}

const char *
rail_recording_format(const rail_recording *r)
{
	return r->fmt;
}

int
rail_recording_full_scale(const rail_recording *r)
{
	return r->full_scale;
}

int
rail_recording_stated_full_scale(const rail_recording *r, double *v,
    char *si, size_t size)
{
	const char *c, *p;
	char buf[128], *end;
	double x, f;
	size_t n;

	if (r->kind != K_SOUND || r->sf == NULL ||
	    (c = sf_get_string(r->sf, SF_STR_COMMENT)) == NULL ||
	    (p = strstr(c, "full_scale=")) == NULL)
		return 0;
	p += strlen("full_scale=");
	n = strcspn(p, ",;\n");
	if (n >= sizeof buf)
		return 0;
	memcpy(buf, p, n);
	buf[n] = '\0';
	x = strtod(buf, &end);
	if (end == buf || !isfinite(x) || !(x > 0))
		return 0;
	while (*end == ' ')
		end++;
	if (*end == '\0') {
		snprintf(si, size, "1");
		f = 1;
	} else if (rail_signal_unit(end, &f, si, size) < 0) {
		rail_error_clear();
		return 0;
	}
	*v = x * f;
	return 1;
}

const char *
rail_recording_sha256(const rail_recording *r)
{
	return r->has_sha ? r->sha : NULL;
}

int
rail_recording_select(rail_recording *r, const int *ch, size_t nch,
    const double *scale, size_t nscale)
{
	int *sel;
	double *sc;
	struct cstat *st;
	size_t j, n = ch != NULL ? nch : (size_t)r->nch;

	if (n == 0)
		return rail_fail("no channel selected");
	if (nscale > 1 && nscale != n)
		return rail_fail("%zu scale factors for %zu channels", nscale, n);
	for (j = 0; ch != NULL && j < n; j++)
		if (ch[j] < 1 || ch[j] > r->nch)
			return rail_fail("no channel %d (the recording has %d)",
			    ch[j], r->nch);
	sel = rail_malloc(n * sizeof *sel);
	sc = rail_malloc(n * sizeof *sc);
	st = rail_calloc(n, sizeof *st);
	if (sel == NULL || sc == NULL || st == NULL) {
		free(sel);
		free(sc);
		free(st);
		return -1;
	}
	for (j = 0; j < n; j++) {
		sel[j] = ch != NULL ? ch[j] : (int)j + 1;
		sc[j] = nscale == 0 ? 1 : scale[nscale == 1 ? 0 : j];
		rail_chanstat_reset(&st[j]);
	}
	free(r->sel);
	free(r->scale);
	free(r->st);
	r->sel = sel;
	r->scale = sc;
	r->st = st;
	r->nsel = n;
	return 0;
}

size_t
rail_recording_nselected(const rail_recording *r)
{
	return r->nsel;
}

int
rail_recording_selected(const rail_recording *r, size_t j)
{
	return r->sel[j];
}

/* d[i] = f[i], exactly. */
static void
widen(double *restrict d, const float *restrict f, size_t n)
{
	size_t i = 0;

#ifdef __SSE2__
	for (; i + 4 <= n; i += 4) {
		__m128 v = _mm_loadu_ps(f + i);

		_mm_storeu_pd(d + i, _mm_cvtps_pd(v));
		_mm_storeu_pd(d + i + 2, _mm_cvtps_pd(_mm_movehl_ps(v, v)));
	}
#endif
	for (; i < n; i++)
		d[i] = f[i];
}

/* Raw interleaved frames into dst: the count, 0 at the end, or -1. */
static long
fill_raw(rail_recording *r, double *dst, size_t want)
{
	sf_count_t got;
	size_t i;
	int k;

	if (r->kind == K_SOUND) {
		r->dirty = 1;
		if (r->fbuf != NULL) {
			got = sf_readf_float(r->sf, r->fbuf, (sf_count_t)want);
			if (got > 0)
				widen(dst, r->fbuf, (size_t)got * (size_t)r->nch);
		} else
			got = sf_readf_double(r->sf, dst, (sf_count_t)want);
		if (got < 0 || sf_error(r->sf) != SF_ERR_NO_ERROR)
			return rail_fail("read error (damaged file?): %s",
			    sf_strerror(r->sf));
		if (got == 0 && r->frames >= 0 && r->pos < r->frames)
			return rail_fail("truncated: the header announces %lld "
			    "frames, the data end after %lld",
			    (long long)r->frames, (long long)r->pos);
		return (long)got;
	}
	for (i = 0; i < want; i++) {
		k = rail_text_next(r->text, dst + i * (size_t)r->nch);
		if (k < 0)
			return -1;
		if (k == 0)
			break;
		r->pos++;
	}
	r->pos -= (int64_t)i;	/* the caller advances pos */
	return (long)i;
}

int
rail_recording_gate(rail_recording *r, int64_t first, int64_t last)
{
	size_t j;
	int64_t skip;
	long got;

	if (first < 0)
		first = 0;
	for (j = 0; j < r->nsel; j++)
		rail_chanstat_reset(&r->st[j]);
	r->g0 = first;
	r->g1 = last;
	if (r->kind == K_SOUND) {
		if (r->frames >= 0 && first > r->frames)
			first = r->frames;
		if (first == r->pos && !r->dirty)
			return 0;
		r->dirty = 1;
		if (sf_seek(r->sf, first, SEEK_SET) == first) {
			r->pos = first;
			return 0;
		}
		if (sf_seek(r->sf, 0, SEEK_SET) != 0)
			return rail_fail("cannot seek (damaged file?): %s",
			    sf_strerror(r->sf));
		r->pos = 0;
	} else if (rail_text_rewind(r->text, first) < 0)
		return -1;
	else
		r->pos = 0;
	while (r->pos < first) {
		skip = first - r->pos;
		if (skip > (int64_t)r->icap)
			skip = (int64_t)r->icap;
		if ((got = fill_raw(r, r->ibuf, (size_t)skip)) < 0)
			return -1;
		if (got == 0)
			break;
		r->pos += got;
	}
	return 0;
}

/*
 * A NaN or Inf among the n samples of selected channel j (raw values
 * in[i * stride], delivered values out[i]): an error (-1), or when
 * tolerant the first one is noted and the channel's non-finite values are
 * delivered as 0 (1).  0: none (finite sums that overflowed).
 */
static int
nonfinite(rail_recording *r, size_t j, const double *in, size_t stride,
    double *out, size_t n)
{
	struct cstat *st = &r->st[j];
	size_t i;
	double v;
	int found = 0;

	for (i = 0; i < n; i++) {
		v = in[i * stride];
		if (isfinite(v))
			continue;
		if (!r->tolerant && r->kind == K_TEXT &&
		    rail_recording_bad_cell(r, j) != NULL)
			return rail_fail("%s", rail_recording_bad_cell(r, j));
		if (!r->tolerant)
			return rail_fail("channel %d: %s at sample %lld "
			    "(t = %.6f s)", r->sel[j], isnan(v) ? "NaN" : "Inf",
			    (long long)(r->pos + (int64_t)i),
			    (double)(r->pos + (int64_t)i) / r->fs);
		if (st->bad < 0) {
			st->bad = r->pos + (int64_t)i;
			st->badnan = isnan(v);
		}
		out[i] = 0;
		found = 1;
	}
	return found;
}

long
rail_recording_read(rail_recording *r, double *const *chan, size_t max)
{
	size_t want = max, i, j, nch = (size_t)r->nch, n;
	long got;
	const double *in;
	double *raw, *out, k, tol;
	struct cstat *st;
	struct bsums bs;
	int direct, bad;

	if (r->g1 >= 0 && r->pos >= r->g1)
		return 0;
	if (want > r->icap)
		want = r->icap;
	if (r->g1 >= 0 && (int64_t)want > r->g1 - r->pos)
		want = (size_t)(r->g1 - r->pos);
	/* One channel of one: read straight into the caller's buffer. */
	direct = nch == 1 && r->nsel == 1;
	raw = direct ? chan[0] : r->ibuf;
	if ((got = fill_raw(r, raw, want)) <= 0)
		return got;
	n = (size_t)got;
	for (j = 0; j < r->nsel; j++) {
		in = raw + (r->sel[j] - 1);
		out = chan[j];
		k = r->scale[j];
		st = &r->st[j];
		if (st->n == 0)
			st->shift = in[0] * k;
		if (direct)
			rail_chanstat_sums_contig(in, n, k, st->shift, &bs);
		else
			rail_chanstat_sums_strided(in, nch, n, k, st->shift, out,
			    &bs);
		if ((isfinite(bs.s1) && isfinite(bs.s2)) ||
		    (bad = nonfinite(r, j, in, nch, out, n)) == 0) {
			st->s1 += bs.s1;
			st->s2 += bs.s2;
		} else if (bad < 0)
			return -1;
		st->n += got;
		tol = RAIL_CLIP_LEVEL_TOL * fmax(fabs(bs.vmax), fabs(bs.vmin));
		if (bs.vmax >= st->hi2 - tol || bs.vmin <= st->lo2 + tol)
			rail_chanstat_extremes(st, in, nch, n, r->pos, tol);
		/* In place, once the raw samples have been looked at. */
		if (direct && k != 1)
			for (i = 0; i < n; i++)
				out[i] *= k;
	}
	r->pos += got;
	return got;
}

int64_t
rail_recording_position(const rail_recording *r)
{
	return r->pos;
}

double
rail_recording_progress(const rail_recording *r)
{
	off_t at;

	if (r->kind == K_SOUND && r->frames > 0)
		return (double)r->pos / (double)r->frames;
	if (r->kind == K_TEXT && r->fsize > 0 &&
	    (at = rail_text_offset(r->text)) >= 0)
		return (double)at / (double)r->fsize;
	return -1;
}

void
rail_recording_stats(const rail_recording *r, size_t j,
    rail_channel_stats *out)
{
	rail_chanstat_get(&r->st[j], r->scale[j], r->full_scale, out);
}

void
rail_recording_tolerate_nonfinite(rail_recording *r, int on)
{
	r->tolerant = on;
}

double
rail_recording_native_rate(const rail_recording *r)
{
	return r->native_fs;
}

void
rail_recording_span(const rail_recording *r, int64_t *first, int64_t *last)
{
	*first = r->g0;
	*last = r->g1;
}

const char *
rail_recording_channel_name(const rail_recording *r, int ch)
{
	return r->kind == K_TEXT ? rail_text_name(r->text, ch) : NULL;
}

const char *
rail_recording_channel_unit(const rail_recording *r, int ch)
{
	return r->kind == K_TEXT ? rail_text_unit(r->text, ch) : NULL;
}

const char *
rail_recording_note(const rail_recording *r)
{
	return r->kind == K_TEXT ? rail_text_note(r->text) : NULL;
}

const char *
rail_recording_warning(const rail_recording *r)
{
	return r->kind == K_TEXT ? rail_text_warning(r->text) : NULL;
}

const char *
rail_recording_time_origin(const rail_recording *r)
{
	return r->kind == K_TEXT ? rail_text_origin(r->text) : NULL;
}

const char *
rail_recording_bad_cell(const rail_recording *r, size_t j)
{
	int64_t row;

	if (r->kind != K_TEXT || j >= r->nsel)
		return NULL;
	return rail_text_bad(r->text, r->sel[j], &row);
}
