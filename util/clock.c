/* The monotonic clock of phase timings. */
#include "facet_util.h"

#include <time.h>

double fct_time_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
