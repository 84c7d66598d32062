/*
 * libsndfile, loaded at its first use (private to librail, not
 * installed).  A tool that links libsndfile loads it and the seven codec
 * libraries under it (FLAC, Ogg, Vorbis, Opus, mpg123, LAME) at every
 * start, about 2 ms on a virtual machine (bench/scale, issue 22), also
 * for --version or a text export.  Here it is opened with dlopen(3) when
 * a sound file is first opened, written or asked about, and each sf_
 * function that librail calls goes through a pointer found then.
 *
 * The sources that use libsndfile include this header instead of
 * <sndfile.h> (whose types and constants it brings) and call the sf_
 * functions by their names, which the macros below turn into these.
 * When the library cannot be loaded, sf_open and sf_open_virtual return
 * NULL and sf_strerror(NULL) says why; sf_command and sf_format_check
 * fail (a non-zero status, SF_FALSE).
 */
#ifndef RAIL_SNDLOAD_H
#define RAIL_SNDLOAD_H

#include <sndfile.h>

/* The library's file name (its SONAME): the one the build links against. */
#define RAIL_SNDFILE_SONAME "libsndfile.so.1"

/* 0 when the library is loaded (now, if not yet), else -1 with a message. */
int rail_sndfile_load(void);

SNDFILE *rail_sf_open(const char *path, int mode, SF_INFO *info);
SNDFILE *rail_sf_open_virtual(SF_VIRTUAL_IO *io, int mode, SF_INFO *info,
    void *user);
int rail_sf_close(SNDFILE *sf);
int rail_sf_command(SNDFILE *sf, int cmd, void *data, int size);
int rail_sf_error(SNDFILE *sf);
const char *rail_sf_strerror(SNDFILE *sf);
int rail_sf_format_check(const SF_INFO *info);
const char *rail_sf_get_string(SNDFILE *sf, int type);
int rail_sf_set_string(SNDFILE *sf, int type, const char *s);
sf_count_t rail_sf_readf_double(SNDFILE *sf, double *p, sf_count_t n);
sf_count_t rail_sf_readf_float(SNDFILE *sf, float *p, sf_count_t n);
sf_count_t rail_sf_writef_double(SNDFILE *sf, const double *p,
    sf_count_t n);
sf_count_t rail_sf_seek(SNDFILE *sf, sf_count_t frames, int whence);

#define sf_open rail_sf_open
#define sf_open_virtual rail_sf_open_virtual
#define sf_close rail_sf_close
#define sf_command rail_sf_command
#define sf_error rail_sf_error
#define sf_strerror rail_sf_strerror
#define sf_format_check rail_sf_format_check
#define sf_get_string rail_sf_get_string
#define sf_set_string rail_sf_set_string
#define sf_readf_double rail_sf_readf_double
#define sf_readf_float rail_sf_readf_float
#define sf_writef_double rail_sf_writef_double
#define sf_seek rail_sf_seek

#endif
