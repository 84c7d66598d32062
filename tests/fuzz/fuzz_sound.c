/* The recording reader on raw bytes, through libsndfile: see fuzz_text.c. */
#define FUZZ_SOUND 1
#include "fuzz_text.c"
