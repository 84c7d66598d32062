/*
 * The floors railwelch is held to: reading a sound file alone with
 * libsndfile in the same blocks, and the FFTs alone (the same number of
 * r2c transforms of the same length), with FFTW_ESTIMATE and FFTW_MEASURE
 * plans; CPU times, from the start of main (no process start-up).  Not
 * part of the build; bench/welch/run.sh compiles it.
 *
 *   floor read FILE	sf_readf_double, 65536 values a call
 *   floor readf FILE	sf_readf_float, the same (how railwelch reads a
 *			float file)
 *   floor fft NFFT COUNT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <fftw3.h>
#include <sndfile.h>

#include "../cputime.h"

int
main(int argc, char **argv)
{
	if (argc == 3 && strcmp(argv[1], "read") == 0) {
		SF_INFO info;
		SNDFILE *sf;
		double *buf, t0 = cpu_now(), sum = 0;
		sf_count_t n, total = 0, i;

		memset(&info, 0, sizeof info);
		if ((sf = sf_open(argv[2], SFM_READ, &info)) == NULL)
			return 1;
		buf = malloc(65536 * sizeof *buf * (size_t)info.channels);
		while ((n = sf_readf_double(sf, buf, 65536 / info.channels)) > 0) {
			for (i = 0; i < n; i++)
				sum += buf[i];
			total += n;
		}
		sf_close(sf);
		printf("read %lld frames in %.3f s (checksum %g)\n",
		    (long long)total, cpu_now() - t0, sum);
		free(buf);
		return 0;
	}
	if (argc == 3 && strcmp(argv[1], "readf") == 0) {
		SF_INFO info;
		SNDFILE *sf;
		float *buf;
		double t0 = cpu_now(), sum = 0;
		sf_count_t n, total = 0, i;

		memset(&info, 0, sizeof info);
		if ((sf = sf_open(argv[2], SFM_READ, &info)) == NULL)
			return 1;
		buf = malloc(65536 * sizeof *buf * (size_t)info.channels);
		while ((n = sf_readf_float(sf, buf, 65536 / info.channels)) > 0) {
			for (i = 0; i < n; i++)
				sum += buf[i];
			total += n;
		}
		sf_close(sf);
		printf("readf %lld frames in %.3f s (checksum %g)\n",
		    (long long)total, cpu_now() - t0, sum);
		free(buf);
		return 0;
	}
	if (argc == 4 && strcmp(argv[1], "fft") == 0) {
		int nfft = atoi(argv[2]), k, flags[2] = { FFTW_ESTIMATE,
		    FFTW_MEASURE };
		long count = atol(argv[3]), c;
		double *in = fftw_malloc(sizeof *in * (size_t)nfft), t0, tp;
		fftw_complex *out = fftw_malloc(sizeof *out * (size_t)(nfft / 2 + 1));
		fftw_plan p;

		for (k = 0; k < 2; k++) {
			tp = cpu_now();
			p = fftw_plan_dft_r2c_1d(nfft, in, out, (unsigned)flags[k]);
			tp = cpu_now() - tp;
			for (c = 0; c < nfft; c++)
				in[c] = (double)(c % 17) - 8;
			t0 = cpu_now();
			for (c = 0; c < count; c++)
				fftw_execute(p);
			printf("fft %s: %ld transforms of %d in %.3f s "
			    "(planning %.3f s)\n", k ? "MEASURE" : "ESTIMATE",
			    count, nfft, cpu_now() - t0, tp);
			fftw_destroy_plan(p);
		}
		return 0;
	}
	fprintf(stderr, "usage: floor read|readf FILE | floor fft NFFT COUNT\n");
	return 2;
}
