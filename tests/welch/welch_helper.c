/*
 * A test helper: prints what the library computes so that the Python tests
 * can hold it against scipy, and writes sound files through libsndfile in
 * formats scipy.io.wavfile cannot (FLAC, RF64, W64, PCM 24, and lossy and
 * lossless codecs).
 *
 *   welch_helper window SPEC N          one value per line
 *   welch_helper chi2 NU P [P ...]      chi-square quantiles
 *   welch_helper gammap A X             regularized lower incomplete gamma
 *   welch_helper write FORMAT OUT FS NCH < float64 samples, interleaved
 *       (integer values for the PCM and lossless formats, written
 *       exactly; values within +-1 for the lossy codecs)
 *       FORMAT: wav16 wav24 wav32 wavf wavd flac16 flac24 rf64f w64f
 *       alac16 dwvw16; lossy: vorbis opus mp3 ulaw alaw ima-adpcm
 *       ms-adpcm gsm610 g721 g723-24 g723-40
 *   welch_helper nfc < lines            each line canonically composed
 *       (rail_utf8_nfc, as meta-file names are compared)
 *   exit 3: libsndfile cannot write FORMAT here (not built with it).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sndfile.h>

#include "rail.h"
#include "utf8.h"
#include "welch.h"
#include "window.h"

/*
 * The format, and how samples are written: 0 as integer values, 1
 * normalised (lossy codecs), 2 as shorts (codecs that do not take
 * integer values as doubles exactly).
 */
static int
sfformat(const char *s, int *norm)
{
	static const struct { const char *n; int f, norm; } t[] = {
		{ "wav16", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 0 },
		{ "wav24", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 0 },
		{ "wav32", SF_FORMAT_WAV | SF_FORMAT_PCM_32, 0 },
		{ "wavf", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 0 },
		{ "wavd", SF_FORMAT_WAV | SF_FORMAT_DOUBLE, 0 },
		{ "flac16", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 0 },
		{ "flac24", SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 0 },
		{ "rf64f", SF_FORMAT_RF64 | SF_FORMAT_FLOAT, 0 },
		{ "w64f", SF_FORMAT_W64 | SF_FORMAT_FLOAT, 0 },
		{ "vorbis", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 1 },
		{ "opus", SF_FORMAT_OGG | SF_FORMAT_OPUS, 1 },
		{ "mp3", SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 1 },
		{ "ulaw", SF_FORMAT_WAV | SF_FORMAT_ULAW, 1 },
		{ "alaw", SF_FORMAT_WAV | SF_FORMAT_ALAW, 1 },
		{ "ima-adpcm", SF_FORMAT_WAV | SF_FORMAT_IMA_ADPCM, 1 },
		{ "ms-adpcm", SF_FORMAT_WAV | SF_FORMAT_MS_ADPCM, 1 },
		{ "gsm610", SF_FORMAT_WAV | SF_FORMAT_GSM610, 1 },
		{ "g721", SF_FORMAT_AU | SF_FORMAT_G721_32, 1 },
		{ "g723-24", SF_FORMAT_AU | SF_FORMAT_G723_24, 1 },
		{ "g723-40", SF_FORMAT_AU | SF_FORMAT_G723_40, 1 },
		{ "alac16", SF_FORMAT_CAF | SF_FORMAT_ALAC_16, 2 },
		{ "dwvw16", SF_FORMAT_AIFF | SF_FORMAT_DWVW_16, 2 },
	};
	size_t i;

	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if (strcmp(s, t[i].n) == 0) {
			*norm = t[i].norm;
			return t[i].f;
		}
	return 0;
}

int
main(int argc, char **argv)
{
	double *w, buf[4096];
	short sbuf[4096];
	size_t n, i;
	int k, norm = 0;

	if (argc == 2 && strcmp(argv[1], "nfc") == 0) {
		char line[4096], *c;

		while (fgets(line, sizeof line, stdin) != NULL) {
			line[strcspn(line, "\n")] = '\0';
			if ((c = rail_utf8_nfc(line)) == NULL)
				return 1;
			printf("%s\n", c);
			free(c);
		}
		return 0;
	}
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
		info.format = sfformat(argv[2], &norm);
		info.samplerate = atoi(argv[4]);
		info.channels = atoi(argv[5]);
		if (info.format == 0 || info.channels < 1) {
			fprintf(stderr, "bad format or channels\n");
			return 2;
		}
		if (!sf_format_check(&info)) {
			fprintf(stderr, "libsndfile cannot write %s\n", argv[2]);
			return 3;
		}
		if ((sf = sf_open(argv[3], SFM_WRITE, &info)) == NULL) {
			fprintf(stderr, "%s\n", sf_strerror(NULL));
			return 1;
		}
		/* PCM formats take integer sample values, exactly. */
		if (!norm &&
		    (info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_FLOAT &&
		    (info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_DOUBLE)
			sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
		n = sizeof buf / sizeof buf[0] / (size_t)info.channels;
		while ((i = fread(buf, sizeof buf[0] * (size_t)info.channels, n,
		    stdin)) > 0) {
			size_t j;

			for (j = 0; norm == 2 && j < i * (size_t)info.channels; j++)
				sbuf[j] = (short)buf[j];
			if ((norm == 2 ? sf_writef_short(sf, sbuf, (sf_count_t)i) :
			    sf_writef_double(sf, buf, (sf_count_t)i)) !=
			    (sf_count_t)i) {
				fprintf(stderr, "%s\n", sf_strerror(sf));
				return 1;
			}
		}
		sf_close(sf);
		return 0;
	}
	fprintf(stderr, "usage: welch_helper window|chi2|gammap|write ...\n");
	return 2;
}
