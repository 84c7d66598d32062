/*
 * The benchmarks' clock: CPU time of the process in seconds, which a
 * shared machine disturbs less than the wall clock.
 */
#ifndef BENCH_CPUTIME_H
#define BENCH_CPUTIME_H

#include <time.h>

static inline double
cpu_now(void)
{
	struct timespec t;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#endif
