/*
 * libsndfile through dlopen(3) at its first use (sndload.h).  The
 * library is opened once per process (pthread_once: readers may start in
 * several threads) and never closed; every function librail calls is
 * looked up then, so that a library without one of them is refused
 * whole, with a message, rather than failing later.
 */
#include "sndload.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "rail.h"

/* The real functions (the macros of sndload.h are not wanted here). */
#undef sf_open
#undef sf_open_virtual
#undef sf_close
#undef sf_command
#undef sf_error
#undef sf_strerror
#undef sf_format_check
#undef sf_get_string
#undef sf_set_string
#undef sf_readf_double
#undef sf_readf_float
#undef sf_writef_double
#undef sf_seek

static struct {
	__typeof__(sf_open) *open;
	__typeof__(sf_open_virtual) *open_virtual;
	__typeof__(sf_close) *close;
	__typeof__(sf_command) *command;
	__typeof__(sf_error) *error;
	__typeof__(sf_strerror) *strerror;
	__typeof__(sf_format_check) *format_check;
	__typeof__(sf_get_string) *get_string;
	__typeof__(sf_set_string) *set_string;
	__typeof__(sf_readf_double) *readf_double;
	__typeof__(sf_readf_float) *readf_float;
	__typeof__(sf_writef_double) *writef_double;
	__typeof__(sf_seek) *seek;
} fn;
static int loaded;		/* 1 loaded, -1 could not be */
static char why[320];		/* the reason it could not be */
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void
load(void)
{
	void *h = dlopen(RAIL_SNDFILE_SONAME, RTLD_NOW | RTLD_LOCAL);
	const char *missing = NULL;

	if (h == NULL) {
		const char *e = dlerror();

		snprintf(why, sizeof why, "cannot load libsndfile: %s",
		    e ? e : RAIL_SNDFILE_SONAME);
		loaded = -1;
		return;
	}
	/* POSIX's way to turn dlsym's object pointer into a function's. */
#define LOOK(field, name) \
	do { \
		void *p_ = dlsym(h, name); \
		if (p_ == NULL && missing == NULL) \
			missing = name; \
		memcpy(&fn.field, &p_, sizeof p_); \
	} while (0)
	LOOK(open, "sf_open");
	LOOK(open_virtual, "sf_open_virtual");
	LOOK(close, "sf_close");
	LOOK(command, "sf_command");
	LOOK(error, "sf_error");
	LOOK(strerror, "sf_strerror");
	LOOK(format_check, "sf_format_check");
	LOOK(get_string, "sf_get_string");
	LOOK(set_string, "sf_set_string");
	LOOK(readf_double, "sf_readf_double");
	LOOK(readf_float, "sf_readf_float");
	LOOK(writef_double, "sf_writef_double");
	LOOK(seek, "sf_seek");
#undef LOOK
	if (missing != NULL) {
		snprintf(why, sizeof why, "cannot load libsndfile: %s has no "
		    "%s", RAIL_SNDFILE_SONAME, missing);
		loaded = -1;
		return;
	}
	loaded = 1;
}

/* 1 when the library is there, else 0 (why says it). */
static int
ready(void)
{
	pthread_once(&once, load);
	return loaded == 1;
}

int
rail_sndfile_load(void)
{
	return ready() ? 0 : rail_fail("%s", why);
}

SNDFILE *
rail_sf_open(const char *path, int mode, SF_INFO *info)
{
	return ready() ? fn.open(path, mode, info) : NULL;
}

SNDFILE *
rail_sf_open_virtual(SF_VIRTUAL_IO *io, int mode, SF_INFO *info, void *user)
{
	return ready() ? fn.open_virtual(io, mode, info, user) : NULL;
}

/*
 * The functions below are given a handle that sf_open returned, so the
 * library is there, but for sf_command and sf_strerror, which take NULL
 * too.
 */
int
rail_sf_close(SNDFILE *sf)
{
	return ready() ? fn.close(sf) : SF_ERR_UNSUPPORTED_ENCODING;
}

int
rail_sf_command(SNDFILE *sf, int cmd, void *data, int size)
{
	return ready() ? fn.command(sf, cmd, data, size) : -1;
}

int
rail_sf_error(SNDFILE *sf)
{
	return ready() ? fn.error(sf) : SF_ERR_UNSUPPORTED_ENCODING;
}

const char *
rail_sf_strerror(SNDFILE *sf)
{
	return ready() ? fn.strerror(sf) : why;
}

int
rail_sf_format_check(const SF_INFO *info)
{
	return ready() ? fn.format_check(info) : SF_FALSE;
}

const char *
rail_sf_get_string(SNDFILE *sf, int type)
{
	return ready() ? fn.get_string(sf, type) : NULL;
}

int
rail_sf_set_string(SNDFILE *sf, int type, const char *s)
{
	return ready() ? fn.set_string(sf, type, s) : -1;
}

sf_count_t
rail_sf_readf_double(SNDFILE *sf, double *p, sf_count_t n)
{
	return ready() ? fn.readf_double(sf, p, n) : -1;
}

sf_count_t
rail_sf_readf_float(SNDFILE *sf, float *p, sf_count_t n)
{
	return ready() ? fn.readf_float(sf, p, n) : -1;
}

sf_count_t
rail_sf_writef_double(SNDFILE *sf, const double *p, sf_count_t n)
{
	return ready() ? fn.writef_double(sf, p, n) : -1;
}

sf_count_t
rail_sf_seek(SNDFILE *sf, sf_count_t frames, int whence)
{
	return ready() ? fn.seek(sf, frames, whence) : -1;
}
