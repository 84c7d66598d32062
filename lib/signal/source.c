/*
 * A recording opened with its options (source.h): channels, calibration,
 * the span, the pass-by or pass-bys.
 */
#include "source.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "passage.h"
#include "rail.h"

struct rail_source {
	rail_recording *r;
	const rail_source_opts *o;
	int *chn;			/* the channels by number, or NULL */
	double *scale;
	char (*unit)[RAIL_CAL_UNIT_SIZE];
	int64_t first, last;		/* the span of one record */
	int64_t *pa, *pb;		/* the pass-bys, with o->passages */
	size_t np;
	int64_t nread;			/* frames read in the span */
	int ended;
	char label[32];
};

void
rail_source_opts_init(rail_source_opts *o)
{
	memset(o, 0, sizeof *o);
	rail_recording_opts_init(&o->read);
}

static void RAIL_PRINTF(2, 3)
warn(const rail_source *s, const char *fmt, ...)
{
	va_list ap;
	char *msg;
	int n;

	if (s->o->warn == NULL)
		return;
	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0 || (msg = rail_malloc((size_t)n + 1)) == NULL) {
		/* A warning lost to memory is not worth failing for. */
		rail_error_clear();
		return;
	}
	va_start(ap, fmt);
	vsnprintf(msg, (size_t)n + 1, fmt, ap);
	va_end(ap);
	s->o->warn(s->o->warn_arg, msg);
	free(msg);
}

/* A channel name as a record component, or -1: none, too long, or one
 * shaped like another channel's "chN". */
static int
clean_name(const char *name, char *out, size_t size)
{
	size_t i, n;

	if (name == NULL || *name == '\0' || (n = strlen(name)) >= size)
		return -1;
	for (i = 0; i < n; i++)
		out[i] = isalnum((unsigned char)name[i]) ||
		    strchr("_.-+", name[i]) != NULL ? name[i] : '_';
	out[n] = '\0';
	if (out[0] == '.' || (out[0] == 'c' && out[1] == 'h' &&
	    strspn(out + 2, "0123456789") == n - 2))
		return -1;
	return 0;
}

/* The number of the channel named name (as given, or as a record name
 * spells it), or 0. */
static int
channel_named(const rail_recording *r, const char *name)
{
	int k, nch = rail_recording_channels(r);
	const char *nm;
	char cl[64];

	for (k = 1; k <= nch; k++)
		if ((nm = rail_recording_channel_name(r, k)) != NULL &&
		    (strcmp(nm, name) == 0 || (clean_name(nm, cl, sizeof cl) ==
		    0 && strcmp(cl, name) == 0)))
			return k;
	return 0;
}

/* The channel numbers of o->chan for s->r (names looked up in its
 * header), in s->chn. */
static int
channel_numbers(rail_source *s)
{
	const rail_source_opts *o = s->o;
	size_t i, j;
	int k;

	if ((s->chn = rail_malloc(o->nchan * sizeof *s->chn)) == NULL)
		return -1;
	for (i = 0; i < o->nchan; i++) {
		s->chn[i] = o->chan[i];
		if (o->chan[i] != 0)
			continue;
		if (o->chan_name == NULL || o->chan_name[i] == NULL)
			return rail_fail("channel %zu of %zu: no number and no "
			    "name", i + 1, o->nchan);
		if ((k = channel_named(s->r, o->chan_name[i])) == 0)
			return rail_fail("no channel named '%s'",
			    o->chan_name[i]);
		s->chn[i] = k;
		for (j = 0; j < i; j++)
			if (s->chn[j] == k)
				return rail_fail("--channel: channel %d is given "
				    "twice", k);
	}
	return 0;
}

/* The channels chosen and calibrated. */
static int
select_channels(rail_source *s)
{
	static const rail_calibration none;
	const rail_source_opts *o = s->o;
	size_t nsel;

	if (o->nchan > 0 && channel_numbers(s) < 0)
		return -1;
	if (rail_recording_select(s->r, s->chn, o->nchan, NULL, 0) < 0)
		return -1;
	nsel = rail_recording_nselected(s->r);
	s->scale = rail_calloc(nsel, sizeof *s->scale);
	s->unit = rail_calloc(nsel, sizeof *s->unit);
	if (s->scale == NULL || s->unit == NULL)
		return -1;
	if (rail_calibrate(s->r, o->cal != NULL ? o->cal : &none, nsel,
	    s->scale, s->unit) < 0 ||
	    rail_recording_select(s->r, s->chn, o->nchan, s->scale, nsel) < 0)
		return -1;
	return 0;
}

/*
 * The frame at t >= 0 seconds.  Beyond 2^62 frames (no recording is that
 * long) it saturates: llround of a value outside int64_t is undefined.
 */
static int64_t
frame_at(double t, double fs)
{
	double f = t * fs;

	if (!(f < 0x1p62))
		return (int64_t)1 << 62;
	return (int64_t)llround(f);
}

