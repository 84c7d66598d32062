/*
 * The functions the end of a program must run (finish.h).  A mutex
 * guards the list: the store may register from any thread that writes.
 */
#include "finish.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "rail.h"

#define FINISH_MAX 8

static int (*fns[FINISH_MAX])(void);
static size_t nfns;
static int overflow;
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;

void
rail_at_finish(int (*fn)(void))
{
	size_t i;

	pthread_mutex_lock(&lock);
	for (i = 0; i < nfns && fns[i] != fn; i++)
		;
	if (i == nfns) {
		if (nfns < FINISH_MAX)
			fns[nfns++] = fn;
		else
			overflow = 1;
	}
	pthread_mutex_unlock(&lock);
}

int
rail_finish(void)
{
	int (*run[FINISH_MAX])(void);
	char first[512] = "";
	size_t i, n;
	int rc = 0, lost;

	pthread_mutex_lock(&lock);
	n = nfns;
	memcpy(run, fns, n * sizeof run[0]);
	nfns = 0;
	lost = overflow;
	overflow = 0;
	pthread_mutex_unlock(&lock);
	for (i = 0; i < n; i++) {
		if (run[i]() < 0 && rc == 0) {
			rc = -1;
			snprintf(first, sizeof first, "%s", rail_error());
		}
	}
	if (rc == 0 && lost)
		return rail_fail("more than %d functions to run at the end: "
		    "some were not run", FINISH_MAX);
	return rc < 0 ? rail_fail("%s", first) : 0;
}
