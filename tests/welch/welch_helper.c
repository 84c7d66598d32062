/*
 * A test helper: prints what the library computes so that the Python tests
 * can hold it against scipy, and writes sound files through libsndfile in
 * formats scipy.io.wavfile cannot (FLAC, RF64, W64, PCM 24).
 *
 *   welch_helper window SPEC N          one value per line
 *   welch_helper chi2 NU P [P ...]      chi-square quantiles
 *   welch_helper gammap A X             regularized lower incomplete gamma
 *   welch_helper write FORMAT OUT FS NCH < float64 samples, interleaved
 *       (integer values for the PCM formats, written exactly)
 *       FORMAT: wav16 wav24 wav32 wavf wavd flac16 flac24 rf64f w64f
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sndfile.h>

#include "rail.h"
#include "welch.h"
#include "window.h"

static int
sfformat(const char *s)
{
	static const struct { const char *n; int f; } t[] = {
		{ "wav16", SF_FORMAT_WAV | SF_FORMAT_PCM_16 },
		{ "wav24", SF_FORMAT_WAV | SF_FORMAT_PCM_24 },
		{ "wav32", SF_FORMAT_WAV | SF_FORMAT_PCM_32 },
		{ "wavf", SF_FORMAT_WAV | SF_FORMAT_FLOAT },
		{ "wavd", SF_FORMAT_WAV | SF_FORMAT_DOUBLE },
		{ "flac16", SF_FORMAT_FLAC | SF_FORMAT_PCM_16 },
		{ "flac24", SF_FORMAT_FLAC | SF_FORMAT_PCM_24 },
		{ "rf64f", SF_FORMAT_RF64 | SF_FORMAT_FLOAT },
		{ "w64f", SF_FORMAT_W64 | SF_FORMAT_FLOAT },
	};
	size_t i;

	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if (strcmp(s, t[i].n) == 0)
			return t[i].f;
	return 0;
}

int
main(int argc, char **argv)
{
	double *w, buf[4096];
	size_t n, i;
	int k;

	if (argc == 4 && strcmp(argv[1], "window") == 0) {
		n = strtoul(argv[3], NULL, 10);
		if ((w = malloc(n * sizeof *w)) == NULL ||
		    rail_window_fill(argv[2], n, w) < 0) {
			fprintf(stderr, "%s\n", rail_error());
			free(w);
			return 1;
		}
		for (i = 0; i < n; i++)
			printf("%.17g\n", w[i]);
		free(w);
		return 0;
	}
	if (argc >= 4 && strcmp(argv[1], "chi2") == 0) {
		for (k = 3; k < argc; k++)
			printf("%.17g\n", rail_chi2_quantile(atof(argv[k]),
			    atof(argv[2])));
		return 0;
	}
	if (argc == 4 && strcmp(argv[1], "gammap") == 0) {
		printf("%.17g\n", rail_gamma_p(atof(argv[2]), atof(argv[3])));
		return 0;
	}
	if (argc == 6 && strcmp(argv[1], "write") == 0) {
		SF_INFO info;
		SNDFILE *sf;

		memset(&info, 0, sizeof info);
		info.format = sfformat(argv[2]);
		info.samplerate = atoi(argv[4]);
		info.channels = atoi(argv[5]);
		if (info.format == 0 || info.channels < 1) {
			fprintf(stderr, "bad format or channels\n");
			return 2;
		}
		if ((sf = sf_open(argv[3], SFM_WRITE, &info)) == NULL) {
			fprintf(stderr, "%s\n", sf_strerror(NULL));
			return 1;
		}
		/* PCM formats take integer sample values, exactly. */
		if ((info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_FLOAT &&
		    (info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_DOUBLE)
			sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
		n = sizeof buf / sizeof buf[0] / (size_t)info.channels;
		while ((i = fread(buf, sizeof buf[0] * (size_t)info.channels, n,
		    stdin)) > 0)
			if (sf_writef_double(sf, buf, (sf_count_t)i) !=
			    (sf_count_t)i) {
				fprintf(stderr, "%s\n", sf_strerror(sf));
				return 1;
			}
		sf_close(sf);
		return 0;
	}
	fprintf(stderr, "usage: welch_helper window|chi2|gammap|write ...\n");
	return 2;
}