/* The span of o->start_s, o->end_s, then the pass-by or pass-bys. */
static int
gate(rail_source *s)
{
	const rail_source_opts *o = s->o;
	double fs = rail_recording_rate(s->r);
	int64_t frames = rail_recording_frames(s->r);

	s->first = frame_at(o->start_s, fs);
	s->last = o->has_end ? frame_at(o->end_s, fs) : -1;
	if (frames == 0)
		return rail_fail("no samples");
	if (frames >= 0 && s->first >= frames)
		return rail_fail("--start %g s is beyond the end (%.6g s)",
		    o->start_s, (double)frames / fs);
	if (frames >= 0 && s->last > frames)
		warn(s, "--end %g s is beyond the end of the recording "
		    "(%.6g s)", o->end_s, (double)frames / fs);
	if (rail_recording_gate(s->r, s->first, s->last) < 0)
		return -1;
	if (o->passage && rail_recording_passage(s->r, &s->first,
	    &s->last) < 0)
		return -1;
	if (o->passages && rail_recording_passages(s->r, &s->pa, &s->pb,
	    &s->np) < 0)
		return -1;
	return 0;
}

rail_source *
rail_source_open(const char *path, const rail_source_opts *o)
{
	rail_source *s;
	double fs, native;

	if ((s = rail_calloc(1, sizeof *s)) == NULL)
		return NULL;
	s->o = o;
	if ((s->r = rail_recording_open(path, &o->read)) == NULL) {
		free(s);
		return NULL;
	}
	rail_recording_tolerate_nonfinite(s->r, o->tolerate_nonfinite);
	fs = rail_recording_rate(s->r);
	native = rail_recording_native_rate(s->r);
	if (rail_recording_note(s->r) != NULL)
		warn(s, "read as %s", rail_recording_note(s->r));
	if (rail_recording_warning(s->r) != NULL)
		warn(s, "%s", rail_recording_warning(s->r));
	if (o->read.rate > 0 && native > 0 && native != fs)
		warn(s, "--rate %.9g Hz replaces the file's own rate %.9g Hz",
		    fs, native);
	if (select_channels(s) < 0 || gate(s) < 0) {
		rail_source_close(s);
		return NULL;
	}
	return s;
}

void
rail_source_close(rail_source *s)
{
	if (s == NULL)
		return;
	rail_recording_close(s->r);
	free(s->chn);
	free(s->scale);
	free(s->unit);
	free(s->pa);
	free(s->pb);
	free(s);
}

rail_recording *
rail_source_recording(const rail_source *s)
{
	return s->r;
}

double
rail_source_scale(const rail_source *s, size_t j)
{
	return s->scale[j];
}

const char *
rail_source_unit(const rail_source *s, size_t j)
{
	return s->unit[j];
}

size_t
rail_source_nspans(const rail_source *s)
{
	return s->o->passages ? s->np : 1;
}

int
rail_source_span(rail_source *s, size_t k, int64_t *first, int64_t *last,
    const char **label)
{
	s->nread = 0;
	s->ended = 0;
	*label = NULL;
	if (s->o->passages) {
		if (k >= s->np)
			return rail_fail("no pass-by %zu (of %zu)", k + 1, s->np);
		snprintf(s->label, sizeof s->label, "t%07.1f",
		    (double)s->pa[k] / rail_recording_rate(s->r));
		if (rail_recording_gate(s->r, s->pa[k], s->pb[k]) < 0)
			return -1;
		s->first = s->pa[k];
		s->last = s->pb[k];
		*label = s->label;
	} else if (k > 0)
		return rail_fail("no span %zu (of 1)", k + 1);
	*first = s->first;
	*last = s->last;
	return 0;
}

/* A text table's end, known now: nothing read, or less than asked for. */
static int
text_end(rail_source *s)
{
	const rail_source_opts *o = s->o;
	double fs = rail_recording_rate(s->r);

	if (s->nread == 0 && s->first > 0)
		return rail_fail("--start %g s is beyond the end (%.6g s)",
		    o->start_s, (double)rail_recording_position(s->r) / fs);
	if (s->nread == 0)
		return rail_fail("no samples");
	if (!o->passage && !o->passages && s->last > s->first + s->nread)
		warn(s, "--end %g s is beyond the end of the recording "
		    "(%.6g s)", o->end_s, (double)(s->first + s->nread) / fs);
	return 0;
}

long
rail_source_read(rail_source *s, double *const *chan, size_t max)
{
	long got = rail_recording_read(s->r, chan, max);

	if (got > 0)
		s->nread += got;
	else if (got == 0 && !s->ended && rail_recording_frames(s->r) < 0) {
		s->ended = 1;
		if (text_end(s) < 0)
			return -1;
	}
	return got;
}

void
rail_source_record_name(const rail_source *s, const char *stem, int ch,
    char *buf, size_t size)
{
	const rail_recording *r = s->r;
	char a[64], b[64];
	int k, nch = rail_recording_channels(r);

	snprintf(buf, size, "%s/ch%d", stem, ch);
	if (clean_name(rail_recording_channel_name(r, ch), a, sizeof a) < 0)
		return;
	for (k = 1; k <= nch; k++) {
		if (k == ch)
			continue;
		if (clean_name(rail_recording_channel_name(r, k), b,
		    sizeof b) < 0 || strcmp(a, b) == 0)
			return;
	}
	if ((size_t)snprintf(buf, size, "%s/%s", stem, a) >= size)
		snprintf(buf, size, "%s/ch%d", stem, ch);
}
