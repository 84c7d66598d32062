/* Print the model's rail acceleration PSD (rail_model_rail_accel_psd) at
 * the frequencies given as arguments after the speed: the library side of
 * the railsynth --model test. */
#include <stdio.h>
#include <stdlib.h>

#include "model.h"

int
main(int argc, char **argv)
{
	rail_params p;
	double f, psd, v;
	int i;

	if (argc < 3 || rail_params_default(&p) < 0) {
		fprintf(stderr, "model_psd: %s\n", argc < 3 ? "usage: model_psd "
		    "speed f..." : rail_error());
		return 2;
	}
	v = atof(argv[1]);
	for (i = 2; i < argc; i++) {
		f = atof(argv[i]);
		if (rail_model_rail_accel_psd(&p, v, &f, 1, &psd) < 0) {
			fprintf(stderr, "model_psd: %s\n", rail_error());
			return 1;
		}
		printf("%.17g %.17g\n", f, psd);
	}
	return 0;
}
